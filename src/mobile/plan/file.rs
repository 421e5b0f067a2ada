//! Reading the planner's obstacles file:
//!
//! ```toml
//! bounds = [-1, 11, -3, 3]               # xmin, xmax, ymin, ymax (optional)
//! [[obstacle]]
//! center = [4, 0]
//! radius = 1
//! [[obstacle]]
//! points = [[7, -3], [7.5, -3], [7.5, 1], [7, 1]]
//! [limits]                               # optional
//! v_max = 2
//! phi_max = "pi/4"                       # omega_max for the unicycle
//! [cost]                                 # optional: R = diag(r_phi, r_a)
//! r_phi = 1                              # r_omega for the unicycle
//! r_a = 1
//! ```
//!
//! Numbers may be written as expressions of constants (`"pi/4"`). Errors name the file, line,
//! column and key, like the robot file's.
#![allow(clippy::result_large_err)]

use super::world::{Bounds, Obstacle};
use crate::expr::{parse, Evaluator};
use crate::model::file::{error_at, first_unknown_key, parse_toml, read_source, unknown_key};
use crate::model::{ModelError, ModelErrorKind};
use std::path::Path;
use toml_edit::{Item, TableLike, Value};

const TOP_KEYS: &[&str] = &["bounds", "obstacle", "limits", "cost"];
const OBSTACLE_KEYS: &[&str] = &["center", "radius", "points", "name"];

type Result<T> = std::result::Result<T, ModelError>;

/// What the file gives; the command line fills in the rest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObstacleFile {
    pub bounds: Option<Bounds>,
    pub obstacles: Vec<Obstacle>,
    pub v_max: Option<f64>,
    pub v_min: Option<f64>,
    /// phi_max (bicycle) or omega_max (unicycle).
    pub turn_max: Option<f64>,
    /// r_phi (bicycle) or r_omega (unicycle).
    pub r_turn: Option<f64>,
    pub r_a: Option<f64>,
}

struct Reader<'a> {
    source: &'a str,
    file: &'a str,
    /// The turning input's name for this model: `phi` or `omega`.
    turn: &'a str,
}

fn at(item: &Item) -> usize {
    item.span().map_or(0, |s| s.start)
}

