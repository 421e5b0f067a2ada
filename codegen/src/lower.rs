//! Lowering: the nodes a function needs, in order, as `let` statements; sine and cosine of one
//! argument come from one `sin_cos`; constants and inputs are inlined; each node's expression and
//! the cycle its value is ready from `arith` (a sum's terms and a product's factors in the order
//! their values are ready, so that a late value waits at the end of a chain, not at its start);
//! `Lowered::in_order` then puts the emitted statements in the order `order` picks.

use crate::emit::{Input, Stats};
use crate::ir::{Graph, NodeId, Op, Power};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

mod arith;
mod order;
pub(crate) use arith::fold_literals;
use arith::{call, chunked_sum, kept_product, latency, product, sum, Product};

/// The longest sum emitted as one expression.
pub(crate) const CHUNK: usize = 24;

pub(crate) struct Lowered {
    pub stmts: Vec<TokenStream>,
    /// The cycle each statement's value is ready (the lowering's latency estimate), for
    /// `in_order`, which takes it.
    ready: Vec<u32>,
    /// The value of each requested output node.
    pub values: HashMap<NodeId, TokenStream>,
    pub stats: Stats,
}

impl Lowered {
    /// The statements in the order `order` picks for the registers: for the lowering that is
    /// emitted, not for those only costed (`share::operation_count`) or set aside.
    pub(crate) fn in_order(mut self) -> Self {
        let ready = std::mem::take(&mut self.ready);
        self.stmts = order::by_register_pressure(std::mem::take(&mut self.stmts), &ready);
        self
    }
}

