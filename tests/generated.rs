//! The generated code (tests/generated/, checked in, reviewed like a snapshot) compiled and
//! compared with the engine: B, C, C q̇, g, τ, forward dynamics and B⁻¹, the energies, Y·Π = τ, pd_gravity, computed_torque, the pose and the
//! Jacobian, to 1e-12; and a golden check that regenerating gives the same bytes.
#![allow(clippy::needless_range_loop)]

mod support;

mod pr_arm {
    include!("generated/pr_arm.rs");
}
mod puma560 {
    include!("generated/puma560.rs");

    /// The generated one-pass `sin_cos` against the library's sine and cosine: within 3·10⁻¹⁶ on
    /// a million angles up to 10⁵ rad, on and next to multiples of π/2, and through the library
    /// beyond (and for NaN).
    #[test]
    fn sin_cos_matches_the_library() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = (0..1_000_000)
            .map(|_| (2.0 * next() - 1.0) * 10f64.powf(5.0 * next()))
            .collect();
        for k in -2000..=2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_2;
            xs.extend([x, f64::from_bits(x.to_bits() + 1), x + 1e-9, x - 3e-7]);
        }
        xs.extend([
            0.0,
            -0.0,
            99_999.9,
            100_000.0,
            -1.0e9,
            1.0e300,
            f64::MIN_POSITIVE,
        ]);
        let mut worst = (0.0f64, 0.0);
        for &x in &xs {
            let (sin, cos) = Puma560::__sin_cos(x);
            let e = (sin - x.sin()).abs().max((cos - x.cos()).abs());
            if e > worst.0 {
                worst = (e, x);
            }
        }
        assert!(worst.0 <= 3e-16, "error {:e} at x = {}", worst.0, worst.1);
        let (sin, cos) = Puma560::__sin_cos(f64::NAN);
        assert!(sin.is_nan() && cos.is_nan());
    }
}
mod panda {
    include!("generated/panda.rs");
}
/// A test arm whose C(q, q̇) has vector code: DH, prismatic joints, offsets, a generic twist,
/// symbolic length and mass, a rotor and friction (tests/data/mixed7.toml).
mod mixed7 {
    include!("generated/mixed7.rs");
}
/// A branched robot (tests/data/tree5.toml): two arms on a yaw joint, a symbolic mass, a rotor
/// and friction.
mod tree5 {
    include!("generated/tree5.rs");
}

/// URDF robots: an arm (the UR5) and a 16-joint tree (the Allegro hand).
mod ur5 {
    include!("generated/ur5.rs");
}
mod allegro_right_hand {
    include!("generated/allegro_right_hand.rs");
}

use denavit::chain::Chain;
use denavit::dynamics::{inverse_dynamics, state_values, Dynamics, Options, Terms};
use denavit::expr::Symbol;
use denavit::kinematics::{end_effector_jacobian, forward_kinematics};
use denavit::model::Robot;
use nalgebra::{SMatrix, SVector};
use support::{data_robot, example, random_state, rel_err, root};

const TOL: f64 = 1e-12;

