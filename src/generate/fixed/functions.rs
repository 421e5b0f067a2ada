//! The fixed-base robot's generated functions: the costed forms of C, g, τ, C q̇ and ∂τ with the
//! cheapest chosen, and the table of every function with its arguments, shape and rustdoc, in
//! the file's order.

use super::{DynamicsForms, Kinematics, MassMatrixForm};
use crate::dynamics::base::LinearModel;
use crate::dynamics::Options;
use crate::expr::Expr;
use crate::generate::signatures::args;
use crate::generate::spec::{Planned, Spec};
use crate::generate::{
    cheapest, cheapest_within, flat_rows, upper, within_lane_allowance, Builder, Candidate,
};
use crate::model::Robot;
use denavit_codegen::{Function, Lanes, Output};

/// The costed outputs, each in its cheapest form with the rustdoc of that form.
pub(super) struct Chosen {
    /// B: on the links or on the base parameters' bodies (the composite inertias moved whole or
    /// stepwise, or a serial chain's column wrenches in lanes), or with the alike subtrees in
    /// lanes.
    mass_matrix: Planned,
    coriolis: Function,
    gravity: Function,
    tau: Function,
    coriolis_vector: Function,
    dtau: Function,
    mass_matrix_and_bias: Function,
}

/// What a function chosen in the axis frames says in its rustdoc.
const IN_AXIS_FRAMES: &str = "\nComputed in the robot's axis frames (Khalil's: z on each joint's axis, x on the common normal\nto the next; a leaf's centre of mass on its x axis): the same dynamics, fewer products by constants.";

impl Chosen {
    /// Each function in its form here or, where [`beats`] says, in `other` (the same robot in
    /// its axis frames), whose rustdoc then says so.
    pub(super) fn or_cheaper(self, other: Chosen, b: &mut Builder) -> Chosen {
        let note = |doc: String| format!("{doc}{IN_AXIS_FRAMES}");
        let function = |a: Function, o: Function, b: &mut Builder| {
            if beats(function_cost(&o, b), function_cost(&a, b)) {
                Function {
                    doc: note(o.doc),
                    ..o
                }
            } else {
                a
            }
        };
        let planned = |a: Planned, o: Planned, b: &mut Builder| {
            if !beats(planned_cost(&o, b), planned_cost(&a, b)) {
                return a;
            }
            match o {
                Planned::Spec(s) => Planned::Spec(Spec {
                    doc: note(s.doc),
                    ..s
                }),
                Planned::Chosen(f) => Planned::Chosen(Function {
                    doc: note(f.doc),
                    ..f
                }),
            }
        };
        Chosen {
            mass_matrix: planned(self.mass_matrix, other.mass_matrix, b),
            coriolis: function(self.coriolis, other.coriolis, b),
            gravity: function(self.gravity, other.gravity, b),
            tau: function(self.tau, other.tau, b),
            coriolis_vector: function(self.coriolis_vector, other.coriolis_vector, b),
            dtau: function(self.dtau, other.dtau, b),
            mass_matrix_and_bias: function(
                self.mass_matrix_and_bias,
                other.mass_matrix_and_bias,
                b,
            ),
        }
    }
}

/// A chosen function's instructions as emitted (its output's nodes and its vector code), and
/// whether it has vector code.
fn function_cost(f: &Function, b: &Builder) -> (usize, bool) {
    let ids = match &f.output {
        Output::Vector(ids) => ids,
        Output::Matrix { entries, .. } | Output::Blocks { entries, .. } => entries,
    };
    let candidate = Candidate {
        ids: ids.clone(),
        lanes: f.lanes.clone(),
    };
    (candidate.cost(&b.graph), f.lanes.is_some())
}

/// [`function_cost`] of B, chosen or still to lower.
fn planned_cost(p: &Planned, b: &mut Builder) -> (usize, bool) {
    match p {
        Planned::Spec(s) => (Candidate::scalar(b, &s.exprs).cost(&b.graph), false),
        Planned::Chosen(f) => function_cost(f, b),
    }
}

