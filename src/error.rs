//! The library's one error type, [`Error`]: an enum of kinds, each carrying its data. Errors
//! that come from a file carry their [`Location`] (`error.location()`); the command line and the
//! proc macro turn an error into a message, and no code recognises an error by its text.

pub use crate::model::{Location, ModelError, ModelErrorKind};

/// Everything that can go wrong between a robot description and its model or code.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A robot description with mistakes: the first (by position) and, in `also`, the others.
    #[error(transparent)]
    Model(Box<ModelError>),
    /// A state vector of the wrong length.
    #[error("{what} has {found} values but the robot has {expected} joints")]
    WrongLength {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// A value given for a name that is not a symbol of the robot.
    #[error("`{symbol}` is not a symbol of the robot (its symbols: {})", .known.join(", "))]
    UnknownSymbol { symbol: String, known: Vec<String> },
    /// Symbols of the robot left without a value.
    #[error("symbols without a value: {}", .symbols.join(", "))]
    MissingValues { symbols: Vec<String> },
    /// A value that is not a finite number (NaN or infinity) given for a state or a symbol.
    #[error("{what} is not a finite number: {value}")]
    NotFinite { what: String, value: f64 },
    /// The base parameters could not be found (the error says which step failed).
    #[error("base parameters: {0}")]
    BaseParameters(#[from] crate::dynamics::base::BaseParameterError),
    /// A generated file could not be written.
    #[error("{path}: cannot write: {reason}")]
    Write { path: String, reason: String },
    /// A build script's generator without an output path, outside a build script.
    #[error("OUT_DIR is not set: call compile() from build.rs or give out()")]
    NoOutputDirectory,
    /// What is not built for a robot on a floating base yet (identification, excitation).
    #[error("{what} is not available for a robot with a floating base yet")]
    FloatingBase { what: &'static str },
    /// The code generator refused the model.
    #[error("code generation: {0}")]
    Generation(#[from] crate::generate::GenerateError),
}

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        Error::Model(Box::new(e))
    }
}

impl Error {
    /// Where in the file the error is, for an error that comes from a file (`None` otherwise,
    /// and for a file that could not be read at all).
    pub fn location(&self) -> Option<&Location> {
        match self {
            Error::Model(e) => e.location.as_ref(),
            _ => None,
        }
    }
}
