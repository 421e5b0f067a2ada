//! What cannot be planned, refused before the search as a `PlanError`: a start or goal outside
//! the bounds or inside an obstacle, a stop at either end or a reversal between them (cusps are
//! rejected), a speed outside the limits, limits or weights that are not numbers of the right
//! sign.

use super::{Problem, State, Vehicle};

/// The start or the goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Start,
    Goal,
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            End::Start => "start",
            End::Goal => "goal",
        })
    }
}

/// The state as `(x, y, θ, v)`.
struct Shown<'a>(&'a State);

impl std::fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = self.0;
        write!(f, "({}, {}, {}, {})", s[0], s[1], s[2], s[3])
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    #[error("the start and goal states must be finite numbers")]
    NotFinite,
    /// A limit, the wheelbase or a weight out of its range (`what` names it and the range).
    #[error("{what}, not {value}")]
    BadValue { what: String, value: f64 },
    #[error("the bounds [xmin, xmax, ymin, ymax] must be finite with xmin < xmax and ymin < ymax, not {bounds:?}")]
    BadBounds { bounds: [f64; 4] },
    #[error("the {end} {} is outside the bounds [{}, {}] × [{}, {}]", Shown(.state), .bounds[0], .bounds[1], .bounds[2], .bounds[3])]
    OutsideBounds {
        end: End,
        state: State,
        bounds: [f64; 4],
    },
    /// `obstacle` counts from 1, as the file's `obstacle[k]`.
    #[error("the {end} {} is inside obstacle {obstacle} (obstacle[{obstacle}] of the file)", Shown(.state))]
    InObstacle {
        end: End,
        state: State,
        obstacle: usize,
    },
    #[error("the {end}'s speed is 0: the flat recovery is singular at a stop (the heading cannot be imposed there); give a small non-zero speed")]
    Stop { end: End },
    #[error(
        "the {end}'s speed {speed} is outside the limits v_min = {v_min} ≤ |v| ≤ v_max = {v_max}"
    )]
    SpeedOutsideLimits {
        end: End,
        speed: f64,
        v_min: f64,
        v_max: f64,
    },
    #[error("the start and goal speeds have opposite signs: the plan would pass a cusp (v = 0), where the flat recovery is singular; cusps are rejected, so both speeds must have the same sign")]
    Reversal,
    #[error("--iterations takes at least 1")]
    NoIterations,
}

fn bad(what: &str, value: f64) -> PlanError {
    PlanError::BadValue {
        what: what.to_string(),
        value,
    }
}

impl Problem {
    /// The first reason the problem cannot be planned.
    pub fn check(&self) -> Result<(), PlanError> {
        if self.start.iter().chain(&self.goal).any(|v| !v.is_finite()) {
            return Err(PlanError::NotFinite);
        }
        let l = &self.limits;
        if !(l.v_max.is_finite() && l.v_max > 0.0) {
            return Err(bad("v_max must be a positive speed", l.v_max));
        }
        if !(l.v_min.is_finite() && l.v_min >= 0.0 && l.v_min < l.v_max) {
            return Err(bad("v_min must be in [0, v_max)", l.v_min));
        }
        let turn = l.turn_max;
        match self.vehicle {
            Vehicle::Bicycle { l } => {
                if !(l.is_finite() && l > 0.0) {
                    return Err(bad("the wheelbase l must be positive", l));
                }
                if !(turn > 0.0 && turn < std::f64::consts::FRAC_PI_2) {
                    return Err(bad("phi_max must be positive and below π/2", turn));
                }
            }
            Vehicle::Unicycle => {
                if !(turn.is_finite() && turn > 0.0) {
                    return Err(bad("omega_max must be positive", turn));
                }
            }
        }
        let w = &self.weights;
        for (name, r) in [(self.vehicle.input(), w.r_turn), ("a", w.r_a)] {
            if !(r.is_finite() && r >= 0.0) {
                return Err(bad(
                    &format!("the cost weight r_{name} must be non-negative"),
                    r,
                ));
            }
        }
        let b = self.world.bounds;
        if !(b.iter().all(|v| v.is_finite()) && b[0] < b[1] && b[2] < b[3]) {
            return Err(PlanError::BadBounds { bounds: b });
        }
        for (end, s) in [(End::Start, self.start), (End::Goal, self.goal)] {
            if !(s[0] > b[0] && s[0] < b[1] && s[1] > b[2] && s[1] < b[3]) {
                return Err(PlanError::OutsideBounds {
                    end,
                    state: s,
                    bounds: b,
                });
            }
            if let Some(i) = self.world.obstacle_at(s[0], s[1]) {
                return Err(PlanError::InObstacle {
                    end,
                    state: s,
                    obstacle: i + 1,
                });
            }
            if s[3] == 0.0 {
                return Err(PlanError::Stop { end });
            }
            if s[3].abs() > l.v_max || s[3].abs() < l.v_min {
                return Err(PlanError::SpeedOutsideLimits {
                    end,
                    speed: s[3],
                    v_min: l.v_min,
                    v_max: l.v_max,
                });
            }
        }
        if self.start[3].signum() != self.goal[3].signum() {
            return Err(PlanError::Reversal);
        }
        if self.iterations == 0 {
            return Err(PlanError::NoIterations);
        }
        Ok(())
    }
}
