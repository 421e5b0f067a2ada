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

impl Graph {
    /// Every node's value, each input's from `input`, as the emitted code computes them (the sign
    /// of 0 is 0): for tests that check a lowering or a rewrite of a graph.
    pub fn values(&self, input: impl Fn(&crate::emit::Input) -> f64) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for op in &self.nodes {
            let x = match op {
                Op::Const(x) => *x,
                Op::Input(x) => input(x),
                Op::Add(c, t) => c + t.iter().map(|(n, k)| k * v[*n]).sum::<f64>(),
                Op::Mul(c, f) => {
                    c * f
                        .iter()
                        .map(|(n, p)| match p {
                            Power::Int(e) => v[*n].powi(*e),
                            Power::Sqrt => v[*n].sqrt(),
                            Power::Real(e) => v[*n].powf(*e),
                        })
                        .product::<f64>()
                }
                Op::Sin(a) => v[*a].sin(),
                Op::Cos(a) => v[*a].cos(),
                Op::Tan(a) => v[*a].tan(),
                Op::Atan(a) => v[*a].atan(),
                Op::Atan2(y, x) => v[*y].atan2(v[*x]),
                Op::Sign(a) if v[*a] == 0.0 => 0.0,
                Op::Sign(a) => v[*a].signum(),
            };
            v.push(x);
        }
        v
    }
}
