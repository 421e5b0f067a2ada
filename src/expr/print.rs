//! Deterministic printers: the text grammar of DESIGN.md (parseable by SymPy and by `parse.rs`)
//! and LaTeX in the seed's notation (c_2, s_2, \dot{d}_1, \vartheta_2).
//!
//! Terms and factors are ordered by their printed text, never by arena handles, so the output is
//! the same on every run. Symbols come before functions in a product (`l2*m2*cos(theta2)`).

use super::node::{Expr, Func, Node, Symbol};
use super::rational::Rational;
use rustc_hash::FxHashMap;

/// How symbols and joint trigonometric functions are named in LaTeX.
#[derive(Default, Clone)]
pub struct LatexNames {
    /// Joint variables and their index: sin and cos of joint i print as s_i and c_i.
    pub joints: FxHashMap<Symbol, usize>,
}

#[derive(Clone, Copy)]
enum Style<'a> {
    Text,
    Latex(&'a LatexNames),
}

/// The expression in the text grammar.
pub fn to_text(e: Expr) -> String {
    render(e, Style::Text)
}

/// The expression as LaTeX math (no surrounding `$`).
pub fn to_latex(e: Expr, names: &LatexNames) -> String {
    render(e, Style::Latex(names))
}

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;
const ATOM: u8 = 4;

fn render(e: Expr, style: Style) -> String {
    printed(e, style).0
}

/// The printed form and its precedence.
fn printed(e: Expr, style: Style) -> (String, u8) {
    match &*e.node() {
        Node::Num(r) => number(r, style),
        Node::Sym(s) => (symbol(*s, style), ATOM),
        Node::Add(c, ts) => (sum(c, ts, style), ADD),
        Node::Mul(c, fs) => {
            let (neg, body, prec) = product(c, fs, style);
            if neg {
                (negated(&body, style), ADD)
            } else {
                (body, prec)
            }
        }
        Node::Fun(f, args) => (function(*f, args, style), ATOM),
    }
}

fn number(r: &Rational, style: Style) -> (String, u8) {
    match (style, r.as_small()) {
        (Style::Latex(_), Some((n, d))) if d != 1 => {
            let sign = if n < 0 { "-" } else { "" };
            (
                format!("{sign}\\frac{{{}}}{{{d}}}", n.abs()),
                if n < 0 { ADD } else { ATOM },
            )
        }
        _ => {
            let s = r.to_string();
            let prec = if r.is_negative() {
                ADD
            } else if s.contains('/') {
                MUL
            } else {
                ATOM
            };
            (s, prec)
        }
    }
}

fn wrap(s: String, prec: u8, need: u8, style: Style) -> String {
    if prec >= need {
        s
    } else {
        match style {
            Style::Text => format!("({s})"),
            Style::Latex(_) => format!("\\left({s}\\right)"),
        }
    }
}

fn sum(c: &Rational, ts: &[(Expr, Rational)], style: Style) -> String {
    let mut items: Vec<(String, bool, String)> = ts
        .iter()
        .map(|(t, k)| {
            let (neg, body) = term(*t, k, style);
            let sort_key = term(*t, &Rational::ONE, Style::Text).1;
            (sort_key, neg, body)
        })
        .collect();
    items.sort();
    if !c.is_zero() {
        let (s, _) = number(&c.abs(), style);
        items.push((String::new(), c.is_negative(), s));
    }
    let mut out = String::new();
    for (i, (_, neg, body)) in items.iter().enumerate() {
        match (i, neg) {
            (0, true) => {
                out.push_str(&negated(body, style));
                continue;
            }
            (0, false) => {}
            (_, true) => out.push_str(" - "),
            (_, false) => out.push_str(" + "),
        }
        out.push_str(body);
    }
    out
}

/// −body at the start of an expression. A leading minus binds to the first factor, so a product
/// whose first factor is a parenthesised sum is negated whole: `-((q - 1)/sin(x))`, since
/// `-(q - 1)/sin(x)` reads back as (1 − q)/sin(x), another canonical form of the same value.
fn negated(body: &str, style: Style) -> String {
    match style {
        Style::Text if body.starts_with('(') => format!("-({body})"),
        _ => format!("-{body}"),
    }
}

/// A term k·t of a sum, as (negative, magnitude).
fn term(t: Expr, k: &Rational, style: Style) -> (bool, String) {
    match &*t.node() {
        Node::Mul(_, fs) => {
            let (neg, body, _) = product(k, fs, style);
            (neg, body)
        }
        _ => {
            let (neg, body, _) = product(k, &[(t, Rational::ONE)], style);
            (neg, body)
        }
    }
}

