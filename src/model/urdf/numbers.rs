//! The exact numbers and rotations of a URDF: decimals as written, right angles exact, the
//! rotation of roll-pitch-yaw angles, and a rotation that takes the z axis to a joint's axis.

use crate::expr::{Expr, Rational};
use crate::spatial::{mat_mul, M3, V3};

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

fn num(k: i64) -> Expr {
    Expr::int(k)
}

/// R = Rz(yaw)·Ry(pitch)·Rx(roll), URDF's fixed-axis roll-pitch-yaw.
pub fn rpy_rotation(roll: Expr, pitch: Expr, yaw: Expr) -> M3<Expr> {
    let (cr, sr) = (roll.cos(), roll.sin());
    let (cp, sp) = (pitch.cos(), pitch.sin());
    let (cy, sy) = (yaw.cos(), yaw.sin());
    let (o, z) = (num(1), num(0));
    let rx = [[o, z, z], [z, cr, -sr], [z, sr, cr]];
    let ry = [[cp, z, sp], [z, o, z], [-sp, z, cp]];
    let rz = [[cy, -sy, z], [sy, cy, z], [z, z, o]];
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

/// The unit vector along `raw` (exact: a square root only when |raw|² is not 1); `None` for
/// the zero vector.
pub fn unit(raw: &[Rational; 3]) -> Option<V3<Expr>> {
    let n2 = raw
        .iter()
        .fold(Rational::int(0), |acc, x| acc.add(&x.mul(x)));
    if n2.is_zero() {
        return None;
    }
    let e = raw.clone().map(Expr::num);
    if n2.is_one() {
        return Some(e);
    }
    let k = Expr::num(n2).sqrt().recip();
    Some(e.map(|x| x * k))
}

/// A rotation R whose third column is the unit vector `a` (so R·Rot_z(q)·Rᵀ turns about `a`):
/// the smallest rotation from z to `a`, entries rational in `a`; a half turn about x when `a` is −z.
/// `raw` is `a` before normalising, to tell the axis cases exactly.
pub fn z_to_axis(a: &V3<Expr>, raw: &[Rational; 3]) -> M3<Expr> {
    let (o, z) = (num(1), num(0));
    if raw[0].is_zero() && raw[1].is_zero() {
        return if raw[2].is_negative() {
            [[o, z, z], [z, -o, z], [z, z, -o]]
        } else {
            [[o, z, z], [z, o, z], [z, z, o]]
        };
    }
    let [x, y, c] = *a;
    let k = (o + c).recip();
    let xy = x * y * k;
    [
        [o - x * x * k, -xy, x],
        [-xy, o - y * y * k, y],
        [-x, -y, c],
    ]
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

    #[test]
    fn the_axis_rotation_takes_z_to_the_axis_and_is_a_rotation() {
        for raw in [
            [0, 1, 0],
            [-1, 0, 0],
            [0, 0, -1],
            [1, 2, 2],
            [3, -4, 0],
            [1, 1, -1],
        ] {
            let raw = raw.map(Rational::int);
            let a = unit(&raw).unwrap();
            let r = z_to_axis(&a, &raw);
            let v = |e: Expr| crate::expr::constant_value(e).unwrap();
            for i in 0..3 {
                assert!((v(r[i][2]) - v(a[i])).abs() < 1e-15);
                for j in 0..3 {
                    let dot: f64 = (0..3).map(|k| v(r[k][i]) * v(r[k][j])).sum();
                    assert!((dot - f64::from(u8::from(i == j))).abs() < 1e-14, "{raw:?}");
                }
            }
            let det = v(r[0][0]) * (v(r[1][1]) * v(r[2][2]) - v(r[1][2]) * v(r[2][1]))
                - v(r[0][1]) * (v(r[1][0]) * v(r[2][2]) - v(r[1][2]) * v(r[2][0]))
                + v(r[0][2]) * (v(r[1][0]) * v(r[2][1]) - v(r[1][1]) * v(r[2][0]));
            assert!((det - 1.0).abs() < 1e-14);
        }
    }
}
