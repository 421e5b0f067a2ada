//! A node's value as one expression, and the cycle it is ready: a sum as a chain of fused
//! multiply-adds with its terms in the order their values are ready (the latest last, the first a
//! plain term or the constant so that every product fuses), a product with its latest factor
//! last, a library call; the literals of a product or sum folded into its coefficient or
//! constant; the latencies that order them.

use super::{literal, magnitude, CHUNK};
use crate::emit::Stats;
use crate::ir::{NodeId, Op, Power};
use proc_macro2::TokenStream;
use quote::quote;
use std::collections::HashMap;

/// Latencies in cycles (a Zen 5 core's as `benches/scripts/clock.sh` measures them, those of
/// `benches/scripts/roofline.py`, with a sine and cosine rounded up to the 4-lane helper's and a
/// division and library call added), to estimate when each value is ready and order a sum's terms
/// and a product's factors by it. The addition's 2 (Zen 3's 3 until stop 39: A/B Puma and Panda
/// τ 0.989 and 0.988, the generic 6R's B 0.988, its C q̇ 1.009, the RX-90's τ 1.003).
pub(super) mod latency {
    pub(in crate::lower) const FMA: u32 = 4;
    pub(super) const MUL: u32 = 3;
    pub(super) const ADD: u32 = 2;
    pub(super) const NEG: u32 = 1;
    pub(super) const DIV: u32 = 13;
    /// A sine and cosine from `__sin_cos` or `__sin_cos4`.
    pub(in crate::lower) const SIN_COS: u32 = 40;
    /// A library call: tan, atan, atan2, sqrt, powf.
    pub(super) const CALL: u32 = 20;
}

/// A product kept for the sum that uses it: its constant and its factors' tokens (a factor
/// repeated for its exponent), the latest-ready factor last (it is the one the fused multiply-add
/// reads; the others' product is formed off the path), and the cycle each factor is ready.
pub(super) struct Product {
    c: f64,
    factors: Vec<(TokenStream, u32)>,
}

/// A library call (tan, atan, atan2) or the sign, and the cycle its value is ready.
pub(super) fn call(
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
pub(crate) fn fold_literals(literals: &[Option<f64>], op: &Op) -> Option<Op> {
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
            let op = match rest.is_empty() {
                true => Op::Const(coefficient),
                false => Op::Mul(coefficient, rest),
            };
            coefficient.is_finite().then_some(op)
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
            let op = match rest.is_empty() {
                true => Op::Const(constant),
                false => Op::Add(constant, rest),
            };
            constant.is_finite().then_some(op)
        }
        _ => None,
    }
}

