//! `denavit mobile constraints`, `denavit mobile flat`, `denavit mobile plan` and
//! `denavit mobile linearize`.

use super::Format;
use crate::expr::{parse, Evaluator};
use crate::mobile::constraints::analyse;
use crate::mobile::file::load_constraints;
use crate::mobile::flat::FlatPlan;
use crate::mobile::flat_code::flat_source;
use crate::mobile::linearize::linearize;
use crate::mobile::models::model;
use crate::mobile::plan::code::plan_source;
use crate::mobile::plan::file::{load_obstacles, ObstacleFile};
use crate::mobile::plan::{plan, Problem, Vehicle};
use crate::output::mobile as out;
use crate::output::plan as plan_out;
use clap::{Args, Subcommand};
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
    Flat(FlatArgs),
    /// Kinodynamic RRT* between two states, steering by the flat cubics.
    Plan(PlanArgs),
    /// Feedback linearisation of a point ahead of the wheel axle.
    Linearize {
        /// unicycle or bicycle.
        #[arg(long)]
        model: String,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
}

/// `denavit mobile flat`'s arguments.
#[derive(Args, Debug)]
pub struct FlatArgs {
    /// bicycle or unicycle.
    #[arg(long, default_value = "bicycle")]
    pub model: String,
    /// The initial state x,y,theta,v (expressions allowed: pi/2).
    #[arg(long, allow_hyphen_values = true)]
    pub qi: String,
    /// The final state x,y,theta,v.
    #[arg(long, allow_hyphen_values = true)]
    pub qf: String,
    /// The final time.
    #[arg(long)]
    pub tf: String,
    /// The bicycle's wheelbase.
    #[arg(long, default_value = "1")]
    pub l: String,
    /// Print N + 1 samples from 0 to t_f as CSV (t,x,y,theta,v,phi) instead.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Also write the plan as generated Rust code to this file.
    #[arg(long, value_name = "FILE.rs")]
    pub emit_rust: Option<PathBuf>,
    /// Also draw the path with the heading to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
}

/// `denavit mobile plan`'s arguments.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// bicycle or unicycle.
    #[arg(long, default_value = "bicycle")]
    pub model: String,
    /// The start state x,y,theta,v (expressions allowed: pi/2).
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// The goal state x,y,theta,v.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Obstacles, bounds, limits and cost weights (TOML: [[obstacle]], bounds, [limits], [cost]).
    #[arg(long, value_name = "FILE.toml")]
    pub obstacles: Option<PathBuf>,
    /// The bicycle's wheelbase.
    #[arg(long, default_value = "1")]
    pub l: String,
    /// Samples drawn.
    #[arg(long, default_value_t = 5000)]
    pub iterations: usize,
    /// The random generator's seed: the same seed gives the same plan.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Also draw the obstacles, the tree and the path with the heading to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Also write the plan as generated Rust code to this file (when a path is found).
    #[arg(long, value_name = "FILE.rs")]
    pub emit_rust: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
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
                (None, Some(m)) => model(&m).map_err(|e| e.to_string())?,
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
        MobileCommand::Flat(args) => flat(args),
        MobileCommand::Plan(args) => plan_command(args),
        MobileCommand::Linearize { model, format } => {
            let l = linearize(&model).map_err(|e| e.to_string())?;
            Ok(match format {
                Format::Text => out::linearize_text(&l),
                Format::Latex => out::linearize_latex(&l),
                Format::Json => out::linearize_json(&l),
            })
        }
    }
}

/// `denavit mobile flat`: the plan, and its code and picture when asked for.
fn flat(args: FlatArgs) -> Result<String, String> {
    let FlatArgs {
        model,
        qi,
        qf,
        tf,
        l,
        samples,
        emit_rust,
        plot,
        format,
    } = args;
    let plan = FlatPlan::new(
        &model,
        state(&qi, "--qi")?,
        state(&qf, "--qf")?,
        number(&tf, "--tf")?,
        number(&l, "--l")?,
    )
    .map_err(|e| e.to_string())?;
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
    let source = emit_rust
        .as_ref()
        .map(|_| flat_source(&model))
        .transpose()
        .map_err(|e| e.to_string())?;
    let picture = plot
        .as_ref()
        .map(|_| crate::plot::flat_svg(&plan))
        .transpose()
        .map_err(|e| e.to_string())?;
    for (path, content) in [(emit_rust, source), (plot, picture)] {
        if let (Some(path), Some(content)) = (path, content) {
            write_if_changed(&path, &content)
                .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        }
    }
    if samples.is_some() || format == Format::Json {
        if let Some(w) = out::flat_warning(&plan) {
            eprintln!("warning: {w}");
        }
    }
    Ok(text)
}

/// `denavit mobile plan`: the planned path, and its code and picture when asked for.
fn plan_command(args: PlanArgs) -> Result<String, String> {
    let PlanArgs {
        model,
        start,
        goal,
        obstacles,
        l,
        iterations,
        seed,
        plot,
        emit_rust,
        format,
    } = args;
    if format == Format::Latex {
        return Err("mobile plan prints text or json".into());
    }
    let vehicle = match model.as_str() {
        "bicycle" => Vehicle::Bicycle {
            l: number(&l, "--l")?,
        },
        "unicycle" => Vehicle::Unicycle,
        _ => {
            return Err(format!(
                "unknown model `{model}` for plan: expected one of bicycle, unicycle"
            ))
        }
    };
    let file = match &obstacles {
        Some(f) => load_obstacles(f, &model).map_err(|e| e.to_string())?,
        None => ObstacleFile::default(),
    };
    let problem = Problem::new(
        vehicle,
        state(&start, "--start")?,
        state(&goal, "--goal")?,
        file,
        iterations,
        seed,
    );
    let p = plan(&problem).map_err(|e| e.to_string())?;
    // Everything is computed before anything is written.
    let text = match format {
        Format::Text => plan_out::plan_text(&p),
        Format::Json | Format::Latex => plan_out::plan_json(&p),
    };
    let picture = plot
        .as_ref()
        .map(|_| crate::plot::plan_svg(&p))
        .transpose()
        .map_err(|e| e.to_string())?;
    let source = emit_rust.as_ref().and_then(|_| plan_source(&p));
    if let (Some(path), Some(svg)) = (&plot, picture) {
        write_if_changed(path, &svg)
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    if let Some(path) = &emit_rust {
        match source {
            Some(code) => {
                write_if_changed(path, &code)
                    .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
            }
            None => eprintln!(
                "warning: no path found, so {} was not written",
                path.display()
            ),
        }
    }
    Ok(text)
}
