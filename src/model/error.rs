//! The error for a bad robot description, as data: the file, the location (line, column, key)
//! and the kind of mistake with its values. The message is made from the kind when it is shown;
//! no code reads it back.

use crate::expr::{excerpt, ParseError};
use std::fmt;

/// Where in a file: 1-based line and column (in characters), and the key path concerned, such
/// as `joint[2].alpha` (`None` when the error is not about one key: a TOML syntax error).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub line: usize,
    pub column: usize,
    pub key: Option<String>,
}

/// What is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModelErrorKind {
    /// The file could not be read (the operating system's reason).
    Unreadable {
        reason: String,
    },
    /// Not TOML at all (the TOML parser's reason).
    NotToml {
        reason: String,
    },
    /// Not XML at all (the XML parser's reason): a URDF file.
    NotXml {
        reason: String,
    },
    /// A URDF joint's `parent` or `child` that names no link.
    UnknownLink {
        name: String,
        suggestion: Option<String>,
    },
    /// Something of the format that denavit does not read yet (a `planar` joint, say).
    Unsupported {
        what: String,
    },
    UnknownKey {
        key: String,
        suggestion: Option<String>,
    },
    MissingKey {
        key: String,
    },
    WrongType {
        expected: String,
        found: String,
    },
    /// An expression string that does not parse.
    Expression {
        text: String,
        error: ParseError,
    },
    /// A number written that is not finite (`inf`, `nan`).
    NotFinite {
        text: String,
    },
    /// A value that is not one of the allowed words (a convention, a joint type).
    UnknownChoice {
        what: &'static str,
        found: String,
        expected: &'static [&'static str],
    },
    /// A mass, an inertia's diagonal entry or a rotor inertia below zero.
    Negative {
        what: String,
    },
    /// A numeric inertia tensor with a negative eigenvalue.
    InertiaNotSemidefinite,
    /// An inertia written as an array whose entry (`row`, `column`, 1-based, above the diagonal)
    /// is not its mirror's.
    InertiaNotSymmetric {
        row: usize,
        column: usize,
        upper: String,
        lower: String,
    },
    /// A `parent` that names no earlier joint.
    UnknownJoint {
        name: String,
        suggestion: Option<String>,
    },
    /// A `parent` that names a joint written after this one (1-based `joint`).
    ParentNotBefore {
        name: String,
        joint: usize,
    },
    /// A joint variable written in a constant of the model.
    JointVariableInConstants {
        name: String,
    },
    /// A joint variable that an earlier joint (1-based `joint`) already has.
    JointVariableReused {
        name: String,
        joint: usize,
    },
    /// A joint's own variable written as a constant (`theta` of a revolute joint).
    OwnVariableWritten {
        key: &'static str,
        joint: &'static str,
    },
    /// A joint name that is not an identifier.
    NotAnIdentifier {
        name: String,
    },
    /// A joint name that the expression grammar reserves (`pi`, `sin`, …).
    ReservedName {
        name: String,
    },
    /// Any other rule of the format, said in words.
    Invalid {
        reason: String,
    },
}

impl From<String> for ModelErrorKind {
    fn from(reason: String) -> Self {
        ModelErrorKind::Invalid { reason }
    }
}

impl From<&str> for ModelErrorKind {
    fn from(reason: &str) -> Self {
        ModelErrorKind::Invalid {
            reason: reason.to_string(),
        }
    }
}

fn did_you_mean(suggestion: &Option<String>) -> String {
    crate::suggest::hint(suggestion.as_deref())
}

/// `a`, `` `a` or `b` ``, `` `a`, `b` or `c` ``.
fn one_of(words: &[&str]) -> String {
    let words: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    let (last, rest) = words.split_last().expect("a choice");
    if rest.is_empty() {
        last.clone()
    } else {
        format!("{} or {last}", rest.join(", "))
    }
}

