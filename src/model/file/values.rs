//! Reading values: known keys, required keys, strings, tables, expressions (TOML numbers as the
//! exact decimals written, or strings in the expression grammar) and arrays of them.

use super::{suggestion, Field, Reader, Result, Table, Written};
use crate::expr::{parse, Expr, Rational};
use crate::model::{ModelError, ModelErrorKind};
use crate::spatial::V3;
use std::ops::Range;
use toml_edit::{Item, Value};

impl Reader<'_> {
    /// Every key of the table is one of `known`.
    pub(super) fn check_keys(&self, t: Table<'_>, known: &[&str]) -> Result<()> {
        for (key, _) in t.table.iter() {
            if known.contains(&key) {
                continue;
            }
            let kind = ModelErrorKind::UnknownKey {
                key: key.to_string(),
                suggestion: suggestion(key, known).map(str::to_string),
            };
            return Err(self.error(t.key_at(key), &t.path(key), kind));
        }
        Ok(())
    }

    /// A key that must be present; when it is not, the error points at the table holding it.
    pub(super) fn required<'t>(&self, t: Table<'t>, key: &str) -> Result<Field<'t>> {
        t.get(key).ok_or_else(|| {
            let kind = ModelErrorKind::MissingKey {
                key: key.to_string(),
            };
            self.error(t.at, &t.path(key), kind)
        })
    }

    pub(super) fn wrong_type(&self, f: &Field<'_>, expected: &str) -> ModelError {
        let kind = ModelErrorKind::WrongType {
            expected: expected.to_string(),
            found: item_type(f.item).to_string(),
        };
        self.error(f.at, &f.path, kind)
    }

    pub(super) fn string<'t>(&self, f: &Field<'t>) -> Result<&'t str> {
        match f.item {
            Item::Value(Value::String(s)) => Ok(s.value()),
            _ => Err(self.wrong_type(f, "a string")),
        }
    }

    pub(super) fn table<'t>(&self, f: &'t Field<'t>) -> Result<Table<'t>> {
        let table = f
            .item
            .as_table_like()
            .ok_or_else(|| self.wrong_type(f, "a table"))?;
        Ok(Table {
            table,
            path: &f.path,
            at: f.at,
        })
    }

    /// A number or an expression string.
    pub(super) fn expr(&mut self, f: &Field<'_>) -> Result<Expr> {
        match f.item {
            Item::Value(v) => self.value_expr(v, &f.path, f.at),
            _ => Err(self.wrong_type(f, "a number or an expression string")),
        }
    }

    pub(super) fn optional_expr(&mut self, t: Table<'_>, key: &str, default: Expr) -> Result<Expr> {
        t.get(key)
            .map(|f| self.expr(&f))
            .transpose()
            .map(|e| e.unwrap_or(default))
    }

    /// A value (an array element or a key's value) that is a number or an expression string.
    pub(super) fn value_expr(&mut self, v: &Value, path: &str, fallback: usize) -> Result<Expr> {
        let span = v.span().unwrap_or(fallback..fallback);
        match v {
            Value::Integer(i) => Ok(Expr::int(*i.value())),
            Value::Float(f) => {
                let raw = self.source.get(span.clone()).unwrap_or("");
                match float_rational(raw, *f.value()) {
                    Some(r) => Ok(Expr::num(r)),
                    None => Err(self.error(
                        span.start,
                        path,
                        ModelErrorKind::NotFinite {
                            text: raw.trim().to_string(),
                        },
                    )),
                }
            }
            Value::String(s) => {
                let text = s.value();
                let expr = parse(text).map_err(|e| {
                    let at = self.string_char_offset(&span, text, e.offset);
                    let kind = ModelErrorKind::Expression {
                        text: text.to_string(),
                        error: e,
                    };
                    self.error(at, path, kind)
                })?;
                if crate::expr::beyond_f64(expr) {
                    let kind = ModelErrorKind::NotFinite {
                        text: text.to_string(),
                    };
                    return Err(self.error(span.start, path, kind));
                }
                self.written.push(Written {
                    expr,
                    span,
                    key: path.to_string(),
                });
                Ok(expr)
            }
            other => {
                let kind = ModelErrorKind::WrongType {
                    expected: "a number or an expression string".into(),
                    found: value_type(other).into(),
                };
                Err(self.error(span.start, path, kind))
            }
        }
    }

    /// The source offset of byte `offset` of a string's value, when the string is written without
    /// escapes; else the string's start.
    pub(super) fn string_char_offset(
        &self,
        span: &Range<usize>,
        text: &str,
        offset: usize,
    ) -> usize {
        let raw = self.source.get(span.clone()).unwrap_or("");
        let quote = if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
            3
        } else {
            1
        };
        match raw.get(quote..raw.len().saturating_sub(quote)) {
            Some(inner) if inner == text && offset <= text.len() => span.start + quote + offset,
            _ => span.start,
        }
    }

    /// An array of exactly `n` values; `what` says what was expected.
    pub(super) fn array<'t>(&self, f: &Field<'t>, n: usize, what: &str) -> Result<Vec<&'t Value>> {
        let Item::Value(Value::Array(array)) = f.item else {
            return Err(self.wrong_type(f, what));
        };
        if array.len() != n {
            let plural = if array.len() == 1 { "" } else { "s" };
            return Err(self.error(
                f.at,
                &f.path,
                format!("expected {what}, found {} value{plural}", array.len()),
            ));
        }
        Ok(array.iter().collect())
    }

    /// Three values; the elements' key paths are `path[1]`, `path[2]`, `path[3]`.
    pub(super) fn vec3(&mut self, f: &Field<'_>) -> Result<V3<Expr>> {
        let values = self.array(f, 3, "an array of 3 values")?;
        let mut out = [Expr::zero(); 3];
        for (i, v) in values.into_iter().enumerate() {
            out[i] = self.value_expr(v, &format!("{}[{}]", f.path, i + 1), f.at)?;
        }
        Ok(out)
    }
}

/// A float's exact value: the decimal written in the source when it can be read, else the shortest
/// decimal that round-trips to the parsed value. `None` for inf and nan.
pub fn float_rational(raw: &str, value: f64) -> Option<Rational> {
    if !value.is_finite() {
        return None;
    }
    let text: String = raw.trim().chars().filter(|&c| c != '_').collect();
    // A huge written exponent would make a huge integer; such a float is read by its value.
    let exponent_ok = match text.find(['e', 'E']) {
        Some(i) => text[i + 1..].parse::<i32>().is_ok_and(|e| e.abs() <= 400),
        None => true,
    };
    let written = if exponent_ok && text.len() <= 400 {
        Rational::parse_decimal(&text)
    } else {
        None
    };
    written.or_else(|| Rational::from_f64_decimal(value))
}

pub(super) fn start(span: Option<Range<usize>>, fallback: usize) -> usize {
    span.map_or(fallback, |s| s.start)
}

pub(super) fn item_type(item: &Item) -> &'static str {
    match item {
        Item::None => "nothing",
        Item::Value(v) => value_type(v),
        Item::Table(_) => "table",
        Item::ArrayOfTables(_) => "array of tables",
    }
}

pub(super) fn value_type(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "string",
        Value::Integer(_) => "integer",
        Value::Float(_) => "float",
        Value::Boolean(_) => "boolean",
        Value::Datetime(_) => "datetime",
        Value::Array(_) => "array",
        Value::InlineTable(_) => "table",
    }
}
