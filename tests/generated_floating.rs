//! The generated code of a floating-base robot (tests/generated/solo12.rs, checked in, reviewed
//! like a snapshot) against the engine at random states with unit quaternions: B, C q̇, g, τ,
//! Y·Π = τ, forward dynamics, the centre of mass, the centroidal momentum (against each body's
//! momentum summed), the leaf frames' poses and velocities (J v against the forward pass), to
//! 1e-12; an 18-dof quadruped's B, whose code computes the four legs in vector lanes
//! (tests/generated/quadruped18.rs);
//! and the golden check that regenerating gives the same bytes.
#![allow(clippy::needless_range_loop)]

mod support;

mod solo12 {
    include!("generated/solo12.rs");
}

mod quadruped18 {
    include!("generated/quadruped18.rs");
}

mod floating_arm {
    include!("generated/floating_arm.rs");
}

use denavit::dynamics::crba::mass_matrix_crba;
use denavit::dynamics::newton_euler::{forward, BaseState, State};
use denavit::dynamics::{inverse_dynamics, Terms};
use denavit::kinematics::{forward_kinematics, world_from_base};
use denavit::model::urdf::{parse_urdf, UrdfOptions};
use denavit::model::Robot;
use denavit::scalar::Trig;
use nalgebra::SVector;
use solo12::{Solo, SoloLink};
use support::{rel_err, root};

const TOL: f64 = 1e-12;
const FILE: &str = "examples/urdf/solo12.urdf";

fn robot() -> Robot {
    floating_urdf(FILE)
}

/// A URDF file of the project on a floating base.
fn floating_urdf(path: &str) -> Robot {
    let text = std::fs::read_to_string(root().join(path)).expect("the URDF file");
    let options = UrdfOptions {
        floating_base: true,
        ..UrdfOptions::default()
    };
    let name = path.rsplit('/').next().unwrap_or(path);
    parse_urdf(&text, name, &options).expect("reads")
}

const QUADRUPED: &str = "tests/data/urdf/quadruped18.urdf";

