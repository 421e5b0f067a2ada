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
        match key.as_str() {
            "floating_base" => {
                if let Some(b) = bool_value(&meta, errors) {
                    args.floating_base = b;
                }
            }
            "gravity" => match &meta {
                Meta::NameValue(nv) => args.gravity = Some(nv.value.clone()),
                _ => errors.push(syn::Error::new_spanned(
                    &meta,
                    "`gravity` takes a value: `gravity = [gx, gy, gz]`",
                )),
            },
            _ => {
                if let Some(value) = string_value(&meta, &key, errors) {
                    set_string(&mut args, &key, &value, errors);
                }
            }
        }
    }
    args
}

/// `floating_base = true` or `false`.
fn bool_value(meta: &Meta, errors: &mut Vec<syn::Error>) -> Option<bool> {
    match meta {
        Meta::NameValue(nv) => match &nv.value {
            Expr::Lit(ExprLit {
                lit: Lit::Bool(b), ..
            }) => Some(b.value),
            other => {
                errors.push(syn::Error::new_spanned(
                    other,
                    "`floating_base` takes `true` or `false`",
                ));
                None
            }
        },
        _ => {
            errors.push(syn::Error::new_spanned(
                meta,
                "`floating_base` takes a value: `floating_base = true`",
            ));
            None
        }
    }
}

/// `key = "..."`.
fn string_value(meta: &Meta, key: &str, errors: &mut Vec<syn::Error>) -> Option<LitStr> {
    match meta {
        Meta::NameValue(nv) => match &nv.value {
            Expr::Lit(ExprLit {
                lit: Lit::Str(s), ..
            }) => Some(s.clone()),
            other => {
                errors.push(syn::Error::new_spanned(
                    other,
                    format!("`{key}` takes a string: `{key} = \"...\"`"),
                ));
                None
            }
        },
        _ => {
            errors.push(syn::Error::new_spanned(
                meta,
                format!("`{key}` takes a value: `{key} = \"...\"`"),
            ));
            None
        }
    }
}

/// `file`, `convention` or `parameters` from its string.
fn set_string(args: &mut Args, key: &str, value: &LitStr, errors: &mut Vec<syn::Error>) {
    match key {
        "file" => args.file = Some(value.clone()),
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

/// The most token trees the attribute and the item may hold together (a 100-joint inline robot
/// has about 6 000): beyond, the definition belongs in a robot file.
const MAX_TOKEN_TREES: usize = 20_000;

/// The stack a token tree may need while syn parses it and the translator walks it: syn
/// recurses once or more per level of nesting, and in a release build a level of parentheses
/// took over 7 KiB (300 levels overflowed a 2 MiB thread).
const STACK_PER_TREE: usize = 32 * 1024;

/// Expands `#[robot(ATTR)] ITEM`, or says why not at the user's tokens. The compiler's parser
/// passes any nesting through (it grows its stack), and syn's parser recurses: so the whole
/// expansion runs on a stack sized for the deepest nesting its tokens allow (reserved, not
/// touched, beyond what the recursion uses), and a definition of more than
/// [`MAX_TOKEN_TREES`] trees is refused.
pub fn robot(attr: TokenStream, item: TokenStream) -> TokenStream {
    let trees = token_trees(&attr) + token_trees(&item);
    if trees > MAX_TOKEN_TREES {
        let err = syn::Error::new(
            Span::call_site(),
            format!("this robot definition has {trees} tokens, more than the {MAX_TOKEN_TREES} the macro reads: put the robot in a file (`#[robot(file = \"robot.toml\")]`)"),
        )
        .to_compile_error();
        return quote!(#err);
    }
    stacker::grow((1 << 20) + trees * STACK_PER_TREE, || expand(attr, item))
}

/// How many token trees `tokens` holds, groups' contents included (without recursion).
fn token_trees(tokens: &TokenStream) -> usize {
    let mut count = 0;
    let mut open = vec![tokens.clone()];
    while let Some(stream) = open.pop() {
        for tree in stream {
            count += 1;
            if let proc_macro2::TokenTree::Group(g) = tree {
                open.push(g.stream());
            }
        }
    }
    count
}

fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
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
mod tests;
