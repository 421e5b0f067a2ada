//! denavit: exact symbolic kinematics and dynamics of robot arms from Denavit–Hartenberg tables.
//!
//! The front door is small: [`Robot::from_file`] (or [`Robot::from_toml_str`]),
//! [`Robot::dynamics`] → [`Model`], [`Model::evaluate`] → [`Numbers`], [`generate`] with
//! [`GenerateOptions`], and one [`Error`] with [`Error::location`].
//!
//! Data flows one way: a robot file → [`model`] → derivations ([`kinematics`], [`dynamics`]) →
//! expressions ([`expr`]) → printers. The command line ([`cli`], with the JSON printers) is behind
//! the `cli` feature (on by default); the proc macro and build scripts do without it.

mod api;
pub mod build;
#[cfg(feature = "cli")]
pub mod cli;
pub mod dynamics;
pub mod error;
pub mod expr;
pub mod force;
#[doc(hidden)]
pub mod fuzz;
pub mod generate;
pub mod identify;
pub mod intermediates;
pub mod kinematics;
pub mod linalg;
pub mod mobile;
pub mod model;
pub mod output;
#[cfg(feature = "cli")]
pub mod plot;
pub mod scalar;
pub mod spatial;
pub mod suggest;

pub use api::{generate, GenerateOptions, Model, Numbers};
pub use error::{Error, Location};
pub use model::Robot;
