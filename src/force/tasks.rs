//! Contact tasks in the contact frame (Siciliano et al., §9.7): for each direction, either the
//! environment blocks the motion (natural constraint on the velocity, so the force is
//! controlled: an artificial constraint f = f_d) or it exerts no force (natural constraint on the
//! force, so the motion is controlled: ṗ = ṗ_d). The diagonal selection matrices mark the
//! force-controlled (`S_force`) and motion-controlled (`S_velocity`) directions.

use super::ForceError;
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn parse(s: &str) -> Result<Axis, ForceError> {
        match s.trim() {
            "x" | "X" => Ok(Axis::X),
            "y" | "Y" => Ok(Axis::Y),
            "z" | "Z" => Ok(Axis::Z),
            other => Err(ForceError::UnknownAxis(other.to_string())),
        }
    }
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }
    fn from_index(i: usize) -> Axis {
        [Axis::X, Axis::Y, Axis::Z][i]
    }
}

/// A textbook contact task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// A rigid frictionless surface with its normal along `normal`; with `rotations`, the
    /// angular velocities and moments too (else they are neglected, as in the seed).
    Surface { normal: Axis, rotations: bool },
    /// A frictionless peg in a hole along `axis`.
    Peg { axis: Axis },
    /// Turning a crank: the handle's axis (parallel to the crank's) along `axis`, the crank
    /// arm along `radial`; the handle moves along the third axis and turns about its own.
    Crank { axis: Axis, radial: Axis },
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Task::Surface { normal, .. } => {
                write!(
                    f,
                    "rigid frictionless surface, normal along {}",
                    normal.name()
                )
            }
            Task::Peg { axis } => write!(f, "frictionless peg in a hole along {}", axis.name()),
            Task::Crank { axis, radial } => write!(
                f,
                "turning crank, handle axis along {}, crank arm along {}",
                axis.name(),
                radial.name()
            ),
        }
    }
}

/// A motion or force quantity in one direction of the contact frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quantity {
    /// A force or moment (else a linear or angular velocity).
    pub force: bool,
    pub angular: bool,
    pub axis: Axis,
}

impl Quantity {
    /// The text name: `pdot_x`, `omega_x`, `f_x`, `mu_x`.
    pub fn text(self) -> String {
        let stem = match (self.force, self.angular) {
            (false, false) => "pdot",
            (false, true) => "omega",
            (true, false) => "f",
            (true, true) => "mu",
        };
        format!("{stem}_{}", self.axis.name())
    }
    /// LaTeX, plain or desired: `\dot{p}_{x}`, `f_{z,d}`.
    pub fn latex(self, desired: bool) -> String {
        let stem = match (self.force, self.angular) {
            (false, false) => "\\dot{p}",
            (false, true) => "\\omega",
            (true, false) => "f",
            (true, true) => "\\mu",
        };
        let d = if desired { ",d" } else { "" };
        format!("{stem}_{{{}{d}}}", self.axis.name())
    }
}

/// One constraint: the quantity equals zero (natural) or its desired value (artificial).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Constraint {
    pub quantity: Quantity,
    pub desired: bool,
}

impl Constraint {
    pub fn text(self) -> String {
        let q = self.quantity.text();
        if self.desired {
            format!("{q} = {q}_d")
        } else {
            format!("{q} = 0")
        }
    }
    pub fn latex(self) -> String {
        let rhs = if self.desired {
            self.quantity.latex(true)
        } else {
            "0".into()
        };
        format!("{} = {rhs}", self.quantity.latex(false))
    }
}

#[derive(Clone, Debug)]
pub struct Constraints {
    pub task: Task,
    /// The directions in order: linear x, y, z, then (when rotations count) angular x, y, z.
    pub directions: Vec<(bool, Axis)>,
    pub natural: Vec<Constraint>,
    pub artificial: Vec<Constraint>,
    /// Diagonals of the selection matrices, one entry per direction.
    pub s_force: Vec<u8>,
    pub s_velocity: Vec<u8>,
}

