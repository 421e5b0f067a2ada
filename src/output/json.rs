//! JSON output with DESIGN.md's keys: `dof`, `nq`, `nv`, `joints` (names in the order of q), `B`, `C`, `g`, `tau`, `Y`, `Pi`, `Pi_names` (row-major
//! nested arrays), as
//! expression strings (`derive`) or numbers (`eval`).

use super::Quantity;
use crate::dynamics::base::{Grouping, LinearModel};
use crate::dynamics::{Dynamics, NumericModel};
use crate::expr::to_text;
use crate::model::Robot;
use serde_json::{json, Map, Value};

fn matrix<T>(m: &[Vec<T>], f: impl Fn(&T) -> Value) -> Value {
    Value::Array(
        m.iter()
            .map(|r| Value::Array(r.iter().map(&f).collect()))
            .collect(),
    )
}

/// `dof`, `nq`, `nv` and the joints' names in the order of q.
fn header(obj: &mut Map<String, Value>, robot: &Robot) {
    let n = robot.dof();
    obj.insert("dof".into(), json!(n));
    obj.insert("nq".into(), json!(robot.nq()));
    obj.insert("nv".into(), json!(n));
    obj.insert("joints".into(), json!(robot.joint_names()));
}

fn vector<T>(v: &[T], f: impl Fn(&T) -> Value) -> Value {
    Value::Array(v.iter().map(f).collect())
}

/// Each entry as an expression string in the text grammar.
pub fn json_symbolic(
    robot: &Robot,
    d: &Dynamics,
    linear: Option<&LinearModel>,
    only: &[Quantity],
    extras: &[super::extra::Extra],
) -> String {
    let s = |e: &crate::expr::Expr| Value::String(to_text(*e));
    let mut obj = Map::new();
    header(&mut obj, robot);
    for q in only.iter().filter(|q| q.is_seed()) {
        let v = match q {
            Quantity::B => matrix(&d.mass_matrix, s),
            Quantity::C => matrix(&d.coriolis_matrix, s),
            Quantity::G => vector(&d.gravity, s),
            Quantity::Tau => vector(&d.tau, s),
            Quantity::Y => {
                let Some(m) = linear else { continue };
                obj.insert("Y".into(), matrix(&m.regressor, s));
                obj.insert("Pi".into(), vector(&m.parameters, s));
                obj.insert(
                    "Pi_names".into(),
                    vector(&m.names, |n| Value::String(n.clone())),
                );
                obj.insert("Pi_grouping".into(), json!(m.grouping.name()));
                continue;
            }
            _ => continue,
        };
        obj.insert(q.key().into(), v);
    }
    super::extra::extras_json(&mut obj, extras);
    serde_json::to_string_pretty(&Value::Object(obj)).expect("a JSON value always serialises")
}

/// The regressor and base parameters at one state.
pub struct NumericLinear {
    pub regressor: Vec<Vec<f64>>,
    pub parameters: Vec<f64>,
    pub names: Vec<String>,
    pub grouping: Grouping,
}

/// A value of the numeric model that is not finite (a division by a zero length, say).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{key}` has a non-finite value ({value})")]
pub struct NonFinite {
    /// The JSON key of the quantity: `B`, `tau`, `Pi`, …
    pub key: String,
    pub value: f64,
}

/// One JSON object with numbers; a non-finite value is an error naming its key.
pub fn json_numeric(
    robot: &Robot,
    n: &NumericModel,
    linear: &NumericLinear,
    extras: &[(&str, Vec<Vec<f64>>)],
    poses: &[(String, Vec<Vec<f64>>)],
) -> Result<String, NonFinite> {
    let num = |x: &f64| json!(x);
    let all = n
        .mass_matrix
        .iter()
        .flatten()
        .map(|x| ("B", x))
        .chain(n.coriolis_matrix.iter().flatten().map(|x| ("C", x)))
        .chain(n.gravity.iter().map(|x| ("g", x)))
        .chain(n.tau.iter().map(|x| ("tau", x)))
        .chain(linear.regressor.iter().flatten().map(|x| ("Y", x)))
        .chain(linear.parameters.iter().map(|x| ("Pi", x)))
        .chain(
            extras
                .iter()
                .flat_map(|(k, m)| m.iter().flatten().map(move |x| (*k, x))),
        );
    for (k, x) in all {
        if !x.is_finite() {
            return Err(NonFinite {
                key: k.to_string(),
                value: *x,
            });
        }
    }
    let mut obj = Map::new();
    header(&mut obj, robot);
    obj.insert("B".into(), matrix(&n.mass_matrix, num));
    obj.insert("C".into(), matrix(&n.coriolis_matrix, num));
    obj.insert("g".into(), vector(&n.gravity, num));
    obj.insert("tau".into(), vector(&n.tau, num));
    obj.insert("Y".into(), matrix(&linear.regressor, num));
    obj.insert("Pi".into(), vector(&linear.parameters, num));
    obj.insert(
        "Pi_names".into(),
        vector(&linear.names, |s| Value::String(s.clone())),
    );
    obj.insert("Pi_grouping".into(), json!(linear.grouping.name()));
    let mut frames = Map::new();
    for (name, m) in poses {
        frames.insert(name.clone(), matrix(m, num));
    }
    obj.insert("poses".into(), Value::Object(frames));
    // Matrices as rows; a one-row entry is a vector.
    for (k, m) in extras {
        let v = match m.as_slice() {
            [row] => vector(row, num),
            _ => matrix(m, num),
        };
        obj.insert((*k).into(), v);
    }
    Ok(serde_json::to_string(&Value::Object(obj)).expect("finite numbers always serialise"))
}