/// A random state: base position in (−1, 1), a unit quaternion, angles, velocities and
/// accelerations.
fn state(seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut s = seed.wrapping_mul(0x9e3779b97f4a7c15) | 1;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        2.0 * ((s >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let mut q: Vec<f64> = (0..19).map(|_| 3.0 * r()).collect();
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    for x in &mut q[3..7] {
        *x /= norm;
    }
    let qd = (0..18).map(|_| 2.0 * r()).collect();
    let qdd = (0..18).map(|_| 2.0 * r()).collect();
    (q, qd, qdd)
}

fn v<const N: usize>(x: &[f64]) -> SVector<f64, N> {
    SVector::from_column_slice(x)
}

fn entries<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<f64> {
    m.iter().copied().collect()
}

/// B of a floating robot with 12 joints by the engine's composite rigid body algorithm, its
/// entries column by column (as nalgebra stores them).
fn engine_mass_matrix(chain: &denavit::model::instance::Instance<f64>, q: &[f64]) -> Vec<f64> {
    let trig = f64::cos_sin(&q[7..]);
    let still = vec![0.0; 12];
    let x = State {
        q: &q[7..],
        trig: &trig,
        qd: &still,
        qdd: &still,
        base: None,
    };
    let b = mass_matrix_crba(chain, &x);
    (0..18 * 18).map(|k| b[k % 18][k / 18]).collect()
}

#[test]
fn solo12_agrees_with_the_engine() {
    let robot = robot();
    let chain = robot.instance_f64(&[]).expect("numeric");
    let code = Solo;
    assert_eq!((Solo::NQ, Solo::NV, Solo::DOF), (19, 18, 18));
    for seed in 0..8 {
        let (q, qd, qdd) = state(seed);
        let (gq, gv, ga) = (v::<19>(&q), v::<18>(&qd), v::<18>(&qdd));
        let what = format!("solo12 state {seed}");
        let check = |label: &str, mine: Vec<f64>, engine: Vec<f64>| {
            let err = rel_err(&mine, &engine, 1.0);
            assert!(err < TOL, "{what}: {label} differs by {err:e}");
        };
        let zero = vec![0.0; 18];
        check(
            "B",
            entries(&code.mass_matrix(&gq)),
            engine_mass_matrix(&chain, &q),
        );
        check(
            "tau",
            entries(&code.inverse_dynamics(&gq, &gv, &ga)),
            inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL),
        );
        check(
            "g",
            entries(&code.gravity(&gq)),
            inverse_dynamics(&chain, &q, &zero, &zero, Terms::RIGID),
        );
        let velocity = Terms {
            gravity: false,
            drives: false,
        };
        let c_qd = inverse_dynamics(&chain, &q, &qd, &zero, velocity);
        check(
            "C qd",
            entries(&code.coriolis_vector(&gq, &gv)),
            c_qd.clone(),
        );
        let y_pi = code.regressor(&gq, &gv, &ga) * code.base_parameters();
        check(
            "Y Pi",
            entries(&y_pi),
            entries(&code.inverse_dynamics(&gq, &gv, &ga)),
        );
        let tau = code.inverse_dynamics(&gq, &gv, &ga);
        check(
            "forward dynamics",
            entries(&code.forward_dynamics(&gq, &gv, &tau)),
            qdd.clone(),
        );
        whole_body(&robot, &code, &q, &qd, &what);
    }
}

/// The quadruped's legs are alike: its B is computed for the four legs at once, one leg a vector
/// lane (`generate::alike`): its generated code against the composite rigid body algorithm, and
/// τ beside it.
#[test]
fn quadruped18_mass_matrix_in_lanes_agrees_with_the_engine() {
    let text =
        std::fs::read_to_string(root().join("tests/generated/quadruped18.rs")).expect("golden");
    let doc = text
        .split("pub fn mass_matrix(")
        .next()
        .and_then(|before| before.rsplit("/// Operations:").next())
        .expect("mass_matrix's rustdoc");
    assert!(
        doc.contains("4-lane vector operations"),
        "B is no longer computed in lanes: this test no longer covers them ({doc})"
    );
    let robot = floating_urdf(QUADRUPED);
    let chain = robot.instance_f64(&[]).expect("numeric");
    let code = quadruped18::Quadruped18;
    for seed in 0..8 {
        let (q, qd, qdd) = state(seed);
        let (gq, gv, ga) = (v::<19>(&q), v::<18>(&qd), v::<18>(&qdd));
        let err = rel_err(
            &entries(&code.mass_matrix(&gq)),
            &engine_mass_matrix(&chain, &q),
            1.0,
        );
        assert!(err < TOL, "quadruped18 state {seed}: B differs by {err:e}");
        let err = rel_err(
            &entries(&code.inverse_dynamics(&gq, &gv, &ga)),
            &inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL),
            1.0,
        );
        assert!(
            err < TOL,
            "quadruped18 state {seed}: tau differs by {err:e}"
        );
    }
}

