//! The rules on a robot's values, written once. Each reader (the TOML file's, the URDF file's and
//! the inline macro's) reads a value, asks the rule here, and puts the location it knows (file,
//! line and key, or the macro's token) on the error kind it gets back.

use super::{joint_variable_names, JointType, ModelErrorKind};
use crate::expr::{constant_value, Expr};
use crate::spatial::M3;

/// Names of the expression grammar that cannot name a joint.
pub const RESERVED_NAMES: &[&str] = &["pi", "sin", "cos", "tan", "sqrt", "atan", "atan2", "sign"];

/// Relative tolerance of the inertia checks, times the largest entry.
const TOLERANCE: f64 = 1e-12;

/// A mass, a rotor's inertia or a friction coefficient (`what`): when it is a number, it is not
/// negative.
pub fn not_negative(x: Expr, what: &str) -> Result<(), ModelErrorKind> {
    match constant_value(x) {
        Some(v) if v < 0.0 => Err(ModelErrorKind::Negative { what: what.into() }),
        _ => Ok(()),
    }
}

/// An inertia that breaks a rule: the kind, and the entry at fault (an index into
/// `keys::INERTIA`) when it is one entry.
#[derive(Debug)]
pub struct InertiaFault {
    pub entry: Option<usize>,
    pub kind: ModelErrorKind,
}

/// When every entry is a number: a diagonal without negative entries, and a positive
/// semidefinite matrix (within a relative 1e-12).
pub fn inertia(m: &M3<Expr>) -> Result<(), InertiaFault> {
    let Some(v) = numeric(m) else { return Ok(()) };
    let largest = largest(&v);
    if let Some(k) = (0..3).find(|&k| v[k][k] < -TOLERANCE * largest) {
        let what = format!("inertia: {} = {}", super::keys::INERTIA[k], m[k][k]);
        let kind = ModelErrorKind::Negative { what };
        return Err(InertiaFault {
            entry: Some(k),
            kind,
        });
    }
    if !positive_semidefinite(&v, largest) {
        let kind = ModelErrorKind::InertiaNotSemidefinite;
        return Err(InertiaFault { entry: None, kind });
    }
    Ok(())
}

/// Whether an inertia tensor whose entries are all numbers is positive semidefinite (`None` when
/// one is symbolic).
pub fn inertia_semidefinite(m: &M3<Expr>) -> Option<bool> {
    let v = numeric(m)?;
    Some(positive_semidefinite(&v, largest(&v)))
}

fn numeric(m: &M3<Expr>) -> Option<[[f64; 3]; 3]> {
    let mut v = [[0.0; 3]; 3];
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            v[i][j] = constant_value(*e)?;
        }
    }
    Some(v)
}

fn largest(v: &[[f64; 3]; 3]) -> f64 {
    v.iter().flatten().fold(0.0_f64, |acc, x| acc.max(x.abs()))
}

/// All principal minors of the symmetric matrix are ≥ 0, up to `TOLERANCE` relative to `largest`
/// (its largest entry in magnitude), scaled to each minor's degree.
fn positive_semidefinite(m: &[[f64; 3]; 3], largest: f64) -> bool {
    let tol = |degree: i32| -TOLERANCE * largest.powi(degree);
    let minor2 = |i: usize, j: usize| m[i][i] * m[j][j] - m[i][j] * m[j][i];
    let det = m[0][0] * minor2(1, 2) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    (0..3).all(|i| m[i][i] >= tol(1))
        && [(0, 1), (0, 2), (1, 2)]
            .iter()
            .all(|&(i, j)| minor2(i, j) >= tol(2))
        && det >= tol(3)
}

/// A joint's name: an identifier (ASCII letters, digits and `_`, not starting with a digit) that
/// is not a name of the expression grammar.
pub fn joint_name(name: &str) -> Result<(), ModelErrorKind> {
    let mut chars = name.chars();
    let identifier = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        let name = name.to_string();
        return Err(ModelErrorKind::NotAnIdentifier { name });
    }
    if RESERVED_NAMES.contains(&name) {
        let name = name.to_string();
        return Err(ModelErrorKind::ReservedName { name });
    }
    Ok(())
}

/// The DH key that is a joint's own variable (θ of a revolute joint, d of a prismatic one), which
/// the joint cannot take as a constant, and the error of writing it.
pub fn own_variable(kind: JointType) -> (&'static str, ModelErrorKind) {
    let (key, joint) = match kind {
        JointType::Revolute => ("theta", "revolute"),
        JointType::Prismatic => ("d", "prismatic"),
    };
    (key, ModelErrorKind::OwnVariableWritten { key, joint })
}

/// Every name that a constant of a robot whose joints are named `names` (in order; `None`:
/// unnamed) may not use: the joints' variables, and the numbered defaults `q{i}`, `qd{i}`,
/// `qdd{i}` of every index.
pub fn joint_variable_set(names: &[Option<&str>]) -> Vec<String> {
    let numbered = (1..=names.len()).flat_map(|i| joint_variable_names(i, None));
    let named = names
        .iter()
        .flatten()
        .flat_map(|n| joint_variable_names(0, Some(n)));
    numbered.chain(named).collect()
}

/// The joint variables of joints named `names` are distinct: else the joint (0-based) whose
/// variable an earlier joint already has.
pub fn distinct_joint_variables(names: &[Option<&str>]) -> Result<(), (usize, ModelErrorKind)> {
    let mut seen: Vec<(String, usize)> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        for v in joint_variable_names(i + 1, *name) {
            if let Some((_, j)) = seen.iter().find(|(w, _)| *w == v) {
                let kind = ModelErrorKind::JointVariableReused { name: v, joint: *j };
                return Err((i, kind));
            }
            seen.push((v, i + 1));
        }
    }
    Ok(())
}

/// A numeric or symbolic inertia written as a 3×3 array is symmetric: else the entry (row,
/// column, 0-based, below the diagonal) that differs from its mirror.
pub fn symmetric(m: &M3<Expr>) -> Result<(), ((usize, usize), ModelErrorKind)> {
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if m[i][j] != m[j][i] {
            let kind = ModelErrorKind::InertiaNotSymmetric {
                row: i + 1,
                column: j + 1,
                upper: m[i][j].to_string(),
                lower: m[j][i].to_string(),
            };
            return Err(((j, i), kind));
        }
    }
    Ok(())
}
