//! The built-in wheeled-robot models as Pfaffian constraints (Siciliano et al., ch. 11):
//! the rolling wheel of the seed (fixed or steerable: the same constraint), the unicycle, and the
//! bicycle, whose front-wheel constraint also describes the car-like robot with Ackermann
//! steering (the car reduces to the bicycle of its axles' midpoints). ℓ is the symbol `l`.

use super::constraints::Pfaffian;
use crate::expr::{parse, Symbol};

/// The names `--model` takes.
pub const MODELS: &[&str] = &["wheel", "unicycle", "bicycle", "car"];

fn system(name: &str, coords: &[&str], rows: &[&[&str]], inputs: &[&str]) -> Pfaffian {
    Pfaffian {
        name: name.to_string(),
        coordinates: coords.iter().map(|c| Symbol::new(c)).collect(),
        rows: rows
            .iter()
            .map(|r| r.iter().map(|s| parse(s).expect("built-in row")).collect())
            .collect(),
        inputs: inputs.iter().map(|s| s.to_string()).collect(),
    }
}

/// A built-in model by name.
pub fn model(name: &str) -> Result<Pfaffian, super::MobileError> {
    let rolling = ["sin(theta)", "-cos(theta)", "0"];
    match name {
        "wheel" => Ok(system(
            "wheel",
            &["x", "y", "theta"],
            &[&rolling],
            &["v", "omega"],
        )),
        "unicycle" => Ok(system(
            "unicycle",
            &["x", "y", "theta"],
            &[&rolling],
            &["v", "omega"],
        )),
        "bicycle" | "car" => Ok(system(
            name,
            &["x", "y", "theta", "phi"],
            &[
                // The rear wheel at (x, y) and the front wheel at (x + l cos θ, y + l sin θ),
                // steered by φ, both rolling without slipping.
                &["sin(theta)", "-cos(theta)", "0", "0"],
                &["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", "0"],
            ],
            &[],
        )),
        other => Err(super::MobileError::UnknownModel {
            model: other.to_string(),
            what: None,
            expected: MODELS,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mobile::constraints::analyse;

    #[test]
    fn every_model_is_nonholonomic_with_full_accessibility() {
        for name in MODELS {
            let m = model(name).unwrap();
            let a = analyse(&m);
            assert!(!a.holonomic, "{name}");
            assert_eq!(a.accessibility_rank, m.coordinates.len(), "{name}");
            assert_eq!(a.kinematic_model.len(), m.coordinates.len() - m.rows.len());
        }
        let err = model("tricycle").unwrap_err();
        assert!(
            matches!(&err, super::super::MobileError::UnknownModel { model, .. } if model == "tricycle"),
            "{err:?}"
        );
        assert!(err.to_string().contains("expected one of wheel"));
    }
}
