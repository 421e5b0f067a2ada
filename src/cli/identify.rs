//! `denavit identify`: the base parameters from measured data, in one JSON object.

use super::{parameterisation, Parameters};
use crate::dynamics::base::LinearModel;
use crate::dynamics::Options;
use crate::identify::data::read_samples;
use crate::identify::{least_squares, stacked_regressor};
use serde_json::{json, Map, Value};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct IdentifyArgs {
    #[command(flatten)]
    robot: super::RobotInput,
    /// The measurements: a CSV file with a header row `t, q1..qn, qd1..qdn, qdd1..qddn,
    /// tau1..taun` (joint variable names may replace the numbered ones; without qd/qdd columns
    /// the rates are estimated from q).
    data: PathBuf,
    /// A value for a symbol of the robot file (its lengths): SYMBOL=VALUE (repeatable).
    #[arg(long = "set", value_name = "SYMBOL=VALUE")]
    set: Vec<String>,
    #[arg(long, value_enum, default_value = "file")]
    parameters: Parameters,
    /// Weighted least squares: each joint's equations scaled by the inverse of its residual's
    /// standard deviation from the ordinary solution.
    #[arg(long)]
    weighted: bool,
}

pub fn run(args: &IdentifyArgs) -> Result<String, String> {
    let robot = super::load_robot(&args.robot)?;
    let name = args.data.display().to_string();
    let src = std::fs::read_to_string(&args.data).map_err(|e| format!("{name}: {e}"))?;
    let samples = read_samples(&robot, &src, &name)?;
    let values = super::eval::symbol_values(&robot, &args.set)?;
    let options = Options::default();
    let linear = LinearModel::derive(&robot, options, parameterisation(args.parameters))?;
    let y = stacked_regressor(&robot, &linear, &values, options, &samples)?;
    let estimate =
        least_squares(&y, &samples.tau, args.weighted).map_err(|e| format!("{name}: {e}"))?;
    let mut obj = Map::new();
    obj.insert("dof".into(), json!(robot.dof()));
    obj.insert("joints".into(), json!(robot.joint_names()));
    obj.insert("samples".into(), json!(samples.t.len()));
    obj.insert(
        "method".into(),
        json!(if args.weighted {
            "weighted least squares"
        } else {
            "ordinary least squares"
        }),
    );
    obj.insert(
        "rates".into(),
        json!(samples.estimated.unwrap_or("read from the file")),
    );
    obj.insert("Pi".into(), json!(estimate.pi));
    obj.insert("Pi_names".into(), json!(linear.names));
    obj.insert("Pi_std".into(), json!(estimate.pi_std));
    obj.insert("residual_rms".into(), json!(estimate.residual_rms));
    obj.insert("condition_number".into(), json!(estimate.condition_number));
    if let Some(w) = &estimate.weights {
        obj.insert("weights".into(), json!(w));
    }
    // The file's own values of Π, where it has numbers for them, to compare with.
    if let Ok(file) = linear.parameter_values(&values) {
        obj.insert("Pi_file".into(), json!(file));
    }
    for (k, x) in estimate.pi.iter().chain(&estimate.pi_std).enumerate() {
        if !x.is_finite() {
            return Err(format!(
                "{name}: the estimate has a non-finite value (entry {k})"
            ));
        }
    }
    Ok(serde_json::to_string(&Value::Object(obj)).expect("finite numbers serialise") + "\n")
}
