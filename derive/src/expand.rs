//! The expansion of `#[robot(...)]`: the attribute's keys, the choice between the file form and
//! the inline form (`inline.rs`), and the generated code; on error, the compile errors at the
//! user's tokens plus the struct itself (and, for the inline form, a stand-in impl), so that the
//! rest of the user's code does not fail in a cascade.

use crate::inline;
use crate::suggest::did_you_mean;
use denavit::dynamics::base::Parameterisation;
use denavit::model::Convention;
use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::path::PathBuf;
use syn::punctuated::Punctuated;
use syn::{Expr, ExprLit, ItemStruct, Lit, LitStr, Meta, Token};

/// The keys `#[robot(...)]` takes: `file` (and `floating_base = true`) for the file form,
/// `convention` and `gravity` for the inline form, `parameters` for both.
const KEYS: &[&str] = &[
    "file",
    "parameters",
    "floating_base",
    "convention",
    "gravity",
];

struct Args {
    file: Option<LitStr>,
    parameters: Parameterisation,
    convention: Convention,
    /// The inline form's keys as written, for the error when they come with `file`.
    inline_keys: Vec<syn::Path>,
    gravity: Option<Expr>,
    /// A free flyer between the world and the file's root body.
    floating_base: bool,
}

fn suggestion(key: &str) -> String {
    did_you_mean(key, KEYS.iter().copied())
}

/// Reads `key = "value", ...`; every bad key or value is reported, not only the first.
fn parse_args(attr: TokenStream, errors: &mut Vec<syn::Error>) -> Args {
    let mut args = Args {
        file: None,
        parameters: Parameterisation::File,
        convention: Convention::Dh,
        inline_keys: Vec::new(),
        gravity: None,
        floating_base: false,
    };
    let metas =
        match syn::parse::Parser::parse2(Punctuated::<Meta, Token![,]>::parse_terminated, attr) {
            Ok(m) => m,
            Err(e) => {
                errors.push(e);
                return args;
            }
        };
    let mut seen: Vec<String> = Vec::new();
    for meta in metas {
        let key = meta
            .path()
            .get_ident()
            .map(|i| i.to_string())
            .unwrap_or_default();
        if !KEYS.contains(&key.as_str()) {
            errors.push(syn::Error::new_spanned(
                meta.path(),
                format!("unknown key `{key}` in #[robot(...)]{}", suggestion(&key)),
            ));
            continue;
        }
        if seen.contains(&key) {
            errors.push(syn::Error::new_spanned(
                meta.path(),
                format!("`{key}` is given twice in #[robot(...)]"),
            ));
            continue;
        }
        seen.push(key.clone());
        if key == "gravity" || key == "convention" {
            args.inline_keys.push(meta.path().clone());
        }
        if key == "floating_base" {
            match &meta {
                Meta::NameValue(nv) => match &nv.value {
                    Expr::Lit(ExprLit {
                        lit: Lit::Bool(b), ..
                    }) => args.floating_base = b.value,
                    other => errors.push(syn::Error::new_spanned(
                        other,
                        "`floating_base` takes `true` or `false`",
                    )),
                },
                _ => errors.push(syn::Error::new_spanned(
                    &meta,
                    "`floating_base` takes a value: `floating_base = true`",
                )),
            }
            continue;
        }
        if key == "gravity" {
            match &meta {
                Meta::NameValue(nv) => args.gravity = Some(nv.value.clone()),
                _ => errors.push(syn::Error::new_spanned(
                    &meta,
                    "`gravity` takes a value: `gravity = [gx, gy, gz]`",
                )),
            }
            continue;
        }
        let value = match &meta {
            Meta::NameValue(nv) => match &nv.value {
                Expr::Lit(ExprLit {
                    lit: Lit::Str(s), ..
                }) => s.clone(),
                other => {
                    errors.push(syn::Error::new_spanned(
                        other,
                        format!("`{key}` takes a string: `{key} = \"...\"`"),
                    ));
                    continue;
                }
            },
            _ => {
                errors.push(syn::Error::new_spanned(
                    &meta,
                    format!("`{key}` takes a value: `{key} = \"...\"`"),
                ));
                continue;
            }
        };
        match key.as_str() {
            "file" => args.file = Some(value),
            "convention" => match value.value().as_str() {
                "dh" => args.convention = Convention::Dh,
                "mdh" => args.convention = Convention::Mdh,
                other => errors.push(syn::Error::new(
                    value.span(),
                    format!("unknown convention `{other}`: expected `dh` (standard Denavit–Hartenberg) or `mdh` (modified){}", did_you_mean(other, ["dh", "mdh"])),
                )),
            },
            _ => match value.value().as_str() {
                "file" => args.parameters = Parameterisation::File,
                "standard" => args.parameters = Parameterisation::Standard,
                other => errors.push(syn::Error::new(
                    value.span(),
                    format!("unknown parameterisation `{other}`: expected `file` or `standard`"),
                )),
            },
        }
    }
    args
}

