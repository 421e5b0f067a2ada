//! The expansion of `#[robot(...)]`: the attribute's keys, the file, and the generated code; on
//! error, the compile errors at the user's tokens plus the struct itself, so that the rest of the
//! user's code does not fail in a cascade.

use denavit::dynamics::base::Parameterisation;
use denavit::generate::generate_robot_tokens;
use denavit::model::parse_robot;
use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::path::PathBuf;
use syn::punctuated::Punctuated;
use syn::{Expr, ExprLit, ItemStruct, Lit, LitStr, Meta, Token};

/// The keys `#[robot(...)]` takes.
const KEYS: &[&str] = &["file", "parameters"];

struct Args {
    file: Option<LitStr>,
    parameters: Parameterisation,
}

fn suggestion(key: &str) -> String {
    let close = KEYS.iter().find(|k| distance(k, key) <= 2);
    close.map_or(String::new(), |k| format!(", did you mean `{k}`?"))
}

fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut prev = row[0];
        row[0] = i;
        for j in 1..=b.len() {
            let cur = row[j];
            row[j] = (row[j] + 1)
                .min(row[j - 1] + 1)
                .min(prev + usize::from(a[i - 1] != b[j - 1]));
            prev = cur;
        }
    }
    row[b.len()]
}

/// Reads `key = "value", ...`; every bad key or value is reported, not only the first.
fn parse_args(attr: TokenStream, errors: &mut Vec<syn::Error>) -> Args {
    let mut args = Args {
        file: None,
        parameters: Parameterisation::File,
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
            "missing `file = \"...\"` in #[robot(...)]: the robot file, relative to the crate's manifest directory",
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
    let robot = parse_robot(&source, &file.value())
        .map_err(|e| syn::Error::new(file.span(), e.to_string()))?;
    let code = generate_robot_tokens(&robot, &item.ident.to_string(), args.parameters)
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
    let args = parse_args(attr, &mut errors);
    let item: ItemStruct = match syn::parse2(item.clone()) {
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

    fn expand(attr: TokenStream) -> String {
        robot(
            attr,
            quote!(
                pub struct PrArm;
            ),
        )
        .to_string()
    }

    /// The macro and `denavit generate` give the same struct and impl.
    #[test]
    fn parity_with_the_generated_file() {
        let macro_out = expand(quote!(file = "../examples/pr_arm.toml"));
        let src = std::fs::read_to_string("../examples/pr_arm.toml").expect("example");
        let robot = parse_robot(&src, "pr_arm.toml").expect("parses");
        let file_out = generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
            .expect("generates")
            .to_string();
        assert!(
            macro_out.starts_with(&file_out),
            "the macro's expansion differs from the generated file's tokens"
        );
        assert!(macro_out[file_out.len()..].contains("include_bytes"));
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
