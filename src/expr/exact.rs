//! The atoms a point must give values to when an expression is sampled exactly (modulo a prime,
//! in `crate::linalg::modular`): its plain symbols, and the arguments of its sines and cosines.

use super::node::{Expr, Func, Node, Symbol};

/// Plain symbols (`pi` too, as a constant like any other: it is transcendental, so a random value
/// is a generic one), and the arguments of sin and cos. Both sorted by printed name, for
/// determinism.
pub fn exact_atoms(exprs: impl IntoIterator<Item = Expr>) -> (Vec<Symbol>, Vec<Expr>) {
    let mut seen = rustc_hash::FxHashSet::default();
    let (mut syms, mut trig) = (Vec::new(), Vec::new());
    let mut stack: Vec<Expr> = exprs.into_iter().collect();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match &*e.node() {
            Node::Num(_) => {}
            Node::Sym(s) => syms.push(*s),
            Node::Add(_, ts) | Node::Mul(_, ts) => stack.extend(ts.iter().map(|(t, _)| *t)),
            Node::Fun(Func::Sin | Func::Cos, args) => {
                if !trig.contains(&args[0]) {
                    trig.push(args[0]);
                }
            }
            Node::Fun(_, args) => stack.extend(args.iter().copied()),
        }
    }
    syms.sort_by_key(|s| s.name());
    syms.dedup();
    trig.sort_by_key(|e| e.to_string());
    (syms, trig)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    #[test]
    fn symbols_and_angles() {
        let (syms, trig) = exact_atoms([parse("a*cos(q) + sin(alpha)*b + sin(q)").unwrap()]);
        assert_eq!(
            syms.iter()
                .map(|s| s.name().to_string())
                .collect::<Vec<_>>(),
            ["a", "b"]
        );
        assert_eq!(
            trig.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
            ["alpha", "q"]
        );
    }
}
