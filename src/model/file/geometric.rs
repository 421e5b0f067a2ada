//! A TOML joint given by `origin = { xyz, rpy }` and `axis = [x, y, z]` instead of DH values.

use super::{Geometric, Reader, Result, Table};
use crate::expr::Expr;
use crate::model::geometry::{rpy_rotation, unit, z_to_axis};
use crate::model::keys::{DH as DH_KEYS, ORIGIN as ORIGIN_KEYS};
use crate::spatial::{Transform, V3};

impl Reader<'_> {
    /// A joint given by `origin = { xyz, rpy }` and `axis = [x, y, z]` instead of DH values
    /// (`None` for a DH joint): the origin as a transform and a rotation taking z to the axis.
    pub(super) fn geometric(&mut self, t: Table<'_>) -> Result<Option<Geometric>> {
        if !t.table.contains_key("origin") && !t.table.contains_key("axis") {
            return Ok(None);
        }
        if let Some(k) = DH_KEYS.into_iter().find(|k| t.table.contains_key(k)) {
            let msg =
                format!("`{k}` is a DH value; a joint given by `origin` and `axis` takes none");
            return Err(self.error(t.key_at(k), &t.path(k), msg));
        }
        let origin = match t.get("origin") {
            None => Transform::identity(),
            Some(f) => {
                let o = self.table(&f)?;
                self.check_keys(o, ORIGIN_KEYS)?;
                let mut v = |key: &str| -> Result<V3<Expr>> {
                    o.get(key)
                        .map(|f| self.vec3(&f))
                        .transpose()
                        .map(|v| v.unwrap_or([Expr::zero(); 3]))
                };
                let (xyz, [roll, pitch, yaw]) = (v("xyz")?, v("rpy")?);
                Transform {
                    rot: rpy_rotation(roll, pitch, yaw),
                    pos: xyz,
                }
            }
        };
        let axis_field = self.required(t, "axis")?;
        let axis = self.vec3(&axis_field)?;
        let Some(unit) = unit(&axis) else {
            return Err(self.error(
                axis_field.at,
                &axis_field.path,
                "the axis must be a non-zero vector of numbers",
            ));
        };
        Ok(Some(Geometric {
            origin,
            axis_frame: z_to_axis(&unit),
        }))
    }
}
