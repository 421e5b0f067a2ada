//! The O(n) part of the recursive Coriolis matrix (`coriolis.rs`): per joint the wrenches f1_i,
//! f3_i and X_i, from the links' velocities (forward pass), the composite inertias, their rates
//! and the subtrees' momenta (backward passes), in joint frames; the transforms that carry a
//! wrench to the parent's frame; and the readings of a carried wrench (S_kᵀ w, Ṡ_kᵀ X).

use super::newton_euler::State;
use crate::kinematics::joint_motion;
use crate::model::instance::Instance;
use crate::model::JointType;
use crate::scalar::Scalar;
use crate::spatial::motion::{add6, force_cross, force_to_parent, motion_cross, motion_to_child};
use crate::spatial::{dot, zero3, LinkInertia, Spatial, Transform, V3};
use std::ops::{Add, Mul, Neg, Sub};

/// A value and its time derivative.
#[derive(Clone, Debug)]
struct Dual<S> {
    re: S,
    du: S,
}

impl<S: Scalar> Dual<S> {
    fn constant(re: S) -> Self {
        Dual { re, du: S::zero() }
    }
}

impl<S: Scalar> Add for Dual<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
}

impl<S: Scalar> Sub for Dual<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
}

impl<S: Scalar> Neg for Dual<S> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

impl<S: Scalar> Mul for Dual<S> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut du = Vec::with_capacity(2);
        if !self.re.is_exact_zero() && !o.du.is_exact_zero() {
            du.push(self.re.clone() * o.du);
        }
        if !self.du.is_exact_zero() && !o.re.is_exact_zero() {
            du.push(self.du * o.re.clone());
        }
        Dual {
            re: self.re * o.re,
            du: S::sum(du),
        }
    }
}

impl<S: Scalar> Scalar for Dual<S> {
    fn zero() -> Self {
        Dual::constant(S::zero())
    }
    fn one() -> Self {
        Dual::constant(S::one())
    }
    fn from_i64(n: i64) -> Self {
        Dual::constant(S::from_i64(n))
    }
    fn sign(&self) -> Self {
        Dual::constant(self.re.sign())
    }
    fn is_exact_zero(&self) -> bool {
        self.re.is_exact_zero() && self.du.is_exact_zero()
    }
    fn half(&self) -> Self {
        Dual {
            re: self.re.half(),
            du: self.du.half(),
        }
    }
    fn sum(items: Vec<Self>) -> Self {
        let (re, du): (Vec<S>, Vec<S>) = items.into_iter().map(|d| (d.re, d.du)).unzip();
        let keep = |v: Vec<S>| S::sum(v.into_iter().filter(|x| !x.is_exact_zero()).collect());
        Dual {
            re: keep(re),
            du: keep(du),
        }
    }
}

fn ez<S: Scalar>() -> V3<S> {
    [S::zero(), S::zero(), S::one()]
}

/// A joint's motion subspace S in its own frame: z, about (revolute) or along (prismatic).
pub(crate) fn axis<S: Scalar>(kind: JointType) -> Spatial<S> {
    match kind {
        JointType::Revolute => (ez(), zero3()),
        JointType::Prismatic => (zero3(), ez()),
    }
}

