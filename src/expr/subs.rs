//! Substitution of symbols by expressions, rebuilt through the canonical constructors.

use super::node::{Expr, Node, Symbol};
use rustc_hash::FxHashMap;

/// Replaces symbols; reuse it for many expressions under the same substitution.
pub struct Substitution {
    map: FxHashMap<Symbol, Expr>,
    memo: FxHashMap<Expr, Expr>,
}

impl Substitution {
    pub fn new(map: FxHashMap<Symbol, Expr>) -> Self {
        Substitution {
            map,
            memo: FxHashMap::default(),
        }
    }

    pub fn apply(&mut self, e: Expr) -> Expr {
        if let Some(&r) = self.memo.get(&e) {
            return r;
        }
        let r = match &*e.node() {
            Node::Num(_) => e,
            Node::Sym(s) => self.map.get(s).copied().unwrap_or(e),
            Node::Add(c, ts) => {
                let terms: Vec<_> = ts
                    .iter()
                    .map(|(t, k)| (self.apply(*t), k.clone()))
                    .collect();
                Expr::linear(
                    terms
                        .into_iter()
                        .chain([(Expr::num(c.clone()), crate::expr::Rational::ONE)]),
                )
            }
            Node::Mul(c, fs) => {
                let factors: Vec<_> = fs
                    .iter()
                    .map(|(b, k)| self.apply(*b).pow(k.clone()))
                    .collect();
                Expr::mul_all(factors).scale(c)
            }
            Node::Fun(f, args) => {
                let a: Vec<_> = args.iter().map(|x| self.apply(*x)).collect();
                Expr::apply(*f, &a)
            }
        };
        self.memo.insert(e, r);
        r
    }
}

/// e with the symbols of `map` replaced.
pub fn subs(e: Expr, map: &[(Symbol, Expr)]) -> Expr {
    Substitution::new(map.iter().copied().collect()).apply(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    #[test]
    fn folds_after_substituting() {
        let e = parse("a*sin(q) + cos(q)^2").unwrap();
        let r = subs(e, &[(Symbol::new("q"), parse("pi/2").unwrap())]);
        assert_eq!(r.to_string(), "a");
        let r = subs(
            parse("x*y").unwrap(),
            &[(Symbol::new("x"), parse("y + 1").unwrap())],
        );
        assert_eq!(r.to_string(), "y*(y + 1)");
    }
}
