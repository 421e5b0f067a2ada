//! The library's front door as a user calls it: `Robot::from_file` / `from_toml_str`,
//! `robot.dynamics()`, `model.evaluate(...)`, `denavit::generate`, and `denavit::Error` with its
//! location as data. The seed's arm exactly; the Puma 560 against the Robotics Toolbox.

mod support;

use denavit::error::ModelErrorKind;
use denavit::{Error, GenerateOptions, Robot};
use support::{e, rel_err, root};

#[test]
fn the_seeds_arm_exactly() {
    let robot = Robot::from_file(root().join("examples/pr_arm.toml")).expect("reads");
    let model = robot.dynamics().expect("derives");
    let b = model.mass_matrix();
    assert_eq!(b[0][0], e("m1 + m2"));
    assert_eq!(b[0][1], e("l2*m2*cos(theta2)"));
    assert_eq!(b[1][0], e("l2*m2*cos(theta2)"));
    assert_eq!(b[1][1], e("I2 + l2^2*m2"));
    assert_eq!(model.gravity()[1], e("-g*l2*m2*sin(theta2)"));
    assert_eq!(
        model.coriolis_matrix()[0][1],
        e("-l2*m2*theta2_d*sin(theta2)")
    );
    // The seed's Π (in the engine's order of the base columns).
    let mut pi = model.base_parameters().to_vec();
    pi.sort_by_key(|p| p.to_string());
    let mut want = [e("m1 + m2"), e("l2*m2"), e("I2 + l2^2*m2")];
    want.sort_by_key(|p| p.to_string());
    assert_eq!(pi, want);
    assert_eq!(model.base_parameter_names().len(), 3);
}

#[test]
fn evaluate_gives_the_engines_numbers_and_y_pi_is_tau() {
    let model = Robot::from_file(root().join("examples/pr_arm.toml"))
        .and_then(|r| r.dynamics())
        .expect("derives");
    let (m1, m2, l2, i2, g) = (2.0, 1.5, 0.4, 0.1, 9.81);
    let values = [
        ("a1", 0.5),
        ("g", g),
        ("m1", m1),
        ("m2", m2),
        ("l2", l2),
        ("I2", i2),
    ];
    let (q, qd, qdd) = ([0.1, 0.7], [0.3, -0.4], [1.2, -0.5]);
    let n = model.evaluate(&q, &qd, &qdd, &values).expect("evaluates");
    // The seed's closed forms, written out by hand.
    let (s2, c2) = q[1].sin_cos();
    let tau = [
        (m1 + m2) * qdd[0] + m2 * l2 * c2 * qdd[1] - m2 * l2 * s2 * qd[1] * qd[1],
        m2 * l2 * c2 * qdd[0] + (i2 + m2 * l2 * l2) * qdd[1] - m2 * g * l2 * s2,
    ];
    assert!(rel_err(n.tau.as_slice(), &tau, 1e-3) < 1e-14, "{}", n.tau);
    assert_eq!(n.mass_matrix[(0, 0)], m1 + m2);
    assert!((n.gravity[1] + m2 * g * l2 * s2).abs() < 1e-14);
    let y_pi = &n.regressor * &n.base_parameters;
    assert!(rel_err(y_pi.as_slice(), n.tau.as_slice(), 1e-3) < 1e-14);
    assert_eq!(n.regressor.shape(), (2, 3));
    assert_eq!(n.coriolis_matrix.shape(), (2, 2));
}

