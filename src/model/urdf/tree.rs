//! The URDF's links and joints turned into the robot's tree: one root link, each other link the
//! child of exactly one joint, no loop; joints visited depth first from the root with the child
//! joints of a link in byte order of their names (Pinocchio's order); a fixed joint's child link
//! merged into the moving body it hangs from (its inertia added, its frame kept); a `<mimic>`
//! joint resolved to the free joint it follows in the end (`mimic.rs`).

use super::mimic::mimics;
use super::read::{Description, Kind, Reader};
use crate::expr::{Expr, Rational, Symbol};
use crate::model::geometry::joint_frames;
use crate::model::{
    Convention, Frame, Inertial, Joint, JointType, ModelError, ModelErrorKind, Robot,
    RESERVED_NAMES,
};
use crate::spatial::{add3, dot, mat_mul, scale3, transpose, Transform, M3, V3};
use std::collections::HashMap;

/// The standard parameters of a body about its frame's origin: mass, first moment, inertia.
struct Body {
    mass: Expr,
    first_moment: V3<Expr>,
    inertia: M3<Expr>,
    /// The link's own data when it is the body's only contribution (kept as written).
    single: Option<Inertial>,
    contributions: usize,
}

impl Body {
    fn new() -> Self {
        let z = Expr::zero();
        Body {
            mass: z,
            first_moment: [z; 3],
            inertia: [[z; 3]; 3],
            single: None,
            contributions: 0,
        }
    }

    /// Adds a link's inertial data given in a frame at `pose` in the body frame.
    fn add(&mut self, l: &Inertial, pose: &Transform<Expr>) {
        if l.mass.is_zero() && l.inertia.iter().flatten().all(|e| e.is_zero()) {
            return;
        }
        self.contributions += 1;
        self.single = Some(Inertial {
            mass: l.mass,
            com: pose.apply(&l.com),
            inertia: mat_mul(&mat_mul(&pose.rot, &l.inertia), &transpose(&pose.rot)),
        });
        let s = self.single.as_ref().expect("just set");
        let shifted = parallel_axis(&s.inertia, s.mass, &s.com, true);
        self.mass += s.mass;
        self.first_moment = add3(&self.first_moment, &scale3(&s.mass, &s.com));
        self.inertia = [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.inertia[i][j] + shifted[i][j]));
    }

    fn inertial(self) -> Inertial {
        match (self.contributions, self.single) {
            (0, _) => Inertial {
                mass: Expr::zero(),
                com: [Expr::zero(); 3],
                inertia: [[Expr::zero(); 3]; 3],
            },
            (1, Some(s)) => s,
            _ => {
                let com = if self.mass.is_zero() {
                    [Expr::zero(); 3]
                } else {
                    let k = self.mass.recip();
                    self.first_moment.map(|h| h * k)
                };
                Inertial {
                    inertia: parallel_axis(&self.inertia, self.mass, &com, false),
                    mass: self.mass,
                    com,
                }
            }
        }
    }
}

/// I ± m(|c|²·1 − c cᵀ): from the centre of mass to the origin (`to_origin`) or back.
fn parallel_axis(i: &M3<Expr>, m: Expr, c: &V3<Expr>, to_origin: bool) -> M3<Expr> {
    let c2 = dot(c, c);
    [0, 1, 2].map(|a| {
        [0, 1, 2].map(|b| {
            let mut s = -(c[a] * c[b]);
            if a == b {
                s = c2 + s;
            }
            let s = m * s;
            if to_origin {
                i[a][b] + s
            } else {
                i[a][b] - s
            }
        })
    })
}

/// A joint name as a symbol of the expression grammar: letters, digits and `_`, not starting
/// with a digit, not a reserved word.
fn symbol_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.is_empty()
        || s.starts_with(|c: char| c.is_ascii_digit())
        || RESERVED_NAMES.contains(&s.as_str())
    {
        s.insert_str(0, "q_");
    }
    s
}

