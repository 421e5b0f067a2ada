//! "Did you mean": the closest of the known words to a misspelt one, by edit distance, for the
//! robot and constraint file readers and the proc macro.

/// The candidate within edit distance 2 of `word` (and at most half the candidate's length, so
/// that short words do not suggest everything), a transposition winning a tie; `fold_case`
/// compares without case (`pi` finds `PI`).
pub fn closest<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    fold_case: bool,
) -> Option<&'a str> {
    let fold = |s: &str| {
        if fold_case {
            s.to_lowercase()
        } else {
            s.to_string()
        }
    };
    let w = fold(word);
    candidates
        .into_iter()
        .map(|c| (edit_distance(&w, &fold(c)), c))
        .filter(|&(d, c)| d <= 2 && d <= (c.chars().count() / 2).max(1))
        .min_by_key(|&(d, c)| (d, !same_letters(&w, &fold(c))))
        .map(|(_, c)| c)
}

/// `, did you mean `x`?` for a suggestion, nothing without one: the one place that words it.
pub fn hint(suggestion: Option<&str>) -> String {
    suggestion.map_or(String::new(), |s| format!(", did you mean `{s}`?"))
}

fn same_letters(a: &str, b: &str) -> bool {
    let sorted = |s: &str| {
        let mut c: Vec<char> = s.chars().collect();
        c.sort_unstable();
        c
    };
    sorted(a) == sorted(b)
}

/// Optimal string alignment distance: insertions, deletions, substitutions and transpositions
/// (`zx` is one edit from `xz`).
pub fn edit_distance(a: &str, b: &str) -> usize {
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
