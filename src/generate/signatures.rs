//! The generated impl's public methods, declared once: each one's name, arguments (by name: `q`
//! has the robot's NQ entries, `pi` its P base parameters, every other argument NV) and what it
//! returns. The table of generated functions (`fixed/functions.rs`, `floating.rs`) and the
//! methods written around it (`methods.rs`) take their arguments from here, and the inline
//! macro's stand-in impl for a robot with errors is written from it ([`stand_in`]). The leaf
//! frames' `link_pose` and `link_jacobian` take the robot's own enum of frames and are not here.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// What a method returns, for NV velocities and P base parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Returns {
    /// An NV-vector.
    Vector,
    /// An NV × NV matrix.
    Matrix,
    /// Two NV × NV matrices.
    Pair,
    Scalar,
    /// The 4 × 4 homogeneous transform.
    Pose,
    /// 6 × NV.
    Jacobian,
    /// A P-vector.
    BaseVector,
    /// NV × P.
    BaseMatrix,
    /// A 3 × 1 matrix (a point).
    Point,
    /// 3 × NV.
    PointJacobian,
}

/// One public method.
pub(crate) struct Method {
    pub(crate) name: &'static str,
    pub(crate) args: &'static [&'static str],
    pub(crate) returns: Returns,
}

const fn method(name: &'static str, args: &'static [&'static str], returns: Returns) -> Method {
    Method {
        name,
        args,
        returns,
    }
}

use Returns::*;

/// Every public method of a fixed-base robot's impl (a floating one has those of them that make
/// sense for it, with the same arguments).
pub(crate) const METHODS: &[Method] = &[
    method("mass_matrix", &["q"], Matrix),
    method("coriolis_matrix", &["q", "qd"], Matrix),
    method("coriolis_vector", &["q", "qd"], Vector),
    method("inverse_dynamics_derivatives", &["q", "qd", "qdd"], Pair),
    method("forward_dynamics", &["q", "qd", "tau"], Vector),
    method("mass_matrix_inverse", &["q"], Matrix),
    method("kinetic_energy", &["q", "qd"], Scalar),
    method("potential_energy", &["q"], Scalar),
    method("gravity", &["q"], Vector),
    method("inverse_dynamics", &["q", "qd", "qdd"], Vector),
    method("end_effector_pose", &["q"], Pose),
    method("jacobian", &["q"], Jacobian),
    method("pd_gravity", &["q", "qd", "q_des", "kp", "kd"], Vector),
    method(
        "computed_torque",
        &["q", "qd", "q_des", "qd_des", "qdd_des", "kp", "kd"],
        Vector,
    ),
    method("regressor", &["q", "qd", "qdd"], BaseMatrix),
    method("base_parameters", &[], BaseVector),
    method(
        "regressor_slotine_li",
        &["q", "qd", "qd_r", "qdd_r"],
        BaseMatrix,
    ),
    method("kinetic_energy_regressor", &["q", "qd"], BaseVector),
    method("potential_energy_regressor", &["q"], BaseVector),
    method("inverse_dynamics_base", &["pi", "q", "qd", "qdd"], Vector),
];

/// The public methods of a floating-base robot's impl that a fixed one does not have (their
/// arguments are what the table reads; what they return is the generated file's).
pub(crate) const FLOATING: &[Method] = &[
    method("center_of_mass", &["q"], Point),
    method("center_of_mass_jacobian", &["q"], PointJacobian),
    method("centroidal_momentum_matrix", &["q"], Jacobian),
];

impl Method {
    /// Whether its types need the number of base parameters.
    fn uses_base_parameters(&self) -> bool {
        self.args.contains(&"pi") || matches!(self.returns, BaseVector | BaseMatrix)
    }
}

fn declared(name: &str) -> &'static Method {
    METHODS
        .iter()
        .chain(FLOATING)
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("`{name}` is not a declared public method"))
}

/// The arguments of public method `name`.
pub(crate) fn args(name: &str) -> Vec<&'static str> {
    declared(name).args.to_vec()
}

/// The types a signature is written in: NV and NQ, and P as a number or (the stand-in) as the
/// const generic `P`.
struct Sizes {
    nv: TokenStream,
    nq: TokenStream,
    p: TokenStream,
}

impl Sizes {
    fn vector(n: &TokenStream) -> TokenStream {
        quote!(::nalgebra::SVector<f64, #n>)
    }

    fn argument(&self, name: &str) -> TokenStream {
        let id = Ident::new(name, Span::call_site());
        let ty = match name {
            "q" => Self::vector(&self.nq),
            "pi" => Self::vector(&self.p),
            _ => Self::vector(&self.nv),
        };
        quote!(#id: &#ty)
    }

    fn output(&self, returns: Returns) -> TokenStream {
        let (nv, p) = (&self.nv, &self.p);
        let matrix = quote!(::nalgebra::SMatrix<f64, #nv, #nv>);
        match returns {
            Vector => Self::vector(nv),
            Matrix => matrix,
            Pair => quote!((#matrix, #matrix)),
            Scalar => quote!(f64),
            Pose => quote!(::nalgebra::SMatrix<f64, 4, 4>),
            Jacobian => quote!(::nalgebra::SMatrix<f64, 6, #nv>),
            BaseVector => Self::vector(p),
            BaseMatrix => quote!(::nalgebra::SMatrix<f64, #nv, #p>),
            Point => quote!(::nalgebra::SMatrix<f64, 3, 1>),
            PointJacobian => quote!(::nalgebra::SMatrix<f64, 3, #nv>),
        }
    }

    /// `pub fn name(&self, …) -> …`, with `generics` after the name, and clippy's
    /// `too_many_arguments` allowed where `&self` and the arguments are more than its 7.
    fn signature(&self, m: &Method, generics: TokenStream) -> TokenStream {
        let name = Ident::new(m.name, Span::call_site());
        let args = m.args.iter().map(|a| self.argument(a));
        let output = self.output(m.returns);
        let allow = (m.args.len() + 1 > 7).then(|| quote!(#[allow(clippy::too_many_arguments)]));
        quote!(#allow pub fn #name #generics(&self, #(#args),*) -> #output)
    }
}

/// `pub fn name(&self, …) -> …` of a method written around the generated functions, for `nv`
/// velocities and `nq` coordinates (one without the base parameters).
pub(crate) fn signature(name: &str, nv: usize, nq: usize) -> TokenStream {
    let m = declared(name);
    let (nv, nq) = (Literal::usize_unsuffixed(nv), Literal::usize_unsuffixed(nq));
    let sizes = Sizes {
        nv: quote!(#nv),
        nq: quote!(#nq),
        p: quote!(P),
    };
    assert!(
        !m.uses_base_parameters(),
        "`{name}` needs the number of base parameters"
    );
    sizes.signature(m, TokenStream::new())
}

/// Every declared method of a fixed-base robot of `dof` joints with the body `body`: the inline
/// macro's stand-in impl. The number of base parameters is not known without a model: the
/// methods that need it take it as a const generic `P`, which the caller's types give.
pub fn stand_in(dof: usize, body: &TokenStream) -> TokenStream {
    let n = Literal::usize_unsuffixed(dof);
    let sizes = Sizes {
        nv: quote!(#n),
        nq: quote!(#n),
        p: quote!(P),
    };
    let methods = METHODS.iter().map(|m| {
        let generics = if m.uses_base_parameters() {
            quote!(<const P: usize>)
        } else {
            TokenStream::new()
        };
        let sig = sizes.signature(m, generics);
        quote!(#sig { #body })
    });
    quote!(#(#methods)*)
}
