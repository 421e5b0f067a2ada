//! The pairs of the recursive Coriolis matrix (`coriolis.rs`) carried four wrenches at a time
//! (`carried_lanes.rs`): lanes f1, f3, X of joint n − 1, f1 of joint n − 2, …, each vector from
//! its first joint's frame down to frame 0, read in each frame along the joint's axis (c_ki, the
//! S_kᵀ f3_i of c_ik) and against Ṡ_k (the Ṡ_kᵀ X_i of c_ik). The vector arithmetic and its
//! oracle, [`LaneProgram::evaluate`], are `lanes.rs`'s.

use super::carried_lanes::{carry_in_lanes, Carry, Reading};
use super::coriolis::Setup;
use super::newton_euler::State;
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::Spatial;

pub use super::lanes::{Lane, LaneDef, LaneEntry, LaneForm, LaneProgram, Terms};

/// C(q, q̇) as a scalar part (the diagonal, the wrenches left over from full vectors, anything
/// uniform across lanes) plus a lane program for the pairs k < i; `None` for fewer than four
/// carried wrenches (two joints) or if the carried arithmetic left the linear combinations (it
/// does not for the transforms of a chain), and for a tree: the lanes carry the wrenches of
/// consecutive joints through one transform, which only a serial chain shares. `bind` names the
/// scalar intermediates, as in [`super::coriolis::coriolis_matrix_with`].
pub fn coriolis_lanes<S: Scalar>(
    chain: &Instance<S>,
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<LaneForm<S>> {
    if !chain.is_serial() {
        return None;
    }
    let n = chain.joints.len();
    let setup = Setup::new(chain, x, bind);
    let mut scalar = vec![vec![S::zero(); n]; n];
    for (i, row) in scalar.iter_mut().enumerate() {
        row[i] = setup.along(i, &setup.wrenches[i][0]);
    }
    // Lane order: f1, f3, X of joint n − 1, then of n − 2, …, of 1 (joint 0's stay in frame 0).
    let items: Vec<(usize, Spatial<S>)> = (1..n)
        .rev()
        .flat_map(|i| setup.wrenches[i].iter().map(move |w| (i, w.clone())))
        .collect();
    // c_ki = S_kᵀ f1_i, c_ik = S_kᵀ f3_i + Ṡ_kᵀ X_i.
    const ALONG: usize = 0;
    const SDOT: usize = 1;
    let place = |m: usize, k: usize| {
        let i = items[m].0;
        match m % 3 {
            0 => vec![(ALONG, k, i)],
            1 => vec![(ALONG, i, k)],
            _ => vec![(SDOT, i, k)],
        }
    };
    let carry = Carry {
        parents: chain.joints.iter().map(|j| j.parent).collect(),
        readings: vec![
            (0..n).map(|_| Reading::Along(1)).collect(),
            setup
                .sdot2
                .iter()
                .map(|c| Reading::Dot(c.clone()))
                .collect(),
        ],
        items: items.clone(),
        place: &place,
    };
    let program = carry_in_lanes(&setup, &carry, &mut scalar, bind)?;
    Some((scalar, program))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::carried_lanes::testing::{numeric_chain, uniform};
    use crate::dynamics::coriolis::coriolis_matrix;

    fn check(path: &str, values: &[(&str, f64)]) {
        let chain = numeric_chain(path, values);
        let n = chain.joints.len();
        let mut r = uniform(7u64);
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| r() * 3.0).collect();
            let qd: Vec<f64> = (0..n).map(|_| r() * 2.0).collect();
            let trig: Vec<(f64, f64)> = q.iter().map(|x| (x.cos(), x.sin())).collect();
            let zero = vec![0.0; n];
            let state = State {
                q: &q,
                trig: &trig,
                qd: &qd,
                qdd: &zero,
                base: None,
            };
            let want = coriolis_matrix(&chain, &state);
            let Some((scalar, program)) = coriolis_lanes(&chain, &state, &|e: &f64| *e) else {
                // Two joints carry three wrenches: no full vector.
                assert_eq!(n, 2, "{path}: no lane program");
                return;
            };
            let got = program.evaluate(&scalar);
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (got[i][j] - want[i][j]).abs() <= 1e-12 * (1.0 + want[i][j].abs()),
                        "{path} c_{i}{j}: {} against {}",
                        got[i][j],
                        want[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn lanes_match_the_recursion_on_the_examples() {
        let pr_arm = [
            ("g", 9.81),
            ("a1", 0.4),
            ("m1", 2.0),
            ("m2", 1.5),
            ("l2", 0.7),
            ("I2", 0.3),
        ];
        for (robot, values) in [("pr_arm", &pr_arm[..]), ("puma560", &[]), ("panda", &[])] {
            let path = format!("{}/examples/{robot}.toml", env!("CARGO_MANIFEST_DIR"));
            check(&path, values);
        }
    }
}
