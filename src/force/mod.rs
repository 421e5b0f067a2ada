//! Interaction control (the seed's Exercise 2): the natural and artificial constraints of the
//! textbook contact tasks with their selection matrices (`tasks.rs`), transfer functions over the
//! engine's expressions (`tf.rs`), and explicit and implicit force controllers designed from a
//! bandwidth, with the actual crossover and phase margin of the loop (`design.rs`).

pub mod design;
pub mod error;
pub mod tasks;
pub mod tf;

pub use error::ForceError;