/// Sort class of a factor: symbols and their powers, then functions, then the rest.
fn factor_class(b: Expr) -> u8 {
    match &*b.node() {
        Node::Sym(_) => 0,
        Node::Num(_) => 1,
        Node::Fun(..) => 2,
        _ => 3,
    }
}

fn power(b: Expr, k: &Rational, style: Style) -> String {
    let (bs, bp) = printed(b, style);
    if k.is_one() {
        return wrap(bs, bp, POW, style);
    }
    if *k == Rational::new(1, 2) {
        return match style {
            Style::Text => format!("sqrt({bs})"),
            Style::Latex(_) => format!("\\sqrt{{{bs}}}"),
        };
    }
    let base = wrap(bs, bp, ATOM, style);
    match style {
        Style::Text if k.is_integer() && !k.is_negative() => format!("{base}^{k}"),
        Style::Text => format!("{base}^({k})"),
        Style::Latex(_) => {
            let (ks, _) = number(k, style);
            format!("{base}^{{{ks}}}")
        }
    }
}

/// c · Π b^k as (negative, magnitude, precedence); negative exponents go to a denominator.
fn product(c: &Rational, fs: &[(Expr, Rational)], style: Style) -> (bool, String, u8) {
    let mut num: Vec<((u8, String), String)> = Vec::new();
    let mut den: Vec<((u8, String), String)> = Vec::new();
    for (b, k) in fs {
        let sort = (factor_class(*b), power(*b, &k.abs(), Style::Text));
        if k.is_negative() {
            den.push((sort, power(*b, &k.abs(), style)));
        } else {
            num.push((sort, power(*b, k, style)));
        }
    }
    num.sort();
    den.sort();
    let (cn, cd) = match c.abs().as_small() {
        Some((n, d)) => (Rational::int(n), Rational::int(d)),
        None => (c.abs(), Rational::ONE),
    };
    let sep = match style {
        Style::Text => "*",
        Style::Latex(_) => " ",
    };
    let mut top: Vec<String> = Vec::new();
    if !cn.is_one() || num.is_empty() {
        top.push(cn.to_string());
    }
    top.extend(num.into_iter().map(|(_, s)| s));
    let mut bottom: Vec<String> = Vec::new();
    if !cd.is_one() {
        bottom.push(cd.to_string());
    }
    bottom.extend(den.into_iter().map(|(_, s)| s));
    let top_s = top.join(sep);
    let single = top.len() == 1 && bottom.is_empty() && fs.len() == 1 && c.abs().is_one();
    let prec = if single {
        POW.max(printed_prec(fs))
    } else {
        MUL
    };
    if bottom.is_empty() {
        return (c.is_negative(), top_s, prec);
    }
    let body = match style {
        Style::Text => {
            let b = bottom.join("*");
            if bottom.len() > 1 {
                format!("{top_s}/({b})")
            } else {
                format!("{top_s}/{b}")
            }
        }
        Style::Latex(_) => format!("\\frac{{{top_s}}}{{{}}}", bottom.join(" ")),
    };
    (c.is_negative(), body, MUL)
}

fn printed_prec(fs: &[(Expr, Rational)]) -> u8 {
    if fs[0].1.is_one() {
        ATOM
    } else {
        POW
    }
}

fn function(f: Func, args: &[Expr], style: Style) -> String {
    match style {
        Style::Text => {
            let a: Vec<String> = args.iter().map(|a| render(*a, style)).collect();
            format!("{}({})", f.name(), a.join(", "))
        }
        Style::Latex(names) => {
            if let (Func::Sin | Func::Cos, Some(s)) = (f, args[0].as_symbol()) {
                if let Some(i) = names.joints.get(&s) {
                    let letter = if f == Func::Sin { 's' } else { 'c' };
                    return format!("{letter}_{{{i}}}");
                }
            }
            let a: Vec<String> = args.iter().map(|a| render(*a, style)).collect();
            let name = match f {
                Func::Sin => "\\sin",
                Func::Cos => "\\cos",
                Func::Tan => "\\tan",
                Func::Atan => "\\arctan",
                Func::Atan2 => "\\operatorname{atan2}",
                Func::Sign => "\\operatorname{sgn}",
            };
            format!("{name}\\left({}\\right)", a.join(", "))
        }
    }
}

fn symbol(s: Symbol, style: Style) -> String {
    match style {
        Style::Text => s.name().to_string(),
        Style::Latex(_) => latex_symbol(&s.name()),
    }
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "varphi",
];

