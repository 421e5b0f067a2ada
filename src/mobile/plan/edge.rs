//! The planner's steering function: the exact solution of the two-point boundary value problem
//! between two states (x, y, θ, v) by the flat cubics of `mobile flat` (the same closed form, in
//! numbers), the seed's edge cost J(τ) = ∫₀^τ (1 + r_φ φ² + r_a a²) dt, the duration τ that
//! minimises it (a one-dimensional search), and the edge's feasibility along its whole length
//! (speed and steering limits as polynomial inequalities in t, proven by `poly`).
//!
//! An edge keeps the sign of v (the direction of motion) throughout: a stop (ẋ = ẏ = 0), where
//! the flat recovery is singular and the robot would reverse at a cusp, makes it infeasible.
//! Cusps are rejected, not split.

use super::poly::{combine, derivative, mul, positive_on};

/// x, y, θ, v.
pub type State = [f64; 4];

/// The kinematic model: θ̇ = v tan φ / ℓ (bicycle) or θ̇ = ω (unicycle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Vehicle {
    Bicycle { l: f64 },
    Unicycle,
}

impl Vehicle {
    pub fn name(self) -> &'static str {
        match self {
            Vehicle::Bicycle { .. } => "bicycle",
            Vehicle::Unicycle => "unicycle",
        }
    }

    /// The name of the turning input: `phi` or `omega`.
    pub fn input(self) -> &'static str {
        match self {
            Vehicle::Bicycle { .. } => "phi",
            Vehicle::Unicycle => "omega",
        }
    }
}

/// Limits along every edge: v_min < |v| ≤ v_max and |φ| ≤ φ_max (bicycle) or |ω| ≤ ω_max
/// (unicycle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    pub v_max: f64,
    pub v_min: f64,
    /// φ_max (bicycle) or ω_max (unicycle).
    pub turn_max: f64,
}

/// The weights R = diag(r_turn, r_a) of the edge cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// r_φ (bicycle) or r_ω (unicycle).
    pub r_turn: f64,
    pub r_a: f64,
}

/// One edge: the cubics x(t) = Σ a_k t^k, y(t) = Σ b_k t^k on [0, duration] from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub from: State,
    pub to: State,
    pub duration: f64,
    pub a: [f64; 4],
    pub b: [f64; 4],
    /// J over the edge.
    pub cost: f64,
}

/// The state and the inputs at a time of an edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub v: f64,
    /// φ (bicycle) or ω (unicycle).
    pub turn: f64,
    /// a = v̇.
    pub accel: f64,
}

/// Gauss–Legendre nodes and weights on [−1, 1] (the positive half): 12 points for the cost of an
/// edge (relative error below 1e-10 on the edges here), 8 for the duration search.
const GAUSS_12: [(f64, f64); 6] = [
    (0.125_233_408_511_469, 0.249_147_045_813_403),
    (0.367_831_498_998_180, 0.233_492_536_538_355),
    (0.587_317_954_286_617, 0.203_167_426_723_066),
    (0.769_902_674_194_305, 0.160_078_328_543_346),
    (0.904_117_256_370_475, 0.106_939_325_995_318),
    (0.981_560_634_246_719, 0.047_175_336_386_512),
];
const GAUSS_8: [(f64, f64); 4] = [
    (0.183_434_642_495_650, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887),
    (0.796_666_477_413_627, 0.222_381_034_453_374),
    (0.960_289_856_497_536, 0.101_228_536_290_376),
];

/// The boundary values of the flat outputs: position and velocity of x and y at both ends.
#[derive(Clone, Copy, Debug)]
struct Ends {
    /// (z_i, ż_i, z_f, ż_f) for x, then y.
    x: [f64; 4],
    y: [f64; 4],
}

