//! What can stop a wheeled-robot derivation: a model name that is not built in, boundary data
//! that are not numbers, a law that does not close the loop, the plan's code that cannot be
//! formatted.

/// Why a mobile-robot model, plan or law could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MobileError {
    /// A model name that `what` (the flat plan, the linearising law, the models) does not have.
    #[error("unknown model `{model}`{}: expected one of {}", .what.map(|w| format!(" for {w}")).unwrap_or_default(), .expected.join(", "))]
    UnknownModel {
        model: String,
        what: Option<&'static str>,
        expected: &'static [&'static str],
    },
    #[error("t_f must be a positive number, not {0}")]
    FinalTime(f64),
    #[error("the boundary states and l must be finite numbers")]
    NotFinite,
    /// A symbol of the closed form without a value.
    #[error("no value for `{0}`")]
    Unbound(String),
    /// A linear system of the derivation is singular: the linearising law's input map, the
    /// flat plan's boundary system.
    #[error("the {0} is singular")]
    Singular(&'static str),
    /// The derived law fails its own check (a bug, not bad input).
    #[error("{0}")]
    LawCheck(String),
    /// The plan's generated code could not be formatted (a bug of the emitter).
    #[error(transparent)]
    Emit(#[from] denavit_codegen::Unparsable),
}
