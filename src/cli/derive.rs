//! `denavit derive`: the symbolic model in text, LaTeX or JSON.

use super::{parameterisation, Format, Parameters};
use crate::dynamics::base::{LinearModel, Parameterisation};
use crate::dynamics::regressor::with_standard_parameters;
use crate::dynamics::{Dynamics, Options};
use crate::expr::{Expr, Normalizer};
use crate::model::Robot;
use crate::output::extra::{extras_latex, extras_text, Extra, Shape};
use crate::output::{json_symbolic, latex, latex_names, text, Quantity};

pub fn selection(only: Option<&[String]>) -> Result<Vec<Quantity>, String> {
    match only {
        None => Ok(Quantity::ALL.to_vec()),
        Some(list) => {
            let mut qs = list
                .iter()
                .map(|s| Quantity::parse(s))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| e.to_string())?;
            qs.sort();
            qs.dedup();
            Ok(qs)
        }
    }
}

/// The default budget of the expansion (`--max-terms`): the largest bundled robots form under
/// 2 million terms (the generic 6R arm 1.6 M in 6 s); 5 million is about 20 s and 0.5 GB.
pub const MAX_TERMS: u64 = 5_000_000;

pub fn run(
    path: &super::RobotInput,
    format: Format,
    only: Option<&[String]>,
    no_coriolis: bool,
    p: Parameters,
    max_terms: u64,
) -> Result<String, String> {
    let only = selection(only)?;
    let file_robot = super::load_robot(path)?;
    let options = Options {
        coriolis: !no_coriolis,
    };
    let parameters = parameterisation(p);
    let too_large = |what: &str| {
        format!(
            "the expanded {what} of {} is too large to print: its normal form passed {max_terms} terms and was stopped. \
             `denavit eval` evaluates it and `denavit generate` compiles it without expanding; \
             --max-terms raises the limit (about 4 µs and 100 bytes a term)",
            file_robot.name
        )
    };
    let needs_linear = [Quantity::Y, Quantity::SlotineLi, Quantity::Energy];
    let linear = if needs_linear.iter().any(|q| only.contains(q)) {
        let l = LinearModel::derive(&file_robot, options, parameters).map_err(|e| e.to_string())?;
        Some(
            l.normal_form_within(max_terms)
                .map_err(|_| too_large("regressor"))?,
        )
    } else {
        None
    };
    // B, C, g and τ in the same parameters as Π.
    let robot = if parameters == Parameterisation::Standard {
        with_standard_parameters(&file_robot)
    } else {
        file_robot.clone()
    };
    let d = Dynamics::derive(&robot, options)
        .normal_form_within(&robot, max_terms)
        .map_err(|_| too_large("model"))?;
    let mut nf = Normalizer::with_budget(max_terms);
    let extras = further(
        &mut nf,
        &file_robot,
        &robot,
        &d,
        linear.as_ref(),
        options,
        &only,
    );
    if nf.exceeded() {
        return Err(too_large("model's further quantities"));
    }
    let linear = linear.as_ref();
    Ok(match format {
        Format::Text => text(&robot, &d, linear, &only) + &extras_text(&extras),
        Format::Latex => {
            latex(&robot, &d, linear, &only) + &extras_latex(&extras, &latex_names(&robot))
        }
        Format::Json => json_symbolic(&robot, &d, linear, &only, &extras) + "\n",
    })
}

/// The selected quantities beyond the seed's, in normal form: C q̇ and the derivatives of τ from
/// the model `d` (in the parameters of Π), the Slotine–Li and energy regressors from the file's
/// robot and Π, T and U from `robot`.
fn further(
    nf: &mut Normalizer,
    file_robot: &Robot,
    robot: &Robot,
    d: &Dynamics,
    linear: Option<&LinearModel>,
    options: Options,
    only: &[Quantity],
) -> Vec<Extra> {
    let mut nf_rows = |m: Vec<Vec<Expr>>| -> Vec<Vec<Expr>> {
        m.into_iter()
            .map(|r| r.into_iter().map(|e| nf.normalize(e)).collect())
            .collect()
    };
    let mut out = Vec::new();
    for quantity in only.iter().filter(|q| !q.is_seed()) {
        match quantity {
            Quantity::CoriolisVector => out.push(coriolis_vector(robot, d, &mut nf_rows)),
            Quantity::Derivatives => out.extend(derivatives(robot, d, &mut nf_rows)),
            Quantity::SlotineLi => {
                let Some(m) = linear else { continue };
                let rows =
                    crate::dynamics::slotine_li::slotine_li_regressor(file_robot, m, options);
                out.push(Extra {
                    key: "Y_ref",
                    title: "Y_ref(q, qd, qd_r, qdd_r), the Slotine-Li regressor: Y_ref*Pi = B qdd_r + C qd_r + g + friction(qd)",
                    text: "y_ref",
                    latex: "y^{r}",
                    shape: Shape::Matrix,
                    rows: nf_rows(rows),
                });
            }
            Quantity::Energy => out.extend(energies(file_robot, robot, d, linear, &mut nf_rows)),
            _ => {}
        }
    }
    out
}

