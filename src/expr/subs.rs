//! Substitution of symbols by expressions, rebuilt through the canonical constructors.

use super::node::{Expr, Node, Symbol};
use rustc_hash::FxHashMap;

/// Replaces symbols; reuse it for many expressions under the same substitution.
pub struct Substitution {
    map: FxHashMap<Symbol, Expr>,
    memo: FxHashMap<Expr, Expr>,
    /// Whether a replacement is itself substituted (each once, through the memo).
    recursive: bool,
}

impl Substitution {
    pub fn new(map: FxHashMap<Symbol, Expr>) -> Self {
        Substitution {
            map,
            memo: FxHashMap::default(),
            recursive: false,
        }
    }

    /// A substitution whose replacements may hold symbols of the map themselves (no cycles).
    pub fn recursive(map: FxHashMap<Symbol, Expr>) -> Self {
        Substitution {
            recursive: true,
            ..Substitution::new(map)
        }
    }

    pub fn apply(&mut self, e: Expr) -> Expr {
        if let Some(&r) = self.memo.get(&e) {
            return r;
        }
        let r = match &*e.node() {
            Node::Num(_) => e,
            Node::Sym(s) => match self.map.get(s).copied() {
                Some(r) if self.recursive => self.apply(r),
                Some(r) => r,
                None => e,
            },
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

    #[test]
    fn a_recursive_substitution_replaces_inside_replacements() {
        let map: FxHashMap<Symbol, Expr> = [
            (Symbol::new("u"), parse("v + x").unwrap()),
            (Symbol::new("v"), parse("y - x").unwrap()),
        ]
        .into_iter()
        .collect();
        let e = parse("u*u + v").unwrap();
        assert_eq!(
            Substitution::recursive(map.clone()).apply(e).to_string(),
            "-x + y + y^2"
        );
        assert_eq!(
            Substitution::new(map).apply(e).to_string(),
            "(v + x)^2 - x + y"
        );
    }
}
