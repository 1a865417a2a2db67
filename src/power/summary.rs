//! Power per test and cohort size from a sweep's tallies: the share of
//! significant replications with its Wilson interval, and the medians of the
//! effect size and statistic; written as `power.csv`.

use crate::data::csv_text::csv_cell;
use serde::Serialize;

use super::sweep::Sweep;
use crate::power::error::{PowerError, PowerResult};
use crate::stats::proportion::wilson_interval;

/// The header of `power.csv`.
pub const CSV_HEADER: &str =
    "n,analysis,metric,a,b,field,reps,significant,power,ci_low,ci_high,median_effect,median_statistic";

/// One line of `power.csv`: one test at one cohort size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerRow {
    /// Cohort size.
    pub n: usize,
    /// The test (`rm_anova`, `tukey`, `welch_t`, `anova`, `pearson`, `spearman`).
    pub analysis: String,
    /// The metric (`"X vs Y"` for a correlation).
    pub metric: String,
    /// First level of a pair (first variable of a correlation), else empty.
    pub a: String,
    /// Second level of a pair (second variable), else empty.
    pub b: String,
    /// The p-value field tracked (`p_gg`, `p_adj`, `p`).
    pub field: String,
    /// Replications.
    pub reps: usize,
    /// Replications with p < α.
    pub significant: u64,
    /// significant / reps.
    pub power: f64,
    /// Lower limit of the Wilson 95 % interval of the power.
    pub ci_low: f64,
    /// Upper limit of the Wilson 95 % interval.
    pub ci_high: f64,
    /// Median effect size over the replications where the test could be
    /// computed (`None` if it never could).
    pub median_effect: Option<f64>,
    /// Median statistic over the same replications.
    pub median_statistic: Option<f64>,
    /// Replications where the test could not be computed (counted as not
    /// significant; not a column of `power.csv`).
    pub failed: u64,
}

/// The median of the finite values (the mean of the two middle ones for an
/// even count), `None` if there is none.
pub fn median(values: &[f32]) -> Option<f64> {
    let mut v: Vec<f32> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_unstable_by(f32::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 { f64::from(v[m]) } else { (f64::from(v[m - 1]) + f64::from(v[m])) / 2.0 })
}

/// One row per tally and test, tallies in sweep order, tests in test order.
pub fn summarise(sweep: &Sweep) -> PowerResult<Vec<PowerRow>> {
    let mut rows = Vec::with_capacity(sweep.tallies.len() * sweep.tests.len());
    for tally in &sweep.tallies {
        let reps = tally.replications;
        for (t, test) in sweep.tests.iter().enumerate() {
            let significant = tally.significant[t];
            let (ci_low, ci_high) =
                wilson_interval(significant, reps as u64, 0.95).map_err(|e| PowerError::stats("Wilson interval", e))?;
            rows.push(PowerRow {
                n: tally.n,
                analysis: test.analysis.name.to_string(),
                metric: test.metric.clone(),
                a: test.a.clone(),
                b: test.b.clone(),
                field: test.analysis.p.unwrap_or_default().to_string(),
                reps,
                significant,
                power: if reps == 0 { f64::NAN } else { significant as f64 / reps as f64 },
                ci_low,
                ci_high,
                median_effect: median(&tally.effects[t]),
                median_statistic: median(&tally.statistics[t]),
                failed: tally.failed[t],
            });
        }
    }
    Ok(rows)
}

/// `power.csv`: [`CSV_HEADER`] and one line per row. Power and interval
/// limits are printed with 6 decimals, medians with 6 significant digits,
/// an absent median as an empty cell.
pub fn power_csv(rows: &[PowerRow]) -> String {
    let mut out = String::with_capacity(64 * (rows.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for r in rows {
        let cells = [
            r.n.to_string(),
            csv_cell(&r.analysis),
            csv_cell(&r.metric),
            csv_cell(&r.a),
            csv_cell(&r.b),
            csv_cell(&r.field),
            r.reps.to_string(),
            r.significant.to_string(),
            format!("{:.6}", r.power),
            format!("{:.6}", r.ci_low),
            format!("{:.6}", r.ci_high),
            r.median_effect.map(significant_digits).unwrap_or_default(),
            r.median_statistic.map(significant_digits).unwrap_or_default(),
        ];
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// `x` with 6 significant digits in plain decimal notation (no exponent
/// for |x| in [1e-6, 1e15)); "0" for zero.
pub fn significant_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-6..15).contains(&magnitude) {
        return format!("{x:.5e}");
    }
    let decimals = (5 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, f32::NAN, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[f32::NAN]), None);
    }

    #[test]
    fn number_formats() {
        assert_eq!(significant_digits(0.123456789), "0.123457");
        assert_eq!(significant_digits(12.5), "12.5000");
        assert_eq!(significant_digits(-0.0000001234), "-1.23400e-7");
        assert_eq!(significant_digits(0.0), "0");
        assert_eq!(csv_cell("a,b"), "\"a,b\"");
    }
}
