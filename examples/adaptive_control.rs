//! Slotine–Li adaptive control of the seed's PR arm with the generated code
//! (tests/generated/pr_arm.rs, from `denavit generate examples/pr_arm.toml`): the controller knows
//! the model's structure (`regressor_slotine_li`) but starts with wrong base parameters Π̂ and
//! learns them while it tracks a trajectory.
//!
//! q̃ = q − q_d, q̇_r = q̇_d − Λq̃, q̈_r = q̈_d − Λ(q̇ − q̇_d), s = q̇ − q̇_r,
//! τ = Y_r(q, q̇, q̇_r, q̈_r)·Π̂ − K_D s,   dΠ̂/dt = −Γ Y_rᵀ s.
//!
//! With C of the Christoffel symbols (Ḃ − 2C skew), V = ½ sᵀB s + ½ Π̃ᵀΓ⁻¹Π̃ has dV/dt = −sᵀK_D s:
//! the tracking error goes to zero. The plant is the generated `forward_dynamics` with the true
//! parameters, integrated by the classical Runge–Kutta method at 1 kHz.
//!
//! cargo run --release --example adaptive_control

#[allow(dead_code, clippy::all)]
mod pr_arm {
    include!("../tests/generated/pr_arm.rs");
}
use nalgebra::{SMatrix, SVector};
use pr_arm::PrArm;

type V2 = SVector<f64, 2>;
type V3 = SVector<f64, 3>;

/// The desired trajectory q_d(t) and its first two derivatives.
fn desired(t: f64) -> (V2, V2, V2) {
    let (w1, w2) = (1.3, 0.7);
    (
        V2::new(0.2 * (w1 * t).sin(), 0.8 * (w2 * t).sin()),
        V2::new(0.2 * w1 * (w1 * t).cos(), 0.8 * w2 * (w2 * t).cos()),
        V2::new(
            -0.2 * w1 * w1 * (w1 * t).sin(),
            -0.8 * w2 * w2 * (w2 * t).sin(),
        ),
    )
}

/// The Slotine–Li law: τ and dΠ̂/dt at a state.
fn control(arm: &PrArm, t: f64, q: &V2, qd: &V2, pi_hat: &V3) -> (V2, V3, V2) {
    let (lambda, kd) = (5.0, 20.0);
    let gamma = SMatrix::<f64, 3, 3>::from_diagonal(&V3::new(2.0, 2.0, 2.0));
    let (q_d, qd_d, qdd_d) = desired(t);
    let qd_r = qd_d - (q - q_d) * lambda;
    let qdd_r = qdd_d - (qd - qd_d) * lambda;
    let s = qd - qd_r;
    let y = arm.regressor_slotine_li(q, qd, &qd_r, &qdd_r);
    let tau = y * pi_hat - s * kd;
    let dpi = -(gamma * y.transpose() * s);
    (tau, dpi, s)
}

/// The closed loop's state [q, q̇, Π̂] and its time derivative.
fn derivative(arm: &PrArm, t: f64, x: &SVector<f64, 7>) -> SVector<f64, 7> {
    let (q, qd) = (V2::new(x[0], x[1]), V2::new(x[2], x[3]));
    let pi_hat = V3::new(x[4], x[5], x[6]);
    let (tau, dpi, _) = control(arm, t, &q, &qd, &pi_hat);
    let qdd = arm.forward_dynamics(&q, &qd, &tau);
    SVector::<f64, 7>::from_column_slice(&[qd[0], qd[1], qdd[0], qdd[1], dpi[0], dpi[1], dpi[2]])
}

fn main() {
    let arm = PrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    let pi = arm.base_parameters();
    // The controller's first guess: every base parameter half its value.
    let mut x = SVector::<f64, 7>::from_column_slice(&[
        0.1,
        -0.3,
        0.0,
        0.0,
        0.5 * pi[0],
        0.5 * pi[1],
        0.5 * pi[2],
    ]);
    let dt = 1e-3;
    println!(
        "   t     |q - q_d|    |s|        V        Pi_hat (true Pi = [{:.3}, {:.3}, {:.3}])",
        pi[0], pi[1], pi[2]
    );
    for step in 0..=20_000 {
        let t = step as f64 * dt;
        if step % 2000 == 0 {
            let (q_d, _, _) = desired(t);
            let (q, qd) = (V2::new(x[0], x[1]), V2::new(x[2], x[3]));
            let pi_hat = V3::new(x[4], x[5], x[6]);
            let (_, _, s) = control(&arm, t, &q, &qd, &pi_hat);
            // The Lyapunov function, non-increasing: ½ sᵀB s + ½ Π̃ᵀΓ⁻¹Π̃ (Γ = 2·1).
            let v = 0.5 * (s.transpose() * arm.mass_matrix(&q) * s)[0]
                + 0.25 * (pi_hat - pi).norm_squared();
            println!(
                "{t:5.1}   {:9.2e}   {:9.2e}   {v:9.3e}   [{:.3}, {:.3}, {:.3}]",
                (q - q_d).norm(),
                s.norm(),
                x[4],
                x[5],
                x[6]
            );
        }
        let k1 = derivative(&arm, t, &x);
        let k2 = derivative(&arm, t + dt / 2.0, &(x + k1 * (dt / 2.0)));
        let k3 = derivative(&arm, t + dt / 2.0, &(x + k2 * (dt / 2.0)));
        let k4 = derivative(&arm, t + dt, &(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
}
