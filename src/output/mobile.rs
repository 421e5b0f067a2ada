//! Printing the wheeled-robot results: the constraint analysis (Pfaffian form, kinematic model,
//! Lie brackets, accessibility rank, verdict), the linearising law and the flat trajectory plan,
//! as text, LaTeX or JSON, and the plan's samples as CSV.

use crate::expr::{to_latex, to_text, Expr, LatexNames};
use crate::mobile::constraints::Analysis;
use crate::mobile::flat::{FlatPlan, Sample};
use crate::mobile::linearize::Linearization;
use serde_json::{json, Map, Value};
use std::fmt::Write;

fn vec_text(v: &[Expr]) -> String {
    format!(
        "[{}]",
        v.iter().map(|e| to_text(*e)).collect::<Vec<_>>().join(", ")
    )
}

fn tex(e: Expr) -> String {
    to_latex(e, &LatexNames::default())
}

fn column_latex(v: &[Expr]) -> String {
    let rows: Vec<String> = v.iter().map(|e| tex(*e)).collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    )
}

fn inputs(a: &Analysis) -> Vec<String> {
    let m = a.kinematic_model.len();
    if a.system.inputs.len() == m {
        a.system.inputs.clone()
    } else {
        (1..=m).map(|j| format!("u{j}")).collect()
    }
}

fn verdict(a: &Analysis) -> String {
    let n = a.system.coordinates.len();
    let k = a.constraint_count();
    if a.holonomic {
        "holonomic: the distribution of G is involutive (no bracket adds a direction)".into()
    } else if a.accessibility_rank == n {
        format!(
            "nonholonomic: the brackets raise the rank from {} to {n}, so every coordinate is reachable",
            n - k
        )
    } else {
        format!(
            "partially nonholonomic: rank {} of {n}, so {} of the {k} constraints integrate",
            a.accessibility_rank,
            n - a.accessibility_rank
        )
    }
}

fn names(a: &Analysis) -> Vec<String> {
    a.system
        .coordinates
        .iter()
        .map(|s| s.name().to_string())
        .collect()
}

pub fn constraints_text(a: &Analysis) -> String {
    let mut out = String::new();
    let n = a.system.coordinates.len();
    let _ = writeln!(
        out,
        "{}: Pfaffian constraints A(q) qd = 0, q = [{}]",
        a.system.name,
        names(a).join(", ")
    );
    for (i, r) in a.system.rows.iter().enumerate() {
        let note = if a.independent.contains(&i) {
            ""
        } else {
            "   (redundant)"
        };
        let _ = writeln!(out, "  a{} = {}{note}", i + 1, vec_text(r));
    }
    let _ = writeln!(
        out,
        "kinematic model: qd = G(q) u, u = [{}]",
        inputs(a).join(", ")
    );
    for g in &a.kinematic_model {
        let _ = writeln!(out, "  {} = {}", g.name, vec_text(&g.vector));
    }
    let _ = writeln!(out, "Lie brackets:");
    if a.brackets.is_empty() {
        let _ = writeln!(out, "  (none needed)");
    }
    for (b, raises) in &a.brackets {
        let note = if *raises { "   (a new direction)" } else { "" };
        let _ = writeln!(out, "  {} = {}{note}", b.name, vec_text(&b.vector));
    }
    let _ = writeln!(out, "accessibility rank: {} of {n}", a.accessibility_rank);
    let _ = writeln!(out, "verdict: {}", verdict(a));
    for i in &a.integrals {
        let _ = writeln!(
            out,
            "  integral of a{}: {} = const (integrating factor {})",
            i.constraint + 1,
            to_text(i.function),
            to_text(i.factor)
        );
    }
    if a.holonomic && a.integrals.len() < a.constraint_count() {
        let _ = writeln!(
            out,
            "  (an integral not found in closed form: no integrating factor among 1 and 1/a_k)"
        );
    }
    out
}

