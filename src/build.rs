//! The build-script API: generate a robot's code into `OUT_DIR` (or any path) from `build.rs`,
//! written only when it changed.
//!
//! In `build.rs`: `denavit::build::Robot::new("robots/pr_arm.toml").compile()?;`, then in the
//! crate: `include!(concat!(env!("OUT_DIR"), "/pr_arm.rs"));`.

use crate::dynamics::base::Parameterisation;
use crate::generate::{generate_source, struct_name};
use crate::model::load_file;
use denavit_codegen::write_if_changed;
use std::path::{Path, PathBuf};

/// One robot to generate, with its options.
pub struct Robot {
    file: PathBuf,
    out: Option<PathBuf>,
    struct_name: Option<String>,
    parameters: Parameterisation,
}

impl Robot {
    pub fn new(file: impl AsRef<Path>) -> Self {
        Robot {
            file: file.as_ref().to_path_buf(),
            out: None,
            struct_name: None,
            parameters: Parameterisation::File,
        }
    }
    /// Where to write (default: `$OUT_DIR/<robot name>.rs`).
    pub fn out(mut self, path: impl AsRef<Path>) -> Self {
        self.out = Some(path.as_ref().to_path_buf());
        self
    }
    /// The struct's name (default: the robot's name in CamelCase).
    pub fn struct_name(mut self, name: &str) -> Self {
        self.struct_name = Some(name.to_string());
        self
    }
    pub fn parameters(mut self, p: Parameterisation) -> Self {
        self.parameters = p;
        self
    }
    /// Generates and writes the file; returns its path. Prints `cargo:rerun-if-changed` for the
    /// robot file when run from a build script.
    pub fn compile(self) -> Result<PathBuf, String> {
        let robot = load_file(&self.file).map_err(|e| e.to_string())?;
        let out = match self.out {
            Some(p) => p,
            None => {
                let dir = std::env::var_os("OUT_DIR")
                    .ok_or("OUT_DIR is not set: call compile() from build.rs or give out()")?;
                PathBuf::from(dir).join(format!("{}.rs", robot.name))
            }
        };
        let name = self.struct_name.unwrap_or_else(|| struct_name(&robot.name));
        let header = format!("From {}.", self.file.display());
        let (text, _) = generate_source(&robot, &name, self.parameters, &header)?;
        write_if_changed(&out, &text)
            .map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
        if std::env::var_os("OUT_DIR").is_some() {
            println!("cargo:rerun-if-changed={}", self.file.display());
        }
        Ok(out)
    }
}