impl Reader<'_> {
    fn error(&self, at: usize, key: &str, kind: impl Into<ModelErrorKind>) -> ModelError {
        error_at(self.source, self.file, at, key, kind.into())
    }

    fn check_keys(&self, t: &dyn TableLike, known: &[&str], path: &str) -> Result<()> {
        let Some((k, at, full)) = first_unknown_key(t, known, path) else {
            return Ok(());
        };
        let other = if self.turn == "phi" { "omega" } else { "phi" };
        if k.contains(other) {
            let theirs = if other == "phi" {
                "bicycle"
            } else {
                "unicycle"
            };
            let own = k.replace(other, self.turn);
            return Err(self.error(
                at,
                &full,
                format!("`{k}` is the {theirs}'s; this model's key is `{own}`"),
            ));
        }
        Err(self.error(at, &full, unknown_key(k, known)))
    }

    fn number_value(&self, v: &Value, key: &str) -> Result<f64> {
        let start = v.span().map_or(0, |s| s.start);
        let x = match v {
            Value::Integer(i) => *i.value() as f64,
            Value::Float(f) => *f.value(),
            Value::String(s) => {
                let e =
                    parse(s.value()).map_err(|e| self.error(start, key, e.describe(s.value())))?;
                Evaluator::new([])
                    .eval(e)
                    .map_err(|u| self.error(start, key, format!("`{}` has no value here", u.0)))?
            }
            _ => {
                return Err(self.error(
                    start,
                    key,
                    "wrong type: expected a number or an expression string",
                ))
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(start, key, "not a finite number"))
        }
    }

    fn number(&self, item: &Item, key: &str) -> Result<f64> {
        match item.as_value() {
            Some(v) => self.number_value(v, key),
            None => Err(self.error(at(item), key, "wrong type: expected a number")),
        }
    }

    fn numbers(&self, v: &Value, key: &str, len: Option<usize>) -> Result<Vec<f64>> {
        let start = v.span().map_or(0, |s| s.start);
        let Some(a) = v.as_array() else {
            return Err(self.error(start, key, "wrong type: expected an array of numbers"));
        };
        if let Some(n) = len {
            if a.len() != n {
                return Err(self.error(start, key, format!("{} entries, expected {n}", a.len())));
            }
        }
        a.iter().map(|x| self.number_value(x, key)).collect()
    }

    fn positive(&self, item: &Item, key: &str) -> Result<f64> {
        let x = self.number(item, key)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.error(at(item), key, format!("must be positive, not {x}")))
        }
    }

    fn obstacle(&self, t: &dyn TableLike, path: &str, start: usize) -> Result<Obstacle> {
        self.check_keys(t, OBSTACLE_KEYS, path)?;
        let key = |k: &str| format!("{path}.{k}");
        match (t.get("center"), t.get("radius"), t.get("points")) {
            (Some(c), Some(r), None) => {
                let center = match c.as_value() {
                    Some(v) => self.numbers(v, &key("center"), Some(2))?,
                    None => return Err(self.error(at(c), &key("center"), "expected [x, y]")),
                };
                Ok(Obstacle::Circle {
                    center: [center[0], center[1]],
                    radius: self.positive(r, &key("radius"))?,
                })
            }
            (None, None, Some(p)) => {
                let k = key("points");
                let Some(rows) = p.as_array() else {
                    return Err(self.error(at(p), &k, "wrong type: expected [[x, y], ...]"));
                };
                let points: Vec<[f64; 2]> = rows
                    .iter()
                    .map(|r| self.numbers(r, &k, Some(2)).map(|v| [v[0], v[1]]))
                    .collect::<Result<_>>()?;
                if points.len() < 3 {
                    return Err(self.error(
                        at(p),
                        &k,
                        format!("a polygon needs at least 3 points, found {}", points.len()),
                    ));
                }
                let n = points.len();
                let area: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = (points[i], points[(i + 1) % n]);
                        a[0] * b[1] - a[1] * b[0]
                    })
                    .sum();
                if area == 0.0 {
                    return Err(self.error(at(p), &k, "the polygon has zero area"));
                }
                Ok(Obstacle::Polygon { points })
            }
            _ => Err(self.error(
                start,
                path,
                "an obstacle is a circle (`center` and `radius`) or a polygon (`points`), not both or neither",
            )),
        }
    }

    fn read(&self) -> Result<ObstacleFile> {
        let doc = parse_toml(self.source, self.file)?;
        let top = doc.as_table();
        self.check_keys(top, TOP_KEYS, "")?;
        let mut out = ObstacleFile::default();
        if let Some(b) = top.get("bounds") {
            let v = match b.as_value() {
                Some(v) => self.numbers(v, "bounds", Some(4))?,
                None => {
                    return Err(self.error(at(b), "bounds", "expected [xmin, xmax, ymin, ymax]"))
                }
            };
            if !(v[0] < v[1] && v[2] < v[3]) {
                return Err(self.error(
                    at(b),
                    "bounds",
                    "expected [xmin, xmax, ymin, ymax] with xmin < xmax and ymin < ymax",
                ));
            }
            out.bounds = Some([v[0], v[1], v[2], v[3]]);
        }
        if let Some(item) = top.get("obstacle") {
            let Some(list) = item.as_array_of_tables() else {
                return Err(self.error(at(item), "obstacle", "expected [[obstacle]] tables"));
            };
            for (i, t) in list.iter().enumerate() {
                let start = t.span().map_or(0, |s| s.start);
                out.obstacles
                    .push(self.obstacle(t, &format!("obstacle[{}]", i + 1), start)?);
            }
        }
        let table = |name: &str| -> Result<Option<&dyn TableLike>> {
            match top.get(name) {
                None => Ok(None),
                Some(item) => item.as_table_like().map(Some).ok_or_else(|| {
                    self.error(at(item), name, format!("expected a [{name}] table"))
                }),
            }
        };
        let turn_max = format!("{}_max", self.turn);
        let r_turn = format!("r_{}", self.turn);
        if let Some(t) = table("limits")? {
            self.check_keys(t, &["v_max", "v_min", &turn_max], "limits")?;
            if let Some(v) = t.get("v_max") {
                out.v_max = Some(self.positive(v, "limits.v_max")?);
            }
            if let Some(v) = t.get("v_min") {
                let x = self.number(v, "limits.v_min")?;
                if x < 0.0 {
                    return Err(self.error(at(v), "limits.v_min", "must not be negative"));
                }
                out.v_min = Some(x);
            }
            if let Some(v) = t.get(&turn_max) {
                out.turn_max = Some(self.positive(v, &format!("limits.{turn_max}"))?);
            }
        }
        if let Some(t) = table("cost")? {
            self.check_keys(t, &[&r_turn, "r_a"], "cost")?;
            for (k, slot) in [(r_turn.as_str(), &mut out.r_turn), ("r_a", &mut out.r_a)] {
                if let Some(v) = t.get(k) {
                    let x = self.number(v, &format!("cost.{k}"))?;
                    if x < 0.0 {
                        return Err(self.error(
                            at(v),
                            &format!("cost.{k}"),
                            "must not be negative",
                        ));
                    }
                    *slot = Some(x);
                }
            }
        }
        Ok(out)
    }
}

