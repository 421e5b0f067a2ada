//! The generated code of a robot on a floating base (DESIGN.md, "Floating base"): q has NQ = NV + 1
//! entries (base position, unit quaternion x y z w, joints), the velocities, accelerations and
//! torques NV (base linear and angular velocity in the base frame, joint rates; the base wrench
//! first). Functions: B (composite rigid body algorithm), g, τ and C q̇ (Newton–Euler; each the
//! cheapest of its forms, one from the base parameters), ∂τ/∂q (tangent space) and ∂τ/∂v (the
//! derivative of τ's expression graph), Y and Π, the energies and their regressors, and the whole-body quantities a
//! legged-robot controller needs: the pose and Jacobian of every leaf body in the world frame, the
//! centre of mass and its Jacobian, and the centroidal momentum matrix A_G (h_G = A_G v), all three
//! from B's first six rows. C itself is not generated for a floating base (the engine has it:
//! `dynamics::floating`): it is n² sums of n terms, 20 000 multiplications for a 30-joint
//! humanoid, where controllers use C q̇; nor is the Slotine–Li regressor, which needs it.

use super::{cheapest, flat_rows, Builder, Candidate};
use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::customised::base_parameter_bodies;
use crate::dynamics::energy::{kinetic_energy_regressor, potential_energy_regressor};
use crate::dynamics::newton_euler::{mass_matrix_crba, mass_matrix_crba_with, State};
use crate::dynamics::{inverse_dynamics, Options, Terms};
use crate::expr::{free_symbols, Expr, Symbol};
use crate::kinematics::{forward_kinematics, point_jacobian, world_from_base};
use crate::model::Robot;
use crate::named::{self, Named};
use crate::scalar::Trig;
use crate::spatial::{mat_vec, skew, Transform, M3};
use denavit_codegen::{Function, Graph, Input, NodeId, Output, RobotCode};
use rustc_hash::FxHashMap;

/// One generated function's name, rustdoc, arguments and output expressions (row-major).
struct Spec {
    name: String,
    doc: String,
    args: Vec<&'static str>,
    rows: usize,
    cols: usize,
    exprs: Vec<Expr>,
    private: bool,
    /// Returned as an `SVector` (else an `SMatrix`).
    vector: bool,
}

impl Spec {
    fn matrix(name: &str, doc: String, args: Vec<&'static str>, m: &[Vec<Expr>]) -> Spec {
        Spec {
            name: name.into(),
            doc,
            args,
            rows: m.len(),
            cols: m.first().map_or(0, Vec::len),
            exprs: flat_rows(m),
            private: false,
            vector: false,
        }
    }

    fn vector(name: &str, doc: String, args: Vec<&'static str>, v: Vec<Expr>) -> Spec {
        Spec {
            name: name.into(),
            doc,
            args,
            rows: v.len(),
            cols: 1,
            exprs: v,
            private: false,
            vector: true,
        }
    }
}

