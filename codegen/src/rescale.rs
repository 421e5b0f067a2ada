//! Scaled nodes: each node computed as its value divided by a constant of its own (its
//! divisor), chosen so that sums and products need fewer multiplications. A constant rotation's
//! row, c·y + s·z, is a multiplication and a multiply-add; computed as y + (s/c)·z, its value
//! divided by c, it is one multiply-add. The divisor moves on to the node's users: a product
//! takes it into its own divisor (free), a sum into the coefficient of the term (free where that
//! was not ±1 already), and a product that a sum adds with coefficient ±1 (one fused multiply-add)
//! into a co-factor: sθ·y with y divided by c becomes (c·sθ)·y, and c·sθ is one multiplication for
//! every product that scales sθ by c. Outputs, and the arguments of sines, square roots and the
//! like, keep their true values. The divisors are chosen by a local search over a cost model
//! (`search.rs`); the caller keeps the scaled graph only where it lowers to fewer multiplications
//! and no more instructions (`share::lower_shared`).

use crate::ir::{Graph, NodeId, Op, Power};
use std::collections::HashMap;

mod search;

/// Divisors beyond this range (or its inverse) are not used: the values would leave the range
/// a robot's quantities have by many orders of magnitude.
const LARGEST: f64 = 1e8;

/// The graph with scaled nodes, and the outputs' ids in it (their values unchanged); `None`
/// where no divisor saves a multiplication.
pub(crate) fn rescale(graph: &Graph, outputs: &[NodeId]) -> Option<(Graph, Vec<NodeId>)> {
    let a = Analysis::of(graph, outputs);
    let model = search::Model {
        ops: &a.ops,
        pinned: &a.pinned,
        fused: &a.fused,
        factor: &a.factor,
    };
    let scale = model.scales()?;
    Some(scaled(&a, scale, outputs))
}

/// The graph with each node divided by its `scale`, and the outputs' ids in it. A product that
/// its divisor makes 1·x is x itself (no node), and a sum's terms on one node are one term:
/// a·x, b·x and c·x divided by a, b and c are x, and their sum (a + b + c)·x, one multiplication
/// where there were three.
fn scaled(a: &Analysis, scale: Vec<f64>, outputs: &[NodeId]) -> (Graph, Vec<NodeId>) {
    let n = a.ops.len();
    let mut s = Scaling {
        out: Graph::default(),
        id: vec![0; n],
        scale,
        cofactors: HashMap::new(),
        pushed: HashMap::new(),
    };
    for (i, op) in a.ops.iter().enumerate() {
        let op = match op {
            Op::Mul(c, fs) => s.product(i, *c, fs, a.fused[i]),
            Op::Add(c, ts) => s.sum(i, *c, ts, &a.fused, &a.factor),
            other => s.mapped(other),
        };
        s.id[i] = match op {
            Op::Mul(k, fs) if k == 1.0 && matches!(fs[..], [(_, Power::Int(1))]) => fs[0].0,
            op => s.push(op),
        };
    }
    let outs = outputs.iter().map(|&o| s.id[o]).collect();
    (s.out, outs)
}

/// What the choice needs of the graph.
struct Analysis {
    /// The nodes with their literal factors and terms folded, as the lowering folds them
    /// (`arith::fold_literals`): a product's literal is then its coefficient, which moves.
    ops: Vec<Op>,
    /// The nodes that keep their true values: outputs, the arguments of sines, tangents, arc
    /// tangents and signs, and the bases of square roots and real powers.
    pinned: Vec<bool>,
    /// The products that the one sum using them fuses, once their coefficient is ±1.
    fused: Vec<bool>,
    /// The factor of each fused product that takes a co-factor (a plain factor, the one with the
    /// most users: the likeliest to share it).
    factor: Vec<Option<usize>>,
}

impl Analysis {
    fn of(graph: &Graph, outputs: &[NodeId]) -> Analysis {
        let n = graph.nodes.len();
        let mut literals: Vec<Option<f64>> = vec![None; n];
        let ops: Vec<Op> = graph
            .nodes
            .iter()
            .enumerate()
            .map(|(i, op)| {
                let op = crate::lower::fold_literals(&literals, op).unwrap_or_else(|| op.clone());
                if let Op::Const(x) = op {
                    literals[i] = Some(x);
                }
                op
            })
            .collect();
        let mut uses = vec![0usize; n];
        let mut pinned = vec![false; n];
        let mut by_sum = vec![false; n];
        for &o in outputs {
            uses[o] += 2;
            pinned[o] = true;
        }
        for op in &ops {
            match op {
                Op::Add(_, ts) => ts.iter().for_each(|(t, _)| {
                    uses[*t] += 1;
                    by_sum[*t] = true;
                }),
                Op::Mul(_, fs) => fs.iter().for_each(|(f, p)| {
                    uses[*f] += 1;
                    if !matches!(p, Power::Int(_)) {
                        pinned[*f] = true;
                    }
                }),
                Op::Sin(a) | Op::Cos(a) | Op::Tan(a) | Op::Atan(a) | Op::Sign(a) => {
                    uses[*a] += 1;
                    pinned[*a] = true;
                }
                Op::Atan2(y, x) => {
                    for a in [*y, *x] {
                        uses[a] += 1;
                        pinned[a] = true;
                    }
                }
                Op::Const(_) | Op::Input(_) => {}
            }
        }
        let fused: Vec<bool> = (0..n)
            .map(|i| {
                uses[i] == 1
                    && by_sum[i]
                    && matches!(&ops[i], Op::Mul(_, fs)
                        if fs.iter().all(|(_, p)| matches!(p, Power::Int(k) if *k > 0))
                            && (fs.len() > 1 || matches!(fs[0].1, Power::Int(k) if k > 1)))
            })
            .collect();
        let factor = (0..n)
            .map(|i| match &ops[i] {
                Op::Mul(_, fs) if fused[i] => fs
                    .iter()
                    .enumerate()
                    .filter(|(_, (f, p))| *p == Power::Int(1) && !matches!(ops[*f], Op::Const(_)))
                    .max_by_key(|(j, (f, _))| (uses[*f], usize::MAX - j))
                    .map(|(j, _)| j),
                _ => None,
            })
            .collect();
        Analysis {
            ops,
            pinned,
            fused,
            factor,
        }
    }
}

