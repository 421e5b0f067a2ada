//! The library's front door (DESIGN.md, "Library API"): read a robot, derive its exact model,
//! evaluate it at a state, generate its code. Everything else in the crate is what these few
//! items are built from.
//!
//! ```
//! let robot = denavit::Robot::from_file("examples/pr_arm.toml")?;
//! let model = robot.dynamics()?;
//! assert_eq!(model.mass_matrix()[0][0].to_string(), "m1 + m2");
//! let values = [("a1", 0.5), ("g", 9.81), ("m1", 2.0), ("m2", 1.5), ("l2", 0.4), ("I2", 0.1)];
//! let n = model.evaluate(&[0.1, 0.3], &[0.0, 0.0], &[0.0, 0.0], &values)?;
//! // At rest τ is g(q): g₂ = −g·l2·m2·sin(θ₂).
//! assert!((n.tau[1] - -9.81 * 0.4 * 1.5 * 0.3_f64.sin()).abs() < 1e-12);
//! let code = denavit::generate(&robot, &denavit::GenerateOptions::default())?;
//! assert!(code.contains("pub struct PrArm"));
//! # Ok::<(), denavit::Error>(())
//! ```

use crate::dynamics::base::{Grouping, LinearModel, Parameterisation};
use crate::dynamics::{state_values, Dynamics, Options};
use crate::expr::{free_symbols, Evaluator, Expr, Symbol};
use crate::generate::{generate_source, struct_name};
use crate::model::{load_file, parse_robot, Robot};
use crate::Error;
use nalgebra::{DMatrix, DVector};
use std::cell::OnceCell;
use std::path::Path;

impl Robot {
    /// Reads a robot file: URDF when its name ends in `.urdf`, else TOML. Errors carry the file,
    /// line, column and key.
    ///
    /// ```
    /// let robot = denavit::Robot::from_file("examples/pr_arm.toml")?;
    /// assert_eq!((robot.name.as_str(), robot.dof()), ("pr_arm", 2));
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn from_file(path: impl AsRef<Path>) -> Result<Robot, Error> {
        Ok(load_file(path.as_ref())?)
    }

    /// Reads a robot description from TOML text (errors name the file `<string>`).
    ///
    /// ```
    /// let text = "name = \"arm\"\ngravity = [0, 0, \"-g\"]\n[[joint]]\ntype = \"revolute\"\nalpah = 0\nmass = 1\n";
    /// let error = denavit::Robot::from_toml_str(text).unwrap_err();
    /// let at = error.location().expect("a file error has a location");
    /// assert_eq!((at.line, at.column, at.key.as_deref()), (5, 1, Some("joint[1].alpah")));
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Robot, Error> {
        Ok(parse_robot(text, "<string>")?)
    }

    /// Reads a robot from URDF text (errors name the file `<string>`); joints come in Pinocchio's
    /// order (depth first, siblings by name), fixed joints merged, gravity `[0, 0, -9.81]`.
    ///
    /// ```
    /// let text = r#"<robot name="pendulum">
    ///   <link name="base"/>
    ///   <joint name="hinge" type="continuous">
    ///     <parent link="base"/> <child link="bob"/> <axis xyz="0 1 0"/>
    ///   </joint>
    ///   <link name="bob">
    ///     <inertial> <origin xyz="0 0 -0.5"/> <mass value="2"/>
    ///       <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/> </inertial>
    ///   </link>
    /// </robot>"#;
    /// let model = denavit::Robot::from_urdf_str(text)?.dynamics()?;
    /// assert_eq!(model.mass_matrix()[0][0].to_string(), "0.5"); // m·r² = 2·0.5²
    /// let n = model.evaluate(&[0.3], &[0.0], &[0.0], &[])?;
    /// assert!((n.gravity[0] - 2.0 * 9.81 * 0.5 * 0.3_f64.sin()).abs() < 1e-12);
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn from_urdf_str(text: &str) -> Result<Robot, Error> {
        let options = crate::model::urdf::UrdfOptions::default();
        Ok(crate::model::urdf::parse_urdf(text, "<string>", &options)?)
    }

