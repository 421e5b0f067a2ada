//! Inertial data no real body has: warnings that name the joint and the values (the model is
//! derived all the same), on the command line's stderr and from the library.

mod support;

use denavit::model::WarningKind;
use denavit::Robot;
use support::{denavit, root};

const ARM: &str = r#"name = "arm"
gravity = [0, 0, -9.81]
[[joint]]
type = "revolute"
name = "shoulder"
a = 0.5
mass = 2
com = [-0.25, 0, 0]
inertia = INERTIA
[[joint]]
type = "revolute"
name = "wrist"
a = 0.1
mass = MASS
com = COM
"#;

fn arm(inertia: &str, mass: &str, com: &str) -> Robot {
    let text = ARM
        .replace("INERTIA", inertia)
        .replace("MASS", mass)
        .replace("COM", com);
    Robot::from_toml_str(&text).expect("parses")
}

#[test]
fn a_physical_arm_has_no_warning() {
    let robot = arm("{ xx = 0.01, yy = 0.05, zz = 0.05 }", "1", "[0, 0, 0]");
    assert_eq!(robot.warnings(), []);
    let panda = Robot::from_file(root().join("examples/panda.toml")).expect("reads");
    assert_eq!(panda.warnings(), []);
}

#[test]
fn a_broken_triangle_inequality_names_the_body_and_its_moments() {
    // Ixx + Iyy < Izz, and the same after a rotation (off-diagonal entries).
    for inertia in [
        "{ xx = 0.01, yy = 0.01, zz = 0.05 }",
        "[[0.03, 0.02, 0], [0.02, 0.03, 0], [0, 0, 0.09]]",
    ] {
        let w = arm(inertia, "1", "[0, 0, 0]").warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!((w[0].joint, w[0].name.as_str()), (0, "shoulder"));
        let WarningKind::TriangleInequality { principal } = w[0].kind else {
            panic!("{w:?}")
        };
        assert!(principal[0] + principal[1] < principal[2], "{principal:?}");
        assert!(w[0].to_string().contains("triangle inequality"), "{}", w[0]);
    }
}

#[test]
fn a_joint_that_moves_nothing_makes_b_singular() {
    let w = arm("{ xx = 0.01, yy = 0.05, zz = 0.05 }", "0", "[0, 0, 0]").warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!((w[0].joint, &w[0].kind), (1, &WarningKind::MovesNothing));
    // A symbolic mass is something.
    assert_eq!(
        arm("{ xx = 0.01, yy = 0.05, zz = 0.05 }", "\"m\"", "[0, 0, 0]").warnings(),
        []
    );
}

#[test]
fn a_centre_of_mass_far_outside_the_robot() {
    let w = arm("{ xx = 0.01, yy = 0.05, zz = 0.05 }", "1", "[0, 40, 0]").warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    match w[0].kind {
        WarningKind::CentreOfMassFarAway { distance, size } => {
            assert_eq!(distance, 40.0);
            assert!((size - 0.6).abs() < 1e-12, "{size}");
        }
        ref k => panic!("{k:?}"),
    }
}

#[test]
fn the_command_line_warns_on_stderr_and_still_derives() {
    let (ok, out, err) = denavit(&["derive", "examples/puma560.toml", "--only", "g"]);
    assert!(ok, "{err}");
    assert!(out.contains("g(q):"));
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 2, "{err}");
    assert!(
        warnings[0].contains("examples/puma560.toml: joint[1] (q1)"),
        "{err}"
    );
    assert!(warnings[1].contains("0.0125 + 0.066 < 0.086"), "{err}");
}
