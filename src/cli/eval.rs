//! `denavit eval`: the model at one state (q, q̇, q̈) as numbers, in one JSON object.

use super::{parameterisation, Parameters};
use crate::dynamics::base::{with_geometry_values, LinearModel};
use crate::dynamics::{state_values, Dynamics, Options};
use crate::expr::{free_symbols, parse, Evaluator, Symbol};
use crate::output::{json_numeric, NumericLinear};

/// Parses `0.1,-0.2,pi/2` into n numbers.
pub fn vector(flag: &str, text: Option<&str>, n: usize) -> Result<Vec<f64>, String> {
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != n {
        return Err(format!(
            "--{flag} has {} values but the robot has {n} joints",
            items.len()
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, s)| number(s).map_err(|e| format!("--{flag}, value {}: {e}", i + 1)))
        .collect()
}

/// A number or a constant expression (`pi/2`).
fn number(s: &str) -> Result<f64, String> {
    let e = parse(s.trim()).map_err(|e| format!("`{}`: {e}", s.trim()))?;
    let x = Evaluator::new([])
        .eval(e)
        .map_err(|u| format!("`{}` is not a number (symbol `{}`)", s.trim(), u.0))?;
    if !x.is_finite() {
        return Err(format!("`{}` is not a finite number", s.trim()));
    }
    Ok(x)
}

#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    robot: super::RobotInput,
    /// Joint positions, comma-separated (expressions allowed: pi/2).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Joint velocities (default: zeros).
    #[arg(long, allow_hyphen_values = true)]
    qd: Option<String>,
    /// Joint accelerations (default: zeros).
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
    /// A value for a symbol of the file: SYMBOL=VALUE (repeatable).
    #[arg(long = "set", value_name = "SYMBOL=VALUE")]
    set: Vec<String>,
    #[arg(long)]
    no_coriolis: bool,
    #[arg(long, value_enum, default_value = "file")]
    parameters: Parameters,
    /// Also print `dtau_dq` and `dtau_dqd`, the derivatives of tau at the state.
    #[arg(long)]
    derivatives: bool,
    /// Joint torques: also print `qdd_forward`, the forward dynamics B⁻¹(tau − C qd − g − friction).
    #[arg(long, allow_hyphen_values = true, value_name = "T1,...")]
    tau: Option<String>,
    /// Reference velocities q̇_r: also print `Y_ref`, the Slotine–Li regressor with
    /// Y_ref·Pi = B qdd_r + C(q, qd) qd_r + g + friction(qd) (default: zeros).
    #[arg(long, allow_hyphen_values = true, value_name = "QD_R1,...")]
    qd_ref: Option<String>,
    /// Reference accelerations q̈_r for `Y_ref` (default: zeros).
    #[arg(long, allow_hyphen_values = true, value_name = "QDD_R1,...")]
    qdd_ref: Option<String>,
}

pub fn run(args: &EvalArgs) -> Result<String, String> {
    let (set, no_coriolis, p) = (&args.set, args.no_coriolis, args.parameters);
    let robot = super::load_robot(&args.robot)?;
    let n = robot.dof();
    let (q, qd, qdd) = (
        vector("q", Some(&args.q), robot.nq())?,
        vector("qd", args.qd.as_deref(), n)?,
        vector("qdd", args.qdd.as_deref(), n)?,
    );
    let mut values = symbol_values(&robot, set)?;
    values.extend(state_values(&robot, &q, &qd, &qdd));
    let options = Options {
        coriolis: !no_coriolis,
    };
    let d = Dynamics::derive(&robot, options);
    let m = d.eval(&values).map_err(super::unbound)?;
    // Y and Π are evaluated at these values: grouped on the geometry they give.
    let geometry = with_geometry_values(&robot, &values);
    let linear =
        LinearModel::derive(&geometry, options, parameterisation(p)).map_err(|e| e.to_string())?;
    let mut ev = Evaluator::new(values.iter().copied());
    let regressor = eval_matrix(&mut ev, &linear.regressor)?;
    let parameters = linear.parameter_values(&values).map_err(super::unbound)?;
    let mut extras: Vec<(&str, Vec<Vec<f64>>)> = Vec::new();
    if args.derivatives {
        // ∂τ/∂q in the tangent space (a floating base's pose perturbed as q ⊕ δ).
        let dq = crate::dynamics::floating::tangent_jacobian(&robot, &d.tau);
        extras.push(("dtau_dq", eval_matrix(&mut ev, &dq)?));
        let dqd = eval_matrix(&mut ev, &crate::expr::jacobian(&d.tau, &robot.qd()))?;
        extras.push(("dtau_dqd", dqd));
    }
    if args.qd_ref.is_some() || args.qdd_ref.is_some() {
        let qd_r = vector("qd-ref", args.qd_ref.as_deref(), n)?;
        let qdd_r = vector("qdd-ref", args.qdd_ref.as_deref(), n)?;
        let y_ref = crate::dynamics::slotine_li::slotine_li_regressor(&robot, &linear, options);
        let mut reference = values.clone();
        reference.extend(robot.qd_ref().into_iter().zip(qd_r));
        reference.extend(robot.qdd_ref().into_iter().zip(qdd_r));
        extras.push((
            "Y_ref",
            eval_matrix(&mut Evaluator::new(reference), &y_ref)?,
        ));
    }
    if let Some(text) = &args.tau {
        let tau_in = vector("tau", Some(text), n)?;
        let b = nalgebra::DMatrix::from_fn(n, n, |i, j| m.mass_matrix[i][j]);
        // The bias C q̇ + g + friction is τ − B q̈ at the given state.
        let rhs = nalgebra::DVector::from_fn(n, |i, _| {
            let b_qdd: f64 = (0..n).map(|j| m.mass_matrix[i][j] * qdd[j]).sum();
            tau_in[i] - (m.tau[i] - b_qdd)
        });
        let x = b
            .cholesky()
            .ok_or("B(q) is not positive definite at this state")?
            .solve(&rhs);
        extras.push(("qdd_forward", vec![x.iter().copied().collect()]));
    }
    json_numeric(
        &robot,
        &m,
        &NumericLinear {
            regressor,
            parameters,
            names: linear.names.clone(),
            grouping: linear.grouping,
        },
        &extras,
        &frame_poses(&robot, &values)?,
    )
    .map(|s| s + "\n")
    .map_err(|e| format!("{e}: check the values given with --set"))
}

