//! "Did you mean": the closest of the known words to a misspelt one, by edit distance.

/// The closest candidate (case folded, see `denavit::suggest`), if one is close.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    denavit::suggest::closest(word, candidates, true)
}

pub use denavit::suggest::hint;

/// `, did you mean `x`?` for the closest candidate; empty when none is close.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    hint(closest(word, candidates))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_words_are_suggested_far_ones_not() {
        assert_eq!(
            did_you_mean("alfa", ["a", "alpha"]),
            ", did you mean `alpha`?"
        );
        assert_eq!(
            did_you_mean("mas", ["mass", "com"]),
            ", did you mean `mass`?"
        );
        assert_eq!(did_you_mean("pi", ["PI", "TAU"]), ", did you mean `PI`?");
        assert_eq!(did_you_mean("extra", ["file", "parameters"]), "");
        assert_eq!(did_you_mean("zx", ["xx", "xz"]), ", did you mean `xz`?");
        assert_eq!(denavit::suggest::edit_distance("kitten", "sitting"), 3);
    }
}
