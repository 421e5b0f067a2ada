//! Excitation trajectories: a finite Fourier series per joint (Swevers et al., 1997),
//! q_j(t) = q0_j + Σ_k (a_jk sin(kωt) − b_jk cos(kωt))/(kω), ω = 2π/T, whose stacked base
//! regressor over one period has the least condition number found within the joint limits.
//!
//! Every candidate is made feasible before it is scored: each joint's harmonics are scaled down
//! until its position range, speed and acceleration fit, and q0 centres the range. The search
//! is seeded random starts, then a pattern search with shrinking steps on the best, so the same
//! seed gives the same trajectory.

use super::data::Samples;
use super::Stacker;
use crate::dynamics::base::LinearModel;
use crate::dynamics::Options;
use crate::expr::Symbol;
use crate::linalg::relations::Rng;
use crate::model::Robot;

/// Per joint: position bounds, speed and acceleration limits.
#[derive(Clone, Debug)]
pub struct Limits {
    pub q_min: Vec<f64>,
    pub q_max: Vec<f64>,
    pub qd_max: Vec<f64>,
    pub qdd_max: Vec<f64>,
}

impl Limits {
    /// |q| ≤ 1.5, |q̇| ≤ 1.5, |q̈| ≤ 3 for every joint (rad or m, per second).
    pub fn default_for(n: usize) -> Limits {
        Limits {
            q_min: vec![-1.5; n],
            q_max: vec![1.5; n],
            qd_max: vec![1.5; n],
            qdd_max: vec![3.0; n],
        }
    }
}

/// A Fourier trajectory: period, per joint q0 and the harmonics' (a_k, b_k).
#[derive(Clone, Debug)]
pub struct Fourier {
    pub period: f64,
    pub q0: Vec<f64>,
    pub a: Vec<Vec<f64>>,
    pub b: Vec<Vec<f64>>,
}

impl Fourier {
    /// (q, q̇, q̈) of joint j at time t.
    pub fn at(&self, j: usize, t: f64) -> (f64, f64, f64) {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let (mut q, mut qd, mut qdd) = (self.q0[j], 0.0, 0.0);
        for (k, (a, b)) in self.a[j].iter().zip(&self.b[j]).enumerate() {
            let kw = (k + 1) as f64 * w;
            let (s, c) = (kw * t).sin_cos();
            q += (a * s - b * c) / kw;
            qd += a * c + b * s;
            qdd += kw * (-a * s + b * c);
        }
        (q, qd, qdd)
    }

    /// The trajectory at `m` evenly spaced times over one period (torques left at zero).
    pub fn samples(&self, m: usize) -> Samples {
        let n = self.q0.len();
        let t: Vec<f64> = (0..m).map(|i| self.period * i as f64 / m as f64).collect();
        let mut s = Samples {
            t: t.clone(),
            q: vec![vec![0.0; n]; m],
            qd: vec![vec![0.0; n]; m],
            qdd: vec![vec![0.0; n]; m],
            tau: vec![vec![0.0; n]; m],
            estimated: None,
        };
        for (i, ti) in t.iter().enumerate() {
            for j in 0..n {
                (s.q[i][j], s.qd[i][j], s.qdd[i][j]) = self.at(j, *ti);
            }
        }
        s
    }

    /// The same harmonics scaled per joint to fit `limits` (checked on `m` samples), q0
    /// centring each joint's range.
    pub fn feasible(&self, limits: &Limits, m: usize) -> Fourier {
        let mut out = self.clone();
        let n = self.q0.len();
        for j in 0..n {
            out.q0[j] = 0.0;
            let (mut lo, mut hi, mut v, mut acc) = (f64::MAX, f64::MIN, 0.0f64, 0.0f64);
            for i in 0..m {
                let (q, qd, qdd) = out.at(j, self.period * i as f64 / m as f64);
                (lo, hi) = (lo.min(q), hi.max(q));
                v = v.max(qd.abs());
                acc = acc.max(qdd.abs());
            }
            let range = limits.q_max[j] - limits.q_min[j];
            // A 2 % margin for the peaks between samples.
            let scale = [
                range / (hi - lo),
                limits.qd_max[j] / v,
                limits.qdd_max[j] / acc,
            ]
            .into_iter()
            .filter(|x| x.is_finite())
            .fold(1.0f64, f64::min)
                * 0.98;
            for k in 0..self.a[j].len() {
                out.a[j][k] *= scale;
                out.b[j][k] *= scale;
            }
            out.q0[j] = (limits.q_min[j] + limits.q_max[j]) / 2.0 - scale * (lo + hi) / 2.0;
        }
        out
    }
}