/// A body's inertia (m, h, I_O) through the rotation about z by (c, s), child → parent, with
/// c² + s² = 1: with d = I_xx − I_yy, u = c²·d − 2cs·I_xy, I'_xx = I_yy + u, I'_yy = I_xx − u,
/// I'_xy = cs·d + (2c² − 1)·I_xy (`cc` = c², `cs` = c·s and `c2` = 2c² − 1 are shared per joint).
fn inertia_through_rot_z<S: Scalar>(
    (c, s): &(S, S),
    (cc, cs, c2): &(S, S, S),
    l: &LinkInertia<S>,
    bind: &dyn Fn(&S) -> S,
) -> LinkInertia<S> {
    let i = &l.inertia;
    let h = &l.first_moment;
    let rot = |x: &S, y: &S| {
        (
            c.clone() * x.clone() - s.clone() * y.clone(),
            s.clone() * x.clone() + c.clone() * y.clone(),
        )
    };
    let d = bind(&(i[0][0].clone() - i[1][1].clone()));
    let w = cs.clone() * i[0][1].clone();
    let u = bind(&(cc.clone() * d.clone() - (w.clone() + w)));
    let xy = cs.clone() * d + c2.clone() * i[0][1].clone();
    let xx = i[1][1].clone() + u.clone();
    let yy = i[0][0].clone() - u;
    let (xz, yz) = rot(&i[0][2], &i[1][2]);
    let (hx, hy) = rot(&h[0], &h[1]);
    LinkInertia {
        mass: l.mass.clone(),
        first_moment: [hx, hy, h[2].clone()],
        inertia: [
            [xx, xy.clone(), xz.clone()],
            [xy, yy, yz.clone()],
            [xz, yz, i[2][2].clone()],
        ],
    }
}

/// The rate of change of a body's inertia, in a joint frame, when the joint moves at q̇ (the
/// frame's own motion about/along z): d/dε of the inertia seen through the joint motion by ε·q̇.
fn joint_rate<S: Scalar>(kind: JointType, y: &LinkInertia<S>, qd: &S) -> LinkInertia<S> {
    let d = |s: &S| Dual::constant(s.clone());
    let tangent = Dual {
        re: S::zero(),
        du: qd.clone(),
    };
    let trig = (Dual::constant(S::one()), tangent.clone());
    let t = joint_motion(kind, &tangent, &trig);
    let yd = LinkInertia {
        mass: d(&y.mass),
        first_moment: y.first_moment.clone().map(|c| d(&c)),
        inertia: y.inertia.clone().map(|r| r.map(|c| d(&c))),
    };
    let m = yd.to_parent(&t);
    LinkInertia {
        mass: S::zero(),
        first_moment: m.first_moment.map(|c| c.du),
        inertia: m.inertia.map(|r| r.map(|c| c.du)),
    }
}

/// What the pairs (k, i) of the recursion start from: per joint i, the wrenches f1_i, f3_i and
/// X_i in joint frame i (the O(n) part: velocities, composite inertias, their rates, momenta),
/// Ṡ_k at the full q̇, and the transforms that carry a wrench from frame k to its parent's.
pub(crate) struct Setup<S> {
    pub(crate) kinds: Vec<JointType>,
    pub(crate) motions: Vec<Transform<S>>,
    pub(crate) fixed: Vec<Transform<S>>,
    /// f1_i, f3_i, X_i.
    pub(crate) wrenches: Vec<[Spatial<S>; 3]>,
    pub(crate) sdot2: Vec<Spatial<S>>,
    /// The O(n) quantities, in joint frame i, with q̇/2 where linear in q̇ (the ½ of f1, f3):
    /// the parent's velocity v_λ(i)/2 and the link's v_i/2, the link's inertia I_i, the
    /// composite I_i^C, its rate İ_i^C/2 and the subtree's momentum h_i/2.
    pub(crate) parent_vel: Vec<Spatial<S>>,
    pub(crate) vel: Vec<Spatial<S>>,
    pub(crate) links: Vec<LinkInertia<S>>,
    pub(crate) composite: Vec<LinkInertia<S>>,
    pub(crate) derivative: Vec<LinkInertia<S>>,
    pub(crate) momentum: Vec<Spatial<S>>,
}

impl<S: Scalar> Setup<S> {
    /// The component of a frame-k wrench along joint k's axis: S_kᵀ w.
    pub(crate) fn along<T: Scalar>(&self, k: usize, w: &Spatial<T>) -> T {
        match self.kinds[k] {
            JointType::Revolute => w.0[2].clone(),
            JointType::Prismatic => w.1[2].clone(),
        }
    }