/// Whether a form of (instructions, in lanes) `o` in the axis frames is taken over `a` in the
/// file's: at least [`AXIS_FRAMES_WORTH_PERCENT`] fewer instructions, a form in lanes against a
/// scalar one within the lane allowance (`within_lane_allowance`: the count underrates vector
/// code), so that a tree's alike subtrees in lanes keep their place against a scalar form only a
/// little shorter.
fn beats(o: (usize, bool), a: (usize, bool)) -> bool {
    match (o, a) {
        ((o, true), (a, false)) => within_lane_allowance(o, a),
        ((o, false), (a, true)) => !within_lane_allowance(a, o),
        ((o, _), (a, _)) => o * 100 <= a * (100 - AXIS_FRAMES_WORTH_PERCENT),
    }
}

/// The share of instructions the axis frames' form must save to be taken: the count is of the
/// unscaled code, and a smaller difference can go either way once scaled and scheduled (UR5's B,
/// 139 → 137 instructions, a path 3 cycles longer, ran 11 % slower; its τ 217 → 219).
const AXIS_FRAMES_WORTH_PERCENT: usize = 3;

/// The forms of B (on the links, on the base parameters' bodies, each moved whole or stepwise or
/// with its column wrenches in lanes, with the alike subtrees in lanes),
/// C (closed, recursive, recursive in lanes), g, τ and C q̇ (Newton–Euler on expressions, on named
/// ones, on the base parameters' bodies, with the alike subtrees in lanes), ∂τ and forward
/// dynamics' B with the bias costed, the cheapest chosen.
pub(super) fn choose(
    b: &mut Builder,
    forms: &DynamicsForms,
    [gravity, tau, coriolis_times_qd]: [&[Vec<Expr>]; 3],
    n: usize,
) -> Chosen {
    let (form, mass_matrix_and_bias) = mass_matrix_and_bias(b, forms, n);
    let mass_matrix = match mass_matrix_in_lanes(b, forms, form) {
        Some(f) => f.into(),
        None => chain_mass_matrix(b, forms, form, n),
    };
    let coriolis = coriolis(b, forms, n);
    let [gravity, tau, coriolis_vector] = [
        (gravity, "gravity", GRAVITY_DOC),
        (tau, "inverse_dynamics", TAU_DOC),
        (coriolis_times_qd, "coriolis_vector", CORIOLIS_VECTOR_DOC),
    ]
    .into_iter()
    .zip(lane_vectors(forms))
    .map(|((scalar, name, doc), lanes)| vector(b, scalar, lanes, name, doc))
    .collect::<Vec<_>>()
    .try_into()
    .unwrap_or_else(|_| unreachable!("three functions"));
    let dtau = dtau(b, forms, n);
    Chosen {
        mass_matrix,
        coriolis,
        gravity,
        tau,
        coriolis_vector,
        dtau,
        mass_matrix_and_bias,
    }
}

