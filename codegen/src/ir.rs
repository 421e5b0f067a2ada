//! The code generator's input: a DAG of arithmetic nodes, children before parents.

/// A node's index in the graph.
pub type NodeId = usize;

/// One operation. Coefficients and exponents are exact rationals given as (numerator, denominator)
/// in f64 form for the emitted literals.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// A literal.
    Const(f64),
    /// An input: `q[i]`, `qd[i]`, `qdd[i]`, or a parameter field of the struct.
    Input(crate::emit::Input),
    /// constant + Σ coefficient·term
    Add(f64, Vec<(NodeId, f64)>),
    /// coefficient · Π base^exponent (integer exponents, or ½ for a square root).
    Mul(f64, Vec<(NodeId, Power)>),
    Sin(NodeId),
    Cos(NodeId),
    Tan(NodeId),
    Atan(NodeId),
    Atan2(NodeId, NodeId),
    Sign(NodeId),
}

/// An exponent in a product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Power {
    Int(i32),
    Sqrt,
    /// Any other rational exponent (as f64).
    Real(f64),
}

/// The DAG; `push` keeps children before parents by construction.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    pub nodes: Vec<Op>,
}

impl Graph {
    pub fn push(&mut self, op: Op) -> NodeId {
        self.nodes.push(op);
        self.nodes.len() - 1
    }
}