/// The floating-base robot's code, before formatting.
pub fn floating_robot_code(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<RobotCode, String> {
    let (nv, nq, o) = (robot.dof(), robot.nq(), robot.base_dof());
    let joints = robot.joint_dof();
    named::take_names();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
    let chain = robot.chain();
    // One position per joint (a mimic joint's from the one it follows).
    let joint_q = chain.joint_positions(&q[nq - joints..]);
    let trig = Expr::cos_sin(&joint_q);
    let still_joints = vec![Expr::zero(); chain.joints.len()];
    // B depends on the joints only: the state at rest.
    let rest = State {
        q: &joint_q,
        trig: &trig,
        qd: &still_joints,
        qdd: &still_joints,
        base: None,
    };
    let mass_matrix = mass_matrix_crba(&chain, &rest);
    let zero = vec![Expr::zero(); nv];
    // g, τ and C q̇ by Newton–Euler on the expressions, and on named ones.
    let named_chain = Named::chain(robot);
    let nqs = Named::all(&q);
    let velocity_terms = Terms {
        gravity: false,
        drives: false,
    };
    let two_ways = |v: &[Expr], a: &[Expr], terms: Terms| -> [Vec<Expr>; 2] {
        [
            inverse_dynamics(&chain, &q, v, a, terms),
            Named::exprs(inverse_dynamics(
                &named_chain,
                &nqs,
                &Named::all(v),
                &Named::all(a),
                terms,
            )),
        ]
    };
    let gravity = two_ways(&zero, &zero, Terms::RIGID);
    let tau = two_ways(&qd, &qdd, Terms::ALL);
    let coriolis_times_qd = two_ways(&qd, &zero, velocity_terms);
    let names = named::take_names();
    let inline = |v: &[Expr]| named::inline_single_use(v, &names);
    let [gravity, tau, coriolis_times_qd] =
        [gravity, tau, coriolis_times_qd].map(|[a, b]| [a, inline(&b)]);
    let linear = LinearModel::derive(robot, Options::default(), parameterisation)?;
    let pi: Vec<Expr> = linear.parameters_in_file_values();
    // τ, g and C q̇ also from the base parameters with their values folded in.
    let [gravity, tau, coriolis_times_qd] = super::with_base_parameter_forms(
        robot,
        &linear,
        &pi,
        [gravity, tau, coriolis_times_qd],
        true,
    );
    // B also by the composite rigid body algorithm on the base parameters' bodies.
    let (links, drives, base) = base_parameter_bodies(robot, &linear, &pi);
    let rotors: Vec<Expr> = drives.iter().map(|d| d.rotor).collect();
    let mass_matrix_base = mass_matrix_crba_with(&chain, links, Some(base), &rotors, &rest);
    let whole_body = whole_body(robot, &mass_matrix, &q[..7]);
    let energies = crate::dynamics::energy::floating_energies(robot, &mass_matrix, &q[..7], &qd);

    let mut inputs = FxHashMap::default();
    for (i, s) in robot.q().into_iter().enumerate() {
        inputs.insert(s, Input::Q(i));
    }
    for (i, (v, a)) in robot.qd().into_iter().zip(robot.qdd()).enumerate() {
        inputs.insert(v, Input::Qd(i));
        inputs.insert(a, Input::Qdd(i));
    }
    inputs.insert(Symbol::new("pi"), Input::Pi);
    let mut b = Builder {
        graph: Graph::default(),
        memo: FxHashMap::default(),
        inputs,
        lets: names,
    };
    // Of the candidates, the index and the nodes of the one generated.
    let pick = |b: &mut Builder, v: &[Vec<Expr>]| {
        let candidates = v.iter().map(|c| Candidate::scalar(b, c)).collect();
        let (k, c) = cheapest(b, candidates);
        (k, c.ids)
    };
    let (_, gravity) = pick(&mut b, &gravity);
    // ∂τ/∂q (tangent space) and ∂τ/∂v: the derivative of the form of τ that is generated (the
    // plain Newton–Euler one for the named form, whose names a derivative would take for
    // constants). It is not costed against the others' derivatives: lowering a function of
    // thousands of entries to count it takes longer than deriving the whole robot.
    let (which, tau_ids) = pick(&mut b, &tau);
    const NAMED: usize = 1;
    let differentiated = if which == NAMED { 0 } else { which };
    let dtau: Vec<NodeId> = super::outputs::tau_derivatives(robot, &tau[differentiated])
        .iter()
        .map(|e| b.node(*e))
        .collect();
    let tau = tau_ids;
    let (_, coriolis_times_qd) = pick(&mut b, &coriolis_times_qd);
    // B's upper triangle is what is computed.
    let upper = |m: &[Vec<Expr>]| -> Vec<Expr> {
        (0..nv)
            .flat_map(|i| (i..nv).map(move |j| m[i][j]))
            .collect()
    };
    let candidates = [&mass_matrix, &mass_matrix_base]
        .map(|m| Candidate::scalar(&mut b, &upper(m)))
        .into();
    let chosen_mass_matrix = match cheapest(&b, candidates).0 {
        0 => &mass_matrix,
        _ => &mass_matrix_base,
    };
    let p = pi.len();
    let mut specs = vec![
        Spec::matrix(
            "mass_matrix",
            format!("The inertia matrix B(q), {nv} × {nv}, symmetric (the base's six velocities first; computed by the\ncomposite rigid body algorithm, Featherstone ch. 6). It does not depend on the base's pose."),
            vec!["q"],
            chosen_mass_matrix,
        ),
        Spec::matrix(
            "regressor",
            format!("The regressor Y(q, v, v̇), {nv} × {p}, with τ = Y·Π for the base parameters Π\n({}).", linear.names.join(", ")),
            vec!["q", "qd", "qdd"],
            &linear.regressor,
        ),
        Spec::vector(
            "base_parameters",
            format!("The {p} base parameters Π, so that regressor(q, v, v̇)·Π = inverse_dynamics(q, v, v̇)."),
            vec![],
            pi,
        ),
        Spec::vector(
            "kinetic_energy_regressor",
            format!("The kinetic energy's regressor y_T(q, v) ({p} entries): T = y_T·Π = ½ vᵀB(q)v for the base parameters Π of\n`regressor` (energy-based identification: the power balance needs no accelerations)."),
            vec!["q", "qd"],
            kinetic_energy_regressor(robot, &linear),
        ),
        Spec::vector(
            "potential_energy_regressor",
            format!("The potential energy's regressor y_U(q) ({p} entries): U = y_U·Π + U₀ for the base parameters Π of\n`regressor`; the constant U₀ holds the standard parameters that the model does not see, so only\ndifferences of U are given."),
            vec!["q"],
            potential_energy_regressor(robot, &linear),
        ),
        Spec::matrix(
            "center_of_mass",
            "The centre of mass of the whole robot in the world frame (3 × 1).".into(),
            vec!["q"],
            &whole_body.com,
        ),
        Spec::matrix(
            "center_of_mass_jacobian",
            format!("The Jacobian of the centre of mass in the world frame, 3 × {nv}: ċ = J_c v (from the linear\nmomentum, B's first three rows, over the total mass)."),
            vec!["q"],
            &whole_body.com_jacobian,
        ),
        Spec::matrix(
            "centroidal_momentum_matrix",
            format!("The centroidal momentum matrix A_G(q), 6 × {nv}: h_G = A_G v, the linear and angular momentum about\nthe centre of mass in world-aligned axes (Orin and Goswami; Pinocchio's `ccrba`), from B's first six rows."),
            vec!["q"],
            &whole_body.centroidal,
        ),
        Spec {
            private: true,
            ..Spec::matrix(
                "__kinetic_energy",
                "T = ½ vᵀB(q)v.".into(),
                vec!["q", "qd"],
                &[vec![energies.0]],
            )
        },
        Spec {
            private: true,
            ..Spec::matrix(
                "__potential_energy",
                "U = −g₀ᵀ(m p_base + R h_base).".into(),
                vec!["q"],
                &[vec![energies.1]],
            )
        },
    ];
    let (leaves, leaf_kinematics) = leaf_kinematics(robot, &q);
    for (k, (pose, jac)) in leaf_kinematics.into_iter().enumerate() {
        let frame = &leaves[k];
        specs.push(Spec {
            private: true,
            ..Spec::matrix(
                &format!("__link_pose_{k}"),
                format!("The pose of frame `{frame}` (see `link_pose`)."),
                vec!["q"],
                &pose,
            )
        });
        specs.push(Spec {
            private: true,
            ..Spec::matrix(
                &format!("__link_jacobian_{k}"),
                format!("The Jacobian of frame `{frame}` (see `link_jacobian`)."),
                vec!["q"],
                &jac,
            )
        });
    }
    let all: Vec<Expr> = specs.iter().flat_map(|s| s.exprs.iter().copied()).collect();
    let mut functions = vec![
        Function {
            name: "gravity".into(),
            doc: "The gravity term g(q) on the left-hand side of the model: the base wrench and joint torques that hold\nthe robot still (Newton–Euler with v = v̇ = 0; gravity's direction in the base frame from the quaternion).".into(),
            args: vec!["q"],
            output: Output::Vector(gravity),
            private: false,
            lanes: None,
        },
        Function {
            name: "inverse_dynamics".into(),
            doc: "τ = B(q)v̇ + C(q, v)v + g(q) (+ joint friction): the wrench on the base (force, torque, base frame)\nthen the joint torques, by the recursive Newton–Euler algorithm (Featherstone, ch. 5).".into(),
            args: vec!["q", "qd", "qdd"],
            output: Output::Vector(tau),
            private: false,
            lanes: None,
        },
        Function {
            name: "__inverse_dynamics_derivatives".into(),
            doc: format!("[∂τ/∂q | ∂τ/∂v], {nv} × {}, ∂τ/∂q in the tangent space (q ⊕ δ, δ's translation and rotation in\nbase axes, as Pinocchio's `computeRNEADerivatives`), by differentiating Newton–Euler's expression graph.", 2 * nv),
            args: vec!["q", "qd", "qdd"],
            output: Output::Matrix { rows: nv, cols: 2 * nv, entries: dtau, symmetric: false },
            private: true,
            lanes: None,
        },
        Function {
            name: "coriolis_vector".into(),
            doc: "The Coriolis and centrifugal terms C(q, v)v, without forming C (Newton–Euler with v̇ = 0 and no\ngravity or friction).".into(),
            args: vec!["q", "qd"],
            output: Output::Vector(coriolis_times_qd),
            private: false,
            lanes: None,
        },
    ];
    for s in specs {
        let entries = s.exprs.iter().map(|e| b.node(*e)).collect();
        let output = if s.vector {
            Output::Vector(entries)
        } else {
            Output::Matrix {
                rows: s.rows,
                cols: s.cols,
                entries,
                symmetric: s.name == "mass_matrix",
            }
        };
        functions.push(Function {
            name: s.name,
            doc: s.doc,
            args: s.args,
            output,
            private: s.private,
            lanes: None,
        });
    }
    let fields: Vec<String> = free_symbols(all.into_iter().chain(names_values(&b)))
        .into_iter()
        .filter(|s| !b.inputs.contains_key(s) && !b.lets.contains_key(s))
        .map(|s| s.name().to_string())
        .collect();
    // B's sparsity for its LᵀDL factors: the base's six as a chain, the root joints below it.
    let mut parents: Vec<Option<usize>> = (0..o).map(|i| i.checked_sub(1)).collect();
    parents.extend(
        robot
            .coordinate_parents()
            .into_iter()
            .map(|p| Some(p.map_or(o - 1, |p| p + o))),
    );
    b.check_finite(&robot.name)?;
    Ok(RobotCode {
        links: leaves,
        base_parameters: p,
        struct_name: name.to_string(),
        doc: format!(
            "The `{}` robot on a floating base ({joints} joints, NQ = {nq}, NV = {nv}): model generated by denavit.",
            robot.name
        ),
        fields,
        dof: nv,
        nq,
        parents,
        graph: b.graph,
        functions,
        stats: Vec::new(),
    })
}

/// The symbols the named definitions use (their fields count too).
fn names_values(b: &Builder) -> Vec<Expr> {
    b.lets.values().copied().collect()
}

/// The centre of mass, its Jacobian and the centroidal momentum matrix, from B's first six rows
/// (the robot's momentum at the base origin in base axes: p = B_b· v).
struct WholeBody {
    com: Vec<Vec<Expr>>,
    com_jacobian: Vec<Vec<Expr>>,
    centroidal: Vec<Vec<Expr>>,
}

fn whole_body(robot: &Robot, b: &[Vec<Expr>], base_q: &[Expr]) -> WholeBody {
    let world = world_from_base(base_q);
    let mass = b[0][0];
    let inverse = mass.recip();
    // The centre of mass in base axes: c_b = h/m with h from the spatial inertia's block [h]×.
    let c_b = [b[5][1], b[3][2], b[4][0]].map(|h| h * inverse);
    let c_w = world.apply(&c_b);
    let rot: &M3<Expr> = &world.rot;
    let nv = robot.dof();
    let column = |k: usize, rows: std::ops::Range<usize>| -> [Expr; 3] {
        let r: Vec<Expr> = rows.map(|i| b[i][k]).collect();
        [r[0], r[1], r[2]]
    };
    let cx = skew(&c_b);
    let mut com_jacobian: Vec<Vec<Expr>> = (0..3).map(|_| Vec::with_capacity(nv)).collect();
    let mut centroidal: Vec<Vec<Expr>> = (0..6).map(|_| Vec::with_capacity(nv)).collect();
    for k in 0..nv {
        let l = column(k, 0..3);
        let n = column(k, 3..6);
        let l_w = mat_vec(rot, &l);
        // k_G = k_b − c_b × l_b.
        let cl = mat_vec(&cx, &l);
        let k_g = mat_vec(rot, &[n[0] - cl[0], n[1] - cl[1], n[2] - cl[2]]);
        for i in 0..3 {
            com_jacobian[i].push(l_w[i] * inverse);
            centroidal[i].push(l_w[i]);
            centroidal[3 + i].push(k_g[i]);
        }
    }
    WholeBody {
        com: c_w.iter().map(|e| vec![*e]).collect(),
        com_jacobian,
        centroidal,
    }
}

/// Rows of entries.
type Matrix = Vec<Vec<Expr>>;

/// The frames on the leaf bodies, each with its pose (4 × 4) in the world and its Jacobian
/// (6 × NV, rows [linear; angular], world axes: the frame origin's velocity and the body's angular
/// velocity), from the base's twist and the joints' base-frame Jacobian.
fn leaf_kinematics(robot: &Robot, q: &[Expr]) -> (Vec<String>, Vec<(Matrix, Matrix)>) {
    let chain = robot.chain();
    let o = robot.nq() - robot.joint_dof();
    let frames = forward_kinematics(&chain, &q[o..]);
    let world = world_from_base(&q[..o]);
    let children = chain.children();
    let leaves: Vec<&crate::model::Frame> = robot
        .frames
        .iter()
        .filter(|f| f.body.is_some_and(|b| children[b].is_empty()))
        .collect();
    let nv = robot.dof();
    let kinematics = leaves
        .iter()
        .map(|f| {
            let body = f.body.expect("on a body");
            let t: Transform<Expr> = frames.link[body].then(&f.pose);
            let w = world.then(&t);
            let mut pose: Vec<Vec<Expr>> = (0..3)
                .map(|i| vec![w.rot[i][0], w.rot[i][1], w.rot[i][2], w.pos[i]])
                .collect();
            pose.push(vec![Expr::zero(), Expr::zero(), Expr::zero(), Expr::one()]);
            let (jp, jo) = point_jacobian(&chain, &frames, body, &t.pos);
            // In base axes: linear [1, −[p]×, J_P], angular [0, 1, J_O]; then rotated to the world.
            let px = skew(&t.pos);
            let mut jac = vec![vec![Expr::zero(); nv]; 6];
            for c in 0..nv {
                let (lin, ang): ([Expr; 3], [Expr; 3]) = if c < 3 {
                    let e = unit(c);
                    (e, [Expr::zero(); 3])
                } else if c < 6 {
                    let k = c - 3;
                    ([-px[0][k], -px[1][k], -px[2][k]], unit(k))
                } else {
                    (jp[c - 6], jo[c - 6])
                };
                let (lin, ang) = (mat_vec(&world.rot, &lin), mat_vec(&world.rot, &ang));
                for i in 0..3 {
                    jac[i][c] = lin[i];
                    jac[3 + i][c] = ang[i];
                }
            }
            (pose, jac)
        })
        .collect();
    (leaves.iter().map(|f| f.name.clone()).collect(), kinematics)
}

fn unit(k: usize) -> [Expr; 3] {
    let mut e = [Expr::zero(); 3];
    e[k] = Expr::one();
    e
}
