//! The URDF's XML read into records: each link's inertial data and each joint's type, links,
//! origin, axis, friction and mimic, with the byte offset where each is written so that a mistake
//! is reported at its line. Unknown elements and attributes are skipped, as URDF readers do.

use super::numbers::{angle, decimal};
use super::{Snapped, DEFAULT_SNAP};
use crate::expr::{Expr, Rational};
use crate::model::file::error_at;
use crate::model::geometry::rpy_rotation;
use crate::model::{validate, Friction, Inertial, ModelError, ModelErrorKind};
use crate::spatial::{mat_mul, transpose, Transform, M3};
use roxmltree::{Document, Node, ParsingOptions};

mod joint;

/// The joint types of URDF this reader takes.
pub const JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating"];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    /// A free flyer: only as the root link's one joint (the world's), making a floating base.
    Floating,
}

/// The deepest nesting of elements read (a URDF nests 4 deep; the XML parser recurses).
pub const MAX_DEPTH: usize = 256;

/// Where the elements first nest deeper than [`MAX_DEPTH`], by a scan that skips comments,
/// CDATA, processing instructions, declarations and quoted attribute values.
fn too_deep(source: &str) -> Option<usize> {
    let b = source.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    let skip_to = |from: usize, end: &str| {
        source[from..]
            .find(end)
            .map_or(b.len(), |k| from + k + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &source[i..];
        if rest.starts_with("<!--") {
            i = skip_to(i + 4, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(i + 9, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_to(i + 2, "?>");
        } else if rest.starts_with("<!") {
            i = skip_to(i + 2, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, ">");
        } else {
            let start = i;
            i += 1;
            let mut quote = None;
            while i < b.len() {
                match (quote, b[i]) {
                    (None, b'"' | b'\'') => quote = Some(b[i]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            if b.get(i.wrapping_sub(1)) != Some(&b'/') {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Some(start);
                }
            }
            i += 1;
        }
    }
    None
}

pub struct Link {
    pub name: String,
    pub at: usize,
    /// `None` for a link without `<inertial>`: massless.
    pub inertial: Option<Inertial>,
}

pub struct Joint {
    pub name: String,
    pub at: usize,
    pub kind: Kind,
    pub parent: String,
    pub parent_at: usize,
    pub child: String,
    pub child_at: usize,
    /// Parent link frame → child link frame at q = 0.
    pub origin: Transform<Expr>,
    /// A rotation whose z axis is the joint's axis, in the child frame.
    pub axis_frame: M3<Expr>,
    pub friction: Option<Friction>,
    pub mimic: Option<MimicSpec>,
}

/// `<mimic joint multiplier offset>`: this joint's position is multiplier · q_joint + offset.
pub struct MimicSpec {
    pub joint: String,
    pub joint_at: usize,
    pub multiplier: Rational,
    pub offset: Rational,
}

pub struct Description {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
}

pub struct Reader<'s> {
    pub source: &'s str,
    pub file: &'s str,
    snap: f64,
    pub snapped: Vec<Snapped>,
}

impl<'s> Reader<'s> {
    pub fn new(source: &'s str, file: &'s str, snap: f64) -> Self {
        Reader {
            source,
            file,
            snap,
            snapped: Vec::new(),
        }
    }

    pub fn error(&self, at: usize, key: &str, kind: impl Into<ModelErrorKind>) -> ModelError {
        error_at(self.source, self.file, at, key, kind.into())
    }

    /// The whole file: every link and joint, or the first error of each element.
    pub fn description(&mut self) -> Result<Description, ModelError> {
        if let Some(at) = too_deep(self.source) {
            return Err(self.error(
                at,
                "",
                format!("elements nest more than {MAX_DEPTH} deep: not a robot description"),
            ));
        }
        let options = ParsingOptions {
            allow_dtd: false,
            ..ParsingOptions::default()
        };
        let doc = Document::parse_with_options(self.source, options).map_err(|e| {
            let p = e.pos();
            ModelError {
                file: self.file.to_string(),
                location: Some(crate::model::Location {
                    line: p.row as usize,
                    column: p.col as usize,
                    key: None,
                }),
                kind: ModelErrorKind::NotXml {
                    reason: e.to_string(),
                },
                also: Vec::new(),
            }
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(self.error(
                root.range().start,
                "",
                format!(
                    "the root element is `<{}>`; a URDF file has `<robot>`",
                    root.tag_name().name()
                ),
            ));
        }
        let name = root.attribute("name").unwrap_or("robot").to_string();
        let (mut links, mut joints, mut errors) = (Vec::new(), Vec::new(), Vec::new());
        for node in root.children().filter(Node::is_element) {
            match node.tag_name().name() {
                "link" => match self.link(node) {
                    Ok(l) => links.push(l),
                    Err(e) => errors.push(e),
                },
                "joint" => match self.joint(node) {
                    Ok(j) => joints.push(j),
                    Err(e) => errors.push(e),
                },
                _ => {}
            }
        }
        match ModelError::combine(errors) {
            Some(e) => Err(e),
            None => Ok(Description {
                name,
                links,
                joints,
            }),
        }
    }

    fn required<'a>(
        &self,
        node: Node<'a, '_>,
        attr: &str,
        key: &str,
    ) -> Result<&'a str, ModelError> {
        node.attribute(attr).ok_or_else(|| {
            self.error(
                node.range().start,
                key,
                ModelErrorKind::MissingKey {
                    key: attr.to_string(),
                },
            )
        })
    }

    fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
        node.children()
            .find(|c| c.is_element() && c.tag_name().name() == tag)
    }

    /// The numbers of attribute `attr` (`count` of them, whitespace-separated), or `default`
    /// when it is not written.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attr: &str,
        key: &str,
        default: Option<[Rational; N]>,
    ) -> Result<[Rational; N], ModelError> {
        let Some(a) = node.attributes().find(|a| a.name() == attr) else {
            return default.ok_or_else(|| {
                self.error(
                    node.range().start,
                    key,
                    ModelErrorKind::MissingKey {
                        key: attr.to_string(),
                    },
                )
            });
        };
        let at = a.range_value().start;
        let words: Vec<&str> = a.value().split_whitespace().collect();
        if words.len() != N {
            let what = if N == 1 {
                "one number".to_string()
            } else {
                format!("{N} numbers")
            };
            return Err(self.error(
                at,
                key,
                ModelErrorKind::WrongType {
                    expected: what,
                    found: format!("`{}`", crate::expr::excerpt(a.value())),
                },
            ));
        }
        let mut out = Vec::with_capacity(N);
        for w in words {
            out.push(decimal(w).ok_or_else(|| {
                self.error(
                    at,
                    key,
                    ModelErrorKind::NotFinite {
                        text: w.to_string(),
                    },
                )
            })?);
        }
        Ok(out.try_into().unwrap_or_else(|_| unreachable!("N numbers")))
    }

    /// `<origin xyz rpy>` (both default to zero) as a transform.
    fn origin(&mut self, node: Option<Node>, key: &str) -> Result<Transform<Expr>, ModelError> {
        let Some(node) = node else {
            return Ok(Transform::identity());
        };
        let zero = || Some([0, 0, 0].map(Rational::int));
        let xyz = self.numbers::<3>(node, "xyz", &format!("{key}.xyz"), zero())?;
        let rpy_key = format!("{key}.rpy");
        let rpy = self.numbers::<3>(node, "rpy", &rpy_key, zero())?;
        let rpy_at = node
            .attribute_node("rpy")
            .map_or(node.range().start, |a| a.range_value().start);
        let [roll, pitch, yaw] = rpy.map(|r| {
            let (e, snapped) = angle(&r, self.snap);
            if let Some((k, off)) = snapped {
                if off > DEFAULT_SNAP {
                    self.snapped.push(Snapped {
                        line: crate::model::file::line_column(self.source, rpy_at).0,
                        key: rpy_key.clone(),
                        written: r.to_string(),
                        quarter_turns: k,
                    });
                }
            }
            e
        });
        Ok(Transform {
            rot: rpy_rotation(roll, pitch, yaw),
            pos: xyz.map(Expr::num),
        })
    }

    fn link(&mut self, node: Node) -> Result<Link, ModelError> {
        let at = node.range().start;
        let name = self.required(node, "name", "link")?.to_string();
        let key = format!("link[{name}]");
        let inertial = match Self::child(node, "inertial") {
            None => None,
            Some(i) => Some(self.inertial(i, &format!("{key}.inertial"))?),
        };
        Ok(Link { name, at, inertial })
    }

    fn inertial(&mut self, node: Node, key: &str) -> Result<Inertial, ModelError> {
        let origin = self.origin(Self::child(node, "origin"), &format!("{key}.origin"))?;
        let missing = |tag: &str| {
            self.error(
                node.range().start,
                key,
                ModelErrorKind::MissingKey {
                    key: tag.to_string(),
                },
            )
        };
        let mass_node = Self::child(node, "mass").ok_or_else(|| missing("mass"))?;
        let mass_key = format!("{key}.mass");
        let [mass] = self.numbers::<1>(mass_node, "value", &mass_key, None)?;
        let mass = Expr::num(mass);
        validate::not_negative(mass, "mass")
            .map_err(|k| self.error(mass_node.range().start, &mass_key, k))?;
        let inertia_node = Self::child(node, "inertia").ok_or_else(|| missing("inertia"))?;
        const ATTRIBUTES: [&str; 6] = ["ixx", "iyy", "izz", "ixy", "iyz", "ixz"];
        let mut v = Vec::new();
        for a in ATTRIBUTES {
            let [x] = self.numbers::<1>(inertia_node, a, &format!("{key}.inertia.{a}"), None)?;
            v.push(Expr::num(x));
        }
        let (xx, yy, zz, xy, yz, xz) = (v[0], v[1], v[2], v[3], v[4], v[5]);
        let principal: M3<Expr> = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        validate::inertia(&principal).map_err(|fault| {
            let key = match fault.entry {
                Some(k) => format!("{key}.inertia.{}", ATTRIBUTES[k]),
                None => format!("{key}.inertia"),
            };
            self.error(inertia_node.range().start, &key, fault.kind)
        })?;
        // The inertia about the centre of mass, in the link frame's axes: R·I·Rᵀ.
        let inertia = mat_mul(&mat_mul(&origin.rot, &principal), &transpose(&origin.rot));
        Ok(Inertial {
            mass,
            com: origin.pos,
            inertia,
        })
    }
}
