//! The generated file with its functions lowered and formatted on worker threads: each function
//! is independent text inside the impl (prettyplease formats an impl's items one by one, with no
//! blank line between them), so the file is the rest of it formatted once around a placeholder
//! function, and the placeholder's line replaced by the functions' texts in order. Byte for byte
//! the file of one `prettyplease::unparse` of the whole (the golden files check it). Also
//! [`parallel_map`], the work queue it runs on, which the caller's costing of forms uses too.

use crate::emit::{format_file, function_tokens, impl_tokens_with, prefix, struct_tokens};
use crate::emit::{RobotCode, Unparsable};
use quote::quote;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The placeholder function's formatted line, inside the impl.
const PLACEHOLDER: &str = "    fn __denavit_generated_functions() {}\n";

/// Threads have room for syn's and prettyplease's recursion into long expressions.
const STACK: usize = 256 << 20;

/// A function's text inside an impl: prettyplease's lines between `impl __F {` and `}`.
fn format_function(tokens: proc_macro2::TokenStream) -> Result<String, Unparsable> {
    let text = format_file(quote!(impl __F { #tokens }), "")?;
    let body = text
        .split_once("impl __F {\n")
        .and_then(|(_, rest)| rest.strip_suffix("}\n"))
        .expect("an impl as prettyplease writes it");
    Ok(body.to_string())
}

/// `f` of each item, on as many threads as the machine has (the calling one too), in order.
/// Each worker takes the next item left, so long and short items balance.
pub fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    let work = || loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        let Some(item) = items.get(k) else { break };
        let r = f(k, item);
        done.lock().expect("no worker panicked")[k] = Some(r);
    };
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(items.len());
    std::thread::scope(|s| {
        let spawned: Vec<_> = (1..workers)
            .map(|_| {
                std::thread::Builder::new()
                    .stack_size(STACK)
                    .spawn_scoped(s, work)
                    .expect("a worker thread")
            })
            .collect();
        work();
        for t in spawned {
            if let Err(panic) = t.join() {
                std::panic::resume_unwind(panic);
            }
        }
    });
    let done = done.into_inner().expect("no worker panicked");
    done.into_iter()
        .map(|r| r.expect("every item done"))
        .collect()
}

pub(crate) fn generate_file(code: &mut RobotCode, header: &str) -> Result<String, Unparsable> {
    let shape = code.shape();
    let done = parallel_map(&code.functions, |k, f| {
        let (tokens, stats) = function_tokens(&shape, f, &prefix(k));
        format_function(tokens).map(|t| (t, stats))
    });
    let mut texts = String::new();
    let mut stats = Vec::with_capacity(done.len());
    for (f, d) in code.functions.iter().zip(done) {
        let (text, s) = d?;
        texts.push_str(&text);
        stats.push((f.name.clone(), s));
    }
    code.stats = stats;
    let placeholder = quote!(
        fn __denavit_generated_functions() {}
    );
    let (def, imp) = (struct_tokens(code), impl_tokens_with(code, &[placeholder]));
    let file = format_file(quote! { #def #imp }, header)?;
    let (before, after) = file
        .split_once(PLACEHOLDER)
        .expect("the placeholder as prettyplease writes it");
    Ok(format!("{before}{texts}{after}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::{generate_tokens, Function, Input, Output};
    use crate::ir::{Graph, Op, Power};

    /// Functions long enough to wrap, vectors and a symmetric matrix, public and private.
    fn code() -> RobotCode {
        let mut g = Graph::default();
        let x: Vec<usize> = (0..4)
            .map(|i| g.push(Op::Input(Input::Entry("q", i))))
            .collect();
        let f: Vec<usize> = ["mass", "length_of_the_first_link"]
            .map(|n| g.push(Op::Input(Input::Field(n.into()))))
            .to_vec();
        let sines: Vec<usize> = x.iter().map(|&q| g.push(Op::Sin(q))).collect();
        let mut outs = Vec::new();
        for k in 0..12 {
            let terms = (0..4)
                .map(|i| {
                    let p = vec![
                        (sines[i], Power::Int(1 + (k + i) as i32 % 3)),
                        (f[(k + i) % 2], Power::Int(1)),
                        (x[(i + k) % 4], Power::Int(1)),
                    ];
                    (g.push(Op::Mul(1.5 + k as f64, p)), 1.0 - i as f64)
                })
                .collect();
            outs.push(g.push(Op::Add(0.25, terms)));
        }
        let function = |k: usize, output: Output| Function {
            name: format!("function_{k}"),
            doc: format!("Function {k}."),
            args: vec!["q"],
            output,
            private: k % 2 == 1,
            lanes: None,
        };
        let functions = (0..5)
            .map(|k| function(k, Output::Vector(outs[k..k + 4].to_vec())))
            .chain([function(
                5,
                Output::Matrix {
                    rows: 2,
                    cols: 2,
                    entries: vec![outs[0], outs[1], outs[1], outs[2]],
                    symmetric: true,
                },
            )])
            .collect();
        RobotCode {
            struct_name: "Test".into(),
            doc: "A test.".into(),
            fields: vec!["length_of_the_first_link".into(), "mass".into()],
            dof: 4,
            nq: 4,
            base_parameters: 0,
            argument_lengths: Vec::new(),
            branches: Vec::new(),
            graph: g,
            functions,
            items: proc_macro2::TokenStream::new(),
            methods: proc_macro2::TokenStream::new(),
            stats: Vec::new(),
        }
    }

    #[test]
    fn the_file_is_one_formatting_of_the_whole() {
        let mut one = code();
        let whole = format_file(generate_tokens(&mut one), "a header").expect("parses");
        let mut parts = code();
        let file = generate_file(&mut parts, "a header").expect("parses");
        assert_eq!(file, whole);
        assert_eq!(parts.stats, one.stats);
        assert!(file.contains("fn function_5"), "{file}");
    }
}
