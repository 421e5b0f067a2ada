//! Subtrees of the root that are alike up to their constants (a quadruped's legs, a hand's
//! fingers): the same joints in the same tree, with different placements and inertias. One of them
//! with the constants that differ as symbols (the template) is derived once; code that evaluates
//! it in four vector lanes, each lane a subtree's constants and joint angles, computes the
//! subtrees side by side (`generate::alike`). B is the first quantity so derived: a subtree's
//! entries of B depend on its joints only, and the base's block of a floating base is a sum over
//! the bodies.

use super::crba::{mass_matrix_crba_by, Transport};
use super::newton_euler::State;
use crate::expr::{free_symbols, Expr, Substitution, Symbol};
use crate::model::instance::{Instance, InstanceJoint};
use crate::model::JointType;
use crate::scalar::Trig;
use crate::spatial::{LinkInertia, Transform};
use rustc_hash::FxHashMap;

/// The most subtrees one template computes: a vector of four f64.
pub const LANES: usize = 4;

/// A subtree's shape: each joint's type and its parent's position in the subtree.
type Shape = Vec<(JointType, Option<usize>)>;

/// Two to four alike subtrees and their template.
#[derive(Clone, Debug)]
pub struct Alike {
    /// `lanes[l][k]`: the joint at the template's position k in lane l's subtree.
    pub lanes: Vec<Vec<usize>>,
    /// One subtree, its constants that differ between the lanes as symbols, its joint variables
    /// lane 0's; on a massless floating base when the robot's base is floating.
    pub template: Instance<Expr>,
    /// Each symbol of the template's constants and its value in each lane.
    pub constants: Vec<(Symbol, Vec<Expr>)>,
}

impl Alike {
    /// The substitution that turns the template's expressions into lane l's: its constants'
    /// values and, for each of `per_joint` (positions, rates, accelerations: one entry per joint
    /// of the chain), its joints' variables for lane 0's.
    pub fn lane_substitution_of(&self, l: usize, per_joint: &[&[Expr]]) -> Substitution {
        let mut pairs: Vec<(Symbol, Expr)> =
            self.constants.iter().map(|(s, v)| (*s, v[l])).collect();
        if l > 0 {
            for x in per_joint {
                // (A rate held at zero is no variable.)
                for (&mine, &first) in self.lanes[l].iter().zip(&self.lanes[0]) {
                    if let Some(s) = x[first].as_symbol() {
                        pairs.push((s, x[mine]));
                    }
                }
            }
        }
        Substitution::new(pairs.into_iter().collect())
    }

    /// The template's τ (Newton–Euler with `terms`) for the base's `base` = (q, v, v̇) entries (7,
    /// 6, 6 on a floating base, none on a fixed one) and each joint's q, q̇, q̈ (`joints`, one per
    /// joint of the chain, lane 0's taken): the base's entries are the wrench the subtree's
    /// bodies put on the base, the others its joints' torques.
    pub fn inverse_dynamics(
        &self,
        base: [&[Expr]; 3],
        joints: [&[Expr]; 3],
        terms: super::Terms,
    ) -> Vec<Expr> {
        let [q, v, a] = std::array::from_fn(|k| {
            let mine = self.lanes[0].iter().map(|&j| joints[k][j]);
            base[k].iter().copied().chain(mine).collect::<Vec<Expr>>()
        });
        super::inverse_dynamics(&self.template, &q, &v, &a, terms)
    }

    /// The template's B, (o + k) × (o + k) for k joints and a floating base's o = 6 (its base
    /// block the subtree's bodies' share only), at the template's joint angles (lane 0's
    /// variables `q`).
    pub fn mass_matrix(&self, q: &[Expr]) -> Vec<Vec<Expr>> {
        let joint_q: Vec<Expr> = self.lanes[0].iter().map(|&j| q[j]).collect();
        mass_matrix_at(&self.template, &joint_q)
    }
}

