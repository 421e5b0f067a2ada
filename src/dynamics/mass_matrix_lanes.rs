//! B(q) of a serial chain by the composite rigid body algorithm with its column wrenches carried
//! four at a time (`carried_lanes.rs`): X_i = I^C_i S_i of joints n − 1, n − 2, …, 1, each
//! vector from its first joint's frame down to frame 0, read along each joint's axis there
//! (b_ki = S_kᵀ X_i for k < i). Every column wrench passes through the same transforms on its
//! way to the root, so four travel in one vector: about a quarter of the scalar transports'
//! operations. The diagonal, S_iᵀ X_i plus the rotor's inertia, and the wrenches left over from
//! full vectors stay scalar.

use super::carried_lanes::{carry_in_lanes, Carry, Reading};
use super::coriolis::Setup;
use super::lanes::LaneForm;
use super::newton_euler::State;
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::{LinkInertia, Spatial};

/// B as a scalar part (the diagonal, the wrenches left over, each entry mirrored) plus a lane
/// program for the entries k < i; the bodies' parameters `bodies` (in link frames: the links' or
/// the base parameters' bodies) and the reflected rotor inertias `rotors` given. `x` is a state
/// at rest (q̇ = 0: only the composite inertias are used). `None` for a tree (the lanes carry
/// wrenches of consecutive joints through one transform, which only a serial chain shares) and
/// for fewer than four carried wrenches (four joints or fewer: no full vector).
pub fn mass_matrix_lanes<S: Scalar>(
    chain: &Instance<S>,
    bodies: &[LinkInertia<S>],
    rotors: &[S],
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<LaneForm<S>> {
    let n = chain.joints.len();
    if !chain.is_serial() || n < 5 {
        return None;
    }
    let setup = Setup::on_bodies(chain, bodies, x, bind);
    let mut scalar = vec![vec![S::zero(); n]; n];
    for (i, row) in scalar.iter_mut().enumerate() {
        let terms = [setup.along(i, &setup.wrenches[i][2]), rotors[i].clone()];
        row[i] = S::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect());
    }
    // Lane order: X of joint n − 1, n − 2, …, 1 (joint 0's is read in frame 0 only).
    let items: Vec<(usize, Spatial<S>)> = (1..n)
        .rev()
        .map(|i| (i, setup.wrenches[i][2].clone()))
        .collect();
    let place = |m: usize, k: usize| vec![(0, k, items[m].0)];
    let carry = Carry {
        parents: chain.joints.iter().map(|j| j.parent).collect(),
        readings: vec![(0..n).map(|_| Reading::Along(1)).collect()],
        items: items.clone(),
        place: &place,
    };
    let program = carry_in_lanes(&setup, &carry, &mut scalar, bind)?;
    let upper = scalar.clone();
    for (i, row) in scalar.iter_mut().enumerate() {
        for (k, e) in row.iter_mut().enumerate().take(i) {
            *e = upper[k][i].clone();
        }
    }
    Some((scalar, program))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::carried_lanes::testing::{numeric_chain, uniform};
    use crate::dynamics::crba::mass_matrix_crba;

    /// The lanes' B (the program run on f64, the scalar part added) equals the composite rigid
    /// body algorithm's at random states, on the entries the program gives and on the mirror.
    fn check(path: &str, values: &[(&str, f64)]) {
        let chain = numeric_chain(path, values);
        let n = chain.joints.len();
        let mut r = uniform(11u64);
        let rotors: Vec<f64> = chain.joints.iter().map(|j| j.rotor).collect();
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| r() * 3.0).collect();
            let trig: Vec<(f64, f64)> = q.iter().map(|x| (x.cos(), x.sin())).collect();
            let zero = vec![0.0; n];
            let state = State {
                q: &q,
                trig: &trig,
                qd: &zero,
                qdd: &zero,
                base: None,
            };
            let want = mass_matrix_crba(&chain, &state);
            let (scalar, program) = mass_matrix_lanes(
                &chain,
                &chain.link_inertias(),
                &rotors,
                &state,
                &|e: &f64| *e,
            )
            .expect("a serial chain of more than four joints");
            assert!(!program.entries.is_empty(), "{path}: entries in lanes");
            let got = program.evaluate(&scalar);
            for i in 0..n {
                for j in 0..n {
                    let g = if j < i { got[j][i] } else { got[i][j] };
                    assert!(
                        (g - want[i][j]).abs() <= 1e-12 * (1.0 + want[i][j].abs()),
                        "{path} b_{i}{j}: {g} against {}",
                        want[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn lanes_match_the_composite_rigid_body_algorithm() {
        // The Puma with its drives and mixed7 have rotors; mixed7 prismatic joints too.
        let mixed7 = [("L3", 0.35), ("M", 1.2), ("g", 9.81)];
        for (robot, values) in [
            ("examples/puma560.toml", &[][..]),
            ("examples/panda.toml", &[]),
            ("tests/data/generic6.toml", &[]),
            ("tests/data/rx90.toml", &[]),
            ("tests/data/puma560_drives.toml", &[]),
            ("tests/data/mixed7.toml", &mixed7),
        ] {
            check(&format!("{}/{robot}", env!("CARGO_MANIFEST_DIR")), values);
        }
    }

    #[test]
    fn short_chains_and_trees_have_no_lane_form() {
        let path = format!("{}/examples/pr_arm.toml", env!("CARGO_MANIFEST_DIR"));
        let values = ["g", "a1", "m1", "m2", "l2", "I2"].map(|s| (s, 1.0));
        let chain = numeric_chain(&path, &values);
        let n = chain.joints.len();
        let zero = vec![0.0; n];
        let trig = vec![(1.0, 0.0); n];
        let state = State {
            q: &zero,
            trig: &trig,
            qd: &zero,
            qdd: &zero,
            base: None,
        };
        let rotors = vec![0.0; n];
        let form = mass_matrix_lanes(&chain, &chain.link_inertias(), &rotors, &state, &|e| *e);
        assert!(form.is_none(), "a two-joint arm has no full vector");
    }
}
