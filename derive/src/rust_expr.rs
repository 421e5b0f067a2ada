//! Rust expressions written as `#[robot]` and `#[joint]` values → the engine's exact `Expr`:
//! literals as exact rationals, the struct's fields as symbols, the `f64::consts` π constants as
//! exact multiples of π, `+ - * /`, unary minus, parentheses, `powi`, `powf`, `sqrt`, `recip`,
//! `sin`, `cos`, `tan`. Anything else is an error at its token; every error is collected.

use crate::suggest::did_you_mean;
use denavit::expr::{Expr, Rational, MAX_NESTING};
use denavit::model::float_rational;
use std::collections::BTreeSet;
use syn::spanned::Spanned;
use syn::{BinOp, Lit, UnOp};

/// The constants of `core::f64::consts` that have an exact form: (name, multiple of π, power of
/// π, times √2).
const CONSTANTS: &[(&str, (i64, i64), i64, bool)] = &[
    ("PI", (1, 1), 1, false),
    ("TAU", (2, 1), 1, false),
    ("FRAC_PI_2", (1, 2), 1, false),
    ("FRAC_PI_3", (1, 3), 1, false),
    ("FRAC_PI_4", (1, 4), 1, false),
    ("FRAC_PI_6", (1, 6), 1, false),
    ("FRAC_PI_8", (1, 8), 1, false),
    ("FRAC_1_PI", (1, 1), -1, false),
    ("FRAC_2_PI", (2, 1), -1, false),
    ("SQRT_2", (1, 1), 0, true),
    ("FRAC_1_SQRT_2", (1, 2), 0, true),
];

/// Constants of `f64::consts` with no exact form: named so the error says why.
const INEXACT: &[&str] = &[
    "E",
    "LN_2",
    "LN_10",
    "LOG2_E",
    "LOG10_E",
    "LOG2_10",
    "LOG10_2",
    "FRAC_2_SQRT_PI",
];

/// The methods a value may call (`x.sqrt()`, or `f64::sqrt(x)`).
const METHODS: &[&str] = &["powi", "powf", "sqrt", "recip", "sin", "cos", "tan"];

const SUPPORTED: &str = "a robot value is a number, a field of the struct, a `f64::consts` π constant, `+ - * /`, unary `-`, parentheses, `.powi(n)`, `.powf(r)`, `.sqrt()`, `.recip()`, `.sin()`, `.cos()` or `.tan()`";

/// Translates values against the struct's fields and records which fields were used.
pub struct Translator<'a> {
    struct_name: String,
    fields: &'a [String],
    pub used: BTreeSet<String>,
    /// The fields written nowhere: the likeliest meaning of an unknown name.
    pub unmentioned: Vec<String>,
    /// The fields suggested for unknown names.
    pub suggested: BTreeSet<String>,
    /// The constants' paths as written, so that the expansion can make them resolve as in Rust.
    pub constants: Vec<syn::Path>,
    /// How many `expr` calls are open.
    depth: usize,
}

impl<'a> Translator<'a> {
    pub fn new(struct_name: &str, fields: &'a [String]) -> Self {
        Translator {
            struct_name: struct_name.to_string(),
            fields,
            used: BTreeSet::new(),
            unmentioned: Vec::new(),
            suggested: BTreeSet::new(),
            constants: Vec::new(),
            depth: 0,
        }
    }

    /// The value of `e`; `None` when it has errors (each pushed, at its token). Nesting deeper
    /// than the text parser's limit is an error at the token where it passes the limit.
    pub fn expr(&mut self, e: &syn::Expr, errors: &mut Vec<syn::Error>) -> Option<Expr> {
        if self.depth >= MAX_NESTING {
            errors.push(syn::Error::new_spanned(
                e,
                format!("expression nested too deeply (at most {MAX_NESTING} levels)"),
            ));
            return None;
        }
        self.depth += 1;
        let value = self.expr_inner(e, errors);
        self.depth -= 1;
        if self.depth == 0 && value.is_some_and(denavit::expr::beyond_f64) {
            errors.push(syn::Error::new_spanned(
                e,
                "this value is not a finite number: it is beyond the range of f64",
            ));
            return None;
        }
        value
    }

    /// `a + b - c * d ...` parses left-deep: its left spine is walked in a loop, so that a long
    /// sum neither recurses once per term nor counts as nesting.
    fn binary_chain(&mut self, e: &syn::Expr, errors: &mut Vec<syn::Error>) -> Option<Expr> {
        let mut spine = Vec::new();
        let mut leftmost = e;
        while let syn::Expr::Binary(b) = leftmost {
            spine.push(b);
            leftmost = &b.left;
        }
        let mut acc = self.expr(leftmost, errors);
        for b in spine.into_iter().rev() {
            let r = self.expr(&b.right, errors);
            acc = binary(b, acc, r, errors);
        }
        acc
    }

