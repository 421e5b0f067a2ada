//! B and τ (g, C q̇, forward dynamics' B with the bias) of a tree with alike subtrees of the root
//! (`dynamics::alike`: a quadruped's legs, a hand's fingers), and ∂τ of a fixed-base one, as
//! candidates of the generated code:
//! the rest of the tree and the subtrees' entries that do not depend on the joints in scalar
//! code; the template's entries that do in 4-lane vector code, each lane one subtree (its joints'
//! sin and cos packed, its constants as lane literals, the base's motion as scalar
//! coefficients), read back lane by lane into the subtree's entries and summed into the base's.

use super::Builder;
use crate::dynamics::alike::{alike_subtrees, mass_matrix_at, rest, Alike, LANES};
use crate::dynamics::Terms;
use crate::expr::{Expr, Node, Rational, Substitution, Symbol};
use crate::model::instance::Instance;
use denavit_codegen::{LaneOp, LaneRead, Lanes};
use rustc_hash::{FxHashMap, FxHashSet};

/// B (n × n, symmetric) with its alike subtrees in lanes: the scalar part, all n² entries, and
/// the vector code that adds to its upper entries (row-major indices). `None` when the tree has
/// no alike subtrees.
pub(super) fn mass_matrix_in_lanes(
    b: &mut Builder,
    chain: &Instance<Expr>,
    joint_q: &[Expr],
    n: usize,
) -> Option<(Vec<Vec<Expr>>, Lanes)> {
    let groups = alike_subtrees(chain);
    if groups.is_empty() {
        return None;
    }
    let mut scalar = rest_mass_matrix(chain, &groups, joint_q, n);
    let mut program = Program::default();
    let mut reads: FxHashMap<usize, Vec<LaneRead>> = FxHashMap::default();
    for group in &groups {
        let template = group.mass_matrix(joint_q);
        let o = template.len() - group.lanes[0].len();
        let place = |l: usize, t: usize| place(chain, o, &group.lanes[l], t);
        let mut lanes = LaneValues::new(group, &[joint_q]);
        for (ti, row) in template.iter().enumerate() {
            for (tj, &e) in row.iter().enumerate().skip(ti) {
                if e.is_zero() {
                    continue;
                }
                // An entry of the joints in lanes, any other in each lane's scalar code.
                let vector = lanes.depends(e).then(|| program.vector(b, &mut lanes, e));
                for l in 0..group.lanes.len() {
                    let (i, j) = (place(l, ti), place(l, tj));
                    let (i, j) = (i.min(j), i.max(j));
                    match vector {
                        Some(d) => reads.entry(i * n + j).or_default().push((d, l, false)),
                        None => scalar[i][j] += lanes.lane(l, e),
                    }
                }
            }
        }
        program.memo.clear();
    }
    // The lower triangle mirrors the upper.
    for (i, j) in (0..n).flat_map(|i| (0..i).map(move |j| (i, j))) {
        scalar[i][j] = scalar[j][i];
    }
    Some((scalar, program.finish(reads)))
}

/// τ (n entries, Newton–Euler with `terms`: τ, g, C q̇ and the bias) with its alike subtrees in
/// lanes: the scalar part and the vector code that adds to its entries. `base`: the base's q, v,
/// v̇ (7, 6, 6 entries on a floating base); `joints`: each joint's q, q̇, q̈ (zeros where the
/// quantity has none). `None` when the tree has no alike subtrees.
pub(super) fn inverse_dynamics_in_lanes(
    b: &mut Builder,
    chain: &Instance<Expr>,
    (base, joints): ([&[Expr]; 3], [&[Expr]; 3]),
    terms: Terms,
    n: usize,
) -> Option<(Vec<Expr>, Lanes)> {
    let groups = alike_subtrees(chain);
    if groups.is_empty() {
        return None;
    }
    let (rest, kept) = rest(chain, &groups);
    let [q, v, a] = std::array::from_fn(|k| {
        let mine = kept.iter().map(|&j| joints[k][j]);
        base[k].iter().copied().chain(mine).collect::<Vec<Expr>>()
    });
    let rest_tau = crate::dynamics::inverse_dynamics(&rest, &q, &v, &a, terms);
    let o = base[1].len();
    let mut scalar = vec![Expr::zero(); n];
    for (t, e) in rest_tau.into_iter().enumerate() {
        scalar[place(chain, o, &kept, t)] = e;
    }
    let mut program = Program::default();
    let mut reads: FxHashMap<usize, Vec<LaneRead>> = FxHashMap::default();
    for group in &groups {
        let template = group.inverse_dynamics(base, joints, terms);
        let mut lanes = LaneValues::new(group, &joints);
        for (t, &e) in template.iter().enumerate() {
            if e.is_zero() {
                continue;
            }
            let vector = lanes.depends(e).then(|| program.vector(b, &mut lanes, e));
            for (l, members) in group.lanes.iter().enumerate() {
                let i = place(chain, o, members, t);
                match vector {
                    Some(d) => reads.entry(i).or_default().push((d, l, false)),
                    None => scalar[i] += lanes.lane(l, e),
                }
            }
        }
        program.memo.clear();
    }
    Some((scalar, program.finish(reads)))
}

