//! Flatness-based trajectories of the bicycle and the unicycle (the seed's Exercise 4.1): with the
//! flat outputs z = (x, y), two cubics x(t) = Σ a_k t^k, y(t) = Σ b_k t^k join
//! q_i = (x_i, y_i, θ_i, v_i) at t = 0 to q_f at t = t_f. The coefficients come in closed form
//! from the seed's 4×4 solve, and the state and inputs are recovered from z and its derivatives:
//! θ = atan2(s ẏ, s ẋ), v = s √(ẋ² + ẏ²) with s = ±1 the direction of motion (that of v_f,
//! flipped at each stop before t_f),
//! φ = atan(ℓ(ẋÿ − ẏẍ)/v³) for the bicycle, ω = (ẋÿ − ẏẍ)/v² for the unicycle. The recovery is
//! singular where v = 0.
//!
//! The same expressions give the numbers here and the generated Rust code.

use super::MobileError;
use crate::expr::{diff, Evaluator, Expr, Normalizer, Symbol};
use crate::linalg::solve;

/// The models `flat` takes.
pub const MODELS: &[&str] = &["bicycle", "unicycle"];

/// The symbols of the boundary data, in the order of q_i, q_f, then t_f and ℓ.
pub const BOUNDARY: [&str; 8] = [
    "x_i", "y_i", "theta_i", "v_i", "x_f", "y_f", "theta_f", "v_f",
];

/// The plan in closed form over the boundary symbols, t_f, ℓ and the time t.
#[derive(Clone, Debug)]
pub struct FlatModel {
    pub model: String,
    /// a_0..a_3 and b_0..b_3 over x_i, ..., v_f, t_f.
    pub a: [Expr; 4],
    pub b: [Expr; 4],
    /// x(t), y(t), θ(t), v(t), and φ(t) (bicycle) or ω(t) (unicycle).
    pub trajectory: [Expr; 5],
    /// The name of the last column: `phi` or `omega`.
    pub input: &'static str,
}

/// One sample of the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub v: f64,
    /// φ (bicycle) or ω (unicycle).
    pub input: f64,
}

fn sym(s: &str) -> Expr {
    Expr::sym(s)
}

/// Derives the closed form of the plan for `model`.
pub fn flat_model(model: &str) -> Result<FlatModel, MobileError> {
    if !MODELS.contains(&model) {
        return Err(MobileError::UnknownModel {
            model: model.to_string(),
            what: Some("flat"),
            expected: MODELS,
        });
    }
    let b: Vec<Expr> = BOUNDARY.iter().map(|s| sym(s)).collect();
    let (xi, yi, thi, vi, xf, yf, thf, vf) = (b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]);
    let tf = sym("t_f");
    let mut norm = Normalizer::new();
    // z(0) and ż(0) fix the first two coefficients.
    let (a0, a1) = (xi, vi * thi.cos());
    let (b0, b1) = (yi, vi * thi.sin());
    // The seed's system for (a2, a3, b2, b3).
    let z = Expr::zero();
    let m = vec![
        vec![tf.powi(2), tf.powi(3), z, z],
        vec![z, z, tf.powi(2), tf.powi(3)],
        vec![tf * Expr::int(2), tf.powi(2) * Expr::int(3), z, z],
        vec![z, z, tf * Expr::int(2), tf.powi(2) * Expr::int(3)],
    ];
    let rhs = [
        xf - a0 - a1 * tf,
        yf - b0 - b1 * tf,
        vf * thf.cos() - a1,
        vf * thf.sin() - b1,
    ];
    let s = solve(&m, &rhs).ok_or(MobileError::Singular("boundary system"))?;
    let a = [a0, a1, s[0], s[1]];
    let bc = [b0, b1, s[2], s[3]];
    let t = Symbol::new("t");
    let cubic = |c: &[Expr; 4]| {
        Expr::add_all(
            c.iter()
                .enumerate()
                .map(|(k, ck)| *ck * Expr::symbol(t).powi(k as i64))
                .collect::<Vec<_>>(),
        )
    };
    let (x, y) = (cubic(&a), cubic(&bc));
    let (xd, yd) = (diff(x, t), diff(y, t));
    let (xdd, ydd) = (diff(xd, t), diff(yd, t));
    // s = +1 moving forward, −1 in reverse: the sign of v.
    let dir = sym("s");
    let theta = Expr::atan2(dir * yd, dir * xd);
    let speed2 = xd * xd + yd * yd;
    let v = dir * speed2.sqrt();
    let curvature_num = xd * ydd - yd * xdd;
    let (last, input) = if model == "bicycle" {
        ((sym("l") * curvature_num / v.powi(3)).atan(), "phi")
    } else {
        (curvature_num / speed2, "omega")
    };
    let simplify = |n: &mut Normalizer, e: [Expr; 4]| e.map(|x| n.normalize(x));
    Ok(FlatModel {
        model: model.to_string(),
        a: simplify(&mut norm, a),
        b: simplify(&mut norm, bc),
        trajectory: [x, y, theta, v, last],
        input,
    })
}

