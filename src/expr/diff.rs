//! Partial derivatives ∂e/∂x, memoised over the DAG so shared subexpressions are differentiated once.

use super::node::{Expr, Func, Node, Symbol};
use super::rational::Rational;
use rustc_hash::FxHashMap;

/// Differentiates with respect to one symbol; reuse it for many expressions in the same variable.
pub struct Derivative {
    var: Symbol,
    memo: FxHashMap<Expr, Expr>,
}

impl Derivative {
    pub fn new(var: Symbol) -> Self {
        Derivative {
            var,
            memo: FxHashMap::default(),
        }
    }

    pub fn of(&mut self, e: Expr) -> Expr {
        if let Some(&d) = self.memo.get(&e) {
            return d;
        }
        let d = match &*e.node() {
            Node::Num(_) => Expr::zero(),
            Node::Sym(s) => Expr::int(i64::from(*s == self.var)),
            Node::Add(_, ts) => Expr::linear(
                ts.iter()
                    .map(|(t, k)| (self.of(*t), k.clone()))
                    .collect::<Vec<_>>(),
            ),
            Node::Mul(_, fs) => {
                // d(c·Π bᵢ^kᵢ) = Σ kᵢ · e · bᵢ⁻¹ · dbᵢ; the canonical Mul folds bᵢ^(kᵢ-1).
                let mut parts = Vec::new();
                for (b, k) in fs.iter() {
                    let db = self.of(*b);
                    if !db.is_zero() {
                        parts.push((Expr::mul_all([e, b.recip(), db]), k.clone()));
                    }
                }
                Expr::linear(parts)
            }
            Node::Fun(f, args) => self.function(*f, args),
        };
        self.memo.insert(e, d);
        d
    }

    fn function(&mut self, f: Func, args: &[Expr]) -> Expr {
        let u = args[0];
        let du = self.of(u);
        match f {
            Func::Sin => u.cos() * du,
            Func::Cos => -(u.sin() * du),
            Func::Tan => (Expr::one() + u.tan().powi(2)) * du,
            Func::Atan => du / (Expr::one() + u.powi(2)),
            Func::Sign => Expr::zero(),
            Func::Atan2 => {
                let (y, x) = (args[0], args[1]);
                let dx = self.of(x);
                let num = Expr::linear([(x * du, Rational::ONE), (y * dx, Rational::MINUS_ONE)]);
                num / (x.powi(2) + y.powi(2))
            }
        }
    }
}

/// ∂e/∂x.
pub fn diff(e: Expr, x: Symbol) -> Expr {
    Derivative::new(x).of(e)
}

/// The Jacobian ∂f_i/∂x_k as rows (one per f_i), each variable's derivatives sharing one memo
/// over the DAG.
pub fn jacobian(f: &[Expr], vars: &[Symbol]) -> Vec<Vec<Expr>> {
    let columns: Vec<Vec<Expr>> = vars
        .iter()
        .map(|v| {
            let mut d = Derivative::new(*v);
            f.iter().map(|e| d.of(*e)).collect()
        })
        .collect();
    (0..f.len())
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    fn d(s: &str, x: &str) -> String {
        diff(parse(s).unwrap(), Symbol::new(x)).to_string()
    }

    #[test]
    fn rules() {
        assert_eq!(d("x^3 + 2*x*y", "x"), "3*x^2 + 2*y");
        assert_eq!(
            d("sin(x)*cos(x)", "x"),
            parse("cos(x)^2 - sin(x)^2").unwrap().to_string()
        );
        assert_eq!(d("sqrt(x)", "x"), "1/(2*sqrt(x))");
        assert_eq!(d("atan(x)", "x"), "1/(x^2 + 1)");
        assert_eq!(d("sign(x)", "x"), "0");
        assert_eq!(d("y", "x"), "0");
        assert_eq!(d("atan2(y, x)", "x"), "-y/(x^2 + y^2)");
    }
}
