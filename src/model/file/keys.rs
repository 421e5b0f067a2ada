//! Unknown keys: the first one of a table, its error, and the closest known key.

use crate::model::ModelErrorKind;

/// The first key of `t` that is not one of `known` (for the readers that walk `toml_edit`
/// tables themselves): the key, its byte offset, and its dotted path under `path`.
pub(crate) fn first_unknown_key<'t>(
    t: &'t dyn toml_edit::TableLike,
    known: &[&str],
    path: &str,
) -> Option<(&'t str, usize, String)> {
    let (k, item) = t.iter().find(|(k, _)| !known.contains(k))?;
    let at = t
        .key(k)
        .and_then(|key| key.span())
        .or_else(|| item.span())
        .map_or(0, |s| s.start);
    let full = if path.is_empty() {
        k.to_string()
    } else {
        format!("{path}.{k}")
    };
    Some((k, at, full))
}

/// The error of an unknown key, with the closest known one.
pub(crate) fn unknown_key(key: &str, known: &[&str]) -> ModelErrorKind {
    ModelErrorKind::UnknownKey {
        key: key.to_string(),
        suggestion: suggestion(key, known).map(str::to_string),
    }
}

/// The closest known key (see `crate::suggest`).
pub(crate) fn suggestion<'k>(key: &str, known: &[&'k str]) -> Option<&'k str> {
    crate::suggest::closest(key, known.iter().copied(), false)
}
