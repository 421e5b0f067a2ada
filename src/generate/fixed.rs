//! The generated code of a robot on a fixed base: the expressions of each function (B by the
//! composite rigid body algorithm; C three ways, g, τ, C q̇, ∂τ and forward dynamics' B with the
//! bias τ(q, q̇, 0) several ways each, the cheapest generated), then the table of functions with
//! their rustdoc (`spec.rs`).

mod functions;

use super::lanes::{lane_candidate, LaneCandidate};
use super::methods;
use super::outputs::{self, FrameKinematics};
use super::spec::{lower_all, Planned};
use super::{flat_rows, symbols, with_base_parameter_forms, Builder, GenerateError, PI};
use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::base_newton_euler::base_parameter_bodies;
use crate::dynamics::base_newton_euler::tau_from_base_parameters;
use crate::dynamics::coriolis::{coriolis_matrix_on, coriolis_matrix_with};
use crate::dynamics::crba::{mass_matrix_crba, mass_matrix_crba_with};
use crate::dynamics::lanes::LaneForm;
use crate::dynamics::newton_euler::State;
use crate::dynamics::rnea_derivatives::{tau_derivatives_in_lanes, tau_position_derivatives_with};
use crate::dynamics::{inverse_dynamics, Dynamics, Options, Terms};
use crate::expr::{free_symbols, Expr, Symbol};
use crate::intermediates::{self, Named};
use crate::kinematics::{end_effector_jacobian, forward_kinematics};
use crate::model::instance::{Drive, Instance};
use crate::model::{Frame, Robot};
use crate::scalar::Trig;
use crate::spatial::LinkInertia;
use denavit_codegen::{Graph, Input, RobotCode};
use functions::{choose, table};
use proc_macro2::TokenStream;
use rustc_hash::FxHashMap;

