//! The parts of a robot's generated impl built from its tree rather than from an expression
//! graph: the enum of leaf-body frames with `link_pose` and `link_jacobian`, and the straight-line
//! LᵀDL factorisation and solve of a matrix with the tree's sparsity.

use super::lit;
use denavit_codegen::{camel_case, RobotCode};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// `pub enum {Struct}Link` of the leaf bodies' frames, and `link_pose` and `link_jacobian`
/// dispatching to each frame's generated functions.
pub(super) fn link_tokens(
    code: &RobotCode,
    links: &[String],
    qv: &TokenStream,
) -> (TokenStream, TokenStream) {
    let enum_name = format_ident!("{}Link", code.struct_name);
    let mut variants: Vec<Ident> = Vec::new();
    for l in links {
        let mut id = camel_case(l, "L");
        while variants.iter().any(|v| *v == id) {
            id.push('_');
        }
        variants.push(format_ident!("{}", id));
    }
    let docs: Vec<String> = links.iter().map(|l| format!(" The frame `{l}`.")).collect();
    let names = links;
    let k = lit(links.len());
    let n = lit(code.dof);
    let poses: Vec<Ident> = (0..links.len())
        .map(|i| format_ident!("__link_pose_{}", i))
        .collect();
    let jacobians: Vec<Ident> = (0..links.len())
        .map(|i| format_ident!("__link_jacobian_{}", i))
        .collect();
    let enum_doc = format!(
        " The frames on the leaf bodies of [`{}`] (end effectors, fingertips), for `link_pose` and
 `link_jacobian`.",
        code.struct_name
    );
    let def = quote! {
        #[doc = #enum_doc]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[allow(dead_code)]
        pub enum #enum_name {
            #( #[doc = #docs] #variants ),*
        }
        #[allow(dead_code)]
        impl #enum_name {
            /// Every frame, in the order of the robot's joints.
            pub const ALL: [Self; #k] = [#(Self::#variants),*];
            /// The frame's name, as the robot file writes it.
            pub fn name(self) -> &'static str {
                match self { #(Self::#variants => #names),* }
            }
        }
    };
    let frame = if code.nq == code.dof { "base" } else { "world" };
    let pose_doc = format!(
        " The pose of a leaf body's frame: the homogeneous transform {frame}_from_frame (4 × 4)."
    );
    let jacobian_doc = [
        " The geometric Jacobian of a leaf body's frame (its origin's velocity and the body's"
            .to_string(),
        format!(" angular velocity) in the {frame} frame, 6 × n, rows [linear; angular]."),
    ];
    let methods = quote! {
        #[doc = #pose_doc]
        pub fn link_pose(&self, q: &#qv, link: #enum_name) -> ::nalgebra::SMatrix<f64, 4, 4> {
            match link { #(#enum_name::#variants => self.#poses(q)),* }
        }
        #(#[doc = #jacobian_doc])*
        pub fn link_jacobian(&self, q: &#qv, link: #enum_name) -> ::nalgebra::SMatrix<f64, 6, #n> {
            match link { #(#enum_name::#variants => self.#jacobians(q)),* }
        }
    };
    (def, methods)
}

/// The LᵀDL factorisation of a matrix with the sparsity of a tree (`parents`), in place (D⁻¹ on
/// the diagonal, L below it, the upper triangle left as it was), and the solve of H x = b with
/// its factors: straight-line code, one statement per non-zero (Featherstone, Tables 6.3, 6.4).
/// The divisions are a chain down the tree, so the code keeps that chain short: D⁻¹ is kept (the
/// solve multiplies), a diagonal entry takes H_ki² D_k⁻¹ in one fused multiply-add after D_k⁻¹
/// (H_ki² formed before it), and the forward substitution subtracts the ancestors from the root
/// down, so that the newest term comes last. Every update is one `Self::__fma` (rustc does not
/// fuse `h -= a * b` itself: two instructions and 6 cycles instead of one and 4).
pub(super) fn ltdl_tokens(
    parents: &[Option<usize>],
    v: &TokenStream,
    m: &TokenStream,
) -> TokenStream {
    let ancestors = |i: usize| std::iter::successors(parents[i], |&j| parents[j]);
    let mut factor = Vec::new();
    for k in (0..parents.len()).rev() {
        let kk = lit(k);
        factor.push(quote!(let d = 1.0 / h[(#kk, #kk)];));
        factor.push(quote!(h[(#kk, #kk)] = d;));
        for i in ancestors(k) {
            let il = lit(i);
            factor.push(quote!(h[(#il, #il)] = Self::__fma(-(h[(#kk, #il)] * h[(#kk, #il)]), d, h[(#il, #il)]);));
            factor.push(quote!(let a = h[(#kk, #il)] * d;));
            for j in ancestors(i) {
                let jl = lit(j);
                factor.push(quote!(h[(#il, #jl)] = Self::__fma(-a, h[(#kk, #jl)], h[(#il, #jl)]);));
            }
            factor.push(quote!(h[(#kk, #il)] = a;));
        }
    }
    let mut solve = Vec::new();
    for i in (0..parents.len()).rev() {
        let il = lit(i);
        for j in ancestors(i) {
            let jl = lit(j);
            solve.push(quote!(x[#jl] = Self::__fma(-h[(#il, #jl)], x[#il], x[#jl]);));
        }
    }
    for i in 0..parents.len() {
        let il = lit(i);
        solve.push(quote!(x[#il] *= h[(#il, #il)];));
    }
    for i in 0..parents.len() {
        let il = lit(i);
        let mut line: Vec<usize> = ancestors(i).collect();
        line.reverse();
        for j in line {
            let jl = lit(j);
            solve.push(quote!(x[#il] = Self::__fma(-h[(#il, #jl)], x[#jl], x[#il]);));
        }
    }
    quote! {
        /// H = LᵀDL in place, for H with the tree's sparsity (D⁻¹ kept on the diagonal).
        #[inline(always)]
        fn __ltdl(h: &mut #m) {
            #(#factor)*
        }
        /// x ← H⁻¹x from the factors of `__ltdl`.
        #[inline(always)]
        fn __ltdl_solve(h: &#m, x: &mut #v) {
            #(#solve)*
        }
    }
}
