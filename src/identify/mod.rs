//! Identification of the base parameters Π from measured data: least squares on the regressor
//! stacked over the samples, τ = Y(q, q̇, q̈)·Π (ordinary, or weighted by each joint's residual
//! variance, Gautier 1997), with the standard deviations from the residual variance, each joint's
//! residual and the condition number of the stacked regressor.

pub mod consistent;
pub mod data;
pub mod error;
pub mod excite;
pub mod write;

use crate::dynamics::base::LinearModel;
use crate::dynamics::newton_euler::Split;
use crate::dynamics::regressor::standard_regressor;
use crate::dynamics::Options;
use crate::expr::{Evaluator, Symbol};
use crate::model::Robot;
use crate::scalar::Trig;
use data::Samples;
pub use error::{DataError, DataErrorKind, IdentifyError};
use nalgebra::{DMatrix, DVector};

/// The least-squares estimate.
#[derive(Clone, Debug)]
pub struct Estimate {
    pub pi: Vec<f64>,
    pub pi_std: Vec<f64>,
    /// Per joint, the root mean square of τ − Y·Π̂ over the samples.
    pub residual_rms: Vec<f64>,
    /// σ_max/σ_min of the stacked (unweighted) regressor.
    pub condition_number: f64,
    /// The weights 1/σ_j of each joint's rows (weighted least squares only).
    pub weights: Option<Vec<f64>>,
}

/// The base regressor stacked over the samples (joint rows of each sample together), numerically:
/// Y_std's base columns by Newton–Euler on the numeric chain, combined by the grouping's
/// coefficients (`LinearModel::combine`'s rule) evaluated once.
pub fn stacked_regressor(
    robot: &Robot,
    linear: &LinearModel,
    values: &[(Symbol, f64)],
    options: Options,
    samples: &Samples,
) -> Result<DMatrix<f64>, IdentifyError> {
    Ok(Stacker::new(robot, linear, values, options)?.stack(samples))
}

/// The numeric pieces of the base regressor, evaluated once for many stackings.
pub struct Stacker {
    chain: crate::model::instance::Instance<f64>,
    params: Vec<crate::dynamics::regressor::Param>,
    /// Per base column: the base parameters it carries and the coefficients.
    carried: Vec<Vec<(usize, f64)>>,
    p: usize,
    options: Options,
}

impl Stacker {
    pub fn new(
        robot: &Robot,
        linear: &LinearModel,
        values: &[(Symbol, f64)],
        options: Options,
    ) -> Result<Stacker, IdentifyError> {
        // The regressor needs the geometry only: the inertial data may be the unknowns.
        let chain = crate::dynamics::base::geometry_of(robot).instance_f64(values)?;
        let mut ev = Evaluator::new(values.iter().copied());
        let mut carried = Vec::with_capacity(linear.base_columns.len());
        for (_, terms) in &linear.base_columns {
            let mut c = Vec::with_capacity(terms.len());
            for (k, e) in terms {
                c.push((*k, ev.eval(*e)?));
            }
            carried.push(c);
        }
        Ok(Stacker {
            chain,
            params: linear.base_column_parameters(),
            carried,
            p: linear.parameters.len(),
            options,
        })
    }

    /// The stacked regressor, n rows per sample, the samples shared out among the CPU's cores.
    pub fn stack(&self, samples: &Samples) -> DMatrix<f64> {
        let n = self.chain.coordinates();
        let m = samples.t.len();
        let threads = std::thread::available_parallelism()
            .map_or(1, |t| t.get())
            .min(m.div_ceil(256))
            .max(1);
        let chunk = m.div_ceil(threads);
        let parts: Vec<Vec<f64>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|k| {
                    let range = (k * chunk).min(m)..((k + 1) * chunk).min(m);
                    scope.spawn(move || self.rows(samples, range))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a stacking thread"))
                .collect()
        });
        // Row-major rows of all parts, in sample order.
        let flat: Vec<f64> = parts.into_iter().flatten().collect();
        DMatrix::from_row_slice(m * n, self.p, &flat)
    }

    /// The rows of the samples in `range`, row-major.
    fn rows(&self, samples: &Samples, range: std::ops::Range<usize>) -> Vec<f64> {
        let n = self.chain.coordinates();
        let mut out = vec![0.0; range.len() * n * self.p];
        for (r, s) in range.enumerate() {
            let x = Split::new(&self.chain, &samples.q[s], &samples.qd[s], &samples.qdd[s]);
            let trig = f64::cos_sin(&x.q);
            let std = standard_regressor(
                &self.chain,
                &self.params,
                &x.state(&trig),
                self.options.coriolis,
            );
            for i in 0..n {
                let row = &mut out[(r * n + i) * self.p..(r * n + i + 1) * self.p];
                for (b, c) in self.carried.iter().enumerate() {
                    for (k, coefficient) in c {
                        row[*k] += coefficient * std[i][b];
                    }
                }
            }
        }
        out
    }
}

