//! Named intermediate quantities for generated code. A bound sum becomes a fresh symbol that
//! stands for it, so that an algorithm run on the symbolic scalar keeps its own structure (each
//! carried quantity computed once) instead of flattening it into every later sum; the code
//! builder (`generate.rs`) turns each name back into its definition's node. [`Named`] is the
//! scalar whose every `sum` is bound; [`bind`] is the hook for algorithms that name their own.

use crate::expr::{Expr, Node, Symbol};
use crate::model::instance::Instance;
use crate::model::Robot;
use crate::scalar::{Scalar, Trig};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::ops::{Add, Mul, Neg, Sub};

#[derive(Default)]
struct Table {
    names: FxHashMap<Expr, Expr>,
    definitions: FxHashMap<Symbol, Expr>,
    /// Inside a [`naming`]: the names are numbered from the table's start, so a second scope
    /// inside the first would give the outer scope's names again.
    scoped: bool,
    /// The scope's mark in its names (`let#{scope}{k}`): the names of two scopes whose forms
    /// meet in one file (the file's frames and the axis frames) do not clash.
    scope: &'static str,
}

thread_local! {
    /// The names given on this thread since the last [`take_names`] (inside [`naming`]).
    static TABLE: RefCell<Table> = RefCell::new(Table::default());
}

/// `e` itself when it is a number, a symbol or a multiple of one; otherwise its name (the same
/// name for the same expression).
pub fn bind(e: Expr) -> Expr {
    match &*e.node() {
        Node::Num(_) | Node::Sym(_) => return e,
        Node::Mul(_, fs)
            if fs.len() == 1 && fs[0].1.is_one() && matches!(&*fs[0].0.node(), Node::Sym(_)) =>
        {
            return e
        }
        _ => {}
    }
    TABLE.with(|t| {
        let mut t = t.borrow_mut();
        if let Some(name) = t.names.get(&e) {
            return *name;
        }
        let s = Symbol::new(&format!("let#{}{}", t.scope, t.definitions.len()));
        let name = Expr::symbol(s);
        t.names.insert(e, name);
        t.definitions.insert(s, e);
        name
    })
}

/// The names given on this thread so far, with their definitions; the table starts afresh.
fn take_names() -> FxHashMap<Symbol, Expr> {
    TABLE.with(|t| std::mem::take(&mut *t.borrow_mut()).definitions)
}

/// `f()` with a table of names of its own: its value, and the names [`bind`] gave while it ran,
/// with their definitions. The table is empty before and after, also when `f` panics, so no name
/// leaks from one derivation into the next.
/// Not reentrant: a `naming` inside another panics (its names would clash with the outer ones).
pub fn naming<T>(f: impl FnOnce() -> T) -> (T, FxHashMap<Symbol, Expr>) {
    naming_in("", f)
}

/// [`naming`] with the names marked by `scope` (`let#{scope}{k}`): names of two scopes can
/// then be used side by side.
pub fn naming_in<T>(scope: &'static str, f: impl FnOnce() -> T) -> (T, FxHashMap<Symbol, Expr>) {
    struct Clear;
    impl Drop for Clear {
        fn drop(&mut self) {
            TABLE.with(|t| *t.borrow_mut() = Table::default());
        }
    }
    TABLE.with(|t| {
        let mut t = t.borrow_mut();
        assert!(!t.scoped, "intermediates::naming inside another naming");
        *t = Table {
            scoped: true,
            scope,
            ..Table::default()
        };
    });
    let clear = Clear;
    let value = f();
    let names = take_names();
    drop(clear);
    (value, names)
}

/// `exprs` with each name that they (and the names they use) use only once replaced by its
/// definition: exactly, through the canonical constructors, so terms that cancel across a name
/// go. A name pays only where its value is used twice.
pub fn inline_single_use(exprs: &[Expr], names: &FxHashMap<Symbol, Expr>) -> Vec<Expr> {
    // Each output, and each child of a distinct node, is one use of the name it is.
    let mut uses: FxHashMap<Symbol, usize> = FxHashMap::default();
    let mut note = |e: &Expr| {
        if let Node::Sym(s) = &*e.node() {
            if names.contains_key(s) {
                *uses.entry(*s).or_default() += 1;
            }
        }
    };
    exprs.iter().for_each(&mut note);
    let mut seen = rustc_hash::FxHashSet::default();
    let mut stack: Vec<Expr> = exprs.to_vec();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match &*e.node() {
            Node::Num(_) => {}
            // A name's definition is visited, not used.
            Node::Sym(s) => stack.extend(names.get(s).copied()),
            Node::Add(_, ts) | Node::Mul(_, ts) => {
                for (t, _) in ts.iter() {
                    note(t);
                    stack.push(*t);
                }
            }
            Node::Fun(_, args) => {
                for a in args.iter() {
                    note(a);
                    stack.push(*a);
                }
            }
        }
    }
    let once: FxHashMap<Symbol, Expr> = uses
        .into_iter()
        .filter(|(_, n)| *n == 1)
        .map(|(s, _)| (s, names[&s]))
        .collect();
    let mut sub = crate::expr::Substitution::recursive(once);
    exprs.iter().map(|e| sub.apply(*e)).collect()
}

