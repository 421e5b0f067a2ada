//! The floating-base robot's dynamics functions (the first entries of its table): g, τ, ∂τ, C q̇
//! and forward dynamics' B and bias, each with its arguments and rustdoc.

use crate::generate::signatures::args;
use crate::generate::spec::Planned;
use denavit_codegen::{Function, NodeId, Output};

/// A function's scalar entries and its vector code.
type Entries = (Vec<NodeId>, Option<denavit_codegen::Lanes>);

/// What a function's rustdoc says of its vector code.
fn note(lanes: &Option<denavit_codegen::Lanes>) -> &'static str {
    if lanes.is_some() {
        super::choose::LANES_NOTE
    } else {
        ""
    }
}

/// The floating robot's dynamics functions, the first of its table: g, τ, ∂τ, C q̇ and forward
/// dynamics' B and bias, for `nv` velocities.
pub(super) fn table(
    nv: usize,
    [(gravity, gravity_lanes), (tau, tau_lanes)]: [Entries; 2],
    dtau: Vec<NodeId>,
    (coriolis_times_qd, coriolis_lanes): Entries,
    (mass_matrix_and_bias, fd_lanes): Entries,
) -> Vec<Planned> {
    vec![
        Function {
            name: "gravity".into(),
            doc: format!("The gravity term g(q) on the left-hand side of the model: the base wrench and joint torques that hold\nthe robot still (Newton–Euler with v = v̇ = 0; gravity's direction in the base frame from the quaternion).{}", note(&gravity_lanes)),
            args: args("gravity"),
            output: Output::Vector(gravity),
            private: false,
            lanes: gravity_lanes,
        }
        .into(),
        Function {
            name: "inverse_dynamics".into(),
            doc: format!("τ = B(q)v̇ + C(q, v)v + g(q) (+ joint friction): the wrench on the base (force, torque, base frame)\nthen the joint torques, by the recursive Newton–Euler algorithm (Featherstone, ch. 5).{}", note(&tau_lanes)),
            args: args("inverse_dynamics"),
            output: Output::Vector(tau),
            private: false,
            lanes: tau_lanes,
        }
        .into(),
        Function {
            name: "__inverse_dynamics_derivatives".into(),
            doc: format!("[∂τ/∂q | ∂τ/∂v], {nv} × {}, ∂τ/∂q in the tangent space (q ⊕ δ, δ's translation and rotation in\nbase axes, as Pinocchio's `computeRNEADerivatives`), by differentiating Newton–Euler's expression graph.", 2 * nv),
            args: vec!["q", "qd", "qdd"],
            output: Output::Blocks { rows: nv, widths: vec![nv, nv], entries: dtau },
            private: true,
            lanes: None,
        }
        .into(),
        Function {
            name: "coriolis_vector".into(),
            doc: format!("The Coriolis and centrifugal terms C(q, v)v, without forming C (Newton–Euler with v̇ = 0 and no\ngravity or friction).{}", note(&coriolis_lanes)),
            args: args("coriolis_vector"),
            output: Output::Vector(coriolis_times_qd),
            private: false,
            lanes: coriolis_lanes,
        }
        .into(),
        Function {
            name: "__mass_matrix_and_bias".into(),
            doc: format!(
                "(B(q), τ(q, v, 0)): the inertia matrix as `mass_matrix` and the bias of forward dynamics by\nNewton–Euler with v̇ = 0, in one pass.{}",
                note(&fd_lanes)
            ),
            args: vec!["q", "qd"],
            output: Output::Blocks { rows: nv, widths: vec![nv, 1], entries: mass_matrix_and_bias },
            private: true,
            lanes: fd_lanes,
        }
        .into(),
    ]
}
