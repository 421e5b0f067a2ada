//! Reading a link's inertia (a table of entries or a symmetric 3×3 array, checked positive
//! semidefinite when numeric), its friction and its rotor.

use super::values::{start, value_type};
use super::{Entries, Field, Reader, Result, FRICTION_KEYS, INERTIA_KEYS, ROTOR_KEYS, TOLERANCE};
use crate::expr::{constant_value, Expr};
use crate::model::{Coulomb, Friction, ModelErrorKind, Rotor};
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
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if m[i][j] != m[j][i] {
                let (r, c) = (i + 1, j + 1);
                let msg = format!(
                    "inertia is not symmetric: [{r}][{c}] = {} but [{c}][{r}] = {}",
                    m[i][j], m[j][i]
                );
                return Err(self.error(offsets[j][i], &entry_path(j, i), msg));
            }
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
        let mut v = [[0.0; 3]; 3];
        for (i, row) in m.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                match constant_value(*e) {
                    Some(x) => v[i][j] = x,
                    None => return Ok(()),
                }
            }
        }
        let largest = v.iter().flatten().fold(0.0_f64, |acc, x| acc.max(x.abs()));
        for (k, (path, at)) in entries.iter().take(3).enumerate() {
            if v[k][k] < -TOLERANCE * largest {
                let what = format!("inertia: {} = {}", INERTIA_KEYS[k], m[k][k]);
                return Err(self.error(*at, path, ModelErrorKind::Negative { what }));
            }
        }
        if inertia_semidefinite(m) == Some(false) {
            let kind = ModelErrorKind::InertiaNotSemidefinite;
            return Err(self.error(f.at, &f.path, kind));
        }
        Ok(())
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
        if constant_value(inertia).is_some_and(|x| x < 0.0) {
            let kind = ModelErrorKind::Negative {
                what: "rotor inertia".into(),
            };
            return Err(self.error(inertia_field.at, &inertia_field.path, kind));
        }
        let gear = self.optional_expr(t, "gear", Expr::one())?;
        Ok(Rotor { inertia, gear })
    }
}

/// Whether an inertia tensor whose entries are all numbers is positive semidefinite (`None` when
/// one is symbolic): the file reader's check, also the inline macro's.
pub fn inertia_semidefinite(m: &M3<Expr>) -> Option<bool> {
    let mut v = [[0.0; 3]; 3];
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            v[i][j] = constant_value(*e)?;
        }
    }
    let largest = v.iter().flatten().fold(0.0_f64, |acc, x| acc.max(x.abs()));
    Some(positive_semidefinite(&v, largest))
}

/// All principal minors of the symmetric matrix are ≥ 0, up to `TOLERANCE` relative to `largest`
/// (its largest entry in magnitude), scaled to each minor's degree.
fn positive_semidefinite(m: &[[f64; 3]; 3], largest: f64) -> bool {
    let tol = |degree: i32| -TOLERANCE * largest.powi(degree);
    let minor2 = |i: usize, j: usize| m[i][i] * m[j][j] - m[i][j] * m[j][i];
    let det = m[0][0] * minor2(1, 2) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    (0..3).all(|i| m[i][i] >= tol(1))
        && [(0, 1), (0, 2), (1, 2)]
            .iter()
            .all(|&(i, j)| minor2(i, j) >= tol(2))
        && det >= tol(3)
}
