//! The generated code's graph (and its vector code) evaluated node by node, for random robots,
//! against the engine's numeric recursions: C(q, q̇) and τ. The compiled files of
//! `tests/generated.rs` check the lowering to Rust; this checks what is lowered, on robots of
//! every shape (revolute and prismatic, DH and MDH, offsets, twists, symbols).

mod support;

use denavit::dynamics::base::Parameterisation;
use denavit::dynamics::coriolis::coriolis_matrix;
use denavit::dynamics::newton_euler::State;
use denavit::dynamics::{inverse_dynamics, Terms};
use denavit::expr::Symbol;
use denavit_codegen::{Input, LaneOp, Output, RobotCode};
use support::{random_robot, random_state, rel_err, Lcg};

/// Every node's value at (q, q̇, q̈) and the fields' values.
fn evaluate(
    code: &RobotCode,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fields: &[(Symbol, f64)],
) -> Vec<f64> {
    code.graph.values(|input| match input {
        Input::Entry("q", i) => q[*i],
        Input::Entry("qd", i) => qd[*i],
        Input::Entry("qdd", i) => qdd[*i],
        Input::Field(name) => fields
            .iter()
            .find(|(s, _)| &*s.name() == name.as_str())
            .map(|(_, x)| *x)
            .unwrap_or(f64::NAN),
        Input::Path(p) if *p == denavit::generate::PI => std::f64::consts::PI,
        _ => f64::NAN,
    })
}

/// A function's outputs, row-major, with its vector code added.
fn outputs(code: &RobotCode, name: &str, v: &[f64]) -> Vec<f64> {
    let f = code
        .functions
        .iter()
        .find(|f| f.name == name)
        .expect("generated function");
    let mut out: Vec<f64> = match &f.output {
        Output::Vector(ids) => ids.iter().map(|i| v[*i]).collect(),
        Output::Matrix { entries, .. } | Output::Blocks { entries, .. } => {
            entries.iter().map(|i| v[*i]).collect()
        }
    };
    if let Some(lanes) = &f.lanes {
        let mut vec4: Vec<[f64; 4]> = Vec::new();
        for op in &lanes.ops {
            let x = match op {
                LaneOp::Pack(ids) => ids.map(|i| v[i]),
                LaneOp::Lin(terms) => std::array::from_fn(|l| {
                    terms
                        .iter()
                        .map(|(d, c)| v[*c] * d.map_or(1.0, |d| vec4[d][l]))
                        .sum()
                }),
                LaneOp::Product(c, factors) => std::array::from_fn(|l| {
                    v[*c] * factors.iter().map(|d| vec4[*d][l]).product::<f64>()
                }),
            };
            vec4.push(x);
        }
        for (e, reads) in &lanes.entries {
            for &(d, l, negated) in reads {
                out[*e] += if negated { -vec4[d][l] } else { vec4[d][l] };
            }
        }
    }
    out
}

#[test]
fn generated_graph_matches_the_engine_on_random_robots() {
    let values = vec![(Symbol::new("L"), 0.37), (Symbol::new("M"), 1.7)];
    let mut with_lanes = 0;
    for seed in 0..24u64 {
        let symbolic = seed % 3 == 0;
        let robot = random_robot(seed, if symbolic { 5 } else { 7 }, symbolic);
        let n = robot.dof();
        let code = match denavit::generate::robot_code(&robot, "random", Parameterisation::File) {
            Ok(c) => c,
            Err(e) => panic!("seed {seed}: {e}"),
        };
        if code.functions.iter().any(|f| f.lanes.is_some()) {
            with_lanes += 1;
        }
        let chain = robot.instance_f64(&values).expect("bound");
        let (q, qd, qdd) = random_state(seed + 7, n);
        let v = evaluate(&code, &q, &qd, &qdd, &values);
        let positions = chain.joint_positions(&q);
        let trig: Vec<(f64, f64)> = positions.iter().map(|x| (x.cos(), x.sin())).collect();
        let zero = vec![0.0; n];
        let c = coriolis_matrix(
            &chain,
            &State {
                q: &positions,
                trig: &trig,
                qd: &qd,
                qdd: &zero,
                base: None,
            },
        );
        let want: Vec<f64> = c.iter().flatten().copied().collect();
        let got = outputs(&code, "coriolis_matrix", &v);
        let e = rel_err(&got, &want, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed} ({n} joints): C relative error {e:e}"
        );
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
        let e = rel_err(&outputs(&code, "inverse_dynamics", &v), &tau, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed} ({n} joints): tau relative error {e:e}"
        );
    }
    assert!(
        with_lanes >= 3,
        "only {with_lanes} of the random robots have vector code"
    );
}

