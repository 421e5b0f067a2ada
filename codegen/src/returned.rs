//! The value a generated function returns: its type, the matrices it is stored in, and where each
//! store goes. A symmetric matrix (B) is stored as its entries are computed: stored at the end,
//! every output value of a long function stays live to the end, and a mirrored entry was read back
//! from the entry just stored. The quadruped's floating-base B ran 3 % faster so, in both orders
//! of the A/B (BENCHMARKS.md, stop 32). The other outputs are built at the end, whole, as one
//! array (zeros included): stored as computed, the UR5's ∂τ (blocks) and the Panda's regressor
//! ran 2–5 % slower, τ and C q̇ (vectors) the same; zeroed and then written entry by entry, a
//! large matrix was built in the function's own frame and copied out (`literal`; the Allegro
//! hand's regressor 0.94 × the time, BENCHMARKS.md, stop 47).
//!
//! A large symmetric matrix with few operations per entry (a floating base's B) is bound by its
//! stores: Solo-12's B ran 16 % faster without its mirrored stores. Where it saves stores (`pack`),
//! such a matrix is written two entries at a time into uninitialised memory, every entry once
//! (zeros included), instead of zeroed first (four entries a store) and then written entry by
//! entry: Solo-12's B ran 13 % faster so and the floating arm's 2.5 %; the Panda's (dense, ten
//! operations per entry) ran 4 % slower and the Allegro hand's (block-diagonal: as many stores
//! either way) 2–10 % slower, and neither passes the test (BENCHMARKS.md, stop 33).

use crate::emit::Output;
use crate::emit::{lit, matrix_type, vector_type};
use crate::ir::{Graph, NodeId, Op};
use proc_macro2::{TokenStream, TokenTree};
use quote::quote;
use std::collections::HashMap;

/// Whether a symmetric n × n matrix of `operations` with `written` entries not zero (mirrored
/// ones counted) is written in pairs: fewer than four operations per entry (its stores bound it),
/// and pairs (n²/2 stores) at most three quarters of zeroing (n²/4) plus the entries.
pub(crate) fn pack(operations: usize, n: usize, written: usize) -> bool {
    let entries = n * n;
    operations < 4 * entries && 4 * entries.div_ceil(2) <= 3 * (entries.div_ceil(4) + written)
}

/// The function's return type, its statements with the stores placed, and the value it returns;
/// with `packed`, a symmetric matrix is written in pairs of entries (see the module's first lines).
pub(crate) fn returned(
    graph: &Graph,
    output: &Output,
    body: Vec<TokenStream>,
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
    packed: bool,
) -> (TokenStream, Vec<TokenStream>, TokenStream) {
    let Layout {
        ret,
        decls,
        build,
        stores,
    } = layout(graph, output, values, lane_entries, packed);
    // A symmetric matrix (B) is stored as its entries are computed, the others built whole at
    // the end (see the module's first lines).
    (
        ret,
        decls.into_iter().chain(interleave(body, stores)).collect(),
        build,
    )
}

/// A function's returned value laid out: its type, the declarations before the body (the matrices
/// and helpers), the value built at the end, and each entry's store (its value, the statement).
struct Layout {
    ret: TokenStream,
    decls: Vec<TokenStream>,
    build: TokenStream,
    stores: Vec<(TokenStream, TokenStream)>,
}

