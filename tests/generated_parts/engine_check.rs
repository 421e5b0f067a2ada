//! The checks of one generated robot against the engine (`check`), behind one trait over the
//! generated functions (`Generated`, implemented for each robot by `generated!`).

use super::support::{random_state, rel_err};
use denavit::dynamics::{inverse_dynamics, state_values, Dynamics, Options, Terms};
use denavit::expr::Symbol;
use denavit::kinematics::{end_effector_jacobian, forward_kinematics};
use denavit::model::instance::Instance;
use denavit::model::Robot;
use nalgebra::{SMatrix, SVector};
pub const TOL: f64 = 1e-12;

/// The generated functions of one robot, behind one interface for the checks.
pub trait Generated<const N: usize> {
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
pub fn close(a: &[f64], b: &[f64], what: &str) {
    let e = rel_err(a, b, 1.0);
    assert!(e < TOL, "{what}: relative error {e:e}\n{a:?}\n{b:?}");
}

pub fn check<const N: usize>(robot: &Robot, values: &[(Symbol, f64)], code: &impl Generated<N>) {
    let d = Dynamics::derive(robot, Options::default());
    let chain: Instance<f64> = robot.instance_f64(values).expect("bound");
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