/// A floating robot's URDF with 2 to 5 legs of one random shape (`joints` joints and one fewer,
/// revolute or prismatic, the third on the first or the second), each leg its own placements, axes (±x, ±y,
/// ±z, the same in every leg), frames turned alike (a mirrored leg's hip by π more) and
/// inertias, and sometimes a leg of another shape; viscous and Coulomb friction on even seeds.
fn legged_urdf(seed: u64, joints: usize) -> String {
    let mut g = Lcg(seed.wrapping_mul(0x9e3779b97f4a7c15) | 1);
    let mut x = |g: &mut Lcg, lo: f64, hi: f64| lo + (hi - lo) * (g.next() % 1001) as f64 / 1000.0;
    let inertial = |g: &mut Lcg, x: &mut dyn FnMut(&mut Lcg, f64, f64) -> f64| {
        let (a, b) = (x(g, 0.001, 0.01), x(g, 0.001, 0.01));
        format!(
            r#"<inertial><origin xyz="{} {} {}" rpy="{} {} 0"/><mass value="{}"/><inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{}"/></inertial>"#,
            x(g, -0.1, 0.1),
            x(g, -0.1, 0.1),
            x(g, -0.2, 0.0),
            x(g, -0.5, 0.5),
            x(g, -0.5, 0.5),
            x(g, 0.2, 3.0),
            a.max(b)
        )
    };
    let mut urdf = format!(
        r#"<robot name="legged{seed}"><link name="base">{}</link>"#,
        inertial(&mut g, &mut x)
    );
    let shape = |g: &mut Lcg| -> Vec<(&'static str, usize)> {
        let n = joints - (g.next() % 2) as usize;
        (0..n)
            .map(|k| {
                let kind = if g.chance(75) {
                    "revolute"
                } else {
                    "prismatic"
                };
                let parent = if k == 2 {
                    (g.next() % 2) as usize
                } else {
                    k.saturating_sub(1)
                };
                (kind, parent)
            })
            .collect()
    };
    let legs = shape(&mut g);
    let count = 2 + (g.next() % 4) as usize;
    let other = shape(&mut g);
    let axes = ["1 0 0", "0 1 0", "0 0 1", "-1 0 0", "0 -1 0", "0 0 -1"];
    let leg_axes: Vec<&str> = legs.iter().map(|_| g.pick(&axes)).collect();
    // Each joint's frame turned alike in every leg, a mirrored leg's hip by π about z more.
    let leg_rpy: Vec<(f64, f64)> = legs
        .iter()
        .map(|_| (g.pick(&[0.0, 0.05, -0.1]), g.pick(&[0.0, 0.3])))
        .collect();
    let with_other = g.chance(50);
    for leg in 0..count + usize::from(with_other) {
        let joints = if leg < count { &legs } else { &other };
        let mirrored = leg % 2 == 1 && g.chance(50);
        for (k, (kind, parent)) in joints.iter().enumerate() {
            let parent = if k == 0 {
                "base".to_string()
            } else {
                format!("l{leg}_{parent}")
            };
            let axis = if leg < count {
                leg_axes[k]
            } else {
                g.pick(&axes)
            };
            let y = x(&mut g, 0.05, 0.2);
            let y = if mirrored { -y } else { y };
            let (roll, yaw) = match leg_rpy.get(k).filter(|_| leg < count) {
                Some(&(r, z)) if k == 0 && mirrored => (r, z + std::f64::consts::PI),
                Some(&rpy) => rpy,
                None => (
                    g.pick(&[0.0, 0.05, -0.1]),
                    g.pick(&[0.0, std::f64::consts::PI, 0.3]),
                ),
            };
            // Friction on every other robot, the same on a joint of every leg (drawn from no
            // random number, so that the robots are those of the seed without it).
            let dynamics = if seed.is_multiple_of(2) {
                format!(
                    r#"<dynamics damping="{}" friction="{}"/>"#,
                    0.02 * (k + 1) as f64,
                    0.01 * (k + 1) as f64
                )
            } else {
                String::new()
            };
            urdf += &format!(
                r#"<link name="l{leg}_{k}">{}</link><joint name="j{leg}_{k}" type="{kind}"><parent link="{parent}"/><child link="l{leg}_{k}"/><origin xyz="{} {y} {}" rpy="{roll} 0 {yaw}"/><axis xyz="{axis}"/><limit lower="-1" upper="1" effort="10" velocity="5"/>{dynamics}</joint>"#,
                inertial(&mut g, &mut x),
                x(&mut g, -0.3, 0.3),
                x(&mut g, -0.3, 0.0),
            );
        }
    }
    urdf + "</robot>"
}

