//! Every generated function of the humanoid, built with debug info (see Cargo.toml).
#![allow(dead_code, clippy::all)]

mod humanoid {
    include!(env!("DENAVIT_BIG_FILE"));
}

use humanoid::Humanoid30 as H;
use nalgebra::SVector;

pub fn touch(q: &SVector<f64, 37>, v: &SVector<f64, 36>) -> f64 {
    let r = H;
    r.regressor(q, v, v)[(0, 0)]
        + r.inverse_dynamics(q, v, v)[0]
        + r.mass_matrix(q)[(0, 0)]
        + r.coriolis_vector(q, v)[0]
        + r.gravity(q)[0]
        + r.centroidal_momentum_matrix(q)[(0, 0)]
        + r.center_of_mass_jacobian(q)[(0, 0)]
        + r.forward_dynamics(q, v, v)[0]
}
