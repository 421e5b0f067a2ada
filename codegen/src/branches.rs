//! A symmetric matrix's function (B) split by the branches of a tree: the statements that read the
//! inputs of one branch only (a leg, a finger) go into a helper of their own, never inlined, that
//! stores its entries and returns the values the rest needs. One long body lets LLVM interleave
//! the branches and keep many values live; split, a quadruped's floating-base B (1 164
//! operations) ran 15 % faster, but Solo-12's (744) and the Allegro hand's (531) 21 % slower, the
//! calls and the values passed costing more than they save (BENCHMARKS.md, stop 33): only bodies
//! of `LONG` operations or more are split. The statements are read as tokens: the names they
//! define and use (the function's prefix) and the input entries they read (`q[7]`). A matrix
//! written in pairs (`returned.rs`) is written by its helpers through its pointer: they are
//! `unsafe fn`s, called on that pointer only.

use crate::emit::Input;
use proc_macro2::{Delimiter, Ident, Span, TokenStream, TokenTree};
use quote::{format_ident, quote};
use std::collections::{BTreeSet, HashMap};

/// The operations (multiplications and additions) from which a body is split.
pub(crate) const LONG: usize = 1000;

/// A statement's parts: none (constants), one branch, or `SHARED` among others.
type Parts = BTreeSet<usize>;
/// The part of an input read by no branch (a base's pose).
const SHARED: usize = usize::MAX;

/// What one statement defines, uses and reads.
struct Scanned {
    /// The names it binds (`let`), each with the parts of its own value when the statement binds
    /// lanes (`let ([s0, s1], [c0, c1]) = Self::__sin_cos4([q[7], q[9]])`: s0 and c0 read q[7]).
    defined: Vec<(String, Parts)>,
    parts: Parts,
}

/// The function's body split: the body that calls the helpers, and the helpers.
pub(crate) struct Split {
    pub body: Vec<TokenStream>,
    pub helpers: Vec<TokenStream>,
}

/// What the split needs of the function.
pub(crate) struct Signature<'a> {
    pub name: &'a str,
    /// The function's arguments (`q: &SVector<f64, 19>`) and their names.
    pub args: &'a [TokenStream],
    pub arg_names: &'a [&'static str],
    /// The returned matrix's type (the helpers take `m: &mut` it).
    pub ret: &'a TokenStream,
    /// The matrix is written in pairs into the array `m_entries` points to (`returned.rs`): the
    /// helpers take that pointer and declare `__store2`.
    pub packed: bool,
    /// The local names' prefix (`v5_`).
    pub prefix: &'a str,
}

/// `body` split by `branches` (each the inputs of one branch); `build` is what the function
/// returns (its names stay in the calling body). The body back unchanged when no branch has a
/// statement of its own.
pub(crate) fn split(
    body: Vec<TokenStream>,
    build: &TokenStream,
    branches: &[Vec<Input>],
    sig: &Signature,
) -> Result<Split, Vec<TokenStream>> {
    let (owner, defined_by) = owners(&body, branches, sig);
    if owner.iter().all(Option::is_none) {
        return Err(body);
    }
    let (exports, imports, uses_export) = crossings(
        &body,
        build,
        &owner,
        &defined_by,
        branches.len(),
        sig.prefix,
    );
    let mut helpers = Vec::new();
    let mut calls = Vec::new();
    for (k, (exports, imports)) in exports.iter().zip(&imports).enumerate() {
        let stmts: Vec<TokenStream> = body
            .iter()
            .zip(&owner)
            .filter(|(_, o)| **o == Some(k))
            .map(|(s, _)| s.clone())
            .collect();
        if stmts.is_empty() {
            continue;
        }
        let (helper, call) = helper(k, stmts, exports, imports, sig);
        helpers.push(helper);
        calls.push(call);
    }
    // The calling body: what the helpers need, the calls, then what reads their values.
    let mut before = Vec::new();
    let mut after = Vec::new();
    for ((s, o), late) in body.into_iter().zip(owner).zip(uses_export) {
        match (o, late) {
            (Some(_), _) => {}
            (None, false) => before.push(s),
            (None, true) => after.push(s),
        }
    }
    before.extend(calls);
    before.extend(after);
    Ok(Split {
        body: before,
        helpers,
    })
}

