//! `denavit excite`: an excitation trajectory for identification, written as CSV (with the
//! model's torques), its condition number in one JSON object on stdout.

use super::{parameterisation, Parameters};
use crate::dynamics::base::LinearModel;
use crate::dynamics::{inverse_dynamics, Options, Terms};
use crate::identify::data::Samples;
use crate::identify::excite::{excite, Limits};
use crate::model::instance::Instance;
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct ExciteArgs {
    #[command(flatten)]
    robot: super::RobotInput,
    /// The period T in seconds.
    #[arg(long)]
    period: f64,
    /// The number of harmonics per joint.
    #[arg(long)]
    harmonics: usize,
    /// Joint limits: a TOML file with `q_min`, `q_max`, `qd_max` and `qdd_max`, each n numbers
    /// (default |q| ≤ 1.5, |qd| ≤ 1.5, |qdd| ≤ 3).
    #[arg(long, value_name = "FILE.toml")]
    limits: Option<PathBuf>,
    /// The seed of the search (the same seed gives the same trajectory).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// How many candidate trajectories to score.
    #[arg(long, default_value_t = 2000)]
    budget: usize,
    /// Samples per second in the CSV.
    #[arg(long, default_value_t = 200.0)]
    rate: f64,
    /// A value for a symbol of the robot file: SYMBOL=VALUE (repeatable).
    #[arg(long = "set", value_name = "SYMBOL=VALUE")]
    set: Vec<String>,
    #[arg(long, value_enum, default_value = "file")]
    parameters: Parameters,
    /// The CSV to write: t, q, qd, qdd and the model's tau (when every symbol has a value) over
    /// one period.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
}

/// The limits file: four arrays of n numbers.
fn read_limits(path: &std::path::Path, n: usize) -> Result<Limits, String> {
    let file = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let doc: toml_edit::DocumentMut = src.parse().map_err(|e| format!("{file}: {e}"))?;
    let mut limits = Limits::default_for(n);
    for (key, _) in doc.iter() {
        if !["q_min", "q_max", "qd_max", "qdd_max"].contains(&key) {
            return Err(format!(
                "{file}: unknown key `{key}` (expected q_min, q_max, qd_max, qdd_max)"
            ));
        }
    }
    for (key, slot) in [
        ("q_min", &mut limits.q_min),
        ("q_max", &mut limits.q_max),
        ("qd_max", &mut limits.qd_max),
        ("qdd_max", &mut limits.qdd_max),
    ] {
        let Some(item) = doc.get(key) else { continue };
        let values: Option<Vec<f64>> = item.as_array().map(|a| {
            a.iter()
                .filter_map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                .collect()
        });
        match values {
            Some(v)
                if v.len() == n
                    && item.as_array().is_some_and(|a| a.len() == n)
                    && v.iter().all(|x| x.is_finite()) =>
            {
                *slot = v
            }
            _ => {
                return Err(format!(
                    "{file}: `{key}`: expected an array of {n} numbers, one per joint"
                ))
            }
        }
    }
    for j in 0..n {
        if !(limits.q_min[j] < limits.q_max[j] && limits.qd_max[j] > 0.0 && limits.qdd_max[j] > 0.0)
        {
            return Err(format!(
                "{file}: joint {}: expected q_min < q_max and positive qd_max, qdd_max",
                j + 1
            ));
        }
    }
    Ok(limits)
}

/// The samples as CSV: `t`, then q, q̇, q̈ of each joint and, with a numeric `chain`, τ.
fn samples_csv(samples: &Samples, chain: Option<&Instance<f64>>, n: usize, m: usize) -> String {
    let mut csv = String::from("t");
    let prefixes: &[&str] = if chain.is_some() {
        &["q", "qd", "qdd", "tau"]
    } else {
        &["q", "qd", "qdd"]
    };
    for prefix in prefixes {
        for j in 1..=n {
            let _ = write!(csv, ",{prefix}{j}");
        }
    }
    csv.push('\n');
    for i in 0..m {
        let tau = chain.map(|c| {
            inverse_dynamics(
                c,
                &samples.q[i],
                &samples.qd[i],
                &samples.qdd[i],
                Terms::ALL,
            )
        });
        let _ = write!(csv, "{}", samples.t[i]);
        let rows = [&samples.q[i], &samples.qd[i], &samples.qdd[i]];
        for row in rows.into_iter().chain(tau.as_ref()) {
            for x in row.iter() {
                let _ = write!(csv, ",{x:.12e}");
            }
        }
        csv.push('\n');
    }
    csv
}

pub fn run(args: &ExciteArgs) -> Result<String, String> {
    let robot = super::load_robot(&args.robot)?;
    robot
        .require_fixed_base("an excitation trajectory")
        .map_err(|e| e.to_string())?;
    let n = robot.dof();
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !positive(args.period) || args.harmonics == 0 || !positive(args.rate) {
        return Err("--period and --rate must be positive and --harmonics at least 1".into());
    }
    let limits = match &args.limits {
        Some(p) => read_limits(p, n)?,
        None => Limits::default_for(n),
    };
    // The geometry's symbols need values; the inertial ones are what is identified.
    let required = crate::dynamics::base::kinematic_symbols(&robot);
    let values = super::eval::symbol_values_requiring(&robot, &args.set, &required)?;
    let options = Options::default();
    let linear = LinearModel::derive(&robot, options, parameterisation(args.parameters))
        .map_err(|e| e.to_string())?;
    let found = excite(
        &robot,
        &linear,
        &values,
        args.period,
        args.harmonics,
        &limits,
        args.seed,
        args.budget,
    )
    .map_err(super::identify_error)?;
    let m = (args.period * args.rate).round().max(1.0) as usize;
    // Checked again at the CSV's own times (it only shrinks if a peak fell between the
    // search's samples), so that every written sample is within the limits.
    let f = &found.trajectory.feasible(&limits, m);
    // The CSV: one period at the given rate, with the model's torques (friction included).
    // Without values for the inertial symbols there are no torques to write.
    let chain = robot.instance_f64(&values).ok();
    let csv = samples_csv(&f.samples(m), chain.as_ref(), n, m);
    let out = json!({
        "condition_number": found.condition_number,
        "random_condition_number": found.random_condition_number,
        "best_random_condition_number": found.best_random_condition_number,
        "evaluations": found.evaluations,
        "period": f.period,
        "harmonics": args.harmonics,
        "q0": f.q0,
        "a": f.a,
        "b": f.b,
        "samples": m,
        "torques": chain.is_some(),
    });
    denavit_codegen::write_if_changed(&args.output, &csv)
        .map_err(|e| format!("{}: cannot write: {e}", args.output.display()))?;
    Ok(out.to_string() + "\n")
}