impl Ends {
    fn new(from: &State, to: &State) -> Ends {
        let (si, ci) = from[2].sin_cos();
        let (sf, cf) = to[2].sin_cos();
        Ends {
            x: [from[0], from[3] * ci, to[0], to[3] * cf],
            y: [from[1], from[3] * si, to[1], to[3] * sf],
        }
    }

    /// The seed's closed form: a_0 = z_i, a_1 = ż_i, and the 4×4 solve for a_2, a_3.
    fn cubics(&self, tau: f64) -> ([f64; 4], [f64; 4]) {
        let one = |[p0, d0, p1, d1]: [f64; 4]| {
            let gap = p1 - p0 - d0 * tau;
            let dv = d1 - d0;
            [
                p0,
                d0,
                (3.0 * gap - dv * tau) / (tau * tau),
                (dv * tau - 2.0 * gap) / (tau * tau * tau),
            ]
        };
        (one(self.x), one(self.y))
    }
}

/// The coefficients (lowest first) of the cubics joining `from` to `to` in time τ.
pub fn cubics(from: &State, to: &State, tau: f64) -> ([f64; 4], [f64; 4]) {
    Ends::new(from, to).cubics(tau)
}

impl Edge {
    /// The edge of duration τ (its cost evaluated).
    pub fn new(vehicle: Vehicle, weights: Weights, from: &State, to: &State, tau: f64) -> Edge {
        let mut e = Edge::between(from, to, &Ends::new(from, to), tau);
        e.cost = e.integrate(vehicle, weights, &GAUSS_12);
        e
    }

    /// The edge without its cost.
    fn between(from: &State, to: &State, ends: &Ends, tau: f64) -> Edge {
        let (a, b) = ends.cubics(tau);
        Edge {
            from: *from,
            to: *to,
            duration: tau,
            a,
            b,
            cost: f64::NAN,
        }
    }