    fn expr_inner(&mut self, e: &syn::Expr, errors: &mut Vec<syn::Error>) -> Option<Expr> {
        match e {
            syn::Expr::Lit(l) => number(&l.lit, errors),
            syn::Expr::Paren(p) => self.expr(&p.expr, errors),
            syn::Expr::Group(g) => self.expr(&g.expr, errors),
            syn::Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => self.expr(&u.expr, errors).map(|x| -x),
                _ => unsupported(e, "this operator", errors),
            },
            syn::Expr::Binary(_) => self.binary_chain(e, errors),
            syn::Expr::Path(p) if p.qself.is_none() => self.path(&p.path, errors),
            syn::Expr::MethodCall(m) => {
                let receiver = self.expr(&m.receiver, errors);
                let args: Vec<&syn::Expr> = m.args.iter().collect();
                self.call(&m.method, receiver, &args, e, errors)
            }
            syn::Expr::Call(c) => {
                let method = match &*c.func {
                    syn::Expr::Path(p)
                        if p.qself.is_none()
                            && p.path.segments.len() == 2
                            && p.path.segments[0].ident == "f64" =>
                    {
                        p.path.segments[1].ident.clone()
                    }
                    _ => return unsupported(&c.func, "this function", errors),
                };
                let Some((first, rest)) = c
                    .args
                    .iter()
                    .collect::<Vec<_>>()
                    .split_first()
                    .map(|(f, r)| (*f, r.to_vec()))
                else {
                    errors.push(syn::Error::new_spanned(
                        e,
                        format!("`f64::{method}` takes its argument: `f64::{method}(x)`"),
                    ));
                    return None;
                };
                let receiver = self.expr(first, errors);
                self.call(&method, receiver, &rest, e, errors)
            }
            syn::Expr::Array(_) => {
                errors.push(syn::Error::new_spanned(
                    e,
                    "expected a single value, found an array",
                ));
                None
            }
            _ => unsupported(e, "this expression", errors),
        }
    }

    /// A field, or a constant of `f64::consts` (written `PI`, `consts::PI`,
    /// `core::f64::consts::PI` or `std::f64::consts::PI`; the expansion checks that the name
    /// resolves to it, as in Rust).
    fn path(&mut self, path: &syn::Path, errors: &mut Vec<syn::Error>) -> Option<Expr> {
        let names: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
        let last = names.last().cloned().unwrap_or_default();
        if names.len() == 1 && self.fields.contains(&last) {
            self.used.insert(last.clone());
            return Some(Expr::sym(&last));
        }
        let prefix = &names[..names.len() - 1];
        let module_ok = prefix.is_empty()
            || prefix == ["consts"]
            || prefix == ["core", "f64", "consts"]
            || prefix == ["std", "f64", "consts"];
        let has_arguments = path
            .segments
            .iter()
            .any(|s| !matches!(s.arguments, syn::PathArguments::None));
        if module_ok && !has_arguments {
            if let Some((_, (n, d), power, sqrt2)) = CONSTANTS.iter().find(|c| c.0 == last) {
                let mut value = Expr::num(Rational::new(*n, *d)) * Expr::pi().powi(*power);
                if *sqrt2 {
                    value *= Expr::int(2).sqrt();
                }
                self.constants.push(path.clone());
                return Some(value);
            }
            if INEXACT.contains(&last.as_str()) {
                errors.push(syn::Error::new_spanned(
                    path,
                    format!("`{last}` has no exact form: write its value, or make it a field"),
                ));
                return None;
            }
        }
        let message = if names.len() == 1 {
            let mut hint = did_you_mean(&last, self.unmentioned.iter().map(String::as_str));
            if hint.is_empty() {
                let candidates = self
                    .fields
                    .iter()
                    .map(String::as_str)
                    .chain(CONSTANTS.iter().map(|c| c.0));
                hint = did_you_mean(&last, candidates);
            }
            if let Some(field) = hint.split('`').nth(1) {
                self.suggested.insert(field.to_string());
            }
            format!(
                "unknown symbol `{last}`: not a field of `{}` nor a `f64::consts` constant{hint}",
                self.struct_name
            )
        } else {
            format!(
                "unknown path `{}`: {SUPPORTED}",
                quote::quote!(#path).to_string().replace(' ', "")
            )
        };
        errors.push(syn::Error::new_spanned(path, message));
        None
    }

    /// `receiver.method(args)`.
    fn call(
        &mut self,
        method: &syn::Ident,
        receiver: Option<Expr>,
        args: &[&syn::Expr],
        whole: &syn::Expr,
        errors: &mut Vec<syn::Error>,
    ) -> Option<Expr> {
        let name = method.to_string();
        let arity = usize::from(matches!(name.as_str(), "powi" | "powf"));
        if !METHODS.contains(&name.as_str()) {
            errors.push(syn::Error::new_spanned(
                method,
                format!(
                    "unsupported method `{name}`{}: {SUPPORTED}",
                    did_you_mean(&name, METHODS.iter().copied())
                ),
            ));
            return None;
        }
        if args.len() != arity {
            let plural = if arity == 1 { "" } else { "s" };
            errors.push(syn::Error::new_spanned(
                whole,
                format!("`{name}` takes {arity} argument{plural}"),
            ));
            return None;
        }
        let x = receiver?;
        match name.as_str() {
            "sqrt" => Some(x.sqrt()),
            "sin" => Some(x.sin()),
            "cos" => Some(x.cos()),
            "tan" => Some(x.tan()),
            "recip" if x.is_zero() => {
                errors.push(syn::Error::new_spanned(whole, "division by zero"));
                None
            }
            "recip" => Some(x.recip()),
            _ => {
                let exponent = self.expr(args[0], errors)?;
                let r = exponent.as_num();
                let r = match (name.as_str(), r) {
                    ("powi", Some(r)) if r.is_integer() => r,
                    ("powf", Some(r)) => r,
                    _ => {
                        let what = if name == "powi" {
                            "an integer literal"
                        } else {
                            "a number"
                        };
                        errors.push(syn::Error::new_spanned(
                            args[0],
                            format!("the exponent of `{name}` must be {what}"),
                        ));
                        return None;
                    }
                };
                if x.is_zero() && r.is_negative() {
                    errors.push(syn::Error::new_spanned(whole, "division by zero"));
                    return None;
                }
                Some(x.pow(r))
            }
        }
    }
}