pub(crate) fn literal(x: f64) -> TokenStream {
    let lit = magnitude(x);
    if x < 0.0 {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}

/// |x| as a literal. A number a literal cannot write (beyond f64's range) becomes `f64::NAN`:
/// the caller refuses such a model before emitting it (`denavit::generate`), but costing a
/// candidate lowers it first, and `proc_macro2` panics on a non-finite literal.
pub(crate) fn magnitude(x: f64) -> TokenStream {
    if x.is_finite() {
        let lit = Literal::f64_unsuffixed(x.abs());
        quote!(#lit)
    } else {
        quote!(f64::NAN)
    }
}

pub(crate) fn input_tokens(i: &Input) -> TokenStream {
    match i {
        Input::Entry(name, k) => {
            let (a, k) = (format_ident!("{}", name), Literal::usize_unsuffixed(*k));
            quote!(#a[#k])
        }
        Input::Field(name) => {
            let f = format_ident!("{}", name);
            quote!(self.#f)
        }
        Input::Arg(name) => {
            let a = format_ident!("{}", name);
            quote!(#a)
        }
        Input::Path(path) => path.parse().expect("a path"),
    }
}

/// The nodes reachable from `outputs`.
fn needed(graph: &Graph, outputs: &[NodeId]) -> Vec<bool> {
    let mut need = vec![false; graph.nodes.len()];
    let mut stack: Vec<NodeId> = outputs.to_vec();
    while let Some(i) = stack.pop() {
        if need[i] {
            continue;
        }
        need[i] = true;
        match &graph.nodes[i] {
            Op::Const(_) | Op::Input(_) => {}
            Op::Add(_, ts) => stack.extend(ts.iter().map(|(t, _)| *t)),
            Op::Mul(_, fs) => stack.extend(fs.iter().map(|(f, _)| *f)),
            Op::Sin(a) | Op::Cos(a) | Op::Tan(a) | Op::Atan(a) | Op::Sign(a) => stack.push(*a),
            Op::Atan2(y, x) => stack.extend([*y, *x]),
        }
    }
    need
}

/// The products to fuse into the one sum that uses them: used once, by a sum that adds them with
/// coefficient ±1, not an output, with positive integer exponents only and at least one
/// multiplication. The sum then adds the product's last factor through
/// `Self::__fma(rest, last, acc)`, one instruction instead of two.
fn fusable(graph: &Graph, outputs: &[NodeId], need: &[bool]) -> Vec<bool> {
    let n = graph.nodes.len();
    let mut uses = vec![0usize; n];
    let mut by_sum = vec![false; n];
    for &o in outputs {
        uses[o] += 2;
    }
    for (i, op) in graph.nodes.iter().enumerate() {
        if !need[i] {
            continue;
        }
        match op {
            Op::Add(_, ts) => {
                for (t, k) in ts {
                    uses[*t] += 1;
                    by_sum[*t] = k.abs() == 1.0;
                }
            }
            Op::Mul(_, fs) => fs.iter().for_each(|(f, _)| uses[*f] += 1),
            Op::Sin(a) | Op::Cos(a) | Op::Tan(a) | Op::Atan(a) | Op::Sign(a) => uses[*a] += 1,
            Op::Atan2(y, x) => {
                uses[*y] += 1;
                uses[*x] += 1;
            }
            Op::Const(_) | Op::Input(_) => {}
        }
    }
    (0..n)
        .map(|i| {
            need[i]
                && uses[i] == 1
                && by_sum[i]
                && matches!(&graph.nodes[i], Op::Mul(c, fs)
                    if fs.iter().all(|(_, p)| matches!(p, Power::Int(k) if *k > 0))
                        // at least one multiplication: not a bare ±x
                        && (fs.len() > 1 || c.abs() != 1.0 || matches!(fs[0].1, Power::Int(k) if k > 1)))
        })
        .collect()
}

/// The sines and cosines of inputs (the joint angles) first, four angles per call of the 4-lane
/// `Self::__sin_cos4`, the angles left over (the count's remainder by four) in the first call,
/// the scalar `Self::__sin_cos` for a lone one: the first angles are the base's joints', which
/// the recursions need first, and the scalar kernel's result is ready some ten cycles before the
/// vector kernel's (no lanes to pack and unpack). With more than one call, one range check of
/// all the angles (`__trig_within`) comes first and each call takes its answer (`__sin_cos_in`,
/// `__sin_cos4_in`): a call's own check falls back to the library, and a call between the kernels
/// made LLVM spill the earlier kernel's results to the stack on the fast path too (A/B of τ
/// against one check per call and the lone angle last, stop 41: the UR5 0.94, the generic 6R
/// 0.97, the Puma 1.01). A function's only angle takes the scalar helper, and so do angles
/// computed in the function, where they are first used.
fn batch_trig(
    graph: &Graph,
    trig: &HashMap<NodeId, (Option<NodeId>, Option<NodeId>)>,
    prefix: &str,
    (tok, stmts, stats): (
        &mut [Option<TokenStream>],
        &mut Vec<TokenStream>,
        &mut Stats,
    ),
) -> Vec<NodeId> {
    let mut angles: Vec<(NodeId, Angle)> = trig
        .keys()
        .filter_map(|&a| Angle::of(graph, a).map(|angle| (a, angle)))
        .collect();
    // In the joints' order (q's entries by index): the order the recursions need them in.
    angles.sort_unstable_by_key(|(a, angle)| match angle.input {
        Input::Entry(name, k) => (0, *name, *k, *a),
        _ => (1, "", 0, *a),
    });
    // An angle computed from its input (k·q + c) once, for the call and for any other use.
    let mut computed = Vec::new();
    for (a, angle) in &angles {
        if angle.affine.is_some() {
            angle.count(stats);
            let name = format_ident!("{}{}", prefix, a);
            let value = angle.tokens();
            stmts.push(quote!(let #name = #value;));
            tok[*a] = Some(quote!(#name));
            computed.push(*a);
        }
    }
    let arg = |a: NodeId, angle: &Angle, tok: &[Option<TokenStream>]| match angle.affine {
        Some(_) => tok[a].clone().expect("computed above"),
        None => input_tokens(angle.input),
    };
    let (left_over, fours) = angles.split_at(angles.len() % 4);
    let groups: Vec<&[(NodeId, Angle)]> = std::iter::once(left_over)
        .filter(|g| !g.is_empty())
        .chain(fours.chunks(4))
        .collect();
    let within = (groups.len() > 1).then(|| {
        let name = format_ident!("{}within", prefix);
        let args: Vec<TokenStream> = angles
            .iter()
            .map(|(a, angle)| arg(*a, angle, tok))
            .collect();
        stmts.push(quote!(let #name = Self::__trig_within([#(#args),*]);));
        name
    });
    for group in groups {
        let (mut sines, mut cosines, mut args) = (Vec::new(), Vec::new(), Vec::new());
        for (a, angle) in group {
            let (sn, cn) = sin_cos_names(*a, trig[a], prefix, tok);
            stats.trig += 1;
            sines.push(quote!(#sn));
            cosines.push(quote!(#cn));
            args.push(arg(*a, angle, tok));
        }
        if group.len() == 1 {
            let (sn, cn, arg) = (&sines[0], &cosines[0], &args[0]);
            stmts.push(match &within {
                Some(w) => quote!(let (#sn, #cn) = Self::__sin_cos_in(#arg, #w);),
                None => quote!(let (#sn, #cn) = Self::__sin_cos(#arg);),
            });
            continue;
        }
        for _ in group.len()..4 {
            sines.push(quote!(_));
            cosines.push(quote!(_));
            args.push(quote!(0.0));
        }
        stmts.push(match &within {
            Some(w) => quote!(
                let ([#(#sines),*], [#(#cosines),*]) = Self::__sin_cos4_in([#(#args),*], #w);
            ),
            None => quote!(
                let ([#(#sines),*], [#(#cosines),*]) = Self::__sin_cos4([#(#args),*]);
            ),
        });
    }
    computed
}

/// An angle the batched sines and cosines take: an input, or an input times a constant plus one
/// (a joint's offset, a mimic joint's multiplier and offset), computed where the call reads it.
struct Angle<'g> {
    input: &'g Input,
    /// k·input + c, where not (1, 0).
    affine: Option<(f64, f64)>,
}

impl<'g> Angle<'g> {
    fn of(graph: &'g Graph, a: NodeId) -> Option<Self> {
        match &graph.nodes[a] {
            Op::Input(input) => Some(Angle {
                input,
                affine: None,
            }),
            Op::Add(c, terms) => match terms[..] {
                [(t, k)] => match &graph.nodes[t] {
                    Op::Input(input) => Some(Angle {
                        input,
                        affine: Some((k, *c)),
                    }),
                    _ => None,
                },
                _ => None,
            },
            _ => None,
        }
    }

    /// The angle's value from its input (`x`, `c + x` or `Self::__fma(k, x, c)`).
    fn tokens(&self) -> TokenStream {
        let x = input_tokens(self.input);
        match self.affine {
            None => x,
            Some((k, c)) => {
                let c = literal(c);
                if k == 1.0 {
                    quote!(#c + #x)
                } else {
                    let k = literal(k);
                    quote!(Self::__fma(#k, #x, #c))
                }
            }
        }
    }

    /// Its operations, into the function's counts.
    fn count(&self, stats: &mut Stats) {
        if let Some((k, _)) = self.affine {
            stats.add += 1;
            if k != 1.0 {
                stats.mul += 1;
                stats.fused += 1;
            }
        }
    }
}

pub(crate) fn lower(graph: &Graph, outputs: &[NodeId], prefix: &str) -> Lowered {
    let need = needed(graph, outputs);
    let fuse = fusable(graph, outputs, &need);
    let mut kept: HashMap<NodeId, Product> = HashMap::new();
    let trig = sin_cos_pairs(graph, &need);
    let mut tok: Vec<Option<TokenStream>> = vec![None; graph.nodes.len()];
    let mut stmts = Vec::new();
    let mut stats = Stats::default();
    let computed = batch_trig(graph, &trig, prefix, (&mut tok, &mut stmts, &mut stats));
    // The cycle each statement's value is ready, for their order.
    let mut stmt_ready: Vec<u32> = vec![latency::SIN_COS; stmts.len()];
    // The cycle each node's value is ready (inputs and constants at 0, the inputs' sines and
    // cosines at SIN_COS), and the value of each node that is a literal or folds to one.
    let mut ready: Vec<u32> = tok
        .iter()
        .map(|t| latency::SIN_COS * u32::from(t.is_some()))
        .collect();
    for a in computed {
        ready[a] = latency::FMA;
    }
    let mut literals: Vec<Option<f64>> = vec![None; graph.nodes.len()];
    let cf = quote!(<f64 as ::nalgebra::ComplexField>);
    for (i, op) in graph.nodes.iter().enumerate() {
        if !need[i] || tok[i].is_some() {
            continue;
        }
        let name = format_ident!("{}{}", prefix, i);
        let folded = fold_literals(&literals, op);
        let op = folded.as_ref().unwrap_or(op);
        let (value, r) = match op {
            Op::Const(x) => {
                tok[i] = Some(literal(*x));
                literals[i] = Some(*x);
                continue;
            }
            Op::Input(inp) => {
                tok[i] = Some(input_tokens(inp));
                continue;
            }
            Op::Sin(a) | Op::Cos(a) => {
                stmts.push(sin_cos(*a, trig[a], prefix, &mut tok));
                for node in [trig[a].0, trig[a].1].into_iter().flatten() {
                    ready[node] = ready[*a] + latency::SIN_COS;
                }
                stmt_ready.resize(stmts.len(), ready[*a] + latency::SIN_COS);
                stats.trig += 1;
                continue;
            }
            Op::Tan(_) | Op::Atan(_) | Op::Atan2(..) | Op::Sign(_) => {
                call(op, (&tok, &ready), &mut stats, &cf)
            }
            Op::Add(c, terms) if terms.len() > CHUNK => {
                let part = |k: usize| format_ident!("{}{}_{}", prefix, i, k);
                chunked_sum(
                    *c,
                    terms,
                    &part,
                    (&tok, &ready, &kept),
                    &mut stmts,
                    &mut stats,
                )
            }
            Op::Add(c, terms) => sum(*c, terms, (&tok, &ready), &kept, &mut stats),
            Op::Mul(c, factors) if fuse[i] => {
                kept.insert(i, kept_product(*c, factors, &tok, &ready));
                continue;
            }
            Op::Mul(c, factors) => product(*c, factors, (&tok, &ready), &mut stats, &cf),
        };
        ready[i] = r;
        tok[i] = Some(named(value, name, &mut stmts));
        stmt_ready.resize(stmts.len(), r);
    }
    let values = outputs
        .iter()
        .map(|&o| (o, tok[o].clone().expect("lowered")))
        .collect();
    Lowered {
        stmts,
        ready: stmt_ready,
        values,
        stats,
    }
}

/// Sine and cosine nodes of the same argument: argument → (sine, cosine).
fn sin_cos_pairs(
    graph: &Graph,
    need: &[bool],
) -> HashMap<NodeId, (Option<NodeId>, Option<NodeId>)> {
    let mut trig: HashMap<NodeId, (Option<NodeId>, Option<NodeId>)> = HashMap::new();
    for (i, op) in graph.nodes.iter().enumerate() {
        match op {
            Op::Sin(a) if need[i] => trig.entry(*a).or_default().0 = Some(i),
            Op::Cos(a) if need[i] => trig.entry(*a).or_default().1 = Some(i),
            _ => {}
        }
    }
    trig
}

/// `let (s, c) = Self::__sin_cos(arg);` for an angle that `batch_trig` left, its sine and
/// cosine nodes named.
fn sin_cos(
    a: NodeId,
    (s, c): (Option<NodeId>, Option<NodeId>),
    prefix: &str,
    tok: &mut [Option<TokenStream>],
) -> TokenStream {
    let arg = tok[a].clone().expect("children come first");
    let (sn, cn) = sin_cos_names(a, (s, c), prefix, tok);
    quote!(let (#sn, #cn) = Self::__sin_cos(#arg);)
}

/// The names of the sine and cosine of angle node `a`, given to its sine and cosine nodes.
fn sin_cos_names(
    a: NodeId,
    (s, c): (Option<NodeId>, Option<NodeId>),
    prefix: &str,
    tok: &mut [Option<TokenStream>],
) -> (proc_macro2::Ident, proc_macro2::Ident) {
    let (sn, cn) = (
        format_ident!("{}s{}", prefix, a),
        format_ident!("{}c{}", prefix, a),
    );
    if let Some(s) = s {
        tok[s] = Some(quote!(#sn));
    }
    if let Some(c) = c {
        tok[c] = Some(quote!(#cn));
    }
    (sn, cn)
}

/// `let name = value;` and the name, or the value itself where it is one identifier (a copy,
/// `let v0_7 = v0_6;`, would be the same value, not a new `let`).
fn named(
    value: TokenStream,
    name: proc_macro2::Ident,
    stmts: &mut Vec<TokenStream>,
) -> TokenStream {
    if is_plain_name(&value) {
        return value;
    }
    stmts.push(quote!(let #name = #value;));
    quote!(#name)
}

/// Whether `value` is one identifier.
fn is_plain_name(value: &TokenStream) -> bool {
    let mut it = value.clone().into_iter();
    matches!(
        (it.next(), it.next()),
        (Some(proc_macro2::TokenTree::Ident(_)), None)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angles q + c (a joint's offset) and k·q + c (a mimic joint's) join the 4-lane call beside
    /// plain ones, each computed once before it and counted once.
    #[test]
    fn affine_angles_are_batched_with_plain_ones() {
        let mut g = Graph::default();
        let q: Vec<NodeId> = (0..3)
            .map(|k| g.push(Op::Input(Input::Entry("q", k))))
            .collect();
        let offset = g.push(Op::Add(0.4, vec![(q[0], 1.0)]));
        let mimic = g.push(Op::Add(-0.1, vec![(q[1], 2.0)]));
        let mut outputs = Vec::new();
        for a in [offset, mimic, q[2]] {
            outputs.push(g.push(Op::Sin(a)));
            outputs.push(g.push(Op::Cos(a)));
        }
        let low = lower(&g, &outputs, "v");
        let text: Vec<String> = low.stmts.iter().map(|s| s.to_string()).collect();
        let calls: Vec<&String> = text.iter().filter(|t| t.contains("__sin_cos")).collect();
        assert_eq!(calls.len(), 1, "one call: {text:?}");
        assert!(calls[0].contains("__sin_cos4"), "{text:?}");
        let offset_let = format!("let v{offset} = 0.4 + q [0]");
        assert_eq!(
            text.iter().filter(|t| t.starts_with(&offset_let)).count(),
            1,
            "{text:?}"
        );
        assert!(
            text.iter().any(|t| t.contains("__fma (2.0 , q [1]")),
            "{text:?}"
        );
        // Two additions and one multiplication for the two angles, one of them fused.
        assert_eq!((low.stats.add, low.stats.mul, low.stats.fused), (2, 1, 1));
    }
}
