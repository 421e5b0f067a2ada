//! Physically consistent standard parameters from identified base parameters: each body's
//! pseudo-inertia J = [[Σ, h], [hᵀ, m]] (Σ = ∫ p pᵀ dm) written as J = U Uᵀ with U upper
//! triangular in log-Cholesky coordinates (Rucker and Wensing, RA-L 2022), so that every
//! coordinate vector is a body with m > 0, a positive definite inertia about its centre of mass
//! and the triangle inequalities; friction coefficients as squares (≥ 0), rotor inertias too. The
//! coordinates minimise ‖Y·Π(φ) − τ‖² over the data (through the regressor's SVD, A = S Vᵀ),
//! plus a faint pull towards the file's values, which picks the unidentifiable directions, by
//! Levenberg–Marquardt.

use crate::dynamics::regressor::{Kind, Param};
use nalgebra::{DMatrix, DVector, Matrix4};

/// One body's consistent parameters: mass, centre of mass and inertia about it (link axes),
/// friction (Fv, Fc, and the Coulomb offset Fo where the joint has one) and rotor (I_a).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia: [[f64; 3]; 3],
    pub friction: Option<(f64, f64, Option<f64>)>,
    pub rotor: Option<f64>,
}

/// The problem: base parameters Π = K φ of the standard parameters φ (`params`, with their
/// file values `prior`), and the compressed data A Π ≈ b.
pub struct Problem<'a> {
    pub params: &'a [Param],
    pub prior: &'a [f64],
    /// p × s.
    pub k: &'a DMatrix<f64>,
    /// p × p (or fewer rows).
    pub a: &'a DMatrix<f64>,
    pub b: &'a DVector<f64>,
}

const INERTIAL: usize = 10;

/// Where each joint's coordinates start, and their count.
fn layout(params: &[Param]) -> Vec<(usize, usize)> {
    let joints = params.iter().map(|p| p.joint).max().map_or(0, |j| j + 1);
    let mut out = Vec::with_capacity(joints);
    let mut at = 0;
    for j in 0..joints {
        let extra = params
            .iter()
            .filter(|p| p.joint == j && matches!(p.kind, Kind::Fv | Kind::Fc | Kind::Fo | Kind::Ia))
            .count();
        out.push((at, INERTIAL + extra));
        at += INERTIAL + extra;
    }
    out
}

/// The pseudo-inertia of one body's log-Cholesky coordinates.
fn pseudo_inertia(t: &[f64]) -> Matrix4<f64> {
    let e = t[0].exp();
    let u = Matrix4::new(
        t[1].exp(),
        t[4],
        t[6],
        t[7],
        0.0,
        t[2].exp(),
        t[5],
        t[8],
        0.0,
        0.0,
        t[3].exp(),
        t[9],
        0.0,
        0.0,
        0.0,
        1.0,
    ) * e;
    u * u.transpose()
}

/// (m, h, I_O) of a pseudo-inertia: I_O = tr(Σ)·1 − Σ.
fn inertial_of(j: &Matrix4<f64>) -> (f64, [f64; 3], [[f64; 3]; 3]) {
    let sigma = j.fixed_view::<3, 3>(0, 0);
    let tr = sigma.trace();
    let io = std::array::from_fn(|a| {
        std::array::from_fn(|b| if a == b { tr } else { 0.0 } - sigma[(a, b)])
    });
    (j[(3, 3)], [j[(0, 3)], j[(1, 3)], j[(2, 3)]], io)
}

