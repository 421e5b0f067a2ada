//! Whole-body quantities of a quadruped on a floating base with the generated code
//! (tests/generated/solo12.rs, from `denavit generate examples/urdf/solo12.urdf --floating-base`):
//! at a standing pose, the bias forces C(q, v)v + g(q) while the robot moves, the centre of mass
//! and the centroidal momentum h_G = A_G(q)v, and the static balance on four feet: foot forces f
//! with the base rows of g(q) = Σ_k J_kᵀ f_k (the minimum-norm solution), then the joint torques
//! τ = g_J − Σ_k J_k,Jᵀ f_k that hold the pose; the vertical forces sum to the weight.
//!
//! q = [x, y, z, qx, qy, qz, qw, joints] (NQ = 19), v = [base linear, angular (base frame),
//! joint rates] (NV = 18).
//!
//! cargo run --release --example quadruped_whole_body

#[allow(dead_code, clippy::all)]
mod solo12 {
    include!("../tests/generated/solo12.rs");
}
use nalgebra::{DMatrix, DVector, SVector};
use solo12::{Solo, SoloLink};

fn main() {
    let robot = Solo;
    // Standing: the base level 0.3 m up, each leg's hip and knee bent.
    let mut q = SVector::<f64, 19>::zeros();
    q[2] = 0.3;
    q[6] = 1.0;
    let legs = [(0.8, -1.6), (0.8, -1.6), (-0.8, 1.6), (-0.8, 1.6)];
    for (k, (hip, knee)) in legs.iter().enumerate() {
        q[7 + 3 * k + 1] = *hip;
        q[7 + 3 * k + 2] = *knee;
    }
    // Moving: the base turning and walking forward, the legs swinging.
    let mut v = SVector::<f64, 18>::zeros();
    v[0] = 0.5;
    v[5] = 0.3;
    for k in 0..4 {
        v[6 + 3 * k + 1] = if k % 2 == 0 { 1.0 } else { -1.0 };
    }
    let bias = robot.inverse_dynamics(&q, &v, &SVector::zeros());
    println!(
        "bias forces C(q, v)v + g(q), base wrench: {:.3?}",
        &bias.as_slice()[..6]
    );
    println!(
        "                            joints:      {:.3?}",
        &bias.as_slice()[6..]
    );
    let com = robot.center_of_mass(&q);
    let h = robot.centroidal_momentum_matrix(&q) * v;
    println!("centre of mass: {:.4?}", com.as_slice());
    println!("centroidal momentum h_G = A_G v: {:.4?}", h.as_slice());

    // Static balance: the base rows of g = Σ J_kᵀ f_k, f_k the force at foot k (world axes).
    let g = robot.gravity(&q);
    let feet = [
        SoloLink::FlFoot,
        SoloLink::FrFoot,
        SoloLink::HlFoot,
        SoloLink::HrFoot,
    ];
    let jacobians: Vec<_> = feet.iter().map(|f| robot.link_jacobian(&q, *f)).collect();
    // J_c: 12 × 18, the feet's linear velocities.
    let jc = DMatrix::from_fn(12, 18, |r, c| jacobians[r / 3][(r % 3, c)]);
    let base = jc.columns(0, 6).transpose(); // 6 × 12
    let g_base = DVector::from_iterator(6, g.iter().take(6).copied());
    let f = base
        .clone()
        .svd(true, true)
        .solve(&g_base, 1e-12)
        .expect("the feet span the base's wrench");
    let tau =
        DVector::from_iterator(12, g.iter().skip(6).copied()) - jc.columns(6, 12).transpose() * &f;
    let weight: f64 = (0..4).map(|k| f[3 * k + 2]).sum();
    let mass = robot.mass_matrix(&q)[(0, 0)];
    println!("foot forces (N, world axes): {:.2?}", f.as_slice());
    println!(
        "sum of vertical forces {weight:.4} N = weight {:.4} N",
        mass * 9.81
    );
    println!(
        "joint torques holding the pose (N m): {:.3?}",
        tau.as_slice()
    );
    assert!((weight - mass * 9.81).abs() < 1e-9 * weight.abs());
}