/// B's cheapest form, and forward dynamics' B and bias τ(q, q̇, 0) in one function: one pass of
/// the trigonometry and of what the two share, beside the B chosen the bias in its cheapest form
/// (costed alone: costing each form with B took a sixth of the Panda's generation), or both with
/// the alike subtrees in lanes within the lane allowance.
fn mass_matrix_and_bias<'f>(
    b: &mut Builder,
    forms: &'f DynamicsForms,
    n: usize,
) -> (&'f MassMatrixForm, Function) {
    // B's upper triangle is what is computed.
    let candidates = forms
        .mass_matrices
        .iter()
        .map(|m| Candidate::scalar(b, &upper(&m.entries)))
        .collect();
    let form = &forms.mass_matrices[cheapest(b, candidates).0];
    let m = &form.entries;
    let candidates = forms
        .bias
        .iter()
        .map(|bias| Candidate::scalar(b, bias))
        .collect();
    let (which, _) = cheapest(b, candidates);
    let bias = &forms.bias[which];
    let entries: Vec<_> = (0..n)
        .flat_map(|i| m[i].iter().copied().chain([bias[i]]))
        .collect();
    let mut chosen = Candidate::scalar(b, &entries);
    let bias_how = if which == ON_BASE {
        " on the base parameters' bodies (their values folded in)"
    } else {
        ""
    };
    let mut b_how = "";
    // B with its column wrenches in lanes beside the bias, where that costs less.
    let bias_ids: Vec<_> = bias.iter().map(|e| b.node(*e)).collect();
    for (on_base, l) in &forms.mass_matrix_lanes {
        let candidate = beside_bias(l.nodes(b), &bias_ids);
        if candidate.cost(&b.graph) < chosen.cost(&b.graph) {
            chosen = candidate;
            b_how = match on_base {
                true => BIAS_BESIDE_COLUMNS_ON_BASE,
                false => BIAS_BESIDE_COLUMNS,
            };
        }
    }
    let mut how = format!("{bias_how}{b_how}");
    // B and the bias with the alike subtrees in lanes, within the lane allowance (B dominates).
    if let Some((scalar, lanes)) = forms.alike.as_ref().map(|a| &a.mass_matrix_and_bias) {
        let in_lanes = Candidate::in_lanes(b, scalar, lanes.clone());
        if within_lane_allowance(in_lanes.cost(&b.graph), chosen.cost(&b.graph)) {
            (chosen, how) = (in_lanes, BLOCK_IN_LANES.to_string());
        }
    }
    let function = Function {
        name: "__mass_matrix_and_bias".into(),
        doc: format!(
            "(B(q), τ(q, q̇, 0)): the inertia matrix as `mass_matrix` and the bias of forward dynamics by\nNewton–Euler with q̈ = 0{how}, in one pass.",
        ),
        args: vec!["q", "qd"],
        output: Output::Blocks {
            rows: n,
            widths: vec![n, 1],
            entries: chosen.ids,
        },
        private: true,
        lanes: chosen.lanes,
    };
    (form, function)
}

/// B in lanes (n × n row-major entries, the lanes adding to the upper ones) and the bias as the
/// blocks [B | bias]: each lane read of an entry off the diagonal goes to it and its mirror.
fn beside_bias(columns: Candidate, bias: &[denavit_codegen::NodeId]) -> Candidate {
    let n = bias.len();
    let ids = (0..n)
        .flat_map(|i| {
            columns.ids[i * n..(i + 1) * n]
                .iter()
                .copied()
                .chain([bias[i]])
        })
        .collect();
    let mirrored = crate::generate::mirrored_beside_bias(n);
    let none = |_: usize| Vec::new();
    let lanes = columns
        .lanes
        .map(|l| Lanes::combine((l, &mirrored), (Lanes::default(), &none)));
    Candidate { ids, lanes }
}

/// B with the alike subtrees in lanes, when the tree has them and that form's instructions are
/// `within_lane_allowance` of the scalar B chosen (`scalar`).
fn mass_matrix_in_lanes(
    b: &mut Builder,
    forms: &DynamicsForms,
    scalar: &MassMatrixForm,
) -> Option<Function> {
    let in_lanes = &forms.alike.as_ref()?.mass_matrix;
    let n = scalar.entries.len();
    let doc = format!("{}{ALIKE_DOC}", mass_matrix_doc(n));
    crate::generate::mass_matrix_in_lanes(b, in_lanes, &scalar.entries, doc)
}