/// x from R x = Qᵀb (through R's SVD, for the rank's tolerance and the covariance), `(r, qtb)`
/// the QR reduction of `a x = b`; x and each entry's standard deviation.
fn solve(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    (r, qtb): (DMatrix<f64>, DVector<f64>),
) -> Result<(DVector<f64>, Vec<f64>), IdentifyError> {
    let svd = r.svd(true, true);
    let tolerance = 1e-14 * svd.singular_values.max();
    let x = svd.solve(&qtb, tolerance).map_err(IdentifyError::Solve)?;
    let residual = b - a * &x;
    let sigma2 = residual.norm_squared() / (a.nrows() - a.ncols()) as f64;
    let v = svd.v_t.as_ref().expect("V computed").transpose();
    let std = (0..a.ncols())
        .map(|k| {
            let s: f64 = (0..svd.singular_values.len())
                .map(|l| (v[(k, l)] / svd.singular_values[l]).powi(2))
                .sum();
            (sigma2 * s).sqrt()
        })
        .collect();
    Ok((x, std))
}

/// Least squares on the stacked regressor `y` (rows joint by joint, n per sample) and the
/// measured torques; `weighted` re-solves with each joint's rows scaled by 1/σ_j, σ_j² its
/// residual variance from the ordinary solution.
pub fn least_squares(
    y: &DMatrix<f64>,
    tau: &[Vec<f64>],
    weighted: bool,
) -> Result<Estimate, IdentifyError> {
    let Some(n) = tau.first().map(Vec::len) else {
        return Err(IdentifyError::NoSamples);
    };
    let (rows, p) = y.shape();
    if rows <= p {
        return Err(IdentifyError::TooFewSamples {
            samples: tau.len(),
            joints: n,
            equations: rows,
            parameters: p,
            needed: p / n.max(1) + 1,
        });
    }
    let t = DVector::from_iterator(rows, tau.iter().flatten().copied());
    let (r0, qtb0) = reduce(y, &t);
    let sv = r0.clone().singular_values();
    let (top, bottom) = (sv.max(), sv.min());
    let condition_number = top / bottom;
    if bottom.is_nan() || bottom <= 1e-12 * top {
        return Err(IdentifyError::NotExcited { condition_number });
    }
    let per_joint_rms = |x: &DVector<f64>| per_joint_rms(&(&t - y * x), n);
    let (mut pi, mut pi_std) = solve(y, &t, (r0, qtb0))?;
    let mut weights = None;
    if weighted {
        let rms = per_joint_rms(&pi);
        // A joint whose residual is zero (exact data) is weighted as if its residual were
        // 10⁻¹² of its torques' root mean square (of 1 N m, when they are smaller).
        let m = tau.len() as f64;
        let w: Vec<f64> = (0..n)
            .map(|i| {
                let scale = (tau.iter().map(|r| r[i] * r[i]).sum::<f64>() / m)
                    .sqrt()
                    .max(1.0);
                1.0 / rms[i].max(1e-12 * scale)
            })
            .collect();
        let mut a = y.clone();
        let mut b = t.clone();
        for r in 0..rows {
            a.row_mut(r).scale_mut(w[r % n]);
            b[r] *= w[r % n];
        }
        let reduced = reduce(&a, &b);
        (pi, pi_std) = solve(&a, &b, reduced)?;
        weights = Some(w);
    }
    Ok(Estimate {
        residual_rms: per_joint_rms(&pi),
        pi: pi.iter().copied().collect(),
        pi_std,
        condition_number,
        weights,
    })
}

