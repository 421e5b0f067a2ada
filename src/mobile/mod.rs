//! Wheeled robots (the seed's Exercises 3 and 4). So far: the wheel–ground force models.

pub mod tire;
