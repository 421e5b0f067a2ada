//! Exact evaluation to a rational at a point: symbols get rational values and every sin/cos
//! argument gets a rational point (cos, sin) on the unit circle, so that sin² + cos² = 1 holds
//! exactly. Used to sample matrices exactly when looking for linear dependencies.

use super::node::{Expr, Func, Node, Symbol};
use super::rational::Rational;
use rustc_hash::FxHashMap;

/// Values for an exact evaluation.
#[derive(Clone, Debug, Default)]
pub struct ExactPoint {
    pub symbols: FxHashMap<Symbol, Rational>,
    /// sin/cos argument → (cos, sin).
    pub trig: FxHashMap<Expr, (Rational, Rational)>,
}

/// Why an expression has no exact rational value at the point.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotExact {
    #[error("symbol `{0}` has no value")]
    Symbol(String),
    #[error("`{0}` has no rational value")]
    Atom(String),
    #[error("division by zero")]
    DivisionByZero,
}

/// The rational point (cos, sin) = ((1 − t²)/(1 + t²), 2t/(1 + t²)) on the unit circle.
pub fn circle_point(t: &Rational) -> (Rational, Rational) {
    let t2 = t.mul(t);
    let den = Rational::ONE.add(&t2);
    let c = Rational::ONE.sub(&t2).div(&den).expect("1 + t² > 0");
    let s = t.mul(&Rational::int(2)).div(&den).expect("1 + t² > 0");
    (c, s)
}

/// Evaluates expressions exactly at one point, memoised over the DAG.
pub struct ExactEvaluator<'a> {
    point: &'a ExactPoint,
    memo: FxHashMap<Expr, Rational>,
}

impl<'a> ExactEvaluator<'a> {
    pub fn new(point: &'a ExactPoint) -> Self {
        ExactEvaluator {
            point,
            memo: FxHashMap::default(),
        }
    }

    pub fn eval(&mut self, e: Expr) -> Result<Rational, NotExact> {
        if let Some(v) = self.memo.get(&e) {
            return Ok(v.clone());
        }
        let v = match &*e.node() {
            Node::Num(r) => r.clone(),
            Node::Sym(s) => self
                .point
                .symbols
                .get(s)
                .cloned()
                .ok_or_else(|| NotExact::Symbol(s.name().to_string()))?,
            Node::Add(c, ts) => {
                let mut acc = c.clone();
                for (t, k) in ts.iter() {
                    acc = acc.add(&k.mul(&self.eval(*t)?));
                }
                acc
            }
            Node::Mul(c, fs) => {
                let mut acc = c.clone();
                for (b, k) in fs.iter() {
                    let n = k.as_i64().ok_or_else(|| NotExact::Atom(e.to_string()))?;
                    let x = self.eval(*b)?;
                    acc = acc.mul(&x.powi(n).ok_or(NotExact::DivisionByZero)?);
                }
                acc
            }
            Node::Fun(f @ (Func::Sin | Func::Cos), args) => {
                let (c, s) = self
                    .point
                    .trig
                    .get(&args[0])
                    .ok_or_else(|| NotExact::Atom(e.to_string()))?;
                if *f == Func::Sin {
                    s.clone()
                } else {
                    c.clone()
                }
            }
            Node::Fun(Func::Sign, args) => {
                let x = self.eval(args[0])?;
                Rational::int(if x.is_zero() {
                    0
                } else if x.is_negative() {
                    -1
                } else {
                    1
                })
            }
            Node::Fun(..) => return Err(NotExact::Atom(e.to_string())),
        };
        self.memo.insert(e, v.clone());
        Ok(v)
    }
}

/// The atoms an exact point must give values to: plain symbols (`pi` too, as a constant like any
/// other: it is transcendental, so a random value is a generic one), and the arguments of
/// sin and cos. Both sorted by printed name, for determinism.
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
    fn pythagoras_holds_exactly() {
        let mut p = ExactPoint::default();
        p.trig
            .insert(Expr::sym("q"), circle_point(&Rational::new(2, 7)));
        p.symbols.insert(Symbol::new("a"), Rational::new(3, 5));
        let mut ev = ExactEvaluator::new(&p);
        assert_eq!(
            ev.eval(parse("sin(q)^2 + cos(q)^2").unwrap()),
            Ok(Rational::ONE)
        );
        assert_eq!(ev.eval(parse("a^2/a").unwrap()), Ok(Rational::new(3, 5)));
        assert!(ev.eval(parse("sqrt(a)").unwrap()).is_err());
        assert_eq!(
            ev.eval(parse("b").unwrap()),
            Err(NotExact::Symbol("b".into()))
        );
        let (syms, trig) = exact_atoms([parse("a*cos(q) + sin(alpha)*b").unwrap()]);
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
