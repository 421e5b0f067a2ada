//! The plain text report: entries in the text grammar, then the model equations grouped by
//! accelerations as the seed writes them.

use super::{equations, Quantity};
use crate::dynamics::base::{Grouping, LinearModel, NUMERIC_GROUPING_NOTE};
use crate::dynamics::Dynamics;
use crate::expr::{to_text, Expr};
use crate::model::{Convention, Robot};
use std::fmt::Write;

/// `  name = entry` for each entry (the upper triangle only with `upper`), 1-based indices.
fn entries(out: &mut String, m: &[Vec<Expr>], upper: bool, name: impl Fn(usize, usize) -> String) {
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate().skip(if upper { i } else { 0 }) {
            let _ = writeln!(out, "  {} = {}", name(i + 1, j + 1), to_text(*e));
        }
    }
}

pub fn text(
    robot: &Robot,
    d: &Dynamics,
    linear: Option<&LinearModel>,
    only: &[Quantity],
) -> String {
    let mut out = String::new();
    let n = d.dof;
    let names: Vec<String> = robot.q().iter().map(|s| s.name().to_string()).collect();
    let conv = match robot.convention {
        Convention::Dh => "standard DH",
        Convention::Mdh => "modified DH",
        Convention::Urdf => "URDF",
    };
    let _ = writeln!(
        out,
        "robot {} ({}, {conv}), q = [{}]",
        robot.name,
        robot.size_text(),
        names.join(", ")
    );
    for q in only.iter().filter(|q| q.is_seed()) {
        out.push('\n');
        match q {
            Quantity::B => {
                let _ = writeln!(out, "B(q), symmetric:");
                entries(&mut out, &d.mass_matrix, true, |i, j| format!("b{i}{j}"));
            }
            Quantity::C => {
                if !d.options.coriolis {
                    let _ = writeln!(out, "C(q, qd): neglected (--no-coriolis)");
                    continue;
                }
                let _ = writeln!(out, "C(q, qd):");
                entries(&mut out, &d.coriolis_matrix, false, |i, j| {
                    format!("c{i}{j}")
                });
            }
            Quantity::G => {
                let _ = writeln!(out, "g(q):");
                for i in 0..n {
                    let _ = writeln!(out, "  g{} = {}", i + 1, to_text(d.gravity[i]));
                }
            }
            Quantity::Y => {
                if let Some(m) = linear {
                    regressor(&mut out, m, n);
                }
            }
            Quantity::Tau => torques(&mut out, robot, d),
            _ => {}
        }
    }
    out
}

/// Y with its size and how it was grouped, then Π with each parameter's name.
fn regressor(out: &mut String, m: &LinearModel, n: usize) {
    let p = m.parameters.len();
    let _ = writeln!(out, "Y(q, qd, qdd), {n} x {p}, with tau = Y*Pi:");
    if m.grouping == Grouping::Numeric {
        let _ = writeln!(out, "  ({NUMERIC_GROUPING_NOTE})");
    }
    entries(out, &m.regressor, false, |i, k| format!("y{i}_{k}"));
    let _ = writeln!(out, "\nPi, {p} base parameters:");
    for k in 0..p {
        let _ = writeln!(
            out,
            "  Pi{} = {}    ({})",
            k + 1,
            to_text(m.parameters[k]),
            m.names[k]
        );
    }
}

/// τ, then the model equations grouped by accelerations and velocity products.
fn torques(out: &mut String, robot: &Robot, d: &Dynamics) {
    let n = d.dof;
    let _ = writeln!(out, "tau:");
    for i in 0..n {
        let _ = writeln!(out, "  tau{} = {}", i + 1, to_text(d.tau[i]));
    }
    let _ = writeln!(out, "\nmodel equations:");
    let lhs = equations(robot, d, to_text, ("(", ")"), "*");
    for (i, lhs) in lhs.iter().enumerate() {
        let _ = writeln!(out, "  {lhs} = tau{}", i + 1);
    }
}
