//! Lowering: the nodes a function needs, in order, as `let` statements; sine and cosine of one
//! argument come from one `sin_cos`; constants and inputs are inlined; a sum's terms and a
//! product's factors in the order their values are ready (estimated latencies), so that a late
//! value waits at the end of a chain, not at its start.

use crate::emit::{Input, Stats};
use crate::ir::{Graph, NodeId, Op, Power};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// The longest sum emitted as one expression.
const CHUNK: usize = 24;

/// Latencies in cycles (a Zen 3 core's, those of `benches/scripts/roofline.py`, with a sine and
/// cosine rounded up to the 4-lane helper's and a division and library call added), to estimate
/// when each value is ready and order a sum's terms and a product's factors by it.
mod latency {
    pub(super) const FMA: u32 = 4;
    pub(super) const MUL: u32 = 3;
    pub(super) const ADD: u32 = 3;
    pub(super) const NEG: u32 = 1;
    pub(super) const DIV: u32 = 13;
    /// A sine and cosine from `__sin_cos` or `__sin_cos4`.
    pub(super) const SIN_COS: u32 = 40;
    /// A library call: tan, atan, atan2, sqrt, powf.
    pub(super) const CALL: u32 = 20;
}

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
/// repeated for its exponent), the latest-ready factor last (it is the one the fused multiply-add
/// reads; the others' product is formed off the path), and the cycle each factor is ready.
struct Product {
    c: f64,
    factors: Vec<(TokenStream, u32)>,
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
    // The cycle each node's value is ready (inputs and constants at 0, the inputs' sines and
    // cosines at SIN_COS), and the value of each node that is a literal or folds to one.
    let mut ready: Vec<u32> = tok
        .iter()
        .map(|t| latency::SIN_COS * u32::from(t.is_some()))
        .collect();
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

/// A library call (tan, atan, atan2) or the sign, and the cycle its value is ready.
fn call(
    op: &Op,
    (tok, ready): (&[Option<TokenStream>], &[u32]),
    stats: &mut Stats,
    cf: &TokenStream,
) -> (TokenStream, u32) {
    let get = |j: NodeId| tok[j].clone().expect("children come first");
    match op {
        Op::Tan(a) | Op::Atan(a) => {
            stats.trig += 1;
            let f = if matches!(op, Op::Tan(_)) {
                quote!(tan)
            } else {
                quote!(atan)
            };
            let v = get(*a);
            (quote!(#cf::#f(#v)), ready[*a] + latency::CALL)
        }
        Op::Atan2(y, x) => {
            stats.trig += 1;
            let r = ready[*y].max(ready[*x]) + latency::CALL;
            let (y, x) = (get(*y), get(*x));
            (quote!(<f64 as ::nalgebra::RealField>::atan2(#y, #x)), r)
        }
        Op::Sign(a) => {
            let v = get(*a);
            (
                quote!(if #v > 0.0 { 1.0 } else if #v < 0.0 { -1.0 } else { 0.0 }),
                ready[*a] + latency::ADD,
            )
        }
        _ => unreachable!("a call or the sign"),
    }
}

/// A product with literal factors (cos α² of a generic twist α) or a sum with literal terms, the
/// literals multiplied into its coefficient or added to its constant: computed once here, not on
/// every call (`literals`: the nodes lowered so far that are literals or folded to one, so that a
/// pair of literals the sharing pass made folds on into the nodes that use it). After the sharing
/// pass, so that a sub-product with a literal that several nodes use is still shared. `None` for
/// any other operation, or where the number would not be finite.
fn fold_literals(literals: &[Option<f64>], op: &Op) -> Option<Op> {
    let value = |id: NodeId| literals[id];
    match op {
        Op::Mul(c, factors) if factors.iter().any(|(f, _)| value(*f).is_some()) => {
            let mut coefficient = *c;
            let mut rest = Vec::new();
            for &(f, p) in factors {
                match value(f) {
                    Some(v) => {
                        coefficient *= match p {
                            Power::Int(n) => v.powi(n),
                            Power::Sqrt => v.sqrt(),
                            Power::Real(r) => v.powf(r),
                        }
                    }
                    None => rest.push((f, p)),
                }
            }
            coefficient.is_finite().then(|| match rest.is_empty() {
                true => Op::Const(coefficient),
                false => Op::Mul(coefficient, rest),
            })
        }
        Op::Add(c, terms) if terms.iter().any(|(t, _)| value(*t).is_some()) => {
            let mut constant = *c;
            let mut rest = Vec::new();
            for &(t, k) in terms {
                match value(t) {
                    Some(v) => constant += k * v,
                    None => rest.push((t, k)),
                }
            }
            constant.is_finite().then(|| match rest.is_empty() {
                true => Op::Const(constant),
                false => Op::Add(constant, rest),
            })
        }
        _ => None,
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
    (tok, ready, kept): (&[Option<TokenStream>], &[u32], &HashMap<NodeId, Product>),
    stmts: &mut Vec<TokenStream>,
    stats: &mut Stats,
) -> (TokenStream, u32) {
    let mut parts = Vec::new();
    let mut at = Vec::new();
    for (k, chunk) in terms.chunks(CHUNK).enumerate() {
        let part = part(k);
        let (body, r) = sum(0.0, chunk, (tok, ready), kept, stats);
        stmts.push(quote!(let #part = #body;));
        parts.push(quote!(#part));
        at.push(r);
    }
    stats.add += parts.len() - 1;
    let tail = if c != 0.0 {
        stats.add += 1;
        literal(c)
    } else {
        quote!(0.0)
    };
    (
        quote!(#(#parts)+* + #tail),
        chained(at, latency::ADD) + latency::ADD,
    )
}

/// A product kept for the one sum that fuses it: each factor repeated for its exponent, in the
/// order they are ready.
fn kept_product(
    c: f64,
    factors: &[(NodeId, Power)],
    tok: &[Option<TokenStream>],
    ready: &[u32],
) -> Product {
    let mut fs = Vec::new();
    for (f, p) in factors {
        let Power::Int(k) = p else {
            unreachable!("fusable")
        };
        for _ in 0..*k {
            fs.push((tok[*f].clone().expect("children come first"), ready[*f]));
        }
    }
    fs.sort_by_key(|(_, r)| *r);
    Product { c, factors: fs }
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

/// One term of a sum as its chain adds it (`sum` pairs it with the cycle its inputs are ready).
enum Term {
    /// ±t: an addition (negative: a subtraction).
    Plain(TokenStream, bool),
    /// The sum's constant.
    Constant(TokenStream),
    /// k·t or head·last: a fused multiply-add of the two.
    Product(TokenStream, TokenStream),
}

/// constant + Σ k·t: plain terms as `+`/`-`, scaled ones through `Self::__fma(k, t, acc)`, and the
/// products kept for this sum through `Self::__fma(rest, last, acc)`: one fused multiply-add each
/// where the target has FMA (rustc does not contract `a * b + c` itself). The terms join the chain
/// in the order they are ready (estimated by `latency`), the latest last: the chain then waits for
/// a late term once, not once per term after it. Returns the sum and the cycle it is ready.
fn sum(
    c: f64,
    terms: &[(NodeId, f64)],
    (tok, ready): (&[Option<TokenStream>], &[u32]),
    kept: &HashMap<NodeId, Product>,
    stats: &mut Stats,
) -> (TokenStream, u32) {
    let mut chain: Vec<(u32, Term)> = Vec::new();
    if c != 0.0 {
        chain.push((0, Term::Constant(literal(c))));
    }
    for &(t, k) in terms {
        let value = || tok[t].clone().expect("children come first");
        if let Some(p) = kept.get(&t) {
            // ±c·f₁⋯f_{m−1} (k is ±1, so the sign is exact), then · f_m.
            let c = p.c * k;
            let ((last, last_ready), init) = p.factors.split_last().expect("a product has factors");
            let mut head: Vec<(TokenStream, u32)> = Vec::new();
            if c.abs() != 1.0 || init.is_empty() {
                head.push((magnitude(c), 0));
            }
            head.extend(init.iter().cloned());
            stats.mul += head.len();
            let head_ready = chained(head.iter().map(|(_, r)| *r), latency::MUL);
            let head: Vec<TokenStream> = head.into_iter().map(|(h, _)| h).collect();
            let head = join_product(&head);
            let head = if c < 0.0 { quote!(-(#head)) } else { head };
            chain.push((
                head_ready.max(*last_ready),
                Term::Product(head, last.clone()),
            ));
        } else if k.abs() == 1.0 {
            chain.push((ready[t], Term::Plain(value(), k < 0.0)));
        } else {
            stats.mul += 1;
            chain.push((ready[t], Term::Product(literal(k), value())));
        }
    }
    chain.sort_by_key(|(r, _)| *r);
    // A chain that starts with a product pays for it with a multiplication of its own; one that
    // starts with a plain term or the constant fuses every product. The earliest such term goes
    // first (a positive one where there is one: no negation) even when it is late: one instruction more costs more than the wait (measured: a
    // chain started early where that saves 6 cycles or more ran the Puma's τ 8 % and the Panda's
    // C q̇ 4 % slower).
    let first = |t: &Term| matches!(t, Term::Constant(_) | Term::Plain(_, false));
    let positive = chain.iter().position(|(_, t)| first(t));
    let any = || {
        chain
            .iter()
            .position(|(_, t)| !matches!(t, Term::Product(..)))
    };
    if let Some(k) = positive.or_else(any) {
        let first = chain.remove(k);
        chain.insert(0, first);
    }
    let mut acc: Option<(TokenStream, u32)> = None;
    for (r, term) in chain {
        acc = Some(match (acc, term) {
            (None, Term::Plain(v, false) | Term::Constant(v)) => (v, r),
            (None, Term::Plain(v, true)) => (quote!(-#v), r + latency::NEG),
            (None, Term::Product(h, l)) => (quote!(#h * #l), r + latency::MUL),
            (Some((a, t)), term) => {
                stats.add += 1;
                let at = t.max(r);
                match term {
                    Term::Plain(v, false) | Term::Constant(v) => {
                        (quote!(#a + #v), at + latency::ADD)
                    }
                    Term::Plain(v, true) => (quote!(#a - #v), at + latency::ADD),
                    Term::Product(h, l) => {
                        stats.fused += 1;
                        (quote!(Self::__fma(#h, #l, #a)), at + latency::FMA)
                    }
                }
            }
        });
    }
    acc.unwrap_or_else(|| (quote!(0.0), 0))
}

/// The cycle a left-to-right chain of operations of latency `step` over values ready at `inputs`
/// is done (0 for no input; one input is its own value).
fn chained(inputs: impl IntoIterator<Item = u32>, step: u32) -> u32 {
    let mut it = inputs.into_iter();
    let Some(first) = it.next() else { return 0 };
    it.fold(first, |t, r| t.max(r) + step)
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
    (tok, ready): (&[Option<TokenStream>], &[u32]),
    stats: &mut Stats,
    cf: &TokenStream,
) -> (TokenStream, u32) {
    let mut num: Vec<(TokenStream, u32)> = Vec::new();
    let mut den: Vec<(TokenStream, u32)> = Vec::new();
    for (f, p) in factors {
        let v = tok[*f].clone().expect("children come first");
        let r = ready[*f];
        match p {
            Power::Int(n) => {
                let target = if *n > 0 { &mut num } else { &mut den };
                for _ in 0..n.unsigned_abs() {
                    target.push((v.clone(), r));
                }
            }
            Power::Sqrt => {
                stats.trig += 1;
                num.push((quote!(#cf::sqrt(#v)), r + latency::CALL));
            }
            Power::Real(e) => {
                stats.trig += 1;
                let l = literal(*e);
                num.push((quote!(#cf::powf(#v, #l)), r + latency::CALL));
            }
        }
    }
    // Left to right, the latest-ready factor last.
    num.sort_by_key(|(_, r)| *r);
    den.sort_by_key(|(_, r)| *r);
    let mag = c.abs();
    if mag != 1.0 || num.is_empty() {
        num.insert(0, (magnitude(mag), 0));
    }
    stats.mul += num.len().saturating_sub(1) + den.len();
    let top_ready = chained(num.iter().map(|(_, r)| *r), latency::MUL);
    let top = join_product(&num.into_iter().map(|(t, _)| t).collect::<Vec<_>>());
    let (body, r) = if den.is_empty() {
        (top, top_ready)
    } else {
        let d_ready = chained(den.iter().map(|(_, r)| *r), latency::MUL);
        let d = join_product(&den.into_iter().map(|(t, _)| t).collect::<Vec<_>>());
        (quote!(#top / (#d)), top_ready.max(d_ready) + latency::DIV)
    };
    if c < 0.0 {
        (quote!(-(#body)), r + latency::NEG)
    } else {
        (body, r)
    }
}
