//! "Did you mean": the closest of the known words to a misspelt one, by edit distance.

/// `, did you mean `x`?` for the closest candidate within edit distance 2 (and at most half its
/// length, so that short words do not suggest everything); empty when none is close.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    candidates
        .into_iter()
        .map(|c| (distance(&word.to_lowercase(), &c.to_lowercase()), c))
        .filter(|&(d, c)| d <= 2 && d <= (c.chars().count() / 2).max(1))
        // On a tie, a transposition (the same letters) is the likeliest typo.
        .min_by_key(|&(d, c)| (d, !same_letters(word, c)))
        .map_or(String::new(), |(_, c)| format!(", did you mean `{c}`?"))
}

fn same_letters(a: &str, b: &str) -> bool {
    let sorted = |s: &str| {
        let mut c: Vec<char> = s.to_lowercase().chars().collect();
        c.sort_unstable();
        c
    };
    sorted(a) == sorted(b)
}

/// Edit distance with transpositions (optimal string alignment): `zx` is one edit from `xz`.
pub fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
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
        assert_eq!(distance("kitten", "sitting"), 3);
    }
}
