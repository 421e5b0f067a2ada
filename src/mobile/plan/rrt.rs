//! Kinodynamic RRT* (Karaman and Frazzoli; the exact-steering variant of Webb and van den Berg):
//! every new state is joined to the tree by an exact edge from `edge::steer`, its parent is the
//! near node that reaches it at least cost, and the near nodes are rewired through it when that
//! is cheaper. The near set shrinks as γ (log n / n)^(1/4) in the state space scaled to the unit
//! box (x and y by the bounds, θ by 2π, v by v_max), at most `NEAR_MAX` nodes. A new state within
//! the goal region tries an exact edge to the goal; the goal is then a node of the tree, and later
//! nodes may rewire it. An edge's duration is the one of least J, or when that edge breaks a
//! limit or hits an obstacle, the first of `SLOWER` times it that does not. Edges are tried in
//! order of a lower bound of their cost (J ≥ τ ≥ chord / v_max), so most are never steered.
//!
//! Samples: half uniform in (x, y, θ, v) (the density stays bounded below everywhere, as RRT*
//! needs), the rest in the nearest node's reachable cone or on the goal's approach, where far
//! fewer edges turn more than the limits allow.
//!
//! One seeded ChaCha8 generator draws every random number: the same seed gives the same plan.

use super::edge::{steer, Edge, State, Vehicle};
use super::Problem;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The near set's radius scale γ (in the unit box).
const GAMMA: f64 = 1.0;
/// The longest step from the nearest node toward a sample (in the unit box).
const STEP: f64 = 0.2;
/// At most this many near nodes are tried.
const NEAR_MAX: usize = 24;
/// The probability of trying the goal from its near nodes, and that of sampling a state on the
/// goal's approach (the uniform samples keep the density bounded below everywhere).
const GOAL_BIAS: f64 = 0.05;
/// How far behind the goal an approach sample lies, at most, relative to the workspace.
const APPROACH: f64 = 0.2;
/// The slower durations tried when the best edge is not feasible, relative to its duration.
const SLOWER: [f64; 2] = [1.5, 2.25];
/// Half the width of the headings of the goal's approach samples (half of it) and of the cone
/// samples (a quarter of it) about their arcs' headings.
const HEADING_SPREAD: f64 = 0.6;
/// The goal region: new states this close to the goal in the plane (in the unit box, whatever
/// their heading and speed) try to reach it.
const GOAL_REGION: f64 = 0.25;

const NONE: usize = usize::MAX;

#[derive(Clone, Debug)]
pub struct Node {
    pub state: State,
    pub parent: usize,
    pub cost: f64,
    /// The edge from the parent (none for the root).
    pub edge: Option<Edge>,
    children: Vec<usize>,
}

/// The search's result: the tree and the goal's node, if reached.
#[derive(Clone, Debug)]
pub struct Search {
    pub nodes: Vec<Node>,
    pub goal: Option<usize>,
    pub iterations: usize,
    /// Edges steered (duration searches run).
    pub steered: usize,
}

struct Tree<'p> {
    p: &'p Problem,
    nodes: Vec<Node>,
    /// The states in the unit box, for distances.
    scaled: Vec<[f64; 4]>,
    goal: Option<usize>,
    /// The nodes whose edge to the goal is not feasible or not free.
    goal_failed: Vec<bool>,
    steered: usize,
}

