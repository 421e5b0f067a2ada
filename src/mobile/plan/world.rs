//! The planner's workspace: the bounds, circles and polygons, and the exact collision test of an
//! edge's swept path. The path is the curve (x(t), y(t)) of two cubics, so
//!
//! - staying inside the bounds is four cubic inequalities,
//! - missing a circle is (x − c_x)² + (y − c_y)² − r² > 0, a sextic,
//!
//! all proven on the whole edge by `poly::positive_on`; and a polygon is missed when the curve
//! crosses none of its sides (the roots of the cubic n·(z(t) − p) on each side's line, kept where
//! they fall within the side) and the edge starts outside it. A quick test on the bounding box
//! of the Bernstein control points (the curve lies in their hull) skips far obstacles.

use super::edge::Edge;
use super::poly::{bernstein, combine, mul, positive_on, roots_on};

#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    Circle {
        center: [f64; 2],
        radius: f64,
    },
    /// The vertices in order (either orientation; not necessarily convex).
    Polygon {
        points: Vec<[f64; 2]>,
    },
}

/// xmin, xmax, ymin, ymax.
pub type Bounds = [f64; 4];

#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub bounds: Bounds,
    pub obstacles: Vec<Obstacle>,
    /// Each obstacle's bounding box.
    boxes: Vec<Bounds>,
}

