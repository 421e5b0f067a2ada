//! Sharing partial sums and partial products before lowering. The engine's canonical sums and
//! products are flat (a + b + c, a·b·c), so a sub-sum or sub-product used by several nodes is
//! computed again in each. A greedy pass in the manner of Paar's algorithm takes the pair of terms
//! (or of factors) that occurs in the most nodes, makes it a node of its own, and repeats while a
//! pair occurs at least twice. Each round saves one operation per further use.
//!
//! Terms pair when their coefficients are equal or opposite (the pair is then a ± b, scaled by the
//! first coefficient), so no coefficient is rounded; factors pair with their exponents.

use crate::ir::{Graph, NodeId, Op, Power};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};
use std::collections::BTreeMap;

/// Sums or products longer than this are left as they are (their pairs are too many to count).
const LONGEST: usize = 48;

/// A pair of children with their relation: for sums, whether the second coefficient is the
/// negated first; for products, the two (positive integer) exponents.
type Key = (NodeId, NodeId, i32, i32);

/// The pairs of a sum's terms, or only those with the term of node `with`.
fn add_pairs(terms: &[(NodeId, f64)], with: Option<NodeId>) -> Vec<Key> {
    let mut out = Vec::new();
    if terms.len() > LONGEST {
        return out;
    }
    for (x, &(a, ka)) in terms.iter().enumerate() {
        for &(b, kb) in &terms[x + 1..] {
            if with.is_some_and(|w| w != a && w != b) {
                continue;
            }
            if kb == ka || kb == -ka {
                let (lo, hi, flip) = if a < b {
                    (a, b, kb != ka)
                } else {
                    (b, a, kb != ka)
                };
                out.push((lo, hi, i32::from(flip), 0));
            }
        }
    }
    out
}

/// The pairs of a product's factors with positive integer exponents, or only those with the
/// factor of node `with`.
fn mul_pairs(factors: &[(NodeId, Power)], with: Option<NodeId>) -> Vec<Key> {
    let mut out = Vec::new();
    if factors.len() > LONGEST {
        return out;
    }
    let int = |p: &Power| match p {
        Power::Int(n) if *n > 0 => Some(*n),
        _ => None,
    };
    for (x, (a, pa)) in factors.iter().enumerate() {
        let Some(pa) = int(pa) else { continue };
        for (b, pb) in &factors[x + 1..] {
            if with.is_some_and(|w| w != *a && w != *b) {
                continue;
            }
            let Some(pb) = int(pb) else { continue };
            let (lo, hi, plo, phi) = if a < b {
                (*a, *b, pa, pb)
            } else {
                (*b, *a, pb, pa)
            };
            out.push((lo, hi, plo, phi));
        }
    }
    out
}

fn pairs(op: &Op) -> Vec<Key> {
    pairs_with(op, None)
}

/// A node's pairs, or those that hold child `with` (what a rewrite of that child changes).
fn pairs_with(op: &Op, with: Option<NodeId>) -> Vec<Key> {
    match op {
        Op::Add(_, t) => add_pairs(t, with),
        Op::Mul(_, f) => mul_pairs(f, with),
        _ => Vec::new(),
    }
}

/// Rewrites node `i` to use `new` for the pair `key`, if it still holds it; true when it did.
fn rewrite(op: &mut Op, key: Key, new: NodeId) -> bool {
    let (a, b, x, y) = key;
    match op {
        Op::Add(_, terms) => {
            let ka = terms.iter().find(|t| t.0 == a).map(|t| t.1);
            let kb = terms.iter().find(|t| t.0 == b).map(|t| t.1);
            let (Some(ka), Some(kb)) = (ka, kb) else {
                return false;
            };
            if (x == 1) != (kb == -ka) || (kb != ka && kb != -ka) {
                return false;
            }
            terms.retain(|t| t.0 != a && t.0 != b);
            terms.push((new, ka));
            true
        }
        Op::Mul(_, factors) => {
            let has = |n: NodeId, e: i32| {
                factors
                    .iter()
                    .any(|f| f.0 == n && matches!(f.1, Power::Int(k) if k == e))
            };
            if !has(a, x) || !has(b, y) {
                return false;
            }
            factors.retain(|f| f.0 != a && f.0 != b);
            factors.push((new, Power::Int(1)));
            true
        }
        _ => false,
    }
}