/// The robot of a URDF description; with `floating_base`, a free flyer joins the root link to the
/// world (as a URDF root joint of type `floating` does).
pub fn build(d: &Description, r: &Reader, floating_base: bool) -> Result<Robot, ModelError> {
    let link_index = links_by_name(d, r)?;
    let Connections {
        joint_names,
        parent_joint,
        mut children,
    } = connect(d, r, &link_index)?;
    let root = root_link(d, r, &parent_joint)?;
    for c in &mut children {
        c.sort_by(|&a, &b| d.joints[a].name.as_bytes().cmp(d.joints[b].name.as_bytes()));
    }
    let free_flyer = floating_root_joint(d, r, root, &children)?;
    // With a floating root joint the tree starts at its child: the root link is the world.
    let base_link = free_flyer.map_or(root, |k| link_index[d.joints[k].child.as_str()]);
    let floating = floating_base || free_flyer.is_some();

    let Walk {
        bodies,
        mut joints,
        frames,
        visited,
        base_body,
        model_joint,
    } = walk(d, (root, base_link), &children, &link_index, floating);
    if let Some(link) = (0..d.links.len()).find(|&l| !visited[l]) {
        let j = &d.joints[parent_joint[link].expect("a non-root link has a parent joint")];
        return Err(r.error(
            j.at,
            &format!("joint[{}]", j.name),
            format!(
                "link `{}` is not connected to the root link `{}`: the joints form a loop",
                d.links[link].name, d.links[root].name
            ),
        ));
    }
    if joints.is_empty() && !floating {
        return Err(r.error(
            d.links[root].at,
            &format!("link[{}]", d.links[root].name),
            "the robot has no moving joint (revolute, continuous or prismatic)",
        ));
    }
    for (j, b) in joints.iter_mut().zip(bodies) {
        j.link = b.inertial();
    }
    // A fixed joint's `<mimic>` moves nothing: ignored.
    for (k, m) in mimics(d, r, &joint_names, &model_joint)?
        .into_iter()
        .enumerate()
    {
        if let (Some(m), Some(me)) = (m, model_joint[k]) {
            joints[me].mimic = Some(m);
        }
    }
    Ok(Robot {
        name: d.name.clone(),
        gravity: [
            Expr::zero(),
            Expr::zero(),
            -Expr::num(Rational::new(981, 100)),
        ],
        joints,
        convention: Convention::Urdf,
        frames,
        floating: floating.then(|| crate::model::FloatingBase {
            name: d.links[base_link].name.clone(),
            link: base_body.inertial(),
        }),
    })
}

/// Each link's index by its name; a second link of one name is an error.
fn links_by_name<'d>(
    d: &'d Description,
    r: &Reader,
) -> Result<HashMap<&'d str, usize>, ModelError> {
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in d.links.iter().enumerate() {
        if let Some(&first) = link_index.get(l.name.as_str()) {
            let line = crate::model::file::line_column(r.source, d.links[first].at).0;
            return Err(r.error(
                l.at,
                &format!("link[{}]", l.name),
                format!(
                    "a second link named `{}` (the first is on line {line})",
                    l.name
                ),
            ));
        }
        link_index.insert(&l.name, i);
    }
    Ok(link_index)
}

/// How the joints connect the links.
struct Connections<'d> {
    /// Each joint's index by its name.
    joint_names: HashMap<&'d str, usize>,
    /// Each link's parent joint (none for the root).
    parent_joint: Vec<Option<usize>>,
    /// Each link's child joints.
    children: Vec<Vec<usize>>,
}

/// The joints' links found by name: every error of the kind (a second joint of one name, an
/// unknown link, a link with two parent joints) at once.
fn connect<'d>(
    d: &'d Description,
    r: &Reader,
    link_index: &HashMap<&str, usize>,
) -> Result<Connections<'d>, ModelError> {
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; d.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); d.links.len()];
    let mut errors = Vec::new();
    for (k, j) in d.joints.iter().enumerate() {
        let key = format!("joint[{}]", j.name);
        if let Some(&first) = joint_names.get(j.name.as_str()) {
            let line = crate::model::file::line_column(r.source, d.joints[first].at).0;
            errors.push(r.error(
                j.at,
                &key,
                format!(
                    "a second joint named `{}` (the first is on line {line})",
                    j.name
                ),
            ));
            continue;
        }
        joint_names.insert(&j.name, k);
        let find = |name: &str, at: usize, tag: &str| {
            link_index.get(name).copied().ok_or_else(|| {
                r.error(
                    at,
                    &format!("{key}.{tag}"),
                    ModelErrorKind::UnknownLink {
                        name: name.to_string(),
                        suggestion: crate::suggest::closest(
                            name,
                            d.links.iter().map(|l| l.name.as_str()),
                            false,
                        )
                        .map(str::to_string),
                    },
                )
            })
        };
        let (p, c) = match (
            find(&j.parent, j.parent_at, "parent"),
            find(&j.child, j.child_at, "child"),
        ) {
            (Ok(p), Ok(c)) => (p, c),
            (Err(e), _) | (_, Err(e)) => {
                errors.push(e);
                continue;
            }
        };
        if let Some(first) = parent_joint[c] {
            errors.push(r.error(
                j.child_at,
                &format!("{key}.child"),
                format!(
                    "link `{}` is already the child of joint `{}`: a link has one parent joint",
                    j.child, d.joints[first].name
                ),
            ));
            continue;
        }
        parent_joint[c] = Some(k);
        children[p].push(k);
    }
    if let Some(e) = ModelError::combine(errors) {
        return Err(e);
    }
    Ok(Connections {
        joint_names,
        parent_joint,
        children,
    })
}

