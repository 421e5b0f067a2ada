//! Reading the robot TOML file of DESIGN.md ("Robot description file"): the known keys, their
//! types and defaults, the checks on the values, and errors that name the file, line, column and
//! key. Every joint table and top-level key is checked and all their errors are returned (the
//! first error of each table); nothing is built from a file with an error.
//!
//! A value is a TOML integer, a float (read from its source text, so it is the exact decimal the
//! user wrote) or a string in the expression grammar of `crate::expr::parse`.
//!
//! Errors are the cold path: the readers return `ModelError` by value (the library's `Error`
//! boxes it).
#![allow(clippy::result_large_err)]

mod body;
mod geometric;
mod inertial;
mod keys;
mod values;

pub use inertial::inertia_semidefinite;
pub(crate) use keys::{first_unknown_key, suggestion, unknown_key};
pub use values::float_rational;
use values::{start, value_type};

use super::geometry::joint_frames;
use super::{
    joint_variable_names, Convention, DhRow, JointType, Location, ModelError, ModelErrorKind, Robot,
};
use crate::expr::{free_symbols, Expr};
use crate::spatial::{Transform, M3};
use std::ops::Range;
use std::path::Path;
use toml_edit::{ImDocument, Item, TableLike, Value};

/// The keys of the file's top level.
const TOP_KEYS: &[&str] = &[
    "name",
    "convention",
    "gravity",
    "base",
    "base_link",
    "joint",
];
/// The keys of `[base_link]`, a floating base's body.
const BASE_LINK_KEYS: &[&str] = &["mass", "com", "inertia"];
/// The keys of a `[[joint]]` table.
const JOINT_KEYS: &[&str] = &[
    "type", "name", "parent", "theta", "d", "a", "alpha", "offset", "origin", "axis", "mass",
    "com", "inertia", "friction", "rotor",
];
/// The DH values, which a joint given by `origin` and `axis` does not take.
const DH_KEYS: [&str; 4] = ["theta", "d", "a", "alpha"];
/// The keys of an `origin` table.
const ORIGIN_KEYS: &[&str] = &["xyz", "rpy"];
/// The keys of an inertia table, in the order xx, yy, zz, xy, yz, xz.
const INERTIA_KEYS: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "xz"];
const FRICTION_KEYS: &[&str] = &["viscous", "coulomb"];
const ROTOR_KEYS: &[&str] = &["inertia", "gear"];
/// Relative tolerance of the inertia checks, times the largest entry.
const TOLERANCE: f64 = 1e-12;
/// Names of the expression grammar that cannot name a joint.
pub const RESERVED_NAMES: &[&str] = &["pi", "sin", "cos", "tan", "sqrt", "atan", "atan2", "sign"];

/// The TOML document, or an error at the place where it stops being TOML.
pub(crate) fn parse_toml<'s>(
    source: &'s str,
    file: &str,
) -> Result<ImDocument<&'s str>, ModelError> {
    ImDocument::parse(source).map_err(|e| {
        let message = e
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        let at = e.span().map_or(0, |s| s.start);
        error_at(
            source,
            file,
            at,
            "",
            ModelErrorKind::NotToml { reason: message },
        )
    })
}

/// Parses a robot description; `file` names it in error messages.
pub fn parse_robot(source: &str, file: &str) -> Result<Robot, ModelError> {
    let doc = parse_toml(source, file)?;
    Reader {
        source,
        file,
        written: Vec::new(),
    }
    .robot(doc.as_table())
}

/// Reads and parses a robot file: a URDF file (by its extension, `.urdf`) or a TOML one.
pub fn load_file(path: &Path) -> Result<Robot, ModelError> {
    let (source, name) = read_source(path)?;
    parse_source(&source, &name)
}

/// Parses a robot description named `file`: URDF when the name ends in `.urdf`, else TOML.
pub fn parse_source(source: &str, file: &str) -> Result<Robot, ModelError> {
    parse_source_with(source, file, false)
}

/// [`parse_source`], with `floating_base` putting a free flyer between the world and the root
/// body (`--floating-base`): a URDF's root link becomes the base body; a TOML robot without
/// `base = "floating"` gets a massless one.
pub fn parse_source_with(
    source: &str,
    file: &str,
    floating_base: bool,
) -> Result<Robot, ModelError> {
    if super::urdf::is_urdf_path(file) {
        let options = super::urdf::UrdfOptions {
            floating_base,
            ..super::urdf::UrdfOptions::default()
        };
        super::urdf::parse_urdf(source, file, &options)
    } else {
        let mut robot = parse_robot(source, file)?;
        if floating_base && robot.floating.is_none() {
            robot.floating = Some(super::FloatingBase::massless("base"));
        }
        Ok(robot)
    }
}

/// A file's text and its name for messages; an error that names it when it cannot be read.
pub(crate) fn read_source(path: &Path) -> Result<(String, String), ModelError> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(source) => Ok((source, name)),
        Err(e) => Err(ModelError::whole_file(
            &name,
            ModelErrorKind::Unreadable {
                reason: e.to_string(),
            },
        )),
    }
}

