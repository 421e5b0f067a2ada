//! Reading a URDF file (DESIGN.md, "URDF input, kinematic trees, floating bases"): the XML
//! elements the dynamics needs, read into records with their places in the file (`read.rs`),
//! then turned into the robot's tree (`tree.rs`): joints depth first in Pinocchio's order, fixed
//! joints merged into their parent body, mimic joints made followers of a free joint (not
//! coordinates), exact numbers and exact right angles.
//!
//! Everything but `<link>`'s `<inertial>` and `<joint>`'s `origin`, `axis`, `parent`, `child`,
//! `limit`, `mimic` and `dynamics` is ignored (visual, collision, gazebo, transmission).
#![allow(clippy::result_large_err)]

mod mimic;
pub(crate) mod numbers;
mod read;
mod tree;

use super::{ModelError, Robot};

/// Angles within this many radians of a multiple of π/2 are that multiple exactly.
pub const DEFAULT_SNAP: f64 = 1e-9;

/// How a URDF file is read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrdfOptions {
    /// Angles within `snap` radians of a multiple of π/2 are read as that multiple.
    pub snap: f64,
    /// A free-flyer joint between the world and the root link (`--floating-base`); a URDF whose
    /// root joint is of type `floating` has one without it.
    pub floating_base: bool,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions {
            snap: DEFAULT_SNAP,
            floating_base: false,
        }
    }
}

/// An angle that was read as a multiple of π/2 although it is farther than [`DEFAULT_SNAP`]
/// from it (only with a wider `snap`): the model is the snapped robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapped {
    pub line: usize,
    /// Where, such as `joint[elbow].origin.rpy`.
    pub key: String,
    /// The angle as written.
    pub written: String,
    /// The multiple of π/2 it was read as.
    pub quarter_turns: i64,
}

impl std::fmt::Display for Snapped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let angle = match self.quarter_turns {
            0 => "0".to_string(),
            1 => "pi/2".to_string(),
            -1 => "-pi/2".to_string(),
            2 => "pi".to_string(),
            -2 => "-pi".to_string(),
            k if k % 2 == 0 => format!("{}*pi", k / 2),
            k => format!("{k}*pi/2"),
        };
        write!(
            f,
            "line {}: `{}`: the angle {} is read as {angle} (--snap)",
            self.line, self.key, self.written
        )
    }
}

/// Parses a URDF robot description; `file` names it in error messages.
pub fn parse_urdf(source: &str, file: &str, options: &UrdfOptions) -> Result<Robot, ModelError> {
    parse_urdf_reporting(source, file, options).map(|(robot, _)| robot)
}

/// [`parse_urdf`], with the angles that only the wider `snap` made right angles.
pub fn parse_urdf_reporting(
    source: &str,
    file: &str,
    options: &UrdfOptions,
) -> Result<(Robot, Vec<Snapped>), ModelError> {
    let mut reader = read::Reader::new(source, file, options.snap);
    let description = reader.description()?;
    let robot = tree::build(&description, &reader, options.floating_base)?;
    Ok((robot, reader.snapped))
}

/// Whether a file name is a URDF file's (by its extension, in any case).
pub fn is_urdf_path(name: &str) -> bool {
    std::path::Path::new(name)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}