/// The values `--set SYMBOL=VALUE` gives the robot's symbols: every symbol needs one, and each
/// must be a symbol of the robot.
pub(super) fn symbol_values(
    robot: &crate::model::Robot,
    set: &[String],
) -> Result<Vec<(Symbol, f64)>, String> {
    symbol_values_requiring(robot, set, &free_symbols(robot.constants()))
}

/// As `symbol_values`, with only the symbols in `required` needing a value (identification
/// needs the geometry's; the inertial parameters are what it estimates).
pub(super) fn symbol_values_requiring(
    robot: &crate::model::Robot,
    set: &[String],
    required: &[Symbol],
) -> Result<Vec<(Symbol, f64)>, String> {
    let known = free_symbols(robot.constants());
    let mut values: Vec<(Symbol, f64)> = Vec::new();
    for item in set {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| format!("--set `{item}`: expected SYMBOL=VALUE"))?;
        let sym = Symbol::new(name.trim());
        if !known.contains(&sym) {
            let list: Vec<String> = known.iter().map(|s| s.name().to_string()).collect();
            return Err(format!(
                "--set `{}`: not a symbol of the robot (its symbols: {})",
                name.trim(),
                list.join(", ")
            ));
        }
        values.push((
            sym,
            number(value).map_err(|e| format!("--set {}: {e}", name.trim()))?,
        ));
    }
    let missing: Vec<String> = required
        .iter()
        .filter(|s| !values.iter().any(|(v, _)| v == *s))
        .map(|s| s.name().to_string())
        .collect();
    if !missing.is_empty() {
        let hint: Vec<String> = missing.iter().map(|m| format!("--set {m}=VALUE")).collect();
        return Err(format!(
            "symbols without a value: {} (give them with {})",
            missing.join(", "),
            hint.join(" ")
        ));
    }
    Ok(values)
}

/// Every entry of a matrix of expressions as a number.
fn eval_matrix(ev: &mut Evaluator, m: &[Vec<crate::expr::Expr>]) -> Result<Vec<Vec<f64>>, String> {
    m.iter()
        .map(|r| {
            r.iter()
                .map(|e| ev.eval(*e))
                .collect::<Result<Vec<f64>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(super::unbound)
}

/// A frame's name and its pose as rows.
type NamedPose = (String, Vec<Vec<f64>>);

/// Every named frame's pose in the base frame (4 × 4, row-major) at the state in `values`.
fn frame_poses(
    robot: &crate::model::Robot,
    values: &[(Symbol, f64)],
) -> Result<Vec<NamedPose>, String> {
    let chain = robot.instance_f64(values).map_err(super::unbound)?;
    let value = |s: &Symbol| values.iter().find(|(v, _)| v == s).map_or(0.0, |(_, x)| *x);
    let q: Vec<f64> = robot.q().iter().map(value).collect();
    let o = robot.nq() - robot.joint_dof();
    let frames = crate::kinematics::forward_kinematics(&chain, &q[o..]);
    let world = crate::kinematics::world_from_base(&q[..o]);
    let mut ev = Evaluator::new(values.iter().copied());
    let mut out = Vec::new();
    for f in &robot.frames {
        let mut err = None;
        let pose = f.pose.map(&mut |e| {
            ev.eval(*e).unwrap_or_else(|u| {
                err = Some(u.to_string());
                f64::NAN
            })
        });
        if let Some(e) = err {
            return Err(e);
        }
        let t = match f.body {
            Some(b) => frames.link[b].then(&pose),
            None => pose,
        };
        let t = world.then(&t);
        let mut m: Vec<Vec<f64>> = (0..3)
            .map(|i| vec![t.rot[i][0], t.rot[i][1], t.rot[i][2], t.pos[i]])
            .collect();
        m.push(vec![0.0, 0.0, 0.0, 1.0]);
        out.push((f.name.clone(), m));
    }
    Ok(out)
}
