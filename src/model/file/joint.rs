//! One `[[joint]]` table (its type, name, parent, DH values or origin and axis, body, friction
//! and rotor), and the checks across joints: the parents, and the joint variables (distinct, and
//! in no constant of the file).

use super::{suggestion, Geometric, Reader, Result, Table};
use crate::expr::{free_symbols, Expr};
use crate::model::keys::{JOINT as JOINT_KEYS, JOINT_TYPES};
use crate::model::{validate, DhRow, JointType, ModelErrorKind};
use std::ops::Range;

/// One joint's variables and where its name was written (or its header, for an unnamed joint).
pub(super) struct JointVars {
    /// The joint's `name`, if it has one.
    pub(super) name: Option<String>,
    pub(super) at: usize,
    pub(super) key: String,
    /// The `parent` key: the name written, where, and its key path.
    pub(super) parent: Option<(String, usize, String)>,
}

impl Reader<'_> {
    pub(super) fn joint(
        &mut self,
        _index: usize,
        t: Table<'_>,
    ) -> Result<(DhRow, JointVars, Option<Geometric>)> {
        self.check_keys(t, JOINT_KEYS)?;
        let kind_field = self.required(t, "type")?;
        let kind = match self.string(&kind_field)? {
            "revolute" => JointType::Revolute,
            "prismatic" => JointType::Prismatic,
            other => {
                let kind = ModelErrorKind::UnknownChoice {
                    what: "joint type",
                    found: other.to_string(),
                    expected: JOINT_TYPES,
                };
                return Err(self.error(kind_field.at, &kind_field.path, kind));
            }
        };
        let geometric = self.geometric(t)?;
        let (variable, own) = validate::own_variable(kind);
        if t.table.contains_key(variable) && geometric.is_none() {
            return Err(self.error(t.key_at(variable), &t.path(variable), own));
        }
        let name_field = t.get("name");
        let name = match &name_field {
            None => None,
            Some(f) => {
                let name = self.string(f)?;
                validate::joint_name(name).map_err(|k| self.error(f.at, &f.path, k))?;
                Some(name.to_string())
            }
        };
        let parent = match t.get("parent") {
            None => None,
            Some(f) => Some((self.string(&f)?.to_string(), f.at, f.path.clone())),
        };
        let theta = self.optional_expr(t, "theta", Expr::zero())?;
        let d = self.optional_expr(t, "d", Expr::zero())?;
        let a = self.optional_expr(t, "a", Expr::zero())?;
        let alpha = self.optional_expr(t, "alpha", Expr::zero())?;
        let offset = self.optional_expr(t, "offset", Expr::zero())?;
        let link = self.inertial(t)?;
        let friction = t.get("friction").map(|f| self.friction(&f)).transpose()?;
        let rotor = t.get("rotor").map(|f| self.rotor(&f)).transpose()?;
        let vars = match (&name, name_field) {
            (Some(n), Some(f)) => JointVars {
                name: Some(n.clone()),
                at: f.at,
                key: f.path,
                parent,
            },
            _ => JointVars {
                name: None,
                at: t.at,
                key: t.path.to_string(),
                parent,
            },
        };

        Ok((
            DhRow {
                kind,
                name,
                theta,
                d,
                a,
                alpha,
                offset,
                link,
                friction,
                rotor,
            },
            vars,
            geometric,
        ))
    }

    /// Each joint's parent: the joint named by its `parent` key, which must come earlier, or
    /// the joint just above it.
    pub(super) fn parents(&self, rows: &[DhRow], vars: &[JointVars]) -> Result<Vec<Option<usize>>> {
        let position = |name: &str| rows.iter().position(|r| r.name.as_deref() == Some(name));
        let mut out = Vec::with_capacity(rows.len());
        for (i, v) in vars.iter().enumerate() {
            let Some((name, at, key)) = &v.parent else {
                out.push(i.checked_sub(1));
                continue;
            };
            match position(name) {
                Some(p) if p < i => out.push(Some(p)),
                Some(p) => {
                    let kind = ModelErrorKind::ParentNotBefore {
                        name: name.clone(),
                        joint: p + 1,
                    };
                    return Err(self.error(*at, key, kind));
                }
                None => {
                    let earlier: Vec<&str> =
                        rows[..i].iter().filter_map(|r| r.name.as_deref()).collect();
                    let kind = ModelErrorKind::UnknownJoint {
                        name: name.clone(),
                        suggestion: suggestion(name, &earlier).map(str::to_string),
                    };
                    return Err(self.error(*at, key, kind));
                }
            }
        }
        Ok(out)
    }

    /// The joint variables are distinct and no constant of the file uses one of them.
    pub(super) fn check_joint_variables(&self, vars: &[JointVars]) -> Result<()> {
        let names: Vec<Option<&str>> = vars.iter().map(|v| v.name.as_deref()).collect();
        if let Err((i, kind)) = validate::distinct_joint_variables(&names) {
            return Err(self.error(vars[i].at, &vars[i].key, kind));
        }
        let forbidden = validate::joint_variable_set(&names);
        for w in &self.written {
            let used = free_symbols([w.expr])
                .into_iter()
                .find(|s| forbidden.iter().any(|f| **f == *s.name()));
            if let Some(s) = used {
                let name = s.name().to_string();
                let at = self.symbol_offset(&w.span, &name);
                let kind = ModelErrorKind::JointVariableInConstants { name };
                return Err(self.error(at, &w.key, kind));
            }
        }
        Ok(())
    }

    /// Where the identifier `name` is written inside the value at `span` (else the value's start).
    fn symbol_offset(&self, span: &Range<usize>, name: &str) -> usize {
        let raw = self.source.get(span.clone()).unwrap_or("");
        let is_ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
        let bytes = raw.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            if !is_ident(bytes[i]) {
                i += 1;
                continue;
            }
            let begin = i;
            while i < bytes.len() && is_ident(bytes[i]) {
                i += 1;
            }
            if &raw[begin..i] == name {
                return span.start + begin;
            }
        }
        span.start
    }
}
