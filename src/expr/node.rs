//! The expression arena: hash-consed nodes behind `Expr(u32)` handles, and interned symbols.
//!
//! Each thread owns one arena (expressions are cheap `Copy` handles and are not `Send`). Equal
//! subtrees are one node, so structural equality is handle equality. Every node also carries a
//! structural hash computed from names and numbers only, never from handle values: sorting by it
//! gives an order that does not depend on the order in which nodes were created.

use super::rational::Rational;
use rustc_hash::{FxHashMap, FxHasher};
use std::cell::RefCell;
use std::hash::{Hash, Hasher};
use std::marker::PhantomData;
use std::rc::Rc;

/// A handle to a node of this thread's arena.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Expr(pub(crate) u32, PhantomData<*const ()>);

/// An interned symbol name.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Symbol(pub(crate) u32);

/// The functions of the expression grammar (sqrt is a power with exponent 1/2).
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Atan,
    Atan2,
    Sign,
}

impl Func {
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Atan => "atan",
            Func::Atan2 => "atan2",
            Func::Sign => "sign",
        }
    }
    pub fn arity(self) -> usize {
        if self == Func::Atan2 {
            2
        } else {
            1
        }
    }
    pub fn from_name(s: &str) -> Option<Func> {
        Some(match s {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "atan" => Func::Atan,
            "atan2" => Func::Atan2,
            "sign" => Func::Sign,
            _ => return None,
        })
    }
}

/// One node. Canonical shapes (kept by the constructors in `build.rs`):
/// `Add` has at least one term, no `Num` or `Add` terms, non-zero coefficients, terms sorted;
/// `Mul` has at least one factor, no `Num` bases with integer exponents, no `Mul` bases, non-zero
/// exponents, factors sorted, and is never a lone factor with coefficient 1 and exponent 1.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    Num(Rational),
    Sym(Symbol),
    /// constant + Σ coefficient · term
    Add(Rational, Box<[(Expr, Rational)]>),
    /// coefficient · Π base^exponent
    Mul(Rational, Box<[(Expr, Rational)]>),
    Fun(Func, Box<[Expr]>),
}

pub(crate) struct Arena {
    nodes: Vec<Rc<Node>>,
    shash: Vec<u64>,
    memo: FxHashMap<Rc<Node>, u32>,
    names: Vec<Rc<str>>,
    symbols: FxHashMap<Rc<str>, Symbol>,
}

thread_local! {
    pub(crate) static ARENA: RefCell<Arena> = RefCell::new(Arena {
        nodes: Vec::new(),
        shash: Vec::new(),
        memo: FxHashMap::default(),
        names: Vec::new(),
        symbols: FxHashMap::default(),
    });
}

fn hash_of<T: Hash>(t: &T) -> u64 {
    let mut h = FxHasher::default();
    t.hash(&mut h);
    h.finish()
}

impl Arena {
    fn structural_hash(&self, n: &Node) -> u64 {
        let mut h = FxHasher::default();
        match n {
            Node::Num(r) => (0u8, r).hash(&mut h),
            Node::Sym(s) => (1u8, &*self.names[s.0 as usize]).hash(&mut h),
            Node::Add(c, ts) | Node::Mul(c, ts) => {
                (if matches!(n, Node::Add(..)) { 2u8 } else { 3u8 }, c).hash(&mut h);
                for (e, r) in ts.iter() {
                    (self.shash[e.0 as usize], r).hash(&mut h);
                }
            }
            Node::Fun(f, args) => {
                (4u8, f).hash(&mut h);
                for e in args.iter() {
                    self.shash[e.0 as usize].hash(&mut h);
                }
            }
        }
        // Mix so that nearby values spread over all bits.
        hash_of(&h.finish())
    }
}

/// Puts a node in the arena, or finds the equal one already there.
pub(crate) fn intern(node: Node) -> Expr {
    ARENA.with(|a| {
        let mut a = a.borrow_mut();
        if let Some(&id) = a.memo.get(&node) {
            return Expr(id, PhantomData);
        }
        let id = a.nodes.len() as u32;
        let sh = a.structural_hash(&node);
        let rc = Rc::new(node);
        a.nodes.push(rc.clone());
        a.shash.push(sh);
        a.memo.insert(rc, id);
        Expr(id, PhantomData)
    })
}

impl Expr {
    /// The node behind the handle.
    pub fn node(self) -> Rc<Node> {
        ARENA.with(|a| a.borrow().nodes[self.0 as usize].clone())
    }
    /// The structural hash: depends only on names, numbers and shape.
    pub fn shash(self) -> u64 {
        ARENA.with(|a| a.borrow().shash[self.0 as usize])
    }
    pub fn id(self) -> u32 {
        self.0
    }
    /// Number of nodes in this thread's arena (a memory figure for benchmarks).
    pub fn arena_size() -> usize {
        ARENA.with(|a| a.borrow().nodes.len())
    }
}

impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", super::print::to_text(*self))
    }
}

impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", super::print::to_text(*self))
    }
}

impl Symbol {
    pub fn new(name: &str) -> Symbol {
        ARENA.with(|a| {
            let mut a = a.borrow_mut();
            if let Some(&s) = a.symbols.get(name) {
                return s;
            }
            let s = Symbol(a.names.len() as u32);
            let rc: Rc<str> = Rc::from(name);
            a.names.push(rc.clone());
            a.symbols.insert(rc, s);
            s
        })
    }
    pub fn name(self) -> Rc<str> {
        ARENA.with(|a| a.borrow().names[self.0 as usize].clone())
    }
}
