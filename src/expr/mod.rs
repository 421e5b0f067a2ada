//! The exact symbolic engine: hash-consed expressions over exact rationals, canonical
//! constructors, derivatives, substitution, f64 evaluation, the polynomial normal form with
//! sin² + cos² = 1, and the text and LaTeX printers and the text parser.
//!
//! No module here knows about robots.

mod build;
mod diff;
mod eval;
mod exact;
mod gcd;
mod node;
mod normalizer;
mod parse;
mod poly;
mod print;
mod rational;
mod scratch;
mod subs;

pub use diff::{diff, jacobian, Derivative};
pub use eval::{beyond_f64, constant_value, free_symbols, Evaluator, Unbound};
pub use exact::exact_atoms;
pub use node::{Expr, Func, Node, Symbol};
pub use normalizer::{equivalent, normal_form, Normalizer};
pub use parse::{excerpt, parse, ParseError, MAX_EXPONENT, MAX_NESTING};
pub use poly::Poly;
pub use print::{latex_symbol, to_latex, to_text, LatexNames};
pub use rational::Rational;
pub use scratch::scratch;
pub use subs::{subs, Substitution};
