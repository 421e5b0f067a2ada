//! A URDF joint's elements read: its type, links, origin, axis, mimic and friction.

use super::{Joint, Kind, MimicSpec, Reader, JOINT_TYPES};
use crate::expr::{Expr, Rational};
use crate::model::geometry::{unit, z_to_axis};
use crate::model::{validate, Coulomb, Friction, ModelError, ModelErrorKind};
use crate::spatial::M3;
use roxmltree::Node;

impl Reader<'_> {
    pub(super) fn joint(&mut self, node: Node) -> Result<Joint, ModelError> {
        let at = node.range().start;
        let name = self.required(node, "name", "joint")?.to_string();
        let key = format!("joint[{name}]");
        let kind = self.joint_kind(node, &key, at)?;
        let link_of = |tag: &str| -> Result<(String, usize), ModelError> {
            let n = Self::child(node, tag).ok_or_else(|| {
                self.error(
                    at,
                    &key,
                    ModelErrorKind::MissingKey {
                        key: tag.to_string(),
                    },
                )
            })?;
            let l = self.required(n, "link", &format!("{key}.{tag}"))?;
            Ok((l.to_string(), n.range().start))
        };
        let (parent, parent_at) = link_of("parent")?;
        let (child, child_at) = link_of("child")?;
        let origin = self.origin(Self::child(node, "origin"), &format!("{key}.origin"))?;
        let axis_frame = self.axis_frame(node, &key, kind, at)?;
        let friction = match Self::child(node, "dynamics") {
            Some(d) if matches!(kind, Kind::Revolute | Kind::Continuous | Kind::Prismatic) => {
                self.friction(d, &format!("{key}.dynamics"))?
            }
            _ => None,
        };
        if let Some(l) = Self::child(node, "limit") {
            for a in ["lower", "upper", "effort", "velocity"] {
                if l.attribute(a).is_some() {
                    self.numbers::<1>(l, a, &format!("{key}.limit.{a}"), None)?;
                }
            }
        }
        let mimic = match Self::child(node, "mimic") {
            Some(m) => Some(self.mimic(m, &format!("{key}.mimic"))?),
            None => None,
        };
        Ok(Joint {
            name,
            at,
            kind,
            parent,
            parent_at,
            child,
            child_at,
            origin,
            axis_frame,
            friction,
            mimic,
        })
    }

    /// The joint's `type` (a planar joint is not supported).
    fn joint_kind(&self, node: Node, key: &str, at: usize) -> Result<Kind, ModelError> {
        let type_attr = node.attribute_node("type");
        let written = self.required(node, "type", key)?;
        let type_at = type_attr.map_or(at, |a| a.range_value().start);
        Ok(match written {
            "revolute" => Kind::Revolute,
            "continuous" => Kind::Continuous,
            "prismatic" => Kind::Prismatic,
            "fixed" => Kind::Fixed,
            "floating" => Kind::Floating,
            "planar" => {
                return Err(self.error(
                    type_at,
                    &format!("{key}.type"),
                    ModelErrorKind::Unsupported {
                        what: format!("a `{written}` joint"),
                    },
                ))
            }
            other => {
                return Err(self.error(
                    type_at,
                    &format!("{key}.type"),
                    ModelErrorKind::UnknownChoice {
                        what: "joint type",
                        found: other.to_string(),
                        expected: JOINT_TYPES,
                    },
                ))
            }
        })
    }

    /// The rotation that takes z to the joint's unit `<axis xyz>` (x when no `<axis>` is
    /// written); the identity for a fixed or floating joint whose axis is the zero vector, an
    /// error for any other joint.
    fn axis_frame(
        &self,
        node: Node,
        key: &str,
        kind: Kind,
        at: usize,
    ) -> Result<M3<Expr>, ModelError> {
        let axis_key = format!("{key}.axis.xyz");
        let axis_node = Self::child(node, "axis");
        let raw = match axis_node {
            Some(n) => {
                self.numbers::<3>(n, "xyz", &axis_key, Some([1, 0, 0].map(Rational::int)))?
            }
            None => [1, 0, 0].map(Rational::int),
        };
        match unit(&raw.map(Expr::num)) {
            Some(a) => Ok(z_to_axis(&a)),
            None if matches!(kind, Kind::Fixed | Kind::Floating) => Ok(crate::spatial::identity3()),
            None => {
                let at = axis_node.map_or(at, |n| n.range().start);
                Err(self.error(at, &axis_key, "the joint axis is the zero vector"))
            }
        }
    }

    /// `<mimic>`: the followed joint's name, the multiplier (default 1) and the offset (default 0).
    fn mimic(&self, node: Node, key: &str) -> Result<MimicSpec, ModelError> {
        let joint = self.required(node, "joint", &format!("{key}.joint"))?;
        let joint_at = node
            .attributes()
            .find(|a| a.name() == "joint")
            .map_or(node.range().start, |a| a.range_value().start);
        let [multiplier] = self.numbers::<1>(
            node,
            "multiplier",
            &format!("{key}.multiplier"),
            Some([Rational::int(1)]),
        )?;
        let [offset] = self.numbers::<1>(
            node,
            "offset",
            &format!("{key}.offset"),
            Some([Rational::int(0)]),
        )?;
        Ok(MimicSpec {
            joint: joint.to_string(),
            joint_at,
            multiplier,
            offset,
        })
    }

    /// `<dynamics damping friction>`: viscous and Coulomb friction (`None` when both are zero).
    fn friction(&self, node: Node, key: &str) -> Result<Option<Friction>, ModelError> {
        let zero = Some([Rational::int(0)]);
        let [viscous] =
            self.numbers::<1>(node, "damping", &format!("{key}.damping"), zero.clone())?;
        let [coulomb] = self.numbers::<1>(node, "friction", &format!("{key}.friction"), zero)?;
        for (v, a) in [(&viscous, "damping"), (&coulomb, "friction")] {
            validate::not_negative(Expr::num(v.clone()), &format!("{a} coefficient"))
                .map_err(|k| self.error(node.range().start, &format!("{key}.{a}"), k))?;
        }
        if viscous.is_zero() && coulomb.is_zero() {
            return Ok(None);
        }
        Ok(Some(Friction {
            viscous: Expr::num(viscous),
            coulomb: Coulomb::Symmetric(Expr::num(coulomb)),
        }))
    }
}