/// B in the scalar form chosen or with its column wrenches in lanes (a serial chain's), the
/// cheaper; the lanes compute the upper triangle's entries off the diagonal, the scalar part the
/// rest.
fn chain_mass_matrix(
    b: &mut Builder,
    forms: &DynamicsForms,
    scalar: &MassMatrixForm,
    n: usize,
) -> Planned {
    if forms.mass_matrix_lanes.is_empty() {
        return scalar_mass_matrix(scalar, n);
    }
    let mut candidates = vec![Candidate::scalar(b, &upper(&scalar.entries))];
    candidates.extend(forms.mass_matrix_lanes.iter().map(|(_, l)| l.nodes(b)));
    let (which, chosen) = cheapest(b, candidates);
    if which == 0 {
        return scalar_mass_matrix(scalar, n);
    }
    let on_base = forms.mass_matrix_lanes[which - 1].0;
    Function {
        name: "mass_matrix".into(),
        doc: format!(
            "{}{}{COLUMNS_IN_LANES}",
            mass_matrix_doc(n),
            on_base_bodies(on_base)
        ),
        args: args("mass_matrix"),
        output: Output::Matrix {
            rows: n,
            cols: n,
            entries: chosen.ids,
            symmetric: true,
        },
        private: false,
        lanes: chosen.lanes,
    }
    .into()
}

/// The scalar B in the form chosen.
fn scalar_mass_matrix(form: &MassMatrixForm, n: usize) -> Planned {
    Spec::rows(
        "mass_matrix",
        format!("{}{}", mass_matrix_doc(n), on_base_bodies(form.on_base)),
        args("mass_matrix"),
        &form.entries,
    )
    .symmetric()
    .into()
}

/// `mass_matrix`'s rustdoc, before how its form is made.
fn mass_matrix_doc(n: usize) -> String {
    format!("The inertia matrix B(q), {n} × {n}, symmetric: B(q) = Σ_i m_i J_P^(l_i)ᵀ J_P^(l_i) + J_O^(l_i)ᵀ R_i I_i R_iᵀ J_O^(l_i),\nplus gear²·I_m on b_ii (computed by the composite rigid body algorithm, Featherstone ch. 6).")
}

/// C in its cheapest form (closed, recursive, recursive in lanes).
fn coriolis(b: &mut Builder, forms: &DynamicsForms, n: usize) -> Function {
    let mut candidates: Vec<Candidate> = forms
        .coriolis
        .iter()
        .map(|c| Candidate::scalar(b, c))
        .collect();
    if let Some(l) = &forms.coriolis_lanes {
        candidates.push(l.nodes(b));
    }
    let (which, chosen) = cheapest(b, candidates);
    Function {
        name: "coriolis_matrix".into(),
        doc: coriolis_doc(which),
        args: args("coriolis_matrix"),
        output: Output::Matrix {
            rows: n,
            cols: n,
            entries: chosen.ids,
            symmetric: false,
        },
        private: false,
        lanes: chosen.lanes,
    }
}

/// g, τ and C q̇ with the alike subtrees in lanes, when the tree has them.
fn lane_vectors(forms: &DynamicsForms) -> [Option<&(Vec<Expr>, Lanes)>; 3] {
    match &forms.alike {
        Some(a) => a.vectors.each_ref().map(Some),
        None => [None; 3],
    }
}

/// A vector function (g, τ, C q̇) in the cheapest of its scalar forms and its form with the alike
/// subtrees in lanes (`in_lanes`, the last candidate).
fn vector(
    b: &mut Builder,
    forms: &[Vec<Expr>],
    in_lanes: Option<&(Vec<Expr>, Lanes)>,
    name: &str,
    doc: &str,
) -> Function {
    let mut candidates: Vec<Candidate> = forms.iter().map(|c| Candidate::scalar(b, c)).collect();
    if let Some((scalar, lanes)) = in_lanes {
        candidates.push(Candidate::in_lanes(b, scalar, lanes.clone()));
    }
    let (which, chosen) = cheapest(b, candidates);
    let how = if which == forms.len() {
        ALIKE_DOC.to_string()
    } else if which > ON_BASE {
        // g's forms from the first moments (`fixed.rs`): on the links, then on the base bodies.
        format!(
            "{GRAVITY_MOMENTS_DOC}{}",
            on_base_bodies(which == ON_BASE + 2)
        )
    } else if name == "gravity" {
        format!(
            "{GRAVITY_NEWTON_EULER_DOC}{}",
            on_base_bodies(which == ON_BASE)
        )
    } else {
        on_base_bodies(which == ON_BASE).to_string()
    };
    Function {
        name: name.into(),
        doc: format!("{doc}{how}"),
        args: args(name),
        output: Output::Vector(chosen.ids),
        private: false,
        lanes: chosen.lanes,
    }
}