/// The generated functions of one robot, behind one interface for the checks.
trait Generated<const N: usize> {
    fn b(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    fn c(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    fn c_qd(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N>;
    fn fd(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    fn b_inv(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    fn energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> (f64, f64);
    #[allow(clippy::type_complexity)]
    fn dtau(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>);
    fn g(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
    fn tau(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    fn y_pi(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    fn tau_base(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    fn pd(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdes: &SVector<f64, N>,
        kp: &SVector<f64, N>,
        kd: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    #[allow(clippy::too_many_arguments)]
    fn ct(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        q_des: &SVector<f64, N>,
        qd_des: &SVector<f64, N>,
        qdd_des: &SVector<f64, N>,
        kp: &SVector<f64, N>,
        kd: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    /// Y_r·Π with the generated base parameters.
    fn y_ref_pi(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qd_r: &SVector<f64, N>,
        qdd_r: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    /// (y_T·Π, y_U·Π).
    fn energy_pi(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> (f64, f64);
    fn pose(&self, q: &SVector<f64, N>) -> SMatrix<f64, 4, 4>;
    fn jac(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N>;
}

macro_rules! generated {
    ($t:ty, $n:literal) => {
        impl Generated<$n> for $t {
            fn b(&self, q: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                self.mass_matrix(q)
            }
            fn c(&self, q: &SVector<f64, $n>, qd: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                self.coriolis_matrix(q, qd)
            }
            fn c_qd(&self, q: &SVector<f64, $n>, qd: &SVector<f64, $n>) -> SVector<f64, $n> {
                self.coriolis_vector(q, qd)
            }
            fn fd(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                tau: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.forward_dynamics(q, qd, tau)
            }
            fn b_inv(&self, q: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                self.mass_matrix_inverse(q)
            }
            fn energy(&self, q: &SVector<f64, $n>, qd: &SVector<f64, $n>) -> (f64, f64) {
                (self.kinetic_energy(q, qd), self.potential_energy(q))
            }
            fn dtau(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qdd: &SVector<f64, $n>,
            ) -> (SMatrix<f64, $n, $n>, SMatrix<f64, $n, $n>) {
                self.inverse_dynamics_derivatives(q, qd, qdd)
            }
            fn g(&self, q: &SVector<f64, $n>) -> SVector<f64, $n> {
                self.gravity(q)
            }
            fn tau(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qdd: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.inverse_dynamics(q, qd, qdd)
            }
            fn y_pi(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qdd: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.regressor(q, qd, qdd) * self.base_parameters()
            }
            fn tau_base(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qdd: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.inverse_dynamics_base(&self.base_parameters(), q, qd, qdd)
            }
            fn pd(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qdes: &SVector<f64, $n>,
                kp: &SVector<f64, $n>,
                kd: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.pd_gravity(q, qd, qdes, kp, kd)
            }
            fn ct(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                q_des: &SVector<f64, $n>,
                qd_des: &SVector<f64, $n>,
                qdd_des: &SVector<f64, $n>,
                kp: &SVector<f64, $n>,
                kd: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.computed_torque(q, qd, q_des, qd_des, qdd_des, kp, kd)
            }
            fn y_ref_pi(
                &self,
                q: &SVector<f64, $n>,
                qd: &SVector<f64, $n>,
                qd_r: &SVector<f64, $n>,
                qdd_r: &SVector<f64, $n>,
            ) -> SVector<f64, $n> {
                self.regressor_slotine_li(q, qd, qd_r, qdd_r) * self.base_parameters()
            }
            fn energy_pi(&self, q: &SVector<f64, $n>, qd: &SVector<f64, $n>) -> (f64, f64) {
                let pi = self.base_parameters();
                (
                    self.kinetic_energy_regressor(q, qd).dot(&pi),
                    self.potential_energy_regressor(q).dot(&pi),
                )
            }
            fn pose(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 4, 4> {
                self.end_effector_pose(q)
            }
            fn jac(&self, q: &SVector<f64, $n>) -> SMatrix<f64, 6, $n> {
                self.jacobian(q)
            }
        }
    };
}
generated!(pr_arm::PrArm, 2);
generated!(puma560::Puma560, 6);
generated!(panda::Panda, 7);
generated!(mixed7::Mixed7, 7);
generated!(tree5::Tree5, 5);
generated!(ur5::Ur5, 6);
generated!(allegro_right_hand::AllegroHandRight, 16);

fn close(a: &[f64], b: &[f64], what: &str) {
    let e = rel_err(a, b, 1.0);
    assert!(e < TOL, "{what}: relative error {e:e}\n{a:?}\n{b:?}");
}

fn check<const N: usize>(robot: &Robot, values: &[(Symbol, f64)], code: &impl Generated<N>) {
    let d = Dynamics::derive(robot, Options::default());
    let chain: Chain<f64> = robot.chain_f64(values).expect("bound");
    let mut u_offset: Option<f64> = None;
    for s in 0..8u64 {
        let (q, qd, qdd) = random_state(s + 100, N);
        let (qv, qdv, qddv) = (
            SVector::<f64, N>::from_column_slice(&q),
            SVector::<f64, N>::from_column_slice(&qd),
            SVector::<f64, N>::from_column_slice(&qdd),
        );
        let mut vals = values.to_vec();
        vals.extend(state_values(robot, &q, &qd, &qdd));
        let m = d.eval(&vals).expect("bound");
        let flat = |x: &[Vec<f64>]| x.iter().flatten().copied().collect::<Vec<f64>>();
        let rows = |x: &dyn Fn(usize, usize) -> f64, r: usize, c: usize| {
            (0..r)
                .flat_map(|i| (0..c).map(move |j| (i, j)))
                .map(|(i, j)| x(i, j))
                .collect::<Vec<f64>>()
        };
        let b = code.b(&qv);
        close(&rows(&|i, j| b[(i, j)], N, N), &flat(&m.mass_matrix), "B");
        let c = code.c(&qv, &qdv);
        close(
            &rows(&|i, j| c[(i, j)], N, N),
            &flat(&m.coriolis_matrix),
            "C",
        );
        let c_qd: Vec<f64> = (0..N)
            .map(|i| (0..N).map(|j| m.coriolis_matrix[i][j] * qd[j]).sum())
            .collect();
        close(code.c_qd(&qv, &qdv).as_slice(), &c_qd, "C qd");
        close(code.g(&qv).as_slice(), &m.gravity, "g");
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
        close(code.tau(&qv, &qdv, &qddv).as_slice(), &tau, "tau");
        // ∂τ/∂q and ∂τ/∂q̇ against central differences of the engine's τ (step 10⁻⁶; Coulomb
        // friction's sgn(q̇) does not change: no joint rate within the step of 0).
        let (dq, dqd) = code.dtau(&qv, &qdv, &qddv);
        for (which, analytic) in [(0, dq), (1, dqd)] {
            let mut fd = Vec::new();
            for i in 0..N {
                for k in 0..N {
                    let at = |h: f64| {
                        let (mut a, mut b) = (q.clone(), qd.clone());
                        if which == 0 {
                            a[k] += h
                        } else {
                            b[k] += h
                        }
                        inverse_dynamics(&chain, &a, &b, &qdd, Terms::ALL)[i]
                    };
                    fd.push((at(1e-6) - at(-1e-6)) / 2e-6);
                }
            }
            let mine = rows(&|i, k| analytic[(i, k)], N, N);
            let e = rel_err(&mine, &fd, 1.0);
            assert!(e < 1e-7, "d tau / d {}: {e:e}", ["q", "qd"][which]);
        }
        // The energies: T = ½ q̇ᵀBq̇ with the engine's B; g = ∂U/∂q; and the power balance
        // dE/dt = q̇ᵀ(B q̈ + C q̇ + g) along q(t) = q + t q̇ + t²q̈/2 (central differences).
        let (t0, _) = code.energy(&qv, &qdv);
        let bm_qd: f64 = (0..N)
            .map(|i| {
                (0..N)
                    .map(|j| m.mass_matrix[i][j] * qd[i] * qd[j])
                    .sum::<f64>()
            })
            .sum();
        close(&[t0], &[0.5 * bm_qd], "kinetic energy");
        let du: Vec<f64> = (0..N)
            .map(|k| {
                let at = |h: f64| {
                    let mut x = qv;
                    x[k] += h;
                    code.energy(&x, &qdv).1
                };
                (at(1e-6) - at(-1e-6)) / 2e-6
            })
            .collect();
        let e = rel_err(&du, &m.gravity, 1.0);
        assert!(e < 1e-7, "g = dU/dq: {e:e}");
        let energy_at = |t: f64| {
            let (a, b) = code.energy(&(qv + qdv * t + qddv * (t * t / 2.0)), &(qdv + qddv * t));
            a + b
        };
        let power = (energy_at(1e-6) - energy_at(-1e-6)) / 2e-6;
        let want: f64 = (0..N)
            .map(|i| {
                let row: f64 = (0..N)
                    .map(|j| m.mass_matrix[i][j] * qdd[j] + m.coriolis_matrix[i][j] * qd[j])
                    .sum();
                qd[i] * (row + m.gravity[i])
            })
            .sum();
        let e = rel_err(&[power], &[want], 1.0);
        assert!(e < 1e-6, "power balance: {power} against {want}");
        // Forward dynamics inverts the engine's τ and B⁻¹ inverts the engine's B, to round-off:
        // backward errors, B(q̈_fd − q̈) = B q̈_fd + bias − τ against |τ| + |B||q̈|, and B·B⁻¹ − 1
        // against |B||B⁻¹| (a hand's B is 10⁻⁵, so q̈ itself is only good to |B⁻¹|·ε|τ|).
        let bm = SMatrix::<f64, N, N>::from_fn(|i, j| m.mass_matrix[i][j]);
        let norm = |x: &SMatrix<f64, N, N>| x.abs().column_sum().max();
        let tau_v = SVector::<f64, N>::from_column_slice(&tau);
        let fd = code.fd(&qv, &qdv, &tau_v);
        let residual = (bm * (fd - qddv)).amax();
        let scale = tau_v.amax() + norm(&bm.transpose()) * qddv.amax();
        assert!(
            residual.is_finite() && residual < 1e-13 * scale,
            "forward_dynamics: residual {residual:e} of {scale:e}"
        );
        let inv = code.b_inv(&qv);
        let residual = (bm * inv - SMatrix::<f64, N, N>::identity()).amax();
        let scale = norm(&bm.transpose()) * norm(&inv.transpose());
        assert!(
            residual.is_finite() && residual < 1e-13 * scale,
            "mass_matrix_inverse: residual {residual:e} of {scale:e}"
        );
        close(code.y_pi(&qv, &qdv, &qddv).as_slice(), &tau, "Y Pi");
        // Slotine–Li: Y_r·Π = B q̈_r + C q̇_r + g + friction(q̇), the friction being the engine's
        // τ − B q̈ − C q̇ − g at the state.
        let (_, qd_r, qdd_r) = random_state(s + 300, N);
        let want: Vec<f64> = (0..N)
            .map(|i| {
                let row = |v: &[f64], x: &[Vec<f64>]| (0..N).map(|j| x[i][j] * v[j]).sum::<f64>();
                let friction = m.tau[i]
                    - row(&qdd, &m.mass_matrix)
                    - row(&qd, &m.coriolis_matrix)
                    - m.gravity[i];
                row(&qdd_r, &m.mass_matrix)
                    + row(&qd_r, &m.coriolis_matrix)
                    + m.gravity[i]
                    + friction
            })
            .collect();
        let r = |v: &[f64]| SVector::<f64, N>::from_column_slice(v);
        close(
            code.y_ref_pi(&qv, &qdv, &r(&qd_r), &r(&qdd_r)).as_slice(),
            &want,
            "Y_r Pi",
        );
        // The energy regressors: y_T·Π = T, and y_U·Π = U + U₀ with one constant U₀ throughout.
        let ((t, u), (t_pi, u_pi)) = (code.energy(&qv, &qdv), code.energy_pi(&qv, &qdv));
        close(&[t_pi], &[t], "y_T Pi");
        let offset = u_pi - u;
        let scale = u.abs() + u_pi.abs() + 1.0;
        let first = *u_offset.get_or_insert(offset);
        assert!(
            (offset - first).abs() < 1e-12 * scale,
            "y_U Pi - U = {offset} here, {first} at the first state"
        );
        close(
            code.tau_base(&qv, &qdv, &qddv).as_slice(),
            &tau,
            "tau from the base parameters",
        );
        let kp = SVector::<f64, N>::from_fn(|i, _| 10.0 + i as f64);
        let kd = SVector::<f64, N>::from_fn(|i, _| 2.0 + i as f64);
        // Computed torque with errors and gains: v = q̈_d + K_D(q̇_d − q̇) + K_P(q_d − q) by hand,
        // then the engine's Newton–Euler τ(q, q̇, v).
        let (q_des, qd_des) = (qv.map(|x| x - 0.2), qdv.map(|x| 0.5 * x + 0.3));
        let v: Vec<f64> = (0..N)
            .map(|i| qdd[i] + kd[i] * (qd_des[i] - qd[i]) + kp[i] * (q_des[i] - q[i]))
            .collect();
        let want = inverse_dynamics(&chain, &q, &qd, &v, Terms::ALL);
        close(
            code.ct(&qv, &qdv, &q_des, &qd_des, &qddv, &kp, &kd)
                .as_slice(),
            &want,
            "computed_torque",
        );
        let qdes = qv.map(|x| x + 0.1);
        let want: Vec<f64> = (0..N)
            .map(|i| kp[i] * 0.1 - kd[i] * qd[i] + m.gravity[i])
            .collect();
        close(
            code.pd(&qv, &qdv, &qdes, &kp, &kd).as_slice(),
            &want,
            "pd_gravity",
        );
        let frames = forward_kinematics(&chain, &q);
        let ee = frames.end_effector();
        let pose = code.pose(&qv);
        let mut want = Vec::new();
        for i in 0..3 {
            want.extend(ee.rot[i].iter().copied());
            want.push(ee.pos[i]);
        }
        want.extend([0.0, 0.0, 0.0, 1.0]);
        close(&rows(&|i, j| pose[(i, j)], 4, 4), &want, "pose");
        let jac = end_effector_jacobian(&chain, &frames);
        let j = code.jac(&qv);
        close(
            &rows(&|r, c| j[(r, c)], 6, N),
            &rows(&|r, c| jac[c][r], 6, N),
            "jacobian",
        );
    }
}

#[test]
fn pr_arm_matches_the_engine() {
    let robot = example("pr_arm").1;
    let code = pr_arm::PrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    let values: Vec<(Symbol, f64)> = [
        ("I2", 0.1),
        ("a1", 0.3),
        ("g", 9.81),
        ("l2", 0.5),
        ("m1", 1.5),
        ("m2", 2.0),
    ]
    .iter()
    .map(|(n, v)| (Symbol::new(n), *v))
    .collect();
    check(&robot, &values, &code);
}

#[test]
fn puma560_matches_the_engine() {
    check(&example("puma560").1, &[], &puma560::Puma560);
}

#[test]
fn panda_matches_the_engine() {
    check(&example("panda").1, &[], &panda::Panda);
}

#[test]
fn mixed7_matches_the_engine() {
    let source = include_str!("generated/mixed7.rs");
    assert!(
        source.contains("Self::__lfma("),
        "mixed7's C(q, q̇) is meant to exercise the vector code"
    );
    let code = mixed7::Mixed7 {
        L3: 0.35,
        M: 1.2,
        g: 9.81,
    };
    let values: Vec<(Symbol, f64)> = [("L3", 0.35), ("M", 1.2), ("g", 9.81)]
        .iter()
        .map(|(n, v)| (Symbol::new(n), *v))
        .collect();
    check(&data_robot("mixed7"), &values, &code);
}

#[test]
fn tree5_matches_the_engine() {
    let code = tree5::Tree5 { g: 9.81, m3: 0.9 };
    let values: Vec<(Symbol, f64)> = [("g", 9.81), ("m3", 0.9)]
        .iter()
        .map(|(n, v)| (Symbol::new(n), *v))
        .collect();
    check(&data_robot("tree5"), &values, &code);
}

#[test]
fn urdf_robots_match_the_engine() {
    let urdf = |f: &str| Robot::from_file(root().join("examples/urdf").join(f)).expect("reads");
    check(&urdf("ur5.urdf"), &[], &ur5::Ur5);
    check(
        &urdf("allegro_right_hand.urdf"),
        &[],
        &allegro_right_hand::AllegroHandRight,
    );
}

/// The generated derivatives of the URDF robots against Pinocchio's `computeRNEADerivatives`
/// (tests/data/reference/urdf/), its ∂τ/∂q̇ plus the file's viscous friction.
#[test]
fn urdf_derivatives_agree_with_pinocchio() {
    fn compare<const N: usize>(name: &str, code: &impl Generated<N>) {
        let path = root().join(format!("tests/data/reference/urdf/{name}.json"));
        let reference: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let urdf = root().join(format!("examples/urdf/{name}.urdf"));
        let robot = Robot::from_file(&urdf).unwrap();
        let names: Vec<&str> = reference["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        assert_eq!(robot.joint_names(), names, "the same order as Pinocchio's");
        let friction = support::joint_friction(&std::fs::read_to_string(&urdf).unwrap());
        for s in reference["samples"].as_array().unwrap() {
            let v = |k: &str| SVector::<f64, N>::from_column_slice(&support::numbers(&s[k]));
            let (dq, dqd) = code.dtau(&v("q"), &v("qd"), &v("qdd"));
            let mut want_dqd = support::numbers(&s["dtau_dqd"]);
            for (i, j) in names.iter().enumerate() {
                want_dqd[i * N + i] += friction[*j].0;
            }
            let flat =
                |m: SMatrix<f64, N, N>| (0..N * N).map(|k| m[(k / N, k % N)]).collect::<Vec<_>>();
            // 10⁻⁹: the UR5's file writes π/2 as 1.57079632679, which denavit reads as π/2.
            let e = rel_err(&flat(dq), &support::numbers(&s["dtau_dq"]), 1.0);
            assert!(e < 1e-9, "{name}: dtau_dq {e:e}");
            let e = rel_err(&flat(dqd), &want_dqd, 1.0);
            assert!(e < 1e-9, "{name}: dtau_dqd {e:e}");
        }
    }
    compare("ur5", &ur5::Ur5);
    compare("allegro_right_hand", &allegro_right_hand::AllegroHandRight);
}

/// The generated `link_pose` of every leaf frame against the independent forward kinematics, and
/// `link_jacobian` against central differences of `link_pose` (linear: the origin's velocity;
/// angular: the vee of Ṙ Rᵀ).
#[test]
fn urdf_link_poses_and_jacobians() {
    fn compare<const N: usize, L: Copy + std::fmt::Debug>(
        name: &str,
        links: &[L],
        link_name: impl Fn(L) -> &'static str,
        pose: impl Fn(&SVector<f64, N>, L) -> SMatrix<f64, 4, 4>,
        jacobian: impl Fn(&SVector<f64, N>, L) -> SMatrix<f64, 6, N>,
    ) {
        let urdf =
            std::fs::read_to_string(root().join(format!("examples/urdf/{name}.urdf"))).unwrap();
        let robot = Robot::from_urdf_str(&urdf).unwrap();
        for s in 0..4u64 {
            let (q, _, _) = random_state(300 + s, N);
            let qv = SVector::<f64, N>::from_column_slice(&q);
            let values = robot
                .joint_names()
                .iter()
                .map(|j| j.to_string())
                .zip(q.iter().copied())
                .collect();
            for &l in links {
                let want = support::urdf_frame_pose(&urdf, link_name(l), &values).to_homogeneous();
                let got = pose(&qv, l);
                // 10⁻⁹: the UR5 writes π/2 as 1.57079632679, read as π/2.
                let e = rel_err(got.as_slice(), want.as_slice(), 1.0);
                assert!(e < 1e-9, "{name}: pose of {}: {e:e}", link_name(l));
                let j = jacobian(&qv, l);
                let h = 1e-6;
                for k in 0..N {
                    let at = |d: f64| {
                        let mut x = qv;
                        x[k] += d;
                        pose(&x, l)
                    };
                    let (plus, minus) = (at(h), at(-h));
                    let dt = (plus - minus) / (2.0 * h);
                    let r = got.fixed_view::<3, 3>(0, 0);
                    let w = dt.fixed_view::<3, 3>(0, 0) * r.transpose();
                    let fd = [
                        dt[(0, 3)],
                        dt[(1, 3)],
                        dt[(2, 3)],
                        w[(2, 1)],
                        w[(0, 2)],
                        w[(1, 0)],
                    ];
                    let col: Vec<f64> = (0..6).map(|r| j[(r, k)]).collect();
                    let e = rel_err(&col, &fd, 1.0);
                    assert!(
                        e < 1e-7,
                        "{name}: Jacobian of {} column {k}: {e:e}",
                        link_name(l)
                    );
                }
            }
        }
    }
    compare::<6, _>(
        "ur5",
        &ur5::Ur5Link::ALL,
        ur5::Ur5Link::name,
        |q, l| ur5::Ur5.link_pose(q, l),
        |q, l| ur5::Ur5.link_jacobian(q, l),
    );
    use allegro_right_hand::{AllegroHandRight as Hand, AllegroHandRightLink as Link};
    assert_eq!(Link::ALL.len(), 8, "four fingers, each a link and its tip");
    compare::<16, _>(
        "allegro_right_hand",
        &Link::ALL,
        Link::name,
        |q, l| Hand.link_pose(q, l),
        |q, l| Hand.link_jacobian(q, l),
    );
}

/// The tree's structure in the code: entries of B between two fingers are structural zeros,
/// never computed nor written.
#[test]
fn the_hand_skips_the_entries_between_fingers() {
    let text = include_str!("generated/allegro_right_hand.rs");
    let hand = Robot::from_file(root().join("examples/urdf/allegro_right_hand.urdf")).unwrap();
    let body = text
        .split("pub fn mass_matrix(")
        .nth(1)
        .and_then(|b| b.split("pub fn gravity(").next())
        .expect("mass_matrix");
    for i in 0..16 {
        for j in 0..16 {
            let written = body.contains(&format!("m[({i}, {j})]"));
            let related = hand.is_on_path(i, j) || hand.is_on_path(j, i);
            assert_eq!(written, related, "b[{i}][{j}]");
        }
    }
}

/// Functions of constants are literals (no `sin_cos(0.7)` on every call) and no `let` copies
/// another: in the goldens and in the code of an arm with five generic twist angles.
#[test]
fn constants_are_folded_and_nothing_is_copied() {
    let robot = data_robot("generic6");
    let (generic, _) = denavit::generate::generate_source(
        &robot,
        "Generic6",
        denavit::dynamics::base::Parameterisation::File,
        "",
    )
    .expect("generates");
    let mut sources = vec![("generic6".to_string(), generic)];
    for name in GOLDEN.map(|(_, f)| f.split('.').next().expect("a stem")) {
        let path = root().join("tests/generated").join(format!("{name}.rs"));
        sources.push((name.into(), std::fs::read_to_string(path).expect("golden")));
    }
    for (name, text) in &sources {
        for line in text.lines().map(str::trim) {
            if let Some(arg) = line
                .split("__sin_cos(")
                .nth(1)
                .filter(|_| line.starts_with("let ("))
            {
                assert!(
                    arg.starts_with("q[") || arg.starts_with("self.") || arg.starts_with('v'),
                    "{name}: a constant's sine at run time: {line}"
                );
            }
            let copy = line
                .strip_prefix("let ")
                .and_then(|l| l.split_once(" = "))
                .is_some_and(|(lhs, rhs)| {
                    let rhs = rhs.trim_end_matches(';');
                    lhs.starts_with('v')
                        && !lhs.contains('(')
                        && rhs.starts_with('v')
                        && rhs.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                });
            assert!(!copy, "{name}: a plain copy: {line}");
        }
    }
    assert!(
        sources[0].1.contains("0.8912073600614354"),
        "sin(1.1) folded to its literal"
    );
}

/// The robots of tests/generated/: folder and file.
const GOLDEN: [(&str, &str); 7] = [
    ("examples", "pr_arm.toml"),
    ("examples", "puma560.toml"),
    ("examples", "panda.toml"),
    ("tests/data", "mixed7.toml"),
    ("tests/data", "tree5.toml"),
    ("examples/urdf", "ur5.urdf"),
    ("examples/urdf", "allegro_right_hand.urdf"),
];

/// Regenerating gives the checked-in bytes (prost's bootstrap test).
#[test]
fn generated_files_are_up_to_date() {
    for (dir, file) in GOLDEN {
        let robot = Robot::from_file(root().join(dir).join(file)).expect("reads");
        let name = file.split('.').next().expect("a stem");
        let header = format!("From {file}; regenerate with `denavit generate {file} -o FILE.rs`.");
        let (text, _) = denavit::generate::generate_source(
            &robot,
            &denavit::generate::struct_name(&robot.name),
            denavit::dynamics::base::Parameterisation::File,
            &header,
        )
        .expect("generates");
        let path = root().join("tests/generated").join(format!("{name}.rs"));
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(old == text, "tests/generated/{name}.rs is out of date: run `cargo run -- generate {dir}/{file} -o tests/generated/{name}.rs` from {dir} and review the diff");
    }
}

/// A URDF through the build-script API gives the golden file's functions (the same code as
/// `denavit generate`, but for the header line).
#[test]
fn build_script_api_reads_urdf() {
    let dir = std::env::temp_dir().join(format!("denavit-build-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = denavit::build::Generator::new(root().join("examples/urdf/ur5.urdf"))
        .out(dir.join("ur5.rs"))
        .compile()
        .expect("compiles");
    let text = std::fs::read_to_string(&path).expect("written");
    let body = |t: &str| t.lines().skip(2).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&text), body(include_str!("generated/ur5.rs")));
    std::fs::remove_dir_all(&dir).ok();
}

/// The build-script API writes the same code as `denavit generate`, and only when it changed.
#[test]
fn build_script_api_writes_once() {
    let dir = std::env::temp_dir().join(format!("denavit-build-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("pr_arm.rs");
    let file = root().join("examples/pr_arm.toml");
    let path = denavit::build::Generator::new(&file)
        .out(&out)
        .compile()
        .expect("compiles");
    let text = std::fs::read_to_string(&path).expect("written");
    let robot = example("pr_arm").1;
    let header = format!("From {}.", file.display());
    let (want, _) = denavit::generate::generate_source(
        &robot,
        "PrArm",
        denavit::dynamics::base::Parameterisation::File,
        &header,
    )
    .expect("generates");
    assert_eq!(text, want);
    let before = std::fs::metadata(&out)
        .and_then(|m| m.modified())
        .expect("mtime");
    std::thread::sleep(std::time::Duration::from_millis(20));
    denavit::build::Generator::new(&file)
        .out(&out)
        .compile()
        .expect("compiles");
    assert_eq!(
        std::fs::metadata(&out)
            .and_then(|m| m.modified())
            .expect("mtime"),
        before,
        "an unchanged file is not rewritten"
    );
    assert!(denavit::build::Generator::new(root().join("no/such.toml"))
        .out(&out)
        .compile()
        .is_err());
    assert_eq!(
        std::fs::read_to_string(&out).expect("still there"),
        want,
        "a failed run leaves the old file whole"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Reviewed snapshots: the seed's arm's generated code, and the operation counts of the generated
/// functions of the Puma 560, the Panda, and the UR5 and the Allegro hand from their URDFs.
#[test]
fn generated_code_snapshots() {
    use denavit::dynamics::base::Parameterisation;
    for name in ["pr_arm", "puma560", "panda", "ur5", "allegro_right_hand"] {
        let (src, robot) = match name {
            "ur5" | "allegro_right_hand" => {
                let file = format!("examples/urdf/{name}.urdf");
                (
                    file.clone(),
                    Robot::from_file(root().join(&file)).expect("reads"),
                )
            }
            _ => example(name),
        };
        let (text, stats) = denavit::generate::generate_source(
            &robot,
            &denavit::generate::struct_name(&robot.name),
            Parameterisation::File,
            &format!("From {name}.toml."),
        )
        .expect("generates");
        let counts: String = stats
            .iter()
            .map(|(f, s)| {
                let vector = match s.vector {
                    0 => String::new(),
                    v => format!(" {v:>4} vector"),
                };
                format!(
                    "{f:<21} {:>6} mul {:>6} add {:>3} trig{vector}\n",
                    s.mul, s.add, s.trig
                )
            })
            .collect();
        let settings = support::snapshot_settings("codegen", &src);
        settings.bind(|| {
            insta::assert_snapshot!(format!("{name}__operation_counts"), counts);
            if name == "pr_arm" {
                insta::assert_snapshot!("pr_arm__generated_code", text);
            }
        });
    }
}

/// Slotine–Li adaptive control (examples/adaptive_control.rs) on the generated code: with
/// τ = Y_r·Π̂ − K_D s and dΠ̂/dt = −Γ Y_rᵀ s, V = ½ sᵀB s + ½ Π̃ᵀΓ⁻¹Π̃ never grows (dV/dt = −sᵀK_D s
/// needs Y_r·Π = B q̈_r + C q̇_r + g with Ḃ − 2C skew), sampled along an RK4 simulation of the
/// generated forward dynamics.
fn adaptive_lyapunov<const N: usize, const P: usize>(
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
    let arm = pr_arm::PrArm {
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
    let puma = puma560::Puma560;
    adaptive_lyapunov(
        "puma560",
        (0.5, 2e-4, 5000),
        |q, qd, r, a| puma.regressor_slotine_li(q, qd, r, a),
        |q, qd, tau| puma.forward_dynamics(q, qd, tau),
        |q| puma.mass_matrix(q),
        puma.base_parameters(),
    );
}