/// Each statement's branch (`None`: the calling body's) and the names it defines.
fn owners(
    body: &[TokenStream],
    branches: &[Vec<Input>],
    sig: &Signature,
) -> (Vec<Option<usize>>, Vec<Vec<String>>) {
    let branch_of: HashMap<(&str, usize), usize> = branches
        .iter()
        .enumerate()
        .flat_map(|(k, b)| {
            b.iter().filter_map(move |i| match i {
                Input::Entry(name, e) => Some(((*name, *e), k)),
                _ => None,
            })
        })
        .collect();
    let mut parts_of: HashMap<String, Parts> = HashMap::new();
    let mut owner: Vec<Option<usize>> = Vec::with_capacity(body.len());
    let mut defined_by: Vec<Vec<String>> = Vec::with_capacity(body.len());
    for s in body {
        let scanned = scan(s, sig, &branch_of, &parts_of);
        // A binding of lanes stays in the calling body; its names carry their own parts.
        let lanes = scanned.defined.len() > 1;
        owner.push(match scanned.parts.iter().collect::<Vec<_>>()[..] {
            [&k] if k != SHARED && !lanes => Some(k),
            _ => None,
        });
        defined_by.push(scanned.defined.iter().map(|(n, _)| n.clone()).collect());
        parts_of.extend(scanned.defined);
    }
    (owner, defined_by)
}

/// The names that cross between the helpers and the calling body: per branch the names its
/// helper defines that the calling body (or `build`) reads, in order of definition, and the
/// names the calling body defines that it reads; per statement whether it reads a helper's
/// value, directly or through another statement (it then goes after the calls).
fn crossings(
    body: &[TokenStream],
    build: &TokenStream,
    owner: &[Option<usize>],
    defined_by: &[Vec<String>],
    branches: usize,
    prefix: &str,
) -> (Vec<Vec<String>>, Vec<Vec<String>>, Vec<bool>) {
    let defining: HashMap<&str, usize> = defined_by
        .iter()
        .enumerate()
        .flat_map(|(i, names)| names.iter().map(move |n| (n.as_str(), i)))
        .collect();
    let mut exports: Vec<Vec<String>> = vec![Vec::new(); branches];
    let mut imports: Vec<Vec<String>> = vec![Vec::new(); branches];
    let mut uses_export = vec![false; body.len()];
    for (i, s) in body.iter().enumerate() {
        for n in names_used(s, prefix) {
            let Some(&d) = defining.get(n.as_str()) else {
                continue;
            };
            match (owner[d], owner[i]) {
                (Some(k), None) => {
                    push_once(&mut exports[k], n);
                    uses_export[i] = true;
                }
                (None, Some(k)) => push_once(&mut imports[k], n),
                (None, None) => uses_export[i] |= uses_export[d],
                (Some(_), Some(_)) => {}
            }
        }
    }
    for n in names_used(build, prefix) {
        if let Some(k) = defining.get(n.as_str()).and_then(|&d| owner[d]) {
            push_once(&mut exports[k], n);
        }
    }
    (exports, imports, uses_export)
}

fn push_once(v: &mut Vec<String>, n: String) {
    if !v.contains(&n) {
        v.push(n);
    }
}