/// LaTeX for a symbol name: `theta2_dd` → `\ddot{\vartheta}_{2}`, `qd1` → `\dot{q}_{1}`, `m2` → `m_{2}`.
pub fn latex_symbol(name: &str) -> String {
    // A reference velocity or acceleration of the Slotine–Li regressor (`qd1_r`, `theta2_d_r`).
    if let Some(stem) = name.strip_suffix("_r") {
        let rate = stem.ends_with("_d")
            || stem.ends_with("_dd")
            || stem
                .strip_prefix("qd")
                .is_some_and(|n| is_digits(n.trim_start_matches('d')));
        if rate {
            return format!("{}^{{r}}", latex_symbol(stem));
        }
    }
    let (stem, dots) = if let Some(s) = name.strip_suffix("_dd") {
        (s, 2)
    } else if let Some(s) = name.strip_suffix("_d") {
        (s, 1)
    } else if let Some(n) = name.strip_prefix("qdd").filter(|n| is_digits(n)) {
        return format!("\\ddot{{q}}_{{{n}}}");
    } else if let Some(n) = name.strip_prefix("qd").filter(|n| is_digits(n)) {
        return format!("\\dot{{q}}_{{{n}}}");
    } else {
        (name, 0)
    };
    let (base, sub) = match stem.split_once('_') {
        Some((b, s)) => (b.to_string(), s.to_string()),
        None => {
            let letters: String = stem
                .chars()
                .take_while(|c| c.is_ascii_alphabetic())
                .collect();
            let rest = &stem[letters.len()..];
            if GREEK.contains(&letters.as_str()) || letters == "eps" || letters.len() <= 1 {
                (letters, rest.to_string())
            } else {
                (letters[..1].to_string(), stem[1..].to_string())
            }
        }
    };
    let base = match base.as_str() {
        "theta" => "\\vartheta".to_string(),
        "eps" => "\\varepsilon".to_string(),
        b if GREEK.contains(&b) => format!("\\{b}"),
        b => b.to_string(),
    };
    let base = match dots {
        1 => format!("\\dot{{{base}}}"),
        2 => format!("\\ddot{{{base}}}"),
        _ => base,
    };
    if sub.is_empty() {
        base
    } else {
        format!("{base}_{{{sub}}}")
    }
}

fn is_digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    /// A negated product whose first factor is a parenthesised sum reads back as itself, alone
    /// and as a sum's first term (the fuzzer's `(q-1)/sin(-x)` read back as (1 − q)/sin(x)).
    #[test]
    fn negated_products_of_sums_read_back() {
        for text in [
            "(q-1)/sin(-x)",
            "(q-1)/sin(-x) + y",
            "-(q-1)^2*y",
            "-(a+b)^3",
        ] {
            let e = parse(text).expect("parses");
            let printed = e.to_string();
            assert_eq!(
                parse(&printed).expect("reads back"),
                e,
                "{text} printed {printed}"
            );
        }
        assert_eq!(
            parse("(q-1)/sin(-x)").expect("parses").to_string(),
            "-((q - 1)/sin(x))"
        );
    }

    #[test]
    fn text_orders_symbols_before_functions() {
        let (l2, m2, t) = (Expr::sym("l2"), Expr::sym("m2"), Expr::sym("theta2"));
        assert_eq!(to_text(m2 * t.cos() * l2), "l2*m2*cos(theta2)");
        assert_eq!(to_text(Expr::sym("I2") + l2.powi(2) * m2), "I2 + l2^2*m2");
        assert_eq!(
            to_text(-(Expr::sym("g") * l2 * m2 * t.sin())),
            "-g*l2*m2*sin(theta2)"
        );
        assert_eq!(
            to_text(Expr::sym("x") / (Expr::int(2) * Expr::sym("y"))),
            "x/(2*y)"
        );
        assert_eq!(to_text(Expr::sym("x") - Expr::int(3)), "x - 3");
        assert_eq!(
            to_text((Expr::sym("x") + Expr::sym("y")).powi(2)),
            "(x + y)^2"
        );
        assert_eq!(to_text(Expr::sym("x").powi(-1)), "1/x");
        assert_eq!(to_text(Expr::sym("x").sqrt()), "sqrt(x)");
    }

    #[test]
    fn latex_names_follow_the_seed() {
        assert_eq!(latex_symbol("theta2_dd"), "\\ddot{\\vartheta}_{2}");
        assert_eq!(latex_symbol("d1_d"), "\\dot{d}_{1}");
        assert_eq!(latex_symbol("qd3"), "\\dot{q}_{3}");
        assert_eq!(latex_symbol("m2"), "m_{2}");
        assert_eq!(latex_symbol("alpha"), "\\alpha");
        let t = Symbol::new("theta2");
        let mut names = LatexNames::default();
        names.joints.insert(t, 2);
        let e = Expr::sym("m2") * Expr::sym("l2") * Expr::symbol(t).cos();
        assert_eq!(to_latex(e, &names), "l_{2} m_{2} c_{2}");
        assert_eq!(
            to_latex(Expr::sym("x") / Expr::int(2), &names),
            "\\frac{x}{2}"
        );
    }
}
