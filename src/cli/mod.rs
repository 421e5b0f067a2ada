//! The `denavit` program: argument parsing and dispatch; one file per subcommand.

mod derive;
mod eval;
mod force;
mod generate;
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

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive B(q), C(q, qd), g(q), tau and tau = Y*Pi symbolically and print them.
    Derive {
        /// The robot description (TOML).
        robot: PathBuf,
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
    },
    /// Generate Rust code (nalgebra only) for the model: written only when it changed, atomically.
    Generate {
        robot: PathBuf,
        /// The file to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        #[arg(long, value_enum, default_value = "file")]
        parameters: Parameters,
    },
    /// Evaluate the model numerically at one state and print one JSON object.
    Eval {
        robot: PathBuf,
        /// Joint positions, comma-separated (expressions allowed: pi/2).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities (default: zeros).
        #[arg(long, allow_hyphen_values = true)]
        qd: Option<String>,
        /// Joint accelerations (default: zeros).
        #[arg(long, allow_hyphen_values = true)]
        qdd: Option<String>,
        /// A value for a symbol of the file: SYMBOL=VALUE (repeatable).
        #[arg(long = "set", value_name = "SYMBOL=VALUE")]
        set: Vec<String>,
        #[arg(long)]
        no_coriolis: bool,
        #[arg(long, value_enum, default_value = "file")]
        parameters: Parameters,
    },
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
        } => {
            if stats {
                generate::stats(&robot, parameters)
            } else {
                derive::run(&robot, format, only.as_deref(), no_coriolis, parameters)
            }
        }
        Command::Generate {
            robot,
            output,
            parameters,
        } => generate::run(&robot, &output, parameters),
        Command::Eval {
            robot,
            q,
            qd,
            qdd,
            set,
            no_coriolis,
            parameters,
        } => eval::run(
            &robot,
            &q,
            qd.as_deref(),
            qdd.as_deref(),
            &set,
            no_coriolis,
            parameters,
        ),
        Command::Force(cmd) => force::run(cmd),
        Command::Mobile(cmd) => mobile::run(cmd),
    }
}

/// Reads a robot file; its physical-consistency warnings go to stderr, naming the file.
fn load_robot(path: &std::path::Path) -> Result<crate::model::Robot, String> {
    let robot = crate::model::load_file(path).map_err(|e| e.to_string())?;
    for w in crate::model::physical_warnings(&robot) {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(robot)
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
