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
    /// Also fit a physically consistent set of standard parameters per body (`"standard"`):
    /// m > 0, inertia about the centre of mass positive definite within the triangle
    /// inequalities, friction ≥ 0.
    #[arg(long)]
    consistent: bool,
    /// Write the robot file back with the consistent parameters (implies --consistent; TOML
    /// robot files).
    #[arg(short = 'o', long = "output", value_name = "FILE.toml")]
    output: Option<PathBuf>,
}

pub fn run(args: &IdentifyArgs) -> Result<String, String> {
    let file = args.robot.robot.display().to_string();
    if args.output.is_some() && crate::model::urdf::is_urdf_path(&file) {
        return Err(format!("{file}: -o writes TOML robot files; this robot is a URDF (use --consistent and the \"standard\" values)"));
    }
    let robot = super::load_robot(&args.robot)?;
    robot
        .require_fixed_base("identification")
        .map_err(|e| e.to_string())?;
    let name = args.data.display().to_string();
    let src = std::fs::read_to_string(&args.data).map_err(|e| format!("{name}: {e}"))?;
    let samples = read_samples(&robot, &src, &name).map_err(|e| e.to_string())?;
    // The geometry's symbols need values; the inertial ones are what is identified.
    let required = crate::dynamics::base::kinematic_symbols(&robot);
    let values = super::eval::symbol_values_requiring(&robot, &args.set, &required)?;
    let options = Options::default();
    let linear = LinearModel::derive(&robot, options, parameterisation(args.parameters))
        .map_err(|e| e.to_string())?;
    let y = stacked_regressor(&robot, &linear, &values, options, &samples)
        .map_err(super::identify_error)?;
    let estimate =
        least_squares(&y, &samples.tau, args.weighted).map_err(|e| format!("{name}: {e}"))?;
    let mut obj = estimate_json(&robot, &samples, &linear, &estimate, args.weighted);
    let mut written = None;
    if args.consistent || args.output.is_some() {
        let fit = crate::identify::consistent_fit(
            &robot,
            &values,
            options,
            &samples,
            estimate.weights.as_deref(),
        )
        .map_err(|e| format!("{name}: {}", super::identify_error(e)))?;
        obj.insert(
            "standard".into(),
            Value::Array(fit.bodies.iter().map(body_json).collect()),
        );
        obj.insert("consistent_residual_rms".into(), json!(fit.residual_rms));
        // Π of the consistent set, where Π is in the standard parameters (numeric files).
        if linear.parameterisation == crate::dynamics::base::Parameterisation::Standard {
            obj.insert("Pi_consistent".into(), json!(fit.pi));
        }
        if let Some(out) = &args.output {
            written = Some((
                out,
                robot_file_with(&args.robot.robot, &robot, &values, &fit.bodies)?,
            ));
        }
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
    let text = serde_json::to_string(&Value::Object(obj)).expect("finite numbers serialise") + "\n";
    // The robot file last, once everything else has succeeded.
    if let Some((out, robot_text)) = written {
        denavit_codegen::write_if_changed(out, &robot_text)
            .map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    }
    Ok(text)
}

/// The least-squares estimate as JSON: the robot's size, the samples, the method, Π with its
/// names and standard deviations, the residual and the condition number.
fn estimate_json(
    robot: &crate::model::Robot,
    samples: &crate::identify::data::Samples,
    linear: &LinearModel,
    estimate: &crate::identify::Estimate,
    weighted: bool,
) -> Map<String, Value> {
    let mut obj = Map::new();
    obj.insert("dof".into(), json!(robot.dof()));
    obj.insert("joints".into(), json!(robot.joint_names()));
    obj.insert("samples".into(), json!(samples.t.len()));
    obj.insert(
        "method".into(),
        json!(if weighted {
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
    obj
}

/// The robot file `path` with the bodies' values written in (TOML only).
fn robot_file_with(
    path: &std::path::Path,
    robot: &crate::model::Robot,
    values: &[(crate::expr::Symbol, f64)],
    bodies: &[crate::identify::consistent::Body],
) -> Result<String, String> {
    let file = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let mut ev = crate::expr::Evaluator::new(values.iter().copied());
    let gears = robot
        .joints
        .iter()
        .map(|j| j.rotor.as_ref().map_or(Ok(1.0), |r| ev.eval(r.gear)))
        .collect::<Result<Vec<f64>, _>>()
        .map_err(super::unbound)?;
    crate::identify::write::with_bodies(&src, &file, bodies, &gears).map_err(|e| e.to_string())
}

/// One body as DESIGN.md's `"standard"` entry: mass, com, inertia about the centre of mass,
/// friction and rotor where the joint has them.
fn body_json(b: &crate::identify::consistent::Body) -> Value {
    let mut o = Map::new();
    o.insert("mass".into(), json!(b.mass));
    o.insert("com".into(), json!(b.com));
    o.insert("inertia".into(), json!(b.inertia));
    if let Some((viscous, coulomb, offset)) = b.friction {
        let coulomb = match offset {
            None => json!(coulomb),
            // Fc± = Fo ± Fc.
            Some(o) => json!([o + coulomb, o - coulomb]),
        };
        o.insert(
            "friction".into(),
            json!({"viscous": viscous, "coulomb": coulomb}),
        );
    }
    if let Some(ia) = b.rotor {
        o.insert("rotor".into(), json!({"inertia": ia}));
    }
    Value::Object(o)
}
