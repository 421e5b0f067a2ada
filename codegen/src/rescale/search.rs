//! The choice of divisors: a local search over a cost model of the multiplying pipes' work. A
//! sum costs one multiplication (or multiply-add) for each magnitude of coefficient other than 1
//! among its terms (terms that share one are summed first and scaled once, as the lowering does);
//! a product costs one for a coefficient other than ±1; a fused product whose coefficient is not
//! ±1 costs one co-factor, shared by every product that scales the same factor by the same
//! number. From two starts, no divisor at all and each node's greedy choice in order (what costs
//! the node itself least: it finds the rotations whose co-factors pay only once three vectors
//! share them, which no single change from no divisor finds), each sum and each product not
//! fused tries every divisor that makes one of its terms' coefficients ±1 (and 1 itself) and
//! keeps one that lowers the cost of itself and its users; the cheaper end is kept.

use super::{unit, usable};
use crate::ir::{NodeId, Op, Power};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

/// At most this many sweeps over the nodes.
const SWEEPS: usize = 2;

/// The smallest saving, in percent of the model's cost, worth lowering the scaled graph for (a
/// lowering is the costly part of generating a function; below this the saving rarely survived
/// it).
const WORTH_PERCENT: usize = 3;

/// A node whose divisor would change the cost of more nodes than this keeps the one it starts
/// with (a joint's sine, say, that every product of its rotation reads): each try costs them all.
const FAN_OUT: usize = 16;

pub(super) struct Model<'a> {
    pub ops: &'a [Op],
    pub pinned: &'a [bool],
    pub fused: &'a [bool],
    /// The factor of each fused product that takes a co-factor.
    pub factor: &'a [Option<usize>],
}

/// c·Π (scale of f)ᵖ over a product's integer powers: its coefficient with the factors scaled.
pub(super) fn coefficient(c: f64, fs: &[(NodeId, Power)], scale: &[f64]) -> f64 {
    fs.iter().fold(c, |k, (f, p)| match p {
        Power::Int(e) => k * scale[*f].powi(*e),
        _ => k,
    })
}

/// A co-factor: a factor's node and the bits of the number it is scaled by.
type Pair = (NodeId, u64);

struct State {
    scale: Vec<f64>,
    cost: Vec<usize>,
    pairs: Vec<Vec<Pair>>,
    count: HashMap<Pair, usize>,
}

impl State {
    fn remove(&mut self, i: NodeId) -> usize {
        let mut freed = 0;
        for p in std::mem::take(&mut self.pairs[i]) {
            let c = self.count.get_mut(&p).expect("counted");
            *c -= 1;
            if *c == 0 {
                self.count.remove(&p);
                freed += 1;
            }
        }
        freed
    }

    fn add(&mut self, i: NodeId, pairs: Vec<Pair>) -> usize {
        let mut made = 0;
        for &p in &pairs {
            let c = self.count.entry(p).or_default();
            made += usize::from(*c == 0);
            *c += 1;
        }
        self.pairs[i] = pairs;
        made
    }
}