/// A chain's B by the composite rigid body algorithm at the joint positions `q` (one per joint),
/// the composite inertias moved stepwise (`crba::Transport`: for the subtrees of the robots
/// measured no more operations, and fewer for most: the quadruped18's legs' B in lanes 391 → 340
/// vector instructions, the Allegro hand's fingers' 381 → 365).
pub fn mass_matrix_at(chain: &Instance<Expr>, q: &[Expr]) -> Vec<Vec<Expr>> {
    let trig = Expr::cos_sin(q);
    let still = vec![Expr::zero(); q.len()];
    let state = State {
        q,
        trig: &trig,
        qd: &still,
        qdd: &still,
        base: None,
    };
    mass_matrix_crba_by(chain, Transport::Stepwise, &state)
}

/// The joints of the chain that no [`Alike`] group holds, as a chain of their own (the base's
/// body kept), with each one's index in `chain`.
pub fn rest(chain: &Instance<Expr>, groups: &[Alike]) -> (Instance<Expr>, Vec<usize>) {
    let taken: Vec<bool> = {
        let mut t = vec![false; chain.joints.len()];
        for j in groups.iter().flat_map(|g| g.lanes.iter().flatten()) {
            t[*j] = true;
        }
        t
    };
    let kept: Vec<usize> = (0..chain.joints.len()).filter(|&j| !taken[j]).collect();
    let position: FxHashMap<usize, usize> = kept.iter().enumerate().map(|(k, &j)| (j, k)).collect();
    let joints = kept
        .iter()
        .enumerate()
        .map(|(k, &j)| {
            let mut joint = chain.joints[j].clone();
            joint.parent = joint.parent.map(|p| position[&p]);
            joint.coordinate = k;
            joint
        })
        .collect();
    let rest = Instance {
        gravity: chain.gravity,
        joints,
        base: chain.base.clone(),
    };
    (rest, kept)
}

/// The groups of two to four alike subtrees of the root, for a chain without mimic joints or
/// joint offsets (its joints' positions are then its coordinates, which the lanes' substitution
/// maps) whose constants that differ between the subtrees are constants (no symbols); larger sets
/// of alike subtrees are cut into groups of four (a lone one left over stays alone).
pub fn alike_subtrees(chain: &Instance<Expr>) -> Vec<Alike> {
    if chain.has_mimic() || chain.has_offsets() {
        return Vec::new();
    }
    let mut by_shape: Vec<(Shape, Vec<Vec<usize>>)> = Vec::new();
    for root in (0..chain.joints.len()).filter(|&j| chain.parent(j).is_none()) {
        let members: Vec<usize> = (root..chain.joints.len())
            .filter(|&j| chain.path_to_base(j).last() == Some(root))
            .collect();
        let position = |j: usize| members.iter().position(|&m| m == j);
        let shape: Vec<(JointType, Option<usize>)> = members
            .iter()
            .map(|&j| (chain.joints[j].kind, chain.parent(j).and_then(position)))
            .collect();
        match by_shape.iter_mut().find(|(s, _)| *s == shape) {
            Some((_, g)) => g.push(members),
            None => by_shape.push((shape, vec![members])),
        }
    }
    let mut groups = Vec::new();
    for (_, subtrees) in by_shape {
        for lanes in subtrees.chunks(LANES).filter(|c| c.len() >= 2) {
            if let Some(g) = template(chain, lanes.to_vec(), groups.len()) {
                groups.push(g);
            }
        }
    }
    groups
}

