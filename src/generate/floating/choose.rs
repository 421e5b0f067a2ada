//! A floating-base robot's costed functions: g, τ, ∂τ and C q̇ in their cheapest forms (with
//! alike legs in vector lanes where that is cheaper), and B, scalar or in lanes.

use super::functions::table;
use super::{symbols, DynamicsForms};
use crate::dynamics::Terms;
use crate::expr::{Expr, Symbol};
use crate::generate::spec::Planned;
use crate::generate::{cheapest, upper, within_lane_allowance, Builder, Candidate};
use crate::model::instance::Instance;
use crate::model::Robot;
use denavit_codegen::{Function, Lanes, NodeId};

/// g, τ, ∂τ and C q̇ in their cheapest forms (the table's first entries), the cheapest scalar
/// B, `mass_matrix` with its alike subtrees in vector lanes when that form is cheaper, and forward
/// dynamics' B with the bias, scalar or in lanes.
pub(super) fn choose<'f>(
    b: &mut Builder,
    robot: &Robot,
    chain: &Instance<Expr>,
    forms: &'f DynamicsForms,
) -> (Vec<Planned>, &'f [Vec<Expr>], Option<Function>) {
    let nv = robot.dof();
    // Of the candidates, the index and the nodes of the one generated.
    let pick = |b: &mut Builder, v: &[Vec<Expr>]| {
        let candidates = v.iter().map(|c| Candidate::scalar(b, c)).collect();
        let (k, c) = cheapest(b, candidates);
        (k, c.ids)
    };
    let (_, gravity) = pick(b, &forms.gravity);
    let rigid = Reads {
        velocities: false,
        accelerations: false,
        terms: Terms::RIGID,
    };
    let (gravity, gravity_lanes) = in_lanes(b, robot, chain, gravity, rigid);
    // ∂τ/∂q (tangent space) and ∂τ/∂v: the derivative of the form of τ that is generated (the
    // plain Newton–Euler one for the named form, whose names a derivative would take for
    // constants). It is not costed against the others' derivatives: lowering a function of
    // thousands of entries to count it takes longer than deriving the whole robot.
    let (which, tau) = pick(b, &forms.tau);
    let all = Reads {
        velocities: true,
        accelerations: true,
        terms: Terms::ALL,
    };
    let (tau, tau_lanes) = in_lanes(b, robot, chain, tau, all);
    const NAMED: usize = 1;
    let differentiated = if which == NAMED { 0 } else { which };
    let dtau: Vec<NodeId> =
        crate::generate::outputs::tau_derivatives(robot, &forms.tau[differentiated])
            .iter()
            .map(|e| b.node(*e))
            .collect();
    let (_, coriolis_times_qd) = pick(b, &forms.coriolis_times_qd);
    let velocity = Reads {
        velocities: true,
        accelerations: false,
        terms: Terms {
            gravity: false,
            drives: false,
        },
    };
    let (coriolis_times_qd, coriolis_lanes) =
        in_lanes(b, robot, chain, coriolis_times_qd, velocity);
    let (mass_matrix, in_lanes, mass_matrix_and_bias) =
        mass_matrices(b, robot, chain, (forms, &forms.bias[which]));
    let table = table(
        nv,
        [(gravity, gravity_lanes), (tau, tau_lanes)],
        dtau,
        (coriolis_times_qd, coriolis_lanes),
        (mass_matrix_and_bias.ids, mass_matrix_and_bias.lanes),
    );
    (table, mass_matrix, in_lanes)
}

