//! `denavit eval`: the model at one state (q, q̇, q̈) as numbers, in one JSON object.

use super::{parameterisation, Parameters};
use crate::dynamics::base::LinearModel;
use crate::dynamics::{state_values, Dynamics, Options};
use crate::expr::{free_symbols, parse, Evaluator, Symbol};
use crate::output::{json_numeric, NumericLinear};

/// Parses `0.1,-0.2,pi/2` into n numbers.
pub fn vector(flag: &str, text: Option<&str>, n: usize) -> Result<Vec<f64>, String> {
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != n {
        return Err(format!(
            "--{flag} has {} values but the robot has {n} joints",
            items.len()
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, s)| number(s).map_err(|e| format!("--{flag}, value {}: {e}", i + 1)))
        .collect()
}

/// A number or a constant expression (`pi/2`).
fn number(s: &str) -> Result<f64, String> {
    let e = parse(s.trim()).map_err(|e| format!("`{}`: {e}", s.trim()))?;
    Evaluator::new([])
        .eval(e)
        .map_err(|u| format!("`{}` is not a number (symbol `{}`)", s.trim(), u.0))
}

pub fn run(
    path: &super::RobotInput,
    q: &str,
    qd: Option<&str>,
    qdd: Option<&str>,
    set: &[String],
    no_coriolis: bool,
    p: Parameters,
) -> Result<String, String> {
    let robot = super::load_robot(path)?;
    let n = robot.dof();
    let (q, qd, qdd) = (
        vector("q", Some(q), n)?,
        vector("qd", qd, n)?,
        vector("qdd", qdd, n)?,
    );
    let known = free_symbols(robot.constants());
    let mut values: Vec<(Symbol, f64)> = Vec::new();
    for item in set {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| format!("--set `{item}`: expected SYMBOL=VALUE"))?;
        let sym = Symbol::new(name.trim());
        if !known.contains(&sym) {
            let list: Vec<String> = known.iter().map(|s| s.name().to_string()).collect();
            return Err(format!(
                "--set `{}`: not a symbol of the robot (its symbols: {})",
                name.trim(),
                list.join(", ")
            ));
        }
        values.push((
            sym,
            number(value).map_err(|e| format!("--set {}: {e}", name.trim()))?,
        ));
    }
    let missing: Vec<String> = known
        .iter()
        .filter(|s| !values.iter().any(|(v, _)| v == *s))
        .map(|s| s.name().to_string())
        .collect();
    if !missing.is_empty() {
        let hint: Vec<String> = missing.iter().map(|m| format!("--set {m}=VALUE")).collect();
        return Err(format!(
            "symbols without a value: {} (give them with {})",
            missing.join(", "),
            hint.join(" ")
        ));
    }
    values.extend(state_values(&robot, &q, &qd, &qdd));
    let options = Options {
        coriolis: !no_coriolis,
    };
    let d = Dynamics::derive(&robot, options);
    let m = d.eval(&values).map_err(|u| u.to_string())?;
    let linear = LinearModel::derive(&robot, options, parameterisation(p))?;
    let mut ev = Evaluator::new(values.iter().copied());
    let regressor = linear
        .regressor
        .iter()
        .map(|r| {
            r.iter()
                .map(|e| ev.eval(*e))
                .collect::<Result<Vec<f64>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|u| u.to_string())?;
    let parameters = linear
        .parameter_values(&values)
        .map_err(|u| u.to_string())?;
    json_numeric(
        &robot,
        &m,
        &NumericLinear {
            regressor,
            parameters,
            names: linear.names.clone(),
            grouping: linear.grouping,
        },
    )
    .map(|s| s + "\n")
}