/// The graph with shared pairs, reordered children first, and the outputs' new ids.
pub(crate) fn share_pairs(graph: &Graph, outputs: &[NodeId]) -> (Graph, Vec<NodeId>) {
    // Only the nodes this function needs take part (and are copied: the graph holds every
    // function's nodes).
    let mut need = vec![false; graph.nodes.len()];
    let mut stack: Vec<NodeId> = outputs.to_vec();
    while let Some(i) = stack.pop() {
        if std::mem::replace(&mut need[i], true) {
            continue;
        }
        stack.extend(children(&graph.nodes[i]));
    }
    let mut nodes: Vec<Op> = graph
        .nodes
        .iter()
        .zip(&need)
        .map(|(op, &n)| if n { op.clone() } else { Op::Const(0.0) })
        .collect();
    // Products first: their pairs are factors, untouched by the sums' rewriting.
    for products in [true, false] {
        share_kind(&mut nodes, &mut need, products);
    }
    reorder(&nodes, outputs)
}

/// One kind of pair (products' factors or sums' terms) shared, most used first, while a pair
/// occurs in two nodes or more.
fn share_kind(nodes: &mut Vec<Op>, need: &mut Vec<bool>, products: bool) {
    let is_kind =
        |op: &Op| matches!(op, Op::Mul(..)) == products && matches!(op, Op::Mul(..) | Op::Add(..));
    let mut count: HashMap<Key, usize> = HashMap::default();
    let mut holders: HashMap<Key, HashSet<NodeId>> = HashMap::default();
    for (i, op) in nodes.iter().enumerate() {
        if need[i] && is_kind(op) {
            for k in pairs(op) {
                *count.entry(k).or_default() += 1;
                holders.entry(k).or_default().insert(i);
            }
        }
    }
    // Candidates by count, ties broken by the key, so the output is deterministic.
    let mut queue: BTreeMap<(usize, Key), ()> = count
        .iter()
        .filter(|(_, c)| **c >= 2)
        .map(|(k, c)| ((*c, *k), ()))
        .collect();
    while let Some(((c, key), ())) = queue.pop_last() {
        if count.get(&key).copied() != Some(c) || c < 2 {
            continue;
        }
        let (a, b, x, y) = key;
        let new = nodes.len();
        nodes.push(if products {
            Op::Mul(1.0, vec![(a, Power::Int(x)), (b, Power::Int(y))])
        } else {
            Op::Add(0.0, vec![(a, 1.0), (b, if x == 1 { -1.0 } else { 1.0 })])
        });
        need.push(true);
        let users: Vec<NodeId> = holders
            .remove(&key)
            .unwrap_or_default()
            .into_iter()
            .collect();
        for i in users {
            recount(
                &mut nodes[i],
                i,
                (key, new),
                &mut count,
                &mut holders,
                &mut queue,
            );
        }
        count.remove(&key);
    }
}

