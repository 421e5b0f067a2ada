//! Kinodynamic planning for the bicycle and the unicycle (the seed's Exercise 4.2): RRT* whose
//! steering function is the exact flat solution of the two-point boundary value problem.
//!
//! - `poly`: polynomials on an interval, their sign and roots (Bernstein subdivision);
//! - `edge`: one edge, its cost J = ∫ (1 + r φ² + r_a a²) dt, its best duration and its limits;
//! - `world`: the bounds and obstacles, and the exact collision test of an edge;
//! - `file`: the obstacles file (`[[obstacle]]`, `bounds`, `[limits]`, `[cost]`);
//! - `rrt`: the search;
//! - `check`: what cannot be planned, as `PlanError`.
//!
//! `Problem::check` refuses what cannot be planned (a start or goal outside the bounds or in an
//! obstacle, a stop or a reversal between them, limits broken at either end); `plan` always
//! answers, with `found = false` when no path was found.

mod check;
pub mod code;
pub mod edge;
pub mod file;
pub mod poly;
pub mod rrt;
pub mod world;

pub use check::{End, PlanError};
pub use edge::{Edge, Limits, Point, State, Vehicle, Weights};
pub use world::{Bounds, Obstacle, World};

/// Everything the planner needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub vehicle: Vehicle,
    pub start: State,
    pub goal: State,
    pub world: World,
    pub limits: Limits,
    pub weights: Weights,
    pub iterations: usize,
    pub seed: u64,
}

/// A plan: the path's edges from the start to the goal (none when not found) and the tree.
#[derive(Clone, Debug)]
pub struct Plan {
    pub problem: Problem,
    pub found: bool,
    /// The total J of the path.
    pub cost: Option<f64>,
    pub segments: Vec<Edge>,
    /// Every edge of the final tree (for the picture).
    pub tree: Vec<Edge>,
    pub iterations: usize,
    /// The tree's nodes, and the edges steered while growing it.
    pub nodes: usize,
    pub steered: usize,
}

/// The limits where the file gives none: v_max twice the faster end's speed, φ_max = π/4,
/// ω_max = π/2 rad/s, v_min = 0.
pub const DEFAULT_PHI_MAX: f64 = std::f64::consts::FRAC_PI_4;
pub const DEFAULT_OMEGA_MAX: f64 = std::f64::consts::FRAC_PI_2;

/// The bounds where the file gives none: the box of the start, the goal and the obstacles,
/// widened by a quarter of its larger side (at least 1) on every side.
pub fn default_bounds(start: &State, goal: &State, obstacles: &[Obstacle]) -> Bounds {
    let mut b = [
        start[0].min(goal[0]),
        start[0].max(goal[0]),
        start[1].min(goal[1]),
        start[1].max(goal[1]),
    ];
    for o in obstacles {
        let c = o.bounding_box();
        b = [
            b[0].min(c[0]),
            b[1].max(c[1]),
            b[2].min(c[2]),
            b[3].max(c[3]),
        ];
    }
    let pad = (0.25 * (b[1] - b[0]).max(b[3] - b[2])).max(1.0);
    [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad]
}

impl Problem {
    /// The problem from the command line's values and an obstacles file (or none), with the
    /// defaults above for what the file leaves out, and r_φ = r_a = 1.
    pub fn new(
        vehicle: Vehicle,
        start: State,
        goal: State,
        file: file::ObstacleFile,
        iterations: usize,
        seed: u64,
    ) -> Problem {
        let bounds = file
            .bounds
            .unwrap_or_else(|| default_bounds(&start, &goal, &file.obstacles));
        let turn_max = file.turn_max.unwrap_or(match vehicle {
            Vehicle::Bicycle { .. } => DEFAULT_PHI_MAX,
            Vehicle::Unicycle => DEFAULT_OMEGA_MAX,
        });
        Problem {
            vehicle,
            start,
            goal,
            world: World::new(bounds, file.obstacles),
            limits: Limits {
                v_max: file
                    .v_max
                    .unwrap_or(2.0 * start[3].abs().max(goal[3].abs())),
                v_min: file.v_min.unwrap_or(0.0),
                turn_max,
            },
            weights: Weights {
                r_turn: file.r_turn.unwrap_or(1.0),
                r_a: file.r_a.unwrap_or(1.0),
            },
            iterations,
            seed,
        }
    }
}

/// Plans: RRT* from the start, `found = false` when the goal was not reached.
pub fn plan(problem: &Problem) -> Result<Plan, PlanError> {
    problem.check()?;
    let s = rrt::search(problem);
    let mut segments = Vec::new();
    if let Some(mut n) = s.goal {
        while let Some(e) = s.nodes[n].edge {
            segments.push(e);
            n = s.nodes[n].parent;
        }
        segments.reverse();
    }
    Ok(Plan {
        problem: problem.clone(),
        found: s.goal.is_some(),
        cost: s.goal.map(|g| s.nodes[g].cost),
        segments,
        tree: s.nodes.iter().filter_map(|n| n.edge).collect(),
        iterations: s.iterations,
        nodes: s.nodes.len(),
        steered: s.steered,
    })
}

impl Plan {
    /// The path's total duration.
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|e| e.duration).sum()
    }

    /// The state and inputs at time t of the path (clamped to [0, duration]).
    pub fn sample(&self, t: f64) -> Option<Point> {
        let mut t0 = 0.0;
        let last = self.segments.len().checked_sub(1)?;
        for (k, e) in self.segments.iter().enumerate() {
            if t <= t0 + e.duration || k == last {
                return Some(e.at(self.problem.vehicle, (t - t0).clamp(0.0, e.duration)));
            }
            t0 += e.duration;
        }
        None
    }

    /// Rows [t, x, y, θ, v, φ or ω]: `per_segment` steps in each segment, from the start state
    /// to the goal state (the segments' ends included once).
    pub fn samples(&self, per_segment: usize) -> Vec<[f64; 6]> {
        let mut rows = Vec::new();
        let mut t0 = 0.0;
        let n = per_segment.max(1);
        for (k, e) in self.segments.iter().enumerate() {
            let first = if k == 0 { 0 } else { 1 };
            for i in first..=n {
                let t = e.duration * i as f64 / n as f64;
                let p = e.at(self.problem.vehicle, t);
                rows.push([t0 + t, p.x, p.y, p.theta, p.v, p.turn]);
            }
            t0 += e.duration;
        }
        rows
    }
}
