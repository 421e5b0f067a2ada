//! denavit: exact symbolic kinematics and dynamics of robot arms from Denavit–Hartenberg tables.
//!
//! Data flows one way: a robot file → [`model`] → derivations ([`kinematics`], [`dynamics`]) →
//! expressions ([`expr`]) → printers ([`output`]).

pub mod expr;
