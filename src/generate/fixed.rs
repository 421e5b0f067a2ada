//! The generated code of a robot on a fixed base: the expressions of each function (B by the
//! composite rigid body algorithm; C three ways, g, τ, C q̇, ∂τ and forward dynamics' B with the
//! bias τ(q, q̇, 0) several ways each, the cheapest generated), then the table of functions with
//! their rustdoc (`spec.rs`).

mod forms;
mod functions;

use forms::{dynamics_forms, DynamicsForms, MassMatrixForm};

use super::methods;
use super::outputs::{self, FrameKinematics};
use super::spec::{lower_all, Planned};
use super::{symbols, with_base_parameter_forms, Builder, GenerateError, PI};
use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::base_newton_euler::base_parameter_bodies;
use crate::dynamics::base_newton_euler::tau_from_base_parameters;
use crate::dynamics::Options;
use crate::expr::{free_symbols, Expr, Symbol};
use crate::kinematics::{end_effector_jacobian, forward_kinematics};
use crate::model::axis_frames::{generic_rotation_entries, in_axis_frames, same_frames};
use crate::model::instance::Instance;
use crate::model::{Frame, Robot};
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
    let q = symbols(robot.q());
    let chain = robot.instance();
    let options = Options::default();
    let linear = LinearModel::derive(robot, options, parameterisation)?;
    let pi: Vec<Expr> = linear.parameters_in_file_values();
    // The dynamics' forms in the file's frames and, where the robot has them (numbers, no mimic
    // joint, a fixed base), in its axis frames (Khalil's frames: a constant twist between joints
    // instead of a URDF's full rotation, a leaf's centre of mass on its x axis), each on its own
    // base parameters (values folded in, internal to those functions). Each function takes its
    // axis frames' form where that is clearly cheaper (`Chosen::or_cheaper`); the kinematics, the
    // regressor and the base parameters stay in the file's frames.
    let (mut forms, [gravity, tau, coriolis_times_qd]) =
        forms_with_base_parameters(robot, &chain, &q, &linear, &pi, "");
    let mut twin = in_axis_frames(robot)
        .filter(|t| {
            generic_rotation_entries(t) <= generic_rotation_entries(robot) && !same_frames(t, robot)
        })
        .and_then(|t| {
            let l = LinearModel::derive(&t, options, parameterisation).ok()?;
            let p = l.parameters_in_file_values();
            let chain = t.instance();
            let forms = forms_with_base_parameters(&t, &chain, &q, &l, &p, "axis#");
            Some((chain, forms))
        });
    let kinematics = kinematics(robot, &chain, &q, forms.mass_matrix());
    let (inputs, base_symbols) = inputs(robot, &linear);
    // τ from the base parameters, an argument: the customised Newton–Euler algorithm.
    let tau_base = tau_from_base_parameters(robot, &linear, &base_symbols, options);
    let mut lets = forms.names.clone();
    if let Some((_, (t, _))) = &twin {
        lets.extend(t.names.iter().map(|(s, e)| (*s, *e)));
    }
    let mut b = Builder {
        graph: Graph::default(),
        memo: FxHashMap::default(),
        inputs,
        lets,
    };
    // ∂τ, B, g, τ and C q̇ with the alike subtrees of the root (a hand's fingers) four at a
    // time in lanes, costed beside their scalar forms, in both frames.
    let in_lanes = |b: &mut Builder, chain: &Instance<Expr>, forms: &mut DynamicsForms| {
        let joints = [symbols(robot.qd()), symbols(robot.qdd())].map(|x| chain.joint_rates(&x));
        let joint_q = chain.joint_positions(&q);
        let state: [&[Expr]; 3] = [&joint_q, &joints[0], &joints[1]];
        forms.dtau_alike = super::alike::tau_derivatives_in_lanes(b, chain, state, n);
        forms.alike = super::alike::fixed_base_in_lanes(b, chain, state, n);
    };
    in_lanes(&mut b, &chain, &mut forms);
    let mut chosen = choose(&mut b, &forms, [&gravity, &tau, &coriolis_times_qd], n);
    if let Some((twin_chain, (t, [g, tau, cqd]))) = &mut twin {
        in_lanes(&mut b, twin_chain, t);
        let in_axis_frames = choose(&mut b, t, [g, tau, cqd], n);
        chosen = chosen.or_cheaper(in_axis_frames, &mut b);
    }
    let table = table(robot, &linear, pi, tau_base, &kinematics, chosen);
    let mut fields = fields(&forms, [&gravity, &tau, &coriolis_times_qd], &table, &b);
    if let Some((_, (t, [g, tau, cqd]))) = &twin {
        let more = self::fields(t, [g, tau, cqd], &[], &b);
        if more.iter().any(|f| !fields.contains(f)) {
            fields.extend(more);
            fields.sort();
            fields.dedup();
        }
    }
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

/// The candidate forms of the dynamics, with g, τ, C q̇ (where no joint has friction) and the bias
/// also from the base parameters Π (Khalil's customised Newton–Euler, their values folded in), and
/// ∂τ also from that τ; g, τ and C q̇ returned beside the forms.
fn forms_with_base_parameters(
    robot: &Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    linear: &LinearModel,
    pi: &[Expr],
    scope: &'static str,
) -> (DynamicsForms, [Vec<Vec<Expr>>; 3]) {
    let (on_base, drives, _) = base_parameter_bodies(robot, linear, pi);
    let forms = dynamics_forms(robot, chain, q, (&on_base, &drives), scope);
    // τ, g and C q̇ also from the base parameters with their values folded in (Khalil's
    // customised Newton–Euler: the regrouped parameters are zero, so their products vanish). C q̇
    // on the base bodies ran 3–8 % slower on the Panda and UR5 until its chains stopped waiting
    // on the carried torque (`LATE_START` in the codegen) and the returned vector its SLP
    // packing (stop 42: C q̇ of the LWR, RX-90, UR5 and Puma 0.83–0.91).
    let [gravity, tau, coriolis_times_qd, bias] = with_base_parameter_forms(
        robot,
        linear,
        pi,
        [
            forms.gravity.clone(),
            forms.tau.clone(),
            forms.coriolis_times_qd.clone(),
            forms.bias.clone().try_into().expect("two forms"),
        ],
        true,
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
    // g also from the subtrees' first moments (after the base parameters' form, `ON_BASE`).
    let mut gravity = gravity;
    gravity.extend(forms.gravity_moments.iter().cloned());
    (forms, [gravity, tau, coriolis_times_qd])
}

/// The struct's fields: every symbol of every candidate that is not an input or a name.
fn fields(
    forms: &DynamicsForms,
    [gravity, tau, coriolis_times_qd]: [&[Vec<Expr>]; 3],
    table: &[Planned],
    b: &Builder,
) -> Vec<String> {
    let all: Vec<Expr> = forms
        .candidates()
        .chain(
            [gravity, tau, coriolis_times_qd]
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
    free_symbols(all)
        .into_iter()
        .filter(|s| !b.inputs.contains_key(s) && !b.lets.contains_key(s))
        .map(|s| s.name().to_string())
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
