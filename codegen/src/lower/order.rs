//! The order of a function's `let` statements. LLVM keeps a long straight-line body close to
//! the order it is written in, and the graph builds its nodes link after link of a recursion:
//! a value can then wait a long way from its producer to its last use, holding a register (or,
//! past the 32 of AVX-512, a stack slot) all the while. Sorted by their latest start (the
//! longest chain of latencies from a statement to the function's end, counted back from the
//! end), values are computed just before the chains that need them; that order is taken where
//! it keeps at least an eighth fewer values live at once than the given one, not elsewhere (the
//! Puma's τ, 59 live values either way, ran 1.03–1.09 × the time in it in three runs of four).
//! A/B (BENCHMARKS.md, stop 40): the RX-90's C q̇ 85 → 54 live values, 0.94 × the time; the
//! generic 6R's τ 75 → 60, 0.98.

use proc_macro2::{TokenStream, TokenTree};
use std::collections::HashMap;

/// `stmts` (`let`s, every value before its uses) in their latest-start order where that keeps
/// at least an eighth fewer values live at once, else as given; `ready[i]` is the cycle
/// statement i's value is ready (the lowering's latency estimate).
pub(super) fn by_register_pressure(stmts: Vec<TokenStream>, ready: &[u32]) -> Vec<TokenStream> {
    debug_assert_eq!(stmts.len(), ready.len());
    let inputs = inputs(&stmts);
    let order = latest_start(&inputs, ready);
    let given: Vec<usize> = (0..stmts.len()).collect();
    if 8 * most_live(&order, &inputs) > 7 * most_live(&given, &inputs) {
        return stmts;
    }
    let mut stmts: Vec<Option<TokenStream>> = stmts.into_iter().map(Some).collect();
    order
        .into_iter()
        .map(|i| stmts[i].take().expect("each once"))
        .collect()
}

/// For each statement, the earlier statements whose values it reads.
fn inputs(stmts: &[TokenStream]) -> Vec<Vec<usize>> {
    let mut defined: HashMap<String, usize> = HashMap::new();
    let mut inputs: Vec<Vec<usize>> = Vec::with_capacity(stmts.len());
    for (i, stmt) in stmts.iter().enumerate() {
        let (pattern, value) = split(stmt);
        let mut uses = Vec::new();
        idents(value, &mut |name| {
            if let Some(&j) = defined.get(name) {
                uses.push(j);
            }
        });
        uses.sort_unstable();
        uses.dedup();
        inputs.push(uses);
        idents(pattern, &mut |name| {
            defined.insert(name.to_string(), i);
        });
    }
    inputs
}

/// The statements sorted by their latest start, ties in their given order. A statement's
/// latency is what it adds to its latest input, at least one cycle, so every value still comes
/// before its uses.
fn latest_start(inputs: &[Vec<usize>], ready: &[u32]) -> Vec<usize> {
    let n = inputs.len();
    let latency = |i: usize| {
        let start = inputs[i].iter().map(|&j| ready[j]).max().unwrap_or(0);
        ready[i].saturating_sub(start).max(1)
    };
    // Height: the longest chain of latencies from a statement's start to the end.
    let mut height = vec![0u32; n];
    let mut longest_use = vec![0u32; n];
    for i in (0..n).rev() {
        height[i] = latency(i) + longest_use[i];
        for &j in &inputs[i] {
            longest_use[j] = longest_use[j].max(height[i]);
        }
    }
    let end = height.iter().copied().max().unwrap_or(0);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (end - height[i], i));
    order
}

/// The most values live at once when the statements run in `order`: a value is live from its
/// statement to its last use (to the end where nothing in the body uses it: an output).
fn most_live(order: &[usize], inputs: &[Vec<usize>]) -> usize {
    let n = order.len();
    let mut at = vec![0; n];
    for (k, &i) in order.iter().enumerate() {
        at[i] = k;
    }
    let mut last = vec![n; n];
    let mut used = vec![false; n];
    for (i, uses) in inputs.iter().enumerate() {
        for &j in uses {
            last[j] = if used[j] { last[j].max(at[i]) } else { at[i] };
            used[j] = true;
        }
    }
    // +1 where a value is born, −1 after its last use.
    let mut change = vec![0i64; n + 2];
    for i in 0..n {
        change[at[i]] += 1;
        change[last[i] + 1] -= 1;
    }
    let (mut live, mut most) = (0i64, 0i64);
    for c in change {
        live += c;
        most = most.max(live);
    }
    most as usize
}