/// The template of alike subtrees `lanes` (group number `group`, for its symbols' names), or
/// `None` when a constant differs between them and is not a number in each.
fn template(chain: &Instance<Expr>, lanes: Vec<Vec<usize>>, group: usize) -> Option<Alike> {
    let mut constants = Constants {
        group,
        values: Vec::new(),
        symbols: FxHashMap::default(),
    };
    let first = &lanes[0];
    let mut joints = Vec::with_capacity(first.len());
    for (k, &j0) in first.iter().enumerate() {
        let js: Vec<&InstanceJoint<Expr>> = lanes.iter().map(|l| &chain.joints[l[k]]).collect();
        let mut lane = |f: &dyn Fn(&InstanceJoint<Expr>) -> Expr| -> Option<Expr> {
            let values: Vec<Expr> = js.iter().map(|j| f(j)).collect();
            constants.of(&values)
        };
        let mut transform = [Transform::<Expr>::identity(), Transform::identity()];
        for (t, which) in transform.iter_mut().zip([false, true]) {
            let of = |j: &InstanceJoint<Expr>| {
                if which {
                    j.after.clone()
                } else {
                    j.before.clone()
                }
            };
            for i in 0..3 {
                for c in 0..3 {
                    t.rot[i][c] = lane(&|j| of(j).rot[i][c])?;
                }
                t.pos[i] = lane(&|j| of(j).pos[i])?;
            }
        }
        let [before, after] = transform;
        let mass = lane(&|j| j.mass)?;
        let mut com = [Expr::zero(); 3];
        let mut inertia = [[Expr::zero(); 3]; 3];
        for (i, (c, row)) in com.iter_mut().zip(&mut inertia).enumerate() {
            *c = lane(&|j| j.com[i])?;
            for (k, e) in row.iter_mut().enumerate() {
                *e = lane(&|j| j.inertia[i][k])?;
            }
        }
        let rotor = lane(&|j| j.rotor)?;
        let j = &chain.joints[j0];
        joints.push(InstanceJoint {
            kind: j.kind,
            parent: j.parent.and_then(|p| first.iter().position(|&m| m == p)),
            before,
            after,
            offset: Expr::zero(),
            mass,
            com,
            inertia,
            fv: lane(&|j| j.fv)?,
            fc_odd: lane(&|j| j.fc_odd)?,
            fc_even: lane(&|j| j.fc_even)?,
            rotor,
            coordinate: k,
            mimic: None,
        });
    }
    let template = Instance {
        gravity: chain.gravity,
        joints,
        base: chain.base.as_ref().map(|_| LinkInertia::zero()),
    };
    Some(Alike {
        lanes,
        template,
        constants: constants.values,
    })
}

/// The template's constant symbols: one per set of lane values up to their sign.
struct Constants {
    group: usize,
    values: Vec<(Symbol, Vec<Expr>)>,
    symbols: FxHashMap<Vec<Expr>, Symbol>,
}

