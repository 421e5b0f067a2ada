//! The bodies of the fuzz targets (`fuzz/`): here, so that `cargo test` replays the inputs the
//! fuzzers found (`tests/fuzz_regressions.rs`) through the same code. Each must return or fail
//! an assertion; a panic anywhere else is a bug. Each input runs on a scratch thread
//! (`expr::scratch`), so that a fuzzer's process keeps no expression from one input to the next.

use crate::expr::{parse, scratch, Expr, Node, Rational, MAX_EXPONENT};
use crate::model::{parse_robot, physical_warnings};

/// Parses `text`; what parses prints to text that parses back to the same expression (when the
/// printed exponents are within what the parser admits: a product merges `x^600*x^600` into
/// `x^1200`, beyond the limit on a written exponent).
pub fn expression(text: &str) {
    scratch(|| expression_round_trip(text));
}

fn expression_round_trip(text: &str) {
    if let Ok(e) = parse(text) {
        if largest_exponent(e) > Rational::int(MAX_EXPONENT) {
            return;
        }
        let printed = e.to_string();
        let back = parse(&printed).unwrap_or_else(|err| {
            panic!("`{printed}`, printed from `{text}`, does not parse: {err}")
        });
        assert_eq!(
            back, e,
            "`{printed}`, printed from `{text}`, parses to another expression"
        );
    }
}

/// The largest |exponent| of a power in `e`.
fn largest_exponent(e: Expr) -> Rational {
    let mut largest = Rational::int(0);
    let mut stack = vec![e];
    let mut seen = std::collections::HashSet::new();
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        match &*x.node() {
            Node::Num(_) | Node::Sym(_) => {}
            Node::Add(_, ts) => stack.extend(ts.iter().map(|(t, _)| *t)),
            Node::Mul(_, fs) => {
                for (b, k) in fs.iter() {
                    if k.abs() > largest {
                        largest = k.abs();
                    }
                    stack.push(*b);
                }
            }
            Node::Fun(_, args) => stack.extend(args.iter().copied()),
        }
    }
    largest
}

/// Reads `text` as a robot file: an error with a message and a location, or a robot whose
/// warnings and numeric chain can be computed.
pub fn robot_toml(text: &str) {
    scratch(|| check_read(parse_robot(text, "fuzz.toml")));
}

/// Reads `text` as a URDF file: the same checks.
pub fn robot_urdf(text: &str) {
    let options = crate::model::urdf::UrdfOptions::default();
    scratch(|| check_read(crate::model::urdf::parse_urdf(text, "fuzz.urdf", &options)));
}

/// A robot with joints, parents first, whose warnings and numeric chain can be computed; or an
/// error with a message and a 1-based location.
fn check_read(read: Result<crate::model::Robot, crate::model::ModelError>) {
    match read {
        Ok(robot) => {
            let _ = physical_warnings(&robot);
            let _ = robot.instance_f64(&[]);
            assert!(robot.dof() > 0);
            assert!(robot
                .joints
                .iter()
                .enumerate()
                .all(|(i, j)| j.parent.is_none_or(|p| p < i)));
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            assert!(e
                .location
                .as_ref()
                .is_none_or(|l| l.line >= 1 && l.column >= 1));
        }
    }
}

/// Reads `text` as a Pfaffian constraint file.
pub fn constraints_toml(text: &str) {
    scratch(|| {
        if let Err(e) = crate::mobile::file::parse_constraints(text, "fuzz.toml") {
            assert!(!e.to_string().is_empty());
        }
    });
}

/// Reads `text` as the planner's obstacles file for both models; what reads is planned for a
/// few iterations between two fixed states (or refused by `Problem::check`), and every edge of
/// the tree lies within the bounds at its ends.
pub fn obstacles_toml(text: &str) {
    scratch(|| plan_obstacles(text));
}

fn plan_obstacles(text: &str) {
    use crate::mobile::plan::{file::parse_obstacles, plan, Problem, Vehicle};
    for vehicle in [Vehicle::Bicycle { l: 1.0 }, Vehicle::Unicycle] {
        match parse_obstacles(text, "fuzz.toml", vehicle.name()) {
            Err(e) => assert!(!e.to_string().is_empty()),
            Ok(file) => {
                let p = Problem::new(
                    vehicle,
                    [0.0, 0.0, 0.0, 1.0],
                    [3.0, 1.0, 0.5, 1.0],
                    file,
                    30,
                    1,
                );
                if let Ok(found) = plan(&p) {
                    let b = p.world.bounds;
                    for e in &found.tree {
                        for s in [e.from, e.to] {
                            assert!(s[0] > b[0] && s[0] < b[1] && s[1] > b[2] && s[1] < b[3]);
                        }
                    }
                }
            }
        }
    }
}
