//! Printing a derived model: plain text, LaTeX in the seed's notation, and JSON (DESIGN.md keys;
//! with the `cli` feature, as are the printers of the `force` and `mobile` commands).
//!
//! Every printer takes the model already in normal form and a selection of quantities, and
//! returns the whole text, so that nothing is printed when a later step fails.

pub mod extra;
#[cfg(feature = "cli")]
pub mod force;
#[cfg(feature = "cli")]
mod json;
mod latex;
#[cfg(feature = "cli")]
pub mod mobile;
#[cfg(feature = "cli")]
pub mod plan;
mod text;

#[cfg(feature = "cli")]
pub use json::{json_numeric, json_symbolic, NonFinite, NumericLinear};
pub use latex::{latex, latex_names};
pub use text::text;

use crate::dynamics::Dynamics;
use crate::expr::Expr;
use crate::model::Robot;

/// A quantity that `--only` can select.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Quantity {
    B,
    C,
    G,
    Tau,
    /// The regressor Y with the base parameters Π and their names.
    Y,
    /// C(q, q̇)q̇ (`Cqd`).
    CoriolisVector,
    /// ∂τ/∂q and ∂τ/∂q̇ (`dtau_dq`, `dtau_dqd`).
    Derivatives,
    /// The Slotine–Li regressor (`Y_ref`).
    SlotineLi,
    /// T, U and their regressors (`T`, `U`, `Y_T`, `Y_U`).
    Energy,
}

/// A name in `--only` that is not a quantity.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown quantity `{found}`: expected B, C, g, tau, Y, Cqd, dtau, Y_ref or energy")]
pub struct UnknownQuantity {
    pub found: String,
}

impl Quantity {
    /// What `derive` prints without `--only`: the seed's model.
    pub const ALL: [Quantity; 5] = [
        Quantity::B,
        Quantity::C,
        Quantity::G,
        Quantity::Tau,
        Quantity::Y,
    ];

    pub fn parse(s: &str) -> Result<Quantity, UnknownQuantity> {
        match s.trim() {
            "B" => Ok(Quantity::B),
            "C" => Ok(Quantity::C),
            "g" => Ok(Quantity::G),
            "tau" => Ok(Quantity::Tau),
            "Y" | "Pi" => Ok(Quantity::Y),
            "Cqd" => Ok(Quantity::CoriolisVector),
            "dtau" | "dtau_dq" | "dtau_dqd" => Ok(Quantity::Derivatives),
            "Y_ref" => Ok(Quantity::SlotineLi),
            "energy" | "T" | "U" => Ok(Quantity::Energy),
            other => Err(UnknownQuantity {
                found: other.to_string(),
            }),
        }
    }

    /// The JSON key of the seed's quantities; for the others (printed as `extra::Extra`
    /// blocks, under their own keys) the name `--only` takes.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::B => "B",
            Quantity::C => "C",
            Quantity::G => "g",
            Quantity::Tau => "tau",
            Quantity::Y => "Y",
            Quantity::CoriolisVector => "Cqd",
            Quantity::Derivatives => "dtau",
            Quantity::SlotineLi => "Y_ref",
            Quantity::Energy => "energy",
        }
    }

    /// One of the seed's quantities, printed by `text`, `latex` and `json_symbolic` themselves.
    pub fn is_seed(self) -> bool {
        Quantity::ALL.contains(&self)
    }
}

/// One model equation Σ b_ij q̈_j + Σ c_ij q̇_j + g_i + friction_i as a list of (coefficient,
/// variable) pairs and the remaining terms, for printers that group by accelerations like the seed.
pub(crate) struct Equation {
    pub products: Vec<(Expr, Expr)>,
    pub rest: Vec<Expr>,
}

pub(crate) fn equation(d: &Dynamics, i: usize, qd: &[Expr], qdd: &[Expr]) -> Equation {
    let inertial = d.mass_matrix[i].iter().copied().zip(qdd.iter().copied());
    let coriolis = d.coriolis_matrix[i].iter().copied().zip(qd.iter().copied());
    let products = inertial
        .chain(coriolis)
        .filter(|(c, _)| !c.is_zero())
        .collect();
    let rest = [d.gravity[i], d.friction[i]]
        .into_iter()
        .filter(|e| !e.is_zero())
        .collect();
    Equation { products, rest }
}

/// Each joint's model equation's left-hand side, Σ b_ij q̈_j + Σ c_ij q̇_j + g_i + friction, printed
/// by `print`, a coefficient in `wrap` and joined to its variable by `join`.
pub(crate) fn equations(
    robot: &Robot,
    d: &Dynamics,
    print: impl Fn(Expr) -> String,
    wrap: (&str, &str),
    join: &str,
) -> Vec<String> {
    let sym =
        |v: Vec<crate::expr::Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (qd, qdd) = (sym(robot.qd()), sym(robot.qdd()));
    (0..d.dof)
        .map(|i| {
            let eq = equation(d, i, &qd, &qdd);
            let mut pieces: Vec<String> = eq
                .products
                .iter()
                .map(|(c, v)| product_text(*c, *v, &print, wrap, join))
                .collect();
            pieces.extend(eq.rest.iter().map(|e| print(*e)));
            join_signed(&pieces)
        })
        .collect()
}

/// Joins signed pieces as `a + b - c`.
pub(crate) fn join_signed(pieces: &[String]) -> String {
    let mut out = String::new();
    for (k, p) in pieces.iter().enumerate() {
        match (k, p.strip_prefix('-')) {
            (0, _) => out.push_str(p),
            (_, Some(rest)) => {
                out.push_str(" - ");
                out.push_str(rest);
            }
            (_, None) => {
                out.push_str(" + ");
                out.push_str(p);
            }
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

/// `coefficient·variable` as the seed writes it: the coefficient first, in parentheses when it
/// is a sum; `wrap` parenthesises and `join` puts the product sign between the two.
pub(crate) fn product_text(
    c: Expr,
    v: Expr,
    print: impl Fn(Expr) -> String,
    wrap: (&str, &str),
    join: &str,
) -> String {
    let var = print(v);
    if c.is_one() {
        return var;
    }
    if c.as_num()
        .is_some_and(|r| r == crate::expr::Rational::MINUS_ONE)
    {
        return format!("-{var}");
    }
    if matches!(&*c.node(), crate::expr::Node::Add(..)) {
        return format!("{}{}{}{join}{var}", wrap.0, print(c), wrap.1);
    }
    format!("{}{join}{var}", print(c))
}

#[cfg(test)]
mod tests {
    use super::{Quantity, UnknownQuantity};

    /// A name that is no quantity comes back as data, the names accepted listed in its message.
    #[test]
    fn an_unknown_quantity_is_an_error_with_the_name() {
        assert_eq!(Quantity::parse(" Cqd "), Ok(Quantity::CoriolisVector));
        let e = Quantity::parse("qdd").unwrap_err();
        assert_eq!(
            e,
            UnknownQuantity {
                found: "qdd".into()
            }
        );
        assert!(e.to_string().contains("Y_ref or energy"), "{e}");
    }
}
