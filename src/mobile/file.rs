//! Reading a Pfaffian constraint file:
//!
//! ```toml
//! name = "rolling_wheel"            # optional
//! coordinates = ["x", "y", "theta"]
//! inputs = ["v", "omega"]           # optional: names of u in q̇ = G(q)·u
//! [[constraint]]
//! row = ["sin(theta)", "-cos(theta)", 0]
//! ```
//!
//! Errors name the file, line, column and key, like the robot file's.
//!
//! Errors are the cold path: the readers return `ModelError` by value (the library's `Error`
//! boxes it).
#![allow(clippy::result_large_err)]

use super::constraints::Pfaffian;
use crate::expr::{parse, Expr, Symbol};
use crate::model::file::{
    error_at, first_unknown_key, float_rational, parse_toml, read_source, unknown_key,
};
use crate::model::{ModelError, ModelErrorKind};
use toml_edit::{Item, TableLike, Value};

const TOP_KEYS: &[&str] = &["name", "coordinates", "inputs", "constraint"];
const CONSTRAINT_KEYS: &[&str] = &["row", "name"];

struct Reader<'a> {
    source: &'a str,
    file: &'a str,
}

type Result<T> = std::result::Result<T, ModelError>;

impl Reader<'_> {
    fn error(&self, at: usize, key: &str, kind: impl Into<ModelErrorKind>) -> ModelError {
        error_at(self.source, self.file, at, key, kind.into())
    }

    fn check_keys(&self, t: &dyn TableLike, known: &[&str], path: &str) -> Result<()> {
        match first_unknown_key(t, known, path) {
            None => Ok(()),
            Some((k, at, full)) => Err(self.error(at, &full, unknown_key(k, known))),
        }
    }

    fn strings(&self, item: &Item, key: &str) -> Result<Vec<(String, usize)>> {
        let at = item.span().map_or(0, |s| s.start);
        let Some(array) = item.as_array() else {
            return Err(self.error(at, key, "wrong type: expected an array of strings"));
        };
        array
            .iter()
            .map(|v| match v {
                Value::String(s) => Ok((s.value().clone(), v.span().map_or(at, |s| s.start))),
                _ => Err(self.error(
                    v.span().map_or(at, |s| s.start),
                    key,
                    "wrong type: expected a string",
                )),
            })
            .collect()
    }

    fn value(&self, v: &Value, key: &str, fallback: usize) -> Result<Expr> {
        let span = v.span().unwrap_or(fallback..fallback);
        match v {
            Value::Integer(i) => Ok(Expr::int(*i.value())),
            Value::Float(f) => {
                float_rational(self.source.get(span.clone()).unwrap_or(""), *f.value())
                    .map(Expr::num)
                    .ok_or_else(|| self.error(span.start, key, "not a finite number"))
            }
            Value::String(s) => {
                parse(s.value()).map_err(|e| self.error(span.start, key, e.describe(s.value())))
            }
            _ => Err(self.error(
                span.start,
                key,
                "wrong type: expected a number or an expression string",
            )),
        }
    }

    fn system(&self, top: &dyn TableLike) -> Result<Pfaffian> {
        self.check_keys(top, TOP_KEYS, "")?;
        let name = match top.get("name") {
            Some(item) => item
                .as_str()
                .ok_or_else(|| {
                    self.error(
                        item.span().map_or(0, |s| s.start),
                        "name",
                        "wrong type: expected a string",
                    )
                })?
                .to_string(),
            None => "constraints".to_string(),
        };
        let coordinates = self.coordinates(top)?;
        let inputs = match top.get("inputs") {
            Some(item) => self
                .strings(item, "inputs")?
                .into_iter()
                .map(|(s, _)| s)
                .collect(),
            None => Vec::new(),
        };
        let rows = self.rows(top, coordinates.len())?;
        Ok(Pfaffian {
            name,
            coordinates,
            rows,
            inputs,
        })
    }

    /// `coordinates = ["x", ...]`: distinct symbol names, at least one.
    fn coordinates(&self, top: &dyn TableLike) -> Result<Vec<Symbol>> {
        let Some(coords) = top.get("coordinates") else {
            return Err(self.error(
                0,
                "coordinates",
                "missing `coordinates = [\"x\", ...]`: the generalized coordinates",
            ));
        };
        let mut coordinates = Vec::new();
        for (c, at) in self.strings(coords, "coordinates")? {
            let ok = parse(&c)
                .ok()
                .and_then(|e| e.as_symbol())
                .is_some_and(|s| *s.name() == *c);
            if !ok {
                return Err(self.error(at, "coordinates", format!("`{c}` is not a symbol name")));
            }
            let s = Symbol::new(&c);
            if coordinates.contains(&s) {
                return Err(self.error(at, "coordinates", format!("`{c}` is given twice")));
            }
            coordinates.push(s);
        }
        if coordinates.is_empty() {
            return Err(self.error(
                coords.span().map_or(0, |s| s.start),
                "coordinates",
                "no coordinates",
            ));
        }
        Ok(coordinates)
    }

    /// The `[[constraint]]` tables' rows, each of `n` entries.
    fn rows(&self, top: &dyn TableLike, n: usize) -> Result<Vec<Vec<Expr>>> {
        let Some(constraints) = top.get("constraint") else {
            return Err(self.error(
                0,
                "constraint",
                "no `[[constraint]]` table: give each row as `row = [...]`",
            ));
        };
        let tables: Vec<&dyn TableLike> = match constraints {
            Item::ArrayOfTables(a) => a.iter().map(|t| t as &dyn TableLike).collect(),
            other => {
                return Err(self.error(
                    other.span().map_or(0, |s| s.start),
                    "constraint",
                    "wrong type: expected `[[constraint]]` tables",
                ))
            }
        };
        tables
            .into_iter()
            .enumerate()
            .map(|(i, t)| self.row(t, &format!("constraint[{}]", i + 1), n))
            .collect()
    }

    /// One constraint's `row = [...]`, `path` naming the table.
    fn row(&self, t: &dyn TableLike, path: &str, n: usize) -> Result<Vec<Expr>> {
        self.check_keys(t, CONSTRAINT_KEYS, path)?;
        let key = format!("{path}.row");
        let Some(item) = t.get("row") else {
            let at = t
                .iter()
                .next()
                .and_then(|(_, it)| it.span())
                .map_or(0, |s| s.start);
            return Err(self.error(at, path, "missing `row = [...]`"));
        };
        let at = item.span().map_or(0, |s| s.start);
        let Some(array) = item.as_array() else {
            return Err(self.error(at, &key, "wrong type: expected an array"));
        };
        if array.len() != n {
            return Err(self.error(
                at,
                &key,
                format!("{} entries for {} coordinates", array.len(), n),
            ));
        }
        array
            .iter()
            .map(|v| self.value(v, &key, at))
            .collect::<Result<Vec<_>>>()
    }
}