/// A fixed-base tree's B, g, τ, C q̇ and forward dynamics' B with the bias, with its alike subtrees
/// in lanes (a hand's fingers), each its scalar part and its lane code: candidates beside the
/// scalar forms.
pub(super) struct FixedInLanes {
    pub mass_matrix: (Vec<Vec<Expr>>, Lanes),
    /// g, τ and C q̇, the order of `generate::fixed`'s vector functions.
    pub vectors: [(Vec<Expr>, Lanes); 3],
    /// Forward dynamics' B and bias τ(q, q̇, 0) in one output, row i B's row i then the bias's
    /// entry i (row-major, n × (n + 1)).
    pub mass_matrix_and_bias: (Vec<Expr>, Lanes),
}

/// [`FixedInLanes`] for a fixed-base tree: `joints` each joint's q, q̇, q̈ symbols. `None` on a
/// floating base, or when the tree has no alike subtrees.
pub(super) fn fixed_base_in_lanes(
    b: &mut Builder,
    chain: &Instance<Expr>,
    [q, qd, qdd]: [&[Expr]; 3],
    n: usize,
) -> Option<FixedInLanes> {
    if chain.base.is_some() {
        return None;
    }
    let mass_matrix = mass_matrix_in_lanes(b, chain, q, n)?;
    let zero = vec![Expr::zero(); q.len()];
    let velocity = Terms {
        gravity: false,
        drives: false,
    };
    let mut vector = |joints: [&[Expr]; 3], terms: Terms| {
        inverse_dynamics_in_lanes(b, chain, ([&[], &[], &[]], joints), terms, n)
    };
    let vectors = [
        vector([q, &zero, &zero], Terms::RIGID)?,
        vector([q, qd, qdd], Terms::ALL)?,
        vector([q, qd, &zero], velocity)?,
    ];
    let bias = vector([q, qd, &zero], Terms::ALL)?;
    let mass_matrix_and_bias = with_bias(mass_matrix.clone(), bias, n);
    Some(FixedInLanes {
        mass_matrix,
        vectors,
        mass_matrix_and_bias,
    })
}

/// B (its lanes adding to the upper entries) and the bias as one n × (n + 1) output, row i B's
/// row i then the bias's entry i; B's lanes add to both an entry and its mirror (the same lane
/// sums twice in the code, which the compiler merges; the instruction count counts them twice).
pub(super) fn with_bias(
    (b, b_lanes): (Vec<Vec<Expr>>, Lanes),
    (bias, bias_lanes): (Vec<Expr>, Lanes),
    n: usize,
) -> (Vec<Expr>, Lanes) {
    let scalar = (0..n)
        .flat_map(|i| b[i].iter().copied().chain([bias[i]]))
        .collect();
    let mirrored = super::mirrored_beside_bias(n);
    let bias_entry = |i: usize| vec![i * (n + 1) + n];
    let lanes = Lanes::combine((b_lanes, &mirrored), (bias_lanes, &bias_entry));
    (scalar, lanes)
}

