//! The same robot in frames chosen about its joint axes, for the generated dynamics: Khalil's
//! modified Denavit–Hartenberg frames (z on each joint's axis, x on the common normal to its
//! first child's axis, the origin at the normal's foot), each link's frame its joint's.
//!
//! A joint frame turned about its own axis (or slid along it) commutes with the joint's motion,
//! so the kinematics and dynamics do not change; what changes is the constant transform between
//! two joints: a URDF's generic origin and axis give a full rotation, where the axis frames give
//! Rot_x(α)·Trans_x(a) before the joint's motion and Trans_z(d) after it, and a revolute joint's
//! Rot_z(θ) joins its angle (q + θ, the joint's offset); the twists are written in sines and
//! cosines of their angles (a joint that is not its parent's first child: Rot_x(α)·Rot_y(β)), so
//! that the symbolic engine cancels what cos² + sin² = 1 cancels. The inertial data and the named
//! frames are moved into the new link frames.
//! A revolute leaf, with no child's axis to point at, is turned to put its centre of mass on its
//! x axis: its first moment loses its y component. A table of DH rows gets Khalil's frames too
//! (a standard table's frames are at the links' ends; a modified one's change at the leaf only).
//! Numbers only (the frames come from the geometry's values): `None` for a geometry with symbols,
//! mimic joints or a floating base.

use super::{Inertial, JointType, Robot};
use crate::expr::{constant_value, Expr, Rational};
use crate::spatial::{mat_mul, Transform, M3, V3};
use nalgebra::{Matrix3, Vector3};

/// A rigid transform of numbers: x ↦ r·x + p.
#[derive(Clone, Copy)]
struct Pose {
    r: Matrix3<f64>,
    p: Vector3<f64>,
}

impl Pose {
    fn identity() -> Self {
        Pose {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }
    fn then(&self, o: &Pose) -> Pose {
        Pose {
            r: self.r * o.r,
            p: self.r * o.p + self.p,
        }
    }
    fn inverse(&self) -> Pose {
        let rt = self.r.transpose();
        Pose {
            r: rt,
            p: -(rt * self.p),
        }
    }
    fn about_z(angle: f64, slide: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        Pose {
            r: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            p: Vector3::new(0.0, 0.0, slide),
        }
    }
    fn of(t: &Transform<Expr>) -> Option<Pose> {
        let v = |e: Expr| constant_value(e);
        let mut r = Matrix3::zeros();
        let mut p = Vector3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r[(i, j)] = v(t.rot[i][j])?;
            }
            p[i] = v(t.pos[i])?;
        }
        Some(Pose { r, p })
    }
    #[cfg(test)]
    fn of_numbers(t: &Transform<f64>) -> Pose {
        Pose {
            r: Matrix3::from_fn(|i, j| t.rot[i][j]),
            p: Vector3::from_fn(|i, _| t.pos[i]),
        }
    }
    fn exprs(&self) -> Option<Transform<Expr>> {
        let mut t = Transform::<Expr>::identity();
        for i in 0..3 {
            for j in 0..3 {
                t.rot[i][j] = number(self.r[(i, j)])?;
            }
            t.pos[i] = number(self.p[i])?;
        }
        Some(t)
    }
}

/// A number as an expression, within 10⁻¹² of 0 or ±1 read as that (the rounding of the frames'
/// construction, not the geometry).
fn number(x: f64) -> Option<Expr> {
    const SNAP: f64 = 1e-12;
    for k in [0.0, 1.0, -1.0] {
        if (x - k).abs() < SNAP {
            return Some(Expr::num(Rational::from_f64_decimal(k)?));
        }
    }
    Some(Expr::num(Rational::from_f64_decimal(x)?))
}

/// A rotation written as Rot_x(α)·Rot_y(β)·Rot_z(θ) in the cosines and sines of its angles (exact
/// at multiples of π/2; a first child's joint after its θ joined the angle is Rot_x(α) alone): the
/// symbolic engine knows cos² + sin² = 1, which entries of numbers do not satisfy exactly, so their
/// products cancel in the model's sums (the generic 6R's τ 581 → 515 instructions).
fn trig_rotation(r: &Matrix3<f64>) -> Option<M3<Expr>> {
    let theta = (-r[(0, 1)]).atan2(r[(0, 0)]);
    // r·Rot_z(−θ) has no (0, 1) entry: Rot_x(α)·Rot_y(β).
    let xy = r * Pose::about_z(-theta, 0.0).r;
    let beta = xy[(0, 2)].atan2(xy[(0, 0)]);
    let alpha = xy[(2, 1)].atan2(xy[(1, 1)]);
    let (o, z) = (Expr::one(), Expr::zero());
    let [(ca, sa), (cb, sb), (ct, st)] = [alpha, beta, theta].map(|a| {
        let e = angle(a);
        (e.map(Expr::cos), e.map(Expr::sin))
    });
    let (ca, sa, cb, sb, ct, st) = (ca?, sa?, cb?, sb?, ct?, st?);
    let rx = [[o, z, z], [z, ca, -sa], [z, sa, ca]];
    let ry = [[cb, z, sb], [z, o, z], [-sb, z, cb]];
    let rz = [[ct, -st, z], [st, ct, z], [z, z, o]];
    Some(mat_mul(&rx, &mat_mul(&ry, &rz)))
}

