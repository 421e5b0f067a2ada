//! Joints given by an origin and an axis (a URDF joint, a TOML joint with `origin` and `axis`):
//! the rotation of roll-pitch-yaw angles, the unit axis, a rotation taking z to the axis, and the
//! model's fixed transforms around the joint's motion. Exact: entries are expressions.

use crate::expr::{constant_value, Expr};
use crate::spatial::{identity3, mat_mul, transpose, Transform, M3, V3};

/// R = Rz(yaw)·Ry(pitch)·Rx(roll): URDF's fixed-axis roll, pitch and yaw.
pub fn rpy_rotation(roll: Expr, pitch: Expr, yaw: Expr) -> M3<Expr> {
    let (cr, sr) = (roll.cos(), roll.sin());
    let (cp, sp) = (pitch.cos(), pitch.sin());
    let (cy, sy) = (yaw.cos(), yaw.sin());
    let (o, z) = (Expr::one(), Expr::zero());
    let rx = [[o, z, z], [z, cr, -sr], [z, sr, cr]];
    let ry = [[cp, z, sp], [z, o, z], [-sp, z, cp]];
    let rz = [[cy, -sy, z], [sy, cy, z], [z, z, o]];
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

/// The unit vector along `v` (a square root only when |v|² is not exactly 1); `None` for the
/// zero vector or one whose length is not a number.
pub fn unit(v: &V3<Expr>) -> Option<V3<Expr>> {
    let n2 = Expr::add_all(v.iter().map(|x| x.powi(2)).collect::<Vec<_>>());
    if !constant_value(n2).is_some_and(|n| n > 0.0) {
        return None;
    }
    if n2.is_one() {
        return Some(*v);
    }
    let k = n2.sqrt().recip();
    Some(v.map(|x| x * k))
}

/// A rotation R whose third column is the unit vector `a`, so that R·Rot_z(q)·Rᵀ turns about
/// `a`: the smallest rotation from z to `a`, its entries rational in `a`; a half turn about x
/// when `a` is −z. `a`'s entries are constants.
pub fn z_to_axis(a: &V3<Expr>) -> M3<Expr> {
    let (o, z) = (Expr::one(), Expr::zero());
    let [x, y, c] = *a;
    if x.is_zero() && y.is_zero() {
        return if constant_value(c).is_some_and(|c| c < 0.0) {
            [[o, z, z], [z, -o, z], [z, z, -o]]
        } else {
            identity3()
        };
    }
    let k = (o + c).recip();
    let xy = x * y * k;
    [
        [o - x * x * k, -xy, x],
        [-xy, o - y * y * k, y],
        [-x, -y, c],
    ]
}

/// The model's transforms of a joint at `origin` (parent link frame → the child link frame at
/// q = 0) moving about or along `axis_frame`'s z axis (a joint offset is the joint's own,
/// `Joint::offset`): `before` = origin · axis_frame, `after` = axis_frameᵀ, so that the link frame
/// is the child link's own frame.
pub fn joint_frames(
    origin: &Transform<Expr>,
    axis_frame: &M3<Expr>,
) -> (Transform<Expr>, Transform<Expr>) {
    let axis = Transform {
        rot: *axis_frame,
        pos: [Expr::zero(); 3],
    };
    let before = origin.then(&axis);
    let after = Transform {
        rot: transpose(axis_frame),
        pos: [Expr::zero(); 3],
    };
    (before, after)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_axis_rotation_takes_z_to_the_axis_and_is_a_rotation() {
        for raw in [
            [0, 1, 0],
            [-1, 0, 0],
            [0, 0, -1],
            [0, 0, 2],
            [1, 2, 2],
            [3, -4, 0],
            [1, 1, -1],
        ] {
            let a = unit(&raw.map(Expr::int)).unwrap();
            let r = z_to_axis(&a);
            let v = |e: Expr| constant_value(e).unwrap();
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
        assert!(unit(&[0, 0, 0].map(Expr::int)).is_none());
        assert!(unit(&[Expr::sym("x"), Expr::zero(), Expr::zero()]).is_none());
    }

    #[test]
    fn axis_entries_stay_exact() {
        // (0, 1, 0): a quarter turn about x, exactly.
        let r = z_to_axis(&unit(&[0, 1, 0].map(Expr::int)).unwrap());
        let text: Vec<String> = r.iter().flatten().map(|e| e.to_string()).collect();
        assert_eq!(text, ["1", "0", "0", "0", "0", "1", "0", "-1", "0"]);
    }
}
