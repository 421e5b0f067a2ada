//! Force controllers designed from a bandwidth ω_b (the seed's Exercises 2.3 and 2.4), on a
//! rigid surface where the force loop's plant G_f(s) ≈ 1:
//!
//! - explicit: R_f(s) = k_if/s, L_f = k_if/s, so k_if = ω_b;
//! - implicit, closed around a position PID R(s) = (K_D s² + K_P s + K_I)/s with the partial
//!   compensator C(s) = 1/(K_D s² + K_P s + K_I) and a force PI R_f(s) = k_pf + k_if/s:
//!   L_f = R_f C R = (k_pf s + k_if)/s², whose high-frequency approximation k_pf/s gives
//!   k_pf = ω_b, and the zero at k_if/k_pf = r (the zero ratio) gives k_if = r ω_b.
//!
//! The designed loop's actual crossover and phase margin are computed, to show how close the
//! approximation is.

use super::tf::{SPoly, Tf};
use super::ForceError;
use crate::expr::{Expr, Rational, Symbol};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    Explicit,
    Implicit { zero_ratio: f64 },
}

#[derive(Clone, Debug)]
pub struct Design {
    pub scheme: Scheme,
    pub bandwidth: f64,
    /// The blocks by name (`R`, `C`, `R_f`, `L_f`, `F`: the closed loop), symbolic.
    pub blocks: Vec<(&'static str, Tf)>,
    /// The high-frequency approximation of L_f used for the design.
    pub approximation: Tf,
    pub k_pf: f64,
    pub k_if: f64,
    /// The actual gain crossover of the designed loop, rad/s.
    pub crossover: f64,
    /// 180° + ∠L_f(jω_c), degrees.
    pub phase_margin: f64,
    /// L_f with the designed gains (numeric coefficients), for its frequency response.
    pub designed_loop: Tf,
}

fn sym(s: &str) -> Expr {
    Expr::sym(s)
}

fn number(x: f64) -> Result<Expr, ForceError> {
    Rational::from_f64_decimal(x)
        .map(Expr::num)
        .ok_or(ForceError::NotFinite(x))
}

/// Designs the controller for the bandwidth (rad/s).
pub fn design(scheme: Scheme, bandwidth: f64) -> Result<Design, ForceError> {
    if !(bandwidth.is_finite() && bandwidth > 0.0) {
        return Err(ForceError::NotPositive {
            what: "the bandwidth",
            unit: " of rad/s",
            value: bandwidth,
        });
    }
    let s = || SPoly::s();
    let (kpf, kif) = (sym("k_pf"), sym("k_if"));
    let (blocks, approximation, k_pf, k_if) = match scheme {
        Scheme::Explicit => {
            let rf = Tf::new(vec![SPoly::new(vec![kif])], vec![s()]);
            let gf = Tf::gain(Expr::one());
            let l = rf.then(&gf);
            let f = l.closed_loop();
            (
                vec![("R_f", rf), ("L_f", l.clone()), ("F", f)],
                l,
                0.0,
                bandwidth,
            )
        }
        Scheme::Implicit { zero_ratio } => {
            if !(zero_ratio.is_finite() && zero_ratio > 0.0) {
                return Err(ForceError::NotPositive {
                    what: "the zero ratio k_if/k_pf",
                    unit: "",
                    value: zero_ratio,
                });
            }
            let pid = SPoly::new(vec![sym("K_I"), sym("K_P"), sym("K_D")]);
            let r = Tf::new(vec![pid.clone()], vec![s()]);
            let c = Tf::new(vec![SPoly::new(vec![Expr::one()])], vec![pid]);
            let rf = Tf::new(vec![SPoly::new(vec![kif, kpf])], vec![s()]);
            let l = rf.then(&c).then(&r);
            let f = l.closed_loop();
            let approx = Tf::new(vec![SPoly::new(vec![kpf])], vec![s()]);
            (
                vec![("R", r), ("C", c), ("R_f", rf), ("L_f", l), ("F", f)],
                approx,
                bandwidth,
                zero_ratio * bandwidth,
            )
        }
    };
    let gains = [
        (Symbol::new("k_pf"), number(k_pf)?),
        (Symbol::new("k_if"), number(k_if)?),
    ];
    let loop_tf = blocks
        .iter()
        .find(|(n, _)| *n == "L_f")
        .map(|(_, l)| l.subs(&gains))
        .ok_or(ForceError::Design("no loop"))?;
    let crossover = loop_tf
        .crossover(bandwidth * 1e-4, bandwidth * 1e4)?
        .ok_or(ForceError::Design(
            "the designed loop's gain does not cross 1",
        ))?;
    let (_, phase) = loop_tf.frequency_response(crossover)?;
    Ok(Design {
        scheme,
        bandwidth,
        blocks,
        approximation,
        k_pf,
        k_if,
        crossover,
        phase_margin: 180.0 + phase.to_degrees(),
        designed_loop: loop_tf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_seeds_explicit_design() {
        let d = design(Scheme::Explicit, 30.0).unwrap();
        assert_eq!(d.k_if, 30.0);
        assert!((d.crossover - 30.0).abs() < 1e-9);
        assert!((d.phase_margin - 90.0).abs() < 1e-9);
        let l = &d.blocks[1].1;
        assert_eq!(l.expr(Expr::sym("s")).to_string(), "k_if/s");
    }

    #[test]
    fn the_seeds_implicit_design() {
        let d = design(Scheme::Implicit { zero_ratio: 3.0 }, 30.0).unwrap();
        assert_eq!((d.k_pf, d.k_if), (30.0, 90.0));
        let l = &d.blocks[3].1;
        assert!(crate::expr::equivalent(
            l.expr(Expr::sym("s")),
            crate::expr::parse("(k_pf*s + k_if)/s^2").unwrap()
        ));
        // |L(jω)| = 1 ⇔ ω⁴ = k_pf² ω² + k_if²: the closed form, independently.
        let exact = ((900.0 + (810000.0f64 + 4.0 * 8100.0).sqrt()) / 2.0).sqrt();
        assert!((d.crossover - exact).abs() < 1e-9, "{}", d.crossover);
        assert_eq!(format!("{:.2}", d.crossover), "30.15");
        let pm = (exact * 30.0 / 90.0).atan().to_degrees();
        assert!((d.phase_margin - pm).abs() < 1e-9);
        assert!(design(Scheme::Explicit, -1.0).is_err());
        assert!(design(Scheme::Implicit { zero_ratio: 0.0 }, 30.0).is_err());
    }
}
