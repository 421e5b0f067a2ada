//! Printing the interaction-control results: the constraints of a contact task with its
//! selection matrices, and a force controller design, as text, LaTeX or JSON.

use crate::expr::{to_latex, to_text, Expr, LatexNames};
use crate::force::design::{Design, Scheme};
use crate::force::tasks::Constraints;
use crate::force::tf::Tf;
use serde_json::{json, Map, Value};
use std::fmt::Write;

fn diag(d: &[u8]) -> Vec<Vec<u8>> {
    (0..d.len())
        .map(|i| {
            (0..d.len())
                .map(|j| if i == j { d[i] } else { 0 })
                .collect()
        })
        .collect()
}

fn direction_names(c: &Constraints) -> Vec<String> {
    c.directions
        .iter()
        .map(|(angular, a)| format!("{}{}", if *angular { "r" } else { "" }, a.name()))
        .collect()
}

pub fn constraints_text(c: &Constraints) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "task: {}", c.task);
    let _ = writeln!(
        out,
        "directions (contact frame): {}",
        direction_names(c).join(", ")
    );
    let _ = writeln!(out, "natural constraints:");
    for k in &c.natural {
        let _ = writeln!(out, "  {}", k.text());
    }
    let _ = writeln!(out, "artificial constraints:");
    for k in &c.artificial {
        let _ = writeln!(out, "  {}", k.text());
    }
    let list = |d: &[u8]| d.iter().map(u8::to_string).collect::<Vec<_>>().join(", ");
    let _ = writeln!(out, "S_force = diag({})", list(&c.s_force));
    let _ = writeln!(out, "S_velocity = diag({})", list(&c.s_velocity));
    out
}

pub fn constraints_latex(c: &Constraints) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "% {}", c.task);
    for (title, list) in [("natural", &c.natural), ("artificial", &c.artificial)] {
        let _ = writeln!(out, "% {title} constraints");
        let rows: Vec<String> = list.iter().map(|k| k.latex()).collect();
        let _ = writeln!(
            out,
            "\\begin{{gathered}}\n{}\n\\end{{gathered}}",
            rows.join(" \\\\\n")
        );
    }
    for (name, d) in [("S_f", &c.s_force), ("S_v", &c.s_velocity)] {
        let rows: Vec<String> = diag(d)
            .iter()
            .map(|r| r.iter().map(u8::to_string).collect::<Vec<_>>().join(" & "))
            .collect();
        let _ = writeln!(
            out,
            "{name} = \\begin{{bmatrix}} {} \\end{{bmatrix}}",
            rows.join(" \\\\ ")
        );
    }
    out
}

pub fn constraints_json(c: &Constraints) -> String {
    let v = json!({
        "task": c.task.to_string(),
        "directions": direction_names(c),
        "natural": c.natural.iter().map(|k| k.text()).collect::<Vec<_>>(),
        "artificial": c.artificial.iter().map(|k| k.text()).collect::<Vec<_>>(),
        "S_force": diag(&c.s_force),
        "S_velocity": diag(&c.s_velocity),
    });
    format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default())
}

fn scheme_name(d: &Design) -> String {
    match d.scheme {
        Scheme::Explicit => "explicit force control, rigid surface (G_f(s) = 1)".into(),
        Scheme::Implicit { zero_ratio } => format!(
            "implicit force control around a position PID, rigid surface, zero ratio k_if/k_pf = {zero_ratio}"
        ),
    }
}

fn tf_text(t: &Tf) -> String {
    to_text(t.expr(Expr::sym("s")))
}

fn tf_latex(t: &Tf) -> String {
    let names = LatexNames::default();
    let (n, d) = (t.numerator(), t.denominator());
    if d.is_one() {
        return to_latex(n, &names);
    }
    format!(
        "\\frac{{{}}}{{{}}}",
        to_latex(n, &names),
        to_latex(d, &names)
    )
}

pub fn design_text(d: &Design) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}, bandwidth {} rad/s", scheme_name(d), d.bandwidth);
    for (name, t) in &d.blocks {
        let _ = writeln!(out, "{name}(s) = {}", tf_text(t));
    }
    let _ = writeln!(
        out,
        "high-frequency approximation: L_f(s) = {}",
        tf_text(&d.approximation)
    );
    let _ = writeln!(out, "k_pf = {}", d.k_pf);
    let _ = writeln!(out, "k_if = {}", d.k_if);
    let _ = writeln!(out, "crossover = {:.4} rad/s", d.crossover);
    let _ = writeln!(out, "phase_margin = {:.2} deg", d.phase_margin);
    out
}

pub fn design_latex(d: &Design) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "% {}, bandwidth {} rad/s", scheme_name(d), d.bandwidth);
    let _ = writeln!(out, "\\begin{{aligned}}");
    for (name, t) in &d.blocks {
        let lhs = name.replace("_f", "_{f}");
        let _ = writeln!(out, "{lhs}(s) &= {} \\\\", tf_latex(t));
    }
    let _ = writeln!(
        out,
        "L_{{f}}(s) &\\approx {} \\\\",
        tf_latex(&d.approximation)
    );
    let _ = writeln!(out, "k_{{pf}} &= {} \\\\", d.k_pf);
    let _ = writeln!(out, "k_{{if}} &= {} \\\\", d.k_if);
    let _ = writeln!(
        out,
        "\\omega_{{c}} &= {:.4}\\ \\mathrm{{rad/s}} \\\\",
        d.crossover
    );
    let _ = writeln!(out, "\\varphi_{{m}} &= {:.2}^\\circ", d.phase_margin);
    let _ = writeln!(out, "\\end{{aligned}}");
    out
}

pub fn design_json(d: &Design) -> String {
    let mut tfs = Map::new();
    for (name, t) in &d.blocks {
        tfs.insert(name.to_string(), Value::String(tf_text(t)));
    }
    let mut obj = Map::new();
    let scheme = match d.scheme {
        Scheme::Explicit => "explicit",
        Scheme::Implicit { .. } => "implicit",
    };
    obj.insert("scheme".into(), json!(scheme));
    obj.insert("bandwidth".into(), json!(d.bandwidth));
    if let Scheme::Implicit { zero_ratio } = d.scheme {
        obj.insert("zero_ratio".into(), json!(zero_ratio));
    }
    obj.insert("k_pf".into(), json!(d.k_pf));
    obj.insert("k_if".into(), json!(d.k_if));
    obj.insert("crossover".into(), json!(d.crossover));
    obj.insert("phase_margin".into(), json!(d.phase_margin));
    obj.insert("transfer_functions".into(), Value::Object(tfs));
    obj.insert("approximation".into(), json!(tf_text(&d.approximation)));
    format!(
        "{}\n",
        serde_json::to_string_pretty(&Value::Object(obj)).unwrap_or_default()
    )
}