fn generate(args: &Args, item: &ItemStruct) -> Result<TokenStream, syn::Error> {
    let Some(file) = &args.file else {
        return Err(syn::Error::new(
            Span::call_site(),
            "missing `file = \"...\"` in #[robot(...)]: the robot file, relative to the crate's manifest directory (or describe the robot inline with `gravity = [...]` and #[joint(...)] attributes)",
        ));
    };
    if !matches!(item.fields, syn::Fields::Unit) {
        return Err(syn::Error::new_spanned(
            &item.fields,
            "#[robot] goes on a unit struct: `pub struct Name;` (the parameters become its fields)",
        ));
    }
    let dir = std::env::var("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_default();
    let path = dir.join(file.value());
    let source = std::fs::read_to_string(&path).map_err(|e| {
        syn::Error::new(file.span(), format!("cannot read `{}`: {e}", file.value()))
    })?;
    let code = crate::scratch::file_tokens(
        &source,
        &file.value(),
        args.floating_base,
        &item.ident.to_string(),
        args.parameters,
    )
    .map_err(|e| syn::Error::new(file.span(), e))?;
    let tracked = path.display().to_string();
    // Rebuild when the robot file changes.
    Ok(quote! {
        #code
        const _: &[u8] = include_bytes!(#tracked);
    })
}

pub fn robot(attr: TokenStream, item: TokenStream) -> TokenStream {
    let mut errors = Vec::new();
    let args = parse_args(attr.clone(), &mut errors);
    let mut item: ItemStruct = match syn::parse2(item.clone()) {
        Ok(s) => s,
        Err(e) => {
            let err = syn::Error::new(
                e.span(),
                "#[robot] goes on a unit struct: `pub struct Name;`",
            )
            .to_compile_error();
            return quote!(#err #item);
        }
    };
    // The #[joint] attributes are ours: the struct is emitted without them, also on error.
    let (joints, others): (Vec<_>, Vec<_>) = std::mem::take(&mut item.attrs)
        .into_iter()
        .partition(inline::is_joint);
    item.attrs = others;
    let inline_form = args.file.is_none() && (!joints.is_empty() || !args.inline_keys.is_empty());
    if inline_form && args.floating_base {
        errors.push(syn::Error::new(
            Span::call_site(),
            "`floating_base = true` is for the file form (`file = \"robot.urdf\"`): the inline form describes fixed-base robots",
        ));
    }
    if inline_form {
        let inline_args = inline::RobotArgs {
            tokens: &attr,
            convention: args.convention,
            gravity: args.gravity.as_ref(),
            parameters: args.parameters,
        };
        let (code, checks) = inline::expand(&inline_args, &item, &joints, &mut errors);
        if let (Some(code), true) = (code, errors.is_empty()) {
            return quote!(#item #code #checks);
        }
        let errs = errors.iter().map(syn::Error::to_compile_error);
        let stub = inline::stub(&item, joints.len());
        return quote!(#(#errs)* #item #stub #checks);
    }
    if args.file.is_some() {
        for path in &args.inline_keys {
            let key = path.get_ident().map(|i| i.to_string()).unwrap_or_default();
            errors.push(syn::Error::new_spanned(
                path,
                format!(
                    "`{key}` is for the inline form: with `file = \"...\"` the robot file gives it"
                ),
            ));
        }
        for j in &joints {
            errors.push(syn::Error::new_spanned(
                j,
                "#[joint(...)] is for the inline form: the robot comes from `file = \"...\"` or from #[joint] attributes, not both",
            ));
        }
    }
    if errors.is_empty() {
        match generate(&args, &item) {
            Ok(code) => return code,
            Err(e) => errors.push(e),
        }
    }
    let errs = errors.iter().map(syn::Error::to_compile_error);
    quote!(#(#errs)* #item)
}

#[cfg(test)]
mod tests {
    use super::*;
    use denavit::generate::generate_robot_tokens;
    use denavit::model::{parse_source, parse_source_with};

    fn expand(attr: TokenStream) -> String {
        robot(
            attr,
            quote!(
                pub struct PrArm;
            ),
        )
        .to_string()
    }

    /// The macro's expansion of `file` against the tokens of `denavit generate` for it.
    fn assert_parity(path: &str, name: &str) -> String {
        let macro_out = expand(quote!(file = #path));
        let src = std::fs::read_to_string(path).expect("example");
        let robot = parse_source(&src, name).expect("parses");
        let file_out = generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
            .expect("generates")
            .to_string();
        assert!(
            macro_out.starts_with(&file_out),
            "the macro's expansion of {name} differs from the generated file's tokens"
        );
        assert!(macro_out[file_out.len()..].contains("include_bytes"));
        file_out
    }

    /// The macro and `denavit generate` give the same struct and impl.
    #[test]
    fn parity_with_the_generated_file() {
        assert_parity("../examples/pr_arm.toml", "pr_arm.toml");
    }

    /// The file form derives on a scratch thread: the expansion's thread keeps no expression, and
    /// the inline form's keeps only those of its attributes (not the derivation's thousands).
    #[test]
    fn an_expansion_keeps_no_expressions() {
        let _ = denavit::expr::parse("x").expect("parses");
        let before = denavit::expr::Expr::arena_size();
        let out = expand(quote!(file = "../examples/urdf/ur5.urdf"));
        assert!(out.contains("fn mass_matrix"), "generated");
        assert_eq!(denavit::expr::Expr::arena_size(), before);
        let inline = robot(
            quote!(gravity = [0.0, -g, 0.0]),
            quote!(
                #[joint(revolute, a = l1, mass = m1, com = [-l1 / 2.0, 0.0, 0.0], inertia(zz = i1))]
                #[joint(revolute, a = l2, mass = m2, com = [-l2 / 2.0, 0.0, 0.0], inertia(zz = i2))]
                pub struct TwoLink {
                    g: f64,
                    l1: f64,
                    l2: f64,
                    m1: f64,
                    m2: f64,
                    i1: f64,
                    i2: f64,
                }
            ),
        )
        .to_string();
        assert!(inline.contains("fn mass_matrix"), "{inline}");
        let grown = denavit::expr::Expr::arena_size() - before;
        assert!(grown < 200, "the inline expansion kept {grown} nodes");
    }

    /// A URDF file through the macro gives the tokens of `denavit generate` too.
    #[test]
    fn parity_with_the_generated_file_for_a_urdf() {
        let tokens = assert_parity("../examples/urdf/ur5.urdf", "ur5.urdf");
        assert!(
            tokens.contains("pub const NV : usize = 6"),
            "the UR5 has six joints"
        );
        // Mimic joints are not coordinates: the gripper's 7 joints give 4.
        let tokens = assert_parity(
            "../tests/data/urdf/mimic_gripper.urdf",
            "mimic_gripper.urdf",
        );
        assert!(
            tokens.contains("pub const NV : usize = 4"),
            "the gripper has four free joints"
        );
    }

    /// `floating_base = true` gives the floating-base robot of `denavit generate --floating-base`;
    /// it is refused in the inline form and takes a boolean.
    #[test]
    fn floating_base_in_the_file_form() {
        let path = "../examples/urdf/solo12.urdf";
        let out = expand(quote!(file = #path, floating_base = true));
        let src = std::fs::read_to_string(path).expect("example");
        let robot = parse_source_with(&src, "solo12.urdf", true).expect("parses");
        let file_out = generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
            .expect("generates")
            .to_string();
        assert!(
            out.starts_with(&file_out),
            "the macro's floating-base expansion differs"
        );
        assert!(
            file_out.contains("pub const NQ : usize = 19"),
            "nq = nv + 1"
        );
        let inline = expand(quote!(gravity = [0.0, 0.0, -9.81], floating_base = true));
        assert!(inline.contains("is for the file form"), "{inline}");
        let bad = expand(quote!(file = #path, floating_base = "yes"));
        assert!(bad.contains("takes `true` or `false`"), "{bad}");
    }

    /// The expansion for the seed's arm, formatted, as a reviewed snapshot.
    #[test]
    fn expansion_snapshot() {
        let out = robot(
            quote!(file = "../examples/pr_arm.toml"),
            quote!(
                pub struct PrArm;
            ),
        );
        let file: syn::File = syn::parse2(out).expect("the expansion parses");
        let text = prettyplease::unparse(&file);
        // The include_bytes! path is absolute; keep the snapshot free of this machine's folders.
        let text = text
            .lines()
            .filter(|l| !l.contains("include_bytes!"))
            .collect::<Vec<_>>()
            .join("\n");
        let mut settings = insta::Settings::clone_current();
        settings.set_snapshot_path(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../snapshots/macro"),
        );
        settings.set_prepend_module_to_snapshot(false);
        settings.set_description(
            "#[denavit_derive::robot(file = \"../examples/pr_arm.toml\")] pub struct PrArm;",
        );
        settings.bind(|| insta::assert_snapshot!("pr_arm__macro_expansion", text));
    }

    /// The impl blocks of an expansion, as token text.
    fn impls(out: TokenStream) -> Vec<String> {
        let file: syn::File = syn::parse2(out).expect("the expansion parses");
        file.items
            .iter()
            .filter_map(|i| match i {
                syn::Item::Impl(imp) => Some(quote!(#imp).to_string()),
                _ => None,
            })
            .collect()
    }

    fn inline_pr_arm() -> TokenStream {
        robot(
            quote!(convention = "dh", gravity = [-g, 0.0, 0.0]),
            quote!(
                #[joint(prismatic, name = "d1", theta = 0.0, a = a1, alpha = FRAC_PI_2, mass = m1)]
                #[joint(revolute, name = "theta2", d = 0.0, a = 0.0, alpha = 0.0, mass = m2, com = [l2, 0.0, 0.0], inertia(zz = I2))]
                /// The seed's arm, written inline.
                #[derive(Clone, Debug)]
                pub struct PrArm {
                    pub m1: f64,
                    pub m2: f64,
                    pub a1: f64,
                    pub l2: f64,
                    pub I2: f64,
                    pub g: f64,
                }
            ),
        )
    }

    /// The inline form of the seed's arm gives the same impl as its robot file, and keeps the
    /// user's struct as written (minus the #[joint] attributes).
    #[test]
    fn inline_form_parity_with_the_file_form() {
        let inline = inline_pr_arm();
        let text = inline.to_string();
        assert!(!text.contains("compile_error"), "{text}");
        let file = robot(
            quote!(file = "../examples/pr_arm.toml"),
            quote!(
                pub struct PrArm;
            ),
        );
        let (a, b) = (impls(inline.clone()), impls(file));
        assert_eq!(a.len(), 2, "the robot's impl and its link enum's");
        assert_eq!(a, b, "the inline form's impl differs from the file form's");
        let parsed: syn::File = syn::parse2(inline).expect("parses");
        let syn::Item::Struct(s) = &parsed.items[0] else {
            panic!("the struct comes first")
        };
        assert!(s.attrs.iter().all(|a| !a.path().is_ident("joint")));
        assert!(s.attrs.iter().any(|a| a.path().is_ident("doc")));
        let order: Vec<String> = s
            .fields
            .iter()
            .map(|f| f.ident.as_ref().unwrap().to_string())
            .collect();
        assert_eq!(order, ["m1", "m2", "a1", "l2", "I2", "g"]);
    }

    /// Several mistakes: each is its own error, and the struct plus a stand-in impl remain.
    #[test]
    fn inline_errors_are_collected() {
        let out = robot(
            quote!(gravity = [0.0, 0.0, -g]),
            quote!(
                #[joint(revolute, alfa = 1.0, mass = m)]
                #[joint(rotary, mass = x)]
                #[joint(prismatic, mass = m, com = [1.0, 2.0])]
                pub struct Arm {
                    pub g: f64,
                    pub m: f64,
                    pub unused: f64,
                    pub n: i32,
                }
            ),
        )
        .to_string();
        for expected in [
            "unknown key `alfa` in #[joint(...)], did you mean `alpha`?",
            "unknown joint type `rotary`: expected `revolute` or `prismatic`, or did you mean the key `rotor`?",
            "unknown symbol `x`",
            "found 2 values",
            "field `unused` is not used by the robot",
            "field `n` is `i32`",
        ] {
            assert!(out.contains(expected), "no `{expected}` in {out}");
        }
        assert!(out.contains("pub struct Arm"));
        assert!(out.contains("pub const DOF : usize = 3"));
        assert!(!out.contains("# [joint"));
    }

    #[test]
    fn errors_point_at_the_users_tokens() {
        assert!(expand(quote!(fil = "x.toml"))
            .contains("unknown key `fil` in #[robot(...)], did you mean `file`?"));
        assert!(expand(quote!()).contains("missing `file"));
        assert!(expand(quote!(file = "no/such.toml")).contains("cannot read"));
        assert!(expand(quote!(
            file = "../examples/pr_arm.toml",
            parameters = "mine"
        ))
        .contains("unknown parameterisation `mine`"));
        // The fallback keeps the struct, so code that names it still compiles.
        assert!(expand(quote!(fil = "x")).contains("pub struct PrArm"));
        let out = robot(
            quote!(file = "../examples/pr_arm.toml"),
            quote!(
                pub struct PrArm {
                    x: f64,
                }
            ),
        );
        assert!(out.to_string().contains("goes on a unit struct"));
    }
}
