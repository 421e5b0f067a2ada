//! Lowering: the nodes a function needs, in order, as `let` statements; sine and cosine of one
//! argument come from one `sin_cos`; constants and inputs are inlined.

use crate::emit::{Input, Stats};
use crate::ir::{Graph, NodeId, Op, Power};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// The longest sum emitted as one expression.
const CHUNK: usize = 24;
/// The latency of a trigonometric call or square root, in arithmetic operations (for ordering).
const TRIG: f64 = 20.0;

pub(crate) struct Lowered {
    pub stmts: Vec<TokenStream>,
    /// The value of each requested output node.
    pub values: HashMap<NodeId, TokenStream>,
    pub stats: Stats,
}

fn literal(x: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(x.abs());
    if x < 0.0 {
        quote!((-#lit))
    } else {
        quote!(#lit)
    }
}

pub(crate) fn input_tokens(i: &Input) -> TokenStream {
    match i {
        Input::Q(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!(q[#k])
        }
        Input::Qd(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!(qd[#k])
        }
        Input::Qdd(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!(qdd[#k])
        }
        Input::Field(name) => {
            let f = format_ident!("{}", name);
            quote!(self.#f)
        }
        Input::Arg(name) => {
            let a = format_ident!("{}", name);
            quote!(#a)
        }
        Input::BaseParameter(k) => {
            let k = Literal::usize_unsuffixed(*k);
            quote!(pi[#k])
        }
        Input::Pi => quote!(::core::f64::consts::PI),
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

pub(crate) fn lower(graph: &Graph, outputs: &[NodeId], prefix: &str) -> Lowered {
    let need = needed(graph, outputs);
    // Sine and cosine nodes of the same argument.
    let mut trig: HashMap<NodeId, (Option<NodeId>, Option<NodeId>)> = HashMap::new();
    for (i, op) in graph.nodes.iter().enumerate() {
        match op {
            Op::Sin(a) if need[i] => trig.entry(*a).or_default().0 = Some(i),
            Op::Cos(a) if need[i] => trig.entry(*a).or_default().1 = Some(i),
            _ => {}
        }
    }
    let mut tok: Vec<Option<TokenStream>> = vec![None; graph.nodes.len()];
    // When each node's value is ready, along its critical path.
    let mut ready: Vec<f64> = vec![0.0; graph.nodes.len()];
    let mut stmts = Vec::new();
    let mut stats = Stats::default();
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
                let (s, c) = trig[a];
                let arg = get(&tok, *a);
                let (sn, cn) = (
                    format_ident!("{}s{}", prefix, a),
                    format_ident!("{}c{}", prefix, a),
                );
                stmts.push(quote!(let (#sn, #cn) = #cf::sin_cos(#arg);));
                stats.trig += 1;
                for n in [s, c].into_iter().flatten() {
                    ready[n] = ready[*a] + TRIG;
                }
                if let Some(s) = s {
                    tok[s] = Some(quote!(#sn));
                }
                if let Some(c) = c {
                    tok[c] = Some(quote!(#cn));
                }
                continue;
            }
            Op::Tan(a) => {
                stats.trig += 1;
                ready[i] = ready[*a] + TRIG;
                let a = get(&tok, *a);
                quote!(#cf::tan(#a))
            }
            Op::Atan(a) => {
                stats.trig += 1;
                ready[i] = ready[*a] + TRIG;
                let a = get(&tok, *a);
                quote!(#cf::atan(#a))
            }
            Op::Atan2(y, x) => {
                stats.trig += 1;
                ready[i] = ready[*y].max(ready[*x]) + TRIG;
                let (y, x) = (get(&tok, *y), get(&tok, *x));
                quote!(<f64 as ::nalgebra::RealField>::atan2(#y, #x))
            }
            Op::Sign(a) => {
                ready[i] = ready[*a] + 1.0;
                let a = get(&tok, *a);
                quote!(if #a > 0.0 { 1.0 } else if #a < 0.0 { -1.0 } else { 0.0 })
            }
            Op::Add(c, terms) if terms.len() > CHUNK => {
                // Long sums in chunks: a flat chain of thousands of `+` overflows rustc's stack.
                let mut parts = Vec::new();
                for (k, chunk) in terms.chunks(CHUNK).enumerate() {
                    let part = format_ident!("{}{}_{}", prefix, i, k);
                    let (body, r) = sum(0.0, chunk, &tok, &ready, &mut stats);
                    stmts.push(quote!(let #part = #body;));
                    parts.push(Item {
                        ready: r,
                        term: Term::Plain(quote!(#part), false, false),
                    });
                }
                if *c != 0.0 {
                    parts.push(Item {
                        ready: 0.0,
                        term: Term::Plain(literal(*c), false, false),
                    });
                }
                let (v, r) = combine(parts, &mut stats);
                ready[i] = r;
                v
            }
            Op::Add(c, terms) => {
                let (v, r) = sum(*c, terms, &tok, &ready, &mut stats);
                ready[i] = r;
                v
            }
            Op::Mul(c, factors) => {
                let (v, r) = product(*c, factors, &tok, &ready, &mut stats, &cf);
                ready[i] = r;
                v
            }
        };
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

/// A partial sum in the making: a value (maybe to be negated) or a scaled term k·v not yet
/// multiplied, with the time its value is ready (in operations along the critical path).
enum Term {
    /// The value, whether it is to be negated, and whether it is a sum (so needs parentheses
    /// as a subtrahend).
    Plain(TokenStream, bool, bool),
    Scaled(f64, TokenStream),
}

fn operand(v: TokenStream, compound: bool) -> TokenStream {
    if compound {
        quote!((#v))
    } else {
        v
    }
}

struct Item {
    ready: f64,
    term: Term,
}

/// Combines the two items ready first, as a Huffman tree on readiness: the sum's critical path
/// is as short as the inputs allow, for the same count of operations.
fn join(x: Item, y: Item, stats: &mut Stats) -> Item {
    stats.add += 1;
    let ready = x.ready.max(y.ready) + 1.0;
    let term = match (x.term, y.term) {
        // A subtrahend that is itself a sum is parenthesised (a − (b + c)).
        (Term::Plain(a, na, ca), Term::Plain(b, nb, cb)) => match (na, nb) {
            (false, false) => Term::Plain(quote!(#a + #b), false, true),
            (false, true) => {
                let b = operand(b, cb);
                Term::Plain(quote!(#a - #b), false, true)
            }
            (true, false) => {
                let a = operand(a, ca);
                Term::Plain(quote!(#b - #a), false, true)
            }
            (true, true) => Term::Plain(quote!(#a + #b), true, true),
        },
        (Term::Scaled(k, v), Term::Plain(a, neg, _))
        | (Term::Plain(a, neg, _), Term::Scaled(k, v)) => {
            stats.mul += 1;
            // k·v − a = −(−k·v + a).
            let l = literal(if neg { -k } else { k });
            Term::Plain(quote!(Self::fma(#l, #v, #a)), neg, false)
        }
        (Term::Scaled(k1, v1), Term::Scaled(k2, v2)) => {
            stats.mul += 2;
            let (l1, l2) = (literal(k1), literal(k2));
            Term::Plain(quote!(Self::fma(#l1, #v1, #l2 * #v2)), false, false)
        }
    };
    Item { ready, term }
}

fn combine(mut items: Vec<Item>, stats: &mut Stats) -> (TokenStream, f64) {
    while items.len() > 1 {
        // Latest first, so the two ready first are at the end; the sort is stable, so the
        // output is deterministic.
        items.sort_by(|a, b| b.ready.total_cmp(&a.ready));
        let (x, y) = (items.pop().expect("two"), items.pop().expect("two"));
        items.push(join(x, y, stats));
    }
    match items.pop() {
        None => (quote!(0.0), 0.0),
        Some(Item { ready, term }) => match term {
            Term::Plain(v, false, _) => (v, ready),
            Term::Plain(v, true, c) => {
                let v = operand(v, c);
                (quote!(-#v), ready)
            }
            Term::Scaled(k, v) => {
                stats.mul += 1;
                let l = literal(k);
                (quote!(#l * #v), ready + 1.0)
            }
        },
    }
}

/// constant + Σ k·t: terms of coefficient ±1 as `+`/`-`, scaled ones through `Self::fma(k, t,
/// acc)`, which is one fused multiply-add where the target has FMA (rustc does not contract
/// `a * b + c` itself); combined earliest-ready first. Returns the value and its readiness.
fn sum(
    c: f64,
    terms: &[(NodeId, f64)],
    tok: &[Option<TokenStream>],
    ready: &[f64],
    stats: &mut Stats,
) -> (TokenStream, f64) {
    let mut items: Vec<Item> = terms
        .iter()
        .map(|&(t, k)| {
            let v = tok[t].clone().expect("children come first");
            let term = if k.abs() == 1.0 {
                Term::Plain(v, k < 0.0, false)
            } else {
                Term::Scaled(k, v)
            };
            Item {
                ready: ready[t],
                term,
            }
        })
        .collect();
    if c != 0.0 {
        items.push(Item {
            ready: 0.0,
            term: Term::Plain(literal(c), false, false),
        });
    }
    combine(items, stats)
}

/// a * b * c, multiplied earliest-ready first.
fn multiply(mut items: Vec<(f64, TokenStream)>, stats: &mut Stats) -> (TokenStream, f64) {
    while items.len() > 1 {
        items.sort_by(|a, b| b.0.total_cmp(&a.0));
        let ((ra, a), (rb, b)) = (items.pop().expect("two"), items.pop().expect("two"));
        stats.mul += 1;
        items.push((ra.max(rb) + 1.0, quote!(#a * #b)));
    }
    items.pop().map_or((quote!(1.0), 0.0), |(r, t)| (t, r))
}

fn product(
    c: f64,
    factors: &[(NodeId, Power)],
    tok: &[Option<TokenStream>],
    ready: &[f64],
    stats: &mut Stats,
    cf: &TokenStream,
) -> (TokenStream, f64) {
    let mut num: Vec<(f64, TokenStream)> = Vec::new();
    let mut den: Vec<(f64, TokenStream)> = Vec::new();
    for (f, p) in factors {
        let v = tok[*f].clone().expect("children come first");
        let r = ready[*f];
        match p {
            Power::Int(n) => {
                let target = if *n > 0 { &mut num } else { &mut den };
                for _ in 0..n.unsigned_abs() {
                    target.push((r, v.clone()));
                }
            }
            Power::Sqrt => {
                stats.trig += 1;
                num.push((r + TRIG, quote!(#cf::sqrt(#v))));
            }
            Power::Real(e) => {
                stats.trig += 1;
                let l = literal(*e);
                num.push((r + TRIG, quote!(#cf::powf(#v, #l))));
            }
        }
    }
    let mag = c.abs();
    if mag != 1.0 || num.is_empty() {
        let l = Literal::f64_unsuffixed(mag);
        num.push((0.0, quote!(#l)));
    }
    let (top, mut r) = multiply(num, stats);
    let body = if den.is_empty() {
        top
    } else {
        let (d, rd) = multiply(den, stats);
        stats.mul += 1;
        r = r.max(rd) + 1.0;
        quote!(#top / (#d))
    };
    let body = if c < 0.0 { quote!(-(#body)) } else { body };
    (body, r)
}
