//! The errors of identification: a measured-data file's mistakes, located by row and column
//! ([`DataError`]), and what can stop a fit or an excitation search ([`IdentifyError`]).

use crate::dynamics::base::BaseParameterError;
use crate::expr::Unbound;

/// A mistake in a measured-data file: the file, the 1-based row and column where there is one,
/// and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}{}: {kind}", row.map(|r| format!(", row {r}")).unwrap_or_default(), column_text(column))]
pub struct DataError {
    pub file: String,
    pub row: Option<usize>,
    /// The column's number and, where the message names it, its header.
    pub column: Option<(usize, Option<String>)>,
    pub kind: DataErrorKind,
}

fn column_text(column: &Option<(usize, Option<String>)>) -> String {
    match column {
        None => String::new(),
        Some((c, None)) => format!(", column {c}"),
        Some((c, Some(name))) => format!(", column {c} (`{name}`)"),
    }
}

/// What is wrong in a measured-data file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DataErrorKind {
    #[error("empty file (expected a header row)")]
    Empty,
    #[error("`{0}` is a second column of that name")]
    DuplicateColumn(String),
    #[error("no `t` column (the header is {0})")]
    NoTime(String),
    /// A joint's position or torque column, by its numbered name and the joint's own.
    #[error("no `{numbered}`{} column (joint {joint}'s {what})", .named.as_ref().map(|n| format!(" or `{n}`")).unwrap_or_default())]
    MissingColumn {
        numbered: String,
        named: Option<String>,
        joint: usize,
        what: &'static str,
    },
    #[error("`{0}` columns for some joints only: give all or none")]
    SomeRatesOnly(&'static str),
    #[error("{found} values but the header has {expected} columns")]
    WrongWidth { found: usize, expected: usize },
    #[error("`{0}` is not a finite number")]
    NotANumber(String),
    #[error("time {time} does not increase (the row before has {before})")]
    TimeNotIncreasing { time: f64, before: f64 },
    #[error("no data rows after the header (row {0})")]
    NoRows(usize),
    #[error("{samples} samples are too few to estimate the rates (at least {needed})")]
    TooFewToEstimate { samples: usize, needed: usize },
}

/// Why a fit or an excitation search could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    #[error(transparent)]
    Data(Box<DataError>),
    /// A symbol of the robot (a length, an inertial value) without a value.
    #[error(transparent)]
    Unbound(#[from] Unbound),
    #[error("base parameters: {0}")]
    BaseParameters(#[from] BaseParameterError),
    #[error("no samples")]
    NoSamples,
    #[error("{samples} samples of {joints} joints give {equations} equations for {parameters} base parameters: at least {needed} samples are needed")]
    TooFewSamples {
        samples: usize,
        joints: usize,
        equations: usize,
        parameters: usize,
        needed: usize,
    },
    #[error("the data do not excite every base parameter (condition number of the stacked regressor {condition_number:.3e}): use a richer trajectory")]
    NotExcited { condition_number: f64 },
    /// The least-squares solve failed (nalgebra's message).
    #[error("least squares: {0}")]
    Solve(&'static str),
    /// The robot file the identified values are written into.
    #[error("{file}: {reason}")]
    RobotFile { file: String, reason: String },
}

impl From<DataError> for IdentifyError {
    fn from(e: DataError) -> Self {
        IdentifyError::Data(Box::new(e))
    }
}
