//! The exact numbers of a URDF: decimals as written, angles near a multiple of π/2 exactly that.

use crate::expr::{Expr, Rational};

/// The written decimal, exactly; `None` when it is not a finite decimal number.
pub fn decimal(text: &str) -> Option<Rational> {
    let t = text.trim();
    // Rational::parse_decimal takes digits, one point and an exponent; no `inf`, `nan` or `0x`.
    if t.is_empty() || t.len() > 400 {
        return None;
    }
    Rational::parse_decimal(t)
}

/// The angle `r` as an expression: k·π/2 when it is within `snap` of that multiple (and the
/// distance, to report the wide snaps), else the exact constant.
pub fn angle(r: &Rational, snap: f64) -> (Expr, Option<(i64, f64)>) {
    let v = r.to_f64();
    let k = (v / std::f64::consts::FRAC_PI_2).round();
    if v.abs() < 1e6 {
        let off = (v - k * std::f64::consts::FRAC_PI_2).abs();
        if off <= snap {
            let k = k as i64;
            let e = if k == 0 {
                Expr::zero()
            } else {
                Expr::pi().scale(&Rational::new(k, 2))
            };
            return (e, Some((k, off)));
        }
    }
    (Expr::num(r.clone()), None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::to_text;

    #[test]
    fn right_angles_are_exact_and_others_stay_constants() {
        let half_pi = decimal("1.57079632679").unwrap();
        assert_eq!(to_text(angle(&half_pi, 1e-9).0), "pi/2");
        assert_eq!(
            to_text(angle(&decimal("-3.14159265359").unwrap(), 1e-9).0),
            "-pi"
        );
        assert_eq!(to_text(angle(&decimal("0.3").unwrap(), 1e-9).0), "0.3");
        assert_eq!(
            to_text(angle(&decimal("1.5707").unwrap(), 1e-9).0),
            "1.5707"
        );
        assert_eq!(to_text(angle(&decimal("1.5707").unwrap(), 1e-3).0), "pi/2");
        assert!(decimal("nan").is_none() && decimal("inf").is_none() && decimal("1..2").is_none());
    }
}