/// The standard parameters φ of coordinates θ, in the order of `params`.
fn standard_of(params: &[Param], theta: &[f64]) -> Vec<f64> {
    let lay = layout(params);
    let bodies: Vec<_> = lay
        .iter()
        .map(|(at, _)| inertial_of(&pseudo_inertia(&theta[*at..*at + INERTIAL])))
        .collect();
    let mut next_extra: Vec<usize> = lay.iter().map(|(at, _)| at + INERTIAL).collect();
    params
        .iter()
        .map(|p| {
            let (m, h, io) = &bodies[p.joint];
            match p.kind {
                Kind::M => *m,
                Kind::MX => h[0],
                Kind::MY => h[1],
                Kind::MZ => h[2],
                Kind::XX => io[0][0],
                Kind::XY => io[0][1],
                Kind::YY => io[1][1],
                Kind::XZ => io[0][2],
                Kind::YZ => io[1][2],
                Kind::ZZ => io[2][2],
                Kind::Fv | Kind::Fc | Kind::Fo | Kind::Ia => {
                    let x = theta[next_extra[p.joint]];
                    next_extra[p.joint] += 1;
                    // The Coulomb offset may have either sign; the others are squares.
                    if p.kind == Kind::Fo {
                        x
                    } else {
                        x * x
                    }
                }
            }
        })
        .collect()
}

/// Coordinates near the prior: each body's pseudo-inertia made positive definite (by the least
/// shift of its eigenvalues) and factored; friction and rotors from their square roots.
fn initial(params: &[Param], prior: &[f64]) -> Vec<f64> {
    let lay = layout(params);
    let mut theta = vec![0.0; lay.last().map_or(0, |(a, n)| a + n)];
    for (j, (at, _)) in lay.iter().enumerate() {
        let v = |k: Kind| {
            params
                .iter()
                .position(|p| p.joint == j && p.kind == k)
                .map_or(0.0, |i| prior[i])
        };
        let io = [
            [v(Kind::XX), v(Kind::XY), v(Kind::XZ)],
            [v(Kind::XY), v(Kind::YY), v(Kind::YZ)],
            [v(Kind::XZ), v(Kind::YZ), v(Kind::ZZ)],
        ];
        let tr = io[0][0] + io[1][1] + io[2][2];
        let mut jm = Matrix4::<f64>::zeros();
        for a in 0..3 {
            for b in 0..3 {
                jm[(a, b)] = if a == b { tr / 2.0 } else { 0.0 } - io[a][b];
            }
        }
        let h = [v(Kind::MX), v(Kind::MY), v(Kind::MZ)];
        for a in 0..3 {
            jm[(a, 3)] = h[a];
            jm[(3, a)] = h[a];
        }
        jm[(3, 3)] = v(Kind::M);
        let floor = 1e-4 * jm.trace().abs().max(1e-3);
        let low = jm.symmetric_eigenvalues().min();
        if low < floor {
            jm += Matrix4::identity() * (floor - low);
        }
        // J = U Uᵀ, U upper triangular: the lower Cholesky factor of the reversed matrix, reversed.
        let rev = |m: &Matrix4<f64>| Matrix4::from_fn(|a, b| m[(3 - a, 3 - b)]);
        // (A prior beyond what f64 can shift, such as 1e300, starts from the unit body.)
        let l = rev(&jm)
            .cholesky()
            .or_else(|| rev(&Matrix4::identity()).cholesky())
            .expect("the identity is positive definite")
            .l();
        let u = rev(&l);
        let e = u[(3, 3)];
        let t = &mut theta[*at..*at + INERTIAL];
        t[0] = e.ln();
        for i in 0..3 {
            t[1 + i] = (u[(i, i)] / e).ln();
        }
        t[4] = u[(0, 1)] / e;
        t[5] = u[(1, 2)] / e;
        t[6] = u[(0, 2)] / e;
        for i in 0..3 {
            t[7 + i] = u[(i, 3)] / e;
        }
        let mut k = at + INERTIAL;
        for (i, p) in params.iter().enumerate() {
            if p.joint == j && matches!(p.kind, Kind::Fv | Kind::Fc | Kind::Fo | Kind::Ia) {
                theta[k] = if p.kind == Kind::Fo {
                    prior[i]
                } else {
                    prior[i].max(1e-8).sqrt()
                };
                k += 1;
            }
        }
    }
    theta
}

