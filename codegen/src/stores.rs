//! Each store into a returned matrix placed right after the statement that computes its value.
//! Stored at the end, every output value of a long function stays live to the end, and LLVM
//! spills most of them to the stack and reloads them for the stores; stored as it is computed, a
//! value can die at once (measured on a quadruped's floating-base B: 5 % faster, and 4 % more
//! by writing a symmetric matrix's mirrored entry from the value, not by reading the entry back).

use proc_macro2::{TokenStream, TokenTree};
use std::collections::HashMap;

/// The names a statement `let PATTERN = VALUE;` binds (every identifier of its pattern but
/// `mut`); none for any other statement.
fn bound_names(stmt: &TokenStream) -> Vec<String> {
    let mut tokens = stmt.clone().into_iter();
    match tokens.next() {
        Some(TokenTree::Ident(l)) if l == "let" => {}
        _ => return Vec::new(),
    }
    let mut names = Vec::new();
    for t in tokens {
        match t {
            TokenTree::Punct(p) if p.as_char() == '=' => break,
            t => identifiers(&t, &mut names),
        }
    }
    names.retain(|n| n != "mut");
    names
}

/// Every identifier in a token tree, nested groups included.
fn identifiers(t: &TokenTree, out: &mut Vec<String>) {
    match t {
        TokenTree::Ident(i) => out.push(i.to_string()),
        TokenTree::Group(g) => g.stream().into_iter().for_each(|t| identifiers(&t, out)),
        _ => {}
    }
}

/// The statements with each store `(value, store)` after the last statement that binds a name
/// its value reads (first, when it reads none: an input or a constant). Stores keep their order
/// among themselves at one place.
pub(crate) fn interleave(
    stmts: Vec<TokenStream>,
    stores: Vec<(TokenStream, TokenStream)>,
) -> Vec<TokenStream> {
    let mut bound_at = HashMap::new();
    for (k, s) in stmts.iter().enumerate() {
        for name in bound_names(s) {
            bound_at.insert(name, k);
        }
    }
    // after[0]: before every statement; after[k + 1]: after statement k.
    let mut after: Vec<Vec<TokenStream>> = vec![Vec::new(); stmts.len() + 1];
    for (value, store) in stores {
        let mut names = Vec::new();
        value.into_iter().for_each(|t| identifiers(&t, &mut names));
        let place = names
            .iter()
            .filter_map(|n| bound_at.get(n))
            .max()
            .map_or(0, |k| k + 1);
        after[place].push(store);
    }
    let mut out = Vec::with_capacity(stmts.len() + after.iter().map(Vec::len).sum::<usize>());
    let mut after = after.into_iter();
    out.extend(after.next().into_iter().flatten());
    for (s, stores) in stmts.into_iter().zip(after) {
        out.push(s);
        out.extend(stores);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn text(v: &[TokenStream]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn each_store_follows_the_statement_of_its_value() {
        let stmts = vec![
            quote!(let ([s0, s1], [c0, c1]) = Self::__sin_cos4([q[0], q[1]]);),
            quote!(let v1 = s0 * c1;),
            quote!(let mut v2 = v1 + 1.0;),
        ];
        let stores = vec![
            (quote!(v2), quote!(m[(0, 1)] = v2;)),
            (quote!(0.5), quote!(m[(0, 0)] = 0.5;)),
            (quote!(v1 + c0), quote!(m[(1, 1)] = v1 + c0;)),
            (quote!(q[2]), quote!(m[(1, 0)] = q[2];)),
            (quote!(s1), quote!(m[(2, 2)] = s1;)),
        ];
        let out = text(&interleave(stmts, stores));
        let want = [
            "m [(0 , 0)] = 0.5 ;",
            "m [(1 , 0)] = q [2] ;",
            "let ([s0 , s1] , [c0 , c1]) = Self :: __sin_cos4 ([q [0] , q [1]]) ;",
            "m [(2 , 2)] = s1 ;",
            "let v1 = s0 * c1 ;",
            "m [(1 , 1)] = v1 + c0 ;",
            "let mut v2 = v1 + 1.0 ;",
            "m [(0 , 1)] = v2 ;",
        ];
        assert_eq!(out, want);
    }
}
