//! A factorial design: within-subject and between-subject factors with their
//! levels, the cell layout of the data, the terms of the full factorial model
//! and the orthonormal contrast matrices that test each term.

use crate::stats::{check_finite, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Largest number of within-subject cells (the product of the within factors'
/// levels) and of between-subject cells: the kernels build dense contrast matrices
/// of at most cells × cells entries.
pub const MAX_CELLS: usize = 1024;
/// Largest number of factors of one kind (the model has 2^factors terms).
pub const MAX_FACTORS: usize = 8;

/// One factor of a design: its name (used in effect names such as `group:time`)
/// and its number of levels (≥ 2).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Factor {
    /// Name of the factor, non-empty and unique in the design.
    pub name: String,
    /// Number of levels.
    pub levels: usize,
}

impl Factor {
    /// A factor named `name` with `levels` levels.
    pub fn new(name: impl Into<String>, levels: usize) -> Factor {
        Factor { name: name.into(), levels }
    }
}

/// The factors of a design, each crossed with every other (a full factorial).
///
/// Cell layout: within-subject cells are numbered with the *last* within factor
/// varying fastest (row-major, like a C array `y[a][b]`), and so are the
/// between-subject cells (groups); [`Design::within_cell`] and
/// [`Design::between_cell`] compute the numbers from the factors' level indices.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Design {
    /// Within-subject (repeated-measures) factors: every subject is measured once in
    /// every combination of their levels.
    pub within: Vec<Factor>,
    /// Between-subject factors: every subject belongs to one combination of their levels.
    pub between: Vec<Factor>,
}

/// A term of the model: the indices (ascending) of the factors it crosses, within
/// one kind of factor; the empty term is the intercept.
pub(crate) type Term = Vec<usize>;

impl Design {
    /// A design with these within and between factors.
    pub fn new(within: Vec<Factor>, between: Vec<Factor>) -> Design {
        Design { within, between }
    }

    /// Number of within-subject cells, Π levels over the within factors (1 without any).
    pub fn within_cells(&self) -> usize {
        self.within.iter().map(|f| f.levels).product()
    }

    /// Number of between-subject cells (groups), Π levels over the between factors (1 without any).
    pub fn between_cells(&self) -> usize {
        self.between.iter().map(|f| f.levels).product()
    }

    /// The within-subject cell of the level indices `levels` (one per within factor).
    pub fn within_cell(&self, levels: &[usize]) -> StatsResult<usize> {
        cell_of(&self.within, levels, "within")
    }

    /// The between-subject cell (group) of the level indices `levels` (one per between factor).
    pub fn between_cell(&self, levels: &[usize]) -> StatsResult<usize> {
        cell_of(&self.between, levels, "between")
    }

    /// Checks the design: at least one factor, at most [`MAX_FACTORS`] of each kind,
    /// every factor with ≥ 2 levels and a non-empty name unique in the design, at most
    /// [`MAX_CELLS`] cells of each kind. Returns (within cells, between cells).
    pub(crate) fn check(&self, what: &str) -> StatsResult<(usize, usize)> {
        if self.within.is_empty() && self.between.is_empty() {
            return Err(StatsError::InvalidArgument(format!("{what}: the design has no factor")));
        }
        let mut names: Vec<&str> = Vec::new();
        for (kind, factors) in [("within", &self.within), ("between", &self.between)] {
            if factors.len() > MAX_FACTORS {
                return Err(StatsError::InvalidArgument(format!(
                    "{what}: {} {kind} factors, at most {MAX_FACTORS} are supported",
                    factors.len()
                )));
            }
            for f in factors.iter() {
                if f.name.is_empty() {
                    return Err(StatsError::InvalidArgument(format!("{what}: a {kind} factor has an empty name")));
                }
                if names.contains(&f.name.as_str()) {
                    return Err(StatsError::InvalidArgument(format!(
                        "{what}: the factor name `{}` is used twice",
                        f.name
                    )));
                }
                names.push(&f.name);
                if f.levels < 2 {
                    return Err(StatsError::TooFewGroups {
                        what: format!("{what} {kind} factor `{}` levels", f.name),
                        needed: 2,
                        got: f.levels,
                    });
                }
            }
        }
        let cells = |factors: &[Factor], kind: &str| -> StatsResult<usize> {
            let mut c = 1usize;
            for f in factors {
                c = c.checked_mul(f.levels).filter(|&c| c <= MAX_CELLS).ok_or_else(|| {
                    StatsError::InvalidArgument(format!("{what}: more than {MAX_CELLS} {kind}-subject cells"))
                })?;
            }
            Ok(c)
        };
        Ok((cells(&self.within, "within")?, cells(&self.between, "between")?))
    }
}