/// The centre of mass, the centroidal momentum and the leaf frames against the forward pass:
/// each body's velocity from Newton–Euler's recursion (q̈ = v at rest, no gravity), its momentum
/// summed about the centre of mass in world axes.
fn whole_body(robot: &Robot, code: &Solo, q: &[f64], qd: &[f64], what: &str) {
    let chain = robot.instance_f64(&[]).expect("numeric");
    let frames = forward_kinematics(&chain, &q[7..]);
    let world = world_from_base(&q[..7]);
    let trig = f64::cos_sin(&q[7..]);
    let still = vec![0.0; 12];
    let base = BaseState {
        rot: world.rot,
        v: [0.0; 3],
        w: [0.0; 3],
        dv: [qd[0], qd[1], qd[2]],
        dw: [qd[3], qd[4], qd[5]],
    };
    let velocities = forward(
        &chain,
        &State {
            q: &q[7..],
            trig: &trig,
            qd: &still,
            qdd: &qd[6..],
            base: Some(&base),
        },
        false,
    );
    // Each body: (mass, first moment, inertia at its origin), pose, (ω, v_origin) in its axes.
    let base_body = chain.base.clone().expect("floating");
    let mut bodies = vec![(
        base_body,
        world.clone(),
        ([qd[3], qd[4], qd[5]], [qd[0], qd[1], qd[2]]),
    )];
    for (i, j) in chain.joints.iter().enumerate() {
        bodies.push((
            j.link_inertia(),
            world.then(&frames.link[i]),
            (velocities[i].dw, velocities[i].a),
        ));
    }
    let total: f64 = bodies.iter().map(|(l, _, _)| l.mass).sum();
    let mut com = [0.0; 3];
    for (l, t, _) in &bodies {
        let c = t.apply(&l.first_moment.map(|h| h / l.mass));
        for k in 0..3 {
            com[k] += l.mass * c[k] / total;
        }
    }
    let err = rel_err(&entries(&code.center_of_mass(&v::<19>(q))), &com, 1.0);
    assert!(err < TOL, "{what}: centre of mass differs by {err:e}");
    let mut h = [0.0; 6];
    let mut kinetic = 0.0;
    for (l, t, (w, vo)) in &bodies {
        let cross = |a: &[f64; 3], b: &[f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let rot = |x: &[f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| (0..3).map(|k| t.rot[i][k] * x[k]).sum())
        };
        // At the body origin, body axes: l = m v + ω × h, n = I_O ω + h × v.
        let wh = cross(w, &l.first_moment);
        let lin: [f64; 3] = std::array::from_fn(|i| l.mass * vo[i] + wh[i]);
        let hv = cross(&l.first_moment, vo);
        let ang: [f64; 3] =
            std::array::from_fn(|i| (0..3).map(|k| l.inertia[i][k] * w[k]).sum::<f64>() + hv[i]);
        let (lw, aw) = (rot(&lin), rot(&ang));
        // T = ½ (v_O·l + ω·n) at the body origin.
        kinetic += 0.5 * (0..3).map(|i| vo[i] * lin[i] + w[i] * ang[i]).sum::<f64>();
        let r: [f64; 3] = std::array::from_fn(|i| t.pos[i] - com[i]);
        let rl = cross(&r, &lw);
        for i in 0..3 {
            h[i] += lw[i];
            h[3 + i] += aw[i] + rl[i];
        }
    }
    let gq = v::<19>(q);
    let g0: Vec<f64> = robot
        .gravity
        .iter()
        .map(|g| denavit::expr::constant_value(*g).expect("numeric"))
        .collect();
    let potential = -total * (0..3).map(|i| g0[i] * com[i]).sum::<f64>();
    let energies = [
        code.kinetic_energy(&gq, &v::<18>(qd)),
        code.potential_energy(&gq),
    ];
    let err = rel_err(&energies, &[kinetic, potential], 1.0);
    assert!(err < TOL, "{what}: T, U differ by {err:e}");
    // The energies' regressors: y_T·Π = T, and y_U·Π − U the same at every state (U₀, here the
    // base parameters do not lose any mass: 0).
    let pi = code.base_parameters();
    let y_t = code.kinetic_energy_regressor(&gq, &v::<18>(qd)).dot(&pi);
    let y_u = code.potential_energy_regressor(&gq).dot(&pi);
    let err = rel_err(&[y_t, y_u], &[kinetic, potential], 1.0);
    assert!(
        err < TOL,
        "{what}: y_T·Π, y_U·Π differ from T, U by {err:e}"
    );
    let h_code = code.centroidal_momentum_matrix(&gq) * v::<18>(qd);
    let err = rel_err(&entries(&h_code), &h, 1.0);
    assert!(err < TOL, "{what}: centroidal momentum differs by {err:e}");
    let cdot = code.center_of_mass_jacobian(&gq) * v::<18>(qd);
    let expected: Vec<f64> = h[..3].iter().map(|l| l / total).collect();
    let err = rel_err(&entries(&cdot), &expected, 1.0);
    assert!(err < TOL, "{what}: J_c v differs by {err:e}");
    // The leaf frames: pose, and J v = the frame origin's velocity and the body's ω in the world.
    for link in SoloLink::ALL {
        let f = robot
            .frames
            .iter()
            .find(|f| f.name == link.name())
            .expect("a frame");
        let body = f.body.expect("on a link");
        let pose = f
            .pose
            .map(&mut |e| denavit::expr::constant_value(*e).expect("numeric"));
        let t = world.then(&frames.link[body]).then(&pose);
        let mut expected: Vec<f64> = Vec::new();
        for i in 0..4 {
            for j in 0..4 {
                expected.push(match (i, j) {
                    (3, 3) => 1.0,
                    (3, _) => 0.0,
                    (_, 3) => t.pos[i],
                    _ => t.rot[i][j],
                });
            }
        }
        let mine: Vec<f64> = code
            .link_pose(&gq, link)
            .transpose()
            .iter()
            .copied()
            .collect();
        let err = rel_err(&mine, &expected, 1.0);
        assert!(
            err < TOL,
            "{what}: pose of {} differs by {err:e}",
            link.name()
        );
        let (w, vo) = (velocities[body].dw, velocities[body].a);
        let p = pose.pos;
        let vp = [
            vo[0] + w[1] * p[2] - w[2] * p[1],
            vo[1] + w[2] * p[0] - w[0] * p[2],
            vo[2] + w[0] * p[1] - w[1] * p[0],
        ];
        let r = world.then(&frames.link[body]).rot;
        let rot = |x: &[f64; 3]| -> Vec<f64> {
            (0..3)
                .map(|i| (0..3).map(|k| r[i][k] * x[k]).sum())
                .collect()
        };
        let mut twist = rot(&vp);
        twist.extend(rot(&w));
        let jv = code.link_jacobian(&gq, link) * v::<18>(qd);
        let err = rel_err(&entries(&jv), &twist, 1.0);
        assert!(
            err < TOL,
            "{what}: J v of {} differs by {err:e}",
            link.name()
        );
    }
}