/// Reads the obstacles file's text for `model` (`bicycle` or `unicycle`).
pub fn parse_obstacles(source: &str, file: &str, model: &str) -> Result<ObstacleFile> {
    let turn = if model == "unicycle" { "omega" } else { "phi" };
    Reader { source, file, turn }.read()
}

pub fn load_obstacles(path: &Path, model: &str) -> Result<ObstacleFile> {
    let (source, file) = read_source(path)?;
    parse_obstacles(&source, &file, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_read() {
        let f = parse_obstacles(
            "bounds = [-1, 11, -3, 3]\n[[obstacle]]\ncenter = [4, 0]\nradius = 1\n[[obstacle]]\npoints = [[7, -3], [7.5, -3], [7.5, 1]]\n[limits]\nv_max = 2\nphi_max = \"pi/4\"\n[cost]\nr_phi = 0.5\n",
            "o.toml",
            "bicycle",
        )
        .unwrap();
        assert_eq!(f.bounds, Some([-1.0, 11.0, -3.0, 3.0]));
        assert_eq!(f.obstacles.len(), 2);
        assert_eq!(f.turn_max, Some(std::f64::consts::FRAC_PI_4));
        assert_eq!((f.r_turn, f.r_a, f.v_max), (Some(0.5), None, Some(2.0)));
    }

    #[test]
    fn errors_name_the_line_and_key() {
        let e = |src: &str, model: &str| {
            parse_obstacles(src, "o.toml", model)
                .unwrap_err()
                .to_string()
        };
        let s = e("[[obstacle]]\ncenter = [1, 2]\nradius = -1\n", "bicycle");
        assert!(
            s.starts_with("o.toml:3:10: `obstacle[1].radius`: must be positive"),
            "{s}"
        );
        let s = e("[[obstacle]]\ncentre = [1, 2]\nradius = 1\n", "bicycle");
        assert!(
            s.contains("`obstacle[1].centre`") && s.contains("did you mean `center`?"),
            "{s}"
        );
        let s = e("[limits]\nomega_max = 1\n", "bicycle");
        assert!(
            s.contains("o.toml:2:1") && s.contains("this model's key is `phi_max`"),
            "{s}"
        );
        let s = e("[[obstacle]]\npoints = [[0, 0], [1, 1]]\n", "unicycle");
        assert!(s.contains("at least 3 points"), "{s}");
        let s = e("bounds = [1, 0, 0, 1]\n", "unicycle");
        assert!(s.starts_with("o.toml:1:10: `bounds`"), "{s}");
        let s = e(
            "[[obstacle]]\ncenter = [1, \"x\"]\nradius = 1\n",
            "unicycle",
        );
        assert!(s.contains("`x` has no value"), "{s}");
    }
}
