//! Step 2 of the base parameters: in the file's own symbols. Π_b = Σ_μ M_bμ·μ over monomials μ of
//! the dynamic parameters; with M's reduced row form R (pivot monomials p_k), Π'_k = Σ_μ R_kμ·μ
//! and Y'_k = Σ_b M_b,p_k·Y_b, so that Y_B·Π = Y'·Π' and Y' stays polynomial.

use super::{
    constants_of, transpose, BaseParameterError, LinearModel, Parameterisation, StandardBase,
};
use crate::expr::{free_symbols, Expr, Normalizer, Substitution, Symbol};
use crate::linalg::modular::ModEvaluator;
use crate::linalg::relations::find_dependencies;
use rustc_hash::FxHashMap;

/// The model on the minimal set of combinations of the file's dynamic parameters.
pub(super) fn in_file_symbols(
    base: StandardBase,
    dynamic: &[Symbol],
) -> Result<LinearModel, BaseParameterError> {
    let n = base.dof;
    let (monomials, matrix) = monomial_matrix(&base, dynamic);
    let constants = constants_of(matrix.iter().flatten().copied());
    let reduced = find_dependencies(monomials.len(), &constants, 2, |p, _| {
        let mut ev = ModEvaluator::new(p);
        matrix
            .iter()
            .map(|row| row.iter().map(|e| ev.eval(*e)).collect())
            .collect()
    })
    .map_err(BaseParameterError::Regrouping)?;
    let mut parameters: Vec<Vec<Expr>> =
        reduced.pivots.iter().map(|&p| vec![monomials[p]]).collect();
    for (d, terms) in &reduced.relations {
        for (p, lambda) in terms {
            let k = reduced.pivots.iter().position(|x| x == p).expect("a pivot");
            parameters[k].push(*lambda * monomials[*d]);
        }
    }
    let columns: Vec<Vec<Expr>> = reduced
        .pivots
        .iter()
        .map(|&p| {
            (0..n)
                .map(|i| {
                    Expr::add_all(
                        (0..base.pi.len())
                            .map(|b| matrix[b][p] * base.columns[b][i])
                            .collect::<Vec<_>>(),
                    )
                })
                .collect()
        })
        .collect();
    // Y'_k = Σ_b M_b,p_k·Y_b: the base column b carries Σ_k M_b,p_k·Π'_k.
    let base_columns = base
        .deps
        .pivots
        .iter()
        .enumerate()
        .map(|(b, &col)| {
            let terms = reduced
                .pivots
                .iter()
                .enumerate()
                .filter(|(_, &p)| !matrix[b][p].is_zero())
                .map(|(k, &p)| (k, matrix[b][p]))
                .collect();
            (base.params[col], terms)
        })
        .collect();
    Ok(LinearModel {
        regressor: transpose(&columns, n),
        parameters: parameters.into_iter().map(Expr::add_all).collect(),
        names: reduced
            .pivots
            .iter()
            .map(|&p| monomials[p].to_string())
            .collect(),
        parameterisation: Parameterisation::File,
        grouping: base.grouping,
        standard: base.standard,
        base_columns,
    })
}

/// The monomials μ of the dynamic parameters in the base parameters Π_b (in the order of the base
/// parameters they first appear in, so that Π' follows the links) and M_bμ.
fn monomial_matrix(base: &StandardBase, dynamic: &[Symbol]) -> (Vec<Expr>, Vec<Vec<Expr>>) {
    let values: FxHashMap<Symbol, Expr> = base
        .standard
        .iter()
        .map(|(p, v)| (p.symbol(), *v))
        .collect();
    let mut subst = Substitution::new(values);
    let mut nf = Normalizer::new();
    let is_dynamic = |e: Expr| e.as_symbol().is_some_and(|s| dynamic.contains(&s));
    let grouped: Vec<Vec<(Expr, Expr)>> = base
        .pi
        .iter()
        .map(|e| nf.poly(subst.apply(*e)).group_by(is_dynamic))
        .collect();
    let mut monomials: Vec<Expr> = grouped.iter().flatten().map(|(m, _)| *m).collect();
    let first_use = |m: Expr| grouped.iter().position(|g| g.iter().any(|(k, _)| *k == m));
    monomials.sort_by_key(|m| (first_use(*m), free_symbols([*m]).len(), m.to_string()));
    monomials.dedup();
    let entry = |b: usize, m: Expr| {
        grouped[b]
            .iter()
            .find(|(k, _)| *k == m)
            .map_or(Expr::zero(), |(_, c)| *c)
    };
    let matrix = (0..base.pi.len())
        .map(|b| monomials.iter().map(|m| entry(b, *m)).collect())
        .collect();
    (monomials, matrix)
}