/// The natural and artificial constraints of a task.
pub fn constraints(task: Task) -> Result<Constraints, ForceError> {
    // For each direction: does the environment block the motion there?
    let (linear_blocked, angular_blocked): ([bool; 3], Option<[bool; 3]>) = match task {
        Task::Surface { normal, rotations } => {
            let mut lin = [false; 3];
            lin[normal.index()] = true;
            // Turning about a tangent would push into the surface; about the normal is free.
            let ang = rotations.then(|| {
                let mut a = [true; 3];
                a[normal.index()] = false;
                a
            });
            (lin, ang)
        }
        Task::Peg { axis } => {
            let mut lin = [true; 3];
            lin[axis.index()] = false;
            (lin, Some(lin))
        }
        Task::Crank { axis, radial } => {
            if axis == radial {
                return Err(ForceError::CrankAxes(axis.name()));
            }
            // The handle slides along the tangent (neither axis nor arm) and turns about its axis.
            let mut lin = [true; 3];
            let tangent = 3 - axis.index() - radial.index();
            lin[tangent] = false;
            let mut ang = [true; 3];
            ang[axis.index()] = false;
            (lin, Some(ang))
        }
    };
    let mut out = Constraints {
        task,
        directions: Vec::new(),
        natural: Vec::new(),
        artificial: Vec::new(),
        s_force: Vec::new(),
        s_velocity: Vec::new(),
    };
    let mut groups = vec![(false, linear_blocked)];
    if let Some(a) = angular_blocked {
        groups.push((true, a));
    }
    for (angular, blocked) in groups {
        for (i, &b) in blocked.iter().enumerate() {
            let axis = Axis::from_index(i);
            let q = |force| Quantity {
                force,
                angular,
                axis,
            };
            out.directions.push((angular, axis));
            // Blocked: the velocity is naturally zero and the force is controlled.
            out.natural.push(Constraint {
                quantity: q(!b),
                desired: false,
            });
            out.artificial.push(Constraint {
                quantity: q(b),
                desired: true,
            });
            out.s_force.push(u8::from(b));
            out.s_velocity.push(u8::from(!b));
        }
    }
    // List velocity constraints before force constraints, as the textbook does.
    for list in [&mut out.natural, &mut out.artificial] {
        list.sort_by_key(|c| {
            (
                c.quantity.force,
                c.quantity.angular,
                c.quantity.axis.index(),
            )
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(c: &[Constraint]) -> Vec<String> {
        c.iter().map(|c| c.text()).collect()
    }

    #[test]
    fn the_seeds_surface() {
        let c = constraints(Task::Surface {
            normal: Axis::Z,
            rotations: false,
        })
        .unwrap();
        assert_eq!(texts(&c.natural), ["pdot_z = 0", "f_x = 0", "f_y = 0"]);
        assert_eq!(
            texts(&c.artificial),
            ["pdot_x = pdot_x_d", "pdot_y = pdot_y_d", "f_z = f_z_d"]
        );
        assert_eq!(c.s_force, [0, 0, 1]);
        assert_eq!(c.s_velocity, [1, 1, 0]);
    }

    #[test]
    fn peg_and_crank_as_in_the_textbook() {
        let p = constraints(Task::Peg { axis: Axis::Z }).unwrap();
        assert_eq!(
            texts(&p.natural),
            [
                "pdot_x = 0",
                "pdot_y = 0",
                "omega_x = 0",
                "omega_y = 0",
                "f_z = 0",
                "mu_z = 0"
            ]
        );
        let c = constraints(Task::Crank {
            axis: Axis::Z,
            radial: Axis::X,
        })
        .unwrap();
        assert_eq!(
            texts(&c.natural),
            [
                "pdot_x = 0",
                "pdot_z = 0",
                "omega_x = 0",
                "omega_y = 0",
                "f_y = 0",
                "mu_z = 0"
            ]
        );
        assert_eq!(c.s_force, [1, 0, 1, 1, 1, 0]);
        // Every direction is controlled exactly once.
        for t in [p, c] {
            for (f, v) in t.s_force.iter().zip(&t.s_velocity) {
                assert_eq!(f + v, 1);
            }
        }
        assert!(constraints(Task::Crank {
            axis: Axis::Y,
            radial: Axis::Y
        })
        .is_err());
    }
}