#[test]
fn evaluate_refuses_bad_state_and_values_with_typed_errors() {
    let model = Robot::from_file(root().join("examples/pr_arm.toml"))
        .and_then(|r| r.dynamics())
        .expect("derives");
    let values = [
        ("a1", 0.5),
        ("g", 9.81),
        ("m1", 2.0),
        ("m2", 1.5),
        ("l2", 0.4),
        ("I2", 0.1),
    ];
    let z = [0.0, 0.0];
    assert_eq!(
        model.evaluate(&[0.1], &z, &z, &values).unwrap_err(),
        Error::WrongLength {
            what: "q",
            expected: 2,
            found: 1
        }
    );
    assert!(matches!(
        model.evaluate(&z, &[f64::NAN, 0.0], &z, &values),
        Err(Error::NotFinite { .. })
    ));
    assert_eq!(
        model.evaluate(&z, &z, &z, &values[..5]).unwrap_err(),
        Error::MissingValues {
            symbols: vec!["I2".into()]
        }
    );
    let mut extra = values.to_vec();
    extra.push(("l3", 1.0));
    match model.evaluate(&z, &z, &z, &extra).unwrap_err() {
        Error::UnknownSymbol { symbol, known } => {
            assert_eq!(symbol, "l3");
            assert!(known.contains(&"l2".to_string()));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        model.evaluate(&z, &z, &z, &values).is_ok(),
        "the control case"
    );
}

#[test]
fn a_misspelt_key_carries_its_location_and_kind_as_data() {
    let text = std::fs::read_to_string(root().join("examples/pr_arm.toml"))
        .expect("bundled")
        .replace("alpha = \"pi/2\"", "alpah = \"pi/2\"");
    let error = Robot::from_toml_str(&text).unwrap_err();
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with("alpah"))
        .expect("there");
    let at = error.location().expect("located");
    assert_eq!((at.line, at.column), (line, 1));
    assert_eq!(at.key.as_deref(), Some("joint[1].alpah"));
    let Error::Model(m) = &error else {
        panic!("{error:?}")
    };
    assert_eq!(
        m.kind,
        ModelErrorKind::UnknownKey {
            key: "alpah".into(),
            suggestion: Some("alpha".into())
        }
    );
    // A file that cannot be read is an error about the whole file: no line to point at.
    let missing = Robot::from_file(root().join("examples/no_such_robot.toml")).unwrap_err();
    assert!(missing.location().is_none());
    assert!(matches!(
        &missing,
        Error::Model(m) if matches!(m.kind, ModelErrorKind::Unreadable { .. })
    ));
}

#[test]
fn the_puma_560_evaluates_as_the_robotics_toolbox() {
    let model = Robot::from_file(root().join("examples/puma560.toml"))
        .and_then(|r| r.dynamics())
        .expect("derives");
    let text = std::fs::read_to_string(root().join("tests/data/rtb_puma560.json")).expect("data");
    let data: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let nums = |v: &serde_json::Value| -> Vec<f64> {
        let flat: Vec<serde_json::Value> = match v.as_array().expect("array").first() {
            Some(serde_json::Value::Array(_)) => v
                .as_array()
                .expect("rows")
                .iter()
                .flat_map(|r| r.as_array().expect("row").clone())
                .collect(),
            _ => v.as_array().expect("array").clone(),
        };
        flat.iter().map(|x| x.as_f64().expect("number")).collect()
    };
    let samples = data["samples_rigid"].as_array().expect("samples");
    for s in samples.iter().take(5) {
        let (q, qd, qdd) = (nums(&s["q"]), nums(&s["qd"]), nums(&s["qdd"]));
        let n = model.evaluate(&q, &qd, &qdd, &[]).expect("numeric robot");
        assert!(rel_err(n.tau.as_slice(), &nums(&s["tau"]), 1e-3) < 1e-10);
        assert!(rel_err(n.gravity.as_slice(), &nums(&s["g"]), 1e-3) < 1e-10);
        // RTB's M is row-major; nalgebra's storage is column-major, and B is symmetric.
        assert!(rel_err(n.mass_matrix.as_slice(), &nums(&s["M"]), 1e-3) < 1e-10);
    }
}

#[test]
fn generate_is_the_command_lines_code() {
    let robot = Robot::from_file(root().join("examples/pr_arm.toml")).expect("reads");
    let options = GenerateOptions {
        header: "From pr_arm.toml; regenerate with `denavit generate pr_arm.toml -o FILE.rs`."
            .into(),
        ..GenerateOptions::default()
    };
    let code = denavit::generate(&robot, &options).expect("generates");
    let golden = std::fs::read_to_string(root().join("tests/generated/pr_arm.rs")).expect("golden");
    assert_eq!(code, golden);
}

#[test]
fn errors_of_the_derivation_are_typed() {
    use denavit::dynamics::base::BaseParameterError;
    use denavit::generate::GenerateError;
    use denavit::linalg::relations::RelationError;
    // A mass that no f64 holds (the readers refuse one; a robot built in code can have it): its
    // base parameters' exact rationals outgrow the primes, and the error says so as data, through
    // every layer.
    let mut robot = Robot::from_file(root().join("examples/pr_arm.toml")).expect("reads");
    robot.joints[1].link.mass = e("10^400");
    let error = denavit::generate(&robot, &GenerateOptions::default()).expect_err("refused");
    assert!(
        matches!(
            &error,
            Error::Generation(GenerateError::BaseParameters(
                BaseParameterError::Regrouping(RelationError::Unsettled { primes: 24 })
            ))
        ),
        "{error:?}"
    );
    assert!(
        error.to_string().contains("did not settle over 24 primes"),
        "{error}"
    );
    // The front door's `dynamics` the same, without the generator's layer.
    let Err(error) = robot.dynamics() else {
        panic!("refused")
    };
    assert!(
        matches!(
            &error,
            Error::BaseParameters(BaseParameterError::Regrouping(_))
        ),
        "{error:?}"
    );
}
