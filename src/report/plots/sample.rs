//! Which observations a figure draws as points when a group has many.
//!
//! Box plots and scatter plots draw each observation as a point, up to
//! [`MAX_POINTS`] per group (a box, or a condition of a scatter plot). A
//! larger group of n observations is drawn as a fixed random subsample of
//! [`MAX_POINTS`]: the observations at the positions p = 0 … n − 1 whose
//! SplitMix64 hash `h(p)` is smallest, drawn in their original order. The
//! rule depends on nothing but n and the positions, so the same data always
//! give the same picture, whatever the thread count and whether the figure
//! is drawn by `study analyze` or re-drawn by `study report`; and as the
//! hash does not depend on the values, the subsample is a simple random
//! sample of the group. What the figure computes (box, whiskers, axis
//! ranges) and what the caller computes (fits, bands, means) use every
//! observation.
//!
//! The note [`note`] says how many points are drawn; the plots put it into
//! the figure and the report's captions repeat it.

/// Most points drawn per group.
pub const MAX_POINTS: usize = 5_000;

/// Whether a group of `n` observations is drawn as a subsample.
pub fn is_subsampled(n: usize) -> bool {
    n > MAX_POINTS
}

/// The positions (increasing) of the observations drawn out of a group of
/// `n`: every position when `n ≤ MAX_POINTS`, else the [`MAX_POINTS`]
/// positions with the smallest hash (ties, which a bijective hash cannot
/// have, would go to the lower position).
pub fn drawn(n: usize) -> Vec<usize> {
    if !is_subsampled(n) {
        return (0..n).collect();
    }
    let mut keyed: Vec<(u64, usize)> = (0..n).map(|p| (hash(p as u64), p)).collect();
    keyed.select_nth_unstable(MAX_POINTS - 1);
    let mut chosen: Vec<usize> = keyed[..MAX_POINTS].iter().map(|&(_, p)| p).collect();
    chosen.sort_unstable();
    chosen
}

/// The sentence a figure carries when one of its groups (of the given
/// sizes) is subsampled, e.g. "5000 of 250000 points per box shown" (all
/// subsampled groups equally large) or "12000 of 260000 points shown, at
/// most 5000 per box"; `None` when every point is drawn. `per` names a
/// group ("box", "condition").
pub fn note(sizes: &[usize], per: &str) -> Option<String> {
    if !sizes.iter().any(|&n| is_subsampled(n)) {
        return None;
    }
    let equal = sizes.windows(2).all(|w| w[0] == w[1]);
    if equal {
        return Some(format!("{MAX_POINTS} of {} points per {per} shown", sizes[0]));
    }
    let shown: usize = sizes.iter().map(|&n| n.min(MAX_POINTS)).sum();
    let total: usize = sizes.iter().sum();
    Some(format!("{shown} of {total} points shown, at most {MAX_POINTS} per {per}"))
}

/// The SplitMix64 finaliser (Steele, Lea & Flood 2014) of `p` offset by a
/// fixed stream constant: a bijection of u64, so positions never tie.
fn hash(p: u64) -> u64 {
    let mut z = p.wrapping_add(0x5851_F42D_4C95_7F2D).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_groups_are_drawn_whole() {
        assert_eq!(drawn(0), Vec::<usize>::new());
        assert_eq!(drawn(15), (0..15).collect::<Vec<_>>());
        assert_eq!(drawn(MAX_POINTS).len(), MAX_POINTS);
        assert_eq!(note(&[15, 15, 15], "box"), None);
        assert_eq!(note(&[MAX_POINTS], "box"), None);
    }

    #[test]
    fn large_groups_are_a_fixed_spread_out_subsample() {
        let n = 40 * MAX_POINTS;
        let a = drawn(n);
        assert_eq!(a.len(), MAX_POINTS);
        assert!(a.windows(2).all(|w| w[0] < w[1]), "increasing, no repeats");
        assert!(*a.last().unwrap() < n);
        assert_eq!(a, drawn(n), "the same positions every time");
        // about a fortieth of every tenth of the positions
        for k in 0..10 {
            let inside = a.iter().filter(|&&p| p * 10 / n == k).count();
            assert!((400..=600).contains(&inside), "tenth {k}: {inside} positions");
        }
        // a prefix of the group is not simply the first points
        assert_ne!(a, (0..MAX_POINTS).collect::<Vec<_>>());
    }

    #[test]
    fn notes_give_the_counts() {
        assert_eq!(note(&[250_000, 250_000], "box").as_deref(), Some("5000 of 250000 points per box shown"));
        assert_eq!(
            note(&[250_000, 10], "condition").as_deref(),
            Some("5010 of 250010 points shown, at most 5000 per condition")
        );
    }
}
