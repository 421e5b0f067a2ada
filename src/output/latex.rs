//! The LaTeX report in the seed's notation: b_{ij}, c_{ij}, g_i, and the model equations with
//! c_2, s_2, \dot{d}_1, \ddot{\vartheta}_2.

use super::{equations, Quantity};
use crate::dynamics::base::LinearModel;
use crate::dynamics::Dynamics;
use crate::expr::{latex_symbol, to_latex, Expr, LatexNames};
use crate::model::Robot;
use std::fmt::Write;

fn block(out: &mut String, title: &str, rows: &[(String, String)]) {
    let _ = writeln!(out, "% {title}");
    let _ = writeln!(out, "\\begin{{aligned}}");
    for (k, (lhs, rhs)) in rows.iter().enumerate() {
        let end = if k + 1 < rows.len() { " \\\\" } else { "" };
        let _ = writeln!(out, "{lhs} &= {rhs}{end}");
    }
    let _ = writeln!(out, "\\end{{aligned}}");
}

/// The joint variables' indices, so that sin and cos of joint i print as s_i and c_i.
pub fn latex_names(robot: &Robot) -> LatexNames {
    let mut names = LatexNames::default();
    for (i, s) in robot.q().into_iter().enumerate() {
        names.joints.insert(s, i + 1);
    }
    names
}

/// `(name, entry)` for each entry (the upper triangle only with `upper`), 1-based indices.
fn entries(
    m: &[Vec<Expr>],
    upper: bool,
    name: impl Fn(usize, usize) -> String,
    tex: &impl Fn(Expr) -> String,
) -> Vec<(String, String)> {
    let mut rows = Vec::new();
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate().skip(if upper { i } else { 0 }) {
            rows.push((name(i + 1, j + 1), tex(*e)));
        }
    }
    rows
}

pub fn latex(
    robot: &Robot,
    d: &Dynamics,
    linear: Option<&LinearModel>,
    only: &[Quantity],
) -> String {
    let n = d.dof;
    let names = latex_names(robot);
    let tex = |e: Expr| to_latex(e, &names);
    let mut out = String::new();
    let _ = writeln!(out, "% {}: {}", robot.name, robot.size_text());
    for q in only.iter().filter(|q| q.is_seed()) {
        match q {
            Quantity::B => {
                let rows = entries(&d.mass_matrix, true, |i, j| format!("b_{{{i}{j}}}"), &tex);
                block(&mut out, "inertia matrix B(q), symmetric", &rows);
            }
            Quantity::C if !d.options.coriolis => {
                let _ = writeln!(out, "% Coriolis and centrifugal terms neglected");
            }
            Quantity::C => {
                let rows = entries(
                    &d.coriolis_matrix,
                    false,
                    |i, j| format!("c_{{{i}{j}}}"),
                    &tex,
                );
                block(&mut out, "Coriolis and centrifugal matrix C(q, qd)", &rows);
            }
            Quantity::G => {
                let rows: Vec<_> = (0..n)
                    .map(|i| (format!("g_{{{}}}", i + 1), tex(d.gravity[i])))
                    .collect();
                block(&mut out, "gravity torques g(q)", &rows);
            }
            Quantity::Y => {
                let Some(m) = linear else { continue };
                let rows = entries(&m.regressor, false, |i, k| format!("y_{{{i},{k}}}"), &tex);
                block(&mut out, "regressor Y(q, qd, qdd), tau = Y Pi", &rows);
                let rows: Vec<_> = (0..m.parameters.len())
                    .map(|k| (format!("\\Pi_{{{}}}", k + 1), tex(m.parameters[k])))
                    .collect();
                let names: Vec<&str> = m.names.iter().map(String::as_str).collect();
                block(
                    &mut out,
                    &format!("base parameters ({})", names.join(", ")),
                    &rows,
                );
            }
            Quantity::Tau => {
                let lhs = equations(robot, d, tex, ("\\left(", "\\right)"), " ");
                let rows: Vec<_> = lhs
                    .into_iter()
                    .enumerate()
                    .map(|(i, lhs)| (lhs, latex_symbol(&format!("tau{}", i + 1))))
                    .collect();
                block(&mut out, "model equations", &rows);
            }
            _ => {}
        }
    }
    out
}
