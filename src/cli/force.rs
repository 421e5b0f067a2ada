//! `denavit force constraints` and `denavit force design`.

use super::Format;
use crate::force::design::{design, Scheme};
use crate::force::tasks::{constraints, Axis, Task};
use crate::output::force as out;
use clap::{Subcommand, ValueEnum};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Surface {
    /// A rigid surface without friction.
    Frictionless,
}

#[derive(Subcommand, Debug)]
pub enum ForceCommand {
    /// Natural and artificial constraints and the selection matrices of a contact task.
    Constraints {
        /// A rigid surface in contact (give its normal with --normal).
        #[arg(long, value_enum, conflicts_with_all = ["peg", "crank"])]
        surface: Option<Surface>,
        /// The surface's normal axis in the contact frame.
        #[arg(long, default_value = "z")]
        normal: String,
        /// Also the angular velocities and moments (the seed neglects them).
        #[arg(long)]
        rotations: bool,
        /// A frictionless peg in a hole along --axis.
        #[arg(long, conflicts_with = "crank")]
        peg: bool,
        /// Turning a crank: the handle's axis along --axis, the crank arm along --radial.
        #[arg(long)]
        crank: bool,
        /// The peg's or the crank handle's axis.
        #[arg(long, default_value = "z")]
        axis: String,
        /// The crank arm's direction.
        #[arg(long, default_value = "x")]
        radial: String,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Design a force controller from a bandwidth and report the loop's actual crossover.
    Design {
        /// An explicit force controller (integral action) on a rigid surface.
        #[arg(long, conflicts_with = "implicit")]
        explicit: bool,
        /// An implicit force controller (a PI around a position PID) on a rigid surface.
        #[arg(long)]
        implicit: bool,
        /// The force loop's bandwidth, rad/s.
        #[arg(long, allow_hyphen_values = true)]
        bandwidth: f64,
        /// The PI zero k_if/k_pf relative to k_pf (implicit; the seed's choice is 3).
        #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
        zero_ratio: f64,
        /// Also draw the loop's Bode plot (crossover and phase margin marked) to this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<std::path::PathBuf>,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
}

pub fn run(cmd: ForceCommand) -> Result<String, String> {
    let parse = |s: &str| Axis::parse(s).map_err(|e| e.to_string());
    match cmd {
        ForceCommand::Constraints {
            surface,
            normal,
            rotations,
            peg,
            crank,
            axis,
            radial,
            format,
        } => {
            let task = match (surface, peg, crank) {
                (Some(Surface::Frictionless), false, false) => Task::Surface {
                    normal: parse(&normal)?,
                    rotations,
                },
                (None, true, false) => Task::Peg {
                    axis: parse(&axis)?,
                },
                (None, false, true) => Task::Crank {
                    axis: parse(&axis)?,
                    radial: parse(&radial)?,
                },
                _ => {
                    return Err(
                        "give one contact task: --surface frictionless --normal AXIS, --peg --axis AXIS, or --crank --axis AXIS --radial AXIS"
                            .into(),
                    )
                }
            };
            let c = constraints(task).map_err(|e| e.to_string())?;
            Ok(match format {
                Format::Text => out::constraints_text(&c),
                Format::Latex => out::constraints_latex(&c),
                Format::Json => out::constraints_json(&c),
            })
        }
        ForceCommand::Design {
            explicit,
            implicit,
            bandwidth,
            zero_ratio,
            plot,
            format,
        } => {
            let scheme = match (explicit, implicit) {
                (true, false) => Scheme::Explicit,
                (false, true) => Scheme::Implicit { zero_ratio },
                _ => return Err("give --explicit or --implicit".into()),
            };
            let d = design(scheme, bandwidth).map_err(|e| e.to_string())?;
            let text = match format {
                Format::Text => out::design_text(&d),
                Format::Latex => out::design_latex(&d),
                Format::Json => out::design_json(&d),
            };
            if let Some(path) = plot {
                let svg = crate::plot::bode_svg(&d).map_err(|e| e.to_string())?;
                denavit_codegen::write_if_changed(&path, &svg)
                    .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
            }
            Ok(text)
        }
    }
}