/// (∂τ/∂q, ∂τ/∂q̇) in the cheapest of its scalar and vector forms.
fn dtau(b: &mut Builder, forms: &DynamicsForms, n: usize) -> Function {
    let mut candidates: Vec<Candidate> = forms
        .dtau
        .iter()
        .map(|(_, d)| Candidate::scalar(b, d))
        .collect();
    candidates.extend(forms.dtau_lanes.iter().map(|(_, l)| l.nodes(b)));
    if let Some((scalar, lanes)) = &forms.dtau_alike {
        candidates.push(Candidate::in_lanes(b, scalar, lanes.clone()));
    }
    let (which, chosen) = cheapest_within(b, candidates, 1.5);
    let scalar_forms = forms.dtau.iter().map(|(how, _)| *how);
    let mut hows = scalar_forms
        .chain(forms.dtau_lanes.iter().map(|(how, _)| *how))
        .chain([ALIKE_DTAU_DOC]);
    let how = hows.nth(which).expect("a form");
    Function {
        name: "__inverse_dynamics_derivatives".into(),
        doc: format!("(∂τ/∂q, ∂τ/∂q̇), each {n} × {n}, {how}."),
        args: vec!["q", "qd", "qdd"],
        output: Output::Blocks {
            rows: n,
            widths: vec![n, n],
            entries: chosen.ids,
        },
        private: true,
        lanes: chosen.lanes,
    }
}

const COLUMNS_IN_LANES: &str =
    "\nHere with the columns' wrenches carried to the base four at a time in 4-lane vectors.";
const ALIKE_DOC: &str = "\nHere with the alike subtrees of the root (a hand's fingers, say) four at a time in 4-lane vectors, one subtree a lane.";
const ALIKE_DTAU_DOC: &str = "by differentiation of the Newton–Euler expression graph, the alike subtrees of the root\n(a hand's fingers, say) four at a time in 4-lane vectors, one subtree a lane";
/// Said of forward dynamics' block when B's column wrenches are in lanes.
const BIAS_BESIDE_COLUMNS: &str =
    ",\nB with its columns' wrenches carried to the base four at a time in 4-lane vectors";
const BIAS_BESIDE_COLUMNS_ON_BASE: &str = ",\nB on the base parameters' bodies with its columns' wrenches carried to the base four at a time in 4-lane vectors";
/// Said of forward dynamics' block when B and the bias are in lanes.
const BLOCK_IN_LANES: &str =
    ", both with the alike subtrees of the root four at a time in 4-lane vectors";
const GRAVITY_DOC: &str =
    "The gravity torques g(q) on the left-hand side of the model: g_i = −Σ_j m_j g₀ᵀ J_P,i^(l_j)";