/// An expression as written in the file, kept for the joint-variable check.
struct Written {
    expr: Expr,
    span: Range<usize>,
    key: String,
}

/// A joint given by its origin and axis.
struct Geometric {
    origin: Transform<Expr>,
    axis_frame: M3<Expr>,
}

/// One joint's variables and where its name was written (or its header, for an unnamed joint).
struct JointVars {
    names: [String; 3],
    at: usize,
    key: String,
    /// The `parent` key: the name written, where, and its key path.
    parent: Option<(String, usize, String)>,
}

/// A table of the file, with its key path and where it is written.
#[derive(Clone, Copy)]
struct Table<'t> {
    table: &'t dyn TableLike,
    path: &'t str,
    at: usize,
}

/// A key's value, with its key path and where it is written (the value, else the key, else the
/// table holding it).
struct Field<'t> {
    item: &'t Item,
    path: String,
    at: usize,
}

impl<'t> Table<'t> {
    fn path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn get(&self, key: &str) -> Option<Field<'t>> {
        let (k, item) = self.table.get_key_value(key)?;
        let at = start(item.span(), start(k.span(), self.at));
        Some(Field {
            item,
            path: self.path(key),
            at,
        })
    }

    fn key_at(&self, key: &str) -> usize {
        start(
            self.table.get_key_value(key).and_then(|(k, _)| k.span()),
            self.at,
        )
    }
}

/// The key paths and source offsets of an inertia's xx, yy, zz, xy, yz, xz entries.
type Entries = [(String, usize); 6];

type Result<T, E = ModelError> = std::result::Result<T, E>;

struct Reader<'a> {
    source: &'a str,
    file: &'a str,
    written: Vec<Written>,
}