/// The numbers of one plan.
#[derive(Clone, Debug)]
pub struct FlatPlan {
    pub model: FlatModel,
    pub qi: [f64; 4],
    pub qf: [f64; 4],
    pub tf: f64,
    pub l: f64,
    pub a: [f64; 4],
    pub b: [f64; 4],
    /// The times in [0, t_f] where the plan stops (`singularities`).
    stops: Vec<f64>,
}

impl FlatPlan {
    /// Evaluates the closed form at the boundary data.
    pub fn new(
        model: &str,
        qi: [f64; 4],
        qf: [f64; 4],
        tf: f64,
        l: f64,
    ) -> Result<FlatPlan, MobileError> {
        if !(tf.is_finite() && tf > 0.0) {
            return Err(MobileError::FinalTime(tf));
        }
        if qi.iter().chain(&qf).any(|v| !v.is_finite()) || !l.is_finite() {
            return Err(MobileError::NotFinite);
        }
        let model = flat_model(model)?;
        let mut ev = Evaluator::new(Self::values(&qi, &qf, tf, l));
        let mut coefficients = |c: &[Expr; 4]| -> Result<[f64; 4], MobileError> {
            let mut out = [0.0; 4];
            for (o, e) in out.iter_mut().zip(c) {
                *o = ev.eval(*e).map_err(|u| MobileError::Unbound(u.0))?;
            }
            Ok(out)
        };
        let a = coefficients(&model.a)?;
        let b = coefficients(&model.b)?;
        Ok(FlatPlan {
            model,
            qi,
            qf,
            tf,
            l,
            a,
            b,
            stops: stops(&a, &b, tf),
        })
    }

    fn values(qi: &[f64; 4], qf: &[f64; 4], tf: f64, l: f64) -> Vec<(Symbol, f64)> {
        let mut v: Vec<(Symbol, f64)> = BOUNDARY
            .iter()
            .zip(qi.iter().chain(qf))
            .map(|(s, x)| (Symbol::new(s), *x))
            .collect();
        v.push((Symbol::new("t_f"), tf));
        v.push((Symbol::new("l"), l));
        v
    }

    /// The state and input at time t (from the same expressions as the generated code).
    pub fn sample(&self, t: f64) -> Sample {
        let mut values = Self::values(&self.qi, &self.qf, self.tf, self.l);
        values.push((Symbol::new("t"), t));
        values.push((Symbol::new("s"), self.direction_at(t)));
        let mut ev = Evaluator::new(values);
        let mut at = |e: Expr| ev.eval(e).unwrap_or(f64::NAN);
        let [x, y, theta, v, input] = self.model.trajectory.map(&mut at);
        Sample {
            t,
            x,
            y,
            theta,
            v,
            input,
        }
    }

    /// Times in [0, t_f] where ẋ = ẏ = 0, so v = 0 and the recovery is singular (a sign change of
    /// the boundary speeds forces one).
    pub fn singularities(&self) -> Vec<f64> {
        self.stops.clone()
    }

    /// The direction of motion at t (±1): that of the final speed, flipped at each stop between
    /// t and t_f (that of the initial speed when the final one is zero).
    pub fn direction_at(&self, t: f64) -> f64 {
        let stops = &self.stops;
        let flips = |n: usize| if n.is_multiple_of(2) { 1.0 } else { -1.0 };
        if self.qf[3] != 0.0 {
            let n = stops.iter().filter(|&&s| s > t && s < self.tf).count();
            self.qf[3].signum() * flips(n)
        } else {
            let n = stops.iter().filter(|&&s| s > 0.0 && s < t).count();
            let start = if self.qi[3] != 0.0 {
                self.qi[3].signum()
            } else {
                1.0
            };
            start * flips(n)
        }
    }

    /// The plan passes through v = 0 because the boundary speeds have opposite signs.
    pub fn reverses(&self) -> bool {
        self.qi[3] * self.qf[3] < 0.0
    }
}

/// The times in [0, t_f] where ẋ = ẏ = 0 for the cubics of coefficients a and b.
fn stops(a: &[f64; 4], b: &[f64; 4], tf: f64) -> Vec<f64> {
    let d = |c: &[f64; 4]| [c[1], 2.0 * c[2], 3.0 * c[3]];
    let (dx, dy) = (d(a), d(b));
    let eval = |p: &[f64; 3], t: f64| p[0] + t * (p[1] + t * p[2]);
    let scale = dx
        .iter()
        .chain(&dy)
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let tol = 1e-9 * scale * (1.0 + tf * tf);
    let mut candidates = roots(&dx, tf);
    if dx.iter().all(|c| c.abs() <= tol) {
        candidates = roots(&dy, tf);
    }
    let mut out: Vec<f64> = candidates
        .into_iter()
        .filter(|&t| eval(&dx, t).abs() <= tol && eval(&dy, t).abs() <= tol)
        .collect();
    if dx.iter().chain(&dy).all(|c| c.abs() <= tol) {
        out = vec![0.0];
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * tf);
    out
}