/// Node `i` rewritten with the new node `new` for the pair `key`, and the counts, holders and
/// queue of the pairs it changes updated.
fn recount(
    node: &mut Op,
    i: NodeId,
    (key, new): (Key, NodeId),
    count: &mut HashMap<Key, usize>,
    holders: &mut HashMap<Key, HashSet<NodeId>>,
    queue: &mut BTreeMap<(usize, Key), ()>,
) {
    let (a, b, _, _) = key;
    // A rewrite replaces a and b by the new node: only the pairs with a, b or the
    // new node change.
    let mut before = pairs_with(node, Some(a));
    before.extend(
        pairs_with(node, Some(b))
            .into_iter()
            .filter(|k| (k.0, k.1) != (a.min(b), a.max(b))),
    );
    if !rewrite(node, key, new) {
        return;
    }
    let after = pairs_with(node, Some(new));
    for k in before {
        if let Some(n) = count.get_mut(&k) {
            queue.remove(&(*n, k));
            *n -= 1;
            if let Some(h) = holders.get_mut(&k) {
                h.remove(&i);
            }
            if *n >= 2 {
                queue.insert((*n, k), ());
            }
        }
    }
    for k in after {
        let n = count.entry(k).or_default();
        queue.remove(&(*n, k));
        *n += 1;
        holders.entry(k).or_default().insert(i);
        if *n >= 2 {
            queue.insert((*n, k), ());
        }
    }
}

fn children(op: &Op) -> Vec<NodeId> {
    match op {
        Op::Const(_) | Op::Input(_) => Vec::new(),
        Op::Add(_, t) => t.iter().map(|x| x.0).collect(),
        Op::Mul(_, f) => f.iter().map(|x| x.0).collect(),
        Op::Sin(a) | Op::Cos(a) | Op::Tan(a) | Op::Atan(a) | Op::Sign(a) => vec![*a],
        Op::Atan2(y, x) => vec![*y, *x],
    }
}

/// Children before parents (depth first from the outputs), ids renumbered.
fn reorder(nodes: &[Op], outputs: &[NodeId]) -> (Graph, Vec<NodeId>) {
    let mut id: Vec<Option<NodeId>> = vec![None; nodes.len()];
    let mut out = Graph::default();
    for &o in outputs {
        // An explicit stack: deep graphs would overflow recursion.
        let mut stack = vec![(o, false)];
        while let Some((i, expanded)) = stack.pop() {
            if id[i].is_some() {
                continue;
            }
            if expanded {
                let map = |c: NodeId| id[c].expect("child placed");
                let op = match &nodes[i] {
                    Op::Add(c, t) => Op::Add(*c, t.iter().map(|(n, k)| (map(*n), *k)).collect()),
                    Op::Mul(c, f) => Op::Mul(*c, f.iter().map(|(n, p)| (map(*n), *p)).collect()),
                    Op::Sin(a) => Op::Sin(map(*a)),
                    Op::Cos(a) => Op::Cos(map(*a)),
                    Op::Tan(a) => Op::Tan(map(*a)),
                    Op::Atan(a) => Op::Atan(map(*a)),
                    Op::Sign(a) => Op::Sign(map(*a)),
                    Op::Atan2(y, x) => Op::Atan2(map(*y), map(*x)),
                    other => other.clone(),
                };
                id[i] = Some(out.push(op));
            } else {
                stack.push((i, true));
                for c in children(&nodes[i]).into_iter().rev() {
                    if id[c].is_none() {
                        stack.push((c, false));
                    }
                }
            }
        }
    }
    let outs = outputs.iter().map(|o| id[*o].expect("placed")).collect();
    (out, outs)
}

/// The smallest saving, as a fraction of a function's instructions (`Stats::instructions`: a
/// fused multiply-add counted once, what the machine executes and what the choice of forms
/// counts), for which the shared graph is used: sharing breaks the regular shape of the
/// expressions that LLVM's vectoriser packs. Set when the saving was counted in operations: on
/// the Panda then, a 2–4 % saving (its B and τ) ran 2–10 % slower, while the 25 % of C·q̇ ran
/// 13–20 % faster. Counted in instructions (stop 36), the UR5's and the Panda's B, 4.6 % and 4 %
/// of their operations but 8.7 % and 9.5 % of their instructions, crossed it and ran 0.962 and
/// 0.985 × the time shared (A/B, BENCHMARKS.md); the bar itself was not measured again.
const WORTH: f64 = 0.05;

