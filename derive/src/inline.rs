//! The inline form: the `#[joint(...)]` attributes and the struct's `f64` fields → the DH table
//! (through the file reader's builder, `Robot::from_dh`) and the generated impl, with every
//! mistake collected as a compile error at the user's token.

use crate::rust_expr::Translator;
use crate::suggest::did_you_mean;
use denavit::dynamics::base::Parameterisation;
use denavit::expr::{constant_value, Expr};
use denavit::generate::generate_impl_tokens;
use denavit::model::{
    joint_variable_names, Convention, Coulomb, DhRow, Friction, Inertial, JointType, Robot, Rotor,
    RESERVED_NAMES,
};
use denavit::spatial::{M3, V3};
use proc_macro2::{Span, TokenStream};
use quote::{quote, ToTokens};
use std::collections::{BTreeMap, BTreeSet};
use syn::punctuated::Punctuated;
use syn::{Attribute, Ident, ItemStruct, Lit, LitStr, Meta, Token};

const KINDS: &[&str] = &["revolute", "prismatic"];
/// The keys of `#[joint(...)]`, as in the robot file's `[[joint]]` tables.
const JOINT_KEYS: &[&str] = &[
    "name", "theta", "d", "a", "alpha", "offset", "mass", "com", "inertia", "friction", "rotor",
];
/// The keys of `inertia(...)`, in the order xx, yy, zz, xy, yz, xz.
const INERTIA_KEYS: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "xz"];
const FRICTION_KEYS: &[&str] = &["viscous", "coulomb"];
const ROTOR_KEYS: &[&str] = &["inertia", "gear"];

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
    check_joint_variable_names(&rows, fields, reader.errors);
    for f in fields {
        let name = f.to_string();
        // A field suggested for an unknown name already has its error there.
        if !used.contains(&name)
            && !tr.suggested.contains(&name)
            && !is_joint_variable(&name, &rows)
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
    let robot = Robot::from_dh(
        &snake_case(&item.ident.to_string()),
        args.convention,
        gravity,
        rows,
    );
    let (code, model_fields) =
        match generate_impl_tokens(&robot, &item.ident.to_string(), args.parameters) {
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

fn is_joint_variable(name: &str, rows: &[Option<(DhRow, Option<LitStr>)>]) -> bool {
    (1..=rows.len()).any(|i| joint_variable_names(i, None).iter().any(|v| v == name))
        || rows.iter().flatten().any(|(row, _)| {
            row.name
                .as_deref()
                .is_some_and(|n| joint_variable_names(0, Some(n)).iter().any(|v| v == name))
        })
}

/// The joint variables are distinct, and none of them is a field (a field is a constant).
fn check_joint_variable_names(
    rows: &[Option<(DhRow, Option<LitStr>)>],
    fields: &[Ident],
    errors: &mut Vec<syn::Error>,
) {
    let mut seen: Vec<(String, usize)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let Some((row, lit)) = row else { continue };
        for v in joint_variable_names(i + 1, row.name.as_deref()) {
            if let Some((_, j)) = seen.iter().find(|(w, _)| *w == v) {
                let span = lit.as_ref().map_or(Span::call_site(), LitStr::span);
                errors.push(syn::Error::new(
                    span,
                    format!("joint variable `{v}` is already used by joint {j}"),
                ));
                break;
            }
            seen.push((v, i + 1));
        }
    }
    for f in fields {
        if is_joint_variable(&f.to_string(), rows) {
            errors.push(syn::Error::new_spanned(
                f,
                format!("field `{f}` is a joint variable (an argument `q`, `qd` or `qdd` of the generated functions), not a constant of the robot; rename it"),
            ));
        }
    }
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

/// Reads the attributes' values, collecting the errors.
struct Reader<'r, 'a> {
    tr: &'r mut Translator<'a>,
    errors: &'r mut Vec<syn::Error>,
    /// The keys suggested for misspelt ones, so that a misspelt required key is one error.
    suggested: Vec<String>,
}

impl Reader<'_, '_> {
    fn error(&mut self, at: impl quote::ToTokens, message: impl std::fmt::Display) {
        self.errors.push(syn::Error::new_spanned(at, message));
    }

    /// `key = value, ...` of a list; unknown and repeated keys are errors. `context` names the
    /// list in messages.
    fn keyed(
        &mut self,
        metas: Punctuated<Meta, Token![,]>,
        known: &[&str],
        context: &str,
    ) -> BTreeMap<String, Meta> {
        let mut out = BTreeMap::new();
        for meta in metas {
            let key = meta
                .path()
                .get_ident()
                .map(|i| i.to_string())
                .unwrap_or_default();
            if !known.contains(&key.as_str()) {
                let hint = if key == "type" && context == "#[joint(...)]" {
                    ": the joint type comes first, as a word: `#[joint(revolute, ...)]`".to_string()
                } else {
                    did_you_mean(&key, known.iter().copied())
                };
                if let Some(k) = hint.split('`').nth(1) {
                    self.suggested.push(k.to_string());
                }
                let path = quote::ToTokens::to_token_stream(meta.path());
                self.error(
                    meta.path(),
                    format!(
                        "unknown key `{}` in {context}{hint}",
                        path.to_string().replace(' ', "")
                    ),
                );
                continue;
            }
            if out.contains_key(&key) {
                self.error(meta.path(), format!("`{key}` is given twice in {context}"));
                continue;
            }
            out.insert(key, meta);
        }
        out
    }

    /// The value of `key = value`.
    fn value<'m>(&mut self, key: &str, meta: &'m Meta, hint: &str) -> Option<&'m syn::Expr> {
        match meta {
            Meta::NameValue(nv) => Some(&nv.value),
            _ => {
                self.error(meta, format!("`{key}` takes a value: `{key} = {hint}`"));
                None
            }
        }
    }

    /// The entries of `key(...)`.
    fn list(&mut self, key: &str, meta: &Meta, hint: &str) -> Option<Punctuated<Meta, Token![,]>> {
        match meta {
            Meta::List(l) => match l.parse_args_with(Punctuated::parse_terminated) {
                Ok(m) => Some(m),
                Err(e) => {
                    self.errors.push(e);
                    None
                }
            },
            _ => {
                self.error(meta, format!("`{key}` takes a list: `{key}({hint})`"));
                None
            }
        }
    }

    fn scalar(&mut self, key: &str, meta: &Meta) -> Option<Expr> {
        let v = self.value(key, meta, "...")?;
        self.tr.expr(v, self.errors)
    }

    fn optional(
        &mut self,
        keys: &BTreeMap<String, Meta>,
        key: &str,
        default: Expr,
    ) -> Option<Expr> {
        match keys.get(key) {
            Some(m) => self.scalar(key, m),
            None => Some(default),
        }
    }

    /// `[x, y, z]`.
    fn vec3(&mut self, key: &str, e: &syn::Expr) -> Option<V3<Expr>> {
        let elems = self.array(key, e, 3, "[x, y, z]")?;
        let v: Vec<Option<Expr>> = elems.iter().map(|x| self.tr.expr(x, self.errors)).collect();
        Some([v[0]?, v[1]?, v[2]?])
    }

    /// An array of `n` expressions.
    fn array<'e>(
        &mut self,
        key: &str,
        e: &'e syn::Expr,
        n: usize,
        form: &str,
    ) -> Option<Vec<&'e syn::Expr>> {
        match e {
            syn::Expr::Array(a) if a.elems.len() == n => Some(a.elems.iter().collect()),
            syn::Expr::Array(a) => {
                let k = a.elems.len();
                let plural = if k == 1 { "" } else { "s" };
                self.error(
                    e,
                    format!(
                        "`{key}` takes an array of {n} values `{form}`, found {k} value{plural}"
                    ),
                );
                None
            }
            _ => {
                self.error(
                    e,
                    format!("`{key}` takes an array of {n} values: `{key} = {form}`"),
                );
                None
            }
        }
    }

    /// One `#[joint(kind, key = value, ...)]`: the row and the joint's name as written.
    fn joint(&mut self, attr: &Attribute) -> Option<(DhRow, Option<LitStr>)> {
        let before = self.errors.len();
        self.suggested.clear();
        let metas = match &attr.meta {
            Meta::List(_) => {
                match attr.parse_args_with(Punctuated::<Meta, Token![,]>::parse_terminated) {
                    Ok(m) => m,
                    Err(e) => {
                        self.errors.push(e);
                        return None;
                    }
                }
            }
            _ => Punctuated::new(),
        };
        let mut kind: Option<JointType> = None;
        let mut rest = Punctuated::<Meta, Token![,]>::new();
        for meta in metas {
            let word = match &meta {
                Meta::Path(p) => p.get_ident().map(|i| i.to_string()),
                _ => None,
            };
            let Some(word) = word.filter(|w| !JOINT_KEYS.contains(&w.as_str())) else {
                rest.push(meta);
                continue;
            };
            let this = match word.as_str() {
                "revolute" => JointType::Revolute,
                "prismatic" => JointType::Prismatic,
                _ => {
                    let mut hint = did_you_mean(&word, KINDS.iter().copied());
                    if hint.is_empty() {
                        let key = did_you_mean(&word, JOINT_KEYS.iter().copied());
                        if !key.is_empty() {
                            hint = key.replace("did you mean `", "or did you mean the key `");
                        }
                    }
                    let msg = format!(
                        "unknown joint type `{word}`: expected `revolute` or `prismatic`{hint}"
                    );
                    self.error(&meta, msg);
                    continue;
                }
            };
            if kind.is_some() {
                self.error(&meta, "the joint type is given twice in #[joint(...)]");
                continue;
            }
            kind = Some(this);
        }
        if kind.is_none() && self.errors.len() == before {
            self.error(
                attr,
                "missing joint type: `#[joint(revolute, ...)]` or `#[joint(prismatic, ...)]`",
            );
        }
        let keys = self.keyed(rest, JOINT_KEYS, "#[joint(...)]");
        if let Some(k) = kind {
            let (variable, kind_name) = match k {
                JointType::Revolute => ("theta", "revolute"),
                JointType::Prismatic => ("d", "prismatic"),
            };
            if let Some(m) = keys.get(variable) {
                self.error(
                    m.path(),
                    format!(
                        "`{variable}` is the joint variable of a {kind_name} joint; use `offset`"
                    ),
                );
            }
        }
        let name = keys.get("name").and_then(|m| self.joint_name(m));
        let theta = self.optional(&keys, "theta", Expr::zero());
        let d = self.optional(&keys, "d", Expr::zero());
        let a = self.optional(&keys, "a", Expr::zero());
        let alpha = self.optional(&keys, "alpha", Expr::zero());
        let offset = self.optional(&keys, "offset", Expr::zero());
        let mass = match keys.get("mass") {
            Some(m) => {
                let mass = self.scalar("mass", m);
                if mass.is_some_and(|x| constant_value(x).is_some_and(|v| v < 0.0)) {
                    self.error(m, "negative mass");
                }
                mass
            }
            None => {
                if !self.suggested.iter().any(|k| k == "mass") {
                    self.error(
                        attr,
                        "missing `mass = ...` in #[joint(...)]: the mass of the joint's link",
                    );
                }
                None
            }
        };
        let com = match keys.get("com") {
            Some(m) => self
                .value("com", m, "[x, y, z]")
                .and_then(|v| self.vec3("com", v)),
            None => Some([Expr::zero(); 3]),
        };
        let inertia = match keys.get("inertia") {
            // As the file reader: numbers that no body can have are an error.
            Some(m) => match self.inertia(m) {
                Some(i) if denavit::model::inertia_semidefinite(&i) == Some(false) => {
                    self.error(m, "inertia is not positive semidefinite");
                    None
                }
                other => other,
            },
            None => Some([[Expr::zero(); 3]; 3]),
        };
        let friction = keys.get("friction").map(|m| self.friction(m));
        let rotor = keys.get("rotor").map(|m| self.rotor(m));
        if self.errors.len() > before {
            return None;
        }
        let row = DhRow {
            kind: kind?,
            name: name.as_ref().map(LitStr::value),
            theta: theta?,
            d: d?,
            a: a?,
            alpha: alpha?,
            offset: offset?,
            link: Inertial {
                mass: mass?,
                com: com?,
                inertia: inertia?,
            },
            friction: friction.flatten(),
            rotor: rotor.flatten(),
        };
        Some((row, name))
    }

    fn joint_name(&mut self, m: &Meta) -> Option<LitStr> {
        let v = self.value("name", m, "\"...\"")?;
        let syn::Expr::Lit(syn::ExprLit {
            lit: Lit::Str(s), ..
        }) = v
        else {
            self.error(v, "`name` takes a string: `name = \"theta1\"`");
            return None;
        };
        let name = s.value();
        if syn::parse_str::<Ident>(&name).is_err() {
            self.error(s, format!("joint name `{name}` is not an identifier"));
            return None;
        }
        if RESERVED_NAMES.contains(&name.as_str()) {
            self.error(
                s,
                format!("`{name}` is a reserved name and cannot name a joint"),
            );
            return None;
        }
        Some(s.clone())
    }

    /// `inertia(xx = ..., ...)` (missing entries are 0) or a symmetric `[[..], [..], [..]]`.
    fn inertia(&mut self, m: &Meta) -> Option<M3<Expr>> {
        if let Meta::NameValue(nv) = m {
            let rows = self.array(
                "inertia",
                &nv.value,
                3,
                "[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]",
            )?;
            let mut out = [[Expr::zero(); 3]; 3];
            let mut cells: Vec<Vec<&syn::Expr>> = Vec::new();
            let mut ok = true;
            for (i, r) in rows.into_iter().enumerate() {
                let Some(row) = self.array("inertia", r, 3, "[a, b, c]") else {
                    ok = false;
                    continue;
                };
                for (j, x) in row.iter().enumerate() {
                    match self.tr.expr(x, self.errors) {
                        Some(v) => out[i][j] = v,
                        None => ok = false,
                    }
                }
                cells.push(row);
            }
            if !ok {
                return None;
            }
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                if out[i][j] != out[j][i] {
                    self.error(
                        cells[j][i],
                        format!(
                            "inertia is not symmetric: [{i}][{j}] = {} but [{j}][{i}] = {}",
                            out[i][j], out[j][i]
                        ),
                    );
                    return None;
                }
            }
            return Some(out);
        }
        let entries = self.list("inertia", m, "xx = ..., yy = ..., zz = ...")?;
        let keys = self.keyed(entries, &INERTIA_KEYS, "inertia(...)");
        let e: Vec<Option<Expr>> = INERTIA_KEYS
            .iter()
            .map(|k| self.optional(&keys, k, Expr::zero()))
            .collect();
        for (k, v) in INERTIA_KEYS.iter().zip(&e).take(3) {
            if v.is_some_and(|x| constant_value(x).is_some_and(|x| x < 0.0)) {
                self.error(&keys[*k], format!("negative inertia: `{k}`"));
                return None;
            }
        }
        let [xx, yy, zz, xy, yz, xz] = [e[0]?, e[1]?, e[2]?, e[3]?, e[4]?, e[5]?];
        Some([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    }

    /// `friction(viscous = ..., coulomb = ... | [positive, negative])`.
    fn friction(&mut self, m: &Meta) -> Option<Friction> {
        let entries = self.list("friction", m, "viscous = ..., coulomb = ...")?;
        let keys = self.keyed(entries, FRICTION_KEYS, "friction(...)");
        let viscous = self.optional(&keys, "viscous", Expr::zero());
        let coulomb = match keys.get("coulomb") {
            None => Some(Coulomb::Symmetric(Expr::zero())),
            Some(c) => match self.value("coulomb", c, "... or [positive, negative]") {
                Some(v @ syn::Expr::Array(_)) => {
                    let pair = self.array("coulomb", v, 2, "[positive, negative]");
                    pair.and_then(|p| {
                        let (x, y) = (
                            self.tr.expr(p[0], self.errors),
                            self.tr.expr(p[1], self.errors),
                        );
                        Some(Coulomb::Asymmetric {
                            positive: x?,
                            negative: y?,
                        })
                    })
                }
                Some(v) => self.tr.expr(v, self.errors).map(Coulomb::Symmetric),
                None => None,
            },
        };
        Some(Friction {
            viscous: viscous?,
            coulomb: coulomb?,
        })
    }

    /// `rotor(inertia = ..., gear = ...)`; the gear ratio defaults to 1.
    fn rotor(&mut self, m: &Meta) -> Option<Rotor> {
        let entries = self.list("rotor", m, "inertia = ..., gear = ...")?;
        let keys = self.keyed(entries, ROTOR_KEYS, "rotor(...)");
        let inertia = match keys.get("inertia") {
            Some(i) => self.scalar("inertia", i),
            None => {
                self.error(
                    m,
                    "missing `inertia = ...` in rotor(...): the rotor's inertia",
                );
                None
            }
        };
        let gear = self.optional(&keys, "gear", Expr::one());
        Some(Rotor {
            inertia: inertia?,
            gear: gear?,
        })
    }
}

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