impl Constants {
    /// The template's constant for the lanes' `values`: the value itself when the lanes agree,
    /// else ± a symbol (`None` when one of them is not a constant).
    fn of(&mut self, values: &[Expr]) -> Option<Expr> {
        if values.iter().all(|v| *v == values[0]) {
            return Some(values[0]);
        }
        if values.iter().any(|v| !free_symbols([*v]).is_empty()) {
            return None;
        }
        // The sign of the first lane that is not zero is taken out.
        let negative = values
            .iter()
            .find(|v| !v.is_zero())
            .is_some_and(|v| v.looks_negative());
        let key: Vec<Expr> = if negative {
            values.iter().map(|v| -*v).collect()
        } else {
            values.to_vec()
        };
        let n = self.values.len();
        let group = self.group;
        let s = *self.symbols.entry(key.clone()).or_insert_with(|| {
            let s = Symbol::new(&format!("__lane{group}_{n}"));
            self.values.push((s, key));
            s
        });
        let e = Expr::symbol(s);
        Some(if negative { -e } else { e })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::equivalent;
    use crate::model::urdf::{parse_urdf, UrdfOptions};

    fn floating(path: &str) -> crate::model::Robot {
        let text = std::fs::read_to_string(path).expect("the test robot");
        let options = UrdfOptions {
            floating_base: true,
            ..UrdfOptions::default()
        };
        parse_urdf(&text, path, &options).expect("a robot")
    }

    /// Each lane's template, its constants and joints put in, is B's entries of its subtree
    /// exactly (the base block's share of its bodies summed with the rest's).
    #[test]
    fn each_lane_of_the_template_is_its_legs_entries_of_b() {
        for (path, lanes) in [
            ("tests/data/urdf/quadruped18.urdf", 4),
            ("examples/urdf/solo12.urdf", 4),
        ] {
            let robot = floating(path);
            let chain = robot.instance();
            let groups = alike_subtrees(&chain);
            assert_eq!(groups.len(), 1, "{path}");
            assert_eq!(groups[0].lanes.len(), lanes, "{path}");
            let q: Vec<Expr> = robot.joint_q().into_iter().map(Expr::symbol).collect();
            let full = mass_matrix_at(&chain, &q);
            let g = &groups[0];
            let template = g.mass_matrix(&q);
            let o = 6;
            let (rest, _) = rest(&chain, &groups);
            assert!(rest.joints.is_empty());
            let rest_b = mass_matrix_at(&rest, &[]);
            let mut base = rest_b.clone();
            for l in 0..g.lanes.len() {
                let mut s = g.lane_substitution_of(l, &[&q]);
                let index = |t: usize| if t < o { t } else { o + g.lanes[l][t - o] };
                let n = template.len();
                for ti in 0..n {
                    for tj in 0..n {
                        let e = s.apply(template[ti][tj]);
                        if ti < o && tj < o {
                            base[ti][tj] += e;
                        } else {
                            assert!(
                                equivalent(e, full[index(ti)][index(tj)]),
                                "{path} lane {l} ({ti}, {tj})"
                            );
                        }
                    }
                }
            }
            for i in 0..o {
                for j in 0..o {
                    assert!(equivalent(base[i][j], full[i][j]), "{path} base ({i}, {j})");
                }
            }
        }
    }

    /// Each lane's template τ, its constants and joints put in, is τ's entries of its subtree,
    /// and the base's wrench is the rest's plus the lanes' (numerically, at a random state with
    /// a unit quaternion: the exact forms of τ are large).
    #[test]
    fn each_lane_of_the_templates_tau_is_its_legs_torques() {
        let robot = floating("tests/data/urdf/quadruped18.urdf");
        let chain = robot.instance();
        let groups = alike_subtrees(&chain);
        let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
        let (q, v, a) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
        let full = super::super::inverse_dynamics(&chain, &q, &v, &a, super::super::Terms::ALL);
        let g = &groups[0];
        let joints = [&q[7..], &v[6..], &a[6..]];
        let base_state = [&q[..7], &v[..6], &a[..6]];
        let template = g.inverse_dynamics(base_state, joints, super::super::Terms::ALL);
        let (rest, _) = rest(&chain, &groups);
        let mut base = super::super::inverse_dynamics(
            &rest,
            &q[..7],
            &v[..6],
            &a[..6],
            super::super::Terms::ALL,
        );
        let mut values: Vec<(Symbol, f64)> = Vec::new();
        let all: Vec<Symbol> = robot
            .q()
            .into_iter()
            .chain(robot.qd())
            .chain(robot.qdd())
            .collect();
        for (k, s) in all.iter().enumerate() {
            values.push((*s, ((k * 7919) % 1000) as f64 / 400.0 - 1.2));
        }
        let norm = values[3..7].iter().map(|(_, x)| x * x).sum::<f64>().sqrt();
        values[3..7].iter_mut().for_each(|(_, x)| *x /= norm);
        let mut eval = crate::expr::Evaluator::new(values);
        let mut x = |e: Expr| eval.eval(e).expect("bound");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        for l in 0..g.lanes.len() {
            let mut s = g.lane_substitution_of(l, &joints);
            for (t, e) in template.iter().enumerate() {
                let e = s.apply(*e);
                if t < 6 {
                    base[t] += e;
                } else {
                    let j = 6 + g.lanes[l][t - 6];
                    let (mine, want) = (x(e), x(full[j]));
                    assert!(
                        close(mine, want),
                        "lane {l} joint {t}: {mine} against {want}"
                    );
                }
            }
        }
        for t in 0..6 {
            let (mine, want) = (x(base[t]), x(full[t]));
            assert!(close(mine, want), "base {t}: {mine} against {want}");
        }
    }
}