/// Rows of expressions in normal form.
type NormalRows<'a> = &'a mut dyn FnMut(Vec<Vec<Expr>>) -> Vec<Vec<Expr>>;

/// C q̇ from the model's C.
fn coriolis_vector(robot: &Robot, d: &Dynamics, nf_rows: NormalRows) -> Extra {
    let qd: Vec<Expr> = robot.qd().into_iter().map(Expr::symbol).collect();
    let n = robot.dof();
    let cqd = (0..n)
        .map(|i| {
            Expr::add_all(
                (0..n)
                    .map(|j| d.coriolis_matrix[i][j] * qd[j])
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    Extra {
        key: "Cqd",
        title: "C(q, qd) qd",
        text: "cqd",
        latex: "(C\\dot{q})",
        shape: Shape::Vector,
        rows: nf_rows(vec![cqd]),
    }
}

/// ∂τ/∂q (in the tangent space with a floating base) and ∂τ/∂q̇.
fn derivatives(robot: &Robot, d: &Dynamics, nf_rows: NormalRows) -> Vec<Extra> {
    let dq = crate::dynamics::floating::tangent_jacobian(robot, &d.tau);
    let dq = Extra {
        key: "dtau_dq",
        title: "dtau/dq",
        text: "dtau_dq",
        latex: "\\left(\\partial\\tau/\\partial q\\right)",
        shape: Shape::Matrix,
        rows: nf_rows(dq),
    };
    let dqd = crate::expr::jacobian(&d.tau, &robot.qd());
    let dqd = Extra {
        key: "dtau_dqd",
        title: "dtau/dqd",
        text: "dtau_dqd",
        latex: "\\left(\\partial\\tau/\\partial\\dot{q}\\right)",
        shape: Shape::Matrix,
        rows: nf_rows(dqd),
    };
    vec![dq, dqd]
}

/// T and U, and with Π their regressors.
fn energies(
    file_robot: &Robot,
    robot: &Robot,
    d: &Dynamics,
    linear: Option<&LinearModel>,
    nf_rows: NormalRows,
) -> Vec<Extra> {
    use crate::dynamics::energy as e;
    let (t, u) = e::robot_energies(robot, &d.mass_matrix);
    let mut out = vec![
        Extra {
            key: "T",
            title: "kinetic energy T(q, qd)",
            text: "T",
            latex: "T",
            shape: Shape::Scalar,
            rows: nf_rows(vec![vec![t]]),
        },
        Extra {
            key: "U",
            title: "potential energy U(q)",
            text: "U",
            latex: "U",
            shape: Shape::Scalar,
            rows: nf_rows(vec![vec![u]]),
        },
    ];
    let Some(m) = linear else { return out };
    let yt = e::kinetic_energy_regressor(file_robot, m);
    let yu = e::potential_energy_regressor(file_robot, m);
    out.push(Extra {
        key: "Y_T",
        title: "kinetic energy regressor: T = Y_T*Pi",
        text: "y_T",
        latex: "y^{T}",
        shape: Shape::Vector,
        rows: nf_rows(vec![yt]),
    });
    out.push(Extra {
        key: "Y_U",
        title: "potential energy regressor: U = Y_U*Pi + U0 (U0 constant)",
        text: "y_U",
        latex: "y^{U}",
        shape: Shape::Vector,
        rows: nf_rows(vec![yu]),
    });
    out
}
