//! The robot file written back with identified values (`identify --consistent -o FILE.toml`):
//! the original TOML, comments and layout kept, with each joint's `mass`, `com`, `inertia`,
//! `friction` and rotor `inertia` replaced by the consistent body's numbers.

use super::consistent::Body;
use super::IdentifyError;
use toml_edit::{value, Array, DocumentMut, InlineTable, Item, Value};

/// The robot file `src` with `bodies` (one per `[[joint]]`, in order) written in; `gears` are the
/// joints' rotor gear ratios (the identified I_a is gear²·inertia).
pub fn with_bodies(
    src: &str,
    file: &str,
    bodies: &[Body],
    gears: &[f64],
) -> Result<String, IdentifyError> {
    let error = |reason: String| IdentifyError::RobotFile {
        file: file.to_string(),
        reason,
    };
    let mut doc: DocumentMut = src.parse().map_err(|e| error(format!("{e}")))?;
    let joints = doc
        .get_mut("joint")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or_else(|| error("no [[joint]] tables to write the parameters into".into()))?;
    if joints.len() != bodies.len() {
        return Err(error(format!(
            "{} [[joint]] tables for {} bodies",
            joints.len(),
            bodies.len()
        )));
    }
    for (k, (t, b)) in joints.iter_mut().zip(bodies).enumerate() {
        t["mass"] = value(b.mass);
        t["com"] = value(Array::from_iter(b.com));
        let mut inertia = InlineTable::new();
        for (key, (i, j)) in [
            ("xx", (0, 0)),
            ("yy", (1, 1)),
            ("zz", (2, 2)),
            ("xy", (0, 1)),
            ("yz", (1, 2)),
            ("xz", (0, 2)),
        ] {
            inertia.insert(key, Value::from(b.inertia[i][j]));
        }
        t["inertia"] = value(inertia);
        if let Some((viscous, coulomb, offset)) = b.friction {
            let mut f = InlineTable::new();
            f.insert("viscous", Value::from(viscous));
            match offset {
                None => f.insert("coulomb", Value::from(coulomb)),
                Some(o) => f.insert(
                    "coulomb",
                    Value::from(Array::from_iter([o + coulomb, o - coulomb])),
                ),
            };
            t["friction"] = value(f);
        }
        if let Some(ia) = b.rotor {
            let gear = gears[k];
            let rotor = t
                .get_mut("rotor")
                .and_then(Item::as_table_like_mut)
                .ok_or_else(|| {
                    error(format!("joint {} has a rotor but no `rotor` table", k + 1))
                })?;
            rotor.insert("inertia", value(ia / (gear * gear)));
        }
    }
    Ok(doc.to_string())
}
