//! The seed's arm through the front door alone; exits non-zero when anything differs.

fn main() -> Result<(), denavit::Error> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/pr_arm.toml");
    let robot = denavit::Robot::from_file(root)?;
    let model = robot.dynamics()?;
    let b: Vec<Vec<String>> = model
        .mass_matrix()
        .iter()
        .map(|r| r.iter().map(|e| e.to_string()).collect())
        .collect();
    let want = [
        ["m1 + m2", "l2*m2*cos(theta2)"],
        ["l2*m2*cos(theta2)", "I2 + l2^2*m2"],
    ];
    assert_eq!(b, want.map(|r| r.map(String::from).to_vec()).to_vec());
    assert_eq!(model.gravity()[1].to_string(), "-g*l2*m2*sin(theta2)");
    let values = [("a1", 0.5), ("g", 9.81), ("m1", 2.0), ("m2", 1.5), ("l2", 0.4), ("I2", 0.1)];
    let n = model.evaluate(&[0.1, 0.7], &[0.3, -0.4], &[1.2, -0.5], &values)?;
    let residual = (&n.regressor * &n.base_parameters - &n.tau).amax();
    assert!(residual < 1e-12, "Y·Π − τ = {residual}");
    let code = denavit::generate(&robot, &denavit::GenerateOptions::default())?;
    assert!(code.contains("pub struct PrArm"));
    let error = denavit::Robot::from_toml_str("name = \"x\"\ngravity = [0, 0, 0]\njiont = 1\n")
        .expect_err("a misspelt key");
    assert_eq!(error.location().map(|l| l.line), Some(3));
    println!("front door without the command line: the seed's arm, B = {b:?}");
    Ok(())
}
