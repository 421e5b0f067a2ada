//! Reading the robot TOML file of DESIGN.md (placeholder until implemented).

use super::{ModelError, Robot};
use std::path::Path;

/// Parses a robot description; `file` names it in error messages.
pub fn parse_robot(_source: &str, file: &str) -> Result<Robot, ModelError> {
    Err(ModelError { file: file.to_string(), line: 0, column: 0, key: String::new(), message: "not implemented".into() })
}

/// Reads and parses a robot file.
pub fn load_file(path: &Path) -> Result<Robot, ModelError> {
    let name = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|e| ModelError {
        file: name.clone(),
        line: 0,
        column: 0,
        key: String::new(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse_robot(&source, &name)
}