/// [∂τ/∂q | ∂τ/∂q̇] (n × 2n, row-major) of a fixed-base tree with alike subtrees of the root (a
/// hand's fingers) in lanes: each group's template τ (Newton–Euler, every term) differentiated in
/// its joints' variables, and the rest of the tree's the same way in scalar code (the entries
/// between subtrees are zero). `joints`: each joint's q, q̇, q̈ symbols. `None` on a floating
/// base, or when the tree has no alike subtrees.
pub(super) fn tau_derivatives_in_lanes(
    b: &mut Builder,
    chain: &Instance<Expr>,
    joints: [&[Expr]; 3],
    n: usize,
) -> Option<(Vec<Expr>, Lanes)> {
    let groups = alike_subtrees(chain);
    if chain.base.is_some() || groups.is_empty() {
        return None;
    }
    // τ's derivatives in the variables of the joints `members` (positions, then rates).
    let derivatives = |tau: &[Expr], members: &[usize]| -> Option<[Vec<Vec<Expr>>; 2]> {
        let of = |x: &[Expr]| -> Option<Vec<Symbol>> {
            members.iter().map(|&j| x[j].as_symbol()).collect()
        };
        let (q, qd) = (of(joints[0])?, of(joints[1])?);
        Some([
            crate::expr::jacobian(tau, &q),
            crate::expr::jacobian(tau, &qd),
        ])
    };
    let index = |i: usize, k: usize, rates: usize| i * 2 * n + rates * n + k;
    let mut scalar = vec![Expr::zero(); 2 * n * n];
    let (rest, kept) = rest(chain, &groups);
    if !kept.is_empty() {
        let [q, qd, qdd] = joints.map(|x| kept.iter().map(|&j| x[j]).collect::<Vec<Expr>>());
        let tau = crate::dynamics::inverse_dynamics(&rest, &q, &qd, &qdd, Terms::ALL);
        for (rates, d) in derivatives(&tau, &kept)?.iter().enumerate() {
            for (ti, row) in d.iter().enumerate() {
                for (tk, e) in row.iter().enumerate() {
                    let (i, k) = (place(chain, 0, &kept, ti), place(chain, 0, &kept, tk));
                    scalar[index(i, k, rates)] = *e;
                }
            }
        }
    }
    let mut program = Program::default();
    let mut reads: FxHashMap<usize, Vec<LaneRead>> = FxHashMap::default();
    for group in &groups {
        let tau = group.inverse_dynamics([&[], &[], &[]], joints, Terms::ALL);
        let mut lanes = LaneValues::new(group, &joints);
        for (rates, d) in derivatives(&tau, &group.lanes[0])?.iter().enumerate() {
            for (ti, row) in d.iter().enumerate() {
                for (tk, &e) in row.iter().enumerate() {
                    if e.is_zero() {
                        continue;
                    }
                    let vector = lanes.depends(e).then(|| program.vector(b, &mut lanes, e));
                    for (l, members) in group.lanes.iter().enumerate() {
                        let (i, k) = (place(chain, 0, members, ti), place(chain, 0, members, tk));
                        match vector {
                            Some(v) => reads
                                .entry(index(i, k, rates))
                                .or_default()
                                .push((v, l, false)),
                            None => scalar[index(i, k, rates)] += lanes.lane(l, e),
                        }
                    }
                }
            }
        }
        program.memo.clear();
    }
    Some((scalar, program.finish(reads)))
}

/// The B of the joints in no group (and of the base's body), placed in the n × n matrix.
fn rest_mass_matrix(
    chain: &Instance<Expr>,
    groups: &[Alike],
    joint_q: &[Expr],
    n: usize,
) -> Vec<Vec<Expr>> {
    let (rest, kept) = rest(chain, groups);
    let q: Vec<Expr> = kept.iter().map(|&j| joint_q[j]).collect();
    let m = mass_matrix_at(&rest, &q);
    let o = m.len() - kept.len();
    let mut out = vec![vec![Expr::zero(); n]; n];
    for (ti, row) in m.iter().enumerate() {
        for (tj, e) in row.iter().enumerate() {
            out[place(chain, o, &kept, ti)][place(chain, o, &kept, tj)] = *e;
        }
    }
    out
}

/// Where entry t of a subtree's quantity goes in the robot's: the base's o entries first, then
/// joint `joints[t − o]`'s coordinate.
fn place(chain: &Instance<Expr>, o: usize, joints: &[usize], t: usize) -> usize {
    if t < o {
        t
    } else {
        o + chain.joints[joints[t - o]].coordinate
    }
}

/// What varies between a group's lanes: its constants' symbols and lane 0's joint variables, and
/// each lane's substitution.
struct LaneValues {
    varying: FxHashSet<Symbol>,
    subs: Vec<Substitution>,
    depends_memo: FxHashMap<Expr, bool>,
    joints: FxHashSet<Symbol>,
    joints_memo: FxHashMap<Expr, bool>,
}

impl LaneValues {
    /// `per_joint`: the variables of each joint of the chain (positions, rates, …).
    fn new(group: &Alike, per_joint: &[&[Expr]]) -> LaneValues {
        let joints: FxHashSet<Symbol> = per_joint
            .iter()
            .flat_map(|x| group.lanes[0].iter().filter_map(|&j| x[j].as_symbol()))
            .collect();
        let varying = group
            .constants
            .iter()
            .map(|(s, _)| *s)
            .chain(joints.iter().copied())
            .collect();
        LaneValues {
            varying,
            subs: (0..group.lanes.len())
                .map(|l| group.lane_substitution_of(l, per_joint))
                .collect(),
            depends_memo: FxHashMap::default(),
            joints,
            joints_memo: FxHashMap::default(),
        }
    }