const GRAVITY_NEWTON_EULER_DOC: &str = "\n(computed by Newton–Euler with q̇ = q̈ = 0).";
const GRAVITY_MOMENTS_DOC: &str = "\n(computed from each subtree's mass M_i and first moment h_i about joint i: g_i = −(h_i × g₀)_z for a\nrevolute joint, −M_i g₀,z for a prismatic one, in joint i's axes; gravity carried out to the leaves and the\nfirst moments in to the base side by side).";
const TAU_DOC: &str = "The joint torques τ = B(q)q̈ + C(q, q̇)q̇ + F_v q̇ + F_c sgn(q̇) + g(q), by the recursive\nNewton–Euler algorithm (Featherstone, Rigid Body Dynamics Algorithms, ch. 5).";
const CORIOLIS_VECTOR_DOC: &str = "The Coriolis and centrifugal torques C(q, q̇)q̇, without forming C (by Newton–Euler with q̈ = 0\nand no gravity, friction or rotor).";

/// The rustdoc of C's form `which` (closed form, recursive, recursive in vector lanes).
fn coriolis_doc(which: usize) -> String {
    let christoffel = "The Coriolis and centrifugal matrix C(q, q̇), n × n, of the Christoffel symbols of B:\nc_ij = Σ_k ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k (computed by the recursive algorithm of Echeandía and Wensing, 2021, in joint frames";
    match which {
        0 => "The Coriolis and centrifugal matrix C(q, q̇), n × n, from the Christoffel symbols of B:\nC = ½(Ḃ + P − Pᵀ), Ḃ_ij = Σ_k ∂b_ij/∂q_k q̇_k, P_ij = Σ_k ∂b_ik/∂q_j q̇_k (B by the composite rigid body algorithm).".to_string(),
        1 => format!("{christoffel})."),
        _ => format!("{christoffel},\nthe wrenches carried from joint to joint four at a time in 4-lane vectors: one AVX register where the target has AVX and FMA,\ntwo SSE2 registers on other x86-64, a [f64; 4] elsewhere)."),
    }
}

/// The index of the form on the base parameters' bodies among the scalar forms of g, τ, C q̇ (where
/// it has one) and the bias, after Newton–Euler on expressions and on named ones.
const ON_BASE: usize = 2;

/// Said of B, g, τ or C q̇ when the form chosen is on the base parameters' bodies.
fn on_base_bodies(on_base: bool) -> &'static str {
    if on_base {
        "\nHere on the bodies of the base parameters, their values folded in (Khalil's customised Newton–Euler\nalgorithm: the regrouped parameters are zero, so their products are never formed)."
    } else {
        ""
    }
}

/// The generated functions in the file's order.
pub(super) fn table(
    robot: &Robot,
    linear: &LinearModel,
    pi: Vec<Expr>,
    tau_base: Vec<Expr>,
    k: &Kinematics,
    chosen: Chosen,
) -> Vec<Planned> {
    let n = robot.dof();
    let p = pi.len();
    let slotine_li =
        crate::dynamics::slotine_li::slotine_li_regressor(robot, linear, Options::default());
    let mut table: Vec<Planned> = vec![
        chosen.mass_matrix,
        chosen.gravity.into(),
        chosen.tau.into(),
        Spec::vector(
            "inverse_dynamics_base",
            format!("The joint torques τ = Y(q, q̇, q̈)·Π from base parameters Π (such as identified ones, {p} of them),\nby the customised Newton–Euler algorithm (Khalil and Kleinfinger): each base column's standard\nparameter carries its base parameters and the regrouped ones are zero."),
            args("inverse_dynamics_base"),
            tau_base,
        ).into(),
        Spec::matrix(
            "regressor",
            format!("The regressor Y(q, q̇, q̈), {n} × {p}, with τ = Y·Π for the base parameters Π\n({}).", linear.names.join(", ")),
            args("regressor"),
            (n, p),
            flat_rows(&linear.regressor),
        ).into(),
        Spec::vector(
            "base_parameters",
            format!("The {p} base parameters Π, so that regressor(q, q̇, q̈)·Π = inverse_dynamics(q, q̇, q̈)."),
            args("base_parameters"),
            pi,
        ).into(),
        Spec::matrix(
            "end_effector_pose",
            "The end-effector pose: the homogeneous transform base_from_end_effector (4 × 4).".into(),
            args("end_effector_pose"),
            (4, 4),
            k.pose.clone(),
        ).into(),
        Spec::matrix(
            "jacobian",
            format!("The end-effector geometric Jacobian in the base frame, 6 × {n}, rows [linear; angular]."),
            args("jacobian"),
            (6, n),
            k.jacobian.clone(),
        ).into(),
        chosen.coriolis.into(),
        chosen.dtau.into(),
        chosen.coriolis_vector.into(),
        Spec::matrix(
            "regressor_slotine_li",
            format!("The Slotine–Li regressor Y_r(q, q̇, q̇_r, q̈_r), {n} × {p}, with Y_r·Π = B(q)q̈_r + C(q, q̇)q̇_r + g(q) + friction(q̇)\nfor the base parameters Π of `regressor` (C of the Christoffel symbols, so that Ḃ − 2C is skew:\nthe adaptive law τ = Y_r·Π̂ − K_D s, dΠ̂/dt = −Γ Y_rᵀ s with s = q̇ − q̇_r is stable). Y_r(q, q̇, q̇, q̈) = Y(q, q̇, q̈)."),
            args("regressor_slotine_li"),
            (n, p),
            flat_rows(&slotine_li),
        ).into(),
    ];
    table.extend(energy(robot, linear, k, p));
    table.push(chosen.mass_matrix_and_bias.into());
    table.extend(leaves(k, n));
    table
}

