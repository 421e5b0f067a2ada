//! The robot's model as generated Rust code. The derivations (a fixed base in `fixed.rs`, a
//! floating one in `floating.rs`) give each generated function's expressions, costed ones in
//! several forms of which the one with the fewest instructions is generated (`cheapest`); the
//! table of functions (`spec.rs`) is lowered into denavit-codegen's graph (`builder.rs`).

use crate::dynamics::base::{BaseParameterError, LinearModel, Parameterisation};
use crate::dynamics::base_newton_euler::tau_from_base_parameters;
use crate::dynamics::Options;
use crate::expr::{Expr, Symbol};
use crate::model::Robot;
use denavit_codegen::{
    generate_file, generate_tokens, impl_tokens, Graph, NodeId, RobotCode, Stats,
};

mod alike;
mod builder;
mod fixed;
mod floating;
mod lanes;
mod methods;
mod outputs;
mod signatures;
mod spec;

pub(crate) use builder::Builder;
pub use signatures::stand_in;

/// `pr_arm` → `PrArm` (`Robot` first when the name does not start with a letter).
pub fn struct_name(robot_name: &str) -> String {
    denavit_codegen::camel_case(robot_name, "Robot")
}

/// Why a robot's code was not generated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    #[error("base parameters: {0}")]
    BaseParameters(#[from] BaseParameterError),
    /// A constant of the model that no f64 holds (an exact product of large literals).
    #[error("a constant of the model of {robot} is beyond the range of f64 ({value}): its generated code would not compile; check the robot's values")]
    BeyondF64 { robot: String, value: f64 },
    /// The emitted tokens did not parse as a file (a bug of the emitter).
    #[error(transparent)]
    Emit(#[from] denavit_codegen::Unparsable),
}

/// The robot's generated code, before formatting.
pub fn robot_code(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<RobotCode, GenerateError> {
    match robot.floating {
        Some(_) => floating::floating_robot_code(robot, name, parameterisation),
        None => fixed::robot_code(robot, name, parameterisation),
    }
}

/// π in the generated code (the graph input of the symbol `pi`).
pub const PI: &str = "::core::f64::consts::PI";

/// The symbols as expressions.
fn symbols(v: Vec<Symbol>) -> Vec<Expr> {
    v.into_iter().map(Expr::symbol).collect()
}

/// The entries of q of each branch of the tree (each subtree of the root: a leg, a finger), when
/// it has two or more; codegen computes what B needs of one branch in a helper of its own.
fn branches(robot: &Robot) -> Vec<Vec<denavit_codegen::Input>> {
    let parents = robot.coordinate_parents();
    let offset = robot.nq() - robot.joint_dof();
    let root = |mut i: usize| {
        while let Some(p) = parents[i] {
            i = p;
        }
        i
    };
    let mut groups: Vec<(usize, Vec<denavit_codegen::Input>)> = Vec::new();
    for i in 0..parents.len() {
        let (r, entry) = (root(i), denavit_codegen::Input::Entry("q", offset + i));
        match groups.iter_mut().find(|(g, _)| *g == r) {
            Some((_, group)) => group.push(entry),
            None => groups.push((r, vec![entry])),
        }
    }
    if groups.len() < 2 {
        return Vec::new();
    }
    groups.into_iter().map(|(_, g)| g).collect()
}

/// The Slotine–Li reference rates as inputs: `qd_r[i]` and `qdd_r[i]`.
fn insert_reference_rates(
    robot: &Robot,
    inputs: &mut rustc_hash::FxHashMap<Symbol, denavit_codegen::Input>,
) {
    for (i, (r, rr)) in robot.qd_ref().into_iter().zip(robot.qdd_ref()).enumerate() {
        inputs.insert(r, denavit_codegen::Input::Entry("qd_r", i));
        inputs.insert(rr, denavit_codegen::Input::Entry("qdd_r", i));
    }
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

    /// A form with vector code: its scalar part's nodes and its lanes.
    fn in_lanes(b: &mut Builder, scalar: &[Expr], lanes: denavit_codegen::Lanes) -> Candidate {
        Candidate {
            ids: scalar.iter().map(|e| b.node(*e)).collect(),
            lanes: Some(lanes),
        }
    }

    /// Roughly its instructions as emitted (`Stats::instructions`).
    fn cost(&self, graph: &Graph) -> usize {
        match &self.lanes {
            None => denavit_codegen::operation_count(graph, &self.ids),
            Some(l) => denavit_codegen::operation_count_with_lanes(graph, &self.ids, l),
        }
        .instructions()
    }
}

/// A square matrix's upper triangle, row by row: what is computed of B.
fn upper(m: &[Vec<Expr>]) -> Vec<Expr> {
    let n = m.len();
    (0..n).flat_map(|i| (i..n).map(move |j| m[i][j])).collect()
}

/// `mass_matrix` with the alike subtrees in lanes (`in_lanes`: its scalar part, all n² entries, and
/// the vector code that adds to the upper ones), when its instructions are `within_lane_allowance`
/// of the scalar B `scalar`'s; `doc` its rustdoc.
fn mass_matrix_in_lanes(
    b: &mut Builder,
    (part, lanes): &(Vec<Vec<Expr>>, denavit_codegen::Lanes),
    scalar: &[Vec<Expr>],
    doc: String,
) -> Option<denavit_codegen::Function> {
    let n = part.len();
    let scalar = Candidate::scalar(b, &upper(scalar)).cost(&b.graph);
    let in_lanes = Candidate::in_lanes(b, &upper(part), lanes.clone());
    within_lane_allowance(in_lanes.cost(&b.graph), scalar).then(|| denavit_codegen::Function {
        name: "mass_matrix".into(),
        doc,
        args: signatures::args("mass_matrix"),
        output: denavit_codegen::Output::Matrix {
            rows: n,
            cols: n,
            entries: part.iter().flatten().map(|e| b.node(*e)).collect(),
            symmetric: true,
        },
        private: false,
        lanes: in_lanes.lanes,
    })
}

/// Where entry k of an n × n matrix (row-major) goes in the blocks [B | bias], n × (n + 1): to its
/// own place and, off the diagonal, to its mirror's (lanes that give B's upper entries).
fn mirrored_beside_bias(n: usize) -> impl Fn(usize) -> Vec<usize> {
    move |k| {
        let (i, j) = (k / n, k % n);
        let at = |i: usize, j: usize| i * (n + 1) + j;
        if i == j {
            vec![at(i, j)]
        } else {
            vec![at(i, j), at(j, i)]
        }
    }
}

/// Whether B in lanes (`lanes` instructions) is chosen over the scalar B (`scalar`): B in lanes may
/// count up to 3/2 of the scalar's instructions. The count underrates the lanes: B in lanes of the
/// quadruped (0.79 of the scalar count) ran in 0.54 of its time, Solo-12's (1.00) in 0.68, two
/// random legged robots' (1.18 and 1.48) in 0.53 and 0.77, the Allegro hand's (1.14) in 0.73 (A/B,
/// BENCHMARKS.md, stops 34 and 37): a large scalar B's values spill, its stores bind it, and a lane
/// read back is often free (lane 0) or one shuffle.
fn within_lane_allowance(lanes: usize, scalar: usize) -> bool {
    2 * lanes <= 3 * scalar
}

/// g, τ, forward dynamics' bias τ(q, q̇, 0) and (with `coriolis_vector`) C q̇, each with a third
/// candidate: the same quantity from the base parameters Π (numeric values folded in), by Khalil's
/// customised Newton–Euler algorithm; C q̇ so only for a robot without friction (the customised
/// pass has the drives' terms in it).
fn with_base_parameter_forms(
    robot: &Robot,
    linear: &LinearModel,
    pi: &[Expr],
    [gravity, tau, coriolis_times_qd, bias]: [[Vec<Expr>; 2]; 4],
    coriolis_vector: bool,
) -> [Vec<Vec<Expr>>; 4] {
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
    let [mut gravity, mut tau, mut bias] = [gravity, tau, bias].map(|v| v.to_vec());
    gravity.push(gravity_base);
    bias.push(tau_base.iter().map(|e| unaccelerated.apply(*e)).collect());
    tau.push(tau_base);
    [gravity, tau, coriolis_times_qd, bias]
}

/// Of candidates for one output, the index and the one with the fewest instructions as emitted
/// (the first of equals): different algorithms for the same quantity win on different robots
/// (the recursive Coriolis matrix on long arms, the closed form on short ones).
fn cheapest(b: &Builder, candidates: Vec<Candidate>) -> (usize, Candidate) {
    cheapest_within(b, candidates, f64::INFINITY)
}

/// [`cheapest`] costing exactly only the forms whose graph, before sharing, is within `prune`
/// times the smallest (vector forms always): lowering a form to count it is most of a
/// generation's time, and ∂τ has eight large forms.
fn cheapest_within(b: &Builder, candidates: Vec<Candidate>, prune: f64) -> (usize, Candidate) {
    // The graph alone crosses threads (an expression is bound to its thread's arena).
    let graph = &b.graph;
    let sizes: Vec<usize> = candidates
        .iter()
        .map(|c| denavit_codegen::graph_size(graph, &c.ids))
        .collect();
    // The smallest scalar form (a vector form's scalar part is not all of it).
    let smallest = sizes
        .iter()
        .zip(&candidates)
        .filter(|(_, c)| c.lanes.is_none())
        .map(|(s, _)| *s)
        .min()
        .unwrap_or(0);
    // (Not prune · 0: with prune infinite, that is NaN.)
    let bound = prune * smallest.max(1) as f64;
    let worth = |k: usize| {
        candidates[k].lanes.is_some() || sizes[k] == smallest || sizes[k] as f64 <= bound
    };
    let costs = denavit_codegen::parallel::parallel_map(&candidates, |k, c| {
        worth(k).then(|| c.cost(graph))
    });
    let mut best: Option<(usize, usize, Candidate)> = None;
    for ((k, c), cost) in candidates.into_iter().enumerate().zip(costs) {
        let Some(cost) = cost else { continue };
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
) -> Result<(String, Vec<(String, Stats)>), GenerateError> {
    let mut code = robot_code(robot, name, parameterisation)?;
    let text = generate_file(&mut code, header).map_err(GenerateError::Emit)?;
    Ok((text, code.stats))
}

/// The struct and impl as tokens, as the proc macro emits them.
pub fn generate_robot_tokens(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<proc_macro2::TokenStream, GenerateError> {
    let mut code = robot_code(robot, name, parameterisation)?;
    Ok(generate_tokens(&mut code))
}

/// The impl alone, for a struct the user wrote, with the fields it reads (the model's free
/// symbols, sorted by name): the proc macro's inline form.
pub fn generate_impl_tokens(
    robot: &Robot,
    name: &str,
    parameterisation: Parameterisation,
) -> Result<(proc_macro2::TokenStream, Vec<String>), GenerateError> {
    let mut code = robot_code(robot, name, parameterisation)?;
    Ok((impl_tokens(&mut code), code.fields.clone()))
}
