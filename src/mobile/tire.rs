//! Lateral wheel–ground force models, as functions of the slip angle α (rad), positive force for
//! positive slip: the linear model, Fiala's brush model and Pacejka's Magic Formula.
//!
//! All three have slope C_α (the cornering stiffness, N/rad) at α = 0; the brush model and the
//! Magic Formula saturate at the friction limit μ·F_z.

/// The linear model for small slip angles: F_y = C_α·α.
pub fn linear(cornering_stiffness: f64, alpha: f64) -> f64 {
    cornering_stiffness * alpha
}

/// Fiala's brush model (a parabolic contact pressure, one friction coefficient): with z = tan α and
/// the full-sliding limit z_sl = 3μF_z/C_α,
/// F_y = C_α z − C_α²/(3μF_z)·|z|z + C_α³/(27μ²F_z²)·z³ for |z| < z_sl, and μF_z·sgn(α) beyond.
/// `mu` is the friction coefficient, `fz` the normal load (N, > 0).
pub fn fiala(cornering_stiffness: f64, mu: f64, fz: f64, alpha: f64) -> f64 {
    let c = cornering_stiffness;
    let limit = mu * fz;
    let z = alpha.tan();
    if limit <= 0.0 {
        return 0.0;
    }
    if z.abs() >= 3.0 * limit / c {
        return limit * alpha.signum();
    }
    c * z - c * c / (3.0 * limit) * z.abs() * z + c * c * c / (27.0 * limit * limit) * z * z * z
}

/// Pacejka's Magic Formula, F_y = D sin(C atan(B α − E(B α − atan(B α)))).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagicFormula {
    /// Stiffness factor B (1/rad).
    pub b: f64,
    /// Shape factor C (about 1.3 for lateral force).
    pub c: f64,
    /// Peak value D = μF_z (N).
    pub d: f64,
    /// Curvature factor E (≤ 1).
    pub e: f64,
}

impl MagicFormula {
    /// The factors for a cornering stiffness, a friction limit μF_z, a shape C and a curvature E:
    /// B = C_α / (C·D), so that the slope at zero is B·C·D = C_α.
    pub fn from_stiffness(cornering_stiffness: f64, mu: f64, fz: f64, c: f64, e: f64) -> Self {
        let d = mu * fz;
        MagicFormula {
            b: cornering_stiffness / (c * d),
            c,
            d,
            e,
        }
    }

    pub fn force(&self, alpha: f64) -> f64 {
        let bx = self.b * alpha;
        self.d * (self.c * (bx - self.e * (bx - bx.atan())).atan()).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const C_ALPHA: f64 = 80_000.0;
    const MU: f64 = 0.9;
    const FZ: f64 = 4_000.0;

    fn slope_at_zero(f: impl Fn(f64) -> f64) -> f64 {
        let h = 1e-7;
        (f(h) - f(-h)) / (2.0 * h)
    }

    #[test]
    fn slopes_at_zero_are_the_cornering_stiffness() {
        assert!((slope_at_zero(|a| linear(C_ALPHA, a)) - C_ALPHA).abs() < 1e-6 * C_ALPHA);
        assert!((slope_at_zero(|a| fiala(C_ALPHA, MU, FZ, a)) - C_ALPHA).abs() < 1e-5 * C_ALPHA);
        let mf = MagicFormula::from_stiffness(C_ALPHA, MU, FZ, 1.3, -0.5);
        assert!((slope_at_zero(|a| mf.force(a)) - C_ALPHA).abs() < 1e-5 * C_ALPHA);
    }

    #[test]
    fn forces_saturate_at_the_friction_limit() {
        let limit = MU * FZ;
        // Fiala: continuous at full sliding, flat beyond, odd, never above the limit.
        let alpha_sl = (3.0 * limit / C_ALPHA).atan();
        assert!((fiala(C_ALPHA, MU, FZ, alpha_sl * (1.0 - 1e-9)) - limit).abs() < 1e-3);
        assert_eq!(fiala(C_ALPHA, MU, FZ, 0.5), limit);
        assert_eq!(fiala(C_ALPHA, MU, FZ, -0.5), -limit);
        let mf = MagicFormula::from_stiffness(C_ALPHA, MU, FZ, 1.3, -0.5);
        let mut peak: f64 = 0.0;
        for k in 0..=1000 {
            let a = k as f64 * 1e-3;
            let (f, m) = (fiala(C_ALPHA, MU, FZ, a), mf.force(a));
            assert!(f <= limit + 1e-9 && m <= limit + 1e-9);
            assert!((fiala(C_ALPHA, MU, FZ, -a) + f).abs() < 1e-9);
            peak = peak.max(m);
        }
        // The Magic Formula reaches its peak D = μF_z.
        assert!((peak - limit).abs() < 1e-3 * limit, "peak {peak}");
    }
}
