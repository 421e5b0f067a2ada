//! The tests of `arith.rs`: coefficients factored out, a late plain term added last.

use crate::emit::Input;
use crate::ir::{Graph, Op, Power};

fn inputs<const N: usize>(g: &mut Graph, names: [&str; N]) -> [usize; N] {
    names.map(|n| g.push(Op::Input(Input::Field(n.into()))))
}

/// How often `text` occurs in the emitted statements and outputs.
fn count(low: &crate::lower::Lowered, text: &str) -> usize {
    let all: String = low.stmts.iter().map(|s| s.to_string()).collect();
    let outs: String = low.values.values().map(|v| v.to_string()).collect();
    (all + &outs).matches(text).count()
}

/// 0.45·a − 0.45·b + 0.45·c·d + 2·d: the three terms of 0.45 summed first and scaled once
/// (three multiplications: c·d, 0.45 and 2, not five).
#[test]
fn terms_sharing_a_coefficient_are_scaled_once() {
    let mut g = Graph::default();
    let [a, b, c, d] = inputs(&mut g, ["a", "b", "c", "d"]);
    let cd = g.push(Op::Mul(0.45, vec![(c, Power::Int(1)), (d, Power::Int(1))]));
    let s = g.push(Op::Add(
        0.0,
        vec![(a, 0.45), (b, -0.45), (cd, 1.0), (d, 2.0)],
    ));
    let low = crate::lower::lower(&g, &[s], "v");
    assert_eq!(low.stats.mul, 3, "{:?}", low.stmts);
    assert_eq!(count(&low, "0.45"), 1, "{:?}", low.stmts);
}

/// 0.45·a + 0.45·p with p a late product: scaled one by one, as grouping would make the sum
/// later (a + p waits for p, then the multiplication).
#[test]
fn a_group_that_would_delay_the_sum_is_not_formed() {
    let mut g = Graph::default();
    let [a, w, x, y, z] = inputs(&mut g, ["a", "w", "x", "y", "z"]);
    let factors = [w, x, y, z].map(|f| (f, Power::Int(1))).to_vec();
    let p = g.push(Op::Mul(1.0, factors));
    let s = g.push(Op::Add(0.0, vec![(a, 0.45), (p, 0.45)]));
    // p is an output too, so it is a value of its own, ready after three multiplications.
    let low = crate::lower::lower(&g, &[s, p], "v");
    assert_eq!(low.stats.mul, 3 + 2, "{:?}", low.stmts);
    assert_eq!(count(&low, "0.45"), 2, "{:?}", low.stmts);
}

/// A sum of products ready at once and one plain term 40 cycles later: with five products,
/// starting with the plain term would end the chain 60 cycles in against 42 (LATE_START or
/// more later), so the chain starts with a product and adds it last; with four, 56 against 42,
/// it still starts with it (every product fused).
#[test]
fn a_late_plain_term_is_added_last_only_where_waiting_for_it_costs_much() {
    let chain = |products: usize| {
        let mut c: Vec<(u32, super::Term)> = (0..products)
            .map(|k| {
                let x = quote::format_ident!("x{k}");
                (
                    0,
                    super::Term::Product(quote::quote!(2.0), quote::quote!(#x)),
                )
            })
            .collect();
        c.push((40, super::Term::Plain(quote::quote!(t), false)));
        c
    };
    let mut stats = crate::emit::Stats::default();
    let (late, at) = super::join(chain(5), &mut stats);
    let late = late.to_string().replace(' ', "");
    assert_eq!(at, 42, "{late}");
    assert!(late.ends_with("+t") && late.contains("2.0*x0"), "{late}");
    let (first, at) = super::join(chain(4), &mut stats);
    let first = first.to_string().replace(' ', "");
    assert_eq!(at, 56, "{first}");
    assert!(first.contains("__fma(2.0,x0,t)"), "{first}");
}

/// Terms of coefficient 0 (a product whose literals folded to 0) or beyond f64 are not a
/// group (its terms are divided by the coefficient); terms of 2 and −2 are, with the sign of
/// most of them.
#[test]
fn only_finite_nonzero_coefficients_are_factored_out() {
    let entry = |k: f64| super::Entry {
        k,
        value: super::Value::Node(quote::quote!(x), 0),
    };
    let ks = [
        0.0,
        0.0,
        f64::INFINITY,
        f64::INFINITY,
        -2.0,
        2.0,
        -2.0,
        1.0,
        1.0,
    ];
    let groups = super::by_coefficient(ks.map(entry).into_iter().collect());
    let shape: Vec<(f64, usize)> = groups.iter().map(|(m, g)| (*m, g.len())).collect();
    let inf = f64::INFINITY;
    assert_eq!(
        shape,
        [
            (0.0, 1),
            (0.0, 1),
            (inf, 1),
            (inf, 1),
            (-2.0, 3),
            (1.0, 1),
            (1.0, 1)
        ]
    );
}
