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
        let name = |d: usize| Ident::new(&format!("{prefix}l{d}"), Span::call_site());
        let unit = |c: NodeId| match graph.nodes[c] {
            Op::Const(1.0) => Some(true),
            Op::Const(-1.0) => Some(false),
            _ => None,
        };
        let fused = self.fused(&need, &unit);
        let mut stmts = Vec::new();
        let mut ops = 0;
        let mut moves = 0;
        for (d, op) in self
            .ops
            .iter()
            .enumerate()
            .filter(|(d, _)| need[*d] && !fused[*d])
        {
            let value = match op {
                LaneOp::Pack(x) => {
                    moves += x
                        .iter()
                        .filter(|id| graph.nodes[**id] != Op::Const(0.0))
                        .count();
                    let [a, b, c, e] = x.map(|id| &values[&id]);
                    quote!(Self::__lanes(#a, #b, #c, #e))
                }
                LaneOp::Lin(terms) => {
                    // Terms with coefficient ±1 first: they start the sum without a product;
                    // then the fused products, each one multiply-add.
                    let is_fused = |v: &Option<usize>| v.is_some_and(|v| fused[v]);
                    let mut sorted: Vec<&(Option<usize>, NodeId)> = terms.iter().collect();
                    sorted.sort_by_key(|(v, c)| match (is_fused(v), unit(*c)) {
                        (true, _) => 2,
                        (false, Some(true)) => 0,
                        (false, Some(false)) => 1,
                        (false, None) => 3,
                    });
                    let mut acc: Option<TokenStream> = None;
                    for (v, c) in sorted {
                        if let Some(LaneOp::Product(k, f)) =
                            v.filter(|v| fused[*v]).map(|v| &self.ops[v])
                        {
                            let positive = unit(*c) == unit(*k);
                            let (a, b) = (name(f[0]), name(f[1]));
                            ops += 1;
                            acc = Some(match (acc, positive) {
                                (None, true) => quote!(Self::__lvmul(#a, #b)),
                                (None, false) => {
                                    ops += 1;
                                    quote!(Self::__lneg(Self::__lvmul(#a, #b)))
                                }
                                (Some(s), true) => quote!(Self::__lvfma(#a, #b, #s)),
                                (Some(s), false) => quote!(Self::__lvfnma(#a, #b, #s)),
                            });
                            continue;
                        }
                        let (vector, coefficient) = match v {
                            Some(v) => {
                                let v = name(*v);
                                (quote!(#v), unit(*c))
                            }
                            None => {
                                let k = &values[c];
                                (quote!(Self::__lsplat(#k)), Some(true))
                            }
                        };
                        let k = &values[c];
                        if !matches!((&acc, coefficient), (None, Some(true))) {
                            ops += 1;
                        }
                        acc = Some(match (acc, coefficient) {
                            (None, Some(true)) => vector,
                            (None, Some(false)) => quote!(Self::__lneg(#vector)),
                            (None, None) => quote!(Self::__lmul(#vector, #k)),
                            (Some(a), Some(true)) => quote!(Self::__ladd(#a, #vector)),
                            (Some(a), Some(false)) => quote!(Self::__lsub(#a, #vector)),
                            (Some(a), None) => quote!(Self::__lfma(#vector, #k, #a)),
                        });
                    }
                    acc.unwrap_or_else(|| quote!(Self::__lsplat(0.0)))
                }
                LaneOp::Product(k, factors) => {
                    let first = name(factors[0]);
                    let mut acc = quote!(#first);
                    for f in &factors[1..] {
                        let f = name(*f);
                        ops += 1;
                        acc = quote!(Self::__lvmul(#acc, #f));
                    }
                    match unit(*k) {
                        Some(true) => acc,
                        Some(false) => {
                            ops += 1;
                            quote!(Self::__lneg(#acc))
                        }
                        None => {
                            ops += 1;
                            let k = &values[k];
                            quote!(Self::__lmul(#acc, #k))
                        }
                    }
                }
            };
            let v = name(d);
            stmts.push(quote!(let #v = #value;));
        }
        let entries = self
            .entries
            .iter()
            .map(|(e, terms)| {
                moves += terms.len();
                let mut sum = TokenStream::new();
                for (k, (d, l, negated)) in terms.iter().enumerate() {
                    let v = name(*d);
                    let l = Literal::usize_unsuffixed(*l);
                    let read = quote!(Self::__lane::<#l>(#v));
                    sum.extend(match (k, negated) {
                        (0, false) => read,
                        (0, true) => quote!(-#read),
                        (_, false) => quote!(+ #read),
                        (_, true) => quote!(- #read),
                    });
                }
                (*e, sum)
            })
            .collect();
        LoweredLanes {
            stmts,
            entries,
            ops,
            moves,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
