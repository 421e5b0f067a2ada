//! Vector code: 4-lane values, each four scalars, a linear combination of earlier vectors with
//! scalar coefficients, or a product of earlier vectors, computed after a function's scalar
//! statements; lanes of them add to (or subtract from) output entries. The generated impl's
//! `Self::__l*` helpers do the lane arithmetic in the target's form: one AVX register, two SSE2
//! registers, or a `[f64; 4]` (`lane_helpers.rs`).

use crate::ir::{Graph, NodeId, Op};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use std::collections::HashMap;

/// One vector.
#[derive(Clone, Debug, PartialEq)]
pub enum LaneOp {
    /// Four scalar nodes.
    Pack([NodeId; 4]),
    /// Σ coefficient · vector: `Some(d)` an earlier vector of the block, `None` the all-ones
    /// vector; each coefficient a scalar node.
    Lin(Vec<(Option<usize>, NodeId)>),
    /// coefficient · Π earlier vectors of the block (one or more, repeated for a power), the
    /// coefficient a scalar node. A product of two with coefficient ±1 read once, by a term of
    /// a `Lin` with coefficient ±1, is fused into that sum (a multiply-add of vectors).
    Product(NodeId, Vec<usize>),
}

/// Lane l of vector d, negated or not: (d, l, negated).
pub type LaneRead = (usize, usize, bool);

/// A function's vector code.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lanes {
    pub ops: Vec<LaneOp>,
    /// Output entry (its index in the output's row-major entries) += Σ ± lane l of vector d, over
    /// (d, l, negated).
    pub entries: Vec<(usize, Vec<LaneRead>)>,
}

/// The lowered vector code.
pub(crate) struct LoweredLanes {
    pub stmts: Vec<TokenStream>,
    /// What each entry adds.
    pub entries: HashMap<usize, TokenStream>,
    /// Vector operations (additions, multiplications and multiply-adds of 4 lanes).
    pub ops: usize,
    /// Lanes packed from (non-zero) scalars or read back into one: about an instruction each.
    pub moves: usize,
}

impl Lanes {
    /// Two functions' vector code as one output's: `a`'s vectors, then `b`'s; each entry's reads
    /// go to the entries its function's `place` gives (none, one, or more: a symmetric matrix's
    /// mirror), reads of one entry concatenated.
    pub fn combine(
        (a, place_a): (Lanes, &dyn Fn(usize) -> Vec<usize>),
        (b, place_b): (Lanes, &dyn Fn(usize) -> Vec<usize>),
    ) -> Lanes {
        let shift = a.ops.len();
        let mut ops = a.ops;
        ops.extend(b.ops.into_iter().map(|op| {
            match op {
                LaneOp::Pack(x) => LaneOp::Pack(x),
                LaneOp::Lin(terms) => LaneOp::Lin(
                    terms
                        .into_iter()
                        .map(|(v, c)| (v.map(|v| v + shift), c))
                        .collect(),
                ),
                LaneOp::Product(c, f) => {
                    LaneOp::Product(c, f.into_iter().map(|f| f + shift).collect())
                }
            }
        }));
        let mut entries: std::collections::BTreeMap<usize, Vec<LaneRead>> = Default::default();
        let mut add = |e: Vec<(usize, Vec<LaneRead>)>, place: &dyn Fn(usize) -> Vec<usize>, by| {
            for (k, reads) in e {
                let reads: Vec<LaneRead> = reads.iter().map(|&(d, l, n)| (d + by, l, n)).collect();
                for at in place(k) {
                    entries.entry(at).or_default().extend(reads.iter().copied());
                }
            }
        };
        add(a.entries, place_a, 0);
        add(b.entries, place_b, shift);
        Lanes {
            ops,
            entries: entries.into_iter().collect(),
        }
    }

    /// The vectors the entries need, directly or through others.
    fn needed(&self) -> Vec<bool> {
        let mut need = vec![false; self.ops.len()];
        let mut stack: Vec<usize> = self
            .entries
            .iter()
            .flat_map(|(_, t)| t.iter().map(|(d, _, _)| *d))
            .collect();
        while let Some(d) = stack.pop() {
            if std::mem::replace(&mut need[d], true) {
                continue;
            }
            match &self.ops[d] {
                LaneOp::Lin(terms) => stack.extend(terms.iter().filter_map(|(v, _)| *v)),
                LaneOp::Product(_, factors) => stack.extend(factors),
                LaneOp::Pack(_) => {}
            }
        }
        need
    }