/// The search's result: the trajectory, its condition number, the first random start's (a
/// random Fourier trajectory within the limits) and the best random start's.
pub struct Excitation {
    pub trajectory: Fourier,
    pub condition_number: f64,
    pub random_condition_number: f64,
    pub best_random_condition_number: f64,
    pub evaluations: usize,
}

/// Samples per period that the limits are checked on: 40 per period of the highest harmonic
/// (a sampled peak is then within about 1 % of the true one; the scaling keeps a 2 % margin).
pub fn limit_samples(harmonics: usize) -> usize {
    SAMPLES.max(40 * harmonics)
}

/// How many samples per period score a candidate.
pub const SAMPLES: usize = 100;

/// Searches the trajectory of `harmonics` harmonics and period `period` with the least condition
/// number of the stacked base regressor.
#[allow(clippy::too_many_arguments)]
pub fn excite(
    robot: &Robot,
    linear: &LinearModel,
    values: &[(Symbol, f64)],
    period: f64,
    harmonics: usize,
    limits: &Limits,
    seed: u64,
    budget: usize,
) -> Result<Excitation, super::IdentifyError> {
    let n = robot.dof();
    let mut rng = Rng::new(seed);
    let stacker = Stacker::new(robot, linear, values, Options::default())?;
    let check = limit_samples(harmonics);
    let score = |f: &Fourier| -> (f64, Fourier) {
        let f = f.feasible(limits, check);
        let y = stacker.stack(&f.samples(SAMPLES));
        // From the eigenvalues of YᵀY (p × p), far cheaper than the SVD of Y and exact enough
        // for the condition numbers a search compares (up to about 10⁷).
        let ev = (y.transpose() * &y).symmetric_eigenvalues();
        let c = (ev.max() / ev.min()).sqrt();
        (if c.is_finite() { c } else { f64::MAX }, f)
    };
    let random = |rng: &mut Rng| Fourier {
        period,
        q0: vec![0.0; n],
        a: (0..n)
            .map(|_| (0..harmonics).map(|_| 2.0 * rng.uniform() - 1.0).collect())
            .collect(),
        b: (0..n)
            .map(|_| (0..harmonics).map(|_| 2.0 * rng.uniform() - 1.0).collect())
            .collect(),
    };
    let starts = (budget / 10).max(1);
    let (mut best_c, mut best) = score(&random(&mut rng));
    let mut evaluations = 1;
    let random_condition_number = best_c;
    for _ in 1..starts {
        let (c, f) = score(&random(&mut rng));
        evaluations += 1;
        if c < best_c {
            (best_c, best) = (c, f);
        }
    }
    let best_random_condition_number = best_c;
    let (best, best_c, searched) =
        pattern_search(best, best_c, &score, budget.saturating_sub(evaluations));
    Ok(Excitation {
        trajectory: best,
        condition_number: best_c,
        random_condition_number,
        best_random_condition_number,
        evaluations: evaluations + searched,
    })
}

/// Pattern search from `best` (condition number `best_c`): each coefficient up and down by the
/// step, the step halving when no move helps, for at most `budget` evaluations of `score`. The
/// best trajectory, its condition number and the evaluations made.
fn pattern_search(
    mut best: Fourier,
    mut best_c: f64,
    score: &dyn Fn(&Fourier) -> (f64, Fourier),
    budget: usize,
) -> (Fourier, f64, usize) {
    let (n, harmonics) = (best.a.len(), best.a.first().map_or(0, Vec::len));
    let mut evaluations = 0;
    let mut step = 0.5;
    'search: while evaluations < budget && step > 1e-3 {
        let mut moved = false;
        for j in 0..n {
            for k in 0..harmonics {
                for which in 0..2 {
                    for sign in [1.0, -1.0] {
                        if evaluations >= budget {
                            break 'search;
                        }
                        let mut f = best.clone();
                        let c = if which == 0 {
                            &mut f.a[j][k]
                        } else {
                            &mut f.b[j][k]
                        };
                        *c += sign * step * c.abs().max(0.1);
                        let (cf, ff) = score(&f);
                        evaluations += 1;
                        if cf < best_c {
                            (best_c, best) = (cf, ff);
                            moved = true;
                        }
                    }
                }
            }
        }
        if !moved {
            step /= 2.0;
        }
    }
    (best, best_c, evaluations)
}
