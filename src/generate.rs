//! The robot's model as generated Rust code: which expressions each generated function computes
//! (B by the composite rigid body algorithm; C, g and τ each by the cheaper of two algorithms;
//! the base regressor, Π, the pose and the Jacobian; the further outputs in `outputs.rs`), turned
//! into denavit-codegen's graph (`builder.rs`).

use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::customised::tau_from_base_parameters;
use crate::dynamics::newton_euler::{mass_matrix_crba, State};
use crate::dynamics::{inverse_dynamics, Dynamics, Options, Terms};
use crate::expr::{free_symbols, Expr, Symbol};
use crate::kinematics::{end_effector_jacobian, forward_kinematics};
use crate::model::Robot;
use crate::named::{self, Named};
use crate::scalar::Trig;
use denavit_codegen::{
    generate_file, generate_tokens, impl_tokens, Function, Graph, Input, NodeId, Output, RobotCode,
    Stats,
};
use rustc_hash::FxHashMap;

mod builder;
mod floating;
mod lanes;
mod outputs;

use lanes::lane_candidate;

pub(crate) use builder::Builder;

/// `pr_arm` → `PrArm` (`Robot` first when the name does not start with a letter).
pub fn struct_name(robot_name: &str) -> String {
    denavit_codegen::camel_case(robot_name, "Robot")
}