pub fn constraints_latex(a: &Analysis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "% {}", a.system.name);
    let rows: Vec<String> = a
        .system
        .rows
        .iter()
        .map(|r| r.iter().map(|e| tex(*e)).collect::<Vec<_>>().join(" & "))
        .collect();
    let q: Vec<Expr> = a
        .system
        .coordinates
        .iter()
        .map(|s| Expr::symbol(*s))
        .collect();
    let qd: Vec<String> = q.iter().map(|e| format!("\\dot{{{}}}", tex(*e))).collect();
    let _ = writeln!(
        out,
        "\\begin{{bmatrix}} {} \\end{{bmatrix}} \\begin{{bmatrix}} {} \\end{{bmatrix}} = 0",
        rows.join(" \\\\ "),
        qd.join(" \\\\ ")
    );
    let _ = writeln!(out, "\\begin{{aligned}}");
    for g in &a.kinematic_model {
        let _ = writeln!(
            out,
            "g_{{{}}} &= {} \\\\",
            &g.name[1..],
            column_latex(&g.vector)
        );
    }
    for (b, raises) in &a.brackets {
        let name = b
            .name
            .replace('g', "g_")
            .replace('[', "\\left[")
            .replace(']', "\\right]");
        let mark = if *raises { " \\quad \\text{(new)}" } else { "" };
        let _ = writeln!(out, "{name} &= {}{mark} \\\\", column_latex(&b.vector));
    }
    let _ = writeln!(
        out,
        "\\operatorname{{rank}} &= {} \\quad \\text{{({})}}",
        a.accessibility_rank,
        if a.holonomic {
            "holonomic"
        } else {
            "nonholonomic"
        }
    );
    let _ = writeln!(out, "\\end{{aligned}}");
    for i in &a.integrals {
        let _ = writeln!(out, "{} = \\text{{const}}", tex(i.function));
    }
    out
}

pub fn constraints_json(a: &Analysis) -> String {
    let s = |e: &Expr| Value::String(to_text(*e));
    let n = a.system.coordinates.len();
    let g: Vec<Value> = (0..n)
        .map(|i| Value::Array(a.kinematic_model.iter().map(|f| s(&f.vector[i])).collect()))
        .collect();
    let v = json!({
        "name": a.system.name,
        "coordinates": names(a),
        "A": a.system.rows.iter().map(|r| r.iter().map(s).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "inputs": inputs(a),
        "G": g,
        "brackets": a.brackets.iter().map(|(b, raises)| json!({
            "name": b.name,
            "vector": b.vector.iter().map(s).collect::<Vec<_>>(),
            "new_direction": raises,
        })).collect::<Vec<_>>(),
        "accessibility_rank": a.accessibility_rank,
        "holonomic": a.holonomic,
        "integrals": a.integrals.iter().map(|i| s(&i.function)).collect::<Vec<_>>(),
        "verdict": verdict(a),
    });
    format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
}

pub fn linearize_text(l: &Linearization) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: P = {} (a point at distance eps along the heading)",
        l.model,
        vec_text(&l.point)
    );
    let m = &l.input_map;
    let _ = writeln!(
        out,
        "Pd = M(theta) [v, omega], M = [{}; {}]",
        vec_text(&m[0]),
        vec_text(&m[1])
    );
    let _ = writeln!(out, "v = {}", to_text(l.v));
    let _ = writeln!(out, "omega = {}", to_text(l.omega));
    if let Some(phi) = l.phi {
        let _ = writeln!(out, "phi = {}", to_text(phi));
    }
    let _ = writeln!(
        out,
        "closed loop: xd_P = {}, yd_P = {}",
        to_text(l.closed_loop[0]),
        to_text(l.closed_loop[1])
    );
    for (s, dynamics) in &l.hidden_states {
        let _ = writeln!(
            out,
            "hidden state: {} (not controlled), {}_d = {}",
            s.name(),
            s.name(),
            to_text(*dynamics)
        );
    }
    out
}

pub fn linearize_latex(l: &Linearization) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "% {}: feedback linearisation of P", l.model);
    let _ = writeln!(out, "\\begin{{aligned}}");
    let _ = writeln!(out, "v &= {} \\\\", tex(l.v));
    let _ = writeln!(out, "\\omega &= {} \\\\", tex(l.omega));
    if let Some(phi) = l.phi {
        let _ = writeln!(out, "\\varphi &= {} \\\\", tex(phi));
    }
    let _ = writeln!(out, "\\dot{{x}}_{{P}} &= {} \\\\", tex(l.closed_loop[0]));
    let _ = writeln!(out, "\\dot{{y}}_{{P}} &= {}", tex(l.closed_loop[1]));
    let _ = writeln!(out, "\\end{{aligned}}");
    out
}

