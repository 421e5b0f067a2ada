//! The `denavit` program: argument parsing and dispatch; one file per subcommand.

mod derive;
mod eval;
mod excite;
mod force;
mod generate;
mod identify;
mod mobile;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "denavit",
    version,
    about = "Exact symbolic robot dynamics from Denavit-Hartenberg tables"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Text,
    Latex,
    Json,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Parameters {
    /// The file's own symbols are the dynamic parameters.
    File,
    /// Ten standard inertial parameters per link, plus Fv, Fc (Fo) and Ia where the file has
    /// friction and rotors.
    Standard,
}

/// The robot file and how to read it.
#[derive(clap::Args, Debug)]
pub struct RobotInput {
    /// The robot description: a TOML file, or a URDF file (`.urdf`).
    pub robot: PathBuf,
    /// URDF: read angles within TOL radians of a multiple of pi/2 as that multiple (default 1e-9;
    /// the angles a wider TOL snaps are reported).
    #[arg(long, value_name = "TOL")]
    pub snap: Option<f64>,
    /// The gravity vector gx,gy,gz in the base frame, instead of the file's (a URDF has none:
    /// 0,0,-9.81).
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
    pub gravity: Option<String>,
    /// The rigid bodies only: the file's friction (a URDF's damping and friction) and rotors
    /// left out, as Pinocchio and CasADi's URDF models have them.
    #[arg(long)]
    pub rigid: bool,
    /// A free-flyer joint between the world and the root body: q = [x, y, z, qx, qy, qz, qw,
    /// joints], v = [base linear and angular velocity in the base frame, joint rates].
    #[arg(long)]
    pub floating_base: bool,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive B(q), C(q, qd), g(q), tau and tau = Y*Pi symbolically and print them.
    Derive {
        #[command(flatten)]
        robot: RobotInput,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        /// Comma-separated quantities: B, C, g, tau, Y (Y brings Pi and Pi_names).
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<String>>,
        /// Drop the Coriolis and centrifugal terms.
        #[arg(long)]
        no_coriolis: bool,
        /// Print the operation counts of each generated function instead of the model.
        #[arg(long)]
        stats: bool,
        #[arg(long, value_enum, default_value = "file")]
        parameters: Parameters,
        /// Refuse a model whose expansion into normal form forms more terms than this (the
        /// printed model would be unreadably large; eval and generate do not expand).
        #[arg(long, value_name = "N", default_value_t = derive::MAX_TERMS)]
        max_terms: u64,
    },
    /// Generate Rust code (nalgebra only) for the model: written only when it changed, atomically.
    Generate {
        #[command(flatten)]
        robot: RobotInput,
        /// The file to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        #[arg(long, value_enum, default_value = "file")]
        parameters: Parameters,
    },
    /// Evaluate the model numerically at one state and print one JSON object.
    Eval(eval::EvalArgs),
    /// Estimate the base parameters from measured data (least squares) and print one JSON object.
    Identify(identify::IdentifyArgs),
    /// An excitation trajectory for identification (a Fourier series per joint of least
    /// condition number within the joint limits), written as CSV.
    Excite(excite::ExciteArgs),
    /// Interaction control: contact-task constraints and force controller design.
    #[command(subcommand)]
    Force(force::ForceCommand),
    /// Wheeled robots: constraints and nonholonomy, flat trajectories, linearising laws.
    #[command(subcommand)]
    Mobile(mobile::MobileCommand),
}

/// Runs the program; returns the text for stdout or an error message.
pub fn run(cli: Cli) -> Result<String, String> {
    match cli.command {
        Command::Derive {
            robot,
            format,
            only,
            no_coriolis,
            parameters,
            stats,
            max_terms,
        } => {
            if stats {
                generate::stats(&robot, parameters)
            } else {
                let only = only.as_deref();
                derive::run(&robot, format, only, no_coriolis, parameters, max_terms)
            }
        }
        Command::Generate {
            robot,
            output,
            parameters,
        } => generate::run(&robot, &output, parameters),
        Command::Eval(args) => eval::run(&args),
        Command::Identify(args) => identify::run(&args),
        Command::Excite(args) => excite::run(&args),
        Command::Force(cmd) => force::run(cmd),
        Command::Mobile(cmd) => mobile::run(cmd),
    }
}

/// Reads a robot file; its physical-consistency warnings and the angles a wide `--snap` made
/// right angles go to stderr, naming the file.
fn load_robot(input: &RobotInput) -> Result<crate::model::Robot, String> {
    use crate::model::urdf::{is_urdf_path, parse_urdf_reporting, UrdfOptions, DEFAULT_SNAP};
    let path = &input.robot;
    let name = path.display().to_string();
    let mut robot = if is_urdf_path(&name) {
        let snap = input.snap.unwrap_or(DEFAULT_SNAP);
        if !(0.0..0.5).contains(&snap) {
            return Err(format!(
                "--snap {snap}: expected a tolerance in radians, from 0 to 0.5"
            ));
        }
        let (source, name) = crate::model::file::read_source(path).map_err(|e| e.to_string())?;
        let (robot, snapped) = parse_urdf_reporting(
            &source,
            &name,
            &UrdfOptions {
                snap,
                floating_base: input.floating_base,
            },
        )
        .map_err(|e| e.to_string())?;
        for s in snapped {
            eprintln!("note: {name}: {s}");
        }
        robot
    } else {
        if input.snap.is_some() {
            return Err(format!("--snap applies to URDF files; {name} is not one"));
        }
        let (source, name) = crate::model::file::read_source(path).map_err(|e| e.to_string())?;
        crate::model::parse_source_with(&source, &name, input.floating_base)
            .map_err(|e| e.to_string())?
    };
    if let Some(text) = &input.gravity {
        let g = text
            .split(',')
            .map(|s| {
                crate::expr::parse(s.trim()).map_err(|e| format!("--gravity `{}`: {e}", s.trim()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        robot.gravity = g
            .try_into()
            .map_err(|g: Vec<_>| format!("--gravity has {} values; expected gx,gy,gz", g.len()))?;
    }
    if input.rigid {
        for j in &mut robot.joints {
            j.friction = None;
            j.rotor = None;
        }
    }
    for w in crate::model::physical_warnings(&robot) {
        eprintln!("warning: {name}: {w}");
    }
    Ok(robot)
}

/// A symbol without a value, said with the flag that gives it one.
fn unbound(u: crate::expr::Unbound) -> String {
    format!("{u} (give it one with --set {}=VALUE)", u.0)
}

/// An identification error; a symbol without a value said with its flag.
fn identify_error(e: crate::identify::IdentifyError) -> String {
    match e {
        crate::identify::IdentifyError::Unbound(u) => unbound(u),
        e => e.to_string(),
    }
}

fn parameterisation(p: Parameters) -> crate::dynamics::base::Parameterisation {
    match p {
        Parameters::File => crate::dynamics::base::Parameterisation::File,
        Parameters::Standard => crate::dynamics::base::Parameterisation::Standard,
    }
}

/// The entry point of the `denavit` binary.
pub fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(out) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            if stdout
                .write_all(out.as_bytes())
                .and_then(|_| stdout.flush())
                .is_err()
            {
                return std::process::ExitCode::from(1);
            }
            std::process::ExitCode::SUCCESS
        }
        Err(msg) => {
            eprintln!("error: {msg}");
            std::process::ExitCode::from(1)
        }
    }
}
