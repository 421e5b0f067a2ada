//! The value a generated function returns: its type, the matrices it is stored in, and where each
//! store goes. A symmetric matrix (B) is stored as its entries are computed: stored at the end,
//! every output value of a long function stays live to the end, and a mirrored entry was read back
//! from the entry just stored. The quadruped's floating-base B ran 3 % faster so, in both orders
//! of the A/B (BENCHMARKS.md, stop 32). The other outputs are stored at the end: stored as
//! computed, the UR5's ∂τ (blocks) and the Panda's regressor ran 2–5 % slower, τ and C q̇ (vectors)
//! the same.

use crate::emit::Output;
use crate::emit::{lit, matrix_type, vector_type};
use crate::ir::{Graph, NodeId, Op};
use proc_macro2::{TokenStream, TokenTree};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// The function's return type, its statements with the stores placed, and the value it returns.
pub(crate) fn returned(
    graph: &Graph,
    output: &Output,
    body: Vec<TokenStream>,
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
) -> (TokenStream, Vec<TokenStream>, TokenStream) {
    let mut stores: Vec<(TokenStream, TokenStream)> = Vec::new();
    let (ret, decls, build) = match output {
        Output::Vector(v) => {
            // Built at the end: stored as computed, τ and C q̇ of a quadruped ran at the same speed.
            let vals = v.iter().map(|id| &values[id]);
            let ty = vector_type(v.len());
            (ty.clone(), Vec::new(), quote!(<#ty>::from([#(#vals),*])))
        }
        Output::Matrix {
            rows,
            cols,
            symmetric,
            entries,
        } => {
            debug_assert!(
                !symmetric || lane_entries.is_empty(),
                "vector code adds to the entries of a full matrix"
            );
            stores = matrix_stores(
                graph,
                (*rows, *cols, *symmetric),
                entries,
                values,
                lane_entries,
            );
            let ty = matrix_type(*rows, *cols);
            (
                ty.clone(),
                vec![quote!(let mut m = <#ty>::zeros();)],
                quote!(m),
            )
        }
        Output::Blocks {
            rows,
            widths,
            entries,
        } => {
            let (types, decls);
            (types, decls, stores) = block_stores(graph, *rows, widths, entries, values);
            let names = (0..widths.len()).map(|k| format_ident!("m{}", k));
            (quote!((#(#types),*)), decls, quote!((#(#names),*)))
        }
    };
    // A symmetric matrix (B) is stored as its entries are computed, the others at the end (see
    // the module's first lines).
    match output {
        Output::Matrix {
            symmetric: true, ..
        } => (
            ret,
            decls.into_iter().chain(interleave(body, stores)).collect(),
            build,
        ),
        _ if decls.is_empty() => (ret, body, build),
        _ => {
            let sets = stores.into_iter().map(|(_, set)| set);
            (ret, body, quote!({ #(#decls)* #(#sets)* #build }))
        }
    }
}

/// A matrix's stores, each with the value it writes: the entries that are not zero (the matrix
/// starts at zero), a symmetric one's upper triangle written to both places, lane values added.
fn matrix_stores(
    graph: &Graph,
    (rows, cols, symmetric): (usize, usize, bool),
    entries: &[NodeId],
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
) -> Vec<(TokenStream, TokenStream)> {
    let mut stores = Vec::new();
    for i in 0..rows {
        for j in 0..cols {
            if symmetric && j < i {
                continue;
            }
            let id = entries[i * cols + j];
            let scalar = graph.nodes[id] != Op::Const(0.0);
            let v = match (scalar, lane_entries.get(&(i * cols + j))) {
                (false, None) => continue, // the matrix starts at zero
                (true, None) => values[&id].clone(),
                (false, Some(l)) => l.clone(),
                (true, Some(l)) => {
                    let s = &values[&id];
                    quote!(#s + #l)
                }
            };
            let (a, b) = (lit(i), lit(j));
            let store = if symmetric && j > i {
                quote!(m[(#a, #b)] = #v; m[(#b, #a)] = #v;)
            } else {
                quote!(m[(#a, #b)] = #v;)
            };
            stores.push((v, store));
        }
    }
    stores
}

/// Side-by-side matrices' types, declarations and stores (entries that are not zero).
#[allow(clippy::type_complexity)]
fn block_stores(
    graph: &Graph,
    rows: usize,
    widths: &[usize],
    entries: &[NodeId],
    values: &HashMap<NodeId, TokenStream>,
) -> (
    Vec<TokenStream>,
    Vec<TokenStream>,
    Vec<(TokenStream, TokenStream)>,
) {
    let mut stores = Vec::new();
    let cols: usize = widths.iter().sum();
    let (mut types, mut decls, mut start) = (Vec::new(), Vec::new(), 0);
    for (k, &w) in widths.iter().enumerate() {
        let name = format_ident!("m{}", k);
        let ty = matrix_type(rows, w);
        for i in 0..rows {
            for j in 0..w {
                let id = entries[i * cols + start + j];
                if graph.nodes[id] != Op::Const(0.0) {
                    let (v, a, b) = (values[&id].clone(), lit(i), lit(j));
                    stores.push((v.clone(), quote!(#name[(#a, #b)] = #v;)));
                }
            }
        }
        decls.push(quote!(let mut #name = <#ty>::zeros();));
        types.push(ty);
        start += w;
    }
    (types, decls, stores)
}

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
    fn a_zero_matrix_is_declared_and_returned() {
        let mut g = Graph::default();
        let zero = g.push(Op::Const(0.0));
        for symmetric in [false, true] {
            let output = Output::Matrix {
                rows: 2,
                cols: 2,
                entries: vec![zero; 4],
                symmetric,
            };
            let (_, body, build) =
                returned(&g, &output, Vec::new(), &HashMap::new(), &HashMap::new());
            let code = quote!(#(#body)* #build).to_string();
            assert!(code.contains("let mut m ="), "{code}");
            assert!(!code.contains("m ["), "{code}");
        }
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