/// Checks the between-subject cell of every subject (`groups`, one per subject, each
/// below `g`) and returns the number of subjects per cell: every cell needs one
/// subject and there must be more subjects than cells (N − g ≥ 1 error df).
pub(crate) fn group_counts(groups: &[usize], g: usize, what: &str) -> StatsResult<Vec<usize>> {
    let mut counts = vec![0usize; g];
    for (s, &cell) in groups.iter().enumerate() {
        if cell >= g {
            return Err(StatsError::InvalidArgument(format!(
                "{what}: subject {s} is in group {cell}, but the design has {g} between-subject cells"
            )));
        }
        counts[cell] += 1;
    }
    if let Some(cell) = counts.iter().position(|&c| c == 0) {
        return Err(StatsError::TooFewObservations {
            what: format!("{what} between-subject cell {cell}"),
            needed: 1,
            got: 0,
        });
    }
    if groups.len() <= g {
        return Err(StatsError::TooFewObservations {
            what: format!("{what} subjects (error df N − {g} groups)"),
            needed: g + 1,
            got: groups.len(),
        });
    }
    Ok(counts)
}

impl Design {
    /// Checks the design and the data of [`super::mixed_anova`] and the kernels that take
    /// the same input (`values` N × w row-major, `groups` one between cell per subject):
    /// lengths, finite values, valid non-empty groups, N > g. Returns (w, g, group sizes).
    pub(crate) fn check_data(
        &self,
        values: &[f64],
        groups: &[usize],
        what: &str,
    ) -> StatsResult<(usize, usize, Vec<usize>)> {
        let (cells, g) = self.check(what)?;
        let total = groups
            .len()
            .checked_mul(cells)
            .ok_or_else(|| StatsError::InvalidArgument(format!("{what}: subjects × cells overflows")))?;
        if values.len() != total {
            return Err(StatsError::LengthMismatch {
                what: format!("{what} values vs subjects × within cells"),
                a: values.len(),
                b: total,
            });
        }
        check_finite(values, what)?;
        Ok((cells, g, group_counts(groups, g, what)?))
    }
}

fn cell_of(factors: &[Factor], levels: &[usize], kind: &str) -> StatsResult<usize> {
    if levels.len() != factors.len() {
        return Err(StatsError::LengthMismatch {
            what: format!("{kind} level indices vs {kind} factors"),
            a: levels.len(),
            b: factors.len(),
        });
    }
    let mut cell = 0usize;
    for (f, &l) in factors.iter().zip(levels) {
        if l >= f.levels {
            return Err(StatsError::InvalidArgument(format!(
                "level index {l} of factor `{}` is beyond its {} levels",
                f.name, f.levels
            )));
        }
        cell = cell * f.levels + l;
    }
    Ok(cell)
}

/// The terms of the full factorial model over `k` factors, in R's order for
/// `~ A * B * C`: the intercept (empty), the main effects, the two-way interactions
/// in lexicographic order of their factors, and so on.
pub(crate) fn terms(k: usize) -> Vec<Term> {
    let mut all: Vec<Term> = (0u32..1 << k).map(|mask| (0..k).filter(|&i| mask & (1 << i) != 0).collect()).collect();
    all.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    all
}

/// The name of the effect crossing `between` term `b` and `within` term `w`: the
/// factor names joined by `:`, between factors first (car's and afex's names).
pub(crate) fn effect_name(design: &Design, b: &[usize], w: &[usize]) -> String {
    let names: Vec<&str> = b
        .iter()
        .map(|&i| design.between[i].name.as_str())
        .chain(w.iter().map(|&i| design.within[i].name.as_str()))
        .collect();
    names.join(":")
}

/// Degrees of freedom of a term, Π (levels − 1) over its factors (1 for the intercept).
pub(crate) fn term_df(factors: &[Factor], term: &[usize]) -> usize {
    term.iter().map(|&i| factors[i].levels - 1).product()
}

/// Per term of the full model (in [`terms`] order): its df and contrast
/// matrix ([`contrast_matrix`]), for the between-subjects models.
pub(crate) fn term_blocks(factors: &[Factor]) -> Vec<(usize, Vec<f64>)> {
    terms(factors.len())
        .iter()
        .map(|t| {
            let (d, _, k) = contrast_matrix(factors, t);
            (d, k)
        })
        .collect()
}

