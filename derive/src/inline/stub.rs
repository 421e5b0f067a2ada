//! The stand-in impl of a `#[robot]` definition with errors.

use proc_macro2::TokenStream;
use quote::quote;
use syn::ItemStruct;

/// The stand-in impl of a robot with errors: the generated functions' signatures (declared once,
/// in denavit's `generate/signatures.rs`, written out by `denavit::generate::stand_in`), so that
/// the user's code that calls them compiles and only the robot's own errors are shown.
pub fn stub(item: &ItemStruct, dof: usize) -> TokenStream {
    if dof == 0 || !item.generics.params.is_empty() {
        return TokenStream::new();
    }
    let name = &item.ident;
    let n = proc_macro2::Literal::usize_unsuffixed(dof);
    let never = quote!(::core::unreachable!("the #[robot] definition has errors"));
    let methods = denavit::generate::stand_in(dof, &never);
    quote! {
        #[allow(dead_code, unused_variables, clippy::all)]
        impl #name {
            pub const NQ: usize = #n;
            pub const NV: usize = #n;
            pub const DOF: usize = #n;
            #methods
        }
    }
}

#[cfg(test)]
mod tests {
    use super::stub;
    use denavit::dynamics::base::Parameterisation;
    use quote::ToTokens;
    use std::collections::BTreeMap;

    /// The public methods of the impls of `PrArm` in `tokens`: name → (arguments, output) as
    /// text. The leaf frames' `link_pose` and `link_jacobian` take the generated enum of frames,
    /// which the stand-in cannot know: they are left out.
    fn methods(tokens: proc_macro2::TokenStream) -> BTreeMap<String, (Vec<String>, String)> {
        let file: syn::File = syn::parse2(tokens).expect("parses");
        let mut out = BTreeMap::new();
        for item in file.items {
            let syn::Item::Impl(imp) = item else { continue };
            if imp.self_ty.to_token_stream().to_string() != "PrArm" {
                continue;
            }
            for it in imp.items {
                let syn::ImplItem::Fn(f) = it else { continue };
                let frames =
                    ["link_pose", "link_jacobian"].contains(&f.sig.ident.to_string().as_str());
                if !matches!(f.vis, syn::Visibility::Public(_)) || frames {
                    continue;
                }
                let args = f
                    .sig
                    .inputs
                    .iter()
                    .map(|a| a.to_token_stream().to_string())
                    .collect();
                let output = f.sig.output.to_token_stream().to_string();
                out.insert(f.sig.ident.to_string(), (args, output));
            }
        }
        out
    }

    /// The stand-in impl declares every public method of a generated fixed-base impl, with the
    /// same arguments and output (the base-parameter count, which the stand-in cannot know, aside).
    #[test]
    fn the_stand_in_has_the_generated_signatures() {
        let src = std::fs::read_to_string("../examples/pr_arm.toml").expect("example");
        let robot = denavit::model::parse_source(&src, "pr_arm.toml").expect("parses");
        let generated =
            denavit::generate::generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
                .expect("generates");
        let generated = methods(generated);
        let item: syn::ItemStruct = syn::parse_quote!(
            pub struct PrArm;
        );
        let stand_in = methods(stub(&item, 2));
        assert_eq!(
            generated.keys().collect::<Vec<_>>(),
            stand_in.keys().collect::<Vec<_>>(),
            "the stand-in's methods"
        );
        // The pr_arm's 3 base parameters, a const generic P in the stand-in.
        let p = |s: &str| s.replace(", 3 >", ", P >");
        for (name, (args, output)) in &generated {
            let (stub_args, stub_output) = &stand_in[name];
            let (args, stub_args): (Vec<String>, Vec<String>) = (
                args.iter().map(|a| p(a)).collect(),
                stub_args.iter().map(|a| p(a)).collect(),
            );
            assert_eq!(args, stub_args, "{name}'s arguments");
            assert_eq!(p(output), p(stub_output), "{name}'s output");
        }
    }
}