/// ∂τ/∂q (tangent space) and ∂τ/∂v of the generated code against Pinocchio's
/// `computeRNEADerivatives` at the reference states (tests/data/reference/urdf/solo12.json).
#[test]
fn solo12_derivatives_agree_with_pinocchio() {
    let path = root().join("tests/data/reference/urdf/solo12.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("reference")).expect("JSON");
    let code = Solo;
    let samples = reference["samples"].as_array().expect("samples");
    assert!(samples.len() >= 10);
    for (k, s) in samples.iter().enumerate() {
        let (q, qd, qdd) = (
            support::numbers(&s["q"]),
            support::numbers(&s["qd"]),
            support::numbers(&s["qdd"]),
        );
        let (dq, dqd) =
            code.inverse_dynamics_derivatives(&v::<19>(&q), &v::<18>(&qd), &v::<18>(&qdd));
        // Row-major, as the reference writes them.
        let rows = |m: &nalgebra::SMatrix<f64, 18, 18>| entries(&m.transpose());
        for (label, mine, theirs) in [
            ("dtau_dq", rows(&dq), support::numbers(&s["dtau_dq"])),
            ("dtau_dqd", rows(&dqd), support::numbers(&s["dtau_dqd"])),
        ] {
            let err = rel_err(&mine, &theirs, 1.0);
            assert!(err < 1e-9, "solo12 sample {k}: {label} differs by {err:e}");
        }
    }
}

/// A second robot, from TOML (origins and axes; its τ is generated in the named form): τ, B and
/// the derivatives against the engine's symbolic model, ∂τ/∂q in the tangent space
/// (`dynamics::floating::tangent_jacobian`) and ∂τ/∂v by differentiation, evaluated.
#[test]
fn floating_arm_agrees_with_the_engine() {
    use denavit::dynamics::floating::tangent_jacobian;
    use denavit::dynamics::{Dynamics, Options};
    use denavit::expr::{jacobian, Evaluator};
    let robot = support::data_robot("floating_arm");
    let code = floating_arm::FloatingArm;
    let d = Dynamics::derive(&robot, Options::default());
    let dq = tangent_jacobian(&robot, &d.tau);
    let dv = jacobian(&d.tau, &robot.qd());
    for seed in 0..6 {
        let (mut q, qd, qdd) = support::random_state(90 + seed, 10);
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let (qd, qdd) = (qd[..9].to_vec(), qdd[..9].to_vec());
        let mut ev = Evaluator::new(denavit::dynamics::state_values(&robot, &q, &qd, &qdd));
        let mut rows = |m: &[Vec<denavit::expr::Expr>]| -> Vec<f64> {
            m.iter()
                .flatten()
                .map(|e| ev.eval(*e).expect("a number"))
                .collect()
        };
        let (engine_dq, engine_dv, engine_b) = (rows(&dq), rows(&dv), rows(&d.mass_matrix));
        let engine_tau = rows(std::slice::from_ref(&d.tau));
        let (engine_c, engine_g) = (
            rows(&d.coriolis_matrix),
            rows(std::slice::from_ref(&d.gravity)),
        );
        // The Slotine–Li regressor at reference rates apart from the state's: Y_r·Π = B v̇_r +
        // C v_r + g with the engine's C (the joints' Christoffel symbols and the base's Euler terms).
        let (_, qd_r, qdd_r) = support::random_state(190 + seed, 9);
        let engine_yr: Vec<f64> = (0..9)
            .map(|i| {
                engine_g[i]
                    + (0..9)
                        .map(|j| engine_b[i * 9 + j] * qdd_r[j] + engine_c[i * 9 + j] * qd_r[j])
                        .sum::<f64>()
            })
            .collect();
        let (gq, gv, ga) = (v::<10>(&q), v::<9>(&qd), v::<9>(&qdd));
        let (code_dq, code_dv) = code.inverse_dynamics_derivatives(&gq, &gv, &ga);
        let row_major = |m: &nalgebra::SMatrix<f64, 9, 9>| entries(&m.transpose());
        for (label, mine, engine) in [
            (
                "tau",
                entries(&code.inverse_dynamics(&gq, &gv, &ga)),
                engine_tau,
            ),
            ("B", row_major(&code.mass_matrix(&gq)), engine_b),
            ("dtau_dq", row_major(&code_dq), engine_dq),
            ("dtau_dqd", row_major(&code_dv), engine_dv),
            (
                "Y_r Pi",
                entries(
                    &(code.regressor_slotine_li(&gq, &gv, &v::<9>(&qd_r), &v::<9>(&qdd_r))
                        * code.base_parameters()),
                ),
                engine_yr,
            ),
        ] {
            let err = rel_err(&mine, &engine, 1.0);
            assert!(
                err < TOL,
                "floating_arm state {seed}: {label} differs by {err:e}"
            );
        }
    }
}

/// Regenerating gives the checked-in bytes.
#[test]
fn generated_file_is_up_to_date() {
    up_to_date(&robot(), "solo12.urdf", "examples/urdf", "solo12.rs");
    up_to_date(
        &floating_urdf(QUADRUPED),
        "quadruped18.urdf",
        "tests/data/urdf",
        "quadruped18.rs",
    );
    up_to_date(
        &support::data_robot("floating_arm"),
        "floating_arm.toml",
        "tests/data",
        "floating_arm.rs",
    );
}

/// tests/generated/`golden` is what `denavit generate` writes for `file` (in folder `dir`; a URDF
/// on a floating base).
fn up_to_date(robot: &Robot, file: &str, dir: &str, golden: &str) {
    let flags = if file.ends_with(".urdf") {
        " --floating-base"
    } else {
        ""
    };
    let header =
        format!("From {file}; regenerate with `denavit generate {file}{flags} -o FILE.rs`.");
    let (text, _) = denavit::generate::generate_source(
        robot,
        &denavit::generate::struct_name(&robot.name),
        denavit::dynamics::base::Parameterisation::File,
        &header,
    )
    .expect("generates");
    let path = format!("tests/generated/{golden}");
    let old = std::fs::read_to_string(root().join(&path)).unwrap_or_default();
    let up = "../".repeat(dir.split('/').count());
    assert!(
        old == text,
        "{path} is out of date: run `denavit generate {file}{flags} -o {up}{path}` from {dir} and review the diff"
    );
}
