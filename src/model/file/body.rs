//! A body's inertial data (`mass`, `com`, `inertia`: a joint's link, or `[base_link]`), and the
//! base: `base = "fixed"` or `"floating"` with the floating base's body in `[base_link]`.

use super::{Reader, Result, Table};
use crate::expr::Expr;
use crate::model::keys::BASE_LINK as BASE_LINK_KEYS;
use crate::model::{validate, FloatingBase, Inertial, ModelErrorKind};

impl Reader<'_> {
    /// A body's `mass` (required), `com` and `inertia` (zero when left out).
    pub(super) fn inertial(&mut self, t: Table<'_>) -> Result<Inertial> {
        let mass_field = self.required(t, "mass")?;
        let mass = self.expr(&mass_field)?;
        validate::not_negative(mass, "mass")
            .map_err(|k| self.error(mass_field.at, &mass_field.path, k))?;
        let com = t
            .get("com")
            .map(|f| self.vec3(&f))
            .transpose()?
            .unwrap_or([Expr::zero(); 3]);
        let inertia = t
            .get("inertia")
            .map(|f| self.inertia(&f))
            .transpose()?
            .unwrap_or([[Expr::zero(); 3]; 3]);
        Ok(Inertial { mass, com, inertia })
    }

    /// `base = "fixed"` (the default) or `"floating"`, with the floating base's body in
    /// `[base_link]` (massless when left out).
    pub(super) fn base(&mut self, top: Table<'_>) -> Result<Option<FloatingBase>> {
        let link = top.get("base_link");
        let floating = match top.get("base") {
            None => false,
            Some(f) => match self.string(&f)? {
                "fixed" => false,
                "floating" => true,
                other => {
                    return Err(self.error(
                        f.at,
                        &f.path,
                        ModelErrorKind::UnknownChoice {
                            what: "base",
                            found: other.to_string(),
                            expected: &["fixed", "floating"],
                        },
                    ))
                }
            },
        };
        match (floating, link) {
            (false, None) => Ok(None),
            (false, Some(f)) => Err(self.error(
                f.at,
                &f.path,
                "`base_link` is the body of a floating base: it needs `base = \"floating\"`",
            )),
            (true, None) => Ok(Some(FloatingBase::massless("base"))),
            (true, Some(f)) => {
                let t = self.table(&f)?;
                self.check_keys(t, BASE_LINK_KEYS)?;
                let link = self.inertial(t)?;
                Ok(Some(FloatingBase {
                    name: "base".into(),
                    link,
                }))
            }
        }
    }
}
