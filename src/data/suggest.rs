//! "Did you mean …?": the known name closest to a misspelt one.
//!
//! Closeness is the Levenshtein distance (insertions, deletions and
//! substitutions of one character each cost 1; Levenshtein, 1966, *Binary
//! codes capable of correcting deletions, insertions, and reversals*, Soviet
//! Physics Doklady 10, 707–710) between the lower-cased names. A name is
//! suggested only when at most a third of its characters differ, so that
//! `episodez` suggests `episodes` but `z` suggests nothing.

/// Levenshtein distance between `a` and `b`, counted in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != *cb);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// The candidate closest to `word` (ties: the first), if it is close enough
/// to be a likely misspelling: distance ≤ ⌊max(len) / 3⌋ between the
/// lower-cased names, and `word` itself is not a candidate.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &'a str)> = None;
    for candidate in candidates {
        if candidate == word {
            return None;
        }
        let d = edit_distance(&lower, &candidate.to_lowercase());
        let limit = lower.chars().count().max(candidate.chars().count()) / 3;
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
        assert_eq!(edit_distance("épsilon", "epsilon"), 1);
    }

    #[test]
    fn suggestions_only_for_near_misses() {
        let known = ["episodes", "seed", "n", "conditions"];
        assert_eq!(closest("episodez", known), Some("episodes"));
        assert_eq!(closest("Seed", known), Some("seed"));
        assert_eq!(closest("z", known), None);
        assert_eq!(closest("banana", known), None);
        assert_eq!(closest("seed", known), None);
    }
}