/// ∂τ of fixed-base trees with alike subtrees of the root (the random legged robots with their
/// base fixed: a hand's fingers) through the graph and its lane code, against central differences
/// of the engine's Newton–Euler τ.
#[test]
fn fixed_tree_derivatives_in_lanes_match_the_engine_on_random_legged_robots() {
    let mut in_lanes = 0;
    for seed in 0..10u64 {
        let text = legged_urdf(seed, 4);
        let robot = denavit::model::Robot::from_urdf_str(&text)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let code = denavit::generate::robot_code(&robot, "legged", Parameterisation::File)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let f = code
            .functions
            .iter()
            .find(|f| f.name == "__inverse_dynamics_derivatives")
            .expect("∂τ");
        in_lanes += usize::from(f.lanes.is_some());
        let n = robot.dof();
        let (q, qd, qdd) = random_state(seed + 5, n);
        let got = outputs(
            &code,
            "__inverse_dynamics_derivatives",
            &evaluate(&code, &q, &qd, &qdd, &[]),
        );
        let chain = robot.instance_f64(&[]).expect("numeric");
        let h = 1e-6;
        let mut want = vec![0.0; 2 * n * n];
        for (rates, x) in [&q, &qd].into_iter().enumerate() {
            for k in 0..n {
                let at = |d: f64| {
                    let mut y = x.clone();
                    y[k] += d;
                    let (a, b) = if rates == 0 { (&y, &qd) } else { (&q, &y) };
                    inverse_dynamics(&chain, a, b, &qdd, Terms::ALL)
                };
                let (plus, minus) = (at(h), at(-h));
                for i in 0..n {
                    want[i * 2 * n + rates * n + k] = (plus[i] - minus[i]) / (2.0 * h);
                }
            }
        }
        let e = rel_err(&got, &want, 1.0);
        assert!(e < 1e-6, "seed {seed}: ∂τ relative error {e:e}\n{text}");
    }
    // (The lane form is chosen where its count is lower: 3 of these 10; the Allegro hand's
    // golden file is another.)
    assert!(
        in_lanes >= 2,
        "only {in_lanes} of 10 fixed legged robots have ∂τ in lanes: the test no longer covers them"
    );
}