    /// Whether `e` reads the group's joint variables.
    fn depends(&mut self, e: Expr) -> bool {
        reads(e, &self.joints, &mut self.joints_memo)
    }

    /// Whether `e` differs between the lanes.
    fn varies(&mut self, e: Expr) -> bool {
        reads(e, &self.varying, &mut self.depends_memo)
    }

    /// Lane l's value of `e` (lane 0's for a lane past the group's last).
    fn lane(&mut self, l: usize, e: Expr) -> Expr {
        let l = if l < self.subs.len() { l } else { 0 };
        self.subs[l].apply(e)
    }
}

/// Whether `e` reads one of `symbols`.
fn reads(e: Expr, symbols: &FxHashSet<Symbol>, memo: &mut FxHashMap<Expr, bool>) -> bool {
    if let Some(&r) = memo.get(&e) {
        return r;
    }
    let r = match &*e.node() {
        Node::Num(_) => false,
        Node::Sym(s) => symbols.contains(s),
        Node::Add(_, ts) => ts.iter().any(|(t, _)| reads(*t, symbols, memo)),
        Node::Mul(_, fs) => fs.iter().any(|(f, _)| reads(*f, symbols, memo)),
        Node::Fun(_, args) => args.iter().any(|a| reads(*a, symbols, memo)),
    };
    memo.insert(e, r);
    r
}

/// The vector code under construction, one vector per expression that varies between lanes.
#[derive(Default)]
struct Program {
    ops: Vec<LaneOp>,
    memo: FxHashMap<Expr, usize>,
}

impl Program {
    /// The vector code, its entries' reads (`reads`, by output entry) in the entries' order.
    fn finish(self, reads: FxHashMap<usize, Vec<LaneRead>>) -> Lanes {
        let mut entries: Vec<(usize, Vec<LaneRead>)> = reads.into_iter().collect();
        entries.sort_by_key(|(k, _)| *k);
        Lanes {
            ops: self.ops,
            entries,
        }
    }

    fn push(&mut self, e: Expr, op: LaneOp) -> usize {
        self.ops.push(op);
        let d = self.ops.len() - 1;
        self.memo.insert(e, d);
        d
    }

    /// The vector of `e`, which varies between the lanes: sums and integer powers of products
    /// in vector arithmetic, anything else (a joint's sine, a lane constant) packed from its four
    /// scalar values.
    fn vector(&mut self, b: &mut Builder, lanes: &mut LaneValues, e: Expr) -> usize {
        if let Some(&d) = self.memo.get(&e) {
            return d;
        }
        let op = match &*e.node() {
            Node::Add(c, ts) => {
                let mut uniform = vec![(Expr::one(), c.clone())];
                let mut terms = Vec::new();
                for (t, k) in ts {
                    if lanes.varies(*t) {
                        let d = self.vector(b, lanes, *t);
                        terms.push((Some(d), b.node(Expr::num(k.clone()))));
                    } else {
                        uniform.push((*t, k.clone()));
                    }
                }
                let u = Expr::linear(uniform);
                if !u.is_zero() {
                    terms.push((None, b.node(u)));
                }
                LaneOp::Lin(terms)
            }
            Node::Mul(c, fs) if fs.iter().all(|(f, k)| !lanes.varies(*f) || small_power(k)) => {
                let mut coefficient = vec![Expr::num(c.clone())];
                let mut factors = Vec::new();
                for (f, k) in fs {
                    if lanes.varies(*f) {
                        let d = self.vector(b, lanes, *f);
                        let times = k.as_i64().expect("a small power");
                        factors.extend(std::iter::repeat_n(d, times as usize));
                    } else {
                        coefficient.push(f.pow(k.clone()));
                    }
                }
                LaneOp::Product(b.node(Expr::mul_all(coefficient)), factors)
            }
            _ => LaneOp::Pack(std::array::from_fn(|l| {
                let value = lanes.lane(l, e);
                b.node(value)
            })),
        };
        self.push(e, op)
    }
}

/// A power a product of vectors computes by repeated multiplication: 1 to 4.
fn small_power(k: &Rational) -> bool {
    k.as_i64().is_some_and(|n| (1..=LANES as i64).contains(&n))
}