/// Helper k and the statement that calls it.
fn helper(
    k: usize,
    stmts: Vec<TokenStream>,
    exports: &[String],
    imports: &[String],
    sig: &Signature,
) -> (TokenStream, TokenStream) {
    let name = format_ident!("__{}_branch{}", sig.name, k);
    let ident = |n: &String| Ident::new(n, Span::call_site());
    let (exports, imports): (Vec<Ident>, Vec<Ident>) = (
        exports.iter().map(ident).collect(),
        imports.iter().map(ident).collect(),
    );
    let count = crate::emit::lit(exports.len());
    let (args, ret) = (sig.args, sig.ret);
    let arg_names: Vec<Ident> = sig
        .arg_names
        .iter()
        .map(|a| format_ident!("{}", a))
        .collect();
    let mut stmts = crate::flat_lets::flatten(stmts);
    // Packed, the helper writes through the matrix's pointer: an `unsafe fn`, called on it only.
    let (out, out_arg, unsafety) = if sig.packed {
        stmts.insert(0, crate::returned::store2_helper());
        (
            quote!(m_entries: *mut f64),
            quote!(m_entries),
            quote!(unsafe),
        )
    } else {
        (quote!(m: &mut #ret), quote!(&mut m), quote!())
    };
    let doc = format!(
        " `{}`'s statements that read branch {k} of the tree only.",
        sig.name
    );
    (
        quote! {
            #[doc = #doc]
            #[inline(never)]
            #[allow(unused_variables)]
            #unsafety fn #name(&self, #(#args,)* #(#imports: f64,)* #out) -> [f64; #count] {
                #(#stmts)*
                [#(#exports),*]
            }
        },
        quote!(let [#(#exports),*] = #unsafety { self.#name(#(#arg_names,)* #(#imports,)* #out_arg) };),
    )
}

/// The names with the prefix a statement reads (after its `=` when it binds).
fn names_used(s: &TokenStream, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    walk(value_of(s), &mut |t| {
        if let TokenTree::Ident(i) = t {
            let n = i.to_string();
            if n.starts_with(prefix) {
                out.push(n);
            }
        }
    });
    out
}

/// A `let` statement's value (the tokens after its first `=`), any other statement whole.
fn value_of(s: &TokenStream) -> TokenStream {
    let tokens: Vec<TokenTree> = s.clone().into_iter().collect();
    match tokens.first() {
        Some(TokenTree::Ident(l)) if l == "let" => {
            let eq = tokens.iter().position(is_assign).unwrap_or(tokens.len());
            tokens[eq.min(tokens.len())..].iter().cloned().collect()
        }
        _ => s.clone(),
    }
}

fn is_assign(t: &TokenTree) -> bool {
    matches!(t, TokenTree::Punct(p) if p.as_char() == '=' && p.spacing() == proc_macro2::Spacing::Alone)
}

/// Every token, into groups.
fn walk(s: TokenStream, f: &mut impl FnMut(&TokenTree)) {
    for t in s {
        if let TokenTree::Group(g) = &t {
            walk(g.stream(), f);
        }
        f(&t);
    }
}

/// The parts of what `s` reads: input entries (`q[7]`) by their branch, names by theirs.
fn parts_read(
    s: TokenStream,
    sig: &Signature,
    branch_of: &HashMap<(&str, usize), usize>,
    parts_of: &HashMap<String, Parts>,
) -> Parts {
    let mut parts = Parts::new();
    let tokens: Vec<TokenTree> = s.into_iter().collect();
    for (i, t) in tokens.iter().enumerate() {
        match t {
            TokenTree::Group(g) => parts.extend(parts_read(g.stream(), sig, branch_of, parts_of)),
            TokenTree::Ident(id) => {
                let n = id.to_string();
                if let Some(p) = parts_of.get(&n) {
                    parts.extend(p.iter().copied());
                } else if let Some(arg) = sig.arg_names.iter().find(|a| **a == n) {
                    // `q[7]`: the entry's branch; the whole argument or another use: shared.
                    let entry = match tokens.get(i + 1) {
                        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Bracket => {
                            g.stream().to_string().trim().parse::<usize>().ok()
                        }
                        _ => None,
                    };
                    parts.insert(
                        entry
                            .and_then(|e| branch_of.get(&(*arg, e)).copied())
                            .unwrap_or(SHARED),
                    );
                }
            }
            _ => {}
        }
    }
    parts
}

/// One statement scanned.
fn scan(
    s: &TokenStream,
    sig: &Signature,
    branch_of: &HashMap<(&str, usize), usize>,
    parts_of: &HashMap<String, Parts>,
) -> Scanned {
    let tokens: Vec<TokenTree> = s.clone().into_iter().collect();
    let parts = parts_read(value_of(s), sig, branch_of, parts_of);
    let is_let = matches!(tokens.first(), Some(TokenTree::Ident(l)) if l == "let");
    if !is_let {
        return Scanned {
            defined: Vec::new(),
            parts,
        };
    }
    let eq = tokens.iter().position(is_assign).unwrap_or(tokens.len());
    let pattern: Vec<TokenTree> = tokens[1..eq].to_vec();
    match pattern.as_slice() {
        [TokenTree::Group(g)] if g.delimiter() == Delimiter::Parenthesis => {
            // Lanes: `([a, b, …], [c, d, …])` = a call on `[x, y, …]`: a and c read x.
            let lists: Vec<Vec<String>> = g
                .stream()
                .into_iter()
                .filter_map(|t| match t {
                    TokenTree::Group(b) if b.delimiter() == Delimiter::Bracket => Some(
                        b.stream()
                            .into_iter()
                            .filter_map(|t| match t {
                                TokenTree::Ident(i) => Some(i.to_string()),
                                _ => None,
                            })
                            .collect(),
                    ),
                    _ => None,
                })
                .collect();
            let lanes = lane_items(&tokens[eq..]);
            let defined = lists
                .iter()
                .flat_map(|list| {
                    list.iter().enumerate().map(|(k, n)| {
                        let p = match &lanes {
                            Some(items) if items.len() == list.len() => {
                                parts_read(items[k].clone(), sig, branch_of, parts_of)
                            }
                            _ => parts.clone(),
                        };
                        (n.clone(), p)
                    })
                })
                .collect();
            Scanned { defined, parts }
        }
        _ => {
            let names = pattern.iter().filter_map(|t| match t {
                TokenTree::Ident(i) if i != "mut" => Some(i.to_string()),
                _ => None,
            });
            Scanned {
                defined: names.map(|n| (n, parts.clone())).collect(),
                parts,
            }
        }
    }
}

/// The items of the first bracket group in a call's arguments (`f([x, y])`), split at commas.
fn lane_items(value: &[TokenTree]) -> Option<Vec<TokenStream>> {
    let args = value.iter().find_map(|t| match t {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Parenthesis => Some(g.stream()),
        _ => None,
    })?;
    let list = args.into_iter().find_map(|t| match t {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Bracket => Some(g.stream()),
        _ => None,
    })?;
    let mut items = vec![TokenStream::new()];
    for t in list {
        match &t {
            TokenTree::Punct(p) if p.as_char() == ',' => items.push(TokenStream::new()),
            _ => items.last_mut().expect("one item at least").extend([t]),
        }
    }
    items.retain(|i| !i.is_empty());
    Some(items)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sig<'a>(args: &'a [TokenStream], ret: &'a TokenStream) -> Signature<'a> {
        Signature {
            name: "mass_matrix",
            args,
            arg_names: &["q"],
            ret,
            packed: false,
            prefix: "v0_",
        }
    }

    #[test]
    fn each_branch_gets_the_statements_that_read_it_only() {
        let body = vec![
            quote!(let mut m = M::zeros();),
            quote!(let ([v0_s1, v0_s2], [v0_c1, v0_c2]) = Self::__sin_cos4([q[1], q[2]]);),
            quote!(let v0_3 = v0_s1 * 2.0;),
            quote!(m[(1, 1)] = v0_3;),
            quote!(let v0_4 = v0_c2 + v0_s2;),
            quote!(let v0_5 = v0_3 + v0_4;),
            quote!(m[(0, 0)] = v0_5;),
        ];
        let branches = vec![vec![Input::Entry("q", 1)], vec![Input::Entry("q", 2)]];
        let (args, ret) = (vec![quote!(q: &V)], quote!(M));
        let Ok(s) = split(body, &quote!(m), &branches, &sig(&args, &ret)) else {
            panic!("no split")
        };
        assert_eq!(s.helpers.len(), 2);
        let text: Vec<String> = s.body.iter().map(|t| t.to_string()).collect();
        // The zeros and the lanes first, the two calls, then the sum that reads both branches.
        assert!(text[0].starts_with("let mut m"), "{text:?}");
        assert!(text[1].contains("__sin_cos4"), "{text:?}");
        assert!(text[2].contains("__mass_matrix_branch0"), "{text:?}");
        assert!(text[2].contains("let [v0_3]"), "{text:?}");
        assert!(text[2].contains("v0_s1"), "the helper imports s1: {text:?}");
        assert!(text[3].contains("__mass_matrix_branch1"), "{text:?}");
        assert!(text[4].contains("v0_5"), "{text:?}");
        assert_eq!(text.len(), 6, "{text:?}");
        let helper0 = s.helpers[0].to_string();
        assert!(helper0.contains("m [(1 , 1)] = v0_3"), "{helper0}");
        assert!(!helper0.contains("v0_4"), "{helper0}");
    }

    #[test]
    fn a_body_that_reads_every_branch_at_once_is_not_split() {
        let body = vec![
            quote!(let mut m = M::zeros();),
            quote!(let v0_1 = q[1] * q[2];),
            quote!(m[(0, 0)] = v0_1;),
        ];
        let branches = vec![vec![Input::Entry("q", 1)], vec![Input::Entry("q", 2)]];
        let (args, ret) = (vec![quote!(q: &V)], quote!(M));
        assert!(split(body, &quote!(m), &branches, &sig(&args, &ret)).is_err());
    }
}