    /// What no real body has in the robot's numeric inertial data (the triangle inequality of an
    /// inertia broken, a joint that moves nothing, a centre of mass far outside): the model is
    /// derived all the same; the command line prints these to stderr.
    ///
    /// ```
    /// let puma = denavit::Robot::from_file("examples/puma560.toml")?;
    /// let joints: Vec<usize> = puma.warnings().iter().map(|w| w.joint + 1).collect();
    /// assert_eq!(joints, [1, 3]); // the Robotics Toolbox's link 1 has Izz alone
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn warnings(&self) -> Vec<crate::model::Warning> {
        crate::model::physical_warnings(self)
    }

    /// The exact symbolic model: B, C, g, τ and the base regressor Y with its parameters Π.
    ///
    /// ```
    /// let model = denavit::Robot::from_file("examples/pr_arm.toml")?.dynamics()?;
    /// assert_eq!(model.mass_matrix()[1][1].to_string(), "I2 + l2^2*m2");
    /// assert_eq!(model.base_parameters().len(), 3);
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn dynamics(&self) -> Result<Model, Error> {
        let options = Options::default();
        let linear = LinearModel::derive(self, options, Parameterisation::File)?;
        Ok(Model {
            robot: self.clone(),
            derived: Dynamics::derive(self, options),
            linear,
            normal: OnceCell::new(),
        })
    }
}

/// A robot's exact symbolic model. Its entries are shown in the polynomial normal form (expanded
/// on first use); `evaluate` evaluates the derived expressions, which is faster.
#[derive(Clone, Debug)]
pub struct Model {
    robot: Robot,
    derived: Dynamics,
    linear: LinearModel,
    normal: OnceCell<(Dynamics, LinearModel)>,
}

impl Model {
    fn normal(&self) -> &(Dynamics, LinearModel) {
        self.normal.get_or_init(|| {
            (
                self.derived.normal_form(&self.robot),
                self.linear.normal_form(),
            )
        })
    }
    /// B(q), n × n.
    pub fn mass_matrix(&self) -> &[Vec<Expr>] {
        &self.normal().0.mass_matrix
    }
    /// C(q, q̇), n × n, with the Christoffel symbols of the first kind.
    pub fn coriolis_matrix(&self) -> &[Vec<Expr>] {
        &self.normal().0.coriolis_matrix
    }
    /// g(q), the torque term on the left-hand side.
    pub fn gravity(&self) -> &[Expr] {
        &self.normal().0.gravity
    }
    /// τ = B q̈ + C q̇ + g + friction.
    pub fn tau(&self) -> &[Expr] {
        &self.normal().0.tau
    }
    /// Y(q, q̇, q̈), n × p, with τ = Y·Π.
    pub fn regressor(&self) -> &[Vec<Expr>] {
        &self.normal().1.regressor
    }
    /// Π, the p base parameters, polynomials in the dynamic parameters.
    pub fn base_parameters(&self) -> &[Expr] {
        &self.normal().1.parameters
    }
    /// The names of Π's entries.
    pub fn base_parameter_names(&self) -> &[String] {
        &self.linear.names
    }
    /// The whole symbolic model (B, C, g, friction, τ) in the normal form.
    pub fn dynamics(&self) -> &Dynamics {
        &self.normal().0
    }
    /// The linear parameterisation (Y, Π and how Π was found: `grouping`) in the normal form.
    pub fn linear(&self) -> &LinearModel {
        &self.normal().1
    }
    /// How the grouping coefficients of Π were found.
    pub fn grouping(&self) -> Grouping {
        self.linear.grouping
    }