/// A sum of squares computed on data scaled by `1 / inv`, back in the data's
/// units (`ss · inv²`); an error naming `what` of `kernel` when that is not
/// representable.
pub(crate) fn unscaled_ss(ss: f64, inv: f64, kernel: &str, what: &str) -> crate::stats::StatsResult<f64> {
    let v = ss * inv * inv;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(crate::stats::StatsError::TooLarge { what: format!("{kernel} {what}") })
    }
}

/// The orthonormal contrast matrix of `term` over the cells of `factors`
/// (row-major, term_df × cells): the Kronecker product, in factor order, of the
/// normalised Helmert contrasts ((l−1) × l) of the factors in the term and the
/// normalised mean vectors (1 × l, entries 1/√l) of the others. Its rows are
/// orthonormal; applied to a cell vector they span exactly the term's hypothesis
/// (main effect or interaction with sum-to-zero contrasts, averaging over the other
/// factors with equal weights: the type III hypothesis).
pub(crate) fn contrast_matrix(factors: &[Factor], term: &[usize]) -> (usize, usize, Vec<f64>) {
    let mut rows = 1usize;
    let mut cols = 1usize;
    let mut m = vec![1.0];
    for (i, f) in factors.iter().enumerate() {
        let l = f.levels;
        let factor_rows = if term.contains(&i) { helmert_matrix(l) } else { vec![1.0 / (l as f64).sqrt(); l] };
        let fr = factor_rows.len() / l;
        let mut next = vec![0.0; rows * fr * cols * l];
        let new_cols = cols * l;
        for r in 0..rows {
            for a in 0..fr {
                for c in 0..cols {
                    let x = m[r * cols + c];
                    for j in 0..l {
                        next[(r * fr + a) * new_cols + c * l + j] = x * factor_rows[a * l + j];
                    }
                }
            }
        }
        m = next;
        rows *= fr;
        cols = new_cols;
    }
    (rows, cols, m)
}

/// The (l−1) × l normalised Helmert contrasts, row-major (the rows of
/// [`super::sphericity::helmert`]).
fn helmert_matrix(l: usize) -> Vec<f64> {
    let mut m = vec![0.0; (l - 1) * l];
    for a in 0..l - 1 {
        let k = (a + 1) as f64;
        let d = (k * (k + 1.0)).sqrt();
        for j in 0..=a {
            m[a * l + j] = 1.0 / d;
        }
        m[a * l + a + 1] = -k / d;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terms_in_r_order() {
        assert_eq!(
            terms(3),
            vec![vec![], vec![0], vec![1], vec![2], vec![0, 1], vec![0, 2], vec![1, 2], vec![0, 1, 2]]
        );
        assert_eq!(terms(0), vec![Vec::<usize>::new()]);
    }

    #[test]
    fn contrast_matrices_are_orthonormal_and_orthogonal_across_terms() {
        let fs = vec![Factor::new("a", 2), Factor::new("b", 3), Factor::new("c", 4)];
        let mats: Vec<_> = terms(3).iter().map(|t| contrast_matrix(&fs, t)).collect();
        let all: Vec<&[f64]> = mats.iter().flat_map(|(r, c, m)| (0..*r).map(move |i| &m[i * c..(i + 1) * c])).collect();
        assert_eq!(all.len(), 24);
        for (i, x) in all.iter().enumerate() {
            for (j, y) in all.iter().enumerate() {
                let dot: f64 = x.iter().zip(*y).map(|(a, b)| a * b).sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14, "{i} {j} {dot}");
            }
        }
    }

    #[test]
    fn cells_and_checks() {
        let d = Design::new(vec![Factor::new("t", 3), Factor::new("c", 2)], vec![Factor::new("g", 2)]);
        assert_eq!(d.check("x").unwrap(), (6, 2));
        assert_eq!(d.within_cell(&[2, 1]).unwrap(), 5);
        assert!(d.within_cell(&[3, 0]).is_err());
        assert!(d.between_cell(&[0, 0]).is_err());
        let dup = Design::new(vec![Factor::new("t", 3)], vec![Factor::new("t", 2)]);
        assert!(matches!(dup.check("x"), Err(StatsError::InvalidArgument(_))));
        let one = Design::new(vec![Factor::new("t", 1)], vec![]);
        assert!(matches!(one.check("x"), Err(StatsError::TooFewGroups { .. })));
        assert!(Design::new(vec![], vec![]).check("x").is_err());
        let huge = Design::new(vec![Factor::new("a", 40), Factor::new("b", 40)], vec![]);
        assert!(huge.check("x").is_err());
    }
}
