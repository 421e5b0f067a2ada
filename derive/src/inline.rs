//! The inline form: the `#[joint(...)]` attributes and the struct's `f64` fields → the DH table
//! (through the file reader's builder, `Robot::from_dh`) and the generated impl, with every
//! mistake collected as a compile error at the user's token.

// Paths written out: the fuzz target includes this file by path, where `inline/` would not be found.
#[path = "inline/reader.rs"]
mod reader;
#[path = "inline/stub.rs"]
mod stub;

use crate::rust_expr::Translator;
use denavit::dynamics::base::Parameterisation;
use denavit::model::{keys, validate, Convention, DhRow};
use proc_macro2::{Span, TokenStream};
use quote::{quote, ToTokens};
use reader::Reader;
use std::collections::BTreeSet;
pub use stub::stub;
use syn::{Attribute, Ident, ItemStruct, LitStr};

/// The keys of `#[joint(...)]`: a robot file's joint keys (`denavit::model::keys::JOINT`) but the
/// type, which comes first as a word, and those only a file takes.
fn joint_keys() -> Vec<&'static str> {
    let file_only = |k: &&str| *k == "type" || keys::FILE_ONLY_JOINT.contains(k);
    keys::JOINT
        .iter()
        .copied()
        .filter(|k| !file_only(k))
        .collect()
}

/// What `#[robot(...)]` says about an inline robot.
pub struct RobotArgs<'a> {
    /// The attribute's tokens as written.
    pub tokens: &'a TokenStream,
    pub convention: Convention,
    pub gravity: Option<&'a syn::Expr>,
    pub parameters: Parameterisation,
}

/// Is this one of our `#[joint(...)]` attributes?
pub fn is_joint(attr: &Attribute) -> bool {
    attr.path().is_ident("joint")
}

