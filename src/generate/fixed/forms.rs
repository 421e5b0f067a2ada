//! The fixed-base robot's candidate forms of the dynamics: B on the links and on the base
//! parameters' bodies (also in vector lanes), C three ways, g, τ, C q̇ and the bias by
//! Newton–Euler on expressions and on named ones, ∂τ several ways (also in vector lanes), named
//! sums put back where used once.

use crate::dynamics::coriolis::{coriolis_matrix_on, coriolis_matrix_with};
use crate::dynamics::crba::{
    mass_matrix_crba, mass_matrix_crba_by, mass_matrix_crba_with, Transport,
};
use crate::dynamics::gravity_moments::gravity_from_moments;
use crate::dynamics::lanes::LaneForm;
use crate::dynamics::mass_matrix_lanes::mass_matrix_lanes;
use crate::dynamics::newton_euler::State;
use crate::dynamics::rnea_derivatives::{tau_derivatives_in_lanes, tau_position_derivatives_with};
use crate::dynamics::{inverse_dynamics, Dynamics, Options, Terms};
use crate::expr::{Expr, Symbol};
use crate::generate::lanes::{lane_candidate, LaneCandidate};
use crate::generate::outputs;
use crate::generate::{flat_rows, symbols};
use crate::intermediates::{self, Named};
use crate::model::instance::{Drive, Instance};
use crate::model::Robot;
use crate::scalar::Trig;
use crate::spatial::LinkInertia;
use rustc_hash::FxHashMap;