/// An expression whose sums are named (see the module's first lines).
#[derive(Clone, Debug)]
pub struct Named(pub Expr);

impl Named {
    pub fn all(v: &[Expr]) -> Vec<Named> {
        v.iter().map(|e| Named(*e)).collect()
    }

    pub fn exprs(v: Vec<Named>) -> Vec<Expr> {
        v.into_iter().map(|x| x.0).collect()
    }

    /// The robot's chain over named expressions.
    pub fn instance(robot: &Robot) -> Instance<Named> {
        robot
            .instance_with(|e| Ok::<_, std::convert::Infallible>(Named(e)))
            .unwrap_or_else(|e| match e {})
    }
}

impl Add for Named {
    type Output = Named;
    fn add(self, o: Named) -> Named {
        Named(self.0 + o.0)
    }
}

impl Sub for Named {
    type Output = Named;
    fn sub(self, o: Named) -> Named {
        Named(self.0 - o.0)
    }
}

impl Mul for Named {
    type Output = Named;
    fn mul(self, o: Named) -> Named {
        Named(self.0 * o.0)
    }
}

impl Neg for Named {
    type Output = Named;
    fn neg(self) -> Named {
        Named(-self.0)
    }
}

impl Scalar for Named {
    fn zero() -> Self {
        Named(Expr::zero())
    }
    fn one() -> Self {
        Named(Expr::one())
    }
    fn from_i64(n: i64) -> Self {
        Named(Expr::int(n))
    }
    fn sign(&self) -> Self {
        Named(Expr::sign(self.0))
    }
    fn is_exact_zero(&self) -> bool {
        self.0.is_zero()
    }
    fn half(&self) -> Self {
        Named(Scalar::half(&self.0))
    }
    fn sum(items: Vec<Self>) -> Self {
        Named(bind(Expr::add_all(items.into_iter().map(|x| x.0))))
    }
}

impl Trig for Named {
    fn sin(&self) -> Self {
        Named(Expr::sin(self.0))
    }
    fn cos(&self) -> Self {
        Named(Expr::cos(self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_sum_is_one_symbol_with_its_definition() {
        take_names();
        let (x, y) = (
            Expr::symbol(Symbol::new("x")),
            Expr::symbol(Symbol::new("y")),
        );
        let s = Named::sum(vec![Named(x), Named(y)]);
        let t = Named::sum(vec![Named(y), Named(x)]);
        assert_eq!(s.0, t.0, "the same sum gets the same name");
        assert!(matches!(&*s.0.node(), Node::Sym(_)));
        // Atoms and multiples of a symbol stay themselves.
        assert_eq!(bind(x), x);
        assert_eq!(bind(x * Expr::int(3)), x * Expr::int(3));
        let names = take_names();
        assert_eq!(names.len(), 1);
        let Node::Sym(name) = &*s.0.node() else {
            unreachable!()
        };
        assert_eq!(names[name], x + y);
        assert!(take_names().is_empty());
    }

    /// `naming` sees only the names given inside it, and leaves none behind, also after a panic.
    #[test]
    fn naming_starts_and_ends_with_an_empty_table_even_after_a_panic() {
        let [x, y] = ["x", "y"].map(|n| Expr::symbol(Symbol::new(n)));
        bind(x + y); // given outside any `naming`
        let (inside, names) = naming(|| bind(x * y + x));
        assert_eq!(names.len(), 1, "only the name given inside");
        let Node::Sym(s) = &*inside.node() else {
            unreachable!("a sum is named")
        };
        assert_eq!(names[s], x * y + x);
        let caught = std::panic::catch_unwind(|| {
            naming(|| {
                bind(x - y);
                panic!("inside");
            })
        });
        assert!(caught.is_err());
        assert!(take_names().is_empty(), "the panic left no name behind");
    }

    /// A `naming` inside another is refused (the inner names would be the outer ones again).
    #[test]
    fn naming_is_not_reentrant() {
        let caught = std::panic::catch_unwind(|| naming(|| naming(|| ())));
        assert!(caught.is_err());
        assert!(take_names().is_empty());
        // And the table is usable again afterwards.
        let x = Expr::symbol(Symbol::new("x"));
        let (_, names) = naming(|| bind(x + x * x));
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn a_name_used_once_is_put_back_and_its_terms_cancel() {
        take_names();
        let [x, y, z] = ["x", "y", "z"].map(|n| Expr::symbol(Symbol::new(n)));
        let once = Named::sum(vec![Named(x), Named(y)]).0;
        let twice = Named::sum(vec![Named(x), Named(z)]).0;
        // once − x is y after inlining; `twice` is used by two nodes and keeps its name.
        let outputs = [once - x, twice * y, twice * z];
        let names = take_names();
        let out = inline_single_use(&outputs, &names);
        assert_eq!(out[0], y);
        assert_eq!(out[1], twice * y);
        assert_eq!(out[2], twice * z);
    }
}