/// Parses a constraint file; `file` names it in error messages.
pub fn parse_constraints(source: &str, file: &str) -> Result<Pfaffian> {
    let doc = parse_toml(source, file)?;
    Reader { source, file }.system(doc.as_table())
}

/// Reads and parses a constraint file.
pub fn load_constraints(path: &std::path::Path) -> Result<Pfaffian> {
    let (source, name) = read_source(path)?;
    parse_constraints(&source, &name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cut, spliced and odd files give a result or an error, never a panic; and so does the
    /// analysis of whatever parses.
    #[test]
    fn garbage_never_panics() {
        let source = "name = \"w\"\ncoordinates = [\"x\", \"y\", \"theta\"]\ninputs = [\"v\", \"omega\"]\n[[constraint]]\nrow = [\"sin(theta)\", \"-cos(theta)\", 0]\n";
        let mut inputs: Vec<String> = (0..source.len()).map(|i| source[..i].to_string()).collect();
        for (i, junk) in [
            "\"",
            "[",
            "]",
            "=",
            "\n",
            "é",
            "{",
            "1e999",
            "-",
            "[[constraint]]\n",
        ]
        .iter()
        .enumerate()
        {
            let at = (i * 13 + 5) % source.len();
            inputs.push(format!("{}{junk}{}", &source[..at], &source[at..]));
        }
        for row in [
            "[\"tan(theta)\", \"1/x\", \"sqrt(y)\"]",
            "[\"atan2(y, x)\", \"sign(theta)\", \"x^-3\"]",
            "[0, 0, 0]",
            "[\"x\", \"x\", \"x\"]",
        ] {
            inputs.push(source.replace("[\"sin(theta)\", \"-cos(theta)\", 0]", row));
        }
        for text in &inputs {
            if let Ok(system) = parse_constraints(text, "g.toml") {
                let a = crate::mobile::constraints::analyse(&system);
                assert!(a.accessibility_rank <= system.coordinates.len());
            }
        }
    }

    #[test]
    fn errors_name_the_line_and_key() {
        let bad = "coordinates = [\"x\", \"y\"]\n[[constraint]]\nrow = [\"sin(\", 1]\n";
        let e = parse_constraints(bad, "w.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("w.toml:3:8: `constraint[1].row`: the expression"),
            "{e}"
        );
        let bad = "coordinates = [\"x\", \"y\"]\n[[constraint]]\nrwo = [1, 2]\n";
        let e = parse_constraints(bad, "w.toml").unwrap_err().to_string();
        assert!(e.contains("unknown key `rwo`, did you mean `row`?"), "{e}");
        let bad = "coordinates = [\"x\", \"y\"]\n[[constraint]]\nrow = [1]\n";
        let e = parse_constraints(bad, "w.toml").unwrap_err().to_string();
        assert!(e.contains("1 entries for 2 coordinates"), "{e}");
        let ok = "coordinates = [\"x\", \"y\", \"theta\"]\n[[constraint]]\nrow = [\"sin(theta)\", \"-cos(theta)\", 0]\n";
        let s = parse_constraints(ok, "w.toml").unwrap();
        assert_eq!(s.rows[0][1].to_string(), "-cos(theta)");
    }
}