/// The robot's generated code, before formatting.
pub fn robot_code(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<RobotCode, String> {
    if robot.floating.is_some() {
        return floating::floating_robot_code(robot, name, parameterisation);
    }
    let n = robot.dof();
    let options = Options::default();
    named::take_names();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let q = sym(robot.q());
    let chain = robot.chain();
    // B by the composite rigid body algorithm: far fewer operations than the Jacobian form. The
    // recursions take one position and rate per joint (a mimic joint's from the one it follows).
    let joint_q = chain.joint_positions(&q);
    let trig = Expr::cos_sin(&joint_q);
    let still = vec![Expr::zero(); chain.joints.len()];
    let mass_matrix = mass_matrix_crba(
        &chain,
        &State {
            q: &joint_q,
            trig: &trig,
            qd: &still,
            qdd: &still,
            base: None,
        },
    );
    let derivatives: Vec<Vec<Vec<Expr>>> = robot
        .q()
        .into_iter()
        .map(|qk| {
            let mut d = crate::expr::Derivative::new(qk);
            mass_matrix
                .iter()
                .map(|r| r.iter().map(|e| d.of(*e)).collect())
                .collect()
        })
        .collect();
    let zero = vec![Expr::zero(); n];
    let qd = sym(robot.qd());
    // C three ways, g and τ two ways each; the one with the fewest instructions is generated (see
    // `cheapest`). C from ∂B/∂q_k with q̇ folded in, and by the recursive algorithm with its
    // carried quantities named.
    let joint_qd = chain.joint_rates(&qd);
    let moving = State {
        q: &joint_q,
        trig: &trig,
        qd: &joint_qd,
        qdd: &still,
        base: None,
    };
    let bind = |e: &Expr| named::bind(*e);
    let coriolis = [
        crate::dynamics::lagrange::coriolis_from_derivatives(&derivatives, &qd),
        crate::dynamics::coriolis::coriolis_matrix_with(&chain, &moving, &bind),
    ];
    // The recursion again with its pairs carried four wrenches at a time in vector lanes.
    let coriolis_lanes = crate::dynamics::coriolis_lanes::coriolis_lanes(&chain, &moving, &bind);
    // Newton–Euler on the expressions, and on named ones (each force and velocity sum once).
    let named_chain = Named::chain(robot);
    let (nq, nzero) = (Named::all(&q), Named::all(&zero));
    let gravity = [
        inverse_dynamics(&chain, &q, &zero, &zero, Terms::RIGID),
        Named::exprs(inverse_dynamics(
            &named_chain,
            &nq,
            &nzero,
            &nzero,
            Terms::RIGID,
        )),
    ];
    let qdd = sym(robot.qdd());
    let tau = [
        Dynamics::tau_newton_euler(robot, options),
        Named::exprs(inverse_dynamics(
            &named_chain,
            &nq,
            &Named::all(&qd),
            &Named::all(&qdd),
            Terms::ALL,
        )),
    ];
    // C(q, q̇)q̇ without C: Newton–Euler with q̈ = 0 and no gravity, friction or rotor.
    let velocity_terms = Terms {
        gravity: false,
        drives: false,
    };
    let coriolis_times_qd = [
        inverse_dynamics(&chain, &q, &qd, &zero, velocity_terms),
        Named::exprs(inverse_dynamics(
            &named_chain,
            &nq,
            &Named::all(&qd),
            &nzero,
            velocity_terms,
        )),
    ];
    let dtau = outputs::tau_derivatives(robot, &tau[0]);
    // Names used once are put back where they are used (their sums then cancel exactly).
    let names = named::take_names();
    let coriolis = coriolis.map(|c| flat_rows(&c));
    let inline = |v: &[Expr]| named::inline_single_use(v, &names);
    let coriolis = [coriolis[0].clone(), inline(&coriolis[1])];
    // ∂τ/∂q̇ also as 2C + F_v with either scalar form of C.
    let dtau_with_c = coriolis
        .clone()
        .map(|c| outputs::tau_derivatives_with_coriolis(robot, &tau[0], &c));
    let coriolis_lanes =
        coriolis_lanes.map(|(scalar, program)| lane_candidate(scalar, program, &inline));
    let gravity = [gravity[0].clone(), inline(&gravity[1])];
    let tau = [tau[0].clone(), inline(&tau[1])];
    let coriolis_times_qd = [coriolis_times_qd[0].clone(), inline(&coriolis_times_qd[1])];
    let linear = LinearModel::derive(robot, options, parameterisation)?;
    let slotine_li = crate::dynamics::slotine_li::slotine_li_regressor(robot, &linear, options);
    let kinetic_regressor = crate::dynamics::energy::kinetic_energy_regressor(robot, &linear);
    let potential_regressor = crate::dynamics::energy::potential_energy_regressor(robot, &linear);
    let pi: Vec<Expr> = linear.parameters_in_file_values();
    // τ and g also from the base parameters with their values folded in (Khalil's customised
    // Newton–Euler: the regrouped parameters are zero, so their products vanish). Not C q̇: its
    // form on the base bodies had fewer operations and ran 3–8 % slower on the Panda and UR5.
    let [gravity, tau, coriolis_times_qd] = with_base_parameter_forms(
        robot,
        &linear,
        &pi,
        [gravity, tau, coriolis_times_qd],
        false,
    );
    let frames = forward_kinematics(&chain, &q);
    let ee = frames.end_effector();
    let mut pose: Vec<Expr> = Vec::with_capacity(16);
    for i in 0..3 {
        pose.extend(ee.rot[i].iter().copied());
        pose.push(ee.pos[i]);
    }
    pose.extend([Expr::zero(), Expr::zero(), Expr::zero(), Expr::one()]);
    let (leaves, leaf_kinematics) = outputs::leaf_kinematics(robot, &chain, &frames);
    let (kinetic, potential) =
        crate::dynamics::energy::energies(&chain, &frames, &mass_matrix, &qd);
    let jac = end_effector_jacobian(&chain, &frames);
    let jacobian: Vec<Expr> = (0..6)
        .flat_map(|r| jac.iter().map(move |col| col[r]))
        .collect();

    let mut inputs = FxHashMap::default();
    for (i, j) in robot.free_joints().enumerate() {
        inputs.insert(j.q, Input::Q(i));
        inputs.insert(j.qd, Input::Qd(i));
        inputs.insert(j.qdd, Input::Qdd(i));
    }
    for (i, (r, rr)) in robot.qd_ref().into_iter().zip(robot.qdd_ref()).enumerate() {
        inputs.insert(r, Input::QdRef(i));
        inputs.insert(rr, Input::QddRef(i));
    }
    inputs.insert(Symbol::new("pi"), Input::Pi);
    // τ from the base parameters, an argument: the customised Newton–Euler algorithm.
    let base_symbols: Vec<Expr> = (0..linear.parameters.len())
        .map(|k| {
            let s = Symbol::new(&format!("pi[{k}]"));
            inputs.insert(s, Input::BaseParameter(k));
            Expr::symbol(s)
        })
        .collect();
    let tau_base = tau_from_base_parameters(robot, &linear, &base_symbols, options);
    let all: Vec<Expr> = mass_matrix
        .iter()
        .flatten()
        .chain(coriolis.iter().flatten())
        .chain(gravity.iter().flatten())
        .chain(tau.iter().flatten())
        .chain(coriolis_times_qd.iter().flatten())
        .chain(&dtau)
        .chain(names.values())
        .chain(&tau_base)
        .chain(linear.regressor.iter().flatten())
        .chain(slotine_li.iter().flatten())
        .chain(&kinetic_regressor)
        .chain(&potential_regressor)
        .chain(&pi)
        .chain(&pose)
        .chain(&jacobian)
        .chain(leaf_kinematics.iter().flat_map(|(p, j)| p.iter().chain(j)))
        .chain([&kinetic, &potential])
        .copied()
        .collect();
    let fields: Vec<String> = free_symbols(all)
        .into_iter()
        .filter(|s| !inputs.contains_key(s) && !names.contains_key(s))
        .map(|s| s.name().to_string())
        .collect();
    let mut b = Builder {
        graph: Graph::default(),
        memo: FxHashMap::default(),
        inputs,
        lets: names,
    };
    let mut candidates: Vec<Candidate> = coriolis
        .iter()
        .map(|c| Candidate::scalar(&mut b, c))
        .collect();
    if let Some(l) = &coriolis_lanes {
        candidates.push(l.nodes(&mut b, n));
    }
    let (
        which,
        Candidate {
            ids: coriolis,
            lanes: coriolis_vector,
        },
    ) = cheapest(&b, candidates);
    let coriolis_doc = match which {
        0 => "The Coriolis and centrifugal matrix C(q, q̇), n × n, from the Christoffel symbols of B:\nC = ½(Ḃ + P − Pᵀ), Ḃ_ij = Σ_k ∂b_ij/∂q_k q̇_k, P_ij = Σ_k ∂b_ik/∂q_j q̇_k (B by the composite rigid body algorithm).",
        _ => "The Coriolis and centrifugal matrix C(q, q̇), n × n, of the Christoffel symbols of B:\nc_ij = Σ_k ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k (computed by the recursive algorithm of Echeandía and Wensing, 2021, in joint frames",
    };
    let coriolis_doc = match which {
        0 => coriolis_doc.to_string(),
        1 => format!("{coriolis_doc})."),
        _ => format!("{coriolis_doc},\nthe wrenches carried from joint to joint four at a time in 4-lane vectors: one AVX register where the target has AVX and FMA,\ntwo SSE2 registers on other x86-64, a [f64; 4] elsewhere)."),
    };
    let scalar_candidates = |b: &mut Builder, v: &[Vec<Expr>]| -> Vec<Candidate> {
        v.iter().map(|c| Candidate::scalar(b, c)).collect()
    };
    // The third candidate of each is the form on the base parameters' bodies.
    let on_base_bodies = |which: usize| {
        match which {
        2 => "\nHere on the bodies of the base parameters, their values folded in (Khalil's customised Newton–Euler\nalgorithm: the regrouped parameters are zero, so their products are never formed).",
        _ => "",
    }
    };
    let candidates = scalar_candidates(&mut b, &gravity);
    let (which, Candidate { ids: gravity, .. }) = cheapest(&b, candidates);
    let gravity_doc = format!("The gravity torques g(q) on the left-hand side of the model: g_i = −Σ_j m_j g₀ᵀ J_P,i^(l_j)\n(computed by Newton–Euler with q̇ = q̈ = 0).{}", on_base_bodies(which));
    let candidates = scalar_candidates(&mut b, &tau);
    let (which, Candidate { ids: tau, .. }) = cheapest(&b, candidates);
    let tau_doc = format!("The joint torques τ = B(q)q̈ + C(q, q̇)q̇ + F_v q̇ + F_c sgn(q̇) + g(q), by the recursive\nNewton–Euler algorithm (Featherstone, Rigid Body Dynamics Algorithms, ch. 5).{}", on_base_bodies(which));
    let candidates = scalar_candidates(&mut b, &coriolis_times_qd);
    let (
        which,
        Candidate {
            ids: coriolis_times_qd,
            ..
        },
    ) = cheapest(&b, candidates);
    let coriolis_vector_doc = format!("The Coriolis and centrifugal torques C(q, q̇)q̇, without forming C (by Newton–Euler with q̈ = 0\nand no gravity, friction or rotor).{}", on_base_bodies(which));
    let mut candidates = vec![Candidate::scalar(&mut b, &dtau)];
    candidates.extend(dtau_with_c.iter().map(|d| Candidate::scalar(&mut b, d)));
    let (dtau_which, Candidate { ids: dtau, .. }) = cheapest(&b, candidates);
    let dtau_doc = match dtau_which {
        0 => "by differentiation of the Newton–Euler expression graph",
        _ => "∂τ/∂q by differentiation of the Newton–Euler expression graph, ∂τ/∂q̇ = 2C(q, q̇) + F_v (C of the Christoffel symbols)",
    };
    let mut ids = |v: &[Expr]| -> Vec<NodeId> { v.iter().map(|e| b.node(*e)).collect() };
    let p = pi.len();
    let coriolis_function = Function {
        name: "coriolis_matrix".into(),
        doc: coriolis_doc,
        args: vec!["q", "qd"],
        output: Output::Matrix {
            rows: n,
            cols: n,
            entries: coriolis,
            symmetric: false,
        },
        private: false,
        lanes: coriolis_vector,
    };
    let functions = vec![
        Function {
            name: "mass_matrix".into(),
            doc: format!("The inertia matrix B(q), {n} × {n}, symmetric: B(q) = Σ_i m_i J_P^(l_i)ᵀ J_P^(l_i) + J_O^(l_i)ᵀ R_i I_i R_iᵀ J_O^(l_i),\nplus gear²·I_m on b_ii (computed by the composite rigid body algorithm, Featherstone ch. 6)."),
            args: vec!["q"],
            output: Output::Matrix { rows: n, cols: n, entries: ids(&flat_rows(&mass_matrix)), symmetric: true },
            private: false,
            lanes: None,
        },
        Function {
            name: "gravity".into(),
            doc: gravity_doc,
            args: vec!["q"],
            output: Output::Vector(gravity),
            private: false,
            lanes: None,
        },
        Function {
            name: "inverse_dynamics".into(),
            doc: tau_doc,
            args: vec!["q", "qd", "qdd"],
            output: Output::Vector(tau),
            private: false,
            lanes: None,
        },
        Function {
            name: "inverse_dynamics_base".into(),
            doc: format!("The joint torques τ = Y(q, q̇, q̈)·Π from base parameters Π (such as identified ones, {p} of them),\nby the customised Newton–Euler algorithm (Khalil and Kleinfinger): each base column's standard\nparameter carries its base parameters and the regrouped ones are zero."),
            args: vec!["pi", "q", "qd", "qdd"],
            output: Output::Vector(ids(&tau_base)),
            private: false,
            lanes: None,
        },
        Function {
            name: "regressor".into(),
            doc: format!("The regressor Y(q, q̇, q̈), {n} × {p}, with τ = Y·Π for the base parameters Π\n({}).", linear.names.join(", ")),
            args: vec!["q", "qd", "qdd"],
            output: Output::Matrix { rows: n, cols: p, entries: ids(&flat_rows(&linear.regressor)), symmetric: false },
            private: false,
            lanes: None,
        },
        Function {
            name: "base_parameters".into(),
            doc: format!("The {p} base parameters Π, so that regressor(q, q̇, q̈)·Π = inverse_dynamics(q, q̇, q̈)."),
            args: vec![],
            output: Output::Vector(ids(&pi)),
            private: false,
            lanes: None,
        },
        Function {
            name: "end_effector_pose".into(),
            doc: "The end-effector pose: the homogeneous transform base_from_end_effector (4 × 4).".into(),
            args: vec!["q"],
            output: Output::Matrix { rows: 4, cols: 4, entries: ids(&pose), symmetric: false },
            private: false,
            lanes: None,
        },
        Function {
            name: "jacobian".into(),
            doc: format!("The end-effector geometric Jacobian in the base frame, 6 × {n}, rows [linear; angular]."),
            args: vec!["q"],
            output: Output::Matrix { rows: 6, cols: n, entries: ids(&jacobian), symmetric: false },
            private: false,
            lanes: None,
        },
        coriolis_function,
        Function {
            name: "__inverse_dynamics_derivatives".into(),
            doc: format!("[∂τ/∂q | ∂τ/∂q̇], {n} × {}, {dtau_doc}.", 2 * n),
            args: vec!["q", "qd", "qdd"],
            output: Output::Matrix { rows: n, cols: 2 * n, entries: dtau, symmetric: false },
            private: true,
            lanes: None,
        },
        Function {
            name: "coriolis_vector".into(),
            doc: coriolis_vector_doc,
            args: vec!["q", "qd"],
            output: Output::Vector(coriolis_times_qd),
            private: false,
            lanes: None,
        },
        Function {
            name: "regressor_slotine_li".into(),
            doc: format!("The Slotine–Li regressor Y_r(q, q̇, q̇_r, q̈_r), {n} × {p}, with Y_r·Π = B(q)q̈_r + C(q, q̇)q̇_r + g(q) + friction(q̇)\nfor the base parameters Π of `regressor` (C of the Christoffel symbols, so that Ḃ − 2C is skew:\nthe adaptive law τ = Y_r·Π̂ − K_D s, dΠ̂/dt = −Γ Y_rᵀ s with s = q̇ − q̇_r is stable). Y_r(q, q̇, q̇, q̈) = Y(q, q̇, q̈)."),
            args: vec!["q", "qd", "qd_r", "qdd_r"],
            output: Output::Matrix { rows: n, cols: p, entries: ids(&flat_rows(&slotine_li)), symmetric: false },
            private: false,
            lanes: None,
        },
        Function {
            name: "kinetic_energy_regressor".into(),
            doc: format!("The kinetic energy's regressor y_T(q, q̇) ({p} entries): T = y_T·Π = ½ q̇ᵀB(q)q̇ for the base parameters Π of\n`regressor` (energy-based identification: the power balance needs no accelerations)."),
            args: vec!["q", "qd"],
            output: Output::Vector(ids(&kinetic_regressor)),
            private: false,
            lanes: None,
        },
        Function {
            name: "potential_energy_regressor".into(),
            doc: format!("The potential energy's regressor y_U(q) ({p} entries): U = y_U·Π + U₀ for the base parameters Π of\n`regressor`, with g(q) = ∂(y_U·Π)/∂q; the constant U₀ holds the standard parameters that the\nmodel does not see (a link's height on a vertical first axis), so only differences of U are given."),
            args: vec!["q"],
            output: Output::Vector(ids(&potential_regressor)),
            private: false,
            lanes: None,
        },
    ];
    let mut functions = functions;
    for (name, doc, args, e) in [
        (
            "__kinetic_energy",
            "T = ½ q̇ᵀB(q)q̇.",
            vec!["q", "qd"],
            kinetic,
        ),
        (
            "__potential_energy",
            "U = −Σ_i m_i g₀ᵀ p_ci.",
            vec!["q"],
            potential,
        ),
    ] {
        functions.push(Function {
            name: name.into(),
            doc: doc.into(),
            args,
            output: Output::Vector(ids(&[e])),
            private: true,
            lanes: None,
        });
    }
    for (k, (pose, jac)) in leaf_kinematics.iter().enumerate() {
        functions.push(Function {
            name: format!("__link_pose_{k}"),
            doc: format!("The pose of frame `{}` (see `link_pose`).", leaves[k].name),
            args: vec!["q"],
            output: Output::Matrix {
                rows: 4,
                cols: 4,
                entries: ids(pose),
                symmetric: false,
            },
            private: true,
            lanes: None,
        });
        functions.push(Function {
            name: format!("__link_jacobian_{k}"),
            doc: format!(
                "The Jacobian of frame `{}` (see `link_jacobian`).",
                leaves[k].name
            ),
            args: vec!["q"],
            output: Output::Matrix {
                rows: 6,
                cols: n,
                entries: ids(jac),
                symmetric: false,
            },
            private: true,
            lanes: None,
        });
    }
    b.check_finite(&robot.name)?;
    Ok(RobotCode {
        links: leaves.iter().map(|f| f.name.clone()).collect(),
        base_parameters: p,
        struct_name: name.to_string(),
        doc: format!(
            "The `{}` robot ({}): model generated by denavit.",
            robot.name,
            robot.size_text()
        ),
        fields,
        dof: n,
        nq: n,
        parents: robot.coordinate_parents(),
        graph: b.graph,
        functions,
        stats: Vec::new(),
    })
}

fn flat_rows(m: &[Vec<Expr>]) -> Vec<Expr> {
    m.iter().flatten().copied().collect()
}

/// One way to compute an output: its nodes, and vector code adding to them.
struct Candidate {
    ids: Vec<NodeId>,
    lanes: Option<denavit_codegen::Lanes>,
}

impl Candidate {
    fn scalar(b: &mut Builder, exprs: &[Expr]) -> Candidate {
        Candidate {
            ids: exprs.iter().map(|e| b.node(*e)).collect(),
            lanes: None,
        }
    }

    /// Roughly its instructions as emitted (`Stats::instructions`).
    fn cost(&self, b: &Builder) -> usize {
        match &self.lanes {
            None => denavit_codegen::operation_count(&b.graph, &self.ids),
            Some(l) => denavit_codegen::operation_count_with_lanes(&b.graph, &self.ids, l),
        }
        .instructions()
    }
}

/// g, τ and (with `coriolis_vector`) C q̇, each with a third candidate: the same quantity from
/// the base parameters Π (numeric values folded in), by Khalil's customised Newton–Euler
/// algorithm; C q̇ so only for a robot without friction (the customised pass has the drives'
/// terms in it).
fn with_base_parameter_forms(
    robot: &Robot,
    linear: &LinearModel,
    pi: &[Expr],
    [gravity, tau, coriolis_times_qd]: [[Vec<Expr>; 2]; 3],
    coriolis_vector: bool,
) -> [Vec<Vec<Expr>>; 3] {
    let options = Options::default();
    let tau_base = tau_from_base_parameters(robot, linear, pi, options);
    let zero = |symbols: Vec<Symbol>| symbols.into_iter().map(|s| (s, Expr::zero()));
    let mut at_rest =
        crate::expr::Substitution::new(zero(robot.qd()).chain(zero(robot.qdd())).collect());
    let gravity_base = tau_base.iter().map(|e| at_rest.apply(*e)).collect();
    let mut unaccelerated = crate::expr::Substitution::new(zero(robot.qdd()).collect());
    let mut coriolis_times_qd = coriolis_times_qd.to_vec();
    if coriolis_vector && robot.joints.iter().all(|j| j.friction.is_none()) {
        let mut still = robot.clone();
        still.gravity = [Expr::zero(); 3];
        let from_base = tau_from_base_parameters(&still, linear, pi, options);
        coriolis_times_qd.push(from_base.iter().map(|e| unaccelerated.apply(*e)).collect());
    }
    let [mut gravity, mut tau] = [gravity, tau].map(|v| v.to_vec());
    gravity.push(gravity_base);
    tau.push(tau_base);
    [gravity, tau, coriolis_times_qd]
}

/// Of candidates for one output, the index and the one with the fewest instructions as emitted
/// (the first of equals): different algorithms for the same quantity win on different robots
/// (the recursive Coriolis matrix on long arms, the closed form on short ones).
fn cheapest(b: &Builder, candidates: Vec<Candidate>) -> (usize, Candidate) {
    let mut best: Option<(usize, usize, Candidate)> = None;
    for (k, c) in candidates.into_iter().enumerate() {
        let cost = c.cost(b);
        if best.as_ref().is_none_or(|(o, _, _)| cost < *o) {
            best = Some((cost, k, c));
        }
    }
    let (_, k, c) = best.expect("candidates");
    (k, c)
}

/// The generated file's text and each function's operation counts.
pub fn generate_source(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
    header: &str,
) -> Result<(String, Vec<(String, Stats)>), String> {
    let mut code = robot_code(robot, name, parameterisation)?;
    let text = generate_file(&mut code, header)?;
    Ok((text, code.stats))
}

/// The struct and impl as tokens, as the proc macro emits them.
pub fn generate_robot_tokens(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<proc_macro2::TokenStream, String> {
    let mut code = robot_code(robot, name, parameterisation)?;
    Ok(generate_tokens(&mut code))
}

/// The impl alone, for a struct the user wrote, with the fields it reads (the model's free
/// symbols, sorted by name): the proc macro's inline form.
pub fn generate_impl_tokens(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<(proc_macro2::TokenStream, Vec<String>), String> {
    let mut code = robot_code(robot, name, parameterisation)?;
    Ok((impl_tokens(&mut code), code.fields.clone()))
}