/// B (against the composite rigid body algorithm), τ, C q̇ and g (against Newton–Euler) through
/// the graph and its lane code at the state `[q, qd, qdd]` (the joints' positions from `q[at..]`);
/// with forward dynamics' B and bias (one block); whether B is in lanes, how many of τ, C q̇ and g
/// are, and whether the block is.
fn dynamics_match(
    seed: u64,
    text: &str,
    robot: &denavit::model::Robot,
    code: &RobotCode,
    [q, qd, qdd]: [&[f64]; 3],
    at: usize,
) -> (usize, usize, usize) {
    let nv = robot.dof();
    let b = code
        .functions
        .iter()
        .find(|f| f.name == "mass_matrix")
        .expect("B");
    let in_lanes = usize::from(b.lanes.is_some());
    let v = evaluate(code, q, qd, qdd, &[]);
    let chain = robot.instance_f64(&[]).expect("numeric");
    let joint_q = &q[at..];
    let positions = chain.joint_positions(joint_q);
    let trig: Vec<(f64, f64)> = positions.iter().map(|x| (x.cos(), x.sin())).collect();
    let still = vec![0.0; robot.joint_dof()];
    let want = denavit::dynamics::crba::mass_matrix_crba(
        &chain,
        &State {
            q: &positions,
            trig: &trig,
            qd: &still,
            qdd: &still,
            base: None,
        },
    );
    // The lanes add to the upper entries: compare the upper triangle.
    let got = outputs(code, "mass_matrix", &v);
    let upper = |m: &dyn Fn(usize, usize) -> f64| -> Vec<f64> {
        (0..nv)
            .flat_map(|i| (i..nv).map(move |j| (i, j)))
            .map(|(i, j)| m(i, j))
            .collect()
    };
    let e = rel_err(
        &upper(&|i, j| got[i * nv + j]),
        &upper(&|i, j| want[i][j]),
        1.0,
    );
    assert!(
        e < 1e-12,
        "seed {seed} ({nv} velocities): B relative error {e:e}\n{text}"
    );
    // Forward dynamics' B and bias τ(q, q̇, 0) in one block (row i: B's row, then the bias).
    let zero = vec![0.0; nv];
    let f = code
        .functions
        .iter()
        .find(|f| f.name == "__mass_matrix_and_bias")
        .expect("forward dynamics' block");
    let block_lanes = usize::from(f.lanes.is_some());
    {
        let bias = inverse_dynamics(&chain, q, qd, &zero, Terms::ALL);
        let want: Vec<f64> = (0..nv)
            .flat_map(|i| want[i].iter().copied().chain([bias[i]]))
            .collect();
        let e = rel_err(&outputs(code, "__mass_matrix_and_bias", &v), &want, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed}: B and bias relative error {e:e}\n{text}"
        );
    }
    // τ, C q̇ and g, their legs in lanes where that is cheaper.
    let velocity = Terms {
        gravity: false,
        drives: false,
    };
    let mut vector_lanes = 0;
    for (name, v_, a_, terms) in [
        ("inverse_dynamics", qd, qdd, Terms::ALL),
        ("coriolis_vector", qd, &zero[..], velocity),
        ("gravity", &zero[..], &zero[..], Terms::RIGID),
    ] {
        let f = code.functions.iter().find(|f| f.name == name).expect(name);
        vector_lanes += usize::from(f.lanes.is_some());
        let want = inverse_dynamics(&chain, q, v_, a_, terms);
        let e = rel_err(&outputs(code, name, &v), &want, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed}: {name} relative error {e:e}\n{text}"
        );
    }
    (in_lanes, vector_lanes, block_lanes)
}

