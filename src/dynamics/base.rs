//! The linear parameterisation τ = Y(q, q̇, q̈)·Π with Π a minimal set of base parameters, exactly.
//!
//! 1. Y_std, the regressor of the standard parameters φ (`regressor.rs`), is sampled exactly at
//!    random rational states; its reduced form gives the base columns and the others as
//!    combinations of them, λ polynomials in the kinematic constants (`crate::linalg::relations`).
//!    Then τ = Σ_b Y_b·Π_b with Π_b = φ_b + Σ_d λ_db·φ_d (Khalil's grouping, found rather than
//!    coded as rules).
//! 2. With the file's own parameters, each φ is replaced by its value in the file's symbols and
//!    Π_b expanded over monomials μ of the dynamic parameters, Π_b = Σ_μ M_bμ·μ; the reduced row
//!    form of M (found the same way) gives the minimal set Π' and Y' = Y_B·M[:, pivots]
//!    (`base/regroup.rs`).

mod regroup;

use super::grouping_fit::fitted_dependencies;
use super::newton_euler::Split;
use super::numeric_grouping::numeric_dependencies;
pub use super::numeric_grouping::{Grouping, NumericGroupingError, NUMERIC_GROUPING_NOTE};
use super::regressor::{standard_parameters, standard_regressor, Param};
use super::Options;
use crate::expr::{exact_atoms, free_symbols, Expr, Normalizer, Rational, Substitution, Symbol};
use crate::linalg::modular::{Fp, ModError, ModEvaluator, ModPoint};
use crate::linalg::relations::{
    find_dependencies_within, Budget, Constants, Dependencies, RelationError, Rng,
};
use crate::model::{friction_exprs, inertial_exprs, Robot};
use crate::scalar::Trig;

/// How far the closed-form grouping of a numeric geometry goes before the numeric grouping is
/// used instead.
const NUMERIC_GEOMETRY_BUDGET: Budget = Budget {
    points: 120,
    work: f64::INFINITY,
};

/// How far the closed-form grouping of a geometry with symbols goes before the fitted grouping is
/// used instead: all the points, and about ten seconds of fits per prime (two or three primes
/// must agree). Symbolic lengths beside a few constant angles group in closed form within it
/// (tests/data/mixed7.toml: 8e8); beside five generic twists the next degree would take 5e10,
/// minutes.
const SYMBOLIC_GEOMETRY_BUDGET: Budget = Budget {
    points: Budget::WHOLE.points,
    work: 2e9,
};

/// Which symbols are the dynamic parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameterisation {
    /// The file's own symbols (the standard parameters when the file has none).
    File,
    /// Ten standard inertial parameters per link, plus friction and rotor parameters.
    Standard,
}

/// τ = Y·Π with Π the base parameters.
#[derive(Clone, Debug)]
pub struct LinearModel {
    /// n × p, free of the dynamic parameters.
    pub regressor: Vec<Vec<Expr>>,
    /// p base parameters, each a polynomial in the dynamic parameters.
    pub parameters: Vec<Expr>,
    pub names: Vec<String>,
    /// The parameterisation used (`File` falls back to `Standard` for a numeric file).
    pub parameterisation: Parameterisation,
    /// How the grouping coefficients were found (exact, or numeric for a numeric geometry whose
    /// exact grouping is out of reach).
    pub grouping: Grouping,
    /// The standard parameters, with their values from the file (for `eval`).
    pub standard: Vec<(Param, Expr)>,
    /// The standard parameters of the base columns of Y_std, each as the combination Σ_k c_k·Π_k
    /// of base parameters (by index) whose regressor it carries: Newton–Euler run with these
    /// values (and 0 for every other standard parameter) gives τ = Y·Π (`base_newton_euler.rs`).
    pub base_columns: Vec<(Param, Vec<(usize, Expr)>)>,
}