/// The fixed-base robot's code, before formatting.
pub(super) fn robot_code(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<RobotCode, GenerateError> {
    let n = robot.dof();
    intermediates::take_names();
    let q = symbols(robot.q());
    let chain = robot.instance();
    let options = Options::default();
    let linear = LinearModel::derive(robot, options, parameterisation)?;
    let pi: Vec<Expr> = linear.parameters_in_file_values();
    let (on_base, drives, _) = base_parameter_bodies(robot, &linear, &pi);
    let forms = dynamics_forms(robot, &chain, &q, (&on_base, &drives));
    // τ and g also from the base parameters with their values folded in (Khalil's customised
    // Newton–Euler: the regrouped parameters are zero, so their products vanish). Not C q̇: its
    // form on the base bodies had fewer operations and ran 3–8 % slower on the Panda and UR5.
    let [gravity, tau, coriolis_times_qd, bias] = with_base_parameter_forms(
        robot,
        &linear,
        &pi,
        [
            forms.gravity.clone(),
            forms.tau.clone(),
            forms.coriolis_times_qd.clone(),
            forms.bias.clone().try_into().expect("two forms"),
        ],
        false,
    );
    // ∂τ also from τ on the base parameters (fewer products to differentiate).
    let mut forms = DynamicsForms { bias, ..forms };
    let tau_on_base = tau.last().expect("the base parameters' τ");
    let dq_on_base = crate::expr::jacobian(tau_on_base, &robot.q());
    forms.dtau.push((
        "by differentiation of τ on the base parameters (their values folded in)",
        outputs::tau_derivatives(robot, tau_on_base),
    ));
    for c in &forms.coriolis {
        forms.dtau.push((
            "∂τ/∂q by differentiation of τ on the base parameters (their values folded in), ∂τ/∂q̇ = 2C(q, q̇) + F_v (C of the Christoffel symbols)",
            outputs::tau_derivatives_with_coriolis(robot, &dq_on_base, c),
        ));
    }
    let kinematics = kinematics(robot, &chain, &q, &forms.mass_matrix);
    let (inputs, base_symbols) = inputs(robot, &linear);
    // τ from the base parameters, an argument: the customised Newton–Euler algorithm.
    let tau_base = tau_from_base_parameters(robot, &linear, &base_symbols, options);
    let mut b = Builder {
        graph: Graph::default(),
        memo: FxHashMap::default(),
        inputs,
        lets: forms.names.clone(),
    };
    // ∂τ with the alike subtrees of the root (a hand's fingers) four at a time in lanes.
    let joints = [symbols(robot.qd()), symbols(robot.qdd())].map(|x| chain.joint_rates(&x));
    let joint_q = chain.joint_positions(&q);
    forms.dtau_alike = super::alike::tau_derivatives_in_lanes(
        &mut b,
        &chain,
        [&joint_q, &joints[0], &joints[1]],
        n,
    );
    let chosen = choose(&mut b, &forms, [&gravity, &tau, &coriolis_times_qd], n);
    let table = table(robot, &forms, &linear, pi, tau_base, &kinematics, chosen);
    // The struct's fields: every symbol of every candidate that is not an input or a name.
    let all: Vec<Expr> = forms
        .candidates()
        .chain(
            [&gravity, &tau, &coriolis_times_qd]
                .into_iter()
                .flatten()
                .flatten(),
        )
        .chain(forms.names.values())
        .chain(table.iter().flat_map(|p| match p {
            Planned::Spec(s) => s.exprs.as_slice(),
            Planned::Chosen(_) => &[],
        }))
        .copied()
        .collect();
    let fields: Vec<String> = free_symbols(all)
        .into_iter()
        .filter(|s| !b.inputs.contains_key(s) && !b.lets.contains_key(s))
        .map(|s| s.name().to_string())
        .collect();
    let functions = lower_all(table, &mut b);
    b.check_finite(&robot.name)?;
    let mut code = RobotCode {
        base_parameters: linear.parameters.len(),
        argument_lengths: vec![("q", n), ("pi", linear.parameters.len())],
        struct_name: name.to_string(),
        doc: format!(
            "The `{}` robot ({}): model generated by denavit.",
            robot.name,
            robot.size_text()
        ),
        fields,
        dof: n,
        nq: n,
        branches: super::branches(robot),
        graph: b.graph,
        functions,
        items: TokenStream::new(),
        methods: TokenStream::new(),
        stats: Vec::new(),
    };
    let links: Vec<String> = kinematics.leaves.iter().map(|f| f.name.clone()).collect();
    methods::attach(&mut code, &links, &robot.coordinate_parents());
    Ok(code)
}

/// The candidate forms of the dynamics, named sums put back where they are used once.
struct DynamicsForms {
    /// B by the composite rigid body algorithm, on the links and on the base parameters' bodies.
    mass_matrix: Vec<Vec<Expr>>,
    mass_matrix_on_base: Vec<Vec<Expr>>,
    /// C row-major: from ∂B/∂q_k with q̇ folded in, and by the recursive algorithm.
    coriolis: [Vec<Expr>; 2],
    /// The recursion with its pairs carried four wrenches at a time in vector lanes.
    coriolis_lanes: Option<LaneCandidate>,
    /// g, τ and C q̇ by Newton–Euler on the expressions, and on named ones.
    gravity: [Vec<Expr>; 2],
    tau: [Vec<Expr>; 2],
    coriolis_times_qd: [Vec<Expr>; 2],
    /// [∂τ/∂q | ∂τ/∂q̇], row-major, each with how it was made; and in vector lanes.
    dtau: Vec<(&'static str, Vec<Expr>)>,
    dtau_lanes: Vec<(&'static str, LaneCandidate)>,
    /// ∂τ with alike subtrees in lanes, on the builder's graph (`robot_code` sets it).
    dtau_alike: Option<(Vec<Expr>, denavit_codegen::Lanes)>,
    /// τ(q, q̇, 0), the bias of forward dynamics, by Newton–Euler on the expressions and on named
    /// ones (`robot_code` adds the form on the base parameters).
    bias: Vec<Vec<Expr>>,
    /// The names the named forms use.
    names: FxHashMap<Symbol, Expr>,
}

impl DynamicsForms {
    /// Every expression of every candidate but the lane forms'.
    fn candidates(&self) -> impl Iterator<Item = &Expr> {
        self.mass_matrix
            .iter()
            .chain(&self.mass_matrix_on_base)
            .flatten()
            .chain(self.coriolis.iter().flatten())
            .chain(self.dtau.iter().flat_map(|(_, d)| d))
            .chain(self.bias.iter().flatten())
    }
}

/// The dynamics' candidate forms. The recursions take one position and rate per joint (a mimic
/// joint's from the one it follows).
/// `on_base`: Khalil's customised bodies and drives on the base parameters, for the algorithms
/// that take bodies.
fn dynamics_forms(
    robot: &Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    (on_base, on_base_drives): (&[LinkInertia<Expr>], &[Drive<Expr>]),
) -> DynamicsForms {
    let joint_q = chain.joint_positions(q);
    let trig = Expr::cos_sin(&joint_q);
    let still = vec![Expr::zero(); chain.joints.len()];
    // B by the composite rigid body algorithm: far fewer operations than the Jacobian form.
    let at_rest = State {
        q: &joint_q,
        trig: &trig,
        qd: &still,
        qdd: &still,
        base: None,
    };
    let mass_matrix = mass_matrix_crba(chain, &at_rest);
    let rotors: Vec<Expr> = on_base_drives.iter().map(|d| d.rotor).collect();
    let mass_matrix_on_base =
        mass_matrix_crba_with(chain, on_base.to_vec(), None, &rotors, &at_rest);
    let derivatives = mass_matrix_derivatives(robot, &mass_matrix);
    let qd = symbols(robot.qd());
    let joint_qd = chain.joint_rates(&qd);
    let moving = State {
        q: &joint_q,
        trig: &trig,
        qd: &joint_qd,
        qdd: &still,
        base: None,
    };
    let bind = |e: &Expr| intermediates::bind(*e);
    let coriolis = [
        crate::dynamics::lagrange::coriolis_from_derivatives(&derivatives, &qd),
        coriolis_matrix_with(chain, &moving, &bind),
    ];
    let qdd = symbols(robot.qdd());
    let joint_qdd = chain.joint_rates(&qdd);
    let accelerating = State {
        qdd: &joint_qdd,
        ..moving
    };
    // ∂τ/∂q by the recursion, with the recursive C it shares wrenches with: on the links, and on
    // the base parameters' bodies.
    let recursive: Vec<Option<DqAndC>> = [chain.link_inertias(), on_base.to_vec()]
        .iter()
        .map(|bodies| {
            let dq = tau_position_derivatives_with(chain, bodies, &accelerating, &bind)?;
            Some((dq, coriolis_matrix_on(chain, bodies, &moving, &bind)))
        })
        .collect();
    let coriolis_lanes = crate::dynamics::coriolis_lanes::coriolis_lanes(chain, &moving, &bind);
    let [gravity, tau, coriolis_times_qd, bias] = newton_euler_forms(robot, chain, q, &qd, &qdd);
    // ∂τ with its pairs in vector lanes, on the links and on the base parameters' bodies.
    let dtau_lanes: Vec<_> = [chain.link_inertias(), on_base.to_vec()]
        .iter()
        .map(|bodies| tau_derivatives_in_lanes(chain, bodies, &accelerating, &bind))
        .collect();
    // Names used once are put back where they are used (their sums then cancel exactly).
    let names = intermediates::take_names();
    let inline = |v: &[Expr]| intermediates::inline_single_use(v, &names);
    let [c0, c1] = coriolis.map(|c| flat_rows(&c));
    let (dtau, coriolis) = dtau_forms(robot, &tau[0], recursive, [c0, c1], &inline);
    let coriolis_lanes =
        coriolis_lanes.map(|(scalar, program)| lane_candidate(scalar, program, &inline));
    let dtau_lanes = dtau_lane_forms(robot, dtau_lanes, &inline);
    let [gravity, tau, coriolis_times_qd, bias] =
        [gravity, tau, coriolis_times_qd, bias].map(|[a, b]| [a, inline(&b)]);
    DynamicsForms {
        mass_matrix,
        mass_matrix_on_base,
        coriolis,
        coriolis_lanes,
        gravity,
        tau,
        coriolis_times_qd,
        dtau,
        dtau_lanes,
        dtau_alike: None,
        bias: bias.into(),
        names,
    }
}

/// ∂τ/∂q by the recursion and the recursive C it shares wrenches with.
type DqAndC = (Vec<Vec<Expr>>, Vec<Vec<Expr>>);

/// ∂B/∂q_k for each joint k (for C of the Christoffel symbols).
fn mass_matrix_derivatives(robot: &Robot, mass_matrix: &[Vec<Expr>]) -> Vec<Vec<Vec<Expr>>> {
    robot
        .q()
        .into_iter()
        .map(|qk| {
            let mut d = crate::expr::Derivative::new(qk);
            mass_matrix
                .iter()
                .map(|r| r.iter().map(|e| d.of(*e)).collect())
                .collect()
        })
        .collect()
}

/// g, τ, C q̇ and the bias τ(q, q̇, 0) by Newton–Euler: on the expressions, and on named ones
/// (each force and velocity sum once).
fn newton_euler_forms(
    robot: &Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    qd: &[Expr],
    qdd: &[Expr],
) -> [[Vec<Expr>; 2]; 4] {
    let zero = vec![Expr::zero(); robot.dof()];
    // Newton–Euler on named expressions: each force and velocity sum once.
    let named_chain = Named::instance(robot);
    let (nq, nzero) = (Named::all(q), Named::all(&zero));
    let named = |qd: &[Expr], qdd: &[Expr], terms: Terms| {
        Named::exprs(inverse_dynamics(
            &named_chain,
            &nq,
            &Named::all(qd),
            &Named::all(qdd),
            terms,
        ))
    };
    let gravity = [
        inverse_dynamics(chain, q, &zero, &zero, Terms::RIGID),
        Named::exprs(inverse_dynamics(
            &named_chain,
            &nq,
            &nzero,
            &nzero,
            Terms::RIGID,
        )),
    ];
    let tau = [
        Dynamics::tau_newton_euler(robot, Options::default()),
        named(qd, qdd, Terms::ALL),
    ];
    // C(q, q̇)q̇ without C: Newton–Euler with q̈ = 0 and no gravity, friction or rotor.
    let velocity_terms = Terms {
        gravity: false,
        drives: false,
    };
    let coriolis_times_qd = [
        inverse_dynamics(chain, q, qd, &zero, velocity_terms),
        named(qd, &zero, velocity_terms),
    ];
    let bias = [
        inverse_dynamics(chain, q, qd, &zero, Terms::ALL),
        named(qd, &zero, Terms::ALL),
    ];
    [gravity, tau, coriolis_times_qd, bias]
}

/// How ∂τ is made by the recursion (the start of its rustdoc).
macro_rules! recursion {
    () => {
        "∂τ/∂q by the analytical recursion of Singh, Russell and Wensing (2022), ∂τ/∂q̇ = 2C(q, q̇) + F_v (C of the Christoffel symbols by the recursive algorithm, sharing its wrenches)"
    };
}

/// The candidates of ∂τ (each with how it is made) and of C: by differentiation of τ's graph,
/// with C of the Christoffel symbols (both forms of C), and by the analytical recursion on the
/// links and on the base parameters' bodies. Names used once are put back by `inline`.
#[allow(clippy::type_complexity)]
fn dtau_forms(
    robot: &Robot,
    tau: &[Expr],
    recursive: Vec<Option<DqAndC>>,
    [c0, c1]: [Vec<Expr>; 2],
    inline: &dyn Fn(&[Expr]) -> Vec<Expr>,
) -> (Vec<(&'static str, Vec<Expr>)>, [Vec<Expr>; 2]) {
    let mut dtau = vec![(
        "by differentiation of the Newton–Euler expression graph",
        outputs::tau_derivatives(robot, tau),
    )];
    let recursive: Vec<Vec<Expr>> = recursive
        .into_iter()
        .flatten()
        .map(|(dq, c)| {
            inline(&outputs::tau_derivatives_with_coriolis(
                robot,
                &dq,
                &flat_rows(&c),
            ))
        })
        .collect();
    let coriolis = [c0, inline(&c1)];
    let dq = crate::expr::jacobian(tau, &robot.q());
    dtau.extend(coriolis.iter().map(|c| {
        (
            "∂τ/∂q by differentiation of the Newton–Euler expression graph, ∂τ/∂q̇ = 2C(q, q̇) + F_v (C of the Christoffel symbols)",
            outputs::tau_derivatives_with_coriolis(robot, &dq, c),
        )
    }));
    let how = [
        recursion!(),
        concat!(recursion!(), ", both on the base parameters' bodies"),
    ];
    dtau.extend(how.into_iter().zip(recursive));
    (dtau, coriolis)
}

/// ∂τ's vector forms (`tau_derivatives_in_lanes` on the links and on the base parameters'
/// bodies), F_v added, names used once put back by `inline`.
fn dtau_lane_forms(
    robot: &Robot,
    forms: Vec<Option<LaneForm<Expr>>>,
    inline: &dyn Fn(&[Expr]) -> Vec<Expr>,
) -> Vec<(&'static str, LaneCandidate)> {
    let how = [
        concat!(recursion!(), ", the wrenches carried from joint to joint four at a time in 4-lane vectors"),
        concat!(recursion!(), ", both on the base parameters' bodies, the wrenches carried from joint to joint four at a time in 4-lane vectors"),
    ];
    how.into_iter()
        .zip(forms)
        .filter_map(|(how, form)| {
            let (scalar, program) = form?;
            let scalar = outputs::with_viscous(robot, scalar);
            Some((how, lane_candidate(scalar, program, inline)))
        })
        .collect()
}

/// The poses, Jacobians and energies.
struct Kinematics<'r> {
    /// The end effector's pose, 4 × 4 row-major, and its Jacobian, 6 × n row-major.
    pose: Vec<Expr>,
    jacobian: Vec<Expr>,
    leaves: Vec<&'r Frame>,
    leaf_kinematics: Vec<FrameKinematics>,
    kinetic: Expr,
    potential: Expr,
}

fn kinematics<'r>(
    robot: &'r Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    mass_matrix: &[Vec<Expr>],
) -> Kinematics<'r> {
    let frames = forward_kinematics(chain, q);
    let ee = frames.end_effector();
    let mut pose: Vec<Expr> = Vec::with_capacity(16);
    for i in 0..3 {
        pose.extend(ee.rot[i].iter().copied());
        pose.push(ee.pos[i]);
    }
    pose.extend([Expr::zero(), Expr::zero(), Expr::zero(), Expr::one()]);
    let (leaves, leaf_kinematics) = outputs::leaf_kinematics(robot, chain, &frames);
    let qd = symbols(robot.qd());
    let (kinetic, potential) = crate::dynamics::energy::energies(chain, &frames, mass_matrix, &qd);
    let jac = end_effector_jacobian(chain, &frames);
    let jacobian: Vec<Expr> = (0..6)
        .flat_map(|r| jac.iter().map(move |col| col[r]))
        .collect();
    Kinematics {
        pose,
        jacobian,
        leaves,
        leaf_kinematics,
        kinetic,
        potential,
    }
}

/// The generated functions' inputs: the joint variables, the reference rates of the Slotine–Li
/// regressor, π, and the base parameters as an argument (their symbols returned).
fn inputs(robot: &Robot, linear: &LinearModel) -> (FxHashMap<Symbol, Input>, Vec<Expr>) {
    let mut inputs = FxHashMap::default();
    for (i, j) in robot.free_joints().enumerate() {
        inputs.insert(j.q, Input::Entry("q", i));
        inputs.insert(j.qd, Input::Entry("qd", i));
        inputs.insert(j.qdd, Input::Entry("qdd", i));
    }
    super::insert_reference_rates(robot, &mut inputs);
    inputs.insert(Symbol::new("pi"), Input::Path(PI));
    let base_symbols = (0..linear.parameters.len())
        .map(|k| {
            let s = Symbol::new(&format!("pi[{k}]"));
            inputs.insert(s, Input::Entry("pi", k));
            Expr::symbol(s)
        })
        .collect();
    (inputs, base_symbols)
}
