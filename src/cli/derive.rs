//! `denavit derive`: the symbolic model in text, LaTeX or JSON.

use super::{check_parameters, Format, Parameters};
use crate::dynamics::{Dynamics, Options};
use crate::model::load_file;
use crate::output::{json_symbolic, latex, text, Quantity};
use std::path::Path;

pub fn selection(only: Option<&[String]>) -> Result<Vec<Quantity>, String> {
    match only {
        None => Ok(Quantity::ALL.to_vec()),
        Some(list) => {
            let mut qs = list
                .iter()
                .map(|s| Quantity::parse(s))
                .collect::<Result<Vec<_>, _>>()?;
            qs.sort();
            qs.dedup();
            Ok(qs)
        }
    }
}

pub fn run(
    path: &Path,
    format: Format,
    only: Option<&[String]>,
    no_coriolis: bool,
    p: Parameters,
) -> Result<String, String> {
    check_parameters(p)?;
    let only = selection(only)?;
    let robot = load_file(path).map_err(|e| e.to_string())?;
    let d = Dynamics::derive(
        &robot,
        Options {
            coriolis: !no_coriolis,
        },
    )
    .normal_form(&robot);
    Ok(match format {
        Format::Text => text(&robot, &d, &only),
        Format::Latex => latex(&robot, &d, &only),
        Format::Json => json_symbolic(&d, &only) + "\n",
    })
}