impl Obstacle {
    pub fn bounding_box(&self) -> Bounds {
        match self {
            Obstacle::Circle { center, radius } => [
                center[0] - radius,
                center[0] + radius,
                center[1] - radius,
                center[1] + radius,
            ],
            Obstacle::Polygon { points } => points.iter().fold(
                [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, p| {
                    [
                        b[0].min(p[0]),
                        b[1].max(p[0]),
                        b[2].min(p[1]),
                        b[3].max(p[1]),
                    ]
                },
            ),
        }
    }

    /// The point is inside or on the boundary.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Obstacle::Circle { center, radius } => (x - center[0]).hypot(y - center[1]) <= *radius,
            Obstacle::Polygon { points } => {
                let n = points.len();
                let mut inside = false;
                for i in 0..n {
                    let (p, q) = (points[i], points[(i + 1) % n]);
                    if on_segment(p, q, x, y) {
                        return true;
                    }
                    if (p[1] > y) != (q[1] > y) {
                        let cross = p[0] + (y - p[1]) / (q[1] - p[1]) * (q[0] - p[0]);
                        if x < cross {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }
}

fn on_segment(p: [f64; 2], q: [f64; 2], x: f64, y: f64) -> bool {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let cross = dx * (y - p[1]) - dy * (x - p[0]);
    let dot = dx * (x - p[0]) + dy * (y - p[1]);
    cross.abs() <= 1e-12 * (dx.abs() + dy.abs()) && dot >= 0.0 && dot <= dx * dx + dy * dy
}

impl World {
    pub fn new(bounds: Bounds, obstacles: Vec<Obstacle>) -> World {
        let boxes = obstacles.iter().map(Obstacle::bounding_box).collect();
        World {
            bounds,
            obstacles,
            boxes,
        }
    }

    /// The point is strictly inside the bounds and outside every obstacle.
    pub fn free(&self, x: f64, y: f64) -> bool {
        let b = &self.bounds;
        x > b[0]
            && x < b[1]
            && y > b[2]
            && y < b[3]
            && !self.obstacles.iter().any(|o| o.contains(x, y))
    }

    /// The obstacle (index) that contains the point, if any.
    pub fn obstacle_at(&self, x: f64, y: f64) -> Option<usize> {
        self.obstacles.iter().position(|o| o.contains(x, y))
    }

    /// The whole swept path of the edge stays inside the bounds and misses every obstacle
    /// (the edge starts at a free point).
    pub fn edge_free(&self, e: &Edge) -> bool {
        let tau = e.duration;
        let hull = |c: &[f64; 4]| {
            bernstein(c, tau)
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                })
        };
        let (hx, hy) = (hull(&e.a), hull(&e.b));
        let b = &self.bounds;
        // Inside the bounds: the hull first, the cubics when the hull reaches out.
        let within = |c: &[f64; 4], hull: (f64, f64), lo: f64, hi: f64| {
            (hull.0 > lo && hull.1 < hi)
                || (positive_on(&combine(1.0, c, -1.0, &[lo]), tau)
                    && positive_on(&combine(-1.0, c, 1.0, &[hi]), tau))
        };
        if !within(&e.a, hx, b[0], b[1]) || !within(&e.b, hy, b[2], b[3]) {
            return false;
        }
        for (o, bx) in self.obstacles.iter().zip(&self.boxes) {
            if hx.1 < bx[0] || hx.0 > bx[1] || hy.1 < bx[2] || hy.0 > bx[3] {
                continue;
            }
            if hits(o, e) {
                return false;
            }
        }
        true
    }
}

fn hits(o: &Obstacle, e: &Edge) -> bool {
    let tau = e.duration;
    match o {
        Obstacle::Circle { center, radius } => {
            let dx = combine(1.0, &e.a, -1.0, &[center[0]]);
            let dy = combine(1.0, &e.b, -1.0, &[center[1]]);
            let d = combine(1.0, &mul(&dx, &dx), 1.0, &mul(&dy, &dy));
            !positive_on(&combine(1.0, &d, -1.0, &[radius * radius]), tau)
        }
        Obstacle::Polygon { points } => {
            let n = points.len();
            (0..n).any(|i| {
                let (p, q) = (points[i], points[(i + 1) % n]);
                let (sx, sy) = (q[0] - p[0], q[1] - p[1]);
                // n·(z − p) with n = (−s_y, s_x), and the position along the side.
                let line = combine(
                    -sy,
                    &combine(1.0, &e.a, -1.0, &[p[0]]),
                    sx,
                    &combine(1.0, &e.b, -1.0, &[p[1]]),
                );
                let along = |t: f64| {
                    let x = super::poly::eval(&e.a, t) - p[0];
                    let y = super::poly::eval(&e.b, t) - p[1];
                    (sx * x + sy * y) / (sx * sx + sy * sy)
                };
                let eps = 1e-9;
                match roots_on(&line, tau) {
                    // The path runs along the side's line: treated as touching.
                    None => true,
                    Some(r) => r.iter().any(|&t| (-eps..=1.0 + eps).contains(&along(t))),
                }
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::edge::{Vehicle, Weights};
    use super::*;

    fn edge(from: [f64; 4], to: [f64; 4], tau: f64) -> Edge {
        let w = Weights {
            r_turn: 1.0,
            r_a: 1.0,
        };
        Edge::new(Vehicle::Unicycle, w, &from, &to, tau)
    }

    #[test]
    fn a_path_between_samples_is_caught() {
        // A straight run along y = 0 from x = 0 to 10 passes a circle of radius 0.1 at x = 5.05,
        // between samples at every 0.1 m.
        let e = edge([0.0, 0.0, 0.0, 1.0], [10.0, 0.0, 0.0, 1.0], 10.0);
        let hit = World::new(
            [-1.0, 11.0, -1.0, 1.0],
            vec![Obstacle::Circle {
                center: [5.05, 0.05],
                radius: 0.1,
            }],
        );
        assert!(!hit.edge_free(&e));
        let miss = World::new(
            [-1.0, 11.0, -1.0, 1.0],
            vec![Obstacle::Circle {
                center: [5.05, 0.15],
                radius: 0.1,
            }],
        );
        assert!(miss.edge_free(&e));
        // A thin wall across the path, and one beside it.
        let wall = |x0: f64, y0: f64, y1: f64| Obstacle::Polygon {
            points: vec![[x0, y0], [x0 + 0.01, y0], [x0 + 0.01, y1], [x0, y1]],
        };
        assert!(!World::new([-1.0, 11.0, -1.0, 1.0], vec![wall(3.0, -0.5, 0.5)]).edge_free(&e));
        assert!(World::new([-1.0, 11.0, -1.0, 1.0], vec![wall(3.0, 0.1, 0.5)]).edge_free(&e));
        // The bounds: a curve bulging out between its ends.
        let e = edge([0.0, 0.0, 1.2, 1.0], [4.0, 0.0, -1.2, 1.0], 5.0);
        let top = (0..=100)
            .map(|k| e.at(Vehicle::Unicycle, 0.05 * k as f64).y)
            .fold(0.0f64, f64::max);
        assert!(World::new([-1.0, 5.0, -1.0, 1.01 * top], vec![]).edge_free(&e));
        assert!(!World::new([-1.0, 5.0, -1.0, 0.99 * top], vec![]).edge_free(&e));
    }

    #[test]
    fn points_in_polygons() {
        let l = Obstacle::Polygon {
            points: vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [1.0, 2.0],
                [0.0, 2.0],
            ],
        };
        assert!(l.contains(0.5, 1.5) && l.contains(1.5, 0.5) && l.contains(2.0, 0.5));
        assert!(!l.contains(1.5, 1.5) && !l.contains(-0.1, 0.5));
    }
}