pub fn linearize_json(l: &Linearization) -> String {
    let mut obj = Map::new();
    obj.insert("model".into(), json!(l.model));
    obj.insert(
        "point".into(),
        json!(l.point.iter().map(|e| to_text(*e)).collect::<Vec<_>>()),
    );
    obj.insert("v".into(), json!(to_text(l.v)));
    obj.insert("omega".into(), json!(to_text(l.omega)));
    if let Some(phi) = l.phi {
        obj.insert("phi".into(), json!(to_text(phi)));
    }
    obj.insert(
        "closed_loop".into(),
        json!(l
            .closed_loop
            .iter()
            .map(|e| to_text(*e))
            .collect::<Vec<_>>()),
    );
    obj.insert(
        "hidden_states".into(),
        json!(l
            .hidden_states
            .iter()
            .map(|(s, _)| s.name().to_string())
            .collect::<Vec<_>>()),
    );
    let dynamics: Map<String, Value> = l
        .hidden_states
        .iter()
        .map(|(s, e)| (s.name().to_string(), json!(to_text(*e))))
        .collect();
    obj.insert("hidden_dynamics".into(), Value::Object(dynamics));
    format!(
        "{}\n",
        serde_json::to_string_pretty(&Value::Object(obj)).unwrap_or_default()
    )
}

fn stops(p: &FlatPlan) -> String {
    let s = p.singularities();
    if s.is_empty() {
        return String::new();
    }
    let times: Vec<String> = s.iter().map(|t| format!("{t}")).collect();
    format!(
        "the plan stops (v = 0) at t = {}: theta and the inputs are singular there{}",
        times.join(", "),
        if p.reverses() {
            ", and the robot reverses"
        } else {
            ""
        }
    )
}

/// A warning for stderr when the plan passes through v = 0.
pub fn flat_warning(p: &FlatPlan) -> Option<String> {
    let s = stops(p);
    (!s.is_empty()).then_some(s)
}

pub fn flat_text(p: &FlatPlan) -> String {
    let mut out = String::new();
    let m = &p.model;
    let _ = writeln!(
        out,
        "{}: flat outputs x(t) = a0 + a1 t + a2 t^2 + a3 t^3, y(t) = b0 + ... + b3 t^3",
        m.model
    );
    for (k, e) in m.a.iter().enumerate() {
        let _ = writeln!(out, "a{k} = {} = {}", to_text(*e), p.a[k]);
    }
    for (k, e) in m.b.iter().enumerate() {
        let _ = writeln!(out, "b{k} = {} = {}", to_text(*e), p.b[k]);
    }
    let s = stops(p);
    if !s.is_empty() {
        let _ = writeln!(out, "warning: {s}");
    }
    out
}

pub fn flat_latex(p: &FlatPlan) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "% {}: flat trajectory, t_f = {}", p.model.model, p.tf);
    let _ = writeln!(out, "\\begin{{aligned}}");
    let rows: Vec<String> = p
        .model
        .a
        .iter()
        .zip(&p.a)
        .enumerate()
        .map(|(k, (e, v))| format!("a_{{{k}}} &= {} = {v}", tex(*e)))
        .chain(
            p.model
                .b
                .iter()
                .zip(&p.b)
                .enumerate()
                .map(|(k, (e, v))| format!("b_{{{k}}} &= {} = {v}", tex(*e))),
        )
        .collect();
    let _ = writeln!(out, "{}", rows.join(" \\\\\n"));
    let _ = writeln!(out, "\\end{{aligned}}");
    out
}

pub fn flat_json(p: &FlatPlan) -> String {
    let v = json!({
        "model": p.model.model,
        "qi": p.qi,
        "qf": p.qf,
        "t_f": p.tf,
        "l": p.l,
        "a": p.a,
        "b": p.b,
        "a_closed_form": p.model.a.iter().map(|e| to_text(*e)).collect::<Vec<_>>(),
        "b_closed_form": p.model.b.iter().map(|e| to_text(*e)).collect::<Vec<_>>(),
        "singular_times": p.singularities(),
        "reverses": p.reverses(),
    });
    format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
}

/// The samples as CSV: `t,x,y,theta,v,phi` (or `omega` for the unicycle).
pub fn flat_csv(p: &FlatPlan, samples: &[Sample]) -> String {
    let mut out = format!("t,x,y,theta,v,{}\n", p.model.input);
    for s in samples {
        // + 0.0 prints −0 as 0.
        let row = [s.t, s.x, s.y, s.theta, s.v, s.input].map(|v| (v + 0.0).to_string());
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}