/// A literal: an integer or float (no suffix, or `f64`) as the exact decimal written.
/// `l op r` for the four arithmetic operators; any other is an error at its token.
fn binary(
    b: &syn::ExprBinary,
    l: Option<Expr>,
    r: Option<Expr>,
    errors: &mut Vec<syn::Error>,
) -> Option<Expr> {
    let (l, r) = (l?, r?);
    match b.op {
        BinOp::Add(_) => Some(l + r),
        BinOp::Sub(_) => Some(l - r),
        BinOp::Mul(_) => Some(l * r),
        BinOp::Div(_) if r.is_zero() => {
            errors.push(syn::Error::new_spanned(&b.right, "division by zero"));
            None
        }
        BinOp::Div(_) => Some(l / r),
        op => {
            errors.push(syn::Error::new_spanned(
                op,
                format!(
                    "unsupported operator `{}`: {SUPPORTED}",
                    quote::quote!(#op).to_string().replace(' ', "")
                ),
            ));
            None
        }
    }
}

fn number(lit: &Lit, errors: &mut Vec<syn::Error>) -> Option<Expr> {
    let (digits, suffix, value) = match lit {
        Lit::Int(i) => (
            i.base10_digits().to_string(),
            i.suffix(),
            i.base10_digits().parse::<f64>().ok(),
        ),
        Lit::Float(f) => (
            f.base10_digits().to_string(),
            f.suffix(),
            f.base10_parse::<f64>().ok(),
        ),
        Lit::Str(s) => {
            errors.push(syn::Error::new_spanned(
                lit,
                format!(
                    "expected a number or a Rust expression, found a string: write `{}`, not `\"{}\"`",
                    s.value(),
                    s.value()
                ),
            ));
            return None;
        }
        _ => {
            errors.push(syn::Error::new_spanned(
                lit,
                "expected a number or a Rust expression of the struct's fields",
            ));
            return None;
        }
    };
    if !suffix.is_empty() && suffix != "f64" {
        errors.push(syn::Error::new_spanned(
            lit,
            format!("a robot value is an `f64`, not `{suffix}`"),
        ));
        return None;
    }
    match value.and_then(|v| float_rational(&digits, v)) {
        Some(r) => Some(Expr::num(r)),
        None => {
            errors.push(syn::Error::new_spanned(lit, "not a finite number"));
            None
        }
    }
}

fn unsupported(e: &impl Spanned, what: &str, errors: &mut Vec<syn::Error>) -> Option<Expr> {
    errors.push(syn::Error::new(
        e.span(),
        format!("{what} is not supported in a robot value: {SUPPORTED}"),
    ));
    None
}

#[cfg(test)]
mod tests {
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
        assert!(err(parse_quote!(if a1 { 1.0 } else { 2.0 }))
            .contains("this expression is not supported"));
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
}
