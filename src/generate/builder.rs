//! Expressions turned into denavit-codegen's graph: one node per distinct subexpression (through
//! the hash-consed DAG), inputs for the joint variables and base parameters, named sums as `let`s,
//! and operations on literals folded into literals.

use super::GenerateError;
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use denavit_codegen::{Graph, Input, NodeId, Op, Power};
use rustc_hash::FxHashMap;

/// Expressions → graph nodes, shared through the hash-consed DAG.
pub(crate) struct Builder {
    pub(crate) graph: Graph,
    pub(crate) memo: FxHashMap<Expr, NodeId>,
    pub(crate) inputs: FxHashMap<Symbol, Input>,
    /// Named intermediate quantities (`crate::intermediates`): a name stands for its definition's node.
    pub(crate) lets: FxHashMap<Symbol, Expr>,
}

impl Builder {
    /// A builder whose symbols map to `inputs` (any other symbol becomes a struct field).
    pub(crate) fn new(inputs: FxHashMap<Symbol, Input>) -> Builder {
        Builder {
            graph: Graph::default(),
            memo: FxHashMap::default(),
            inputs,
            lets: FxHashMap::default(),
        }
    }

    /// An error when a constant of the graph is not a finite f64 (an exact number beyond f64's
    /// range, as a product of large literals can be): its literal could not be written.
    pub(crate) fn check_finite(&self, robot: &str) -> Result<(), GenerateError> {
        for op in &self.graph.nodes {
            // Every number the node writes: a literal, a sum's constant and coefficients, a
            // product's coefficient and real exponents.
            let numbers: Vec<f64> = match op {
                Op::Const(x) => vec![*x],
                Op::Add(c, ts) => std::iter::once(*c).chain(ts.iter().map(|t| t.1)).collect(),
                Op::Mul(c, fs) => std::iter::once(*c)
                    .chain(fs.iter().filter_map(|f| match f.1 {
                        Power::Real(e) => Some(e),
                        _ => None,
                    }))
                    .collect(),
                _ => Vec::new(),
            };
            if let Some(x) = numbers.into_iter().find(|x| !x.is_finite()) {
                return Err(GenerateError::BeyondF64 {
                    robot: robot.to_string(),
                    value: x,
                });
            }
        }
        Ok(())
    }

    pub(crate) fn node(&mut self, e: Expr) -> NodeId {
        if let Some(&id) = self.memo.get(&e) {
            return id;
        }
        let f = |r: &Rational| r.to_f64();
        let op = match &*e.node() {
            Node::Num(r) => Op::Const(f(r)),
            Node::Sym(s) if self.lets.contains_key(s) => {
                let id = self.node(self.lets[s]);
                self.memo.insert(e, id);
                return id;
            }
            Node::Sym(s) => Op::Input(
                self.inputs
                    .get(s)
                    .cloned()
                    .unwrap_or_else(|| Input::Field(s.name().to_string())),
            ),
            Node::Add(c, ts) => Op::Add(
                f(c),
                ts.iter().map(|(t, k)| (self.node(*t), f(k))).collect(),
            ),
            Node::Mul(c, fs) => Op::Mul(
                f(c),
                fs.iter()
                    .map(|(b, k)| {
                        let p = match k.as_i64() {
                            Some(n) => Power::Int(n as i32),
                            None if *k == Rational::new(1, 2) => Power::Sqrt,
                            None => Power::Real(k.to_f64()),
                        };
                        (self.node(*b), p)
                    })
                    .collect(),
            ),
            Node::Fun(func, args) => {
                let a: Vec<NodeId> = args.iter().map(|x| self.node(*x)).collect();
                match func {
                    Func::Sin => Op::Sin(a[0]),
                    Func::Cos => Op::Cos(a[0]),
                    Func::Tan => Op::Tan(a[0]),
                    Func::Atan => Op::Atan(a[0]),
                    Func::Atan2 => Op::Atan2(a[0], a[1]),
                    Func::Sign => Op::Sign(a[0]),
                }
            }
        };
        // A function of constants is a constant: computed here once, not on every call.
        let op = match constant_fold(&self.graph, &op) {
            Some(x) => Op::Const(x),
            None => op,
        };
        let id = self.graph.push(op);
        self.memo.insert(e, id);
        id
    }
}

/// The value of an operation whose operands are all literals (`sin(0.7)`, `sqrt(2)`, `3·0.5`).
fn constant_fold(graph: &Graph, op: &Op) -> Option<f64> {
    let value = |id: NodeId| match graph.nodes[id] {
        Op::Const(x) => Some(x),
        _ => None,
    };
    let x = match op {
        Op::Const(_) | Op::Input(_) => return None,
        Op::Add(c, terms) => terms
            .iter()
            .try_fold(*c, |acc, (t, k)| Some(acc + k * value(*t)?))?,
        Op::Mul(c, factors) => factors.iter().try_fold(*c, |acc, (f, p)| {
            let v = value(*f)?;
            Some(
                acc * match p {
                    Power::Int(n) => v.powi(*n),
                    Power::Sqrt => v.sqrt(),
                    Power::Real(r) => v.powf(*r),
                },
            )
        })?,
        Op::Sin(a) => value(*a)?.sin(),
        Op::Cos(a) => value(*a)?.cos(),
        Op::Tan(a) => value(*a)?.tan(),
        Op::Atan(a) => value(*a)?.atan(),
        Op::Atan2(y, x) => value(*y)?.atan2(value(*x)?),
        Op::Sign(a) => {
            let v = value(*a)?;
            if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
    };
    x.is_finite().then_some(x)
}
