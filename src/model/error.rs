//! The error for a bad robot description: it names the file, the line and column, and the key.

use std::fmt;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError {
    pub file: String,
    /// 1-based; 0 when the error concerns the whole file (it could not be read).
    pub line: usize,
    pub column: usize,
    /// The key path, such as `joint[2].alpha` (empty when no key is concerned).
    pub key: String,
    pub message: String,
    /// The file's other errors, in source order (each joint table and top-level key is checked
    /// even when an earlier one is wrong).
    pub also: Vec<ModelError>,
}

impl ModelError {
    /// The first of several errors (sorted by position), carrying the others.
    pub fn combine(mut errors: Vec<ModelError>) -> Option<ModelError> {
        errors.sort_by_key(|e| (e.line, e.column));
        let mut it = errors.into_iter();
        let mut first = it.next()?;
        first.also.extend(it);
        Some(first)
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_one(f)?;
        for e in &self.also {
            writeln!(f)?;
            e.fmt_one(f)?;
        }
        Ok(())
    }
}

impl ModelError {
    fn fmt_one(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.key.is_empty()) {
            (0, _) => write!(f, "{}: {}", self.file, self.message),
            (_, true) => write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.column, self.message
            ),
            (_, false) => write!(
                f,
                "{}:{}:{}: `{}`: {}",
                self.file, self.line, self.column, self.key, self.message
            ),
        }
    }
}

impl std::error::Error for ModelError {}