impl Tree<'_> {
    fn scale(&self, s: &State) -> [f64; 4] {
        let b = &self.p.world.bounds;
        [
            (s[0] - b[0]) / (b[1] - b[0]),
            (s[1] - b[2]) / (b[3] - b[2]),
            s[2] / (2.0 * PI),
            s[3] / self.p.limits.v_max,
        ]
    }

    fn distance2(a: &[f64; 4], b: &[f64; 4]) -> f64 {
        let mut dt = (a[2] - b[2]).rem_euclid(1.0);
        if dt > 0.5 {
            dt = 1.0 - dt;
        }
        let (dx, dy, dv) = (a[0] - b[0], a[1] - b[1], a[3] - b[3]);
        dx * dx + dy * dy + dt * dt + dv * dv
    }

    /// The node nearest to a (scaled) state.
    fn nearest(&self, scaled: &[f64; 4]) -> usize {
        (0..self.nodes.len())
            .min_by(|&i, &j| {
                Tree::distance2(&self.scaled[i], scaled)
                    .total_cmp(&Tree::distance2(&self.scaled[j], scaled))
            })
            .unwrap_or(0)
    }

    fn add(&mut self, state: State, parent: usize, edge: Option<Edge>) -> usize {
        let cost = edge.map_or(0.0, |e| self.nodes[parent].cost + e.cost);
        let id = self.nodes.len();
        if parent != NONE {
            self.nodes[parent].children.push(id);
        }
        self.scaled.push(self.scale(&state));
        self.nodes.push(Node {
            state,
            parent,
            cost,
            edge,
            children: Vec::new(),
        });
        id
    }

    /// A lower bound of the cost of any feasible edge between the states.
    fn lower_bound(&self, a: &State, b: &State) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1]) / self.p.limits.v_max
    }

    /// The edge of least J if it is feasible and collision-free; else the first of the slower
    /// edges (SLOWER times its duration) that is.
    fn connect(&mut self, from: &State, to: &State) -> Option<Edge> {
        self.steered += 1;
        let p = self.p;
        let best = steer(p.vehicle, p.weights, &p.limits, from, to)?;
        let ok = |e: &Edge| e.feasible(p.vehicle, &p.limits) && p.world.edge_free(e);
        if ok(&best) {
            return Some(best);
        }
        SLOWER
            .iter()
            .map(|f| Edge::new(p.vehicle, p.weights, from, to, f * best.duration))
            .find(ok)
    }

    /// The nodes near the scaled state, nearest first (the nearest node at least).
    fn near(&self, at: &[f64; 4]) -> Vec<usize> {
        let n = self.nodes.len() as f64;
        let r = (GAMMA * ((n + 1.0).ln() / (n + 1.0)).powf(0.25)).min(STEP * 1.5);
        let mut nearest = (f64::INFINITY, 0);
        let mut d: Vec<(f64, usize)> = Vec::new();
        for (i, s) in self.scaled.iter().enumerate() {
            let d2 = Self::distance2(s, at);
            if d2 < nearest.0 {
                nearest = (d2, i);
            }
            if d2 <= r * r {
                d.push((d2, i));
            }
        }
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut out: Vec<usize> = d.iter().take(NEAR_MAX).map(|&(_, i)| i).collect();
        if out.is_empty() {
            out.push(nearest.1);
        }
        out
    }

    /// Joins `state` through its cheapest near parent; rewires the near nodes through it.
    fn extend(&mut self, state: State, scaled: [f64; 4]) -> Option<usize> {
        let near = self.near(&scaled);
        let mut order: Vec<(f64, usize)> = near
            .iter()
            .map(|&i| {
                (
                    self.nodes[i].cost + self.lower_bound(&self.nodes[i].state, &state),
                    i,
                )
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut best: Option<(f64, usize, Edge)> = None;
        for (bound, i) in order {
            if best.as_ref().is_some_and(|b| bound >= b.0) {
                break;
            }
            let from = self.nodes[i].state;
            if let Some(e) = self.connect(&from, &state) {
                let c = self.nodes[i].cost + e.cost;
                if best.as_ref().is_none_or(|b| c < b.0) {
                    best = Some((c, i, e));
                }
            }
        }
        let (_, parent, edge) = best?;
        let id = self.add(state, parent, Some(edge));
        for i in near {
            if i == parent || self.nodes[i].parent == NONE {
                continue;
            }
            let target = self.nodes[i].state;
            if self.nodes[id].cost + self.lower_bound(&state, &target) >= self.nodes[i].cost {
                continue;
            }
            if let Some(e) = self.connect(&state, &target) {
                if self.nodes[id].cost + e.cost < self.nodes[i].cost {
                    self.reparent(i, id, e);
                }
            }
        }
        Some(id)
    }

    fn reparent(&mut self, child: usize, parent: usize, edge: Edge) {
        let old = self.nodes[child].parent;
        self.nodes[old].children.retain(|&c| c != child);
        self.nodes[parent].children.push(child);
        let delta = self.nodes[parent].cost + edge.cost - self.nodes[child].cost;
        self.nodes[child].parent = parent;
        self.nodes[child].edge = Some(edge);
        let mut stack = vec![child];
        while let Some(n) = stack.pop() {
            self.nodes[n].cost += delta;
            stack.extend(self.nodes[n].children.iter().copied());
        }
    }

    /// Tries the exact edge from node `from` to the goal (not again once it failed: the edge
    /// between two fixed states does not change).
    fn try_goal(&mut self, from: usize) {
        if self.goal_failed.len() <= from {
            self.goal_failed.resize(self.nodes.len(), false);
        }
        if self.goal_failed[from] {
            return;
        }
        let goal = self.p.goal;
        let start = self.nodes[from].state;
        if let Some(g) = self.goal {
            if from == g
                || self.nodes[from].cost + self.lower_bound(&start, &goal) >= self.nodes[g].cost
            {
                return;
            }
        }
        let Some(e) = self.connect(&start, &goal) else {
            self.goal_failed[from] = true;
            return;
        };
        let c = self.nodes[from].cost + e.cost;
        match self.goal {
            None => self.goal = Some(self.add(goal, from, Some(e))),
            Some(g) if c < self.nodes[g].cost => self.reparent(g, from, e),
            Some(_) => {}
        }
    }
}

/// Runs the search.
pub fn search(p: &Problem) -> Search {
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let mut tree = Tree {
        p,
        nodes: Vec::new(),
        scaled: Vec::new(),
        goal: None,
        goal_failed: Vec::new(),
        steered: 0,
    };
    tree.add(p.start, NONE, None);
    let goal_scaled = tree.scale(&p.goal);
    let sign = p.start[3].signum();
    let (v_lo, v_hi) = (p.limits.v_min.max(0.1 * p.limits.v_max), p.limits.v_max);
    tree.try_goal(0);
    for _ in 0..p.iterations {
        let draw: [f64; 6] = std::array::from_fn(|_| rng.random());
        if draw[4] < GOAL_BIAS {
            // The goal: improve its parent from the nodes near it.
            let near = tree.near(&goal_scaled);
            for i in near {
                tree.try_goal(i);
            }
            continue;
        }
        let mut state = sample(p, &draw, sign, (v_lo, v_hi));
        let mut scaled = tree.scale(&state);
        // Steps no longer than STEP in the plane from the nearest node.
        let nearest = tree.nearest(&scaled);
        let from = tree.scaled[nearest];
        let at = tree.nodes[nearest].state;
        let planar = (scaled[0] - from[0]).hypot(scaled[1] - from[1]);
        if planar > STEP {
            let k = STEP / planar;
            state[0] = at[0] + k * (state[0] - at[0]);
            state[1] = at[1] + k * (state[1] - at[1]);
        }
        // Half of the uniform samples are moved into the nearest node's reachable cone.
        if draw[5] < 0.5 && draw[4] >= 2.0 * GOAL_BIAS {
            into_cone(p, &mut state, &at, sign, draw[2]);
        }
        scaled = tree.scale(&state);
        if !p.world.free(state[0], state[1]) {
            continue;
        }
        if let Some(id) = tree.extend(state, scaled) {
            let planar = (scaled[0] - goal_scaled[0]).hypot(scaled[1] - goal_scaled[1]);
            if planar <= GOAL_REGION {
                tree.try_goal(id);
            }
        }
    }
    Search {
        nodes: tree.nodes,
        goal: tree.goal,
        iterations: p.iterations,
        steered: tree.steered,
    }
}

/// A random state from the draws: uniform in the bounds, headings and speeds (|v| in
/// [v_lo, v_hi], the start's sign), or, for a draw below twice the goal bias, on the goal's
/// approach: behind the goal along its heading (a twentieth to a fifth of the workspace), the
/// heading and speed near the goal's.
fn sample(p: &Problem, draw: &[f64; 6], sign: f64, (v_lo, v_hi): (f64, f64)) -> State {
    let b = p.world.bounds;
    if draw[4] < 2.0 * GOAL_BIAS {
        let g = p.goal;
        let back = APPROACH * (b[1] - b[0]).max(b[3] - b[2]) * (0.25 + 0.75 * draw[0]);
        let side = 0.3 * back * (2.0 * draw[1] - 1.0);
        let (sn, cs) = g[2].sin_cos();
        return [
            g[0] - sign * back * cs - side * sn,
            g[1] - sign * back * sn + side * cs,
            g[2] + 0.5 * HEADING_SPREAD * (2.0 * draw[2] - 1.0),
            (g[3] * (0.7 + 0.6 * draw[3])).clamp(-v_hi, v_hi),
        ];
    }
    [
        b[0] + draw[0] * (b[1] - b[0]),
        b[2] + draw[1] * (b[3] - b[2]),
        PI * (2.0 * draw[2] - 1.0),
        sign * (v_lo + draw[3] * (v_hi - v_lo)),
    ]
}

/// Moves a sample into the reachable cone of the node at state `at`: the point at the same
/// distance along a circular arc of at most 0.6 times the largest curvature, turned toward the
/// sample, with the arc's heading there (± a quarter of HEADING_SPREAD, from the draw `spread`).
fn into_cone(p: &Problem, state: &mut State, at: &State, sign: f64, spread: f64) {
    let (dx, dy) = (state[0] - at[0], state[1] - at[1]);
    let d = dx.hypot(dy);
    let kappa = match p.vehicle {
        Vehicle::Bicycle { l } => p.limits.turn_max.tan() / l,
        Vehicle::Unicycle => p.limits.turn_max / at[3].abs().max(1e-9),
    };
    let cone = (0.3 * d * kappa).min(0.6);
    let toward = (sign * dy).atan2(sign * dx) - at[2];
    let delta = ((toward + PI).rem_euclid(2.0 * PI) - PI).clamp(-cone, cone);
    let (sn, cs) = (at[2] + delta).sin_cos();
    state[0] = at[0] + sign * d * cs;
    state[1] = at[1] + sign * d * sn;
    state[2] = at[2] + 2.0 * delta + HEADING_SPREAD * 0.25 * (2.0 * spread - 1.0);
    state[2] = (state[2] + PI).rem_euclid(2.0 * PI) - PI;
}
