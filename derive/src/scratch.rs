//! The derivation and code generation of an expansion on a scratch thread (`denavit::expr::scratch`),
//! so that the compiler's long-lived proc-macro server keeps none of its expressions afterwards.
//! What crosses is text: the robot file's source, or the inline form's DH rows printed (each
//! expression's text parses back to the same expression, which is checked first: where it would
//! not, the expansion stays on the caller's thread), and back the generated code's text.
//!
//! The code generator builds `proc_macro2` tokens (also to count a candidate's operations), and
//! the compiler's token API exists only on the expansion's own thread: while the scratch thread
//! runs, `proc_macro2` is switched to its own implementation (`fallback::force`, the crate's
//! switch for this), and back when it ends. The expansion's thread waits meanwhile; the macro's
//! expansions run one at a time on it (with a parallel compiler front end two could overlap, and
//! the second would then panic into a compile error).

use denavit::dynamics::base::Parameterisation;
use denavit::expr::{parse, Expr};
use denavit::model::{
    parse_source_with, Convention, Coulomb, DhRow, Friction, Inertial, JointType, Robot, Rotor,
};
use proc_macro2::TokenStream;

/// The struct and impl generated for a robot file's `source`, as tokens.
pub fn file_tokens(
    source: &str,
    file: &str,
    floating_base: bool,
    struct_name: &str,
    parameters: Parameterisation,
) -> Result<TokenStream, String> {
    let text = scratch(|| {
        let robot = parse_source_with(source, file, floating_base).map_err(|e| e.to_string())?;
        denavit::generate::generate_robot_tokens(&robot, struct_name, parameters)
            .map(|code| code.to_string())
            .map_err(|e| e.to_string())
    })?;
    tokens(&text)
}

/// What the inline form describes: a DH table.
pub struct InlineRobot {
    pub name: String,
    pub convention: Convention,
    pub gravity: [Expr; 3],
    pub rows: Vec<DhRow>,
}

/// The impl generated for an inline robot, as tokens, and the names of the model's fields.
pub fn impl_tokens(
    robot: InlineRobot,
    struct_name: &str,
    parameters: Parameterisation,
) -> Result<(TokenStream, Vec<String>), String> {
    let generate = |r: InlineRobot| {
        let robot = Robot::from_dh(&r.name, r.convention, r.gravity, r.rows);
        denavit::generate::generate_impl_tokens(&robot, struct_name, parameters)
            .map_err(|e| e.to_string())
    };
    let (shapes, exprs) = flatten(&robot);
    let texts: Vec<String> = exprs.iter().map(|e| e.to_string()).collect();
    let exact = exprs
        .iter()
        .zip(&texts)
        .all(|(e, t)| parse(t).is_ok_and(|back| back == *e));
    if !exact {
        return generate(robot);
    }
    let (name, convention) = (robot.name.clone(), robot.convention);
    let (text, fields) = scratch(|| {
        let mut exprs = texts.iter().map(|t| parse(t).expect("checked to parse"));
        let mut next = || exprs.next().expect("as many as flattened");
        let gravity = [next(), next(), next()];
        let rows = shapes.iter().map(|s| s.row(&mut next)).collect();
        let robot = InlineRobot {
            name,
            convention,
            gravity,
            rows,
        };
        generate(robot).map(|(code, fields)| (code.to_string(), fields))
    })?;
    Ok((tokens(&text)?, fields))
}

/// `f()` on a scratch thread, with `proc_macro2`'s own token implementation there.
fn scratch<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    /// Back to the compiler's tokens, also when `f` panics.
    struct Restore;
    impl Drop for Restore {
        fn drop(&mut self) {
            proc_macro2::fallback::unforce();
        }
    }
    proc_macro2::fallback::force();
    let _restore = Restore;
    denavit::expr::scratch(f)
}

fn tokens(text: &str) -> Result<TokenStream, String> {
    text.parse()
        .map_err(|e| format!("the generated code does not parse back: {e}"))
}

/// A row without its expressions: what `flatten` leaves out.
struct Shape {
    kind: JointType,
    name: Option<String>,
    /// `None`: no friction; `Some(false)`: symmetric Coulomb friction; `Some(true)`: asymmetric.
    friction: Option<bool>,
    rotor: bool,
}

/// The gravity's expressions, then each row's in a fixed order.
fn flatten(robot: &InlineRobot) -> (Vec<Shape>, Vec<Expr>) {
    let mut exprs: Vec<Expr> = robot.gravity.to_vec();
    let shapes = robot
        .rows
        .iter()
        .map(|r| {
            exprs.extend([r.theta, r.d, r.a, r.alpha, r.offset, r.link.mass]);
            exprs.extend(r.link.com);
            exprs.extend(r.link.inertia.iter().flatten());
            let friction = r.friction.as_ref().map(|f| {
                exprs.push(f.viscous);
                match &f.coulomb {
                    Coulomb::Symmetric(c) => {
                        exprs.push(*c);
                        false
                    }
                    Coulomb::Asymmetric { positive, negative } => {
                        exprs.extend([*positive, *negative]);
                        true
                    }
                }
            });
            if let Some(rotor) = &r.rotor {
                exprs.extend([rotor.inertia, rotor.gear]);
            }
            Shape {
                kind: r.kind,
                name: r.name.clone(),
                friction,
                rotor: r.rotor.is_some(),
            }
        })
        .collect();
    (shapes, exprs)
}

/// The next `N` expressions, in order.
fn take<const N: usize>(next: &mut impl FnMut() -> Expr) -> [Expr; N] {
    let mut out = [Expr::zero(); N];
    for x in &mut out {
        *x = next();
    }
    out
}

impl Shape {
    /// The row again, its expressions taken in `flatten`'s order.
    fn row(&self, next: &mut impl FnMut() -> Expr) -> DhRow {
        let [theta, d, a, alpha, offset, mass] = take(next);
        let com = take(next);
        let inertia = [take(next), take(next), take(next)];
        let friction = self.friction.map(|asymmetric| {
            let viscous = next();
            let coulomb = if asymmetric {
                let positive = next();
                Coulomb::Asymmetric {
                    positive,
                    negative: next(),
                }
            } else {
                Coulomb::Symmetric(next())
            };
            Friction { viscous, coulomb }
        });
        let rotor = self.rotor.then(|| {
            let inertia = next();
            Rotor {
                inertia,
                gear: next(),
            }
        });
        DhRow {
            kind: self.kind,
            name: self.name.clone(),
            theta,
            d,
            a,
            alpha,
            offset,
            link: Inertial { mass, com, inertia },
            friction,
            rotor,
        }
    }
}
