//! The methods of a robot's generated impl written around its generated functions (the
//! emitter computes none of them): the leaf frames' `link_pose` and `link_jacobian` and their enum,
//! `forward_dynamics` and `mass_matrix_inverse` by the tree's LᵀDL, the energies,
//! `inverse_dynamics_derivatives` split in two, and the control laws `pd_gravity` and
//! `computed_torque`.

mod frames;

use super::signatures::signature;
use denavit_codegen::RobotCode;
use frames::{link_tokens, ltdl_tokens};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn vector_type(n: usize) -> TokenStream {
    let n = lit(n);
    quote!(::nalgebra::SVector<f64, #n>)
}

/// Puts the robot's items (the frames' enum) and methods into `code`, for the leaf frames `links`
/// (in the order of the generated `__link_pose_{k}`) and the tree `parents` (each coordinate's
/// parent, the sparsity of B).
pub(super) fn attach(code: &mut RobotCode, links: &[String], parents: &[Option<usize>]) {
    let (items, methods) = robot_methods(code, links, parents);
    code.items = items;
    code.methods = methods;
}

fn robot_methods(
    code: &RobotCode,
    links: &[String],
    parents: &[Option<usize>],
) -> (TokenStream, TokenStream) {
    let n = code.dof;
    let v = vector_type(n);
    let qv = vector_type(code.nq);
    let m = {
        let nl = lit(n);
        quote!(::nalgebra::SMatrix<f64, #nl, #nl>)
    };
    let ltdl = ltdl_tokens(parents, &v, &m);
    let (link_enum, link_methods) = link_tokens(code, links, &qv);
    let energies = energies(code);
    let derivatives = derivatives(code);
    let forward = forward_dynamics(code, &m);
    let control = control_laws(code);
    let methods = quote! {
    #ltdl

    #link_methods

    #energies

    #derivatives

    #forward

    #control
    };
    (link_enum, methods)
}

fn has(code: &RobotCode, name: &str) -> bool {
    code.functions.iter().any(|f| f.name == name)
}

/// `kinetic_energy` and `potential_energy`, where the private energies are generated.
fn energies(code: &RobotCode) -> TokenStream {
    if !(has(code, "__kinetic_energy") && has(code, "__potential_energy")) {
        return quote!();
    }
    let kinetic = signature("kinetic_energy", code.dof, code.nq);
    let potential = signature("potential_energy", code.dof, code.nq);
    quote! {
        /// The kinetic energy T(q, q̇) = ½ q̇ᵀB(q)q̇ (the rotors' reflected inertia included, as in B).
        #kinetic {
            self.__kinetic_energy(q, qd)[0]
        }

        /// The potential energy U(q) = −Σ_i m_i g₀ᵀ p_ci of gravity (zero with every centre of mass
        /// at the base frame's origin), so that g(q) = ∂U/∂q.
        #potential {
            self.__potential_energy(q)[0]
        }
    }
}

/// `inverse_dynamics_derivatives`, where the private one is generated.
fn derivatives(code: &RobotCode) -> TokenStream {
    if !has(code, "__inverse_dynamics_derivatives") {
        return quote!();
    }
    let sig = signature("inverse_dynamics_derivatives", code.dof, code.nq);
    // With more coordinates than velocities (a floating base), ∂τ/∂q is taken in the tangent space.
    let tangent = if code.nq == code.dof {
        quote!()
    } else {
        quote! {
            ///
            /// With the floating base, q has NQ = NV + 1 entries and ∂τ/∂q is taken in the tangent
            /// space, NV columns: the derivative along δ of τ at q ⊕ δ (the base pose times exp(δ),
            /// δ's translation then rotation in base axes), as Pinocchio's `computeRNEADerivatives`;
            /// τ does not depend on the base's position, so its three columns are zero.
        }
    };
    quote! {
        /// The derivatives of the inverse dynamics at (q, q̇, q̈): (∂τ/∂q, ∂τ/∂q̇), each n × n, entry
        /// (i, k) = ∂τ_i/∂q_k (the derivative with respect to q̈ is B(q)); Coulomb friction's
        /// sgn(q̇) counts as constant.
        #tangent
        #sig {
            self.__inverse_dynamics_derivatives(q, qd, qdd)
        }
    }
}

/// `forward_dynamics` and `mass_matrix_inverse` by the tree's LᵀDL (`n` velocities).
fn forward_dynamics(code: &RobotCode, m: &TokenStream) -> TokenStream {
    let nl = lit(code.dof);
    let forward = signature("forward_dynamics", code.dof, code.nq);
    let inverse = signature("mass_matrix_inverse", code.dof, code.nq);
    quote! {
    /// The forward dynamics q̈ = B(q)⁻¹(τ − C(q, q̇)q̇ − g(q) − friction): B and the bias (Newton–Euler
    /// with q̈ = 0) in one pass, then B factorised as LᵀDL along the tree (Featherstone, ch. 6: no
    /// fill-in between branches) and solved.
    #forward {
        let (mut h, bias) = self.__mass_matrix_and_bias(q, qd);
        let mut x = tau - bias;
        Self::__ltdl(&mut h);
        Self::__ltdl_solve(&h, &mut x);
        x
    }

    /// The inverse of the inertia matrix, B(q)⁻¹ (from its LᵀDL factors).
    #inverse {
        let mut h = self.mass_matrix(q);
        Self::__ltdl(&mut h);
        let mut inv = <#m>::identity();
        for c in 0..#nl {
            let mut x = inv.column(c).into_owned();
            Self::__ltdl_solve(&h, &mut x);
            inv.set_column(c, &x);
        }
        inv
    }
    }
}

/// The control laws `pd_gravity` and `computed_torque`; they subtract q from q_des, so only for
/// robots whose q and q̇ have the same length.
fn control_laws(code: &RobotCode) -> TokenStream {
    if code.nq != code.dof {
        return quote!();
    }
    let pd = signature("pd_gravity", code.dof, code.nq);
    let computed = signature("computed_torque", code.dof, code.nq);
    quote! {
        /// The PD control law with gravity compensation (the seed's Exercise 1.4):
        /// τ = K_P(q_d − q) − K_D q̇ + g(q), with diagonal gains kp and kd.
        #pd {
            kp.component_mul(&(q_des - q)) - kd.component_mul(qd) + self.gravity(q)
        }

        /// Computed torque (inverse dynamics control): τ = B(q)v + C(q, q̇)q̇ + g(q) (+ friction)
        /// with v = q̈_d + K_D(q̇_d − q̇) + K_P(q_d − q).
        #computed {
            let v = qdd_des + kd.component_mul(&(qd_des - qd)) + kp.component_mul(&(q_des - q));
            self.inverse_dynamics(q, qd, &v)
        }
    }
}