impl Reader<'_> {
    fn error(&self, at: usize, key: &str, kind: impl Into<ModelErrorKind>) -> ModelError {
        error_at(self.source, self.file, at, key, kind.into())
    }

    fn robot(&mut self, top: &dyn TableLike) -> Result<Robot> {
        let top = Table {
            table: top,
            path: "",
            at: 0,
        };
        // Every top-level key and every joint table is checked, and all their errors reported.
        let mut errors = Vec::new();
        let mut keep = |r: Result<()>| {
            if let Err(e) = r {
                errors.push(e);
            }
        };
        keep(self.check_keys(top, TOP_KEYS));
        let name = self.name(top);
        let convention = self.convention(top);
        let gravity = self.required(top, "gravity").and_then(|f| self.vec3(&f));
        let base = self.base(top);
        let tables = self
            .required(top, "joint")
            .and_then(|f| self.joint_tables(&f));
        let mut rows = Vec::new();
        let mut vars = Vec::new();
        let mut geometry = Vec::new();
        for (i, (table, header)) in tables.clone().unwrap_or_default().into_iter().enumerate() {
            let path = format!("joint[{}]", i + 1);
            let joint = self.joint(
                i + 1,
                Table {
                    table,
                    path: &path,
                    at: header,
                },
            );
            match joint {
                Ok((row, v, g)) => {
                    rows.push(row);
                    vars.push(v);
                    geometry.push(g);
                }
                Err(e) => errors.push(e),
            }
        }
        match (name, convention, gravity, tables, base) {
            (Ok(name), Ok(convention), Ok(gravity), Ok(_), Ok(base)) if errors.is_empty() => {
                self.check_joint_variables(&vars)?;
                let parents = self.parents(&rows, &vars)?;
                let offsets: Vec<Expr> = rows.iter().map(|r| r.offset).collect();
                let mut robot = Robot::from_dh(&name, convention, gravity, rows);
                for (i, (joint, parent)) in robot.joints.iter_mut().zip(parents).enumerate() {
                    joint.parent = parent;
                    if let Some(g) = &geometry[i] {
                        (joint.before, joint.after) =
                            joint_frames(&g.origin, &g.axis_frame, joint.kind, offsets[i]);
                    }
                }
                robot.floating = base;
                Ok(robot)
            }
            (name, convention, gravity, tables, base) => {
                errors.extend(base.err());
                errors.extend(name.err());
                errors.extend(convention.err());
                errors.extend(gravity.err());
                errors.extend(tables.err());
                // A misspelt key already says what is missing.
                let suggested: Vec<String> = errors
                    .iter()
                    .filter_map(|e| match &e.kind {
                        ModelErrorKind::UnknownKey {
                            suggestion: Some(s),
                            ..
                        } => Some(s.clone()),
                        _ => None,
                    })
                    .collect();
                errors.retain(|e| {
                    !matches!(&e.kind, ModelErrorKind::MissingKey { key } if suggested.contains(key))
                });
                Err(ModelError::combine(errors).expect("at least one error"))
            }
        }
    }

    fn name(&self, top: Table<'_>) -> Result<String> {
        let name_field = self.required(top, "name")?;
        let name = self.string(&name_field)?;
        if name.trim().is_empty() {
            return Err(self.error(name_field.at, "name", "the robot name must not be empty"));
        }
        Ok(name.to_string())
    }

    fn convention(&self, top: Table<'_>) -> Result<Convention> {
        match top.get("convention") {
            None => Ok(Convention::Dh),
            Some(f) => match self.string(&f)? {
                "dh" => Ok(Convention::Dh),
                "mdh" => Ok(Convention::Mdh),
                other => Err(self.error(
                    f.at,
                    &f.path,
                    ModelErrorKind::UnknownChoice {
                        what: "convention",
                        found: other.to_string(),
                        expected: &["dh", "mdh"],
                    },
                )),
            },
        }
    }

    /// The `[[joint]]` tables (or an inline array of tables) with the offset of each one's header.
    fn joint_tables<'t>(&self, f: &Field<'t>) -> Result<Vec<(&'t dyn TableLike, usize)>> {
        let tables: Vec<(&dyn TableLike, usize)> = match f.item {
            Item::ArrayOfTables(aot) => aot
                .iter()
                .map(|t| (t as &dyn TableLike, start(t.span(), f.at)))
                .collect(),
            Item::Value(Value::Array(array)) => {
                let mut out = Vec::new();
                for (i, v) in array.iter().enumerate() {
                    let Value::InlineTable(t) = v else {
                        let msg = ModelErrorKind::WrongType {
                            expected: "a table".into(),
                            found: value_type(v).into(),
                        };
                        return Err(self.error(
                            start(v.span(), f.at),
                            &format!("joint[{}]", i + 1),
                            msg,
                        ));
                    };
                    out.push((t as &dyn TableLike, start(t.span(), f.at)));
                }
                out
            }
            _ => return Err(self.wrong_type(f, "an array of tables `[[joint]]`")),
        };
        if tables.is_empty() {
            return Err(self.error(f.at, &f.path, "the robot needs at least one joint"));
        }
        Ok(tables)
    }

    fn joint(
        &mut self,
        index: usize,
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
                    expected: &["revolute", "prismatic"],
                };
                return Err(self.error(kind_field.at, &kind_field.path, kind));
            }
        };
        let (variable, kind_name) = match kind {
            JointType::Revolute => ("theta", "revolute"),
            JointType::Prismatic => ("d", "prismatic"),
        };
        let geometric = self.geometric(t)?;
        if t.table.contains_key(variable) && geometric.is_none() {
            let msg =
                format!("`{variable}` is the joint variable of a {kind_name} joint; use `offset`");
            return Err(self.error(t.key_at(variable), &t.path(variable), msg));
        }
        let name_field = t.get("name");
        let name = match &name_field {
            None => None,
            Some(f) => {
                let name = self.string(f)?;
                self.check_joint_name(name, f)?;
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
                names: joint_variable_names(index, Some(n)),
                at: f.at,
                key: f.path,
                parent,
            },
            _ => JointVars {
                names: joint_variable_names(index, None),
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
    fn parents(&self, rows: &[DhRow], vars: &[JointVars]) -> Result<Vec<Option<usize>>> {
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

    fn check_joint_name(&self, name: &str, f: &Field<'_>) -> Result<()> {
        let mut chars = name.chars();
        let identifier = chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier {
            let msg = format!(
                "joint name `{name}` is not an identifier (letters, digits and `_`, not starting with a digit)"
            );
            return Err(self.error(f.at, &f.path, msg));
        }
        if RESERVED_NAMES.contains(&name) {
            return Err(self.error(
                f.at,
                &f.path,
                format!("`{name}` is a reserved name and cannot name a joint"),
            ));
        }
        Ok(())
    }

    /// The joint variables are distinct and no constant of the file uses one of them.
    fn check_joint_variables(&self, vars: &[JointVars]) -> Result<()> {
        let n = vars.len();
        let mut forbidden: Vec<String> = (1..=n)
            .flat_map(|i| joint_variable_names(i, None))
            .collect();
        for (i, v) in vars.iter().enumerate() {
            for name in &v.names {
                if let Some(j) = vars[..i].iter().position(|w| w.names.contains(name)) {
                    let msg = format!(
                        "joint variable `{name}` is already used by joint[{}]",
                        j + 1
                    );
                    return Err(self.error(v.at, &v.key, msg));
                }
            }
            forbidden.extend(v.names.iter().cloned());
        }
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

/// A `ModelError` at byte `offset` of `source`, with a 1-based line and column (in characters).
pub(crate) fn error_at(
    source: &str,
    file: &str,
    offset: usize,
    key: &str,
    kind: ModelErrorKind,
) -> ModelError {
    let (line, column) = line_column(source, offset);
    ModelError {
        file: file.to_string(),
        location: Some(Location {
            line,
            column,
            key: (!key.is_empty()).then(|| key.to_string()),
        }),
        kind,
        also: Vec::new(),
    }
}

pub(crate) fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let bytes = &source.as_bytes()[..offset.min(source.len())];
    let line_start = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let line = 1 + bytes.iter().filter(|&&b| b == b'\n').count();
    // Count characters, not bytes: skip UTF-8 continuation bytes.
    let column = 1 + bytes[line_start..]
        .iter()
        .filter(|&&b| b & 0xC0 != 0x80)
        .count();
    (line, column)
}