/// Symbols of the DH table and gravity: the kinematic constants.
pub fn kinematic_symbols(robot: &Robot) -> Vec<Symbol> {
    let mut exprs: Vec<Expr> = robot.gravity.to_vec();
    for j in &robot.joints {
        for t in [&j.before, &j.after] {
            exprs.extend(t.rot.iter().flatten().copied());
            exprs.extend(t.pos.iter().copied());
        }
    }
    free_symbols(exprs)
}

/// Symbols that appear only in link inertial data, friction and rotors.
pub fn dynamic_symbols(robot: &Robot) -> Vec<Symbol> {
    let kin = kinematic_symbols(robot);
    let mut exprs: Vec<Expr> = robot
        .floating
        .iter()
        .flat_map(|b| inertial_exprs(&b.link))
        .collect();
    for j in &robot.joints {
        exprs.extend(inertial_exprs(&j.link));
        exprs.extend(j.friction.iter().flat_map(friction_exprs));
        exprs.extend(j.rotor.iter().flat_map(|r| [r.inertia, r.gear]));
    }
    free_symbols(exprs)
        .into_iter()
        .filter(|s| !kin.contains(s))
        .collect()
}

fn constants_of(exprs: impl IntoIterator<Item = Expr>) -> Constants {
    let (symbols, angles) = exact_atoms(exprs);
    Constants { symbols, angles }
}

/// The geometry (transforms, gravity) as expressions, for the constants and the exact chain.
fn geometry_exprs(robot: &Robot) -> Vec<Expr> {
    let mut v: Vec<Expr> = robot.gravity.to_vec();
    for j in &robot.joints {
        v.extend(j.mimic.iter().flat_map(|m| [m.multiplier, m.offset]));
        v.push(j.offset);
        for t in [&j.before, &j.after] {
            v.extend(t.rot.iter().flatten().copied());
            v.extend(t.pos.iter().copied());
        }
    }
    v
}

/// The robot with the values of its geometry's symbols written in (lengths, angles, gravity), for
/// a caller that evaluates the model at those values (`eval`): the base parameters of a numeric
/// geometry are grouped at once, where a geometry with symbols first searches for a closed form
/// in them. Symbols of the inertial data stay.
pub fn with_geometry_values(robot: &Robot, values: &[(Symbol, f64)]) -> Robot {
    let geometric = free_symbols(geometry_exprs(robot));
    let map = values
        .iter()
        .filter(|(s, _)| geometric.contains(s))
        .filter_map(|(s, x)| Some((*s, Expr::num(Rational::from_f64_decimal(*x)?))))
        .collect();
    let mut subst = Substitution::new(map);
    let mut bound = robot.clone();
    for g in &mut bound.gravity {
        *g = subst.apply(*g);
    }
    for j in &mut bound.joints {
        for t in [&mut j.before, &mut j.after] {
            for x in t.rot.iter_mut().flatten().chain(t.pos.iter_mut()) {
                *x = subst.apply(*x);
            }
        }
        if let Some(m) = &mut j.mimic {
            (m.multiplier, m.offset) = (subst.apply(m.multiplier), subst.apply(m.offset));
        }
        j.offset = subst.apply(j.offset);
    }
    bound
}

/// The robot with its inertial data, friction and rotors removed: the regressor uses unit
/// parameters, so sampling needs only the geometry.
pub fn geometry_of(robot: &Robot) -> Robot {
    let mut geometry = robot.clone();
    let z = Expr::zero();
    if let Some(b) = &mut geometry.floating {
        b.link = crate::model::FloatingBase::massless(&b.name).link;
    }
    for j in &mut geometry.joints {
        j.link = crate::model::Inertial {
            mass: z,
            com: [z, z, z],
            inertia: [[z, z, z], [z, z, z], [z, z, z]],
        };
        j.friction = None;
        j.rotor = None;
    }
    geometry
}

