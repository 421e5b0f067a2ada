//! The generated file: a parameter struct and an inherent impl of allocation-free functions over
//! nalgebra's static types, each with its equation and operation count in its rustdoc.

use crate::ir::{Graph, NodeId};
use crate::lanes::Lanes;
use crate::share::lower_shared;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// Where an input value comes from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Input {
    /// Entry k of a vector argument of the function, `name[k]` (the caller's names: `q`, `qd`).
    Entry(&'static str, usize),
    /// A parameter field of the struct.
    Field(String),
    /// An `f64` argument of the function (plain functions only).
    Arg(String),
    /// A constant written by its path (`::core::f64::consts::PI`).
    Path(&'static str),
}

/// Operation counts of a generated function.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Multiplications and divisions.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// sin_cos, tan, atan, atan2, sqrt and powf calls.
    pub trig: usize,
    /// Additions, multiplications and multiply-adds of 4-lane vectors.
    pub vector: usize,
    /// Of the scalar multiplications and additions, the pairs fused into one multiply-add.
    pub fused: usize,
    /// Lanes packed from scalars or read back from vectors.
    pub lane_moves: usize,
}

impl Stats {
    /// Roughly the instructions of the arithmetic: one per fused pair, vector operation, and
    /// lane packed or read back.
    pub fn instructions(&self) -> usize {
        self.mul + self.add - self.fused + self.vector + self.lane_moves
    }
}

/// What a function returns.
#[derive(Clone, Debug)]
pub enum Output {
    /// An `SVector<f64, n>`.
    Vector(Vec<NodeId>),
    /// An `SMatrix<f64, rows, cols>`, row-major; with `symmetric`, only the upper triangle is
    /// computed and mirrored.
    Matrix {
        rows: usize,
        cols: usize,
        entries: Vec<NodeId>,
        symmetric: bool,
    },
    /// Matrices side by side, returned as a tuple: `SMatrix<f64, rows, widths[k]>` for each k,
    /// the entries row-major over the whole rows × Σ widths. A caller that took the blocks out of
    /// one returned matrix would copy values just stored, and such a copy's wide loads stall on
    /// store forwarding (measured: ∂τ of the UR5 a third slower).
    Blocks {
        rows: usize,
        widths: Vec<usize>,
        entries: Vec<NodeId>,
    },
}

/// One generated function computed from the graph.
#[derive(Clone, Debug)]
pub struct Function {
    pub name: String,
    pub doc: String,
    /// Which of q, qd, qdd it takes.
    pub args: Vec<&'static str>,
    pub output: Output,
    /// A helper of another function, not part of the API.
    pub private: bool,
    /// Vector code adding to the output's entries.
    pub lanes: Option<Lanes>,
}

/// Everything the file holds.
#[derive(Clone, Debug)]
pub struct RobotCode {
    pub struct_name: String,
    pub doc: String,
    /// Parameter fields, sorted by name.
    pub fields: Vec<String>,
    /// NV: the length of q̇, q̈ and τ.
    pub dof: usize,
    /// NQ: the length of q (NV + 1 with a floating base's quaternion).
    pub nq: usize,
    /// The number of base parameters (the length of a `pi` argument).
    pub base_parameters: usize,
    /// The length of each vector argument that is not NV long (`q`: NQ; `pi`: the base
    /// parameters), by name.
    pub argument_lengths: Vec<(&'static str, usize)>,
    /// The inputs of each branch of a tree (the root's subtrees: legs, fingers), when it has two
    /// or more: a symmetric matrix's statements that read one branch only go into a helper of
    /// their own (`branches.rs`).
    pub branches: Vec<Vec<Input>>,
    pub graph: Graph,
    pub functions: Vec<Function>,
    /// Items written before the impl, passed in by the caller (a robot's enum of frames).
    pub items: TokenStream,
    /// Methods written after the generated functions in the impl, passed in by the caller (a
    /// robot's wrappers around them: forward dynamics, control laws).
    pub methods: TokenStream,
    /// Operation counts, filled by `generate_tokens`.
    pub stats: Vec<(String, Stats)>,
}

pub(crate) fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

pub(crate) fn vector_type(n: usize) -> TokenStream {
    let n = lit(n);
    quote!(::nalgebra::SVector<f64, #n>)
}

pub(crate) fn matrix_type(r: usize, c: usize) -> TokenStream {
    let (r, c) = (lit(r), lit(c));
    quote!(::nalgebra::SMatrix<f64, #r, #c>)
}

/// What a function's code needs of the robot's: the shared graph and the arguments' lengths (no
/// token streams, so it crosses threads).
pub(crate) struct Shape<'c> {
    graph: &'c Graph,
    dof: usize,
    argument_lengths: &'c [(&'static str, usize)],
    branches: &'c [Vec<Input>],
}

