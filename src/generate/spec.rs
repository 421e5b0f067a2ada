//! The table of generated functions: each one's name, rustdoc, arguments and output, either as
//! expressions still to be lowered into the graph (`Spec`) or as the nodes of the candidate that
//! `cheapest` chose (`Planned::Chosen`). The table's order is the generated file's order, and
//! lowering follows it, so the graph's nodes are numbered the same on every run.

use super::{flat_rows, Builder};
use crate::expr::Expr;
use denavit_codegen::{Function, Output};

/// How an output is returned.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Shape {
    /// An `SVector`.
    Vector,
    /// An `SMatrix`, row-major.
    Matrix,
    /// An `SMatrix` of which only the upper triangle is computed.
    Symmetric,
}

/// One generated function whose output is expressions.
pub(super) struct Spec {
    pub(super) name: String,
    pub(super) doc: String,
    pub(super) args: Vec<&'static str>,
    pub(super) rows: usize,
    pub(super) cols: usize,
    /// Row-major.
    pub(super) exprs: Vec<Expr>,
    pub(super) shape: Shape,
    pub(super) private: bool,
}

impl Spec {
    /// A `rows × cols` matrix of row-major `exprs`.
    pub(super) fn matrix(
        name: &str,
        doc: String,
        args: Vec<&'static str>,
        (rows, cols): (usize, usize),
        exprs: Vec<Expr>,
    ) -> Spec {
        Spec {
            name: name.into(),
            doc,
            args,
            rows,
            cols,
            exprs,
            shape: Shape::Matrix,
            private: false,
        }
    }

    /// A matrix given by its rows (as many columns as the first row).
    pub(super) fn rows(name: &str, doc: String, args: Vec<&'static str>, m: &[Vec<Expr>]) -> Spec {
        let size = (m.len(), m.first().map_or(0, Vec::len));
        Spec::matrix(name, doc, args, size, flat_rows(m))
    }

    pub(super) fn vector(name: &str, doc: String, args: Vec<&'static str>, v: Vec<Expr>) -> Spec {
        Spec {
            shape: Shape::Vector,
            ..Spec::matrix(name, doc, args, (v.len(), 1), v)
        }
    }

    /// Only its upper triangle computed (the matrix is symmetric).
    pub(super) fn symmetric(self) -> Spec {
        Spec {
            shape: Shape::Symmetric,
            ..self
        }
    }

    /// Not part of the public API (a public wrapper of the emitter calls it).
    pub(super) fn private(self) -> Spec {
        Spec {
            private: true,
            ..self
        }
    }

    /// The function, its expressions lowered into `b`'s graph.
    pub(super) fn lower(self, b: &mut Builder) -> Function {
        let entries = self.exprs.iter().map(|e| b.node(*e)).collect();
        let output = match self.shape {
            Shape::Vector => Output::Vector(entries),
            shape => Output::Matrix {
                rows: self.rows,
                cols: self.cols,
                entries,
                symmetric: shape == Shape::Symmetric,
            },
        };
        Function {
            name: self.name,
            doc: self.doc,
            args: self.args,
            output,
            private: self.private,
            lanes: None,
        }
    }
}

/// An entry of the table.
pub(super) enum Planned {
    /// Expressions to lower.
    Spec(Spec),
    /// A costed output, its chosen candidate already in the graph.
    Chosen(Function),
}

impl From<Spec> for Planned {
    fn from(s: Spec) -> Planned {
        Planned::Spec(s)
    }
}

impl From<Function> for Planned {
    fn from(f: Function) -> Planned {
        Planned::Chosen(f)
    }
}

/// The functions of a table, in its order.
pub(super) fn lower_all(table: Vec<Planned>, b: &mut Builder) -> Vec<Function> {
    table
        .into_iter()
        .map(|p| match p {
            Planned::Spec(s) => s.lower(b),
            Planned::Chosen(f) => f,
        })
        .collect()
}