/// Real roots in [0, t_f] of c0 + c1 t + c2 t².
fn roots(c: &[f64; 3], tf: f64) -> Vec<f64> {
    let inside = |t: f64| (-1e-12 * tf..=tf * (1.0 + 1e-12)).contains(&t);
    let mut out = Vec::new();
    if c[2].abs() <= 1e-300 {
        if c[1] != 0.0 {
            out.push(-c[0] / c[1]);
        } else if c[0] == 0.0 {
            out.push(0.0);
        }
    } else {
        let disc = c[1] * c[1] - 4.0 * c[2] * c[0];
        if disc >= 0.0 {
            let r = disc.sqrt();
            // The stable pair of quadratic roots.
            let sign = if c[1] >= 0.0 { 1.0 } else { -1.0 };
            let qq = -0.5 * (c[1] + sign * r);
            if qq != 0.0 {
                out.push(qq / c[2]);
                out.push(c[0] / qq);
            } else {
                out.push(0.0);
            }
        }
    }
    out.into_iter()
        .filter(|t| inside(*t))
        .map(|t| t.clamp(0.0, tf))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{equivalent, parse};

    #[test]
    fn the_seeds_closed_form() {
        let m = flat_model("bicycle").unwrap();
        assert_eq!(m.a[0].to_string(), "x_i");
        assert!(equivalent(m.a[1], parse("v_i*cos(theta_i)").unwrap()));
        assert!(equivalent(m.b[1], parse("v_i*sin(theta_i)").unwrap()));
        let x = "(x_f - x_i - v_i*cos(theta_i)*t_f)";
        let vx = "(v_f*cos(theta_f) - v_i*cos(theta_i))";
        assert!(equivalent(
            m.a[2],
            parse(&format!("(3*{x} - {vx}*t_f)/t_f^2")).unwrap()
        ));
        assert!(equivalent(
            m.a[3],
            parse(&format!("({vx}*t_f - 2*{x})/t_f^3")).unwrap()
        ));
    }

    #[test]
    fn the_plan_meets_both_boundary_states() {
        let p = FlatPlan::new(
            "bicycle",
            [0.0, 0.0, 0.0, 1.0],
            [4.0, 3.0, 0.5, 2.0],
            5.0,
            2.0,
        )
        .unwrap();
        let (s0, s1) = (p.sample(0.0), p.sample(5.0));
        for (got, want) in [
            (s0.x, 0.0),
            (s0.y, 0.0),
            (s0.theta, 0.0),
            (s0.v, 1.0),
            (s1.x, 4.0),
            (s1.y, 3.0),
            (s1.theta, 0.5),
            (s1.v, 2.0),
        ] {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        assert!(p.singularities().is_empty());
        assert!(!p.reverses());
        // Reverse motion: negative speeds at both ends.
        let r = FlatPlan::new(
            "unicycle",
            [0.0, 0.0, 0.0, -1.0],
            [-4.0, 1.0, 0.3, -1.0],
            4.0,
            1.0,
        )
        .unwrap();
        let e = r.sample(4.0);
        assert!((e.theta - 0.3).abs() < 1e-12 && (e.v + 1.0).abs() < 1e-12);
    }

    #[test]
    fn stops_are_reported() {
        // Starting at rest: v = 0 at t = 0.
        let p = FlatPlan::new(
            "bicycle",
            [0.0, 0.0, 0.0, 0.0],
            [4.0, 0.0, 0.0, 1.0],
            4.0,
            1.0,
        )
        .unwrap();
        assert_eq!(p.singularities(), vec![0.0]);
        // Going out and back along a line: ẋ = 0 at the turning point.
        let p = FlatPlan::new(
            "bicycle",
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, -1.0],
            2.0,
            1.0,
        )
        .unwrap();
        let s = p.singularities();
        assert_eq!(s.len(), 1);
        assert!((s[0] - 1.0).abs() < 1e-12, "{s:?}");
        assert!(p.reverses());
        // Out at +1, back at −1: the heading stays 0 and the speed changes sign at the stop.
        let (a, b) = (p.sample(0.5), p.sample(1.5));
        assert!(
            a.theta.abs() < 1e-12 && b.theta.abs() < 1e-12,
            "{a:?} {b:?}"
        );
        assert!(a.v > 0.0 && b.v < 0.0);
    }
}