    /// A wrench from joint frame k to its parent's, with `bind6` after each transform.
    pub(crate) fn to_parent<T: Scalar>(
        &self,
        k: usize,
        w: &Spatial<T>,
        bind6: &dyn Fn(Spatial<T>) -> Spatial<T>,
        lift: &dyn Fn(&S) -> T,
    ) -> Spatial<T> {
        let lift_t = |t: &Transform<S>| Transform {
            rot: t.rot.clone().map(|r| r.map(|e| lift(&e))),
            pos: t.pos.clone().map(|e| lift(&e)),
        };
        let (motion, fixed) = (lift_t(&self.motions[k]), lift_t(&self.fixed[k]));
        wrench_up((&motion, &fixed), w, bind6)
    }

    /// A scalar wrench from joint frame k to its parent's, each component bound after each
    /// transform.
    pub(crate) fn carry(&self, k: usize, w: &Spatial<S>, bind: &dyn Fn(&S) -> S) -> Spatial<S> {
        let bind6 = |w: Spatial<S>| (w.0.map(|e| bind(&e)), w.1.map(|e| bind(&e)));
        self.to_parent(k, w, &bind6, &|e: &S| e.clone())
    }

    /// c_ik = Ṡ_kᵀ X_i + S_kᵀ f3_i, with f3_i and X_i in frame k.
    pub(crate) fn crossed<T: Scalar>(
        &self,
        k: usize,
        f3: &Spatial<T>,
        x2: &Spatial<T>,
        lift: &dyn Fn(&S) -> T,
    ) -> T {
        let terms = [self.sdot_dot(k, x2, lift), self.along(k, f3)];
        T::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
    }

    /// Ṡ_kᵀ X, X in frame k.
    pub(crate) fn sdot_dot<T: Scalar>(
        &self,
        k: usize,
        x2: &Spatial<T>,
        lift: &dyn Fn(&S) -> T,
    ) -> T {
        let s = &self.sdot2[k];
        let lifted = |v: &V3<S>| v.clone().map(|e| lift(&e));
        let terms = [dot(&lifted(&s.0), &x2.0), dot(&lifted(&s.1), &x2.1)];
        T::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
    }

    pub(crate) fn new(chain: &Instance<S>, x: &State<S>, bind: &dyn Fn(&S) -> S) -> Setup<S> {
        Setup::on_bodies(chain, &chain.link_inertias(), x, bind)
    }

    /// With the links' inertias (in link frames) given: the forward pass (velocities), the
    /// backward passes (composite inertias and their rates, momenta), then each joint's wrenches.
    pub(crate) fn on_bodies(
        chain: &Instance<S>,
        bodies: &[LinkInertia<S>],
        x: &State<S>,
        bind: &dyn Fn(&S) -> S,
    ) -> Setup<S> {
        let pass = Pass::new(chain, x, bind);
        // Everything linear in q̇ is computed with q̇/2, which takes the ½ of f1 and f3.
        let hqd: Vec<S> = x.qd.iter().map(|e| bind(&e.half())).collect();
        let (vel, parent_vel) = pass.velocities(&hqd);
        let links: Vec<LinkInertia<S>> = chain
            .joints
            .iter()
            .zip(bodies)
            .map(|(j, b)| b.to_parent(&j.after))
            .collect();
        let (composite, derivative) = pass.composites(&links, &hqd);
        let momentum = pass.momenta(&links, &vel);
        let sdot: Vec<Spatial<S>> = (0..pass.n())
            .map(|k| motion_cross(&vel[k], &axis(chain.joints[k].kind)))
            .collect();
        // Ṡ_k at the full q̇, for the pairing with X_i.
        let sdot2: Vec<Spatial<S>> = sdot
            .iter()
            .map(|w| {
                pass.bind6((
                    w.0.clone().map(|e| e.clone() + e),
                    w.1.clone().map(|e| e.clone() + e),
                ))
            })
            .collect();
        let wrenches = (0..pass.n())
            .map(|i| {
                pass.wrenches(
                    i,
                    &vel[i],
                    &composite[i],
                    &derivative[i],
                    &sdot[i],
                    &momentum[i],
                )
            })
            .collect();
        Setup {
            kinds: chain.joints.iter().map(|j| j.kind).collect(),
            motions: pass.motions,
            fixed: pass.fixed,
            wrenches,
            sdot2,
            parent_vel,
            vel,
            links,
            composite,
            derivative,
            momentum,
        }
    }
}