/// The smallest saving of instructions, in percent, for which the scaled graph is used (it must
/// save multiplications too): a scaled function's statements differ in shape and order, and where
/// that saved one or two instructions it could run slower (A/B, stop 43: the URDF Panda's B, 275 →
/// 274 instructions with 5 multiplications fewer, 1.10; the Puma's, 130 → 128, 0.97).
const SCALED_WORTH_PERCENT: usize = 2;

/// Lowers `outputs`, after sharing pairs when that saves at least `WORTH` of the instructions,
/// then, with `scaled`, with scaled nodes (`rescale`) where that saves multiplications and
/// `SCALED_WORTH_PERCENT` of the instructions; the values are keyed by the original node ids.
pub(crate) fn lower_shared(
    graph: &Graph,
    outputs: &[NodeId],
    prefix: &str,
    scaled: bool,
) -> crate::lower::Lowered {
    let plain = crate::lower::lower(graph, outputs, prefix);
    let (g, outs) = share_pairs(graph, outputs);
    let shared = crate::lower::lower(&g, &outs, prefix);
    let instructions = |s: &crate::emit::Stats| s.instructions() as f64;
    let unshared = instructions(&shared.stats) > instructions(&plain.stats) * (1.0 - WORTH);
    if !scaled {
        return if unshared {
            plain
        } else {
            keyed(shared, outputs, &outs)
        };
    }
    // The graph to scale holds only what the function needs (as the shared one does).
    let (g, outs, best) = if unshared {
        let (g, outs) = reorder(&graph.nodes, outputs);
        (g, outs, plain)
    } else {
        let best = keyed(shared, outputs, &outs);
        (g, outs, best)
    };
    let Some((h, scaled_outs)) = crate::rescale::rescale(&g, &outs) else {
        return best;
    };
    let scaled = crate::lower::lower(&h, &scaled_outs, prefix);
    let fewer = scaled.stats.mul < best.stats.mul;
    let (a, b) = (scaled.stats.instructions(), best.stats.instructions());
    if fewer && a * 100 <= b * (100 - SCALED_WORTH_PERCENT) {
        return keyed(scaled, outputs, &scaled_outs);
    }
    best
}

/// The lowering's values keyed by the original output ids (`outs`: theirs in the lowered graph).
fn keyed(
    mut low: crate::lower::Lowered,
    outputs: &[NodeId],
    outs: &[NodeId],
) -> crate::lower::Lowered {
    low.values = outputs
        .iter()
        .zip(outs)
        .map(|(o, n)| (*o, low.values[n].clone()))
        .collect();
    low
}

/// A quick bound on what `outputs` cost before any sharing: the terms of every sum and product
/// they reach, each node once. For choosing which forms are worth costing exactly.
pub fn graph_size(graph: &Graph, outputs: &[NodeId]) -> usize {
    let mut seen = vec![false; graph.nodes.len()];
    let mut stack: Vec<NodeId> = outputs.to_vec();
    let mut size = 0;
    while let Some(id) = stack.pop() {
        if std::mem::replace(&mut seen[id], true) {
            continue;
        }
        size += match &graph.nodes[id] {
            Op::Add(_, ts) => {
                stack.extend(ts.iter().map(|t| t.0));
                ts.len()
            }
            Op::Mul(_, fs) => {
                stack.extend(fs.iter().map(|f| f.0));
                fs.len()
            }
            Op::Sin(a) | Op::Cos(a) | Op::Tan(a) | Op::Atan(a) | Op::Sign(a) => {
                stack.push(*a);
                1
            }
            Op::Atan2(a, b) => {
                stack.extend([*a, *b]);
                1
            }
            Op::Const(_) | Op::Input(_) => 0,
        };
    }
    size
}