/// The one link that is no joint's child.
fn root_link(
    d: &Description,
    r: &Reader,
    parent_joint: &[Option<usize>],
) -> Result<usize, ModelError> {
    let roots: Vec<usize> = (0..d.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    match roots.as_slice() {
        [] if d.links.is_empty() => Err(r.error(0, "", "no `<link>`: the robot is empty")),
        [] => {
            let j = &d.joints[0];
            Err(r.error(
                j.at,
                &format!("joint[{}]", j.name),
                "every link is the child of a joint: the joints form a loop, and there is no root link",
            ))
        }
        [root] => Ok(*root),
        [first, second, ..] => {
            let line = crate::model::file::line_column(r.source, d.links[*first].at).0;
            Err(r.error(
                d.links[*second].at,
                &format!("link[{}]", d.links[*second].name),
                format!(
                    "a second root link (no joint has it as its child; the first root is `{}` on line {line}): a robot has one root",
                    d.links[*first].name
                ),
            ))
        }
    }
}

/// The tree walked from the base link: the model's joints and bodies, every link's frame.
struct Walk {
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    frames: Vec<Frame>,
    /// Which links were reached.
    visited: Vec<bool>,
    /// A floating base's body (the links fixed to the base link).
    base_body: Body,
    /// Each URDF joint's index among the model's joints (moving joints only).
    model_joint: Vec<Option<usize>>,
}

fn walk(
    d: &Description,
    (root, base_link): (usize, usize),
    children: &[Vec<usize>],
    link_index: &HashMap<&str, usize>,
    floating: bool,
) -> Walk {
    // Depth first from the root, iteratively (a hostile file may nest deeply). Each entry: a
    // link, the body it hangs from, its pose in that body's frame (before the joint that leads
    // to it, when that joint moves), and that moving joint.
    let mut bodies: Vec<Body> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut frames: Vec<Frame> = Vec::new();
    let mut visited = vec![false; d.links.len()];
    let mut taken: HashMap<String, usize> = HashMap::new();
    let mut base_body = Body::new();
    let mut model_joint: Vec<Option<usize>> = vec![None; d.joints.len()];
    visited[root] = true;
    let mut stack = vec![(base_link, None, Transform::identity(), None)];
    while let Some((link, parent, pose, via)) = stack.pop() {
        visited[link] = true;
        let (body, pose) = match via {
            None => (parent, pose),
            Some(k) => {
                let j = &d.joints[k];
                let index = joints.len();
                model_joint[k] = Some(index);
                joints.push(moving_joint(j, parent, pose, index, &mut taken));
                bodies.push(Body::new());
                (Some(index), Transform::identity())
            }
        };
        let l = &d.links[link];
        match (body, &l.inertial) {
            (Some(b), Some(inertial)) => bodies[b].add(inertial, &pose),
            (None, Some(inertial)) if floating => base_body.add(inertial, &pose),
            _ => {}
        }
        for &k in children[link].iter().rev() {
            let j = &d.joints[k];
            let c = link_index[j.child.as_str()];
            let at = pose.then(&j.origin);
            if j.kind == Kind::Fixed {
                stack.push((c, body, at, None));
            } else {
                stack.push((c, body, pose.clone(), Some(k)));
            }
        }
        frames.push(Frame {
            name: l.name.clone(),
            body,
            pose,
        });
    }
    Walk {
        bodies,
        joints,
        frames,
        visited,
        base_body,
        model_joint,
    }
}

/// The URDF's own free flyer: a joint of type `floating` must be the root link's only joint
/// (the root link is then the world); anywhere else it is an error at the joint.
fn floating_root_joint(
    d: &Description,
    r: &Reader,
    root: usize,
    children: &[Vec<usize>],
) -> Result<Option<usize>, ModelError> {
    let mut found = None;
    for (k, j) in d.joints.iter().enumerate() {
        if j.kind != Kind::Floating {
            continue;
        }
        let at_root = children[root].contains(&k);
        if !at_root || children[root].len() > 1 {
            let why = if at_root {
                "the root link has other joints too: a floating joint must be the only joint of the root link (the world)"
            } else {
                "a floating joint only joins the root link (the world) to the robot's base"
            };
            return Err(r.error(j.at, &format!("joint[{}].type", j.name), why));
        }
        found = Some(k);
    }
    Ok(found)
}

/// The model's joint for a moving URDF joint below `parent`, whose parent link is at `pose` in
/// the parent body's frame: `before` = pose · origin · (z → axis), `after` = (z → axis)ᵀ, so that
/// the link frame is the URDF child link's frame.
fn moving_joint(
    j: &super::read::Joint,
    parent: Option<usize>,
    pose: Transform<Expr>,
    index: usize,
    taken: &mut HashMap<String, usize>,
) -> Joint {
    let mut base = symbol_name(&j.name);
    let variables = |b: &str| [b.to_string(), format!("{b}_d"), format!("{b}_dd")];
    if variables(&base).iter().any(|n| taken.contains_key(n)) {
        base = format!("{base}_{}", index + 1);
    }
    for n in variables(&base) {
        taken.insert(n, index);
    }
    let kind = if j.kind == Kind::Prismatic {
        JointType::Prismatic
    } else {
        JointType::Revolute
    };
    let (before, after) = joint_frames(&pose.then(&j.origin), &j.axis_frame);
    let z = Expr::zero();
    Joint {
        kind,
        name: j.name.clone(),
        parent,
        before,
        after,
        offset: z,
        link: Inertial {
            mass: z,
            com: [z; 3],
            inertia: [[z; 3]; 3],
        },
        friction: j.friction.clone(),
        rotor: None,
        q: Symbol::new(&base),
        qd: Symbol::new(&format!("{base}_d")),
        qdd: Symbol::new(&format!("{base}_dd")),
        mimic: None,
    }
}