/// An angle as an expression: an exact multiple of π/2 within 10⁻¹² of one (the rounding of the
/// frames' construction), as a URDF's angles are read.
fn angle(a: f64) -> Option<Expr> {
    const SNAP: f64 = 1e-12;
    Some(super::urdf::numbers::angle(&Rational::from_f64_decimal(a)?, SNAP).0)
}

fn vector(v: &V3<Expr>) -> Option<Vector3<f64>> {
    Some(Vector3::new(
        constant_value(v[0])?,
        constant_value(v[1])?,
        constant_value(v[2])?,
    ))
}

fn matrix(m: &M3<Expr>) -> Option<Matrix3<f64>> {
    let mut out = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            out[(i, j)] = constant_value(m[i][j])?;
        }
    }
    Some(out)
}

/// The turn φ about a joint's axis and the slide δ along it that put its frame's x axis on the
/// common normal to the axis of the joint at `child` (that joint's frame before its motion, in
/// this joint's frame after its motion) and its origin at the normal's foot. Axes within some six
/// degrees of parallel keep their origin (δ = 0): their normal's foot runs off as 1/sin of the
/// angle between them, and the lengths with it.
fn normal_to(child: &Pose) -> (f64, f64) {
    const PARALLEL: f64 = 1e-9;
    const SLIDE: f64 = 0.1;
    let z = child.r.column(2).into_owned();
    let o = child.p;
    let normal = Vector3::new(-z[1], z[0], 0.0);
    if normal.norm() > PARALLEL {
        // The point of this axis (t·e_z) nearest the child's (o + s·z).
        let b = z[2];
        let t = if normal.norm() > SLIDE {
            (o[2] - b * z.dot(&o)) / (1.0 - b * b)
        } else {
            0.0
        };
        (normal[1].atan2(normal[0]), t)
    } else if o.xy().norm() > PARALLEL {
        (o[1].atan2(o[0]), 0.0)
    } else {
        (0.0, 0.0)
    }
}

/// The entries of the robot's constant rotations (`before` and `after` of each joint) other than 0
/// and ±1: each multiplies every vector carried through it.
pub fn generic_rotation_entries(robot: &Robot) -> usize {
    robot
        .joints
        .iter()
        .flat_map(|j| j.before.rot.into_iter().chain(j.after.rot).flatten())
        .filter(|e| !e.is_zero() && *e != Expr::one() && *e != -Expr::one())
        .count()
}

/// Whether two robots of the same joints have the same frames and inertial data written the same
/// way: a twin that changes nothing (a table of modified DH rows whose last link's centre of mass
/// is on its axis) is not worth deriving again.
pub fn same_frames(a: &Robot, b: &Robot) -> bool {
    a.joints.iter().zip(&b.joints).all(|(x, y)| {
        x.before.rot == y.before.rot
            && x.before.pos == y.before.pos
            && x.after.rot == y.after.rot
            && x.after.pos == y.after.pos
            && x.offset == y.offset
            && x.link.mass == y.link.mass
            && x.link.com == y.link.com
            && x.link.inertia == y.link.inertia
    })
}

