//! Slotine–Li adaptive control simulated on the generated code.

use nalgebra::{SMatrix, SVector};
/// Slotine–Li adaptive control (examples/adaptive_control.rs) on the generated code: with
/// τ = Y_r·Π̂ − K_D s and dΠ̂/dt = −Γ Y_rᵀ s, V = ½ sᵀB s + ½ Π̃ᵀΓ⁻¹Π̃ never grows (dV/dt = −sᵀK_D s
/// needs Y_r·Π = B q̈_r + C q̇_r + g with Ḃ − 2C skew), sampled along an RK4 simulation of the
/// generated forward dynamics.
pub fn adaptive_lyapunov<const N: usize, const P: usize>(
    what: &str,
    (kd, dt, steps): (f64, f64, usize),
    y_r: impl Fn(
        &SVector<f64, N>,
        &SVector<f64, N>,
        &SVector<f64, N>,
        &SVector<f64, N>,
    ) -> SMatrix<f64, N, P>,
    fd: impl Fn(&SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
    b: impl Fn(&SVector<f64, N>) -> SMatrix<f64, N, N>,
    pi: SVector<f64, P>,
) {
    let (lambda, gamma) = (4.0, 0.5);
    let desired = |t: f64| {
        let w = SVector::<f64, N>::from_fn(|i, _| 0.6 + 0.25 * i as f64);
        (
            // About 0.8 rad: away from the Puma's wrist singularity at q5 = 0, where B's
            // smallest eigenvalue makes the loop stiff.
            w.map(|w| 0.8 + 0.3 * (w * t).sin()),
            w.map(|w| 0.3 * w * (w * t).cos()),
            w.map(|w| -0.3 * w * w * (w * t).sin()),
        )
    };
    // (s, dΠ̂/dt, q̈) at time t, state (q, q̇, Π̂).
    let step = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, p: &SVector<f64, P>| {
        let (q_d, qd_d, qdd_d) = desired(t);
        let qd_r = qd_d - (q - q_d) * lambda;
        let qdd_r = qdd_d - (qd - qd_d) * lambda;
        let s = qd - qd_r;
        let y = y_r(q, qd, &qd_r, &qdd_r);
        let tau = y * p - s * kd;
        (s, -(y.transpose() * s) * gamma, fd(q, qd, &tau))
    };
    let lyapunov = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, p: &SVector<f64, P>| {
        let (s, _, _) = step(t, q, qd, p);
        0.5 * (s.transpose() * b(q) * s)[0] + 0.5 / gamma * (p - pi).norm_squared()
    };
    let (mut q, mut qd, mut p) = (
        desired(0.0).0.map(|x| x + 0.2),
        SVector::<f64, N>::zeros(),
        pi * 0.5,
    );
    let v0 = lyapunov(0.0, &q, &qd, &p);
    let mut last = v0;
    for k in 0..steps {
        let t = k as f64 * dt;
        let f = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, p: &SVector<f64, P>| {
            let (_, dp, qdd) = step(t, q, qd, p);
            (*qd, qdd, dp)
        };
        let (a1, b1, c1) = f(t, &q, &qd, &p);
        let h = dt / 2.0;
        let (a2, b2, c2) = f(t + h, &(q + a1 * h), &(qd + b1 * h), &(p + c1 * h));
        let (a3, b3, c3) = f(t + h, &(q + a2 * h), &(qd + b2 * h), &(p + c2 * h));
        let (a4, b4, c4) = f(t + dt, &(q + a3 * dt), &(qd + b3 * dt), &(p + c3 * dt));
        q += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        qd += (b1 + b2 * 2.0 + b3 * 2.0 + b4) * (dt / 6.0);
        p += (c1 + c2 * 2.0 + c3 * 2.0 + c4) * (dt / 6.0);
        let v = lyapunov(t + dt, &q, &qd, &p);
        assert!(
            v.is_finite() && v <= last * (1.0 + 1e-9) + 1e-15,
            "{what}: V grew from {last:e} to {v:e} at t = {t}"
        );
        last = v;
    }
    assert!(
        last < 0.9 * v0,
        "{what}: V went from {v0:e} to {last:e} only"
    );
}

#[test]
fn slotine_li_adaptive_control_decreases_its_lyapunov_function() {
    let arm = super::pr_arm::PrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    adaptive_lyapunov(
        "pr_arm",
        (10.0, 1e-3, 2000),
        |q, qd, r, a| arm.regressor_slotine_li(q, qd, r, a),
        |q, qd, tau| arm.forward_dynamics(q, qd, tau),
        |q| arm.mass_matrix(q),
        arm.base_parameters(),
    );
    // The Puma's wrist inertias are 10⁻³: a smaller gain and step keep RK4 stable.
    let puma = super::puma560::Puma560;
    adaptive_lyapunov(
        "puma560",
        (0.5, 2e-4, 5000),
        |q, qd, r, a| puma.regressor_slotine_li(q, qd, r, a),
        |q, qd, tau| puma.forward_dynamics(q, qd, tau),
        |q| puma.mass_matrix(q),
        puma.base_parameters(),
    );
}