/// The physically consistent fit (`consistent.rs`): the bodies, their base parameters and each
/// joint's residual with them.
pub struct ConsistentFit {
    pub bodies: Vec<consistent::Body>,
    /// The base parameters of the consistent set, in the standard parameterisation.
    pub pi: Vec<f64>,
    pub residual_rms: Vec<f64>,
}

/// Fits a physically consistent set of standard parameters to the samples (rows scaled by
/// `weights`, one per joint, when given), in the standard parameterisation whatever the file's.
pub fn consistent_fit(
    robot: &Robot,
    values: &[(Symbol, f64)],
    options: Options,
    samples: &Samples,
    weights: Option<&[f64]>,
) -> Result<ConsistentFit, IdentifyError> {
    use crate::dynamics::base::Parameterisation;
    let n = robot.dof();
    let linear = LinearModel::derive(robot, options, Parameterisation::Standard)?;
    let params: Vec<_> = linear.standard.iter().map(|(p, _)| *p).collect();
    let mut ev = Evaluator::new(values.iter().copied());
    // The file's values where it has them (a symbol without a value pulls towards 0).
    let prior: Vec<f64> = linear
        .standard
        .iter()
        .map(|(_, e)| ev.eval(*e).unwrap_or(0.0))
        .collect();
    // K: Π_b = Σ_s K_bs φ_s, Π linear in the standard parameters.
    let p = linear.parameters.len();
    let mut k = DMatrix::<f64>::zeros(p, params.len());
    for (s, param) in params.iter().enumerate() {
        let mut unit: Vec<(Symbol, f64)> = values.to_vec();
        unit.extend(
            params
                .iter()
                .map(|q| (q.symbol(), if q == param { 1.0 } else { 0.0 })),
        );
        let mut ev = Evaluator::new(unit);
        for b in 0..p {
            k[(b, s)] = ev.eval(linear.parameters[b])?;
        }
    }
    let mut y = stacked_regressor(robot, &linear, values, options, samples)?;
    let mut t = DVector::from_iterator(y.nrows(), samples.tau.iter().flatten().copied());
    let (y0, t0) = (y.clone(), t.clone());
    if let Some(w) = weights {
        for r in 0..y.nrows() {
            y.row_mut(r).scale_mut(w[r % n]);
            t[r] *= w[r % n];
        }
    }
    // ‖YΠ − τ‖² = ‖RΠ − Qᵀτ‖² + a constant.
    let (a, b) = reduce(&y, &t);
    let problem = consistent::Problem {
        params: &params,
        prior: &prior,
        k: &k,
        a: &a,
        b: &b,
    };
    let (phi, bodies) = problem.solve();
    let r = &t0 - &y0 * (&k * DVector::from_column_slice(&phi));
    let residual_rms = per_joint_rms(&r, n);
    Ok(ConsistentFit {
        pi: (&k * DVector::from_column_slice(&phi))
            .iter()
            .copied()
            .collect(),
        bodies,
        residual_rms,
    })
}

/// Householder QR of a tall matrix and Qᵀb: (R, the first p entries of Qᵀb), so that
/// ‖a x − b‖² = ‖R x − Qᵀb‖² + a constant, without forming the tall Q (R's singular values are
/// a's).
fn reduce(a: &DMatrix<f64>, b: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    (qr.r(), qtb.rows(0, a.ncols()).into_owned())
}

/// Per joint, the root mean square of a stacked residual (n rows per sample).
fn per_joint_rms(r: &DVector<f64>, n: usize) -> Vec<f64> {
    let m = (r.len() / n.max(1)) as f64;
    (0..n)
        .map(|i| (r.iter().skip(i).step_by(n).map(|x| x * x).sum::<f64>() / m).sqrt())
        .collect()
}