impl RobotCode {
    pub(crate) fn shape(&self) -> Shape<'_> {
        Shape {
            graph: &self.graph,
            dof: self.dof,
            argument_lengths: &self.argument_lengths,
            branches: &self.branches,
        }
    }
}

/// The prefix of function k's local names.
pub(crate) fn prefix(k: usize) -> String {
    format!("v{k}_")
}

/// The function's scalar code (its outputs' nodes and what its lanes read, names shared) and
/// its lane code after it; the lane code's value of each entry it adds to (row-major).
fn lowered(
    code: &Shape,
    f: &Function,
    prefix: &str,
) -> (
    crate::lower::Lowered,
    std::collections::HashMap<usize, TokenStream>,
) {
    let nodes: Vec<NodeId> = match &f.output {
        Output::Vector(v) => v.clone(),
        Output::Matrix {
            rows,
            cols,
            entries,
            symmetric,
        } => (0..*rows)
            .flat_map(|i| (0..*cols).map(move |j| (i, j)))
            .filter(|(i, j)| !symmetric || j >= i)
            .map(|(i, j)| entries[i * cols + j])
            .collect(),
        Output::Blocks { entries, .. } => entries.clone(),
    };
    let mut wanted = nodes.clone();
    if let Some(lanes) = &f.lanes {
        wanted.extend(lanes.scalar_inputs());
    }
    let mut low = lower_shared(code.graph, &wanted, prefix, true).in_order();
    let mut lane_entries = std::collections::HashMap::new();
    if let Some(lanes) = &f.lanes {
        let l = lanes.lower(code.graph, &low.values, prefix);
        low.stmts.extend(l.stmts);
        low.stats.vector = l.ops;
        low.stats.lane_moves = l.moves;
        lane_entries = l.entries;
    }
    (low, lane_entries)
}

pub(crate) fn function_tokens(code: &Shape, f: &Function, prefix: &str) -> (TokenStream, Stats) {
    let (mut low, lane_entries) = lowered(code, f, prefix);
    let operations = low.stats.mul + low.stats.add + low.stats.vector;
    let (split, packed) = matrix_form(code, &f.output, operations, &lane_entries);
    let (ret, body, build) = crate::returned::returned(
        code.graph,
        &f.output,
        std::mem::take(&mut low.stmts),
        &low.values,
        &lane_entries,
        packed,
    );
    let args = arguments(code, f);
    let (body, helpers) = if split {
        let sig = crate::branches::Signature {
            name: &f.name,
            args: &args,
            arg_names: &f.args,
            ret: &ret,
            packed,
            prefix,
        };
        match crate::branches::split(body, &build, code.branches, &sig) {
            Ok(parts) => (parts.body, parts.helpers),
            Err(body) => (body, Vec::new()),
        }
    } else {
        (body, Vec::new())
    };
    let stmts = &crate::flat_lets::flatten(body);
    let name = format_ident!("{}", f.name);
    let s = low.stats;
    let vector = match s.vector {
        0 => String::new(),
        v => format!(", {v} 4-lane vector operations"),
    };
    let doc = format!(
        "{}\n\nOperations: {} multiplications, {} additions, {} trigonometric calls{vector}.",
        f.doc, s.mul, s.add, s.trig
    );
    let docs = doc.lines().map(|l| format!(" {l}"));
    let unused = if f.args.is_empty() {
        quote!()
    } else {
        quote!(#[allow(unused_variables)])
    };
    let vis = if f.private { quote!() } else { quote!(pub) };
    (
        quote! {
            #(#[doc = #docs])*
            #unused
            #vis fn #name(&self, #(#args),*) -> #ret {
                #(#stmts)*
                #build
            }

            #(#helpers)*
        },
        s,
    )
}

