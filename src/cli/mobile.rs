//! `denavit mobile constraints`, `denavit mobile flat` and `denavit mobile linearize`.

use super::Format;
use crate::expr::{parse, Evaluator};
use crate::mobile::constraints::analyse;
use crate::mobile::file::load_constraints;
use crate::mobile::flat::FlatPlan;
use crate::mobile::flat_code::flat_source;
use crate::mobile::linearize::linearize;
use crate::mobile::models::model;
use crate::output::mobile as out;
use clap::Subcommand;
use denavit_codegen::write_if_changed;
use std::path::PathBuf;

#[derive(Subcommand, Debug)]
pub enum MobileCommand {
    /// Pfaffian constraints: the kinematic model, Lie brackets, accessibility rank and verdict.
    Constraints {
        /// A constraint file (TOML: coordinates and [[constraint]] rows).
        file: Option<PathBuf>,
        /// A built-in model instead: wheel, unicycle, bicycle or car.
        #[arg(long, conflicts_with = "file")]
        model: Option<String>,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// A flat trajectory joining two states with cubics in x and y.
    Flat {
        /// bicycle or unicycle.
        #[arg(long, default_value = "bicycle")]
        model: String,
        /// The initial state x,y,theta,v (expressions allowed: pi/2).
        #[arg(long, allow_hyphen_values = true)]
        qi: String,
        /// The final state x,y,theta,v.
        #[arg(long, allow_hyphen_values = true)]
        qf: String,
        /// The final time.
        #[arg(long)]
        tf: String,
        /// The bicycle's wheelbase.
        #[arg(long, default_value = "1")]
        l: String,
        /// Print N + 1 samples from 0 to t_f as CSV (t,x,y,theta,v,phi) instead.
        #[arg(long)]
        samples: Option<usize>,
        /// Also write the plan as generated Rust code to this file.
        #[arg(long, value_name = "FILE.rs")]
        emit_rust: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Feedback linearisation of a point ahead of the wheel axle.
    Linearize {
        /// unicycle or bicycle.
        #[arg(long)]
        model: String,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
}

fn number(text: &str, what: &str) -> Result<f64, String> {
    let e = parse(text.trim()).map_err(|e| format!("{what}: {}", e.describe(text)))?;
    Evaluator::new([])
        .eval(e)
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{what}: `{text}` is not a number"))
}

fn state(text: &str, what: &str) -> Result<[f64; 4], String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 4 {
        return Err(format!(
            "{what} takes four comma-separated values x,y,theta,v; found {}",
            parts.len()
        ));
    }
    let mut out = [0.0; 4];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = number(p, what)?;
    }
    Ok(out)
}

pub fn run(cmd: MobileCommand) -> Result<String, String> {
    match cmd {
        MobileCommand::Constraints {
            file,
            model: name,
            format,
        } => {
            let system = match (file, name) {
                (Some(f), None) => load_constraints(&f).map_err(|e| e.to_string())?,
                (None, Some(m)) => model(&m)?,
                _ => {
                    return Err(
                        "give a constraint file or --model wheel|unicycle|bicycle|car".into(),
                    )
                }
            };
            let a = analyse(&system);
            Ok(match format {
                Format::Text => out::constraints_text(&a),
                Format::Latex => out::constraints_latex(&a),
                Format::Json => out::constraints_json(&a),
            })
        }
        MobileCommand::Flat {
            model,
            qi,
            qf,
            tf,
            l,
            samples,
            emit_rust,
            format,
        } => {
            let plan = FlatPlan::new(
                &model,
                state(&qi, "--qi")?,
                state(&qf, "--qf")?,
                number(&tf, "--tf")?,
                number(&l, "--l")?,
            )?;
            // Everything is computed before anything is written.
            let text = match samples {
                Some(0) => return Err("--samples takes at least 1".into()),
                Some(n) => {
                    let s: Vec<_> = (0..=n)
                        .map(|k| plan.sample(plan.tf * k as f64 / n as f64))
                        .collect();
                    out::flat_csv(&plan, &s)
                }
                None => match format {
                    Format::Text => out::flat_text(&plan),
                    Format::Latex => out::flat_latex(&plan),
                    Format::Json => out::flat_json(&plan),
                },
            };
            if let Some(path) = emit_rust {
                let source = flat_source(&model)?;
                write_if_changed(&path, &source)
                    .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
            }
            if samples.is_some() || format == Format::Json {
                if let Some(w) = out::flat_warning(&plan) {
                    eprintln!("warning: {w}");
                }
            }
            Ok(text)
        }
        MobileCommand::Linearize { model, format } => {
            let l = linearize(&model)?;
            Ok(match format {
                Format::Text => out::linearize_text(&l),
                Format::Latex => out::linearize_latex(&l),
                Format::Json => out::linearize_json(&l),
            })
        }
    }
}