fn layout(
    graph: &Graph,
    output: &Output,
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
    packed: bool,
) -> Layout {
    let mut stores: Vec<(TokenStream, TokenStream)> = Vec::new();
    let (ret, decls, build) = match output {
        Output::Vector(v) => {
            // Built at the end: stored as computed, τ and C q̇ of a quadruped ran at the same speed.
            let vals = v.iter().enumerate().map(|(i, id)| {
                let value = entry_value(graph, *id, values, lane_entries.get(&i));
                match value {
                    Some(value) if i % 2 == 1 && computed(graph, *id) => {
                        quote!(::core::hint::black_box(#value))
                    }
                    Some(value) => value,
                    None => quote!(0.0),
                }
            });
            let ty = vector_type(v.len());
            (ty.clone(), Vec::new(), quote!(<#ty>::from([#(#vals),*])))
        }
        Output::Matrix {
            rows,
            cols,
            symmetric: true,
            entries,
        } if packed => {
            let ty = matrix_type(*rows, *cols);
            stores = pair_stores(graph, *rows, entries, values, lane_entries);
            let (r, c) = (lit(*rows), lit(*cols));
            (
                ty.clone(),
                vec![
                    store2_helper(),
                    quote!(let mut m = ::core::mem::MaybeUninit::<[[f64; #r]; #c]>::uninit();),
                    quote!(let m_entries = m.as_mut_ptr() as *mut f64;),
                ],
                // SAFETY: the pair stores write every entry of the array once (`pair_stores`).
                quote!(<#ty>::from_array_storage(::nalgebra::ArrayStorage(unsafe { m.assume_init() }))),
            )
        }
        Output::Matrix {
            rows,
            cols,
            symmetric: true,
            entries,
        } => {
            stores = matrix_stores(graph, (*rows, *cols), entries, values, lane_entries);
            let ty = matrix_type(*rows, *cols);
            (
                ty.clone(),
                vec![quote!(let mut m = <#ty>::zeros();)],
                quote!(m),
            )
        }
        Output::Matrix {
            rows,
            cols,
            entries,
            ..
        } => {
            let at = |i: usize, j: usize| i * cols + j;
            let ty = matrix_type(*rows, *cols);
            let build = literal(graph, (*rows, *cols), at, entries, values, lane_entries);
            (ty, Vec::new(), build)
        }
        Output::Blocks {
            rows,
            widths,
            entries,
        } => {
            let cols: usize = widths.iter().sum();
            let (mut types, mut builds, mut start) = (Vec::new(), Vec::new(), 0);
            for &w in widths.iter() {
                let at = |i: usize, j: usize| i * cols + start + j;
                types.push(matrix_type(*rows, w));
                builds.push(literal(
                    graph,
                    (*rows, w),
                    at,
                    entries,
                    values,
                    lane_entries,
                ));
                start += w;
            }
            (quote!((#(#types),*)), Vec::new(), quote!((#(#builds),*)))
        }
    };
    Layout {
        ret,
        decls,
        build,
        stores,
    }
}

/// Whether an entry is computed (not an input or a constant): a returned vector passes its
/// computed entries at odd places through `black_box`, so that no two computed entries are stored
/// side by side. Adjacent stores of a vector's entries are where LLVM's SLP vectoriser starts: it
/// then packed the sums behind them two by two into vectors and spent more on the packing than it
/// saved (the URDF Panda's τ 1060 instructions of assembly instead of 904 with the barrier, the
/// RX-90's C q̇ 941 instead of 770: A/B 0.958 and 0.921). Each barrier is a store and a load; a
/// `compiler_fence` between the stores does not stop the packing.
fn computed(graph: &Graph, id: NodeId) -> bool {
    !matches!(graph.nodes[id], Op::Const(_) | Op::Input(_))
}

/// An entry's value: its scalar node's, its lanes' (`lane_entries`, by row-major index), or the
/// sum of both; `None` for zero.
fn entry_value(
    graph: &Graph,
    id: NodeId,
    values: &HashMap<NodeId, TokenStream>,
    lanes: Option<&TokenStream>,
) -> Option<TokenStream> {
    let scalar = graph.nodes[id] != Op::Const(0.0);
    match (scalar, lanes) {
        (false, None) => None,
        (true, None) => Some(values[&id].clone()),
        (false, Some(l)) => Some(l.clone()),
        (true, Some(l)) => {
            let s = &values[&id];
            Some(quote!(#s + #l))
        }
    }
}

/// A symmetric n × n matrix's stores in column-major pairs of entries, every entry once (the
/// last alone when n² is odd), each pair after both its values: `__store2`.
fn pair_stores(
    graph: &Graph,
    n: usize,
    entries: &[NodeId],
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
) -> Vec<(TokenStream, TokenStream)> {
    // Entry k of the column-major array: row k % n, column k / n, from the upper triangle.
    let value = |k: usize| {
        let (i, j) = (k % n, k / n);
        let upper = i.min(j) * n + i.max(j);
        entry_value(graph, entries[upper], values, lane_entries.get(&upper))
            .unwrap_or_else(|| quote!(0.0))
    };
    (0..n * n)
        .step_by(2)
        .map(|k| {
            let (a, at) = (value(k), lit(k));
            if k + 1 < n * n {
                let b = value(k + 1);
                // SAFETY: entries k and k + 1 are inside the n × n array `m_entries` points to.
                (
                    quote!(#a #b),
                    quote!(unsafe { __store2(m_entries, #at, #a, #b) };),
                )
            } else {
                (a.clone(), quote!(unsafe { m_entries.add(#at).write(#a) };))
            }
        })
        .collect()
}

/// A symmetric matrix's stores, each with the value it writes: the entries of its upper triangle
/// that are not zero (the matrix starts at zero), each written to both places, lane values added.
fn matrix_stores(
    graph: &Graph,
    (rows, cols): (usize, usize),
    entries: &[NodeId],
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
) -> Vec<(TokenStream, TokenStream)> {
    let mut stores = Vec::new();
    for i in 0..rows {
        for j in 0..cols {
            if j < i {
                continue;
            }
            let k = i * cols + j;
            // The matrix starts at zero.
            let Some(v) = entry_value(graph, entries[k], values, lane_entries.get(&k)) else {
                continue;
            };
            let (a, b) = (lit(i), lit(j));
            let store = if j > i && lane_entries.contains_key(&k) {
                quote!({ let e = #v; m[(#a, #b)] = e; m[(#b, #a)] = e; })
            } else if j > i {
                quote!(m[(#a, #b)] = #v; m[(#b, #a)] = #v;)
            } else {
                quote!(m[(#a, #b)] = #v;)
            };
            stores.push((v, store));
        }
    }
    stores
}

/// A rows × cols matrix written whole as its column-major array, zeros included, entry (i, j)
/// being `entries[at(i, j)]`: the returned value is built in the caller's place. Zeroed first and
/// then written entry by entry, the Allegro hand's 16 × 126 regressor was built in the function's
/// own frame and copied out (250 loads and 250 stores of 64 bytes).
fn literal(
    graph: &Graph,
    (rows, cols): (usize, usize),
    at: impl Fn(usize, usize) -> usize,
    entries: &[NodeId],
    values: &HashMap<NodeId, TokenStream>,
    lane_entries: &HashMap<usize, TokenStream>,
) -> TokenStream {
    let columns = (0..cols).map(|j| {
        let column = (0..rows).map(|i| {
            let k = at(i, j);
            entry_value(graph, entries[k], values, lane_entries.get(&k))
                .unwrap_or_else(|| quote!(0.0))
        });
        quote!([#(#column),*])
    });
    // The matrix's type is the array's (R and C from its lengths).
    quote!(::nalgebra::SMatrix::from_array_storage(::nalgebra::ArrayStorage([#(#columns),*])))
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

/// `__store2`, declared in the function that writes a matrix in pairs (so that no other impl holds
/// `unsafe` code): entries k and k + 1 in one 16-byte store where the target has SSE2 (every
/// x86_64).
pub(crate) fn store2_helper() -> TokenStream {
    quote! {
        /// Entries k and k + 1 of the array `p` points to, a and b, in one store.
        ///
        /// # Safety
        ///
        /// `p.add(k + 1)` is inside the array.
        #[inline(always)]
        unsafe fn __store2(p: *mut f64, k: usize, a: f64, b: f64) {
            #[cfg(target_arch = "x86_64")]
            unsafe {
                ::core::arch::x86_64::_mm_storeu_pd(p.add(k), ::core::arch::x86_64::_mm_set_pd(b, a))
            }
            #[cfg(not(target_arch = "x86_64"))]
            unsafe {
                p.add(k).write(a);
                p.add(k + 1).write(b);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn text(v: &[TokenStream]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_zero_symmetric_matrix_is_declared_and_returned() {
        let mut g = Graph::default();
        let zero = g.push(Op::Const(0.0));
        let output = Output::Matrix {
            rows: 2,
            cols: 2,
            entries: vec![zero; 4],
            symmetric: true,
        };
        let (_, body, build) = returned(
            &g,
            &output,
            Vec::new(),
            &HashMap::new(),
            &HashMap::new(),
            false,
        );
        let code = quote!(#(#body)* #build).to_string();
        assert!(code.contains("let mut m ="), "{code}");
        assert!(!code.contains("m ["), "{code}");
    }

    /// A 2 × 3 matrix [[v1, 0, q], [0, v2, 0]] and side-by-side blocks of it are returned as
    /// their column-major arrays, zeros written, with no statement of their own.
    #[test]
    fn a_matrix_and_blocks_are_built_whole_in_column_order() {
        let mut g = Graph::default();
        let zero = g.push(Op::Const(0.0));
        let q = g.push(Op::Input(crate::emit::Input::Field("q".into())));
        let (x, y) = (g.push(Op::Const(2.0)), g.push(Op::Const(3.0)));
        let values: HashMap<NodeId, TokenStream> =
            [(x, quote!(v1)), (y, quote!(v2)), (q, quote!(q))]
                .into_iter()
                .collect();
        let entries = vec![x, zero, q, zero, y, zero];
        let matrix = Output::Matrix {
            rows: 2,
            cols: 3,
            entries: entries.clone(),
            symmetric: false,
        };
        let body = vec![quote!(let v1 = q[0];)];
        let (_, out, build) = returned(&g, &matrix, body.clone(), &values, &HashMap::new(), false);
        assert_eq!(text(&out), text(&body));
        let code = build.to_string().replace(' ', "");
        assert!(
            code.ends_with("ArrayStorage([[v1,0.0],[0.0,v2],[q,0.0]]))"),
            "{code}"
        );
        let blocks = Output::Blocks {
            rows: 2,
            widths: vec![1, 2],
            entries,
        };
        let (ret, out, build) =
            returned(&g, &blocks, body.clone(), &values, &HashMap::new(), false);
        assert_eq!(text(&out), text(&body));
        let (ret, code) = (
            ret.to_string().replace(' ', ""),
            build.to_string().replace(' ', ""),
        );
        assert!(
            ret.contains("SMatrix<f64,2,1>") && ret.contains("SMatrix<f64,2,2>"),
            "{ret}"
        );
        assert!(code.contains("ArrayStorage([[v1,0.0]]))"), "{code}");
        assert!(code.contains("ArrayStorage([[0.0,v2],[q,0.0]]))"), "{code}");
    }

    /// A returned vector passes its computed entries at odd places through the barrier, and no
    /// input or constant: [v1, q, v2, v3, 0, v4] has v3 and v4 behind `black_box`, the rest not.
    #[test]
    fn every_other_computed_entry_of_a_vector_is_behind_the_barrier() {
        let mut g = Graph::default();
        let zero = g.push(Op::Const(0.0));
        let q = g.push(Op::Input(crate::emit::Input::Field("q".into())));
        let sums: Vec<NodeId> = (0..4)
            .map(|k| g.push(Op::Add(k as f64, vec![(q, 2.0)])))
            .collect();
        let values: HashMap<NodeId, TokenStream> = sums
            .iter()
            .enumerate()
            .map(|(k, id)| (*id, format!("v{}", k + 1).parse().unwrap()))
            .chain([(q, quote!(q))])
            .collect();
        let output = Output::Vector(vec![sums[0], q, sums[1], sums[2], zero, sums[3]]);
        let (_, _, build) = returned(&g, &output, Vec::new(), &values, &HashMap::new(), false);
        let code = build.to_string().replace(' ', "");
        assert!(
            code.contains("[v1,q,v2,::core::hint::black_box(v3),0.0,::core::hint::black_box(v4)]"),
            "{code}"
        );
    }

    /// Packed, a symmetric 3 × 3 matrix writes its nine entries once each, in pairs, after the
    /// statements of their values, and returns the array it filled.
    #[test]
    fn a_packed_matrix_writes_every_entry_once() {
        let mut g = Graph::default();
        let zero = g.push(Op::Const(0.0));
        let (x, y) = (g.push(Op::Const(2.0)), g.push(Op::Const(3.0)));
        let values: HashMap<NodeId, TokenStream> =
            [(x, quote!(v1)), (y, quote!(v2))].into_iter().collect();
        // [[v1, v2, 0], [v2, 0, 0], [0, 0, v1]]: the lower triangle is never read.
        let output = Output::Matrix {
            rows: 3,
            cols: 3,
            entries: vec![x, y, zero, zero, zero, zero, zero, zero, x],
            symmetric: true,
        };
        let body = vec![quote!(let v1 = q[0];), quote!(let v2 = q[1];)];
        let (_, body, build) = returned(&g, &output, body, &values, &HashMap::new(), true);
        let out = text(&body[1..]);
        assert!(
            text(&body[..1])[0].contains("fn __store2"),
            "{:?}",
            text(&body)
        );
        let want = [
            "let mut m = :: core :: mem :: MaybeUninit :: < [[f64 ; 3] ; 3] > :: uninit () ;",
            "let m_entries = m . as_mut_ptr () as * mut f64 ;",
            "unsafe { __store2 (m_entries , 4 , 0.0 , 0.0) } ;",
            "unsafe { __store2 (m_entries , 6 , 0.0 , 0.0) } ;",
            "let v1 = q [0] ;",
            "unsafe { m_entries . add (8) . write (v1) } ;",
            "let v2 = q [1] ;",
            "unsafe { __store2 (m_entries , 0 , v1 , v2) } ;",
            "unsafe { __store2 (m_entries , 2 , 0.0 , v2) } ;",
        ];
        assert_eq!(out, want);
        assert!(build.to_string().contains("assume_init"), "{build}");
    }

    /// The pair test on the measured matrices: Solo-12's and the floating arm's B are written in
    /// pairs, the Panda's (compute-bound) and the Allegro hand's (no store saved) are not.
    #[test]
    fn pairs_where_they_save_stores_of_a_store_bound_matrix() {
        assert!(pack(744, 18, 196));
        assert!(pack(252, 9, 67));
        assert!(!pack(467, 7, 49));
        assert!(!pack(531, 16, 64));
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
