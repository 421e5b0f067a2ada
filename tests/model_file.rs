//! The robot TOML reader: the example robots parse, and each kind of bad input is an error that
//! names the line, column and key, with a lowercase message. No input makes the reader panic.

use denavit::expr::{Expr, Rational};
use denavit::model::{parse_robot, Convention, Coulomb, JointType, ModelError, Robot};

const PR_ARM: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pr_arm.toml"));
const PUMA560: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/puma560.toml"
));
const PANDA: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/panda.toml"));

/// A one-joint robot with `joint` as the joint table's body.
fn one_joint(joint: &str) -> String {
    format!("name = \"r\"\ngravity = [0, 0, \"-g\"]\n\n[[joint]]\n{joint}")
}

fn parse_ok(source: &str) -> Robot {
    parse_robot(source, "robot.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn parse_err(source: &str) -> ModelError {
    match parse_robot(source, "robot.toml") {
        Ok(_) => panic!("expected an error for:\n{source}"),
        Err(e) => e,
    }
}

/// The 1-based line and column of the first occurrence of `needle` in `source`.
fn position_of(source: &str, needle: &str) -> (usize, usize) {
    let offset = source
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the source"));
    let before = &source[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}

/// The error is at the first occurrence of `needle`, with this key and message.
fn assert_error(source: &str, needle: &str, key: &str, message: &str) {
    let e = parse_err(source);
    assert_eq!(e.file, "robot.toml");
    assert_eq!((e.key(), e.message().as_str()), (key, message), "{e}");
    assert_eq!((e.line(), e.column()), position_of(source, needle), "{e}");
}

fn num(n: i64, d: i64) -> Expr {
    Expr::num(Rational::new(n, d))
}

#[test]
fn parses_pr_arm() {
    let robot = parse_ok(PR_ARM);
    assert_eq!(robot.name, "pr_arm");
    assert_eq!(robot.convention, Convention::Dh);
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.joints[0].kind, JointType::Prismatic);
    assert_eq!(robot.joints[1].kind, JointType::Revolute);
    let names: Vec<String> = robot
        .q()
        .iter()
        .chain(&robot.qd())
        .chain(&robot.qdd())
        .map(|s| s.name().to_string())
        .collect();
    assert_eq!(
        names,
        ["d1", "theta2", "d1_d", "theta2_d", "d1_dd", "theta2_dd"]
    );
    assert_eq!(robot.gravity.map(|g| g.to_string()), ["-g", "0", "0"]);
    let link2 = &robot.joints[1].link;
    assert_eq!(link2.mass.to_string(), "m2");
    assert_eq!(link2.com.map(|c| c.to_string()), ["l2", "0", "0"]);
    assert_eq!(link2.inertia[2][2].to_string(), "I2");
    assert!(
        link2
            .inertia
            .iter()
            .flatten()
            .filter(|e| !e.is_zero())
            .count()
            == 1
    );
    assert!(robot.joints[0].link.inertia[2][2].is_zero());
    assert!(robot
        .joints
        .iter()
        .all(|j| j.friction.is_none() && j.rotor.is_none()));
}

#[test]
fn parses_puma560_with_exact_decimals() {
    let robot = parse_ok(PUMA560);
    assert_eq!(
        (robot.name.as_str(), robot.dof(), robot.convention),
        ("puma560", 6, Convention::Dh)
    );
    assert_eq!(robot.q()[1].name().to_string(), "q2");
    assert_eq!(robot.qd()[1].name().to_string(), "qd2");
    assert_eq!(robot.gravity[2], num(-981, 100));
    // Standard DH, revolute: after = Trans_z(d)·Trans_x(a)·Rot_x(α), so its position is (a, 0, d).
    assert_eq!(robot.joints[1].after.pos[0], num(4318, 10000));
    assert_eq!(robot.joints[1].link.mass, num(174, 10));
    let d1 = Rational::parse_decimal("0.6718299999999999").unwrap();
    assert_eq!(robot.joints[0].after.pos[2], Expr::num(d1));
    assert_eq!(robot.joints[5].link.inertia[2][2], num(4, 100_000));
    assert_eq!(robot.joints[1].link.com[0], num(-3638, 10000));
}

#[test]
fn parses_panda_modified_dh() {
    let robot = parse_ok(PANDA);
    assert_eq!(
        (robot.name.as_str(), robot.dof(), robot.convention),
        ("panda", 7, Convention::Mdh)
    );
    let i = &robot.joints[0].link.inertia;
    assert_eq!(
        (i[0][1], i[1][0]),
        (num(-139, 1_000_000), num(-139, 1_000_000))
    );
    assert_eq!(
        (i[1][2], i[2][1], i[0][2]),
        (
            num(19169, 1_000_000),
            num(19169, 1_000_000),
            num(6772, 1_000_000)
        )
    );
}

#[test]
fn reads_friction_rotor_and_alternative_forms() {
    let robot = parse_ok(&one_joint(
        "type = \"revolute\"\noffset = \"pi/2\"\nmass = \"m\"\n\
         inertia = [[\"Ixx\", 0, 0], [0, 2, 0.5], [0, 0.5, 3]]\n\
         friction = { viscous = \"Fv\", coulomb = [\"Fcp\", \"Fcn\"] }\nrotor = { inertia = \"Jm\", gear = 62.6 }\n",
    ));
    let joint = &robot.joints[0];
    assert_eq!(joint.link.inertia[0][0].to_string(), "Ixx");
    assert_eq!(
        (joint.link.inertia[1][2], joint.link.inertia[2][1]),
        (num(1, 2), num(1, 2))
    );
    let friction = joint.friction.as_ref().unwrap();
    assert_eq!(friction.viscous.to_string(), "Fv");
    match &friction.coulomb {
        Coulomb::Asymmetric { positive, negative } => {
            assert_eq!(
                (positive.to_string(), negative.to_string()),
                ("Fcp".into(), "Fcn".into())
            );
        }
        Coulomb::Symmetric(c) => panic!("expected a pair, found {c}"),
    }
    let rotor = joint.rotor.as_ref().unwrap();
    assert_eq!(
        (rotor.inertia.to_string(), rotor.gear),
        ("Jm".into(), num(313, 5))
    );

    let robot = parse_ok(&one_joint(
        "type = \"prismatic\"\nmass = 1\nfriction = { coulomb = 0.25 }\nrotor = { inertia = 2 }\n",
    ));
    let joint = &robot.joints[0];
    assert!(
        matches!(joint.friction.as_ref().unwrap().coulomb, Coulomb::Symmetric(c) if c == num(1, 4))
    );
    assert!(joint.friction.as_ref().unwrap().viscous.is_zero());
    assert!(joint.rotor.as_ref().unwrap().gear.is_one());
}

#[test]
fn unknown_key_suggests_the_closest_known_key() {
    let src = one_joint("type = \"revolute\"\nalpah = \"pi/2\"\nmass = 1\n");
    assert_error(
        &src,
        "alpah",
        "joint[1].alpah",
        "unknown key `alpah`, did you mean `alpha`?",
    );
    let src = PR_ARM.replace("gravity", "gravty");
    assert_error(
        &src,
        "gravty",
        "gravty",
        "unknown key `gravty`, did you mean `gravity`?",
    );
    let src = one_joint("type = \"revolute\"\nmass = 1\ninertia = { xx = 1, zy = 0 }\n");
    assert_error(
        &src,
        "zy",
        "joint[1].inertia.zy",
        "unknown key `zy`, did you mean `yz`?",
    );
    let src = one_joint("type = \"revolute\"\nmass = 1\ncolour = \"red\"\n");
    assert_error(&src, "colour", "joint[1].colour", "unknown key `colour`");
}

#[test]
fn wrong_type_names_what_was_found() {
    let src = one_joint("type = \"revolute\"\nmass = true\n");
    assert_error(
        &src,
        "true",
        "joint[1].mass",
        "wrong type: expected a number or an expression string, found boolean",
    );
    let src = PR_ARM.replace(
        "gravity = [\"-g\", 0, 0]",
        "gravity = [\"-g\", 0, 1979-05-27]",
    );
    assert_error(
        &src,
        "1979",
        "gravity[3]",
        "wrong type: expected a number or an expression string, found datetime",
    );
    let src = PR_ARM.replace("gravity = [\"-g\", 0, 0]", "gravity = [\"-g\", 0]");
    assert_error(
        &src,
        "[\"-g\"",
        "gravity",
        "expected an array of 3 values, found 2 values",
    );
    let src = one_joint("type = 1\nmass = 1\n");
    assert_error(
        &src,
        "1\n",
        "joint[1].type",
        "wrong type: expected a string, found integer",
    );
    let src = one_joint("type = \"revolving\"\nmass = 1\n");
    assert_error(
        &src,
        "\"revolving\"",
        "joint[1].type",
        "unknown joint type `revolving`; expected `revolute` or `prismatic`",
    );
}

#[test]
fn missing_required_keys() {
    let src = one_joint("type = \"revolute\"\na = 1\n");
    assert_error(
        &src,
        "[[joint]]",
        "joint[1].mass",
        "missing required key `mass`",
    );
    let src = format!("{PR_ARM}\n[[joint]]\nmass = 1\n");
    let e = parse_err(&src);
    assert_eq!(
        (e.key(), e.message().as_str()),
        ("joint[3].type", "missing required key `type`")
    );
    assert_eq!(
        (e.line(), e.column()),
        (
            src[..src.rfind("[[joint]]").unwrap()].matches('\n').count() + 1,
            1
        )
    );
    let src = PR_ARM.replace("name = \"pr_arm\"\n", "");
    let e = parse_err(&src);
    assert_eq!(
        (e.line(), e.column(), e.key(), e.message().as_str()),
        (1, 1, "name", "missing required key `name`")
    );
    let e = parse_err("name = \"r\"\ngravity = [0, 0, 0]\n");
    assert_eq!(
        (e.line(), e.column(), e.key(), e.message().as_str()),
        (1, 1, "joint", "missing required key `joint`")
    );
}

#[test]
fn expression_that_does_not_parse_points_at_the_character() {
    let src = PR_ARM.replace("alpha = \"pi/2\"", "alpha = \"pi/ $2\"");
    assert_error(
        &src,
        "$",
        "joint[1].alpha",
        "the expression `pi/ $2` does not parse: unexpected character `$`",
    );
    let src = PR_ARM.replace("com = [\"l2\", 0, 0]", "com = [\"l2 +\", 0, 0]");
    let message =
        "the expression `l2 +` does not parse: expected a number, a symbol or `(`: found `+`";
    assert_error(&src, "+\"", "joint[2].com[1]", message);
}

#[test]
fn inertia_array_must_be_square_and_symmetric() {
    let src =
        one_joint("type = \"revolute\"\nmass = 1\ninertia = [[1, 0, 0], [0, 1], [0, 0, 1]]\n");
    assert_error(
        &src,
        "[0, 1]",
        "joint[1].inertia[2]",
        "inertia must be a 3x3 array: row 2 has 2 values",
    );
    let src = one_joint("type = \"revolute\"\nmass = 1\ninertia = [[1, 0, 0], [0, 1, 0]]\n");
    assert_error(
        &src,
        "[[1",
        "joint[1].inertia",
        "expected a table or a 3x3 array of arrays, found 2 values",
    );
    let src = one_joint(
        "type = \"revolute\"\nmass = 1\ninertia = [[1, 0, 0], [0, 1, 0], [\"c\", 0, 1]]\n",
    );
    assert_error(
        &src,
        "\"c\"",
        "joint[1].inertia[3][1]",
        "inertia is not symmetric: [1][3] = 0 but [3][1] = c",
    );
}

#[test]
fn negative_inertia_or_mass_is_not_physical() {
    let src = one_joint("type = \"revolute\"\nmass = 1\ninertia = { xx = -1, yy = 1, zz = 1 }\n");
    assert_error(
        &src,
        "-1",
        "joint[1].inertia.xx",
        "negative inertia: xx = -1",
    );
    let src =
        one_joint("type = \"revolute\"\nmass = 1\ninertia = { xx = 1, yy = 1, zz = 1, xy = 2 }\n");
    assert_error(
        &src,
        "{ xx",
        "joint[1].inertia",
        "inertia is not positive semidefinite",
    );
    let src = one_joint("type = \"revolute\"\nmass = -2.5\n");
    assert_error(&src, "-2.5", "joint[1].mass", "negative mass");
    let src = one_joint("type = \"revolute\"\nmass = \"-m\"\ninertia = { xx = \"-I\" }\n");
    parse_ok(&src); // symbolic values are not checked
}

#[test]
fn not_toml_at_all() {
    let e = parse_err("name = \"r\"\nthis is not toml\n");
    assert_eq!((e.line(), e.column(), e.key()), (2, 6, ""), "{e}");
    assert!(e.message().starts_with("not a valid TOML file: "), "{e}");
    assert!(
        !e.message().contains('\n') && !e.message().ends_with('.'),
        "{e}"
    );
    let e = parse_err("[[joint]\n");
    assert_eq!(e.line(), 1, "{e}");
    assert!(e.message().starts_with("not a valid TOML file: "), "{e}");
}

#[test]
fn joint_variable_used_as_a_constant() {
    let src = one_joint("type = \"revolute\"\na = \"2*q1\"\nmass = 1\n");
    assert_error(
        &src,
        "q1",
        "joint[1].a",
        "`q1` is a joint variable and cannot appear in the robot's constants",
    );
    let src = PR_ARM.replace("com = [\"l2\", 0, 0]", "com = [\"l2*theta2_d\", 0, 0]");
    assert_error(
        &src,
        "theta2_d\"",
        "joint[2].com[1]",
        "`theta2_d` is a joint variable and cannot appear in the robot's constants",
    );
    let src = PR_ARM.replace("name = \"theta2\"", "name = \"d1\"");
    assert_error(
        &src,
        "\"d1\"\nd = 0",
        "joint[2].name",
        "joint variable `d1` is already used by joint 1",
    );
    let src = PR_ARM.replace("name = \"theta2\"", "name = \"2theta\"");
    let e = parse_err(&src);
    assert_eq!(e.key(), "joint[2].name");
    assert!(
        e.message()
            .starts_with("joint name `2theta` is not an identifier"),
        "{e}"
    );
}

#[test]
fn joint_variable_given_as_a_dh_parameter() {
    let src = one_joint("type = \"revolute\"\ntheta = \"pi/2\"\nmass = 1\n");
    assert_error(
        &src,
        "theta",
        "joint[1].theta",
        "`theta` is the joint variable of a revolute joint; use `offset`",
    );
    let src = one_joint("type = \"prismatic\"\nd = 0.1\nmass = 1\n");
    assert_error(
        &src,
        "d = ",
        "joint[1].d",
        "`d` is the joint variable of a prismatic joint; use `offset`",
    );
}

#[test]
fn garbage_never_panics() {
    let mut inputs: Vec<String> = Vec::new();
    for source in [PR_ARM, PUMA560] {
        let cuts = (0..source.len())
            .step_by(7)
            .filter(|&i| source.is_char_boundary(i));
        inputs.extend(cuts.map(|i| source[..i].to_string()));
        for (i, junk) in [
            "\"",
            "[",
            "]",
            "=",
            "\n",
            "é",
            "{",
            "#",
            "'''",
            "1e999",
            "q1",
            "-",
            "[[joint]]\n",
        ]
        .iter()
        .enumerate()
        {
            let at = (i * 37 + 11) % source.len();
            inputs.push(format!("{}{junk}{}", &source[..at], &source[at..]));
        }
        let deletions = (0..source.len())
            .step_by(11)
            .filter(|&i| source.is_char_boundary(i) && source.is_char_boundary(i + 1));
        inputs.extend(deletions.map(|i| format!("{}{}", &source[..i], &source[i + 1..])));
        inputs.push(source.replace('0', "x"));
        inputs.push(source.replace('"', ""));
        inputs.push(source.replace("revolute", "prismatic"));
        inputs.push(source.replace("[[joint]]", "[joint]"));
        inputs.push(source.replace(" = ", " = [").replace('\n', "]\n"));
        inputs.push(source.lines().rev().collect::<Vec<_>>().join("\n"));
    }
    inputs.extend(
        [
            "",
            "\u{feff}",
            "=",
            "joint = 1",
            "joint = []",
            "joint = [1]",
            "name = 1e999",
        ]
        .map(String::from),
    );
    for input in &inputs {
        if let Err(e) = parse_robot(input, "g.toml") {
            assert!(e.line() >= 1 && e.column() >= 1, "{e}");
            assert!(
                !e.message().is_empty() && !e.message().ends_with('.'),
                "{e}"
            );
            assert!(e.message().starts_with(|c: char| !c.is_uppercase()), "{e}");
        }
    }
}

/// Every joint table and top-level key is checked: one run reports all their errors, in order.
#[test]
fn all_errors_are_reported() {
    let source = "name = \"r\"\nconvention = \"khalil\"\ngravity = [0, 0, \"-g\"]\n\n\
        [[joint]]\ntype = \"revolute\"\nalpah = 0\nmass = 1\n\n\
        [[joint]]\ntype = \"revolute\"\nmass = 1\n\n\
        [[joint]]\ntype = \"sliding\"\nmass = 1\n";
    let e = parse_err(source);
    let all: Vec<(String, String)> = std::iter::once(&e)
        .chain(&e.also)
        .map(|e| (e.key().to_string(), e.message()))
        .collect();
    assert_eq!(all.len(), 3, "{e}");
    assert_eq!(all[0].0, "convention");
    assert_eq!(all[1].1, "unknown key `alpah`, did you mean `alpha`?");
    assert_eq!(all[2].0, "joint[3].type");
    assert_eq!(e.also[1].line(), position_of(source, "\"sliding\"").0);
    // Printed one per line.
    assert_eq!(e.to_string().lines().count(), 3);
}

/// Joints given by `origin` and `axis`: symbolic origins are kept exactly; DH values beside them,
/// a zero or symbolic axis and unknown origin keys are errors at their keys.
#[test]
fn joints_by_origin_and_axis() {
    let robot = parse_ok(&one_joint(
        "type = \"revolute\"\norigin = { xyz = [0, \"l1\", 0], rpy = [\"pi/2\", 0, 0] }\naxis = [0, 0, 2]\nmass = 1\ncom = [1, 0, 0]",
    ));
    let j = &robot.joints[0];
    assert_eq!(j.before.pos[1].to_string(), "l1");
    // Rot_x(π/2) exactly: its entries are 0 and ±1.
    let rot: Vec<String> = j
        .before
        .rot
        .iter()
        .flatten()
        .map(|e| e.to_string())
        .collect();
    assert_eq!(rot, ["1", "0", "0", "0", "0", "-1", "0", "1", "0"]);
    let src = one_joint("type = \"revolute\"\naxis = [0, 0, 1]\nalpha = 0\nmass = 1");
    assert_error(
        &src,
        "alpha",
        "joint[1].alpha",
        "`alpha` is a DH value; a joint given by `origin` and `axis` takes none",
    );
    let src = one_joint("type = \"prismatic\"\norigin = { xyz = [0, 0, 1] }\nmass = 1");
    assert_eq!(parse_err(&src).message(), "missing required key `axis`");
    for axis in ["[0, 0, 0]", "[\"x\", 0, 0]"] {
        let src = one_joint(&format!("type = \"revolute\"\naxis = {axis}\nmass = 1"));
        assert_error(
            &src,
            axis,
            "joint[1].axis",
            "the axis must be a non-zero vector of numbers",
        );
    }
    let src = one_joint("type = \"revolute\"\norigin = { xyz = [0, 0, 1], rpz = [0, 0, 0] }\naxis = [1, 0, 0]\nmass = 1");
    assert_error(
        &src,
        "rpz",
        "joint[1].origin.rpz",
        "unknown key `rpz`, did you mean `rpy`?",
    );
}

/// A value written as an expression whose number is beyond f64's range (`1e300*1e300`) is an
/// error at it; a symbolic one is left to the derivations, and a large one in range reads.
#[test]
fn a_value_beyond_f64_is_a_located_error() {
    let joint = |a: &str| {
        one_joint(&format!(
            "type = \"revolute\"\na = \"{a}\"\nmass = 1\ncom = [0, 0, 0]\ninertia = {{ xx = 1, yy = 1, zz = 1 }}"
        ))
    };
    let source = joint("1e300*1e300");
    assert_error(
        &source,
        "\"1e300*1e300\"",
        "joint[1].a",
        "`1e300*1e300` is not a finite number",
    );
    parse_ok(&joint("1e300*1e8"));
    parse_ok(&joint("1e300*1e300*l"));
}