struct Scaling {
    out: Graph,
    /// Each input node's id in `out`.
    id: Vec<NodeId>,
    /// Each input node's divisor: its node in `out` holds value / scale.
    scale: Vec<f64>,
    /// Co-factors made so far: (factor's id in `out`, the multiplier's bits) → k·factor's id.
    cofactors: HashMap<(NodeId, u64), NodeId>,
    /// The nodes pushed so far by their operation (`Debug` writes an f64 exactly): two nodes that
    /// their divisors make the same operation are one.
    pushed: HashMap<String, NodeId>,
}

pub(super) fn usable(x: f64) -> bool {
    x.is_finite() && x != 0.0 && x.abs() <= LARGEST && x.abs() >= 1.0 / LARGEST
}

/// Whether |x| is 1 to within rounding (the coefficient then counts, and is written, as ±1).
pub(super) fn unit(x: f64) -> bool {
    (x.abs() - 1.0).abs() <= 4.0 * f64::EPSILON
}

impl Scaling {
    fn push(&mut self, op: Op) -> NodeId {
        let key = format!("{op:?}");
        if let Some(&id) = self.pushed.get(&key) {
            return id;
        }
        let id = self.out.push(op);
        self.pushed.insert(key, id);
        id
    }

    /// A node other than a sum or product, its children's ids mapped (they are unscaled: pinned).
    fn mapped(&self, op: &Op) -> Op {
        let m = |a: &NodeId| self.id[*a];
        match op {
            Op::Sin(a) => Op::Sin(m(a)),
            Op::Cos(a) => Op::Cos(m(a)),
            Op::Tan(a) => Op::Tan(m(a)),
            Op::Atan(a) => Op::Atan(m(a)),
            Op::Sign(a) => Op::Sign(m(a)),
            Op::Atan2(y, x) => Op::Atan2(m(y), m(x)),
            other => other.clone(),
        }
    }

    /// c·Π fᵖ with each factor scaled, divided by the product's own divisor: coefficient 1 for a
    /// fused product (its divisor is what the factors make it).
    fn product(&self, i: NodeId, c: f64, fs: &[(NodeId, Power)], fused: bool) -> Op {
        let factors = fs.iter().map(|(f, p)| (self.id[*f], *p)).collect();
        if fused {
            return Op::Mul(1.0, factors);
        }
        // Within rounding of ±1 (c·(1/c) is 0.9999999999999999 for some c) it is ±1, as the
        // cost model counts it: no multiplication.
        let k = search::coefficient(c, fs, &self.scale) / self.scale[i];
        Op::Mul(if unit(k) { k.signum() } else { k }, factors)
    }

    /// c + Σ k·t with each term scaled, divided by the sum's divisor; a fused product whose
    /// coefficient is not ±1 takes it into a co-factor.
    fn sum(
        &mut self,
        i: NodeId,
        c: f64,
        ts: &[(NodeId, f64)],
        fused: &[bool],
        factor: &[Option<usize>],
    ) -> Op {
        let d = self.scale[i];
        let mut terms = Vec::with_capacity(ts.len());
        for (t, k) in ts {
            let r = k * self.scale[*t] / d;
            let term = match factor[*t] {
                _ if unit(r) => (self.id[*t], r.signum()),
                Some(j) if fused[*t] => (self.cofactor(self.id[*t], j, r.abs()), r.signum()),
                _ => (self.id[*t], r),
            };
            match terms.iter_mut().find(|(id, _)| *id == term.0) {
                Some(same) => same.1 += term.1,
                None => terms.push(term),
            }
        }
        terms.retain(|(_, k)| *k != 0.0);
        match terms.is_empty() {
            true => Op::Const(c / d),
            false => Op::Add(c / d, terms),
        }
    }

    /// Product `p` (in `out`, coefficient 1) times r, r taken into its factor `j`: the new
    /// product's id. One co-factor r·factor for each factor and r.
    fn cofactor(&mut self, p: NodeId, j: usize, r: f64) -> NodeId {
        let Op::Mul(c, fs) = &self.out.nodes[p] else {
            unreachable!("a fused product")
        };
        let (c, mut fs) = (*c, fs.clone());
        let f = fs[j].0;
        let scaled = *self
            .cofactors
            .entry((f, r.to_bits()))
            .or_insert_with(|| self.out.push(Op::Mul(r, vec![(f, Power::Int(1))])));
        fs[j].0 = scaled;
        self.push(Op::Mul(c, fs))
    }
}

#[cfg(test)]
mod tests;
