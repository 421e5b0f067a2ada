//! The flat trajectory plan as generated Rust: a struct holding the boundary states, t_f and ℓ,
//! with `coefficients()` (a_0..a_3, b_0..b_3) and `sample(t, s)` (x, y, θ, v and φ or ω at time
//! t, moving forward for s = 1 and in reverse for s = −1), from the expressions of `flat.rs`.

use super::flat::{flat_model, BOUNDARY};
use crate::expr::{free_symbols, Symbol};
use crate::generate::{struct_name, Builder};
use denavit_codegen::{arg, generate_plain_file, PlainCode, PlainFunction};
use rustc_hash::FxHashMap;

/// The generated source for `model`'s plan.
pub fn flat_source(model: &str) -> Result<String, super::MobileError> {
    let m = flat_model(model)?;
    let mut inputs = FxHashMap::default();
    inputs.insert(Symbol::new("t"), arg("t"));
    inputs.insert(Symbol::new("s"), arg("s"));
    let mut b = Builder::new(inputs);
    let coefficients: Vec<_> = m.a.iter().chain(&m.b).map(|e| b.node(*e)).collect();
    let sample: Vec<_> = m.trajectory.iter().map(|e| b.node(*e)).collect();
    let mut fields: Vec<String> = BOUNDARY.iter().map(|s| s.to_string()).collect();
    fields.push("t_f".into());
    let used = free_symbols(m.trajectory.iter().copied());
    if used.contains(&Symbol::new("l")) {
        fields.push("l".into());
    }
    let last = if m.input == "phi" {
        "φ = atan(ℓ(ẋÿ − ẏẍ)/v³), the steering angle"
    } else {
        "ω = (ẋÿ − ẏẍ)/v², the turning rate"
    };
    let code = PlainCode {
        struct_name: struct_name(&format!("{model}_flat_plan")),
        doc: format!(
            "A flat trajectory of the {model}: cubics x(t) = Σ a_k t^k, y(t) = Σ b_k t^k from\n\
             q_i = (x_i, y_i, θ_i, v_i) at t = 0 to q_f = (x_f, y_f, θ_f, v_f) at t = t_f."
        ),
        fields,
        graph: b.graph,
        functions: vec![
            PlainFunction {
                name: "coefficients".into(),
                doc: "The coefficients [a_0, a_1, a_2, a_3, b_0, b_1, b_2, b_3] in closed form\n\
                      (a_0 = x_i, a_1 = v_i cos θ_i, and the seed's 4×4 solve for the others)."
                    .into(),
                args: Vec::new(),
                outputs: coefficients,
            },
            PlainFunction {
                name: "sample".into(),
                doc: format!(
                    "The state and input at time t: [x, y, θ, v, {}], with\n\
                     θ = atan2(s ẏ, s ẋ), v = s √(ẋ² + ẏ²) and {last}.\n\
                     s = 1 moving forward, −1 in reverse (the sign of v; it flips where the\n\
                     plan stops, ẋ = ẏ = 0, where the recovery is singular).",
                    m.input
                ),
                args: vec!["t".into(), "s".into()],
                outputs: sample,
            },
        ],
    };
    generate_plain_file(
        &code,
        &format!("The {model}'s flat trajectory plan (denavit mobile flat)."),
    )
    .map_err(super::MobileError::Emit)
}