/// How a symmetric matrix of `operations` is written: (split by the tree's branches, written in
/// pairs). B is written in pairs where that saves stores and stores bound it (`returned.rs`); a
/// long one on a tree is split by branches (`branches.rs`). `lanes`: the (row-major) entries
/// vector code adds to.
fn matrix_form<T>(
    code: &Shape,
    output: &Output,
    operations: usize,
    lanes: &std::collections::HashMap<usize, T>,
) -> (bool, bool) {
    match output {
        Output::Matrix {
            rows,
            symmetric: true,
            entries,
            ..
        } => {
            let split = code.branches.len() >= 2 && operations >= crate::branches::LONG;
            let n = *rows;
            // Both places of an upper entry count (`entries` holds the full matrix).
            let written = (0..n * n)
                .filter(|&k| {
                    let upper = (k / n).min(k % n) * n + (k / n).max(k % n);
                    code.graph.nodes[entries[k]] != crate::ir::Op::Const(0.0)
                        || lanes.contains_key(&upper)
                })
                .count();
            (split, crate::returned::pack(operations, *rows, written))
        }
        _ => (false, false),
    }
}

/// The function's arguments: `q: &SVector<f64, NQ>` and the others NV long unless said.
fn arguments(code: &Shape, f: &Function) -> Vec<TokenStream> {
    f.args
        .iter()
        .map(|a| {
            let id = Ident::new(a, Span::call_site());
            let length = code.argument_lengths.iter().find(|(name, _)| name == a);
            let ty = vector_type(length.map_or(code.dof, |(_, l)| *l));
            quote!(#id: &#ty)
        })
        .collect()
}

/// The private helpers every generated impl holds: `Self::__fma` and `Self::__sin_cos` (every
/// helper's name starts with `__`, so that none clashes with a method of the user's own).
pub(crate) fn helpers() -> TokenStream {
    let fma = fma_helper();
    let sin_cos = crate::trig::sin_cos_helper();
    quote! {
        #fma

        #sin_cos
    }
}

/// `Self::__fma`, which the lowered sums call: a·b + c, one fused multiply-add where the target
/// has FMA (elsewhere `mul_add` is a slow library call).
fn fma_helper() -> TokenStream {
    quote! {
        /// a·b + c, fused where the target has FMA.
        #[inline(always)]
        fn __fma(a: f64, b: f64, c: f64) -> f64 {
            #[cfg(target_feature = "fma")]
            {
                <f64 as ::nalgebra::ComplexField>::mul_add(a, b, c)
            }
            #[cfg(not(target_feature = "fma"))]
            {
                a * b + c
            }
        }
    }
}

/// The struct and impl as tokens (what the proc macro emits), and the operation counts.
pub fn generate_tokens(code: &mut RobotCode) -> TokenStream {
    let def = struct_tokens(code);
    let imp = impl_tokens(code);
    quote! {
        #def

        #imp
    }
}

/// The struct alone: its doc, derives and one `pub f64` field per symbol, sorted by name.
pub fn struct_tokens(code: &RobotCode) -> TokenStream {
    let name = format_ident!("{}", code.struct_name);
    let fields: Vec<Ident> = code.fields.iter().map(|f| format_ident!("{}", f)).collect();
    let struct_doc = code
        .doc
        .lines()
        .map(|l| format!(" {l}"))
        .collect::<Vec<_>>();
    if fields.is_empty() {
        quote!(#(#[doc = #struct_doc])* #[derive(Clone, Copy, Debug, Default, PartialEq)] pub struct #name;)
    } else {
        quote!(#(#[doc = #struct_doc])* #[derive(Clone, Copy, Debug, Default, PartialEq)] #[allow(non_snake_case)] pub struct #name { #(pub #fields: f64),* })
    }
}

/// The impl alone (it reads the fields as `self.name`); fills `code.stats`.
pub fn impl_tokens(code: &mut RobotCode) -> TokenStream {
    let mut fns = Vec::new();
    code.stats.clear();
    let shape = code.shape();
    let mut stats = Vec::new();
    for (k, f) in code.functions.iter().enumerate() {
        let (t, s) = function_tokens(&shape, f, &prefix(k));
        stats.push((f.name.clone(), s));
        fns.push(t);
    }
    code.stats = stats;
    impl_tokens_with(code, &fns)
}

/// The impl with the generated functions' tokens `fns` in it.
pub(crate) fn impl_tokens_with(code: &RobotCode, fns: &[TokenStream]) -> TokenStream {
    let name = format_ident!("{}", code.struct_name);
    let n = code.dof;
    let nl = lit(n);
    let nql = lit(code.nq);
    let mut helpers = helpers();
    let lanes = || code.functions.iter().filter_map(|f| f.lanes.as_ref());
    if lanes().next().is_some() {
        helpers.extend(crate::lane_helpers::helpers());
    }
    if lanes().any(|l| l.has_products()) {
        helpers.extend(crate::lane_helpers::product_helpers());
    }
    let (items, methods) = (&code.items, &code.methods);
    quote! {
        #items

        #[allow(non_snake_case, dead_code, unused_mut, unused_parens, unsafe_code, clippy::all)]
        impl #name {
            /// The number of joint coordinates: the length of q.
            pub const NQ: usize = #nql;
            /// The number of joint velocities: the length of q̇, q̈ and τ.
            pub const NV: usize = #nl;
            /// The degrees of freedom (= NV).
            pub const DOF: usize = #nl;

            #helpers

            #(#fns)*

            #methods
        }
    }
}

/// Emitted tokens that do not parse as a Rust file (a bug of the emitter, not of the model):
/// syn's message and the start of the tokens' text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unparsable {
    pub message: String,
    pub excerpt: String,
}

impl std::fmt::Display for Unparsable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "generated code does not parse: {} in: {}",
            self.message, self.excerpt
        )
    }
}

impl std::error::Error for Unparsable {}

/// The whole file: `// @generated` header, then the prettyplease-formatted tokens; the
/// functions lowered and formatted on worker threads (`parallel.rs`).
pub fn generate_file(code: &mut RobotCode, header: &str) -> Result<String, Unparsable> {
    crate::parallel::generate_file(code, header)
}

/// Tokens → a formatted file with the `// @generated` header.
pub(crate) fn format_file(tokens: TokenStream, header: &str) -> Result<String, Unparsable> {
    let file: syn::File = syn::parse2(tokens.clone()).map_err(|e| {
        let text = tokens.to_string();
        // The first 4000 bytes, cut at a character boundary.
        let end = (0..=text.len().min(4000))
            .rev()
            .find(|&k| text.is_char_boundary(k))
            .unwrap_or(0);
        Unparsable {
            message: e.to_string(),
            excerpt: text[..end].to_string(),
        }
    })?;
    let mut out = String::from("// @generated by denavit: do not edit by hand.\n");
    for l in header.lines() {
        out.push_str(&format!("// {l}\n"));
    }
    out.push('\n');
    out.push_str(&prettyplease::unparse(&file));
    Ok(out)
}