impl Model<'_> {
    /// Each node's divisor, or `None` where the model finds none that saves a multiplication:
    /// the better of the searches from no divisor and from the greedy ones.
    pub(super) fn scales(&self) -> Option<Vec<f64>> {
        let n = self.ops.len();
        let mut parents: Vec<Vec<NodeId>> = vec![Vec::new(); n];
        for (i, op) in self.ops.iter().enumerate() {
            let children: Vec<NodeId> = match op {
                Op::Add(_, ts) => ts.iter().map(|t| t.0).collect(),
                Op::Mul(_, fs) => fs.iter().map(|f| f.0).collect(),
                _ => Vec::new(),
            };
            for c in children {
                if parents[c].last() != Some(&i) {
                    parents[c].push(i);
                }
            }
        }
        let unscaled: Vec<f64> = (0..n)
            .map(|i| match &self.ops[i] {
                Op::Mul(c, _) if self.fused[i] => *c,
                _ => 1.0,
            })
            .collect();
        let before = self.total(&unscaled);
        let (after, best) = [unscaled, self.greedy()]
            .into_iter()
            .map(|start| {
                let scale = self.search(start, &parents);
                (self.total(&scale), scale)
            })
            .min_by_key(|(k, _)| *k)
            .expect("two starts");
        (after * 100 < before * (100 - WORTH_PERCENT)).then_some(best)
    }

    /// In order, each node the divisor that costs itself least (its co-factors counted where no
    /// node before it made them).
    fn greedy(&self) -> Vec<f64> {
        let n = self.ops.len();
        let mut scale = vec![1.0; n];
        let mut made: HashSet<Pair> = HashSet::default();
        for i in 0..n {
            match &self.ops[i] {
                Op::Mul(c, fs) if self.fused[i] => scale[i] = coefficient(*c, fs, &scale),
                _ if self.pinned[i] => {}
                _ => {
                    let cost = |scale: &[f64]| {
                        let (k, pairs) = self.cost(i, scale);
                        (
                            k + pairs.iter().filter(|p| !made.contains(*p)).count(),
                            pairs,
                        )
                    };
                    let (k, pairs) = cost(&scale);
                    let mut best = (k, 1.0, pairs);
                    for d in self.candidates(i, &scale) {
                        scale[i] = d;
                        let (k, pairs) = cost(&scale);
                        if k < best.0 {
                            best = (k, d, pairs);
                        }
                    }
                    scale[i] = best.1;
                    made.extend(best.2);
                }
            }
        }
        scale
    }

    /// Sweeps from `scale`: each sum and product not fused tries every divisor it may take and
    /// keeps one that lowers the cost of the nodes it changes.
    fn search(&self, scale: Vec<f64>, parents: &[Vec<NodeId>]) -> Vec<f64> {
        let n = self.ops.len();
        let mut st = State {
            scale,
            cost: vec![0; n],
            pairs: vec![Vec::new(); n],
            count: HashMap::default(),
        };
        for i in 0..n {
            let (cost, pairs) = self.cost(i, &st.scale);
            st.cost[i] = cost;
            st.add(i, pairs);
        }
        // The nodes whose cost a node's divisor changes: itself, its users, and for a fused
        // product that uses it, the sum that adds that product.
        let affected = |i: NodeId| {
            let mut out = vec![i];
            for &p in &parents[i] {
                out.push(p);
                if self.fused[p] {
                    out.extend(parents[p].iter().copied());
                }
            }
            out.sort_unstable();
            out.dedup();
            out
        };
        for _ in 0..SWEEPS {
            let mut changed = false;
            for i in 0..n {
                if self.pinned[i] || self.fused[i] {
                    continue;
                }
                let candidates = self.candidates(i, &st.scale);
                if candidates.len() < 2 {
                    continue;
                }
                let nodes = affected(i);
                if nodes.len() > FAN_OUT {
                    continue;
                }
                for d in candidates {
                    if d != st.scale[i] && self.improves(i, d, &nodes, &mut st) {
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        st.scale
    }

    /// The model's cost of the whole graph under `scale`: each node's, and each co-factor once.
    fn total(&self, scale: &[f64]) -> usize {
        let mut pairs = HashSet::default();
        let mut cost = 0;
        for i in 0..self.ops.len() {
            let (k, p) = self.cost(i, scale);
            cost += k;
            pairs.extend(p);
        }
        cost + pairs.len()
    }

    /// The divisors node i may take: 1, and for a sum each term's coefficient, for a product its
    /// coefficient.
    fn candidates(&self, i: NodeId, scale: &[f64]) -> Vec<f64> {
        let mut out = vec![1.0];
        match &self.ops[i] {
            Op::Add(_, ts) => out.extend(ts.iter().map(|(t, k)| k * scale[*t])),
            Op::Mul(c, fs) => out.push(coefficient(*c, fs, scale)),
            _ => {}
        }
        out.retain(|d| usable(*d));
        out.sort_unstable_by(f64::total_cmp);
        out.dedup();
        out
    }

    /// Node i's divisor set to d where that lowers the cost of `nodes` (i and those it affects);
    /// left as it was otherwise.
    fn improves(&self, i: NodeId, d: f64, nodes: &[NodeId], st: &mut State) -> bool {
        let old_scale = st.scale[i];
        let before: usize = nodes.iter().map(|&j| st.cost[j]).sum();
        let old: Vec<(usize, Vec<Pair>)> = nodes
            .iter()
            .map(|&j| (st.cost[j], st.pairs[j].clone()))
            .collect();
        let mut freed = 0;
        for &j in nodes {
            freed += st.remove(j);
        }
        st.scale[i] = d;
        let mut derived_ok = true;
        for &j in nodes {
            if self.fused[j] {
                if let Op::Mul(c, fs) = &self.ops[j] {
                    st.scale[j] = coefficient(*c, fs, &st.scale);
                    derived_ok &= usable(st.scale[j]);
                }
            }
        }
        let mut after = 0;
        let mut made = 0;
        for &j in nodes {
            let (cost, pairs) = self.cost(j, &st.scale);
            st.cost[j] = cost;
            after += cost;
            made += st.add(j, pairs);
        }
        if derived_ok && after + made < before + freed {
            return true;
        }
        for &j in nodes {
            st.remove(j);
        }
        st.scale[i] = old_scale;
        for (&j, (cost, pairs)) in nodes.iter().zip(old) {
            st.cost[j] = cost;
            st.add(j, pairs);
            if self.fused[j] {
                if let Op::Mul(c, fs) = &self.ops[j] {
                    st.scale[j] = coefficient(*c, fs, &st.scale);
                }
            }
        }
        false
    }

    /// Node i's multiplications under `scale`, and the co-factors it uses.
    fn cost(&self, i: NodeId, scale: &[f64]) -> (usize, Vec<Pair>) {
        match &self.ops[i] {
            Op::Add(_, ts) => {
                let mut magnitudes: Vec<u64> = Vec::new();
                let mut pairs = Vec::new();
                for (t, k) in ts {
                    let r = k * scale[*t] / scale[i];
                    if unit(r) {
                        continue;
                    }
                    match (self.fused[*t], self.factor[*t], &self.ops[*t]) {
                        (true, Some(j), Op::Mul(_, fs)) => pairs.push((fs[j].0, r.abs().to_bits())),
                        _ => magnitudes.push(r.abs().to_bits()),
                    }
                }
                magnitudes.sort_unstable();
                magnitudes.dedup();
                (magnitudes.len(), pairs)
            }
            Op::Mul(c, fs) if !self.fused[i] => {
                let k = coefficient(*c, fs, scale) / scale[i];
                (usize::from(!unit(k)), Vec::new())
            }
            _ => (0, Vec::new()),
        }
    }
}
