//! Code for models that are not robot arms (such as a flat trajectory plan): a struct of `f64`
//! parameters and functions of named `f64` arguments returning an `SVector`, lowered like the
//! robot's functions.

use crate::emit::{format_file, helpers, Input};
use crate::ir::{Graph, NodeId};
use crate::share::lower_shared;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// One function: `pub fn name(&self, arg: f64, ...) -> SVector<f64, outputs.len()>`.
#[derive(Clone, Debug)]
pub struct PlainFunction {
    pub name: String,
    pub doc: String,
    /// Its `f64` arguments (graph inputs `Input::Arg`).
    pub args: Vec<String>,
    pub outputs: Vec<NodeId>,
}

/// A struct with `pub f64` fields (graph inputs `Input::Field`) and its functions.
#[derive(Clone, Debug)]
pub struct PlainCode {
    pub struct_name: String,
    pub doc: String,
    pub fields: Vec<String>,
    pub graph: Graph,
    pub functions: Vec<PlainFunction>,
}

fn docs(text: &str) -> Vec<String> {
    text.lines().map(|l| format!(" {l}")).collect()
}

/// The struct and impl as tokens.
pub fn plain_tokens(code: &PlainCode) -> TokenStream {
    let name = format_ident!("{}", code.struct_name);
    let fields: Vec<Ident> = code.fields.iter().map(|f| format_ident!("{}", f)).collect();
    let struct_doc = docs(&code.doc);
    let helpers = helpers();
    let mut fns = Vec::new();
    for (k, f) in code.functions.iter().enumerate() {
        let low = lower_shared(&code.graph, &f.outputs, &format!("v{k}_"), true).in_order();
        let stmts = &low.stmts;
        let vals = f.outputs.iter().map(|id| &low.values[id]);
        let n = Literal::usize_unsuffixed(f.outputs.len());
        let args = f.args.iter().map(|a| {
            let id = Ident::new(a, Span::call_site());
            quote!(#id: f64)
        });
        let s = low.stats;
        let doc = docs(&format!(
            "{}\n\nOperations: {} multiplications, {} additions, {} trigonometric calls.",
            f.doc, s.mul, s.add, s.trig
        ));
        let fname = format_ident!("{}", f.name);
        fns.push(quote! {
            #(#[doc = #doc])*
            pub fn #fname(&self, #(#args),*) -> ::nalgebra::SVector<f64, #n> {
                #(#stmts)*
                <::nalgebra::SVector<f64, #n>>::from([#(#vals),*])
            }
        });
    }
    quote! {
        #(#[doc = #struct_doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[allow(non_snake_case)]
        pub struct #name { #(pub #fields: f64),* }

        #[allow(non_snake_case, dead_code, unused_parens, clippy::all)]
        impl #name {
            #helpers

            #(#fns)*
        }
    }
}

/// The whole file, formatted, with the `// @generated` header.
pub fn generate_plain_file(code: &PlainCode, header: &str) -> Result<String, crate::Unparsable> {
    format_file(plain_tokens(code), header)
}

/// The graph input of a function argument.
pub fn arg(name: &str) -> Input {
    Input::Arg(name.to_string())
}