/// A wrench from a joint frame to its parent's: through the joint's motion, then the fixed
/// transform, bound after each.
fn wrench_up<T: Scalar>(
    (motion, fixed): (&Transform<T>, &Transform<T>),
    w: &Spatial<T>,
    bind6: &dyn Fn(Spatial<T>) -> Spatial<T>,
) -> Spatial<T> {
    let moved = bind6(force_to_parent(motion, w));
    bind6(force_to_parent(fixed, &moved))
}

/// The setup's passes over the tree, with what they share: each joint's motion and fixed
/// transform, and per revolute joint c², cs and 2c² − 1 for the inertia's rotation.
struct Pass<'a, S> {
    chain: &'a Instance<S>,
    trig: &'a [(S, S)],
    bind: &'a dyn Fn(&S) -> S,
    motions: Vec<Transform<S>>,
    /// fixed[i]: the parent's joint frame (after its motion) → joint i's frame before its motion.
    fixed: Vec<Transform<S>>,
    double: Vec<(S, S, S)>,
}

impl<'a, S: Scalar> Pass<'a, S> {
    fn new(chain: &'a Instance<S>, x: &State<'a, S>, bind: &'a dyn Fn(&S) -> S) -> Self {
        let n = chain.joints.len();
        let motions: Vec<Transform<S>> = chain
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| joint_motion(j.kind, &x.q[i], &x.trig[i]))
            .collect();
        let fixed: Vec<Transform<S>> = (0..n)
            .map(|i| match chain.parent(i) {
                None => chain.joints[i].before.clone(),
                Some(p) => chain.joints[p].after.then(&chain.joints[i].before),
            })
            .collect();
        let double: Vec<(S, S, S)> = x
            .trig
            .iter()
            .map(|(c, s)| {
                let cc = bind(&(c.clone() * c.clone()));
                let two_cc = cc.clone() + cc.clone();
                (
                    cc,
                    bind(&(c.clone() * s.clone())),
                    bind(&(two_cc - S::one())),
                )
            })
            .collect();
        Pass {
            chain,
            trig: x.trig,
            bind,
            motions,
            fixed,
            double,
        }
    }

    fn n(&self) -> usize {
        self.chain.joints.len()
    }

    fn bind6(&self, w: Spatial<S>) -> Spatial<S> {
        (w.0.map(|e| (self.bind)(&e)), w.1.map(|e| (self.bind)(&e)))
    }

    fn bind_inertia(&self, l: LinkInertia<S>) -> LinkInertia<S> {
        LinkInertia {
            mass: (self.bind)(&l.mass),
            first_moment: l.first_moment.map(|e| (self.bind)(&e)),
            inertia: l.inertia.map(|r| r.map(|e| (self.bind)(&e))),
        }
    }

    /// A wrench from joint frame k to its parent's.
    fn to_parent(&self, k: usize, w: &Spatial<S>) -> Spatial<S> {
        wrench_up((&self.motions[k], &self.fixed[k]), w, &|w| self.bind6(w))
    }

    /// An inertia from joint frame k to its parent's.
    fn inertia_up(&self, k: usize, l: &LinkInertia<S>) -> LinkInertia<S> {
        let moved = match self.chain.joints[k].kind {
            JointType::Revolute => {
                inertia_through_rot_z(&self.trig[k], &self.double[k], l, self.bind)
            }
            JointType::Prismatic => l.to_parent(&self.motions[k]),
        };
        self.bind_inertia(moved).to_parent(&self.fixed[k])
    }

    /// Each link's velocity v_i/2 and its parent's v_λ(i)/2, in joint frame i (forward pass).
    fn velocities(&self, hqd: &[S]) -> (Vec<Spatial<S>>, Vec<Spatial<S>>) {
        let n = self.n();
        let mut vel: Vec<Spatial<S>> = Vec::with_capacity(n);
        let mut parent_vel: Vec<Spatial<S>> = Vec::with_capacity(n);
        for (i, j) in self.chain.joints.iter().enumerate() {
            let from = j.parent.map_or((zero3(), zero3()), |p| vel[p].clone());
            let mut v = self.bind6(motion_to_child(&self.fixed[i], &from));
            v = motion_to_child(&self.motions[i], &v);
            parent_vel.push(v.clone());
            let rate = hqd[i].clone();
            match j.kind {
                JointType::Revolute => v.0[2] = v.0[2].clone() + rate,
                JointType::Prismatic => v.1[2] = v.1[2].clone() + rate,
            }
            vel.push(self.bind6(v));
        }
        (vel, parent_vel)
    }

    /// The composite inertias I_i^C and their rates İ_i^C/2 (backward pass).
    fn composites(
        &self,
        links: &[LinkInertia<S>],
        hqd: &[S],
    ) -> (Vec<LinkInertia<S>>, Vec<LinkInertia<S>>) {
        let n = self.n();
        let mut composite = links.to_vec();
        let mut derivative: Vec<LinkInertia<S>> = (0..n).map(|_| LinkInertia::zero()).collect();
        for j in (0..n).rev() {
            let Some(p) = self.chain.parent(j) else {
                continue;
            };
            let rate = joint_rate(self.chain.joints[j].kind, &composite[j], &hqd[j]);
            let dj = derivative[j].add(&rate);
            let moved = self.inertia_up(j, &composite[j]);
            composite[p] = self.bind_inertia(composite[p].add(&moved));
            let moved = self.inertia_up(j, &dj);
            derivative[p] = self.bind_inertia(derivative[p].add(&moved));
        }
        (composite, derivative)
    }

    /// The subtrees' momenta h_i/2 (backward pass).
    fn momenta(&self, links: &[LinkInertia<S>], vel: &[Spatial<S>]) -> Vec<Spatial<S>> {
        let n = self.n();
        let children = self.chain.children();
        let mut momentum: Vec<Spatial<S>> = vec![(zero3(), zero3()); n];
        for i in (0..n).rev() {
            let mut h = links[i].apply(&vel[i]);
            for &c in &children[i] {
                h = add6(&h, &self.to_parent(c, &momentum[c]));
            }
            momentum[i] = self.bind6(h);
        }
        momentum
    }

    /// Joint i's f1_i, f3_i and X_i from its link's velocity, composite inertia, its rate, Ṡ_i
    /// and the subtree's momentum.
    fn wrenches(
        &self,
        i: usize,
        vel: &Spatial<S>,
        composite: &LinkInertia<S>,
        derivative: &LinkInertia<S>,
        sdot: &Spatial<S>,
        momentum: &Spatial<S>,
    ) -> [Spatial<S>; 3] {
        let neg = |w: &Spatial<S>| (w.0.clone().map(|e| -e), w.1.clone().map(|e| -e));
        let s = axis(self.chain.joints[i].kind);
        let xi = composite.apply(&s);
        let xdot = add6(&force_cross(vel, &xi), &derivative.apply(&s));
        let g = add6(&composite.apply(sdot), &force_cross(&s, momentum));
        let (xdot, g) = (self.bind6(xdot), self.bind6(g));
        let f1 = self.bind6(add6(&xdot, &g));
        let f3 = self.bind6(add6(&xdot, &neg(&g)));
        [f1, f3, self.bind6(xi)]
    }
}
