//! Wheeled robots (the seed's Exercises 3 and 4): Pfaffian constraints and their accessibility
//! analysis, the built-in wheel, unicycle, bicycle and car models and the constraint file, and the
//! wheel–ground force models.

pub mod constraints;
pub mod error;
pub mod file;
pub mod flat;
pub mod flat_code;
pub mod linearize;
pub mod models;
pub mod plan;
pub mod tire;

pub use error::MobileError;