    /// The model at the state (q, q̇, q̈), with a value for every symbol of the robot file.
    ///
    /// ```
    /// let model = denavit::Robot::from_file("examples/pr_arm.toml")?.dynamics()?;
    /// let values = [("a1", 0.5), ("g", 9.81), ("m1", 2.0), ("m2", 1.5), ("l2", 0.4), ("I2", 0.1)];
    /// let n = model.evaluate(&[0.1, 0.3], &[0.2, -0.4], &[1.0, 2.0], &values)?;
    /// let y_pi = &n.regressor * &n.base_parameters;
    /// assert!((y_pi - &n.tau).amax() < 1e-12);
    /// let missing = model.evaluate(&[0.1, 0.3], &[0.0; 2], &[0.0; 2], &values[1..]).unwrap_err();
    /// assert_eq!(missing, denavit::Error::MissingValues { symbols: vec!["a1".into()] });
    /// # Ok::<(), denavit::Error>(())
    /// ```
    pub fn evaluate(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        values: &[(&str, f64)],
    ) -> Result<Numbers, Error> {
        let values = self.bind(q, qd, qdd, values)?;
        let unbound = |u: crate::expr::Unbound| Error::MissingValues {
            symbols: vec![u.0.to_string()],
        };
        let m = self.derived.eval(&values).map_err(unbound)?;
        let mut ev = Evaluator::new(values.iter().copied());
        let regressor = self
            .linear
            .regressor
            .iter()
            .map(|r| r.iter().map(|e| ev.eval(*e)).collect())
            .collect::<Result<Vec<Vec<f64>>, _>>()
            .map_err(unbound)?;
        let parameters = self.linear.parameter_values(&values).map_err(unbound)?;
        let n = self.robot.dof();
        let matrix =
            |rows: &[Vec<f64>], cols: usize| DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j]);
        Ok(Numbers {
            mass_matrix: matrix(&m.mass_matrix, n),
            coriolis_matrix: matrix(&m.coriolis_matrix, n),
            gravity: DVector::from_vec(m.gravity),
            tau: DVector::from_vec(m.tau),
            regressor: matrix(&regressor, parameters.len()),
            base_parameters: DVector::from_vec(parameters),
        })
    }

    /// The values of the joint variables and of every symbol of the file, checked.
    fn bind(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        values: &[(&str, f64)],
    ) -> Result<Vec<(Symbol, f64)>, Error> {
        let n = self.robot.dof();
        let nq = self.robot.nq();
        for (what, v, expected) in [("q", q, nq), ("qd", qd, n), ("qdd", qdd, n)] {
            if v.len() != expected {
                return Err(Error::WrongLength {
                    what,
                    expected,
                    found: v.len(),
                });
            }
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(Error::NotFinite {
                    what: format!("{what}[{}]", i + 1),
                    value: *x,
                });
            }
        }
        let known = free_symbols(self.robot.constants());
        let mut bound = Vec::with_capacity(values.len() + 3 * n);
        for &(name, value) in values {
            let symbol = Symbol::new(name);
            if !known.contains(&symbol) {
                return Err(Error::UnknownSymbol {
                    symbol: name.to_string(),
                    known: known.iter().map(|s| s.name().to_string()).collect(),
                });
            }
            if !value.is_finite() {
                return Err(Error::NotFinite {
                    what: name.to_string(),
                    value,
                });
            }
            bound.push((symbol, value));
        }
        let missing: Vec<String> = known
            .iter()
            .filter(|s| !bound.iter().any(|(b, _)| b == *s))
            .map(|s| s.name().to_string())
            .collect();
        if !missing.is_empty() {
            return Err(Error::MissingValues { symbols: missing });
        }
        bound.extend(state_values(&self.robot, q, qd, qdd));
        Ok(bound)
    }
}

/// The model evaluated at one state (what [`Model::evaluate`] returns).
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    pub mass_matrix: DMatrix<f64>,
    pub coriolis_matrix: DMatrix<f64>,
    pub gravity: DVector<f64>,
    pub tau: DVector<f64>,
    /// Y, n × p.
    pub regressor: DMatrix<f64>,
    /// Π, with Y·Π = τ.
    pub base_parameters: DVector<f64>,
}

/// How to generate a robot's code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GenerateOptions {
    /// The generated struct's name (default: the robot's name in CamelCase).
    pub struct_name: Option<String>,
    /// Which symbols are the dynamic parameters of the regressor and base parameters.
    pub parameters: Parameterisation,
    /// The first line of the file's header comment.
    pub header: String,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            struct_name: None,
            parameters: Parameterisation::File,
            header: "Generated by denavit.".to_string(),
        }
    }
}

/// The robot's generated Rust source (nalgebra only), as `denavit generate` writes it.
///
/// ```
/// let robot = denavit::Robot::from_file("examples/pr_arm.toml")?;
/// let options = denavit::GenerateOptions { struct_name: Some("Arm".into()), ..Default::default() };
/// let code = denavit::generate(&robot, &options)?;
/// assert!(code.contains("pub struct Arm") && code.contains("pub fn mass_matrix"));
/// # Ok::<(), denavit::Error>(())
/// ```
pub fn generate(robot: &Robot, options: &GenerateOptions) -> Result<String, Error> {
    let name = options
        .struct_name
        .clone()
        .unwrap_or_else(|| struct_name(&robot.name));
    let (text, _) = generate_source(robot, &name, options.parameters, &options.header)?;
    Ok(text)
}
