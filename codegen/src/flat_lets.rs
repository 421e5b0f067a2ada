//! Long function bodies with few nested scopes. Each `let` opens a lexical scope nested in the
//! previous one, and LLVM's debug-info emission recurses through them: a body of about 4 000
//! `let`s (a 30-joint humanoid's regressor) overflows rustc's stack in any build with debug
//! info. Past `LIMIT` statements, `let x = v;` becomes the assignment `x = v;` to a variable
//! declared, without a value, in a group `let (a, b, …);` at the top: one scope per `GROUP`
//! variables. The optimised code is the same (the variables are still assigned once).

use proc_macro2::{TokenStream, TokenTree};
use quote::quote;

/// Bodies up to this many statements are left as they are (every bundled robot's are).
pub(crate) const LIMIT: usize = 2048;
/// Variables per declaration.
const GROUP: usize = 256;

/// `let NAME = VALUE;` as (NAME, VALUE), for a plain binding without a type.
fn split_let(stmt: &TokenStream) -> Option<(TokenTree, TokenStream)> {
    let mut it = stmt.clone().into_iter();
    match (it.next(), it.next(), it.next()) {
        (
            Some(TokenTree::Ident(l)),
            Some(name @ TokenTree::Ident(_)),
            Some(TokenTree::Punct(eq)),
        ) if l == "let" && eq.as_char() == '=' && eq.spacing() == proc_macro2::Spacing::Alone => {
            let rest: Vec<TokenTree> = it.collect();
            match rest.split_last() {
                Some((TokenTree::Punct(semi), value)) if semi.as_char() == ';' => {
                    Some((name, value.iter().cloned().collect()))
                }
                _ => None,
            }
        }
        _ => None,
    }
}

/// The statements, with their `let`s turned into assignments to grouped declarations when there
/// are more than `LIMIT`.
pub(crate) fn flatten(stmts: Vec<TokenStream>) -> Vec<TokenStream> {
    if stmts.len() <= LIMIT {
        return stmts;
    }
    let mut names = Vec::new();
    let mut body = Vec::with_capacity(stmts.len());
    for s in stmts {
        match split_let(&s) {
            Some((name, value)) => {
                body.push(quote!(#name = #value;));
                names.push(name);
            }
            None => body.push(s),
        }
    }
    let mut out: Vec<TokenStream> = names
        .chunks(GROUP)
        .map(|group| quote!(let (#(#group,)*);))
        .collect();
    out.extend(body);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::format_ident;

    #[test]
    fn long_bodies_declare_their_variables_in_groups() {
        let n = LIMIT + 10;
        let stmts: Vec<TokenStream> = (0..n)
            .map(|k| {
                let v = format_ident!("v{}", k);
                quote!(let #v = 1.0 + 2.0;)
            })
            .collect();
        let short = flatten(stmts[..10].to_vec());
        assert_eq!(short[0].to_string(), "let v0 = 1.0 + 2.0 ;");
        let long = flatten(stmts);
        let groups = n.div_ceil(GROUP);
        assert_eq!(long.len(), n + groups);
        assert!(
            long[0].to_string().starts_with("let (v0 , v1 ,"),
            "{}",
            long[0]
        );
        assert_eq!(long[groups].to_string(), "v0 = 1.0 + 2.0 ;");
        // A statement that is not a plain `let` is kept.
        let mut odd: Vec<TokenStream> = (0..n).map(|_| quote!(let x: f64 = 1.0;)).collect();
        odd.push(quote!(foo();));
        let kept = flatten(odd);
        assert_eq!(kept.last().unwrap().to_string(), "foo () ;");
        assert_eq!(kept[0].to_string(), "let x : f64 = 1.0 ;");
    }
}
