//! The build-script API: generate a robot's code into `OUT_DIR` (or any path) from `build.rs`,
//! written only when it changed.
//!
//! In `build.rs`: `denavit::build::Generator::new("robots/pr_arm.toml").compile()?;`, then in the
//! crate: `include!(concat!(env!("OUT_DIR"), "/pr_arm.rs"));`.

use crate::dynamics::base::Parameterisation;
use crate::{generate, Error, GenerateOptions, Robot};
use denavit_codegen::write_if_changed;
use std::path::{Path, PathBuf};

/// One robot to generate, with its options.
pub struct Generator {
    file: PathBuf,
    out: Option<PathBuf>,
    options: GenerateOptions,
}

impl Generator {
    pub fn new(file: impl AsRef<Path>) -> Self {
        let file = file.as_ref().to_path_buf();
        let options = GenerateOptions {
            header: format!("From {}.", file.display()),
            ..GenerateOptions::default()
        };
        Generator {
            file,
            out: None,
            options,
        }
    }
    /// Where to write (default: `$OUT_DIR/<robot name>.rs`).
    pub fn out(mut self, path: impl AsRef<Path>) -> Self {
        self.out = Some(path.as_ref().to_path_buf());
        self
    }
    /// The struct's name (default: the robot's name in CamelCase).
    pub fn struct_name(mut self, name: &str) -> Self {
        self.options.struct_name = Some(name.to_string());
        self
    }
    pub fn parameters(mut self, p: Parameterisation) -> Self {
        self.options.parameters = p;
        self
    }
    /// Generates and writes the file; returns its path. Prints `cargo:rerun-if-changed` for the
    /// robot file when run from a build script.
    pub fn compile(self) -> Result<PathBuf, Error> {
        let robot = Robot::from_file(&self.file)?;
        let out = match self.out {
            Some(p) => p,
            None => {
                let dir = std::env::var_os("OUT_DIR").ok_or(Error::NoOutputDirectory)?;
                PathBuf::from(dir).join(format!("{}.rs", robot.name))
            }
        };
        let text = generate(&robot, &self.options)?;
        write_if_changed(&out, &text).map_err(|e| Error::Write {
            path: out.display().to_string(),
            reason: e.to_string(),
        })?;
        if std::env::var_os("OUT_DIR").is_some() {
            println!("cargo:rerun-if-changed={}", self.file.display());
        }
        Ok(out)
    }
}
