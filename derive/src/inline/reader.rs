//! The reader of the `#[joint(...)]` attributes' values: keys, numbers and expressions, vectors
//! and the inertia, friction and rotor lists, each mistake collected as an error at its token.

use super::joint_keys;
use crate::rust_expr::Translator;
use crate::suggest::{closest, hint};
use denavit::expr::Expr;
use denavit::model::keys::{
    self, FRICTION as FRICTION_KEYS, INERTIA as INERTIA_KEYS, ROTOR as ROTOR_KEYS,
};
use denavit::model::{validate, Coulomb, DhRow, Friction, Inertial, JointType, Rotor};
use denavit::spatial::{M3, V3};
use std::collections::BTreeMap;
use syn::punctuated::Punctuated;
use syn::{Attribute, Lit, LitStr, Meta, Token};

/// Reads the attributes' values, collecting the errors.
pub(super) struct Reader<'r, 'a> {
    pub(super) tr: &'r mut Translator<'a>,
    pub(super) errors: &'r mut Vec<syn::Error>,
    /// The keys suggested for misspelt ones, so that a misspelt required key is one error.
    pub(super) suggested: Vec<String>,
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
            let joint = context == "#[joint(...)]";
            if joint && keys::FILE_ONLY_JOINT.contains(&key.as_str()) {
                self.error(
                    meta.path(),
                    format!("`{key}` is a key of a robot file's `[[joint]]`, not of {context}: describe such a robot in a file, `#[robot(file = \"...\")]`"),
                );
                continue;
            }
            if !known.contains(&key.as_str()) {
                let hint = if key == "type" && joint {
                    ": the joint type comes first, as a word: `#[joint(revolute, ...)]`".to_string()
                } else {
                    let close = closest(&key, known.iter().copied());
                    if let Some(k) = close {
                        self.suggested.push(k.to_string());
                    }
                    hint(close)
                };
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
    pub(super) fn vec3(&mut self, key: &str, e: &syn::Expr) -> Option<V3<Expr>> {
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
    pub(super) fn joint(&mut self, attr: &Attribute) -> Option<(DhRow, Option<LitStr>)> {
        let joint_keys = joint_keys();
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
        let (kind, rest) = self.joint_kind(metas, &joint_keys);
        if kind.is_none() && self.errors.len() == before {
            self.error(
                attr,
                "missing joint type: `#[joint(revolute, ...)]` or `#[joint(prismatic, ...)]`",
            );
        }
        let keys = self.keyed(rest, &joint_keys, "#[joint(...)]");
        if let Some(k) = kind {
            let (variable, own) = validate::own_variable(k);
            if let Some(m) = keys.get(variable) {
                self.error(m.path(), own);
            }
        }
        let name = keys.get("name").and_then(|m| self.joint_name(m));
        let theta = self.optional(&keys, "theta", Expr::zero());
        let d = self.optional(&keys, "d", Expr::zero());
        let a = self.optional(&keys, "a", Expr::zero());
        let alpha = self.optional(&keys, "alpha", Expr::zero());
        let offset = self.optional(&keys, "offset", Expr::zero());
        let mass = self.link_mass(&keys, attr);
        let com = match keys.get("com") {
            Some(m) => self
                .value("com", m, "[x, y, z]")
                .and_then(|v| self.vec3("com", v)),
            None => Some([Expr::zero(); 3]),
        };
        let inertia = match keys.get("inertia") {
            // As the file reader: numbers that no body can have are an error.
            Some(m) => self.inertia(m),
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

    /// The joint type among a `#[joint(...)]`'s words (`revolute`, `prismatic`), and the rest.
    fn joint_kind(
        &mut self,
        metas: Punctuated<Meta, Token![,]>,
        joint_keys: &[&str],
    ) -> (Option<JointType>, Punctuated<Meta, Token![,]>) {
        let mut kind: Option<JointType> = None;
        let mut rest = Punctuated::<Meta, Token![,]>::new();
        for meta in metas {
            let word = match &meta {
                Meta::Path(p) => p.get_ident().map(|i| i.to_string()),
                _ => None,
            };
            let Some(word) = word.filter(|w| !joint_keys.contains(&w.as_str())) else {
                rest.push(meta);
                continue;
            };
            let this = match word.as_str() {
                "revolute" => JointType::Revolute,
                "prismatic" => JointType::Prismatic,
                _ => {
                    let hint = match closest(&word, keys::JOINT_TYPES.iter().copied()) {
                        Some(t) => hint(Some(t)),
                        None => closest(&word, joint_keys.iter().copied())
                            .map_or(String::new(), |k| {
                                format!(", or did you mean the key `{k}`?")
                            }),
                    };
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
        (kind, rest)
    }

    /// The link's `mass`, required and not negative.
    fn link_mass(&mut self, keys: &BTreeMap<String, Meta>, attr: &Attribute) -> Option<Expr> {
        match keys.get("mass") {
            Some(m) => {
                let mass = self.scalar("mass", m);
                if let Some(Err(kind)) = mass.map(|x| validate::not_negative(x, "mass")) {
                    self.error(m, kind);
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
        }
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
        if let Err(kind) = validate::joint_name(&s.value()) {
            self.error(s, kind);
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
            if let Err(((i, j), kind)) = validate::symmetric(&out) {
                self.error(cells[i][j], kind);
                return None;
            }
            if let Err(fault) = validate::inertia(&out) {
                self.error(m, fault.kind);
                return None;
            }
            return Some(out);
        }
        let entries = self.list("inertia", m, "xx = ..., yy = ..., zz = ...")?;
        let keys = self.keyed(entries, &INERTIA_KEYS, "inertia(...)");
        let e: Vec<Option<Expr>> = INERTIA_KEYS
            .iter()
            .map(|k| self.optional(&keys, k, Expr::zero()))
            .collect();
        let [xx, yy, zz, xy, yz, xz] = [e[0]?, e[1]?, e[2]?, e[3]?, e[4]?, e[5]?];
        let inertia = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        if let Err(fault) = validate::inertia(&inertia) {
            match fault.entry.and_then(|k| keys.get(INERTIA_KEYS[k])) {
                Some(entry) => self.error(entry, fault.kind),
                None => self.error(m, fault.kind),
            }
            return None;
        }
        Some(inertia)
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
            Some(i) => {
                let inertia = self.scalar("inertia", i);
                if let Some(Err(kind)) = inertia.map(|x| validate::not_negative(x, "rotor inertia"))
                {
                    self.error(i, kind);
                    return None;
                }
                inertia
            }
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
