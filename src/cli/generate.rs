//! `denavit generate`: the model as a Rust source file; and `derive --stats`, its operation counts.

use super::{parameterisation, Parameters};
use crate::generate::{generate_source, struct_name};
use denavit_codegen::{write_if_changed, WriteOutcome};
use std::fmt::Write;
use std::path::Path;

fn source(
    path: &super::RobotInput,
    p: Parameters,
) -> Result<(String, Vec<(String, denavit_codegen::Stats)>), String> {
    let robot = super::load_robot(path)?;
    let file = path
        .robot
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    // The flags that change the model, so that the header's command gives the same file.
    let mut flags = String::new();
    if path.floating_base {
        flags.push_str(" --floating-base");
    }
    if path.rigid {
        flags.push_str(" --rigid");
    }
    if let Some(g) = &path.gravity {
        let _ = write!(flags, " --gravity {g}");
    }
    if let Some(t) = path.snap {
        let _ = write!(flags, " --snap {t}");
    }
    let header =
        format!("From {file}; regenerate with `denavit generate {file}{flags} -o FILE.rs`.");
    generate_source(
        &robot,
        &struct_name(&robot.name),
        parameterisation(p),
        &header,
    )
    .map_err(|e| e.to_string())
}

pub fn run(path: &super::RobotInput, output: &Path, p: Parameters) -> Result<String, String> {
    let (text, _) = source(path, p)?;
    match write_if_changed(output, &text)
        .map_err(|e| format!("{}: cannot write: {e}", output.display()))?
    {
        WriteOutcome::Written => Ok(format!(
            "wrote {} ({} lines)\n",
            output.display(),
            text.lines().count()
        )),
        WriteOutcome::Unchanged => Ok(format!("{} is up to date\n", output.display())),
    }
}

pub fn stats(path: &super::RobotInput, p: Parameters) -> Result<String, String> {
    let (_, stats) = source(path, p)?;
    let mut out = String::from("function                  mul      add     trig   vector\n");
    for (name, s) in stats {
        let _ = writeln!(
            out,
            "{name:<21} {:>7} {:>8} {:>8} {:>8}",
            s.mul, s.add, s.trig, s.vector
        );
    }
    Ok(out)
}
