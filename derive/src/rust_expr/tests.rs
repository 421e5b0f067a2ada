//! Tests of `rust_expr.rs`.

use super::*;
use syn::parse_quote;

fn fields() -> Vec<String> {
    ["a1", "l2", "m"].map(String::from).to_vec()
}

fn ok(e: syn::Expr) -> Expr {
    let f = fields();
    let mut t = Translator::new("Arm", &f);
    let mut errors = Vec::new();
    let out = t.expr(&e, &mut errors);
    assert!(errors.is_empty(), "{:?}", errors);
    out.expect("a value")
}

fn err(e: syn::Expr) -> String {
    let f = fields();
    let mut t = Translator::new("Arm", &f);
    let mut errors = Vec::new();
    assert!(t.expr(&e, &mut errors).is_none());
    errors
        .iter()
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join(" | ")
}

fn pi_times(n: i64, d: i64) -> Expr {
    Expr::num(Rational::new(n, d)) * Expr::pi()
}

#[test]
fn pi_constants_are_exact_multiples_of_pi() {
    assert_eq!(ok(parse_quote!(PI)), Expr::pi());
    assert_eq!(ok(parse_quote!(FRAC_PI_2)), pi_times(1, 2));
    assert_eq!(ok(parse_quote!(-FRAC_PI_2)), pi_times(-1, 2));
    assert_eq!(
        ok(parse_quote!(core::f64::consts::FRAC_PI_3)),
        pi_times(1, 3)
    );
    assert_eq!(
        ok(parse_quote!(std::f64::consts::FRAC_PI_6)),
        pi_times(1, 6)
    );
    assert_eq!(ok(parse_quote!(consts::TAU)), pi_times(2, 1));
    assert_eq!(ok(parse_quote!(FRAC_PI_4 + FRAC_PI_8)), pi_times(3, 8));
    assert_eq!(ok(parse_quote!(PI / 2.0)), ok(parse_quote!(FRAC_PI_2)));
    assert_eq!(ok(parse_quote!(FRAC_1_PI)), Expr::pi().recip());
    assert_eq!(ok(parse_quote!(SQRT_2)), Expr::int(2).sqrt());
    // Exact, so the engine's sin and cos of it are exact too.
    assert_eq!(ok(parse_quote!(FRAC_PI_2.sin())), Expr::one());
    assert_eq!(ok(parse_quote!(PI.cos())), Expr::int(-1));
}

#[test]
fn decimals_are_exact_rationals() {
    assert_eq!(ok(parse_quote!(0.1)), Expr::num(Rational::new(1, 10)));
    assert_eq!(ok(parse_quote!(0.1 + 0.2)), Expr::num(Rational::new(3, 10)));
    assert_eq!(ok(parse_quote!(1.5e-3)), Expr::num(Rational::new(3, 2000)));
    assert_eq!(
        ok(parse_quote!(1_000.25_f64)),
        Expr::num(Rational::new(4001, 4))
    );
    assert_eq!(ok(parse_quote!(3)), Expr::int(3));
    assert_eq!(ok(parse_quote!(-2f64)), Expr::int(-2));
    assert_eq!(ok(parse_quote!(1.0 / 3.0)), Expr::num(Rational::new(1, 3)));
}

#[test]
fn fields_are_symbols_and_arithmetic_is_the_engines() {
    let (a1, l2, m) = (Expr::sym("a1"), Expr::sym("l2"), Expr::sym("m"));
    assert_eq!(ok(parse_quote!(a1)), a1);
    assert_eq!(ok(parse_quote!((a1 + l2) * 2.0)), (a1 + l2) * Expr::int(2));
    assert_eq!(
        ok(parse_quote!(m * l2.powi(2) / 12.0)),
        m * l2.powi(2) / Expr::int(12)
    );
    assert_eq!(ok(parse_quote!(l2.sqrt())), l2.sqrt());
    assert_eq!(ok(parse_quote!(f64::sqrt(l2))), l2.sqrt());
    assert_eq!(ok(parse_quote!(f64::powi(l2, -1))), l2.recip());
    assert_eq!(ok(parse_quote!(l2.powf(0.5))), l2.sqrt());
    assert_eq!(ok(parse_quote!(a1.cos())), a1.cos());
    let f = fields();
    let mut t = Translator::new("Arm", &f);
    t.expr(&parse_quote!(a1 * m + 1.0), &mut Vec::new());
    assert_eq!(t.used.iter().cloned().collect::<Vec<_>>(), ["a1", "m"]);
}

#[test]
fn every_mistake_is_reported() {
    assert_eq!(
        err(parse_quote!(l3)),
        "unknown symbol `l3`: not a field of `Arm` nor a `f64::consts` constant, did you mean `l2`?"
    );
    assert!(err(parse_quote!(pi)).contains("did you mean `PI`?"));
    assert!(err(parse_quote!("a1")).contains("write `a1`, not `\"a1\"`"));
    assert!(err(parse_quote!(E)).contains("`E` has no exact form"));
    assert!(err(parse_quote!(a1 % 2.0)).contains("unsupported operator `%`"));
    assert!(err(parse_quote!(a1.exp())).contains("unsupported method `exp`"));
    assert!(err(parse_quote!(a1.powi(l2))).contains("must be an integer literal"));
    assert!(err(parse_quote!(a1 / 0.0)).contains("division by zero"));
    assert!(err(parse_quote!(2.0f32)).contains("not `f32`"));
    assert!(
        err(parse_quote!(if a1 { 1.0 } else { 2.0 })).contains("this expression is not supported")
    );
    // Both unknown symbols, not only the first.
    assert_eq!(
        err(parse_quote!(x + y)).matches("unknown symbol").count(),
        2
    );
}

/// A value beyond f64's range is an error at its token (exactly it is a number, but none the
/// generated code could compute with); a large one inside range is not.
#[test]
fn a_value_beyond_f64_is_an_error() {
    let huge: syn::Expr = parse_quote!(1e300 * 1e300 * l2);
    assert!(
        ok(huge.clone()) != Expr::zero(),
        "symbolic: its value is not known here"
    );
    let beyond: syn::Expr = parse_quote!(1e300 * 1e300);
    assert!(err(beyond).contains("not a finite number"));
    assert!(ok(parse_quote!(1e300 * 1e8)) != Expr::zero());
}

#[test]
fn deep_nesting_is_an_error_and_a_long_sum_is_not() {
    // syn's own parse of 300 levels overflows a 2 MiB test thread in a release build: the test
    // parses on the stack the macro gives its expansion (`expand::robot`).
    stacker::grow(64 << 20, deep_nesting_checks);
}

fn deep_nesting_checks() {
    let nested = |open: &str, close: &str, n: usize| -> syn::Expr {
        syn::parse_str(&format!("{}l2{}", open.repeat(n), close.repeat(n))).expect("Rust")
    };
    for e in [
        nested("(", ")", 300),
        nested("-", "", 300),
        nested("f64::sin(", ")", 300),
    ] {
        assert!(err(e).contains("nested too deeply"));
    }
    assert_eq!(ok(nested("(", ")", MAX_NESTING - 1)), Expr::sym("l2"));
    let sum: syn::Expr = syn::parse_str(&vec!["l2"; 5000].join(" + ")).expect("Rust");
    assert_eq!(ok(sum), Expr::sym("l2").scale(&Rational::int(5000)));
    let mixed: syn::Expr = parse_quote!(a1 * l2 + m / 2.0 - l2);
    assert_eq!(
        ok(mixed),
        Expr::sym("a1") * Expr::sym("l2") + Expr::sym("m") / Expr::int(2) - Expr::sym("l2")
    );
}