/// Y_std sampled at random states modulo the thread's prime, with the constants at `point`.
fn sample_standard(
    geometry: &Robot,
    params: &[Param],
    options: Options,
    point: &ModPoint,
    rng: &mut Rng,
) -> Result<Vec<Vec<Fp>>, ModError> {
    let mut ev = ModEvaluator::new(point);
    let chain = geometry.instance_with(|e| ev.eval(e))?;
    let (n, nq) = (geometry.dof(), geometry.nq());
    let states = (params.len() + 4).div_ceil(n) + 2;
    let mut rows = Vec::with_capacity(states * n);
    for _ in 0..states {
        let trig: Vec<(Fp, Fp)> = (0..geometry.joints.len()).map(|_| rng.angle()).collect();
        let mut draw = |k: usize| -> Vec<Fp> { (0..k).map(|_| rng.value()).collect() };
        let (q, mut qd, qdd) = (draw(nq), draw(n), draw(n));
        // Some joints at rest, so that sgn(q̇)² is told apart from a constant.
        for v in qd.iter_mut() {
            if rng.next_u64().is_multiple_of(4) {
                *v = Fp(0);
            }
        }
        let split = Split::new(&chain, &q, &qd, &qdd);
        let x = split.state(&trig);
        rows.extend(standard_regressor(&chain, params, &x, options.coriolis));
    }
    Ok(rows)
}

/// The numeric grouping: exact decimals for a geometry of numbers, else polynomials or ratios of
/// polynomials in its symbols (and in the sines and cosines of its angles that hold one) fitted
/// to samples.
fn fallback_grouping(
    geometry: &Robot,
    params: &[Param],
    options: Options,
    kinematic: &Constants,
) -> Result<Dependencies, NumericGroupingError> {
    let variables = Constants {
        symbols: kinematic.symbols.clone(),
        angles: kinematic
            .angles
            .iter()
            .filter(|a| !free_symbols([**a]).is_empty())
            .copied()
            .collect(),
    };
    if variables.is_empty() {
        numeric_dependencies(geometry, params, options)
    } else {
        fitted_dependencies(geometry, params, options, &variables)
    }
}

/// Why the exact grouping of the standard parameters was not found.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ExactGroupingError {
    #[error("mimic joints couple the angles, which the exact sampling draws independently")]
    MimicJoints,
    #[error(transparent)]
    Relations(RelationError),
}

/// Why the base parameters were not found.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BaseParameterError {
    /// Neither grouping could be made: the exact one's reason, then the numeric one's.
    #[error("{exact}; {numeric}")]
    NoGrouping {
        exact: ExactGroupingError,
        numeric: NumericGroupingError,
    },
    /// The base parameters' monomials could not be reduced exactly.
    #[error("cannot group the parameters exactly: {0}")]
    Regrouping(RelationError),
}

/// Step 1: the base columns of Y_std and the grouping of the standard parameters into them.
pub(super) struct StandardBase {
    /// The standard parameters, in the order of elimination (the columns of Y_std).
    params: Vec<Param>,
    /// Each with its value from the file.
    standard: Vec<(Param, Expr)>,
    /// Y_std's base columns (pivots) and the others as combinations of them.
    deps: Dependencies,
    grouping: Grouping,
    /// Π_b = φ_b + Σ_d λ_db·φ_d over the standard parameters' symbols, and its name.
    pi: Vec<Expr>,
    names: Vec<String>,
    /// The base columns Y_b, each n entries.
    columns: Vec<Vec<Expr>>,
    /// n.
    dof: usize,
}

