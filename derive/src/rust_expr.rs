//! Rust expressions written as `#[robot]` and `#[joint]` values → the engine's exact `Expr`:
//! literals as exact rationals, the struct's fields as symbols, the `f64::consts` π constants as
//! exact multiples of π, `+ - * /`, unary minus, parentheses, `powi`, `powf`, `sqrt`, `recip`,
//! `sin`, `cos`, `tan`. Anything else is an error at its token; every error is collected.

use crate::suggest::{closest, did_you_mean, hint};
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
            let close = closest(&last, self.unmentioned.iter().map(String::as_str)).or_else(|| {
                let candidates = self
                    .fields
                    .iter()
                    .map(String::as_str)
                    .chain(CONSTANTS.iter().map(|c| c.0));
                closest(&last, candidates)
            });
            let close = close.map(str::to_string);
            if let Some(field) = &close {
                self.suggested.insert(field.clone());
            }
            let hint = hint(close.as_deref());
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
mod tests;