impl Problem<'_> {
    fn residual(&self, theta: &[f64], pull: f64) -> DVector<f64> {
        let phi = DVector::from_vec(standard_of(self.params, theta));
        let fit = self.a * (self.k * &phi) - self.b;
        let prior = (phi - DVector::from_column_slice(self.prior)) * pull;
        let mut r = DVector::zeros(fit.len() + prior.len());
        r.rows_mut(0, fit.len()).copy_from(&fit);
        r.rows_mut(fit.len(), prior.len()).copy_from(&prior);
        r
    }

    /// The consistent standard parameters φ (in the order of `params`) and the bodies.
    pub fn solve(&self) -> (Vec<f64>, Vec<Body>) {
        let sv = self.a.clone().singular_values();
        let mut theta = initial(self.params, self.prior);
        // The pull only chooses among what the data cannot see, but it also biases what they
        // can: it is made fainter in stages, each stage starting where the last ended.
        for faint in [1e-4, 1e-6, 1e-8] {
            let pull = faint * sv.min().max(1e-9 * sv.max());
            theta = self.minimise(theta, pull);
        }
        let phi = standard_of(self.params, &theta);
        (phi.clone(), bodies(self.params, &phi))
    }

    /// Levenberg–Marquardt from `theta` at one strength of the pull.
    fn minimise(&self, mut theta: Vec<f64>, pull: f64) -> Vec<f64> {
        let mut r = self.residual(&theta, pull);
        let mut cost = r.norm_squared();
        let mut lambda = 1e-3;
        for _ in 0..1000 {
            let n = theta.len();
            let mut jac = DMatrix::<f64>::zeros(r.len(), n);
            for c in 0..n {
                let h = 1e-7 * theta[c].abs().max(1.0);
                let mut t = theta.clone();
                t[c] += h;
                jac.set_column(c, &((self.residual(&t, pull) - &r) / h));
            }
            let jtj = jac.transpose() * &jac;
            let g = jac.transpose() * &r;
            let mut improved = false;
            // Marquardt's scaling, with a floor so that the directions the data barely see
            // are damped too; and steps of at most 1 in any coordinate (a factor e in a scale).
            let floor = 1e-6 * jtj.trace() / n as f64;
            for _ in 0..30 {
                let mut m = jtj.clone();
                for d in 0..n {
                    m[(d, d)] += lambda * jtj[(d, d)].max(floor);
                }
                let Some(mut step) = m.cholesky().map(|c| c.solve(&(-&g))) else {
                    lambda *= 10.0;
                    continue;
                };
                let longest = step.amax();
                if longest > 1.0 {
                    step /= longest;
                }
                let t: Vec<f64> = theta.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
                let rt = self.residual(&t, pull);
                let ct = rt.norm_squared();
                if ct.is_finite() && ct < cost {
                    let done = (cost - ct) <= 1e-14 * cost;
                    (theta, r, cost) = (t, rt, ct);
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = !done;
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        theta
    }
}

/// Each body's mass, centre of mass and inertia about it, friction and rotor, from φ.
pub fn bodies(params: &[Param], phi: &[f64]) -> Vec<Body> {
    let joints = params.iter().map(|p| p.joint).max().map_or(0, |j| j + 1);
    (0..joints)
        .map(|j| {
            let get = |k: Kind| {
                params
                    .iter()
                    .position(|p| p.joint == j && p.kind == k)
                    .map(|i| phi[i])
            };
            let v = |k: Kind| get(k).unwrap_or(0.0);
            let m = v(Kind::M);
            let c = [v(Kind::MX) / m, v(Kind::MY) / m, v(Kind::MZ) / m];
            let io = [
                [v(Kind::XX), v(Kind::XY), v(Kind::XZ)],
                [v(Kind::XY), v(Kind::YY), v(Kind::YZ)],
                [v(Kind::XZ), v(Kind::YZ), v(Kind::ZZ)],
            ];
            let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            let inertia = std::array::from_fn(|a| {
                std::array::from_fn(|b| {
                    io[a][b] - m * (if a == b { c2 } else { 0.0 } - c[a] * c[b])
                })
            });
            Body {
                mass: m,
                com: c,
                inertia,
                friction: get(Kind::Fv).map(|fv| (fv, v(Kind::Fc), get(Kind::Fo))),
                rotor: get(Kind::Ia),
            }
        })
        .collect()
}