/// The operations `outputs` take as emitted (after the sharing, where it pays), before the
/// scaling (`rescale`), which only the emitted function gets: for a caller that has more than one
/// way to compute a function and generates the cheaper. The callers' thresholds between forms
/// were measured on these counts (B in lanes may count 3/2 of the scalar B: the scaled scalar B
/// would cross it where the lanes still run faster), and costing a form stays one lowering less.
pub fn operation_count(graph: &Graph, outputs: &[NodeId]) -> crate::emit::Stats {
    lower_shared(graph, outputs, "v", false).stats
}

/// The same for outputs with vector code: the scalar part with what the vectors read, and the
/// vector operations.
pub fn operation_count_with_lanes(
    graph: &Graph,
    outputs: &[NodeId],
    lanes: &crate::lanes::Lanes,
) -> crate::emit::Stats {
    let mut wanted = outputs.to_vec();
    wanted.extend(lanes.scalar_inputs());
    let low = lower_shared(graph, &wanted, "v", false);
    let mut stats = low.stats;
    let l = lanes.lower(graph, &low.values, "v");
    stats.vector = l.ops;
    stats.lane_moves = l.moves;
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::Input;

    #[test]
    fn graph_size_counts_each_reached_node_once() {
        let mut g = Graph::default();
        let [a, b, c] = ["a", "b", "c"].map(|n| g.push(Op::Input(Input::Field(n.into()))));
        let s = g.push(Op::Add(0.0, vec![(a, 1.0), (b, 2.0)]));
        let p = g.push(Op::Mul(1.0, vec![(s, Power::Int(1)), (c, Power::Int(2))]));
        let sin = g.push(Op::Sin(s));
        let unused = g.push(Op::Add(0.0, vec![(a, 1.0), (c, 1.0)]));
        // s (2 terms) once, p (2 factors), sin (1); the unused sum not at all.
        assert_eq!(graph_size(&g, &[p, sin, p]), 5);
        assert_eq!(graph_size(&g, &[unused]), 2);
        assert_eq!(graph_size(&g, &[a]), 0);
    }

    #[test]
    fn a_shared_sub_sum_is_computed_once() {
        let mut g = Graph::default();
        let [a, b, c, d] = ["a", "b", "c", "d"].map(|n| g.push(Op::Input(Input::Field(n.into()))));
        // a + b + c and 2a + 2b + d and a - b: the pair a + b is shared by the first two only.
        let s1 = g.push(Op::Add(0.0, vec![(a, 1.0), (b, 1.0), (c, 1.0)]));
        let s2 = g.push(Op::Add(0.0, vec![(a, 2.0), (b, 2.0), (d, 1.0)]));
        let s3 = g.push(Op::Add(0.0, vec![(a, 1.0), (b, -1.0)]));
        let p1 = g.push(Op::Mul(
            1.0,
            vec![(a, Power::Int(1)), (b, Power::Int(1)), (c, Power::Int(1))],
        ));
        let p2 = g.push(Op::Mul(
            3.0,
            vec![(a, Power::Int(1)), (b, Power::Int(1)), (d, Power::Int(1))],
        ));
        let (h, outs) = share_pairs(&g, &[s1, s2, s3, p1, p2]);
        let sums = h
            .nodes
            .iter()
            .filter(|o| matches!(o, Op::Add(_, t) if t.len() == 2))
            .count();
        assert_eq!(sums, 4, "{:?}", h.nodes);
        // Values are kept: evaluate both graphs.
        let eval = |g: &Graph, o: NodeId| {
            g.values(|x| match x {
                Input::Field(n) if n == "a" => 1.5,
                Input::Field(n) if n == "b" => -0.7,
                Input::Field(n) if n == "c" => 2.0,
                _ => 0.3,
            })[o]
        };
        for (old, new) in [s1, s2, s3, p1, p2].iter().zip(&outs) {
            assert!((eval(&g, *old) - eval(&h, *new)).abs() < 1e-12);
        }
    }
}
