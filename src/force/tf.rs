//! Transfer functions as products of polynomial factors in s with expression coefficients: block
//! composition cancels equal factors (such as a compensator's denominator against the
//! controller's numerator), and a loop is evaluated at s = jω for its crossover and phase.

use super::ForceError;
use crate::expr::{Evaluator, Expr, Normalizer, Symbol};

/// A polynomial in s, coefficients in ascending powers, each in normal form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SPoly(pub Vec<Expr>);

impl SPoly {
    pub fn new(coefficients: Vec<Expr>) -> SPoly {
        let mut n = Normalizer::new();
        let mut c: Vec<Expr> = coefficients.into_iter().map(|e| n.normalize(e)).collect();
        while c.len() > 1 && c.last().is_some_and(|e| e.is_zero()) {
            c.pop();
        }
        if c.is_empty() {
            c.push(Expr::zero());
        }
        SPoly(c)
    }
    /// The polynomial s.
    pub fn s() -> SPoly {
        SPoly(vec![Expr::zero(), Expr::one()])
    }
    pub fn expr(&self, s: Expr) -> Expr {
        Expr::add_all(
            self.0
                .iter()
                .enumerate()
                .map(|(k, c)| *c * s.powi(k as i64))
                .collect::<Vec<_>>(),
        )
    }
    fn mul(&self, o: &SPoly) -> SPoly {
        let mut c = vec![Expr::zero(); self.0.len() + o.0.len() - 1];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in o.0.iter().enumerate() {
                c[i + j] += *a * *b;
            }
        }
        SPoly::new(c)
    }
    fn add(&self, o: &SPoly) -> SPoly {
        let n = self.0.len().max(o.0.len());
        let at = |p: &SPoly, k: usize| p.0.get(k).copied().unwrap_or(Expr::zero());
        SPoly::new((0..n).map(|k| at(self, k) + at(o, k)).collect())
    }
}

/// gain · Π num / Π den.
#[derive(Clone, Debug)]
pub struct Tf {
    pub num: Vec<SPoly>,
    pub den: Vec<SPoly>,
}

impl Tf {
    pub fn new(num: Vec<SPoly>, den: Vec<SPoly>) -> Tf {
        Tf { num, den }.cancelled()
    }
    /// A constant.
    pub fn gain(k: Expr) -> Tf {
        Tf::new(vec![SPoly::new(vec![k])], Vec::new())
    }

    /// Series connection, cancelling equal factors of numerator and denominator.
    pub fn then(&self, o: &Tf) -> Tf {
        let mut num = self.num.clone();
        num.extend(o.num.iter().cloned());
        let mut den = self.den.clone();
        den.extend(o.den.iter().cloned());
        Tf::new(num, den)
    }

    fn cancelled(mut self) -> Tf {
        let mut i = 0;
        while i < self.num.len() {
            if let Some(j) = self.den.iter().position(|d| *d == self.num[i]) {
                self.den.remove(j);
                self.num.remove(i);
            } else {
                i += 1;
            }
        }
        // Constant factors merge into one leading gain.
        let (consts, mut rest): (Vec<SPoly>, Vec<SPoly>) =
            self.num.into_iter().partition(|p| p.0.len() == 1);
        let gain = Expr::mul_all(consts.iter().map(|p| p.0[0]).collect::<Vec<_>>());
        if !gain.is_one() || rest.is_empty() {
            rest.insert(0, SPoly::new(vec![gain]));
        }
        Tf {
            num: rest,
            den: self.den,
        }
    }

    fn product(ps: &[SPoly]) -> SPoly {
        ps.iter()
            .fold(SPoly(vec![Expr::one()]), |acc, p| acc.mul(p))
    }

    /// The closed loop L/(1 + L) with unit feedback.
    pub fn closed_loop(&self) -> Tf {
        let n = Self::product(&self.num);
        let d = Self::product(&self.den);
        Tf::new(vec![n.clone()], vec![d.add(&n)])
    }

    /// The expanded rational expression in s.
    pub fn expr(&self, s: Expr) -> Expr {
        Self::product(&self.num).expr(s) / Self::product(&self.den).expr(s)
    }
    pub fn numerator(&self) -> Expr {
        Self::product(&self.num).expr(Expr::sym("s"))
    }
    pub fn denominator(&self) -> Expr {
        Self::product(&self.den).expr(Expr::sym("s"))
    }