impl StandardBase {
    fn derive(robot: &Robot, options: Options) -> Result<StandardBase, BaseParameterError> {
        let n = robot.dof();
        let chain = robot.instance();
        let mut params = standard_parameters(robot);
        params.sort_by_key(|p| p.elimination_rank());
        let standard: Vec<(Param, Expr)> =
            params.iter().map(|p| (*p, p.value_in(&chain))).collect();
        // The symbolic regressor of the standard parameters.
        let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
        let (q, qd, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
        let split = Split::new(&chain, &q, &qd, &qdd);
        let trig = Expr::cos_sin(&split.q);
        let y_std = standard_regressor(&chain, &params, &split.state(&trig), options.coriolis);
        let (deps, grouping) = grouping(robot, &params, options)?;
        let mut pi: Vec<Vec<(Expr, Expr)>> = deps
            .pivots
            .iter()
            .map(|&b| vec![(Expr::one(), Expr::symbol(params[b].symbol()))])
            .collect();
        for (d, terms) in &deps.relations {
            for (b, lambda) in terms {
                let k = deps.pivots.iter().position(|x| x == b).expect("a pivot");
                pi[k].push((*lambda, Expr::symbol(params[*d].symbol())));
            }
        }
        let names: Vec<String> = deps
            .pivots
            .iter()
            .zip(&pi)
            .map(|(&b, terms)| match terms.len() {
                1 => params[b].name(),
                _ => format!("{}R", params[b].name()),
            })
            .collect();
        let pi = pi
            .iter()
            .map(|t| Expr::add_all(t.iter().map(|(l, p)| *l * *p).collect::<Vec<_>>()))
            .collect();
        let columns = deps
            .pivots
            .iter()
            .map(|&b| (0..n).map(|i| y_std[i][b]).collect())
            .collect();
        Ok(StandardBase {
            params,
            standard,
            deps,
            grouping,
            pi,
            names,
            columns,
            dof: n,
        })
    }

    /// The model on the standard parameters' base set.
    fn model(self) -> LinearModel {
        LinearModel {
            regressor: transpose(&self.columns, self.dof),
            parameters: self.pi,
            names: self.names,
            parameterisation: Parameterisation::Standard,
            grouping: self.grouping,
            base_columns: self
                .deps
                .pivots
                .iter()
                .enumerate()
                .map(|(k, &b)| (self.params[b], vec![(k, Expr::one())]))
                .collect(),
            standard: self.standard,
        }
    }
}

/// The grouping of the standard parameters: in closed form while that stays cheap (a numeric
/// geometry has the numeric grouping to fall back on, and one with symbols the fitted grouping).
fn grouping(
    robot: &Robot,
    params: &[Param],
    options: Options,
) -> Result<(Dependencies, Grouping), BaseParameterError> {
    let kinematic = constants_of(geometry_exprs(robot));
    let geometry = geometry_of(robot);
    // (A symbol inside a constant angle counts: `kinematic.symbols` holds only the others.)
    let budget = if free_symbols(geometry_exprs(robot)).is_empty() {
        NUMERIC_GEOMETRY_BUDGET
    } else {
        SYMBOLIC_GEOMETRY_BUDGET
    };
    // The angles drawn are independent; a mimic joint's is a function of another's.
    let exact = if geometry.has_mimic() {
        Err(ExactGroupingError::MimicJoints)
    } else {
        find_dependencies_within(params.len(), &kinematic, 1, budget, |p, rng| {
            sample_standard(&geometry, params, options, p, rng)
        })
        .map_err(ExactGroupingError::Relations)
    };
    match exact {
        Ok(deps) => Ok((deps, Grouping::Exact)),
        Err(closed_form) => match fallback_grouping(&geometry, params, options, &kinematic) {
            Ok(deps) => Ok((deps, Grouping::Numeric)),
            Err(numeric) => Err(BaseParameterError::NoGrouping {
                exact: closed_form,
                numeric,
            }),
        },
    }
}

impl LinearModel {
    pub fn derive(
        robot: &Robot,
        options: Options,
        parameterisation: Parameterisation,
    ) -> Result<LinearModel, BaseParameterError> {
        // On the same robot with its joint offsets as constant motions in `before`: the same link
        // frames and parameters, and the grouping's exact search sees the offsets' angles among
        // the geometry's constants, as it always has.
        let robot = &robot.with_offsets_in_before();
        let standard = StandardBase::derive(robot, options)?;
        let dynamic = dynamic_symbols(robot);
        if parameterisation == Parameterisation::Standard || dynamic.is_empty() {
            Ok(standard.model())
        } else {
            regroup::in_file_symbols(standard, &dynamic)
        }
    }

