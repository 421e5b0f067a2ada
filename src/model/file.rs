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
mod joint;
mod keys;
mod values;

pub(crate) use keys::{first_unknown_key, suggestion, unknown_key};
pub use values::float_rational;
use values::{start, value_type};

use super::geometry::joint_frames;
use super::keys::TOP as TOP_KEYS;
use super::{Convention, Location, ModelError, ModelErrorKind, Robot};
use crate::expr::Expr;
use crate::spatial::{Transform, M3};
use std::ops::Range;
use std::path::Path;
use toml_edit::{ImDocument, Item, TableLike, Value};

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
                let mut robot = Robot::from_dh(&name, convention, gravity, rows);
                for (i, (joint, parent)) in robot.joints.iter_mut().zip(parents).enumerate() {
                    joint.parent = parent;
                    if let Some(g) = &geometry[i] {
                        (joint.before, joint.after) = joint_frames(&g.origin, &g.axis_frame);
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
                Err(combined(errors))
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

/// The errors of a file as one, without a missing key's that a misspelt key already explains.
fn combined(mut errors: Vec<ModelError>) -> ModelError {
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
    errors.retain(
        |e| !matches!(&e.kind, ModelErrorKind::MissingKey { key } if suggested.contains(key)),
    );
    ModelError::combine(errors).expect("at least one error")
}
