//! denavit: exact symbolic kinematics and dynamics of robot arms from Denavit–Hartenberg tables.
//!
//! Data flows one way: a robot file → [`model`] → derivations ([`kinematics`], [`dynamics`]) →
//! expressions ([`expr`]) → printers.

pub mod build;
pub mod chain;
pub mod cli;
pub mod dependencies;
pub mod dynamics;
pub mod expr;
pub mod force;
pub mod generate;
pub mod kinematics;
pub mod linalg;
pub mod mobile;
pub mod model;
pub mod modular;
pub mod named;
pub mod output;
pub mod scalar;
pub mod spatial;
pub mod suggest;