/// The candidate forms of the dynamics, named sums put back where they are used once.
pub(super) struct DynamicsForms {
    /// B's candidate forms by the composite rigid body algorithm: on the links and on the base
    /// parameters' bodies, each with the composite inertias moved whole and stepwise; the first
    /// (on the links, moved whole) is `mass_matrix`.
    pub(super) mass_matrices: Vec<MassMatrixForm>,
    /// C row-major: from ∂B/∂q_k with q̇ folded in, and by the recursive algorithm.
    pub(super) coriolis: [Vec<Expr>; 2],
    /// The recursion with its pairs carried four wrenches at a time in vector lanes.
    pub(super) coriolis_lanes: Option<LaneCandidate>,
    /// B with its column wrenches carried four at a time in vector lanes, on the links and on
    /// the base parameters' bodies (`on_base` of each).
    pub(super) mass_matrix_lanes: Vec<(bool, LaneCandidate)>,
    /// g, τ and C q̇ by Newton–Euler on the expressions, and on named ones.
    pub(super) gravity: [Vec<Expr>; 2],
    /// g from the subtrees' masses and first moments, on the links and on the base parameters'
    /// bodies (none for a floating base).
    pub(super) gravity_moments: Vec<Vec<Expr>>,
    pub(super) tau: [Vec<Expr>; 2],
    pub(super) coriolis_times_qd: [Vec<Expr>; 2],
    /// [∂τ/∂q | ∂τ/∂q̇], row-major, each with how it was made; and in vector lanes.
    pub(super) dtau: Vec<(&'static str, Vec<Expr>)>,
    pub(super) dtau_lanes: Vec<(&'static str, LaneCandidate)>,
    /// ∂τ with alike subtrees in lanes, on the builder's graph (`robot_code` sets it).
    pub(super) dtau_alike: Option<(Vec<Expr>, denavit_codegen::Lanes)>,
    /// B, g, τ and C q̇ with alike subtrees in lanes, on the builder's graph (`robot_code` sets
    /// them).
    pub(super) alike: Option<crate::generate::alike::FixedInLanes>,
    /// τ(q, q̇, 0), the bias of forward dynamics, by Newton–Euler on the expressions and on named
    /// ones (`robot_code` adds the form on the base parameters).
    pub(super) bias: Vec<Vec<Expr>>,
    /// The names the named forms use.
    pub(super) names: FxHashMap<Symbol, Expr>,
}

/// A candidate form of B.
pub(super) struct MassMatrixForm {
    pub(super) entries: Vec<Vec<Expr>>,
    /// On the base parameters' bodies (their values folded in).
    pub(super) on_base: bool,
}

impl DynamicsForms {
    /// B on the links with the composite inertias moved whole: what the kinematics, the energies
    /// and C's closed form from ∂B/∂q take.
    pub(super) fn mass_matrix(&self) -> &[Vec<Expr>] {
        &self.mass_matrices[0].entries
    }

    /// Every expression of every candidate but the lane forms'.
    pub(super) fn candidates(&self) -> impl Iterator<Item = &Expr> {
        self.mass_matrices
            .iter()
            .flat_map(|m| &m.entries)
            .flatten()
            .chain(self.coriolis.iter().flatten())
            .chain(self.dtau.iter().flat_map(|(_, d)| d))
            .chain(self.bias.iter().flatten())
    }
}

/// The dynamics' candidate forms. The recursions take one position and rate per joint (a mimic
/// joint's from the one it follows).
/// `on_base`: Khalil's customised bodies and drives on the base parameters, for the algorithms
/// that take bodies. `scope` marks the names of the named forms (`intermediates::naming_in`).
pub(super) fn dynamics_forms(
    robot: &Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    (on_base, on_base_drives): (&[LinkInertia<Expr>], &[Drive<Expr>]),
    scope: &'static str,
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
    let derivatives = mass_matrix_derivatives(robot, &mass_matrix);
    let rotors: Vec<Expr> = on_base_drives.iter().map(|d| d.rotor).collect();
    let on_base_form = |transport: Transport| MassMatrixForm {
        entries: mass_matrix_crba_with(chain, on_base.to_vec(), None, &rotors, transport, &at_rest),
        on_base: true,
    };
    let mass_matrices = vec![
        MassMatrixForm {
            entries: mass_matrix,
            on_base: false,
        },
        MassMatrixForm {
            entries: mass_matrix_crba_by(chain, Transport::Stepwise, &at_rest),
            on_base: false,
        },
        on_base_form(Transport::Whole),
        on_base_form(Transport::Stepwise),
    ];
    let qd = symbols(robot.qd());
    let joint_qd = chain.joint_rates(&qd);
    let moving = State {
        q: &joint_q,
        trig: &trig,
        qd: &joint_qd,
        qdd: &still,
        base: None,
    };
    // The recursive forms with their carried quantities named (`intermediates`).
    let (named, names) = intermediates::naming_in(scope, || {
        recursive_forms(robot, chain, q, (on_base, &rotors), &derivatives, &moving)
    });
    let Recursive {
        coriolis,
        recursive,
        coriolis_lanes,
        mass_matrix_lanes,
        newton_euler: [gravity, tau, coriolis_times_qd, bias],
        dtau_lanes,
        gravity_moments,
    } = named;
    // Names used once are put back where they are used (their sums then cancel exactly).
    let inline = |v: &[Expr]| intermediates::inline_single_use(v, &names);
    let [c0, c1] = coriolis.map(|c| flat_rows(&c));
    let (dtau, coriolis) = dtau_forms(robot, &tau[0], recursive, [c0, c1], &inline);
    let coriolis_lanes =
        coriolis_lanes.map(|(scalar, program)| lane_candidate(scalar, program, &inline));
    let dtau_lanes = dtau_lane_forms(robot, dtau_lanes, &inline);
    let mass_matrix_lanes = mass_matrix_lanes
        .into_iter()
        .zip([false, true])
        .filter_map(|(form, on_base)| {
            form.map(|(scalar, program)| (on_base, lane_candidate(scalar, program, &inline)))
        })
        .collect();
    let [gravity, tau, coriolis_times_qd, bias] =
        [gravity, tau, coriolis_times_qd, bias].map(|[a, b]| [a, inline(&b)]);
    let gravity_moments = gravity_moments.iter().map(|g| inline(g)).collect();
    DynamicsForms {
        mass_matrices,
        coriolis,
        coriolis_lanes,
        mass_matrix_lanes,
        gravity,
        gravity_moments,
        tau,
        coriolis_times_qd,
        dtau,
        dtau_lanes,
        dtau_alike: None,
        alike: None,
        bias: bias.into(),
        names,
    }
}

/// ∂τ/∂q by the recursion and the recursive C it shares wrenches with.
type DqAndC = (Vec<Vec<Expr>>, Vec<Vec<Expr>>);

/// The forms the recursions give, their carried quantities named by `bind`.
struct Recursive {
    /// C in closed form (from ∂B/∂q) and by the recursion.
    coriolis: [Vec<Vec<Expr>>; 2],
    /// ∂τ/∂q by the recursion with the recursive C, on the links and on the base parameters'
    /// bodies.
    recursive: Vec<Option<DqAndC>>,
    coriolis_lanes: Option<LaneForm<Expr>>,
    /// B with its column wrenches in vector lanes, on the links and on the base parameters'
    /// bodies.
    mass_matrix_lanes: [Option<LaneForm<Expr>>; 2],
    /// g, τ, C q̇ and the bias, each by Newton–Euler on expressions and on named ones.
    newton_euler: [[Vec<Expr>; 2]; 4],
    /// ∂τ with its pairs in vector lanes, on the links and on the base parameters' bodies.
    dtau_lanes: Vec<Option<LaneForm<Expr>>>,
    /// g from the subtrees' first moments, on the links and on the base parameters' bodies.
    gravity_moments: Vec<Vec<Expr>>,
}

/// The recursive forms, for the robot moving at `moving` (q̇ its joints' symbols), with ∂B/∂q
/// `derivatives` for the closed-form C.
fn recursive_forms(
    robot: &Robot,
    chain: &Instance<Expr>,
    q: &[Expr],
    (on_base, on_base_rotors): (&[LinkInertia<Expr>], &[Expr]),
    derivatives: &[Vec<Vec<Expr>>],
    moving: &State<Expr>,
) -> Recursive {
    let qd = symbols(robot.qd());
    let bind = |e: &Expr| intermediates::bind(*e);
    let coriolis = [
        crate::dynamics::lagrange::coriolis_from_derivatives(derivatives, &qd),
        coriolis_matrix_with(chain, moving, &bind),
    ];
    let qdd = symbols(robot.qdd());
    let joint_qdd = chain.joint_rates(&qdd);
    let accelerating = State {
        qdd: &joint_qdd,
        ..*moving
    };
    // ∂τ/∂q by the recursion, with the recursive C it shares wrenches with: on the links, and on
    // the base parameters' bodies.
    let recursive: Vec<Option<DqAndC>> = [chain.link_inertias(), on_base.to_vec()]
        .iter()
        .map(|bodies| {
            let dq = tau_position_derivatives_with(chain, bodies, &accelerating, &bind)?;
            Some((dq, coriolis_matrix_on(chain, bodies, moving, &bind)))
        })
        .collect();
    let coriolis_lanes = crate::dynamics::coriolis_lanes::coriolis_lanes(chain, moving, &bind);
    let still = vec![Expr::zero(); chain.joints.len()];
    let at_rest = State {
        qd: &still,
        qdd: &still,
        ..*moving
    };
    let link_rotors: Vec<Expr> = chain.joints.iter().map(|j| j.rotor).collect();
    let mass_matrix_lanes = [
        (chain.link_inertias(), &link_rotors[..]),
        (on_base.to_vec(), on_base_rotors),
    ]
    .map(|(bodies, rotors)| mass_matrix_lanes(chain, &bodies, rotors, &at_rest, &bind));
    let newton_euler = newton_euler_forms(robot, chain, q, &qd, &qdd);
    let gravity_moments = [chain.link_inertias(), on_base.to_vec()]
        .iter()
        .filter_map(|bodies| gravity_from_moments(chain, bodies, &at_rest, &bind))
        .collect();
    // ∂τ with its pairs in vector lanes, on the links and on the base parameters' bodies.
    let dtau_lanes: Vec<_> = [chain.link_inertias(), on_base.to_vec()]
        .iter()
        .map(|bodies| tau_derivatives_in_lanes(chain, bodies, &accelerating, &bind))
        .collect();
    Recursive {
        coriolis,
        recursive,
        coriolis_lanes,
        mass_matrix_lanes,
        newton_euler,
        dtau_lanes,
        gravity_moments,
    }
}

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