    /// The scalar nodes the needed vectors read.
    pub(crate) fn scalar_inputs(&self) -> Vec<NodeId> {
        let need = self.needed();
        let mut out = Vec::new();
        for (op, _) in self.ops.iter().zip(&need).filter(|(_, n)| **n) {
            match op {
                LaneOp::Pack(x) => out.extend(x),
                LaneOp::Lin(terms) => out.extend(terms.iter().map(|(_, c)| *c)),
                LaneOp::Product(c, _) => out.push(*c),
            }
        }
        out
    }

    /// Whether a vector multiplies vectors (the impl then needs `Self::__lv*`).
    pub(crate) fn has_products(&self) -> bool {
        self.ops.iter().any(|op| matches!(op, LaneOp::Product(..)))
    }

    /// The products fused into the one sum that reads them: two factors, coefficient ±1, read
    /// once, by a term of coefficient ±1 (`unit` tells a coefficient's sign when it is ±1).
    fn fused(&self, need: &[bool], unit: &dyn Fn(NodeId) -> Option<bool>) -> Vec<bool> {
        let mut uses = vec![0usize; self.ops.len()];
        let mut unit_terms = vec![0usize; self.ops.len()];
        for (op, _) in self.ops.iter().zip(need).filter(|(_, n)| **n) {
            match op {
                LaneOp::Lin(terms) => {
                    for (v, c) in terms {
                        if let Some(v) = v {
                            uses[*v] += 1;
                            unit_terms[*v] += usize::from(unit(*c).is_some());
                        }
                    }
                }
                LaneOp::Product(_, factors) => factors.iter().for_each(|f| uses[*f] += 1),
                LaneOp::Pack(_) => {}
            }
        }
        for (_, reads) in &self.entries {
            reads.iter().for_each(|(d, _, _)| uses[*d] += 2);
        }
        self.ops
            .iter()
            .enumerate()
            .map(|(d, op)| match op {
                LaneOp::Product(c, f) => {
                    need[d]
                        && f.len() == 2
                        && unit(*c).is_some()
                        && uses[d] == 1
                        && unit_terms[d] == 1
                }
                _ => false,
            })
            .collect()
    }

    /// `let` statements for the needed vectors, given the scalar nodes' values.
    pub(crate) fn lower(
        &self,
        graph: &Graph,
        values: &HashMap<NodeId, TokenStream>,
        prefix: &str,
    ) -> LoweredLanes {
        let need = self.needed();
        let unit = |c: NodeId| unit(graph, c);
        let fused = self.fused(&need, &unit);
        let mut low = Lowering {
            lanes: self,
            graph,
            values,
            prefix,
            fused,
            ops: 0,
            moves: 0,
        };
        let mut stmts = Vec::new();
        for (d, op) in self.ops.iter().enumerate() {
            if !need[d] || low.fused[d] {
                continue;
            }
            let value = match op {
                LaneOp::Pack(x) => low.pack(x),
                LaneOp::Lin(terms) => low.lin(terms),
                LaneOp::Product(k, factors) => low.product(*k, factors),
            };
            let v = low.name(d);
            stmts.push(quote!(let #v = #value;));
        }
        let entries = self
            .entries
            .iter()
            .map(|(e, terms)| (*e, low.entry(terms)))
            .collect();
        LoweredLanes {
            stmts,
            entries,
            ops: low.ops,
            moves: low.moves,
        }
    }
}

/// A coefficient's sign when it is ±1.
fn unit(graph: &Graph, c: NodeId) -> Option<bool> {
    match graph.nodes[c] {
        Op::Const(1.0) => Some(true),
        Op::Const(-1.0) => Some(false),
        _ => None,
    }
}

/// What lowering a block's vectors reads, and the operations and lane moves counted so far.
struct Lowering<'a> {
    lanes: &'a Lanes,
    graph: &'a Graph,
    values: &'a HashMap<NodeId, TokenStream>,
    prefix: &'a str,
    fused: Vec<bool>,
    ops: usize,
    moves: usize,
}

impl Lowering<'_> {
    fn name(&self, d: usize) -> Ident {
        Ident::new(&format!("{}l{d}", self.prefix), Span::call_site())
    }

