//! denavit-codegen: expression DAGs → Rust functions over nalgebra's static types.
//!
//! The input is a small IR (`ir.rs`): nodes whose children come first, so one forward pass emits
//! them; equal subexpressions are one node (the caller hash-conses them). `lower.rs` turns the
//! nodes a function needs into `let` statements (sine and cosine of one angle through one
//! `sin_cos`, `trig.rs`), `emit.rs` builds the struct, the impl and the file (`syn::File` → `prettyplease`; each
//! function on a worker thread, `parallel.rs`),
//! and `write.rs` writes a file only when it changed, atomically.

mod branches;
mod emit;
mod flat_lets;
mod ir;
mod lane_helpers;
mod lanes;
mod lower;
mod names;
pub mod parallel;
mod plain;
mod rescale;
mod returned;
mod share;
mod trig;
mod write;

pub use emit::{
    generate_file, generate_tokens, impl_tokens, struct_tokens, Function, Input, Output, RobotCode,
    Stats, Unparsable,
};
pub use ir::{Graph, NodeId, Op, Power};
pub use lanes::{LaneOp, LaneRead, Lanes};
pub use names::camel_case;
pub use plain::{arg, generate_plain_file, plain_tokens, PlainCode, PlainFunction};
pub use share::{graph_size, operation_count, operation_count_with_lanes};
pub use write::{write_if_changed, WriteOutcome};