    /// Substitutes values for the coefficients' symbols.
    pub fn subs(&self, map: &[(Symbol, Expr)]) -> Tf {
        let f = |ps: &[SPoly]| {
            ps.iter()
                .map(|p| SPoly::new(p.0.iter().map(|c| crate::expr::subs(*c, map)).collect()))
                .collect()
        };
        Tf::new(f(&self.num), f(&self.den))
    }

    /// L(jω) as (magnitude, phase in radians), the phase summed factor by factor so that it is
    /// continuous (no wrap at ±π). The coefficients must be numbers.
    pub fn frequency_response(&self, omega: f64) -> Result<(f64, f64), ForceError> {
        let mut ev = Evaluator::new([]);
        let mut at = |p: &SPoly| -> Result<(f64, f64), ForceError> {
            // Horner at jω: (re, im).
            let (mut re, mut im) = (0.0, 0.0);
            for c in p.0.iter().rev() {
                let c = ev.eval(*c).map_err(|u| ForceError::Symbolic(u.0))?;
                let (r, i) = (re * 0.0 - im * omega, re * omega + im * 0.0);
                re = r + c;
                im = i;
            }
            Ok((re.hypot(im), im.atan2(re)))
        };
        let (mut mag, mut phase) = (1.0, 0.0);
        for p in &self.num {
            let (m, a) = at(p)?;
            mag *= m;
            phase += a;
        }
        for p in &self.den {
            let (m, a) = at(p)?;
            mag /= m;
            phase -= a;
        }
        Ok((mag, phase))
    }

    /// The gain crossover frequency (|L(jω)| = 1) between `lo` and `hi`, by bisection on log ω
    /// from a scan; `None` when |L| does not cross 1 there.
    pub fn crossover(&self, lo: f64, hi: f64) -> Result<Option<f64>, ForceError> {
        let steps = 2000;
        let w = |k: usize| lo * (hi / lo).powf(k as f64 / steps as f64);
        let mut prev = (w(0), self.frequency_response(w(0))?.0 - 1.0);
        for k in 1..=steps {
            let x = w(k);
            let f = self.frequency_response(x)?.0 - 1.0;
            if prev.1 > 0.0 && f <= 0.0 {
                let (mut a, mut b) = (prev.0, x);
                for _ in 0..200 {
                    let m = (a * b).sqrt();
                    if self.frequency_response(m)?.0 - 1.0 > 0.0 {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return Ok(Some((a * b).sqrt()));
            }
            prev = (x, f);
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    fn p(cs: &[&str]) -> SPoly {
        SPoly::new(cs.iter().map(|c| parse(c).unwrap()).collect())
    }

    #[test]
    fn equal_factors_cancel_and_the_response_is_exact() {
        let pid = Tf::new(vec![p(&["KI", "KP", "KD"])], vec![SPoly::s()]);
        let comp = Tf::new(vec![p(&["1"])], vec![p(&["KI", "KP", "KD"])]);
        let l = pid.then(&comp);
        assert_eq!(l.num.len(), 1);
        assert_eq!(l.den, vec![SPoly::s()]);
        assert_eq!(l.expr(Expr::sym("s")).to_string(), "1/s");
        // 10/(s(s + 1)) at ω = 1: |L| = 10/√2, phase −135°.
        let g = Tf::new(vec![p(&["10"])], vec![SPoly::s(), p(&["1", "1"])]);
        let (m, ph) = g.frequency_response(1.0).unwrap();
        assert!((m - 10.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((ph.to_degrees() + 135.0).abs() < 1e-12);
        // Crossover of 10/(s(s+1)): ω⁴ + ω² = 100.
        let wc = g.crossover(1e-3, 1e3).unwrap().unwrap();
        assert!((wc.powi(4) + wc * wc - 100.0).abs() < 1e-9);
        let cl = g.closed_loop();
        assert_eq!(cl.denominator().to_string(), normal("10 + s + s^2"));
    }

    fn normal(s: &str) -> String {
        crate::expr::normal_form(parse(s).unwrap()).to_string()
    }
}