/// B, τ, C q̇, g and forward dynamics' block of fixed-base trees with alike subtrees of the root
/// (the random legged robots with their base fixed: a hand's fingers), in lanes where that is
/// cheaper, against the engine.
#[test]
fn fixed_tree_dynamics_in_lanes_match_the_engine_on_random_legged_robots() {
    let (mut in_lanes, mut vector_lanes, mut block_lanes) = (0, 0, 0);
    for seed in 0..16u64 {
        let text = legged_urdf(seed, if seed < 5 { 3 } else { 4 });
        let robot = denavit::model::Robot::from_urdf_str(&text)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let code = denavit::generate::robot_code(&robot, "legged", Parameterisation::File)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let (q, qd, qdd) = random_state(seed + 7, robot.dof());
        let found = dynamics_match(seed, &text, &robot, &code, [&q, &qd, &qdd], 0);
        in_lanes += found.0;
        vector_lanes += found.1;
        block_lanes += found.2;
    }
    assert!(
        in_lanes >= 3 && vector_lanes >= 3 && block_lanes >= 3,
        "of 16 fixed legged robots only {in_lanes} have B in lanes, {vector_lanes} of their τ, C q̇ and g, {block_lanes} forward dynamics' block: the test no longer covers them"
    );
}

/// The floating B, τ, C q̇, g and forward dynamics' block with alike legs in vector lanes (`generate::alike`): the graph
/// and its lane code against the engine's composite rigid body algorithm and Newton–Euler, on
/// random legged robots.
#[test]
fn floating_mass_matrix_in_lanes_matches_the_engine_on_random_legged_robots() {
    let options = denavit::model::urdf::UrdfOptions {
        floating_base: true,
        ..Default::default()
    };
    let (mut in_lanes, mut vector_lanes, mut block_lanes) = (0, 0, 0);
    for seed in 0..10u64 {
        let text = legged_urdf(seed, if seed < 5 { 2 } else { 3 });
        let robot = denavit::model::urdf::parse_urdf(&text, "legged.urdf", &options)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"));
        let code = denavit::generate::robot_code(&robot, "legged", Parameterisation::File)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let nv = robot.dof();
        let (mut q, qd, qdd) = random_state(seed + 3, robot.nq());
        let (qd, qdd) = (qd[..nv].to_vec(), qdd[..nv].to_vec());
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let found = dynamics_match(seed, &text, &robot, &code, [&q, &qd, &qdd], 7);
        in_lanes += found.0;
        vector_lanes += found.1;
        block_lanes += found.2;
    }
    assert!(
        in_lanes >= 6,
        "only {in_lanes} of 10 legged robots have B in lanes: the test no longer covers them"
    );
    assert!(
        vector_lanes >= 6 && block_lanes >= 3,
        "only {vector_lanes} of τ, C q̇ and g of 10 legged robots are in lanes, {block_lanes} forward dynamics' blocks"
    );
}

/// A URDF with generic origins and axes (tests/data/urdf/generic_arm6.urdf): its dynamics are
/// generated in its axis frames (`model::axis_frames`, Khalil's frames) and match the engine in
/// the file's frames; in the file's frames its τ took some 900 instructions, in its axis frames
/// with rotations of numbers 600 (stop 44), with twists in sines and cosines 515 (stop 45).
#[test]
fn a_generic_urdf_is_generated_in_its_axis_frames() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/urdf/generic_arm6.urdf"
    );
    let text = std::fs::read_to_string(path).expect("the test robot");
    let robot = denavit::model::Robot::from_urdf_str(&text).expect("a robot");
    let code = denavit::generate::robot_code(&robot, "generic", Parameterisation::File)
        .expect("generates");
    for seed in 0..3u64 {
        let (q, qd, qdd) = random_state(seed + 11, robot.dof());
        dynamics_match(seed, &text, &robot, &code, [&q, &qd, &qdd], 0);
    }
    let tau = code
        .functions
        .iter()
        .find(|f| f.name == "inverse_dynamics")
        .expect("τ");
    let Output::Vector(ids) = &tau.output else {
        panic!("τ is a vector")
    };
    let instructions = denavit_codegen::operation_count(&code.graph, ids).instructions();
    assert!(instructions < 560, "τ in {instructions} instructions");
}