impl fmt::Display for ModelErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ModelErrorKind::*;
        match self {
            Unreadable { reason } => write!(f, "cannot read the file: {reason}"),
            NotToml { reason } => write!(f, "not a valid TOML file: {reason}"),
            NotXml { reason } => write!(f, "not a valid XML file: {reason}"),
            UnknownLink { name, suggestion } => {
                write!(f, "no link is named `{name}`{}", did_you_mean(suggestion))
            }
            Unsupported { what } => write!(f, "{what} is not supported"),
            UnknownKey { key, suggestion } => {
                write!(f, "unknown key `{key}`{}", did_you_mean(suggestion))
            }
            MissingKey { key } => write!(f, "missing required key `{key}`"),
            WrongType { expected, found } => {
                write!(f, "wrong type: expected {expected}, found {found}")
            }
            Expression { text, error } => f.write_str(&error.describe(text)),
            NotFinite { text } => write!(f, "`{}` is not a finite number", excerpt(text)),
            UnknownChoice {
                what,
                found,
                expected,
            } => write!(
                f,
                "unknown {what} `{}`; expected {}",
                excerpt(found),
                one_of(expected)
            ),
            Negative { what } => write!(f, "negative {what}"),
            InertiaNotSemidefinite => f.write_str("inertia is not positive semidefinite"),
            InertiaNotSymmetric {
                row,
                column,
                upper,
                lower,
            } => write!(
                f,
                "inertia is not symmetric: [{row}][{column}] = {upper} but [{column}][{row}] = {lower}"
            ),
            UnknownJoint { name, suggestion } => write!(
                f,
                "no earlier joint is named `{name}`{}",
                did_you_mean(suggestion)
            ),
            ParentNotBefore { name, joint } => write!(
                f,
                "`{name}` is joint[{joint}], not before this one: a parent comes before its children"
            ),
            JointVariableInConstants { name } => write!(
                f,
                "`{name}` is a joint variable and cannot appear in the robot's constants"
            ),
            JointVariableReused { name, joint } => {
                write!(f, "joint variable `{name}` is already used by joint {joint}")
            }
            OwnVariableWritten { key, joint } => {
                write!(f, "`{key}` is the joint variable of a {joint} joint; use `offset`")
            }
            NotAnIdentifier { name } => write!(
                f,
                "joint name `{name}` is not an identifier (letters, digits and `_`, not starting with a digit)"
            ),
            ReservedName { name } => {
                write!(f, "`{name}` is a reserved name and cannot name a joint")
            }
            Invalid { reason } => f.write_str(reason),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    pub file: String,
    /// `None` when the error concerns the whole file (it could not be read).
    pub location: Option<Location>,
    pub kind: ModelErrorKind,
    /// The file's other errors, in source order (each joint table and top-level key is checked
    /// even when an earlier one is wrong).
    pub also: Vec<ModelError>,
}

impl ModelError {
    /// An error about the whole file.
    pub fn whole_file(file: &str, kind: ModelErrorKind) -> Self {
        ModelError {
            file: file.to_string(),
            location: None,
            kind,
            also: Vec::new(),
        }
    }

    /// The first of several errors (sorted by position), carrying the others.
    pub fn combine(mut errors: Vec<ModelError>) -> Option<ModelError> {
        errors.sort_by_key(|e| (e.line(), e.column()));
        let mut it = errors.into_iter();
        let mut first = it.next()?;
        first.also.extend(it);
        Some(first)
    }

    /// 1-based; 0 when the error concerns the whole file.
    pub fn line(&self) -> usize {
        self.location.as_ref().map_or(0, |l| l.line)
    }
    /// 1-based; 0 when the error concerns the whole file.
    pub fn column(&self) -> usize {
        self.location.as_ref().map_or(0, |l| l.column)
    }
    /// The key path, or "" when no key is concerned.
    pub fn key(&self) -> &str {
        self.location
            .as_ref()
            .and_then(|l| l.key.as_deref())
            .unwrap_or("")
    }
    /// What is wrong, in words (without the location).
    pub fn message(&self) -> String {
        self.kind.to_string()
    }

    fn fmt_one(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            None => write!(f, "{}: {}", self.file, self.kind),
            Some(Location {
                line,
                column,
                key: None,
            }) => write!(f, "{}:{line}:{column}: {}", self.file, self.kind),
            Some(Location {
                line,
                column,
                key: Some(key),
            }) => write!(f, "{}:{line}:{column}: `{key}`: {}", self.file, self.kind),
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_one(f)?;
        for e in &self.also {
            writeln!(f)?;
            e.fmt_one(f)?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}