/// The cheapest scalar B, `mass_matrix` with the alike subtrees in lanes when within the lane
/// allowance, and forward dynamics' B with the bias (`bias`, in the form of τ chosen: costing more
/// scalar forms of this large function would cost the humanoid's generation time), scalar or both
/// in lanes within the lane allowance.
fn mass_matrices<'f>(
    b: &mut Builder,
    robot: &Robot,
    chain: &Instance<Expr>,
    (forms, bias): (&'f DynamicsForms, &[Expr]),
) -> (&'f [Vec<Expr>], Option<Function>, Candidate) {
    let nv = robot.dof();
    let candidates = forms
        .mass_matrix
        .iter()
        .map(|m| Candidate::scalar(b, &upper(m)))
        .collect();
    let mass_matrix = &forms.mass_matrix[cheapest(b, candidates).0];
    // B with the alike subtrees in lanes, derived once for `mass_matrix` and forward dynamics.
    let joint_q = chain.joint_positions(&symbols(robot.q())[robot.nq() - robot.joint_dof()..]);
    let b_lanes = crate::generate::alike::mass_matrix_in_lanes(b, chain, &joint_q, nv);
    let doc = format!(
        "{}{LANES_NOTE}",
        super::MASS_MATRIX_DOC.replace("{nv}", &nv.to_string())
    );
    let in_lanes = b_lanes
        .as_ref()
        .and_then(|l| crate::generate::mass_matrix_in_lanes(b, l, mass_matrix, doc));
    let entries: Vec<Expr> = (0..nv)
        .flat_map(|i| mass_matrix[i].iter().copied().chain([bias[i]]))
        .collect();
    let scalar = Candidate::scalar(b, &entries);
    let block = b_lanes.and_then(|l| mass_matrix_and_bias_in_lanes(b, robot, chain, l));
    let mass_matrix_and_bias = match block {
        Some(l) if within_lane_allowance(l.cost(&b.graph), scalar.cost(&b.graph)) => l,
        _ => scalar,
    };
    (mass_matrix, in_lanes, mass_matrix_and_bias)
}

/// Which of a state's rates a Newton–Euler quantity reads: τ both, C q̇ and the bias the
/// velocities, g none.
#[derive(Clone, Copy)]
struct Reads {
    velocities: bool,
    accelerations: bool,
    terms: Terms,
}

/// A Newton–Euler quantity (`reads`) with the alike subtrees in vector lanes
/// (`generate::alike`) when the tree has them and that form costs at most as many instructions
/// as the scalar form chosen (`scalar`, its nodes); else `scalar` itself.
fn in_lanes(
    b: &mut Builder,
    robot: &Robot,
    chain: &Instance<Expr>,
    scalar: Vec<NodeId>,
    reads: Reads,
) -> (Vec<NodeId>, Option<denavit_codegen::Lanes>) {
    let Some((part, lanes)) = newton_euler_in_lanes(b, robot, chain, reads) else {
        return (scalar, None);
    };
    let scalar = Candidate {
        ids: scalar,
        lanes: None,
    };
    let in_lanes = Candidate::in_lanes(b, &part, lanes);
    let chosen = if in_lanes.cost(&b.graph) <= scalar.cost(&b.graph) {
        in_lanes
    } else {
        scalar
    };
    (chosen.ids, chosen.lanes)
}

/// A Newton–Euler quantity (`reads`) with the alike subtrees in vector lanes: its scalar part and
/// its vector code; `None` when the tree has no alike subtrees.
fn newton_euler_in_lanes(
    b: &mut Builder,
    robot: &Robot,
    chain: &Instance<Expr>,
    reads: Reads,
) -> Option<(Vec<Expr>, Lanes)> {
    let zero = vec![Expr::zero(); robot.dof()];
    let rates = |on: bool, v: Vec<Symbol>| if on { symbols(v) } else { zero.clone() };
    let q = symbols(robot.q());
    let v = rates(reads.velocities, robot.qd());
    let a = rates(reads.accelerations, robot.qdd());
    let joints = [
        chain.joint_positions(&q[7..]),
        chain.joint_rates(&v[6..]),
        chain.joint_rates(&a[6..]),
    ];
    let state = (
        [&q[..7], &v[..6], &a[..6]],
        [&joints[0][..], &joints[1][..], &joints[2][..]],
    );
    crate::generate::alike::inverse_dynamics_in_lanes(b, chain, state, reads.terms, robot.dof())
}

/// Forward dynamics' B (`mass_matrix`, in lanes) and bias τ(q, v, 0) in one block with the alike
/// subtrees in lanes.
fn mass_matrix_and_bias_in_lanes(
    b: &mut Builder,
    robot: &Robot,
    chain: &Instance<Expr>,
    mass_matrix: (Vec<Vec<Expr>>, Lanes),
) -> Option<Candidate> {
    let reads = Reads {
        velocities: true,
        accelerations: false,
        terms: Terms::ALL,
    };
    let bias = newton_euler_in_lanes(b, robot, chain, reads)?;
    let (scalar, lanes) = crate::generate::alike::with_bias(mass_matrix, bias, robot.dof());
    Some(Candidate::in_lanes(b, &scalar, lanes))
}

/// Said of a floating robot's function whose alike legs are in lanes.
pub(super) const LANES_NOTE: &str = "\nHere with the alike subtrees of the root (a robot's legs, say) four at a time in 4-lane vectors, one subtree a lane.";
