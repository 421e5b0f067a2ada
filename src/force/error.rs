//! What can stop an interaction-control derivation: a task's axes, a design's numbers, a
//! transfer function that is not numeric where a number is needed.

/// Why a task's constraints or a force controller could not be derived.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ForceError {
    #[error("unknown axis `{0}`: expected x, y or z")]
    UnknownAxis(String),
    /// A crank whose axis and arm are the same direction.
    #[error("the crank's axis and arm are both along {0}: give two different axes")]
    CrankAxes(&'static str),
    /// A design number that must be positive (the bandwidth, the zero ratio).
    #[error("{what} must be a positive number{unit}, not {value}")]
    NotPositive {
        what: &'static str,
        unit: &'static str,
        value: f64,
    },
    #[error("`{0}` is not a finite number")]
    NotFinite(f64),
    /// A transfer function's coefficient with a symbol, where a number is needed.
    #[error("the coefficient has a symbol: `{0}`")]
    Symbolic(String),
    /// The designed loop does not behave as designed (a bug, not bad input).
    #[error("{0}")]
    Design(&'static str),
}