    /// The direction of motion, the sign of v at both ends.
    pub fn direction(&self) -> f64 {
        if self.from[3] < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// ẋ, ẏ, ẍ, ÿ at t.
    fn rates(&self, t: f64) -> [f64; 4] {
        let (a, b) = (&self.a, &self.b);
        [
            a[1] + t * (2.0 * a[2] + 3.0 * t * a[3]),
            b[1] + t * (2.0 * b[2] + 3.0 * t * b[3]),
            2.0 * a[2] + 6.0 * t * a[3],
            2.0 * b[2] + 6.0 * t * b[3],
        ]
    }

    /// The turning input and the acceleration at t (0 and 0 where the edge stops).
    fn inputs(&self, vehicle: Vehicle, [xd, yd, xdd, ydd]: [f64; 4]) -> (f64, f64) {
        let p = xd * xd + yd * yd;
        if p <= 0.0 {
            return (0.0, 0.0);
        }
        let s = self.direction();
        let speed = p.sqrt();
        let c = xd * ydd - yd * xdd;
        let turn = match vehicle {
            Vehicle::Bicycle { l } => (l * c / (s * p * speed)).atan(),
            Vehicle::Unicycle => c / p,
        };
        (turn, s * (xd * xdd + yd * ydd) / speed)
    }

    pub fn at(&self, vehicle: Vehicle, t: f64) -> Point {
        let (a, b) = (&self.a, &self.b);
        let rates = self.rates(t);
        let [xd, yd, ..] = rates;
        let (turn, accel) = self.inputs(vehicle, rates);
        let s = self.direction();
        Point {
            x: a[0] + t * (a[1] + t * (a[2] + t * a[3])),
            y: b[0] + t * (b[1] + t * (b[2] + t * b[3])),
            theta: (s * yd).atan2(s * xd),
            v: s * xd.hypot(yd),
            turn,
            accel,
        }
    }

    /// J = ∫ (1 + r_turn turn² + r_a a²) dt by Gauss–Legendre quadrature.
    fn integrate(&self, vehicle: Vehicle, w: Weights, rule: &[(f64, f64)]) -> f64 {
        self.integrate_checked(vehicle, w, rule, None).0
    }

    /// J, and with `limits` how far the quadrature nodes go beyond them (the largest excess of
    /// |turn| over its limit plus that of the speed over v_max, 0 when within).
    fn integrate_checked(
        &self,
        vehicle: Vehicle,
        w: Weights,
        rule: &[(f64, f64)],
        limits: Option<&Limits>,
    ) -> (f64, f64) {
        let half = 0.5 * self.duration;
        let mut excess = 0.0f64;
        let mut f = |t: f64| {
            let rates = self.rates(t);
            let (turn, accel) = self.inputs(vehicle, rates);
            if let Some(l) = limits {
                let speed = rates[0].hypot(rates[1]);
                let over = (turn.abs() - l.turn_max).max(0.0) + (speed - l.v_max).max(0.0);
                excess = excess.max(over);
            }
            1.0 + w.r_turn * turn * turn + w.r_a * accel * accel
        };
        let sum: f64 = rule
            .iter()
            .map(|&(x, wt)| wt * (f(half * (1.0 - x)) + f(half * (1.0 + x))))
            .sum();
        (half * sum, excess)
    }

    /// The speed and turning limits hold on the whole edge (and the speed never reaches 0).
    pub fn feasible(&self, vehicle: Vehicle, limits: &Limits) -> bool {
        let dx = derivative(&self.a);
        let dy = derivative(&self.b);
        let (ddx, ddy) = (derivative(&dx), derivative(&dy));
        let p = combine(1.0, &mul(&dx, &dx), 1.0, &mul(&dy, &dy));
        let tau = self.duration;
        // A relative slack so that a limit met exactly at an end (a start at v_max) passes.
        let slack = 1e-9;
        let vmax2 = limits.v_max * limits.v_max * (1.0 + slack);
        let vmin2 = limits.v_min * limits.v_min * (1.0 - slack);
        if !positive_on(&combine(1.0, &p, -1.0, &[vmin2]), tau) {
            return false;
        }
        if !positive_on(&combine(-1.0, &p, 1.0, &[vmax2]), tau) {
            return false;
        }
        let c = combine(1.0, &mul(&dx, &ddy), -1.0, &mul(&dy, &ddx));
        let c2 = mul(&c, &c);
        let bound = match vehicle {
            // ℓ² c² < tan²φ_max P³.
            Vehicle::Bicycle { l } => {
                let t2 = limits.turn_max.tan().powi(2) * (1.0 + slack);
                combine(t2, &mul(&p, &mul(&p, &p)), -l * l, &c2)
            }
            // c² < ω_max² P².
            Vehicle::Unicycle => {
                let w2 = limits.turn_max.powi(2) * (1.0 + slack);
                combine(w2, &mul(&p, &p), -1.0, &c2)
            }
        };
        // Where c ≡ 0 (a straight edge) the bound is P's power, already positive.
        positive_on(&bound, tau) || c.iter().all(|&k| k.abs() <= 1e-15 * norm(&p))
    }
}

fn norm(p: &[f64]) -> f64 {
    p.iter().fold(0.0f64, |m, c| m.max(c.abs()))
}

/// The weight of the limits' excess in the duration search (J per radian or m/s beyond).
const PENALTY: f64 = 100.0;

/// The edge from `from` to `to` whose duration minimises J (within the limits where the
/// quadrature nodes can tell): a geometric grid from the fastest
/// duration the speed limit allows to eight times the chord at the mean boundary speed, then a
/// golden-section search about the best point, finished by a parabola. `None` when the states are the same point.
pub fn steer(
    vehicle: Vehicle,
    weights: Weights,
    limits: &Limits,
    from: &State,
    to: &State,
) -> Option<Edge> {
    let chord = (to[0] - from[0]).hypot(to[1] - from[1]);
    if chord == 0.0 {
        return None;
    }
    let mean = 0.5 * (from[3].abs() + to[3].abs());
    let fastest = chord / limits.v_max;
    let typical = (chord / mean.max(1e-9 * limits.v_max)).max(fastest);
    let lo = (0.25 * typical).max(fastest);
    let hi = (8.0 * typical).max(2.0 * lo);
    const GRID: usize = 7;
    let ratio = (hi / lo).powf(1.0 / (GRID - 1) as f64);
    let ends = Ends::new(from, to);
    // The search minimises J plus a penalty on the limits broken at the quadrature nodes, so
    // that it settles on the cheapest duration that keeps within them where one exists.
    let edge = |tau: f64| {
        let mut e = Edge::between(from, to, &ends, tau);
        let (j, excess) = e.integrate_checked(vehicle, weights, &GAUSS_8, Some(limits));
        e.cost = j + PENALTY * excess;
        e
    };
    let grid: Vec<Edge> = (0..GRID).map(|k| edge(lo * ratio.powi(k as i32))).collect();
    let best = (0..GRID)
        .min_by(|&i, &j| grid[i].cost.total_cmp(&grid[j].cost))
        .unwrap();
    let mut winner = grid[best];
    // Golden sections of the best cell and its neighbours, then a parabola through the last
    // three points.
    let (mut l, mut h) = (grid[best.saturating_sub(1)], grid[(best + 1).min(GRID - 1)]);
    let golden = 0.618_033_988_749_894_9;
    let at = |l: &Edge, h: &Edge, f: f64| edge(h.duration - f * (h.duration - l.duration));
    let (mut e1, mut e2) = (at(&l, &h, golden), at(&l, &h, 1.0 - golden));
    for _ in 0..8 {
        if e1.cost < e2.cost {
            h = e2;
            e2 = e1;
            e1 = at(&l, &h, golden);
        } else {
            l = e1;
            e1 = e2;
            e2 = at(&l, &h, 1.0 - golden);
        }
    }
    let (a, b, c) = if e1.cost < e2.cost {
        (l, e1, e2)
    } else {
        (e1, e2, h)
    };
    let (x0, x1, x2) = (a.duration, b.duration, c.duration);
    let (f0, f1, f2) = (a.cost, b.cost, c.cost);
    let den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
    if den != 0.0 {
        let x = x1 - 0.5 * ((x1 - x0).powi(2) * (f1 - f2) - (x1 - x2).powi(2) * (f1 - f0)) / den;
        if x > x0 && x < x2 {
            let e = edge(x);
            if e.cost < b.cost {
                e1 = e;
            }
        }
    }
    for e in [e1, e2] {
        if e.cost < winner.cost {
            winner = e;
        }
    }
    winner.cost = winner.integrate(vehicle, weights, &GAUSS_12);
    Some(winner)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BIKE: Vehicle = Vehicle::Bicycle { l: 1.0 };
    const W: Weights = Weights {
        r_turn: 1.0,
        r_a: 1.0,
    };

    #[test]
    fn edges_meet_both_states_and_match_the_symbolic_plan() {
        let (from, to) = ([0.0, 0.0, 0.0, 1.0], [4.0, 3.0, 0.5, 2.0]);
        let e = Edge::new(BIKE, W, &from, &to, 5.0);
        let p = crate::mobile::flat::FlatPlan::new("bicycle", from, to, 5.0, 1.0).unwrap();
        for k in 0..4 {
            assert!((e.a[k] - p.a[k]).abs() < 1e-12 && (e.b[k] - p.b[k]).abs() < 1e-12);
        }
        for t in [0.0, 1.3, 2.5, 5.0] {
            let (got, want) = (e.at(BIKE, t), p.sample(t));
            for (g, w) in [
                (got.x, want.x),
                (got.y, want.y),
                (got.theta, want.theta),
                (got.v, want.v),
                (got.turn, want.input),
            ] {
                assert!((g - w).abs() < 1e-12, "t = {t}: {g} vs {w}");
            }
        }
    }

    #[test]
    fn a_straight_run_costs_its_time() {
        // Along x at speed 2 over 6: at τ = 3 no steering and no acceleration, J = 3; a little
        // faster in the middle trades acceleration for time. The search finds the minimum of a
        // fine scan.
        let limits = Limits {
            v_max: 3.0,
            v_min: 0.0,
            turn_max: 0.5,
        };
        let (from, to) = ([0.0, 0.0, 0.0, 2.0], [6.0, 0.0, 0.0, 2.0]);
        assert!((Edge::new(BIKE, W, &from, &to, 3.0).cost - 3.0).abs() < 1e-12);
        let e = steer(BIKE, W, &limits, &from, &to).unwrap();
        let scan = (1..=10_000)
            .map(|k| Edge::new(BIKE, W, &from, &to, 2.0 + 1e-4 * k as f64).cost)
            .fold(f64::INFINITY, f64::min);
        assert!(
            e.cost < 3.0 && (e.cost - scan).abs() < 1e-6,
            "{e:?} vs {scan}"
        );
        assert!(e.feasible(BIKE, &limits));
        // The cost of an edge is the integral: a finer rule agrees.
        let e = Edge::new(BIKE, W, &[0.0, 0.0, 0.0, 1.0], &[3.0, 2.0, 1.0, 1.5], 3.5);
        let n = 20_000;
        let h = e.duration / n as f64;
        let f = |t: f64| {
            let p = e.at(BIKE, t);
            1.0 + p.turn * p.turn + p.accel * p.accel
        };
        let simpson: f64 = (0..n)
            .map(|k| {
                let t = k as f64 * h;
                h / 6.0 * (f(t) + 4.0 * f(t + 0.5 * h) + f(t + h))
            })
            .sum();
        assert!(
            (simpson - e.cost).abs() < 1e-8 * simpson,
            "{simpson} vs {}",
            e.cost
        );
    }

    #[test]
    fn limits_are_checked_along_the_whole_edge() {
        let loose = Limits {
            v_max: 10.0,
            v_min: 0.0,
            turn_max: 1.5,
        };
        // A U-turn in a short time steers hard in the middle, not at the ends.
        let e = Edge::new(BIKE, W, &[0.0, 0.0, 0.0, 1.0], &[0.0, 2.0, 3.0, 1.0], 3.0);
        let peak = (0..=300)
            .map(|k| e.at(BIKE, 0.01 * k as f64).turn.abs())
            .fold(0.0f64, f64::max);
        assert!(e.feasible(BIKE, &loose));
        let tight = Limits {
            turn_max: 0.9 * peak,
            ..loose
        };
        assert!(!e.feasible(BIKE, &tight), "peak {peak}");
        let just = Limits {
            turn_max: 1.01 * peak,
            ..loose
        };
        assert!(e.feasible(BIKE, &just), "peak {peak}");
        // Out and back along a line stops (a cusp): rejected whatever the limits.
        let e = Edge::new(BIKE, W, &[0.0, 0.0, 0.0, 1.0], &[0.0, 0.0, 0.0, 1.0], 2.0);
        assert!(!e.feasible(BIKE, &loose));
        // The speed limit: a fast middle.
        let e = Edge::new(
            Vehicle::Unicycle,
            W,
            &[0.0, 0.0, 0.0, 1.0],
            &[6.0, 0.0, 0.0, 1.0],
            2.0,
        );
        let vmax = e.at(Vehicle::Unicycle, 1.0).v;
        let speed = |v_max| Limits {
            v_max,
            v_min: 0.0,
            turn_max: 1.0,
        };
        assert!(!e.feasible(Vehicle::Unicycle, &speed(0.99 * vmax)));
        assert!(e.feasible(Vehicle::Unicycle, &speed(1.01 * vmax)));
    }
}
