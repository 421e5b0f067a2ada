//! Lowering: the nodes a function needs, in order, as `let` statements; sine and cosine of one
//! argument come from one `sin_cos`; constants and inputs are inlined.

use crate::emit::{Input, Stats};
use crate::ir::{Graph, NodeId, Op, Power};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// The longest sum emitted as one expression.
const CHUNK: usize = 24;

pub(crate) struct Lowered {
    pub stmts: Vec<TokenStream>,
    /// The value of each requested output node.
    pub values: HashMap<NodeId, TokenStream>,
    pub stats: Stats,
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
fn magnitude(x: f64) -> TokenStream {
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
/// `Self::__sin_cos4`, a lone last one too: the scalar helper is not inlined, and its call
/// clobbers the registers holding the other angles' sines and cosines (the UR5's and the Puma's B
/// ran 4 % faster without it, their g and τ the same). A function's only angle takes the scalar
/// helper (nothing is live across its call), and so do angles computed in the function, where
/// they are first used.
fn batch_trig(
    graph: &Graph,
    trig: &HashMap<NodeId, (Option<NodeId>, Option<NodeId>)>,
    prefix: &str,
    (tok, stmts, stats): (
        &mut [Option<TokenStream>],
        &mut Vec<TokenStream>,
        &mut Stats,
    ),
) {
    let mut angles: Vec<(NodeId, &Input)> = trig
        .keys()
        .filter_map(|&a| match &graph.nodes[a] {
            Op::Input(input) => Some((a, input)),
            _ => None,
        })
        .collect();
    angles.sort_unstable_by_key(|(a, _)| *a);
    for group in angles.chunks(4) {
        let (mut sines, mut cosines, mut args) = (Vec::new(), Vec::new(), Vec::new());
        for &(a, input) in group {
            let (sn, cn) = sin_cos_names(a, trig[&a], prefix, tok);
            stats.trig += 1;
            sines.push(quote!(#sn));
            cosines.push(quote!(#cn));
            args.push(input_tokens(input));
        }
        if angles.len() == 1 {
            let (sn, cn, arg) = (&sines[0], &cosines[0], &args[0]);
            stmts.push(quote!(let (#sn, #cn) = Self::__sin_cos(#arg);));
            continue;
        }
        for _ in group.len()..4 {
            sines.push(quote!(_));
            cosines.push(quote!(_));
            args.push(quote!(0.0));
        }
        stmts.push(quote!(
            let ([#(#sines),*], [#(#cosines),*]) = Self::__sin_cos4([#(#args),*]);
        ));
    }
}

/// A product kept for the sum that uses it: its constant and its factors' tokens (a factor
/// repeated for its exponent).
struct Product {
    c: f64,
    factors: Vec<TokenStream>,
}

pub(crate) fn lower(graph: &Graph, outputs: &[NodeId], prefix: &str) -> Lowered {
    let need = needed(graph, outputs);
    let fuse = fusable(graph, outputs, &need);
    let mut kept: HashMap<NodeId, Product> = HashMap::new();
    let trig = sin_cos_pairs(graph, &need);
    let mut tok: Vec<Option<TokenStream>> = vec![None; graph.nodes.len()];
    let mut stmts = Vec::new();
    let mut stats = Stats::default();
    batch_trig(graph, &trig, prefix, (&mut tok, &mut stmts, &mut stats));
    let cf = quote!(<f64 as ::nalgebra::ComplexField>);
    for (i, op) in graph.nodes.iter().enumerate() {
        if !need[i] || tok[i].is_some() {
            continue;
        }
        let get = |tok: &Vec<Option<TokenStream>>, j: NodeId| {
            tok[j].clone().expect("children come first")
        };
        let name = format_ident!("{}{}", prefix, i);
        let value = match op {
            Op::Const(x) => {
                tok[i] = Some(literal(*x));
                continue;
            }
            Op::Input(inp) => {
                tok[i] = Some(input_tokens(inp));
                continue;
            }
            Op::Sin(a) | Op::Cos(a) => {
                stmts.push(sin_cos(*a, trig[a], prefix, &mut tok));
                stats.trig += 1;
                continue;
            }
            Op::Tan(a) => {
                stats.trig += 1;
                let a = get(&tok, *a);
                quote!(#cf::tan(#a))
            }
            Op::Atan(a) => {
                stats.trig += 1;
                let a = get(&tok, *a);
                quote!(#cf::atan(#a))
            }
            Op::Atan2(y, x) => {
                stats.trig += 1;
                let (y, x) = (get(&tok, *y), get(&tok, *x));
                quote!(<f64 as ::nalgebra::RealField>::atan2(#y, #x))
            }
            Op::Sign(a) => {
                let a = get(&tok, *a);
                quote!(if #a > 0.0 { 1.0 } else if #a < 0.0 { -1.0 } else { 0.0 })
            }
            Op::Add(c, terms) if terms.len() > CHUNK => {
                let part = |k: usize| format_ident!("{}{}_{}", prefix, i, k);
                chunked_sum(*c, terms, &part, (&tok, &kept), &mut stmts, &mut stats)
            }
            Op::Add(c, terms) => sum(*c, terms, &tok, &kept, &mut stats),
            Op::Mul(c, factors) if fuse[i] => {
                kept.insert(i, kept_product(*c, factors, &tok));
                continue;
            }
            Op::Mul(c, factors) => product(*c, factors, &tok, &mut stats, &cf),
        };
        if is_plain_name(&value) {
            // A copy (`let v0_7 = v0_6;`): the node is the same value, not a new `let`.
            tok[i] = Some(value);
            continue;
        }
        stmts.push(quote!(let #name = #value;));
        tok[i] = Some(quote!(#name));
    }
    let values = outputs
        .iter()
        .map(|&o| (o, tok[o].clone().expect("lowered")))
        .collect();
    Lowered {
        stmts,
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

/// A long sum in chunks, each a `let` of its own: a flat chain of thousands of `+` overflows
/// rustc's stack.
fn chunked_sum(
    c: f64,
    terms: &[(NodeId, f64)],
    part: &dyn Fn(usize) -> proc_macro2::Ident,
    (tok, kept): (&[Option<TokenStream>], &HashMap<NodeId, Product>),
    stmts: &mut Vec<TokenStream>,
    stats: &mut Stats,
) -> TokenStream {
    let mut parts = Vec::new();
    for (k, chunk) in terms.chunks(CHUNK).enumerate() {
        let part = part(k);
        let body = sum(0.0, chunk, tok, kept, stats);
        stmts.push(quote!(let #part = #body;));
        parts.push(quote!(#part));
    }
    stats.add += parts.len() - 1;
    let tail = if c != 0.0 {
        stats.add += 1;
        literal(c)
    } else {
        quote!(0.0)
    };
    quote!(#(#parts)+* + #tail)
}

/// A product kept for the one sum that fuses it: each factor repeated for its exponent.
fn kept_product(c: f64, factors: &[(NodeId, Power)], tok: &[Option<TokenStream>]) -> Product {
    let mut fs = Vec::new();
    for (f, p) in factors {
        let Power::Int(k) = p else {
            unreachable!("fusable")
        };
        for _ in 0..*k {
            fs.push(tok[*f].clone().expect("children come first"));
        }
    }
    Product { c, factors: fs }
}

/// Whether `value` is one identifier.
fn is_plain_name(value: &TokenStream) -> bool {
    let mut it = value.clone().into_iter();
    matches!(
        (it.next(), it.next()),
        (Some(proc_macro2::TokenTree::Ident(_)), None)
    )
}

/// constant + Σ k·t: plain terms as `+`/`-`, scaled ones through `Self::__fma(k, t, acc)`, and the
/// products kept for this sum through `Self::__fma(rest, last, acc)`: one fused multiply-add each
/// where the target has FMA (rustc does not contract `a * b + c` itself).
fn sum(
    c: f64,
    terms: &[(NodeId, f64)],
    tok: &[Option<TokenStream>],
    kept: &HashMap<NodeId, Product>,
    stats: &mut Stats,
) -> TokenStream {
    let (fused, rest): (Vec<(NodeId, f64)>, Vec<_>) = terms
        .iter()
        .copied()
        .partition(|(t, _)| kept.contains_key(t));
    let (plain, scaled): (Vec<(NodeId, f64)>, Vec<_>) =
        rest.into_iter().partition(|(_, k)| k.abs() == 1.0);
    let mut acc: Option<TokenStream> = None;
    for (t, k) in plain {
        let v = tok[t].clone().expect("children come first");
        acc = Some(match (acc, k < 0.0) {
            (None, false) => v,
            (None, true) => quote!(-#v),
            (Some(a), false) => {
                stats.add += 1;
                quote!(#a + #v)
            }
            (Some(a), true) => {
                stats.add += 1;
                quote!(#a - #v)
            }
        });
    }
    if c != 0.0 {
        let l = literal(c);
        acc = Some(match acc {
            None => l,
            Some(a) => {
                stats.add += 1;
                quote!(#a + #l)
            }
        });
    }
    for (t, k) in scaled {
        let v = tok[t].clone().expect("children come first");
        let l = literal(k);
        stats.mul += 1;
        acc = Some(match acc {
            None => quote!(#l * #v),
            Some(a) => {
                stats.add += 1;
                stats.fused += 1;
                quote!(Self::__fma(#l, #v, #a))
            }
        });
    }
    for (t, k) in fused {
        let p = &kept[&t];
        // ±c·f₁⋯f_{m−1} (k is ±1, so the sign is exact), then · f_m.
        let c = p.c * k;
        let (last, init) = p.factors.split_last().expect("a product has factors");
        let mut head: Vec<TokenStream> = Vec::new();
        if c.abs() != 1.0 || init.is_empty() {
            head.push(magnitude(c));
        }
        head.extend(init.iter().cloned());
        stats.mul += head.len();
        let head = join_product(&head);
        let head = if c < 0.0 { quote!(-(#head)) } else { head };
        acc = Some(match acc {
            None => quote!(#head * #last),
            Some(a) => {
                stats.add += 1;
                stats.fused += 1;
                quote!(Self::__fma(#head, #last, #a))
            }
        });
    }
    acc.unwrap_or_else(|| quote!(0.0))
}

/// a * b * c
fn join_product(items: &[TokenStream]) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, t) in items.iter().enumerate() {
        if k > 0 {
            out.extend(quote!(*));
        }
        out.extend(t.clone());
    }
    out
}

fn product(
    c: f64,
    factors: &[(NodeId, Power)],
    tok: &[Option<TokenStream>],
    stats: &mut Stats,
    cf: &TokenStream,
) -> TokenStream {
    let mut num: Vec<TokenStream> = Vec::new();
    let mut den: Vec<TokenStream> = Vec::new();
    for (f, p) in factors {
        let v = tok[*f].clone().expect("children come first");
        match p {
            Power::Int(n) => {
                let target = if *n > 0 { &mut num } else { &mut den };
                for _ in 0..n.unsigned_abs() {
                    target.push(v.clone());
                }
            }
            Power::Sqrt => {
                stats.trig += 1;
                num.push(quote!(#cf::sqrt(#v)));
            }
            Power::Real(e) => {
                stats.trig += 1;
                let l = literal(*e);
                num.push(quote!(#cf::powf(#v, #l)));
            }
        }
    }
    let mag = c.abs();
    if mag != 1.0 || num.is_empty() {
        num.insert(0, magnitude(mag));
    }
    stats.mul += num.len().saturating_sub(1) + den.len();
    let top = join_product(&num);
    let body = if den.is_empty() {
        top
    } else {
        let d = join_product(&den);
        quote!(#top / (#d))
    };
    if c < 0.0 {
        quote!(-(#body))
    } else {
        body
    }
}