/// A `let` statement's pattern and value: the tokens before its top-level `=` and after it.
fn split(stmt: &TokenStream) -> (Vec<TokenTree>, Vec<TokenTree>) {
    let tokens: Vec<TokenTree> = stmt.clone().into_iter().collect();
    let eq = tokens
        .iter()
        .position(|t| matches!(t, TokenTree::Punct(p) if p.as_char() == '='))
        .unwrap_or(0);
    let (pattern, value) = tokens.split_at(eq);
    (pattern.to_vec(), value.to_vec())
}

/// Every identifier in `tokens`, groups included.
fn idents(tokens: Vec<TokenTree>, f: &mut dyn FnMut(&str)) {
    for t in tokens {
        match t {
            TokenTree::Ident(i) => f(&i.to_string()),
            TokenTree::Group(g) => idents(g.stream().into_iter().collect(), f),
            TokenTree::Punct(_) | TokenTree::Literal(_) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn text(stmts: &[TokenStream]) -> Vec<String> {
        stmts.iter().map(|s| s.to_string()).collect()
    }

    /// Four values computed first and added one by one at the end of a chain: each moves down
    /// to its addition (6 values live at once as given, 4 so), the chain keeps its order.
    #[test]
    fn early_values_move_down_to_their_uses() {
        let stmts = vec![
            quote!(let e1 = x * 1.5;),
            quote!(let e2 = x * 2.5;),
            quote!(let e3 = x * 3.5;),
            quote!(let e4 = x * 4.5;),
            quote!(let a = y * y;),
            quote!(let b = a * a;),
            quote!(let c = b * b;),
            quote!(let f1 = c + e1;),
            quote!(let f2 = f1 + e2;),
            quote!(let f3 = f2 + e3;),
            quote!(let f4 = f3 + e4;),
        ];
        let ready = [3, 3, 3, 3, 3, 6, 9, 11, 13, 15, 17];
        let given: Vec<usize> = (0..11).collect();
        let inputs = inputs(&stmts);
        let order = latest_start(&inputs, &ready);
        assert_eq!(
            (most_live(&given, &inputs), most_live(&order, &inputs)),
            (6, 4)
        );
        let out = text(&by_register_pressure(stmts.clone(), &ready));
        let want = [4, 5, 0, 6, 1, 7, 2, 8, 3, 9, 10].map(|i| stmts[i].to_string());
        assert_eq!(out, want);
    }

    /// Where the latest-start order keeps as many values live, the given order stays.
    #[test]
    fn no_fewer_live_values_keeps_the_order() {
        let stmts = vec![
            quote!(let early = x * 2.0;),
            quote!(let a = y * y;),
            quote!(let b = a * a;),
            quote!(let c = b * b;),
            quote!(let d = c + early;),
        ];
        let ready = [3, 3, 6, 9, 11];
        let inputs = inputs(&stmts);
        assert_eq!(latest_start(&inputs, &ready), [1, 2, 0, 3, 4]);
        let out = by_register_pressure(stmts.clone(), &ready);
        assert_eq!(text(&out), text(&stmts));
    }

    /// Values bound by a tuple pattern (the sines' batch) are found, and every value comes
    /// before its uses in the latest-start order.
    #[test]
    fn uses_follow_their_values() {
        let stmts = vec![
            quote!(let ([s0, s1], [c0, c1]) = Self::__sin_cos4([q[0], q[1]]);),
            quote!(let u = qd[0] * 3.0;),
            quote!(let v = Self::__fma(s0, u, c1);),
            quote!(let w = s1 * c0;),
            quote!(let z = v - w;),
        ];
        let inputs = inputs(&stmts);
        assert_eq!(inputs, [vec![], vec![], vec![0, 1], vec![0], vec![2, 3]]);
        let order = latest_start(&inputs, &[40, 3, 44, 43, 46]);
        let at = |i: usize| order.iter().position(|&k| k == i).expect("each once");
        for (i, uses) in inputs.iter().enumerate() {
            assert!(uses.iter().all(|&j| at(j) < at(i)), "{order:?}");
        }
        assert_eq!(order.len(), 5);
    }
}