/// The impl for the user's struct (its `#[joint]` attributes already removed), or `None` with
/// the errors pushed; and, either way, the checks that the constants' names resolve as in Rust
/// (`FRAC_PI_2` needs its `use`, which the expansion thereby uses).
pub fn expand(
    args: &RobotArgs<'_>,
    item: &ItemStruct,
    joints: &[Attribute],
    errors: &mut Vec<syn::Error>,
) -> (Option<TokenStream>, TokenStream) {
    let (fields, mistyped) = fields(item, errors);
    let names: Vec<String> = fields
        .iter()
        .chain(&mistyped)
        .map(|f| f.to_string())
        .collect();
    // A field written anywhere counts as used, even in a value with a mistake: one mistake, one
    // error.
    let mut used = BTreeSet::new();
    mentioned(args.tokens.clone(), &mut used);
    for j in joints {
        mentioned(quote!(#j), &mut used);
    }
    let mut tr = Translator::new(&item.ident.to_string(), &names);
    tr.unmentioned = names
        .iter()
        .filter(|n| !used.contains(*n))
        .cloned()
        .collect();
    let code = expand_with(&mut tr, args, item, joints, &fields, &used, errors);
    let constants = tr.constants.iter();
    let checks = quote!(#(const _: f64 = #constants;)*);
    (code, checks)
}

fn expand_with(
    tr: &mut Translator<'_>,
    args: &RobotArgs<'_>,
    item: &ItemStruct,
    joints: &[Attribute],
    fields: &[Ident],
    used: &BTreeSet<String>,
    errors: &mut Vec<syn::Error>,
) -> Option<TokenStream> {
    let mut reader = Reader {
        tr,
        errors,
        suggested: Vec::new(),
    };
    let gravity = match args.gravity {
        Some(g) => reader.vec3("gravity", g),
        None => {
            reader.errors.push(syn::Error::new(
                Span::call_site(),
                "missing `gravity = [gx, gy, gz]` in #[robot(...)]: the gravity acceleration in the base frame, such as `gravity = [0.0, 0.0, -g]`",
            ));
            None
        }
    };
    if joints.is_empty() {
        reader.errors.push(syn::Error::new(
            Span::call_site(),
            "the robot needs at least one joint: write `#[joint(revolute, ...)]` or `#[joint(prismatic, ...)]` below #[robot(...)], one per joint from the base",
        ));
    }
    let rows: Vec<Option<(DhRow, Option<LitStr>)>> =
        joints.iter().map(|attr| reader.joint(attr)).collect();
    let joint_variables = check_joint_variable_names(joints, &rows, fields, reader.errors);
    for f in fields {
        let name = f.to_string();
        // A field suggested for an unknown name already has its error there.
        if !used.contains(&name)
            && !tr.suggested.contains(&name)
            && !joint_variables.contains(&name)
        {
            errors.push(syn::Error::new_spanned(
                f,
                format!("field `{f}` is not used by the robot: the fields are the model's symbols, so each one must appear in a #[joint(...)] or in `gravity`; remove it"),
            ));
        }
    }
    if !errors.is_empty() {
        return None;
    }
    let rows: Vec<DhRow> = rows.into_iter().flatten().map(|(row, _)| row).collect();
    let gravity = gravity?;
    let robot = crate::scratch::InlineRobot {
        name: snake_case(&item.ident.to_string()),
        convention: args.convention,
        gravity,
        rows,
    };
    let (code, model_fields) =
        match crate::scratch::impl_tokens(robot, &item.ident.to_string(), args.parameters) {
            Ok(x) => x,
            Err(e) => {
                errors.push(syn::Error::new(Span::call_site(), e));
                return None;
            }
        };
    for f in fields {
        if !model_fields.contains(&f.to_string()) {
            errors.push(syn::Error::new_spanned(
                f,
                format!("field `{f}` drops out of the robot's model: no generated function depends on it, so it cannot be one of the model's symbols; remove it and its uses"),
            ));
        }
    }
    errors.is_empty().then_some(code)
}

/// Every identifier in `tokens`.
fn mentioned(tokens: TokenStream, out: &mut BTreeSet<String>) {
    for t in tokens {
        match t {
            proc_macro2::TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            proc_macro2::TokenTree::Group(g) => mentioned(g.stream(), out),
            // A name written in quotes, as in the robot file: its own error says so.
            proc_macro2::TokenTree::Literal(l) => {
                if let Ok(s) = syn::parse2::<LitStr>(l.into_token_stream()) {
                    out.insert(s.value());
                }
            }
            _ => {}
        }
    }
}

/// The struct's fields, each of which must be a named `f64`; those that are not come second
/// (still names the values may use, so that one mistake is one error).
fn fields(item: &ItemStruct, errors: &mut Vec<syn::Error>) -> (Vec<Ident>, Vec<Ident>) {
    if !item.generics.params.is_empty() {
        errors.push(syn::Error::new_spanned(
            &item.generics,
            "a #[robot] struct cannot be generic: its fields are the model's `f64` symbols",
        ));
    }
    let named = match &item.fields {
        syn::Fields::Named(n) => &n.named,
        syn::Fields::Unit => return (Vec::new(), Vec::new()),
        syn::Fields::Unnamed(u) => {
            errors.push(syn::Error::new_spanned(
                u,
                "a #[robot] struct with #[joint] attributes has named `f64` fields, one per symbol (or none: `pub struct Name;`)",
            ));
            return (Vec::new(), Vec::new());
        }
    };
    let (mut out, mut mistyped) = (Vec::new(), Vec::new());
    for f in named {
        let Some(name) = f.ident.clone() else {
            continue;
        };
        let is_f64 =
            matches!(&f.ty, syn::Type::Path(p) if p.qself.is_none() && p.path.is_ident("f64"));
        if !is_f64 {
            let ty = &f.ty;
            errors.push(syn::Error::new_spanned(
                ty,
                format!(
                    "field `{name}` is `{}`, but the fields are the robot's symbols: they must be `f64`",
                    quote!(#ty).to_string().replace(' ', "")
                ),
            ));
            mistyped.push(name);
            continue;
        }
        if name == "pi" {
            errors.push(syn::Error::new_spanned(
                &name,
                "`pi` is reserved for π (write `PI` for the constant); rename the field",
            ));
            continue;
        }
        out.push(name);
    }
    (out, mistyped)
}

/// The joint variables are distinct, and none of them is a field (a field is a constant): the
/// names that no field may take.
fn check_joint_variable_names(
    joints: &[Attribute],
    rows: &[Option<(DhRow, Option<LitStr>)>],
    fields: &[Ident],
    errors: &mut Vec<syn::Error>,
) -> Vec<String> {
    let names: Vec<Option<&str>> = rows
        .iter()
        .map(|r| r.as_ref().and_then(|(row, _)| row.name.as_deref()))
        .collect();
    if let Err((i, kind)) = validate::distinct_joint_variables(&names) {
        let error = match rows[i].as_ref().and_then(|(_, lit)| lit.as_ref()) {
            Some(lit) => syn::Error::new(lit.span(), kind),
            None => syn::Error::new_spanned(&joints[i], kind),
        };
        errors.push(error);
    }
    let forbidden = validate::joint_variable_set(&names);
    for f in fields {
        if forbidden.contains(&f.to_string()) {
            errors.push(syn::Error::new_spanned(
                f,
                format!("field `{f}` is a joint variable (an argument `q`, `qd` or `qdd` of the generated functions), not a constant of the robot; rename it"),
            ));
        }
    }
    forbidden
}

/// `PrArm` → `pr_arm`.
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}