/// A long sum in chunks, each a `let` of its own: a flat chain of thousands of `+` overflows
/// rustc's stack.
pub(super) fn chunked_sum(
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
pub(super) fn kept_product(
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

/// One term of a sum as its chain adds it (`sum` pairs it with the cycle its inputs are ready).
enum Term {
    /// ±t: an addition (negative: a subtraction).
    Plain(TokenStream, bool),
    /// The sum's constant.
    Constant(TokenStream),
    /// k·t or head·last: a fused multiply-add of the two.
    Product(TokenStream, TokenStream),
    /// k·(inner sum): the terms that shared coefficient k, summed first.
    Scaled(TokenStream, TokenStream),
}

/// A term of a sum before it joins a chain: its coefficient and its value, a node's or a kept
/// product's factors (the latest-ready last).
struct Entry {
    k: f64,
    value: Value,
}

enum Value {
    Node(TokenStream, u32),
    Factors(Vec<(TokenStream, u32)>),
}

/// constant + Σ k·t: plain terms as `+`/`-`, scaled ones through `Self::__fma(k, t, acc)`, and the
/// products kept for this sum through `Self::__fma(rest, last, acc)`: one fused multiply-add each
/// where the target has FMA (rustc does not contract `a * b + c` itself). Terms that share a
/// coefficient's magnitude (a link's mass or length times several values: 0.45·a + 0.45·b) are
/// summed first and scaled once, k·(a + b): one multiplication for the group instead of one per
/// term (the additions are as many; the multiplications are what bind: the RX-90's τ 325 → 314,
/// 4 % faster), where that does not make the sum later than its terms one by one would (grouped
/// always, 0.45·a − 0.45·b alone became 0.45·(a − b) in the Allegro hand's g, whose fingers'
/// sums then differed in shape and LLVM packed fewer of them in vectors: 1.36 × the time). The
/// terms join the chain in the order they are ready (estimated by `latency`), the latest last:
/// the chain then waits for a late term once, not once per term after it. Returns the sum and
/// the cycle it is ready.
pub(super) fn sum(
    c: f64,
    terms: &[(NodeId, f64)],
    (tok, ready): (&[Option<TokenStream>], &[u32]),
    kept: &HashMap<NodeId, Product>,
    stats: &mut Stats,
) -> (TokenStream, u32) {
    let entries = || {
        terms.iter().map(|&(t, k)| match kept.get(&t) {
            // k is ±1 for a kept product, so the sign of p.c·k is exact.
            Some(p) => Entry {
                k: p.c * k,
                value: Value::Factors(p.factors.clone()),
            },
            None => Entry {
                k,
                value: Value::Node(tok[t].clone().expect("children come first"), ready[t]),
            },
        })
    };
    let constant = || (c != 0.0).then(|| (0, Term::Constant(literal(c))));
    let mut plain_stats = Stats::default();
    let plain: Vec<(u32, Term)> = constant()
        .into_iter()
        .chain(entries().map(|e| term(e, &mut plain_stats)))
        .collect();
    let plain = join(plain, &mut plain_stats);
    let groups = by_coefficient(entries().collect());
    if groups.len() == terms.len() {
        // No two terms share a coefficient: nothing to compare.
        add_stats(stats, &plain_stats);
        return plain;
    }
    let mut grouped_stats = Stats::default();
    let mut chain: Vec<(u32, Term)> = constant().into_iter().collect();
    for (k, group) in groups {
        if let [_] = &group[..] {
            let e = group.into_iter().next().expect("one");
            chain.push(term(e, &mut grouped_stats));
            continue;
        }
        let inner: Vec<(u32, Term)> = group
            .into_iter()
            .map(|e| term(Entry { k: e.k / k, ..e }, &mut grouped_stats))
            .collect();
        let (inner, r) = join(inner, &mut grouped_stats);
        grouped_stats.mul += 1;
        chain.push((r, Term::Scaled(literal(k), inner)));
    }
    let grouped = join(chain, &mut grouped_stats);
    // Grouped where that does not delay the sum.
    let (out, s) = if grouped_stats.mul < plain_stats.mul && grouped.1 <= plain.1 {
        (grouped, grouped_stats)
    } else {
        (plain, plain_stats)
    };
    add_stats(stats, &s);
    out
}

/// A sum's counts into its function's.
fn add_stats(stats: &mut Stats, s: &Stats) {
    stats.mul += s.mul;
    stats.add += s.add;
    stats.fused += s.fused;
}

/// The entries grouped by the magnitude of their coefficient where it is not 1 (nor 0, nor
/// beyond f64: a group's terms are divided by it) and two or more share it, each group with the coefficient to factor out (negative where most of its terms
/// are: the inner sum then starts with an addition, not a negation); in the order of each
/// group's first entry.
fn by_coefficient(entries: Vec<Entry>) -> Vec<(f64, Vec<Entry>)> {
    let mut groups: Vec<(f64, Vec<Entry>)> = Vec::new();
    for e in entries {
        let m = e.k.abs();
        let shared = m != 1.0 && m != 0.0 && m.is_finite();
        match groups.iter_mut().find(|(g, _)| shared && *g == m) {
            Some((_, group)) => group.push(e),
            None => groups.push((m, vec![e])),
        }
    }
    for (m, group) in &mut groups {
        let negative = group.iter().filter(|e| e.k < 0.0).count();
        if 2 * negative > group.len() {
            *m = -*m;
        }
    }
    groups
}

/// An entry as its chain adds it: a plain term for coefficient ±1 and one value, a product
/// otherwise (the coefficient's and the kept product's multiplications counted here).
fn term(e: Entry, stats: &mut Stats) -> (u32, Term) {
    match e.value {
        Value::Node(v, r) if e.k.abs() == 1.0 => (r, Term::Plain(v, e.k < 0.0)),
        Value::Node(v, r) => {
            stats.mul += 1;
            (r, Term::Product(literal(e.k), v))
        }
        Value::Factors(fs) => {
            let ((last, last_ready), init) = fs.split_last().expect("a product has factors");
            if init.is_empty() && e.k.abs() == 1.0 {
                return (*last_ready, Term::Plain(last.clone(), e.k < 0.0));
            }
            let mut head: Vec<(TokenStream, u32)> = Vec::new();
            if e.k.abs() != 1.0 || init.is_empty() {
                head.push((magnitude(e.k), 0));
            }
            head.extend(init.iter().cloned());
            stats.mul += head.len();
            let head_ready = chained(head.iter().map(|(_, r)| *r), latency::MUL);
            let head: Vec<TokenStream> = head.into_iter().map(|(h, _)| h).collect();
            let head = join_product(&head);
            let head = if e.k < 0.0 { quote!(-(#head)) } else { head };
            (
                head_ready.max(*last_ready),
                Term::Product(head, last.clone()),
            )
        }
    }
}

/// How many cycles later a chain may end for starting with its plain term: where the only plain
/// terms are late (a joint's torque carried from the next link, under the link's own products),
/// starting with one put the whole chain behind it, a fused multiply-add per term (the Panda's
/// C q̇ on the base parameters' bodies: 41, 56 and 44 cycles in three sums of its path); there the
/// chain starts with a product instead, one multiplication more, and the late term is added last.
/// Below this, one instruction more costs more than the wait (see `join`). Stop 42, with the
/// returned vector's barrier (`returned::computed`) and C q̇ on the base parameters' bodies,
/// against the plain term always first (A/B): τ of the Puma 0.850, LWR 0.918, UR5 0.973, generic
/// 6R 0.986, RX-90 0.969, Panda 0.996; C q̇ of the LWR 0.812, UR5 0.853, RX-90 0.893, Puma 0.930,
/// Panda 0.969; alone (no barrier), the Panda's τ ran 1.048: LLVM packed its sums in vectors.
const LATE_START: u32 = 16;

/// The terms as one chain, in the order they are ready: the sum and the cycle it is ready.
fn join(mut chain: Vec<(u32, Term)>, stats: &mut Stats) -> (TokenStream, u32) {
    chain.sort_by_key(|(r, _)| *r);
    // A chain that starts with a product pays for it with a multiplication of its own; one that
    // starts with a plain term or the constant fuses every product. The earliest such term goes
    // first (a positive one where there is one: no negation) even when it is late: one
    // instruction more costs more than the wait (measured: a chain started early where that saves
    // 6 cycles or more ran the Puma's τ 8 % and the Panda's C q̇ 4 % slower), unless the wait is
    // `LATE_START` cycles or more.
    let first = |t: &Term| matches!(t, Term::Constant(_) | Term::Plain(_, false));
    let positive = chain.iter().position(|(_, t)| first(t));
    let any = || {
        chain
            .iter()
            .position(|(_, t)| matches!(t, Term::Constant(_) | Term::Plain(..)))
    };
    if let Some(k) = positive.or_else(any) {
        let sorted = finish(chain.iter().map(|(r, t)| (*r, t)));
        let moved = finish(
            std::iter::once(&chain[k])
                .chain(
                    chain
                        .iter()
                        .enumerate()
                        .filter(|(j, _)| *j != k)
                        .map(|(_, e)| e),
                )
                .map(|(r, t)| (*r, t)),
        );
        if moved < sorted + LATE_START {
            let first = chain.remove(k);
            chain.insert(0, first);
        }
    }
    let mut acc: Option<(TokenStream, u32)> = None;
    for (r, term) in chain {
        acc = Some(match (acc, term) {
            (None, Term::Plain(v, false) | Term::Constant(v)) => (v, r),
            (None, Term::Plain(v, true)) => (quote!(-#v), r + latency::NEG),
            (None, Term::Product(h, l)) => (quote!(#h * #l), r + latency::MUL),
            (None, Term::Scaled(h, l)) => (quote!(#h * (#l)), r + latency::MUL),
            (Some((a, t)), term) => {
                stats.add += 1;
                let at = t.max(r);
                match term {
                    Term::Plain(v, false) | Term::Constant(v) => {
                        (quote!(#a + #v), at + latency::ADD)
                    }
                    Term::Plain(v, true) => (quote!(#a - #v), at + latency::ADD),
                    Term::Product(h, l) | Term::Scaled(h, l) => {
                        stats.fused += 1;
                        (quote!(Self::__fma(#h, #l, #a)), at + latency::FMA)
                    }
                }
            }
        });
    }
    acc.unwrap_or_else(|| (quote!(0.0), 0))
}

/// The cycle a chain of the terms in this order is ready (`join`'s rules).
fn finish<'a>(order: impl IntoIterator<Item = (u32, &'a Term)>) -> u32 {
    let mut acc: Option<u32> = None;
    for (r, term) in order {
        acc = Some(match (acc, term) {
            (None, Term::Plain(_, false) | Term::Constant(_)) => r,
            (None, Term::Plain(_, true)) => r + latency::NEG,
            (None, Term::Product(..) | Term::Scaled(..)) => r + latency::MUL,
            (Some(t), Term::Plain(..) | Term::Constant(_)) => t.max(r) + latency::ADD,
            (Some(t), Term::Product(..) | Term::Scaled(..)) => t.max(r) + latency::FMA,
        });
    }
    acc.unwrap_or(0)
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

pub(super) fn product(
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

#[cfg(test)]
mod tests;
