//! f64 evaluation of expressions, memoised over the DAG.

use super::node::{Expr, Func, Node, Symbol};
use rustc_hash::FxHashMap;

/// A symbol had no value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("symbol `{0}` has no value")]
pub struct Unbound(pub String);

/// Evaluates expressions under one assignment of the symbols; `pi` is π.
pub struct Evaluator {
    values: FxHashMap<Symbol, f64>,
    memo: FxHashMap<Expr, f64>,
}

impl Evaluator {
    pub fn new(values: impl IntoIterator<Item = (Symbol, f64)>) -> Self {
        let mut values: FxHashMap<Symbol, f64> = values.into_iter().collect();
        values.insert(Symbol::new("pi"), std::f64::consts::PI);
        Evaluator {
            values,
            memo: FxHashMap::default(),
        }
    }

    pub fn eval(&mut self, e: Expr) -> Result<f64, Unbound> {
        if let Some(&v) = self.memo.get(&e) {
            return Ok(v);
        }
        let v = match &*e.node() {
            Node::Num(r) => r.to_f64(),
            Node::Sym(s) => *self
                .values
                .get(s)
                .ok_or_else(|| Unbound(s.name().to_string()))?,
            Node::Add(c, ts) => {
                let mut acc = c.to_f64();
                for (t, k) in ts.iter() {
                    acc += k.to_f64() * self.eval(*t)?;
                }
                acc
            }
            Node::Mul(c, fs) => {
                let mut acc = c.to_f64();
                for (b, k) in fs.iter() {
                    let x = self.eval(*b)?;
                    acc *= match k.as_i64() {
                        Some(n) if (i32::MIN as i64..=i32::MAX as i64).contains(&n) => {
                            x.powi(n as i32)
                        }
                        _ => x.powf(k.to_f64()),
                    };
                }
                acc
            }
            Node::Fun(f, args) => {
                let a = self.eval(args[0])?;
                match f {
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Atan => a.atan(),
                    Func::Sign => {
                        if a > 0.0 {
                            1.0
                        } else if a < 0.0 {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                    Func::Atan2 => a.atan2(self.eval(args[1])?),
                }
            }
        };
        self.memo.insert(e, v);
        Ok(v)
    }
}

/// The finite value of an expression without symbols (`None` with a symbol, or for inf or NaN).
pub fn constant_value(e: Expr) -> Option<f64> {
    Evaluator::new([]).eval(e).ok().filter(|x| x.is_finite())
}

/// Whether `e` is a number (no symbols) whose value is beyond f64's range (`1e300*1e300`): exact,
/// but no value the derivations or the generated code could compute with.
pub fn beyond_f64(e: Expr) -> bool {
    Evaluator::new([]).eval(e).is_ok_and(|x| !x.is_finite())
}

/// The symbols of an expression, sorted by name.
pub fn free_symbols(exprs: impl IntoIterator<Item = Expr>) -> Vec<Symbol> {
    let mut seen = rustc_hash::FxHashSet::default();
    let mut out = rustc_hash::FxHashSet::default();
    let mut stack: Vec<Expr> = exprs.into_iter().collect();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match &*e.node() {
            Node::Num(_) => {}
            Node::Sym(s) => {
                if &*s.name() != "pi" {
                    out.insert(*s);
                }
            }
            Node::Add(_, ts) | Node::Mul(_, ts) => stack.extend(ts.iter().map(|(t, _)| *t)),
            Node::Fun(_, args) => stack.extend(args.iter().copied()),
        }
    }
    let mut v: Vec<Symbol> = out.into_iter().collect();
    v.sort_by_key(|s| s.name());
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    #[test]
    fn evaluates_and_reports_unbound() {
        let e = parse("x^2*sin(pi/6 + y) + sqrt(4) - atan2(1, 1)").unwrap();
        let mut ev = Evaluator::new([(Symbol::new("x"), 3.0), (Symbol::new("y"), 0.0)]);
        let want = 9.0 * (std::f64::consts::PI / 6.0).sin() + 2.0 - std::f64::consts::FRAC_PI_4;
        assert!((ev.eval(e).unwrap() - want).abs() < 1e-12);
        let mut ev = Evaluator::new([]);
        assert_eq!(ev.eval(e).unwrap_err(), Unbound("x".into()));
        let names: Vec<_> = free_symbols([e])
            .iter()
            .map(|s| s.name().to_string())
            .collect();
        assert_eq!(names, ["x", "y"]);
    }
}