/// The robot in its axis frames (see the module's first lines), or `None` where it does not
/// apply or a number is out of reach.
pub fn in_axis_frames(robot: &Robot) -> Option<Robot> {
    if robot.floating.is_some() || robot.joints.iter().any(|j| j.mimic.is_some()) {
        return None;
    }
    let n = robot.joints.len();
    let before: Vec<Pose> = robot
        .joints
        .iter()
        .map(|j| Pose::of(&j.before))
        .collect::<Option<_>>()?;
    let after: Vec<Pose> = robot
        .joints
        .iter()
        .map(|j| Pose::of(&j.after))
        .collect::<Option<_>>()?;
    // The joint frames and link frames in the base frame at q = 0.
    let mut joint = Vec::with_capacity(n);
    let mut link: Vec<Pose> = Vec::with_capacity(n);
    for (i, j) in robot.joints.iter().enumerate() {
        let parent = j.parent.map_or(Pose::identity(), |p| link[p]);
        let at = parent.then(&before[i]);
        link.push(at.then(&after[i]));
        joint.push(at);
    }
    // Each joint's new frame: turned and slid to its first child's axis; a revolute leaf's turned
    // to put its centre of mass on the x axis (the turn joins its angle, and the link's first
    // moment loses its y component, with the products it would have entered).
    let mut frame = joint.clone();
    for (i, f) in frame.iter_mut().enumerate() {
        if let Some(c) = (i + 1..n).find(|&c| robot.joints[c].parent == Some(i)) {
            let (phi, delta) = normal_to(&joint[i].inverse().then(&joint[c]));
            *f = joint[i].then(&Pose::about_z(phi, delta));
        } else if robot.joints[i].kind == JointType::Revolute {
            let to_joint = joint[i].inverse().then(&link[i]);
            let com = to_joint.r * vector(&robot.joints[i].link.com)? + to_joint.p;
            if com.xy().norm() > 1e-9 {
                *f = joint[i].then(&Pose::about_z(com[1].atan2(com[0]), 0.0));
            }
        }
    }
    let mut out = robot.clone();
    for (i, j) in out.joints.iter_mut().enumerate() {
        let parent = j.parent.map_or(Pose::identity(), |p| frame[p]);
        let mut b = parent.inverse().then(&frame[i]);
        if j.kind == JointType::Revolute {
            // Rot_z(θ) at the end of `before` joins the angle: q + θ.
            let theta = (-b.r[(0, 1)]).atan2(b.r[(0, 0)]);
            b = b.then(&Pose::about_z(-theta, 0.0));
            j.offset += number(theta)?;
        }
        // The slide along the joint's own axis goes after its motion (the two commute): `before`
        // keeps Rot_x(α)·Trans_x(a), with one translation entry, and `after` is Trans_z(d).
        let d = b.r.column(2).dot(&b.p);
        b.p -= d * b.r.column(2);
        j.before = b.exprs()?;
        j.before.rot = trig_rotation(&b.r)?;
        j.after = Pose::about_z(0.0, d).exprs()?;
        // Old link coordinates to new ones: constant, the turn commuting with the motion.
        let to_new = frame[i].inverse().then(&link[i]);
        let l = &j.link;
        constant_value(l.mass)?;
        let com = to_new.r * vector(&l.com)? + to_new.p;
        let inertia = to_new.r * matrix(&l.inertia)? * to_new.r.transpose();
        let mut moved = Inertial {
            mass: l.mass,
            com: [number(com[0])?, number(com[1])?, number(com[2])?],
            inertia: [[Expr::zero(); 3]; 3],
        };
        for r in 0..3 {
            for c in 0..3 {
                moved.inertia[r][c] = number(inertia[(r, c)])?;
            }
        }
        j.link = moved;
    }
    for f in &mut out.frames {
        if let Some(i) = f.body {
            let to_new = frame[i].inverse().then(&link[i]);
            f.pose = to_new.then(&Pose::of(&f.pose)?).exprs()?;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::carried_lanes::testing::uniform;
    use crate::dynamics::newton_euler::inverse_dynamics;
    use crate::dynamics::Terms;
    use crate::kinematics::forward_kinematics;

    /// τ and the named frames' poses of the robot and of its axis-frame twin at random states.
    fn check(path: &str) {
        let robot = crate::model::load_file(std::path::Path::new(path)).expect("robot");
        let twin = in_axis_frames(&robot).expect("numeric URDF");
        let (a, b) = (
            robot.instance_f64(&[]).expect("numeric"),
            twin.instance_f64(&[]).expect("numeric"),
        );
        let n = robot.dof();
        let mut r = uniform(5);
        for _ in 0..4 {
            let mut draw = || (0..n).map(|_| 2.0 * r()).collect::<Vec<f64>>();
            let (q, qd, qdd) = (draw(), draw(), draw());
            let want = inverse_dynamics(&a, &q, &qd, &qdd, Terms::ALL);
            let got = inverse_dynamics(&b, &q, &qd, &qdd, Terms::ALL);
            let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-10 * scale,
                    "{path} τ_{k}: {g} against {w}"
                );
            }
            let (fa, fb) = (forward_kinematics(&a, &q), forward_kinematics(&b, &q));
            for (f, g) in robot.frames.iter().zip(&twin.frames) {
                let Some(i) = f.body else { continue };
                let pose = |fr: &crate::kinematics::Frames<f64>, p: &Transform<Expr>| {
                    Pose::of_numbers(&fr.link[i]).then(&Pose::of(p).expect("numeric"))
                };
                let (x, y) = (pose(&fa, &f.pose), pose(&fb, &g.pose));
                assert!(
                    (x.r - y.r).norm() + (x.p - y.p).norm() < 1e-10,
                    "{path} {}",
                    f.name
                );
            }
        }
    }

    #[test]
    fn the_twin_has_the_same_dynamics_and_frames() {
        let root = env!("CARGO_MANIFEST_DIR");
        for p in [
            "examples/urdf/ur5.urdf",
            "examples/urdf/panda.urdf",
            "examples/urdf/allegro_right_hand.urdf",
            "tests/data/urdf/tilted_tree.urdf",
            "tests/data/urdf/humanoid30.urdf",
            "tests/data/urdf/generic_arm6.urdf",
            // Tables of DH rows: standard and modified, generic angles, a prismatic joint.
            "examples/puma560.toml",
            "examples/panda.toml",
            "tests/data/generic6.toml",
            "benches/robots/stanford.toml",
            "benches/robots/mdh5.toml",
        ] {
            check(&format!("{root}/{p}"));
        }
    }

    #[test]
    fn a_chains_joints_are_twists_in_sines_and_cosines_and_slides_after_the_motion() {
        let root = env!("CARGO_MANIFEST_DIR");
        let path = format!("{root}/tests/data/urdf/generic_arm6.urdf");
        let robot = crate::model::load_file(std::path::Path::new(&path)).expect("robot");
        let twin = in_axis_frames(&robot).expect("numeric URDF");
        let mut nf = crate::expr::Normalizer::new();
        for (i, j) in twin.joints.iter().enumerate().skip(1) {
            let (r, p) = (&j.before.rot, &j.before.pos);
            // Rot_x(α)·Trans_x(a) before the motion, Trans_z(d) after it.
            assert!(r[0][0].is_one(), "joint {i}");
            for e in [r[0][1], r[0][2], r[1][0], r[2][0], p[1], p[2]] {
                assert!(e.is_zero(), "joint {i}: {}", crate::expr::to_text(e));
            }
            assert!(j.after.rot == Transform::identity().rot && j.after.pos[0].is_zero());
            // cos² α + sin² α = 1 exactly, as numbers would not.
            let unit = r[1][1] * r[1][1] + r[2][1] * r[2][1] - Expr::one();
            assert!(nf.poly(unit).is_zero(), "joint {i}");
            assert!(r[2][2] == r[1][1] && r[1][2] == -r[2][1], "joint {i}");
        }
    }

    #[test]
    fn a_generic_origin_becomes_a_twist_and_an_offset() {
        let root = env!("CARGO_MANIFEST_DIR");
        let path = format!("{root}/tests/data/urdf/tilted_tree.urdf");
        let robot = crate::model::load_file(std::path::Path::new(&path)).expect("robot");
        let twin = in_axis_frames(&robot).expect("numeric URDF");
        let generic = generic_rotation_entries;
        // (Fewer by a third here: the torso's three children, one aligned, and a prismatic joint.)
        assert!(
            3 * generic(&twin) < 2 * generic(&robot),
            "{} against {}",
            generic(&twin),
            generic(&robot)
        );
    }

    #[test]
    fn a_revolute_leaf_has_its_centre_of_mass_on_its_x_axis() {
        let root = env!("CARGO_MANIFEST_DIR");
        for p in [
            "tests/data/urdf/tilted_tree.urdf",
            "tests/data/urdf/generic_arm6.urdf",
            "tests/data/generic6.toml",
        ] {
            let robot = crate::model::load_file(std::path::Path::new(&format!("{root}/{p}")))
                .expect("robot");
            let twin = in_axis_frames(&robot).expect("numbers");
            let n = twin.joints.len();
            let mut leaves = 0;
            for (i, j) in twin.joints.iter().enumerate() {
                let leaf = (i + 1..n).all(|c| twin.joints[c].parent != Some(i));
                if leaf && j.kind == JointType::Revolute {
                    let x = constant_value(j.link.com[0]).expect("number");
                    assert!(j.link.com[1].is_zero() && x >= 0.0, "{p} joint {i}");
                    leaves += 1;
                }
            }
            assert!(leaves > 0, "{p}");
        }
    }
}