/// The energies and their regressors (for `p` base parameters).
fn energy(robot: &Robot, linear: &LinearModel, k: &Kinematics, p: usize) -> Vec<Planned> {
    vec![
        Spec::vector(
            "kinetic_energy_regressor",
            format!("The kinetic energy's regressor y_T(q, q̇) ({p} entries): T = y_T·Π = ½ q̇ᵀB(q)q̇ for the base parameters Π of\n`regressor` (energy-based identification: the power balance needs no accelerations)."),
            args("kinetic_energy_regressor"),
            crate::dynamics::energy::kinetic_energy_regressor(robot, linear),
        ).into(),
        Spec::vector(
            "potential_energy_regressor",
            format!("The potential energy's regressor y_U(q) ({p} entries): U = y_U·Π + U₀ for the base parameters Π of\n`regressor`, with g(q) = ∂(y_U·Π)/∂q; the constant U₀ holds the standard parameters that the\nmodel does not see (a link's height on a vertical first axis), so only differences of U are given."),
            args("potential_energy_regressor"),
            crate::dynamics::energy::potential_energy_regressor(robot, linear),
        ).into(),
        Spec::vector(
            "__kinetic_energy",
            "T = ½ q̇ᵀB(q)q̇.".into(),
            vec!["q", "qd"],
            vec![k.kinetic],
        ).private().into(),
        Spec::vector(
            "__potential_energy",
            "U = −Σ_i m_i g₀ᵀ p_ci.".into(),
            vec!["q"],
            vec![k.potential],
        ).private().into(),
    ]
}

/// Each leaf frame's pose and Jacobian (behind `link_pose` and `link_jacobian`).
fn leaves(k: &Kinematics, n: usize) -> Vec<Planned> {
    let mut out = Vec::new();
    for (i, (pose, jac)) in k.leaf_kinematics.iter().enumerate() {
        let frame = &k.leaves[i].name;
        out.push(
            Spec::matrix(
                &format!("__link_pose_{i}"),
                format!("The pose of frame `{frame}` (see `link_pose`)."),
                vec!["q"],
                (4, 4),
                pose.clone(),
            )
            .private()
            .into(),
        );
        out.push(
            Spec::matrix(
                &format!("__link_jacobian_{i}"),
                format!("The Jacobian of frame `{frame}` (see `link_jacobian`)."),
                vec!["q"],
                (6, n),
                jac.clone(),
            )
            .private()
            .into(),
        );
    }
    out
}
