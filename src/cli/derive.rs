//! `denavit derive`: the symbolic model in text, LaTeX or JSON.

use super::{parameterisation, Format, Parameters};
use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::regressor::with_standard_parameters;
use crate::dynamics::{Dynamics, Options};
use crate::output::{json_symbolic, latex, text, Quantity};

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
    path: &super::RobotInput,
    format: Format,
    only: Option<&[String]>,
    no_coriolis: bool,
    p: Parameters,
) -> Result<String, String> {
    let only = selection(only)?;
    let file_robot = super::load_robot(path)?;
    let options = Options {
        coriolis: !no_coriolis,
    };
    let parameters = parameterisation(p);
    let linear = if only.contains(&Quantity::Y) {
        Some(LinearModel::derive(&file_robot, options, parameters)?.normal_form())
    } else {
        None
    };
    // B, C, g and τ in the same parameters as Π.
    let robot = if parameters == Parameterisation::Standard {
        with_standard_parameters(&file_robot)
    } else {
        file_robot
    };
    let d = Dynamics::derive(&robot, options).normal_form(&robot);
    let linear = linear.as_ref();
    Ok(match format {
        Format::Text => text(&robot, &d, linear, &only),
        Format::Latex => latex(&robot, &d, linear, &only),
        Format::Json => json_symbolic(&robot, &d, linear, &only) + "\n",
    })
}
