//! The further quantities that `derive --only` prints besides B, C, g, τ and Y (C q̇, ∂τ/∂q and
//! ∂τ/∂q̇, the Slotine–Li regressor, the energies and their regressors): named blocks of
//! expressions, printed alike in text, LaTeX and JSON after the others.

use crate::expr::{to_latex, to_text, Expr, LatexNames};
use std::fmt::Write;

/// How a block's entries are laid out and named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One entry, named by the block's symbol (`T`).
    Scalar,
    /// One row of entries, `cqd1`, `cqd2`, ….
    Vector,
    /// Rows of entries, `dtau_dq1_2`.
    Matrix,
}

/// One block: its JSON key, its heading, its entries' stem in text and in LaTeX, its entries.
pub struct Extra {
    pub key: &'static str,
    pub title: &'static str,
    pub text: &'static str,
    pub latex: &'static str,
    pub shape: Shape,
    /// Scalar: [[e]]; Vector: one row; Matrix: the rows.
    pub rows: Vec<Vec<Expr>>,
}

impl Extra {
    /// Each entry with its names in text and in LaTeX (1-based indices).
    fn entries(&self) -> Vec<(String, String, Expr)> {
        let mut out = Vec::new();
        for (i, row) in self.rows.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let (t, l) = match self.shape {
                    Shape::Scalar => (self.text.to_string(), self.latex.to_string()),
                    Shape::Vector => (
                        format!("{}{}", self.text, j + 1),
                        format!("{}_{{{}}}", self.latex, j + 1),
                    ),
                    Shape::Matrix => (
                        format!("{}{}_{}", self.text, i + 1, j + 1),
                        format!("{}_{{{},{}}}", self.latex, i + 1, j + 1),
                    ),
                };
                out.push((t, l, *e));
            }
        }
        out
    }
}

/// `title:` then `  name = entry` per entry, for each block.
pub fn extras_text(extras: &[Extra]) -> String {
    let mut out = String::new();
    for x in extras {
        let _ = writeln!(out, "\n{}:", x.title);
        for (name, _, e) in x.entries() {
            let _ = writeln!(out, "  {name} = {}", to_text(e));
        }
    }
    out
}

/// One `aligned` block per quantity, as the LaTeX report writes B and C.
pub fn extras_latex(extras: &[Extra], names: &LatexNames) -> String {
    let mut out = String::new();
    for x in extras {
        let _ = writeln!(out, "% {}", x.title);
        let _ = writeln!(out, "\\begin{{aligned}}");
        let entries = x.entries();
        for (k, (_, name, e)) in entries.iter().enumerate() {
            let end = if k + 1 < entries.len() { " \\\\" } else { "" };
            let _ = writeln!(out, "{name} &= {}{end}", to_latex(*e, names));
        }
        let _ = writeln!(out, "\\end{{aligned}}");
    }
    out
}

/// Each block under its key: an expression string, an array, or an array of rows.
#[cfg(feature = "cli")]
pub fn extras_json(obj: &mut serde_json::Map<String, serde_json::Value>, extras: &[Extra]) {
    use serde_json::Value;
    let s = |e: &Expr| Value::String(to_text(*e));
    for x in extras {
        let v = match x.shape {
            Shape::Scalar => s(&x.rows[0][0]),
            Shape::Vector => Value::Array(x.rows[0].iter().map(s).collect()),
            Shape::Matrix => Value::Array(
                x.rows
                    .iter()
                    .map(|r| Value::Array(r.iter().map(s).collect()))
                    .collect(),
            ),
        };
        obj.insert(x.key.into(), v);
    }
}
