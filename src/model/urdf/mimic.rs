//! A URDF's `<mimic>` joints: each moving joint that follows another, resolved to the free joint
//! it follows in the end.

use super::read::{Description, Kind, MimicSpec, Reader};
use crate::expr::{Expr, Rational};
use crate::model::{Mimic, ModelError};
use std::collections::{HashMap, HashSet};

/// What each moving URDF joint's `<mimic>` makes of it (`None` without one): the free joint it
/// follows in the end (a mimic of a mimic composes the two maps, q = m q' + o) and the composed
/// multiplier and offset. Each joint is resolved once (a long chain of mimics stays linear), and
/// the first mistake is the error.
pub(super) fn mimics(
    d: &Description,
    r: &Reader,
    joint_names: &HashMap<&str, usize>,
    model_joint: &[Option<usize>],
) -> Result<Vec<Option<Mimic>>, ModelError> {
    // Per URDF joint once resolved: (the free joint it follows, multiplier, offset).
    let mut done: Vec<Option<(usize, Rational, Rational)>> = vec![None; d.joints.len()];
    let mut out = vec![None; d.joints.len()];
    for k in 0..d.joints.len() {
        if d.joints[k].mimic.is_none() || model_joint[k].is_none() {
            continue;
        }
        // Walk to a free joint or a resolved one, then compose back along the path.
        let (mut path, mut on_path) = (Vec::new(), HashSet::new());
        let mut at = k;
        let mut end = loop {
            if let Some(x) = &done[at] {
                break x.clone();
            }
            let Some(spec) = &d.joints[at].mimic else {
                break (at, Rational::int(1), Rational::int(0));
            };
            path.push(at);
            on_path.insert(at);
            at = followed(d, r, joint_names, model_joint, (at, spec), &on_path)?;
        };
        for &p in path.iter().rev() {
            let spec = d.joints[p].mimic.as_ref().expect("on the path: a mimic");
            // q_p = m_p q_t + o_p and q_t = m q_f + o  ⇒  q_p = (m_p m) q_f + (m_p o + o_p).
            let (f, m, o) = end;
            end = (
                f,
                spec.multiplier.clone() * m,
                spec.multiplier.clone() * o + spec.offset.clone(),
            );
            if !(end.1.to_f64().is_finite() && end.2.to_f64().is_finite()) {
                return Err(r.error(
                    spec.joint_at,
                    &format!("joint[{}].mimic", d.joints[p].name),
                    "the chain of mimic joints multiplies to a value beyond f64",
                ));
            }
            done[p] = Some(end.clone());
        }
        let (f, m, o) = done[k].clone().expect("resolved");
        out[k] = Some(Mimic {
            joint: model_joint[f].expect("checked: the followed joint moves"),
            multiplier: Expr::num(m),
            offset: Expr::num(o),
        });
    }
    Ok(out)
}

/// The joint that joint `at` (with `<mimic>` `spec`) follows, checked: named, not on the path
/// walked so far (`on_path`: a loop), and moving.
fn followed(
    d: &Description,
    r: &Reader,
    joint_names: &HashMap<&str, usize>,
    model_joint: &[Option<usize>],
    (at, spec): (usize, &MimicSpec),
    on_path: &HashSet<usize>,
) -> Result<usize, ModelError> {
    let key = format!("joint[{}].mimic.joint", d.joints[at].name);
    let err = |why: String| r.error(spec.joint_at, &key, why);
    let Some(&t) = joint_names.get(spec.joint.as_str()) else {
        let hint = crate::suggest::hint(crate::suggest::closest(
            &spec.joint,
            d.joints
                .iter()
                .map(|j| j.name.as_str())
                .filter(|n| *n != d.joints[at].name),
            false,
        ));
        return Err(err(format!("no joint is named `{}`{hint}", spec.joint)));
    };
    if on_path.contains(&t) {
        return Err(err(format!(
            "joint `{}` follows `{}`, which follows it back: the mimic joints form a loop",
            d.joints[at].name, spec.joint
        )));
    }
    if model_joint[t].is_none() {
        let what = if d.joints[t].kind == Kind::Fixed {
            "fixed"
        } else {
            "the floating base"
        };
        return Err(err(format!(
            "joint `{}` does not move (it is {what}): a mimic joint follows a revolute, continuous or prismatic joint",
            spec.joint
        )));
    }
    Ok(t)
}
