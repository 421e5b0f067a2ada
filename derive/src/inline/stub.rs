//! The stand-in impl of a `#[robot]` definition with errors.

use proc_macro2::TokenStream;
use quote::quote;
use syn::ItemStruct;

/// The stand-in impl of a robot with errors: the generated functions' signatures, so that the
/// user's code that calls them compiles and only the robot's own errors are shown.
pub fn stub(item: &ItemStruct, dof: usize) -> TokenStream {
    if dof == 0 || !item.generics.params.is_empty() {
        return TokenStream::new();
    }
    let name = &item.ident;
    let n = proc_macro2::Literal::usize_unsuffixed(dof);
    let v = quote!(::nalgebra::SVector<f64, #n>);
    let m = quote!(::nalgebra::SMatrix<f64, #n, #n>);
    let never = quote!(::core::unreachable!("the #[robot] definition has errors"));
    quote! {
        #[allow(dead_code, unused_variables, clippy::all)]
        impl #name {
            pub const NQ: usize = #n;
            pub const NV: usize = #n;
            pub const DOF: usize = #n;
            pub fn mass_matrix(&self, q: &#v) -> #m { #never }
            pub fn coriolis_matrix(&self, q: &#v, qd: &#v) -> #m { #never }
            pub fn coriolis_vector(&self, q: &#v, qd: &#v) -> #v { #never }
            pub fn inverse_dynamics_derivatives(&self, q: &#v, qd: &#v, qdd: &#v) -> (#m, #m) { #never }
            pub fn forward_dynamics(&self, q: &#v, qd: &#v, tau: &#v) -> #v { #never }
            pub fn mass_matrix_inverse(&self, q: &#v) -> #m { #never }
            pub fn kinetic_energy(&self, q: &#v, qd: &#v) -> f64 { #never }
            pub fn potential_energy(&self, q: &#v) -> f64 { #never }
            pub fn gravity(&self, q: &#v) -> #v { #never }
            pub fn inverse_dynamics(&self, q: &#v, qd: &#v, qdd: &#v) -> #v { #never }
            pub fn end_effector_pose(&self, q: &#v) -> ::nalgebra::SMatrix<f64, 4, 4> { #never }
            pub fn jacobian(&self, q: &#v) -> ::nalgebra::SMatrix<f64, 6, #n> { #never }
            pub fn pd_gravity(&self, q: &#v, qd: &#v, q_des: &#v, kp: &#v, kd: &#v) -> #v { #never }
            #[allow(clippy::too_many_arguments)]
            pub fn computed_torque(&self, q: &#v, qd: &#v, q_des: &#v, qd_des: &#v, qdd_des: &#v, kp: &#v, kd: &#v) -> #v { #never }
            // The number of base parameters is not known without a model: the caller's types say it.
            pub fn regressor<const P: usize>(&self, q: &#v, qd: &#v, qdd: &#v) -> ::nalgebra::SMatrix<f64, #n, P> { #never }
            pub fn base_parameters<const P: usize>(&self) -> ::nalgebra::SVector<f64, P> { #never }
            pub fn regressor_slotine_li<const P: usize>(&self, q: &#v, qd: &#v, qd_r: &#v, qdd_r: &#v) -> ::nalgebra::SMatrix<f64, #n, P> { #never }
            pub fn kinetic_energy_regressor<const P: usize>(&self, q: &#v, qd: &#v) -> ::nalgebra::SVector<f64, P> { #never }
            pub fn potential_energy_regressor<const P: usize>(&self, q: &#v) -> ::nalgebra::SVector<f64, P> { #never }
            pub fn inverse_dynamics_base<const P: usize>(&self, pi: &::nalgebra::SVector<f64, P>, q: &#v, qd: &#v, qdd: &#v) -> #v { #never }
        }
    }
}
