//! Reading a link's inertia (a table of entries or a symmetric 3×3 array, checked positive
//! semidefinite when numeric), its friction and its rotor.

use super::values::{start, value_type};
use super::{Entries, Field, Reader, Result};
use crate::expr::Expr;
use crate::model::keys::{FRICTION as FRICTION_KEYS, INERTIA as INERTIA_KEYS, ROTOR as ROTOR_KEYS};
use crate::model::{validate, Coulomb, Friction, ModelErrorKind, Rotor};
use crate::spatial::M3;
use toml_edit::{Item, Value};

impl Reader<'_> {
    /// A table `{ xx = …, … }` (missing entries are 0) or a symmetric 3×3 array of arrays.
    pub(super) fn inertia(&mut self, f: &Field<'_>) -> Result<M3<Expr>> {
        let (m, entries) = match f.item {
            Item::Value(Value::Array(_)) => self.inertia_matrix(f)?,
            _ => {
                let t = self.table(f)?;
                self.check_keys(t, &INERTIA_KEYS)?;
                let mut e = [Expr::zero(); 6];
                for (slot, key) in e.iter_mut().zip(INERTIA_KEYS) {
                    *slot = self.optional_expr(t, key, Expr::zero())?;
                }
                let [xx, yy, zz, xy, yz, xz] = e;
                let entries = INERTIA_KEYS.map(|k| (t.path(k), t.get(k).map_or(t.at, |f| f.at)));
                ([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], entries)
            }
        };
        self.check_inertia(&m, &entries, f)?;
        Ok(m)
    }

    /// A 3×3 array of arrays, which must be symmetric, with its entries' key paths and offsets.
    pub(super) fn inertia_matrix(&mut self, f: &Field<'_>) -> Result<(M3<Expr>, Entries)> {
        let rows = self.array(f, 3, "a table or a 3x3 array of arrays")?;
        let mut m = [[Expr::zero(); 3]; 3];
        let mut offsets = [[f.at; 3]; 3];
        let entry_path = |i: usize, j: usize| format!("{}[{}][{}]", f.path, i + 1, j + 1);
        for (i, row) in rows.into_iter().enumerate() {
            let row_path = format!("{}[{}]", f.path, i + 1);
            let row_at = start(row.span(), f.at);
            let Value::Array(entries) = row else {
                let msg = ModelErrorKind::WrongType {
                    expected: "a row of 3 values".into(),
                    found: value_type(row).into(),
                };
                return Err(self.error(row_at, &row_path, msg));
            };
            if entries.len() != 3 {
                let msg = format!(
                    "inertia must be a 3x3 array: row {} has {} values",
                    i + 1,
                    entries.len()
                );
                return Err(self.error(row_at, &row_path, msg));
            }
            for (j, v) in entries.iter().enumerate() {
                m[i][j] = self.value_expr(v, &entry_path(i, j), row_at)?;
                offsets[i][j] = start(v.span(), row_at);
            }
        }
        if let Err(((i, j), kind)) = validate::symmetric(&m) {
            return Err(self.error(offsets[i][j], &entry_path(i, j), kind));
        }
        let entry = |i: usize, j: usize| (entry_path(i, j), offsets[i][j]);
        Ok((
            m,
            [
                entry(0, 0),
                entry(1, 1),
                entry(2, 2),
                entry(0, 1),
                entry(1, 2),
                entry(0, 2),
            ],
        ))
    }

    /// When every entry is a number: a non-negative diagonal and a positive semidefinite matrix.
    pub(super) fn check_inertia(
        &self,
        m: &M3<Expr>,
        entries: &Entries,
        f: &Field<'_>,
    ) -> Result<()> {
        validate::inertia(m).map_err(|fault| match fault.entry {
            Some(k) => self.error(entries[k].1, &entries[k].0, fault.kind),
            None => self.error(f.at, &f.path, fault.kind),
        })
    }

    pub(super) fn friction(&mut self, f: &Field<'_>) -> Result<Friction> {
        let t = self.table(f)?;
        self.check_keys(t, FRICTION_KEYS)?;
        let viscous = self.optional_expr(t, "viscous", Expr::zero())?;
        let coulomb = match t.get("coulomb") {
            None => Coulomb::Symmetric(Expr::zero()),
            Some(c) if matches!(c.item, Item::Value(Value::Array(_))) => {
                let pair = self.array(&c, 2, "a value or a pair [Fc+, Fc-]")?;
                let positive = self.value_expr(pair[0], &format!("{}[1]", c.path), c.at)?;
                let negative = self.value_expr(pair[1], &format!("{}[2]", c.path), c.at)?;
                Coulomb::Asymmetric { positive, negative }
            }
            Some(c) => Coulomb::Symmetric(self.expr(&c)?),
        };
        Ok(Friction { viscous, coulomb })
    }

    pub(super) fn rotor(&mut self, f: &Field<'_>) -> Result<Rotor> {
        let t = self.table(f)?;
        self.check_keys(t, ROTOR_KEYS)?;
        let inertia_field = self.required(t, "inertia")?;
        let inertia = self.expr(&inertia_field)?;
        validate::not_negative(inertia, "rotor inertia")
            .map_err(|k| self.error(inertia_field.at, &inertia_field.path, k))?;
        let gear = self.optional_expr(t, "gear", Expr::one())?;
        Ok(Rotor { inertia, gear })
    }
}