    /// Π with each standard parameter replaced by its value from the file (numbers, or the
    /// file's symbols): what the generated `base_parameters` returns.
    pub fn parameters_in_file_values(&self) -> Vec<Expr> {
        let mut back = Substitution::new(
            self.standard
                .iter()
                .map(|(p, v)| (p.symbol(), *v))
                .collect(),
        );
        self.parameters.iter().map(|e| back.apply(*e)).collect()
    }

    /// The standard parameters of the base columns, in the order of `base_columns`.
    pub fn base_column_parameters(&self) -> Vec<Param> {
        self.base_columns.iter().map(|(p, _)| *p).collect()
    }

    /// A matrix with the base regressor's structure from one column per base column's standard
    /// parameter (in the order of `base_columns`, each of length `rows`): entry (i, k) =
    /// Σ_b c_bk·columns[b][i]. With Y_std's columns it is Y itself; with another quantity linear
    /// in the standard parameters (the Slotine–Li regressor, the energies) it is that quantity's
    /// regressor in the same Π.
    pub fn combine(&self, rows: usize, columns: &[Vec<Expr>]) -> Vec<Vec<Expr>> {
        assert_eq!(
            columns.len(),
            self.base_columns.len(),
            "one column per base column"
        );
        // `rows` is given: a model with no base parameters (nothing moves) has no column.
        let p = self.parameters.len();
        let mut terms: Vec<Vec<Vec<Expr>>> = vec![vec![Vec::new(); p]; rows];
        for ((_, carried), c) in self.base_columns.iter().zip(columns) {
            for (k, coefficient) in carried {
                for (i, e) in c.iter().enumerate() {
                    terms[i][*k].push(*coefficient * *e);
                }
            }
        }
        terms
            .into_iter()
            .map(|r| r.into_iter().map(Expr::add_all).collect())
            .collect()
    }

    /// Y and Π expanded into the polynomial normal form.
    pub fn normal_form(&self) -> LinearModel {
        self.expand(Normalizer::new())
            .expect("an expansion without a budget always finishes")
    }

    /// The normal form, refused when its expansion forms more than `budget` terms.
    pub fn normal_form_within(&self, budget: u64) -> Result<LinearModel, super::TooLarge> {
        self.expand(Normalizer::with_budget(budget))
    }

    fn expand(&self, mut nf: Normalizer) -> Result<LinearModel, super::TooLarge> {
        let out = LinearModel {
            regressor: self
                .regressor
                .iter()
                .map(|r| r.iter().map(|e| nf.normalize(*e)).collect())
                .collect(),
            parameters: self.parameters.iter().map(|e| nf.normalize(*e)).collect(),
            ..self.clone()
        };
        if nf.exceeded() {
            return Err(super::TooLarge { spent: nf.spent() });
        }
        Ok(out)
    }

    /// Values of the symbols Π is written in, from the file's numbers (standard parameters) and
    /// from `values` (the file's symbols).
    pub fn parameter_values(
        &self,
        values: &[(Symbol, f64)],
    ) -> Result<Vec<f64>, crate::expr::Unbound> {
        let mut ev = crate::expr::Evaluator::new(values.iter().copied());
        let mut all: Vec<(Symbol, f64)> = values.to_vec();
        if self.parameterisation == Parameterisation::Standard {
            for (p, v) in &self.standard {
                all.push((p.symbol(), ev.eval(*v)?));
            }
        }
        let mut ev = crate::expr::Evaluator::new(all);
        self.parameters.iter().map(|e| ev.eval(*e)).collect()
    }
}

fn transpose(columns: &[Vec<Expr>], n: usize) -> Vec<Vec<Expr>> {
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}