    fn unit(&self, c: NodeId) -> Option<bool> {
        unit(self.graph, c)
    }

    fn pack(&mut self, x: &[NodeId; 4]) -> TokenStream {
        self.moves += x
            .iter()
            .filter(|id| self.graph.nodes[**id] != Op::Const(0.0))
            .count();
        let [a, b, c, e] = x.map(|id| &self.values[&id]);
        quote!(Self::__lanes(#a, #b, #c, #e))
    }

    /// Terms with coefficient ±1 first: they start the sum without a product; then the fused
    /// products, each one multiply-add.
    fn lin(&mut self, terms: &[(Option<usize>, NodeId)]) -> TokenStream {
        let is_fused = |v: &Option<usize>| v.is_some_and(|v| self.fused[v]);
        let mut sorted: Vec<&(Option<usize>, NodeId)> = terms.iter().collect();
        sorted.sort_by_key(|(v, c)| match (is_fused(v), self.unit(*c)) {
            (true, _) => 2,
            (false, Some(true)) => 0,
            (false, Some(false)) => 1,
            (false, None) => 3,
        });
        let mut acc: Option<TokenStream> = None;
        for (v, c) in sorted {
            acc = Some(match v.filter(|v| self.fused[*v]) {
                Some(p) => self.fused_term(acc, p, *c),
                None => self.term(acc, *v, *c),
            });
        }
        acc.unwrap_or_else(|| quote!(Self::__lsplat(0.0)))
    }

    /// acc ± a·b for the fused product `p` = k·a·b and the term's coefficient c.
    fn fused_term(&mut self, acc: Option<TokenStream>, p: usize, c: NodeId) -> TokenStream {
        let LaneOp::Product(k, f) = &self.lanes.ops[p] else {
            unreachable!("only products are fused")
        };
        let positive = self.unit(c) == self.unit(*k);
        let (a, b) = (self.name(f[0]), self.name(f[1]));
        self.ops += 1;
        match (acc, positive) {
            (None, true) => quote!(Self::__lvmul(#a, #b)),
            (None, false) => {
                self.ops += 1;
                quote!(Self::__lneg(Self::__lvmul(#a, #b)))
            }
            (Some(s), true) => quote!(Self::__lvfma(#a, #b, #s)),
            (Some(s), false) => quote!(Self::__lvfnma(#a, #b, #s)),
        }
    }

    /// acc + c·v (v an earlier vector, or all ones for `None`).
    fn term(&mut self, acc: Option<TokenStream>, v: Option<usize>, c: NodeId) -> TokenStream {
        let (vector, coefficient) = match v {
            Some(v) => {
                let v = self.name(v);
                (quote!(#v), self.unit(c))
            }
            None => {
                let k = &self.values[&c];
                (quote!(Self::__lsplat(#k)), Some(true))
            }
        };
        let k = &self.values[&c];
        if !matches!((&acc, coefficient), (None, Some(true))) {
            self.ops += 1;
        }
        match (acc, coefficient) {
            (None, Some(true)) => vector,
            (None, Some(false)) => quote!(Self::__lneg(#vector)),
            (None, None) => quote!(Self::__lmul(#vector, #k)),
            (Some(a), Some(true)) => quote!(Self::__ladd(#a, #vector)),
            (Some(a), Some(false)) => quote!(Self::__lsub(#a, #vector)),
            (Some(a), None) => quote!(Self::__lfma(#vector, #k, #a)),
        }
    }

    fn product(&mut self, k: NodeId, factors: &[usize]) -> TokenStream {
        let first = self.name(factors[0]);
        let mut acc = quote!(#first);
        for f in &factors[1..] {
            let f = self.name(*f);
            self.ops += 1;
            acc = quote!(Self::__lvmul(#acc, #f));
        }
        match self.unit(k) {
            Some(true) => acc,
            Some(false) => {
                self.ops += 1;
                quote!(Self::__lneg(#acc))
            }
            None => {
                self.ops += 1;
                let k = &self.values[&k];
                quote!(Self::__lmul(#acc, #k))
            }
        }
    }

    /// What an entry adds: Σ ± its lanes.
    fn entry(&mut self, terms: &[LaneRead]) -> TokenStream {
        self.moves += terms.len();
        let mut sum = TokenStream::new();
        for (k, (d, l, negated)) in terms.iter().enumerate() {
            let v = self.name(*d);
            let l = Literal::usize_unsuffixed(*l);
            let read = quote!(Self::__lane::<#l>(#v));
            sum.extend(match (k, negated) {
                (0, false) => read,
                (0, true) => quote!(-#read),
                (_, false) => quote!(+ #read),
                (_, true) => quote!(- #read),
            });
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The second function's vectors follow the first's, its references and reads shifted; each
    /// entry's reads go where `place` says, reads of one entry together.
    #[test]
    fn combined_lanes_shift_the_second_and_place_both() {
        let a = Lanes {
            ops: vec![LaneOp::Pack([0, 1, 2, 3])],
            entries: vec![(0, vec![(0, 0, false)]), (1, vec![(0, 1, false)])],
        };
        let b = Lanes {
            ops: vec![
                LaneOp::Pack([4, 5, 6, 7]),
                LaneOp::Lin(vec![(Some(0), 8), (None, 9)]),
                LaneOp::Product(10, vec![0, 1]),
            ],
            entries: vec![(1, vec![(2, 3, true)])],
        };
        let c = Lanes::combine(
            (a, &|k| if k == 0 { vec![0] } else { vec![1, 4] }),
            (b, &|k| vec![k + 3]),
        );
        assert_eq!(c.ops.len(), 4);
        assert_eq!(c.ops[2], LaneOp::Lin(vec![(Some(1), 8), (None, 9)]));
        assert_eq!(c.ops[3], LaneOp::Product(10, vec![1, 2]));
        assert_eq!(
            c.entries,
            vec![
                (0, vec![(0, 0, false)]),
                (1, vec![(0, 1, false)]),
                (4, vec![(0, 1, false), (3, 3, true)]),
            ]
        );
    }

    /// a·b read once by a sum with coefficient −1 becomes one fused c − a·b; a product an entry
    /// reads stays a vector of its own.
    #[test]
    fn a_product_read_once_by_a_sum_is_fused_into_it() {
        let mut g = Graph::default();
        let (one, minus, two) = (
            g.push(Op::Const(1.0)),
            g.push(Op::Const(-1.0)),
            g.push(Op::Const(2.0)),
        );
        let x = g.push(Op::Const(0.5));
        let values: HashMap<NodeId, TokenStream> = [
            (one, quote!(1.0)),
            (minus, quote!((-1.0))),
            (two, quote!(2.0)),
            (x, quote!(x)),
        ]
        .into_iter()
        .collect();
        let lanes = Lanes {
            ops: vec![
                LaneOp::Pack([x; 4]),
                LaneOp::Pack([x; 4]),
                LaneOp::Product(one, vec![0, 1]),
                LaneOp::Lin(vec![(Some(0), one), (Some(2), minus)]),
                LaneOp::Product(two, vec![0, 1, 1]),
            ],
            entries: vec![(0, vec![(3, 0, false)]), (1, vec![(4, 2, true)])],
        };
        let low = lanes.lower(&g, &values, "v");
        let text: Vec<String> = low.stmts.iter().map(|s| s.to_string()).collect();
        assert_eq!(text.len(), 4, "{text:?}");
        assert_eq!(
            text[2], "let vl3 = Self :: __lvfnma (vl0 , vl1 , vl0) ;",
            "{text:?}"
        );
        assert_eq!(
            text[3],
            "let vl4 = Self :: __lmul (Self :: __lvmul (Self :: __lvmul (vl0 , vl1) , vl1) , 2.0) ;",
            "{text:?}"
        );
        // One fused multiply-add; two products and a scaling.
        assert_eq!(low.ops, 4);
        assert!(lanes.has_products());
    }
}
