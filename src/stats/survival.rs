//! Right-censored time-to-event data: the Kaplan–Meier estimate of the
//! survival function with Greenwood's standard error and its confidence
//! limits, the median survival time with its interval, and the log-rank
//! test of k ≥ 2 groups.
//!
//! Each observation is a time t ≥ 0 and an event indicator (true: the event
//! happened at t; false: censored at t, the event had not happened by then).
//! Times are compared exactly (R's `timefix = TRUE` merges times that differ
//! by rounding only; with exact times both agree).
//!
//! **Kaplan–Meier** (Kaplan & Meier 1958). At each distinct time tⱼ with nⱼ
//! at risk (observations with time ≥ tⱼ), dⱼ events and cⱼ censored,
//! Ŝ(t) = ∏_{tⱼ ≤ t} (1 − dⱼ/nⱼ). Greenwood's (1926) variance of log Ŝ is
//! σ²(t) = Σ_{tⱼ ≤ t} dⱼ / (nⱼ (nⱼ − dⱼ)) (infinite once Ŝ = 0), the
//! standard error of Ŝ is Ŝ σ. The 100(1 − α) % pointwise limits with
//! z = Φ⁻¹(1 − α/2), as R's `survfit` (package survival) forms them:
//! `log` (R's default) exp(log Ŝ ± z σ), the upper limit capped at 1,
//! undefined at Ŝ = 0; `log-log` exp(−exp(log(−log Ŝ) ∓ z σ / log Ŝ)),
//! undefined at Ŝ ∈ {0, 1}; `plain` Ŝ ± z Ŝ σ clipped to [0, 1].
//! The median is the first time at which Ŝ ≤ ½ (when Ŝ equals ½ exactly
//! on an interval, the midpoint of that time and the next time at which Ŝ
//! drops below, as `print(survfit)` reports it); its limits are the first
//! times at which the lower and the upper limit are ≤ ½ (Brookmeyer &
//! Crowley 1982), missing when the curve (or limit) never reaches ½.
//!
//! **Log-rank** (Mantel 1966; Peto & Peto 1972; R's `survdiff` with
//! rho = 0). At each event time with n at risk, d events and nᵢ at risk in
//! group i, the expected events of group i are Eᵢ = Σ d nᵢ / n and the
//! covariance of the observed counts Vᵢₖ = Σ d (n − d)/(n − 1) · (nᵢ/n)
//! (δᵢₖ − nₖ/n) (terms with n = 1 are zero). Over the groups with Eᵢ > 0,
//! dropping the first, χ² = (O − E)ᵀ V⁻¹ (O − E) on (groups with Eᵢ > 0) − 1
//! degrees of freedom.
//!
//! References: E. L. Kaplan & P. Meier (1958), Nonparametric estimation from
//! incomplete observations, JASA 53, 457–481; M. Greenwood (1926), The
//! natural duration of cancer, Reports on Public Health and Medical Subjects
//! 33; N. Mantel (1966), Evaluation of survival data and two new rank order
//! statistics arising in its consideration, Cancer Chemotherapy Reports 50,
//! 163–170; R. Brookmeyer & J. Crowley (1982), A confidence interval for the
//! median survival time, Biometrics 38, 29–41; T. Therneau, R package
//! `survival` (`survfit`, `survdiff`).

use serde::{Deserialize, Serialize};

use super::distributions::chisq_sf;
use super::nonparametric::qnorm::qnorm;
use super::{StatsError, StatsResult};

/// The transformation the pointwise confidence limits of Ŝ are formed on
/// (R `survfit(conf.type = …)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub enum ConfType {
    /// exp(log Ŝ ± z σ), R's default.
    #[default]
    #[serde(rename = "log")]
    Log,
    /// exp(−exp(log(−log Ŝ) ∓ z σ / log Ŝ)).
    #[serde(rename = "log-log")]
    LogLog,
    /// Ŝ ± z Ŝ σ.
    #[serde(rename = "plain")]
    Plain,
}

impl ConfType {
    /// The name R gives it.
    pub fn name(self) -> &'static str {
        match self {
            ConfType::Log => "log",
            ConfType::LogLog => "log-log",
            ConfType::Plain => "plain",
        }
    }
}

/// The Kaplan–Meier estimate at one distinct time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KmStep {
    /// The time.
    pub time: f64,
    /// Observations at risk just before it (time ≥ this time).
    pub n_risk: usize,
    /// Events at it.
    pub events: usize,
    /// Observations censored at it.
    pub censored: usize,
    /// Ŝ(t).
    pub survival: f64,
    /// Greenwood's standard error of Ŝ(t); `None` once Ŝ = 0 (R: NaN).
    pub se: Option<f64>,
    /// Lower confidence limit (`None` where undefined, R: NA).
    pub ci_low: Option<f64>,
    /// Upper confidence limit.
    pub ci_high: Option<f64>,
}

/// A Kaplan–Meier curve with its median.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KaplanMeier {
    /// One step per distinct time (events or censoring), in time order.
    pub steps: Vec<KmStep>,
    /// Observations.
    pub n: usize,
    /// Events.
    pub events: usize,
    /// The median survival time; `None` when Ŝ never reaches ½.
    pub median: Option<f64>,
    /// The median's lower confidence limit (R's `0.95LCL`).
    pub median_ci_low: Option<f64>,
    /// The median's upper confidence limit (R's `0.95UCL`).
    pub median_ci_high: Option<f64>,
    /// The confidence level.
    pub conf_level: f64,
    /// The transformation of the limits.
    pub conf_type: ConfType,
}

/// Checks the inputs shared by the estimators: equal lengths, times finite
/// and ≥ 0.
fn check_times(time: &[f64], event: &[bool], what: &str) -> StatsResult<()> {
    if time.len() != event.len() {
        return Err(StatsError::LengthMismatch { what: what.into(), a: time.len(), b: event.len() });
    }
    if let Some(index) = time.iter().position(|t| !t.is_finite()) {
        return Err(StatsError::NonFinite { what: what.into(), index });
    }
    if let Some(i) = time.iter().position(|t| *t < 0.0) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: time {i} is negative ({}); times must be ≥ 0",
            time[i]
        )));
    }
    Ok(())
}

/// The indices of `time` in increasing time order (the order within a tie
/// does not matter: a time's observations are counted together).
fn time_order(time: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..time.len()).collect();
    order.sort_unstable_by(|&a, &b| time[a].total_cmp(&time[b]));
    order
}

/// The first time at which `y` ≤ ½ (to R's tolerance √ε), as survival's
/// `minmin`: when that value is ½ and a later one is smaller, the midpoint
/// of the two times.
fn first_at_half(y: &[Option<f64>], time: &[f64]) -> Option<f64> {
    let tol = f64::EPSILON.sqrt();
    let kept: Vec<(f64, f64)> =
        y.iter().zip(time).filter_map(|(y, t)| y.filter(|v| *v < 0.5 + tol).map(|v| (v, *t))).collect();
    let &(y0, t0) = kept.first()?;
    if (y0 - 0.5).abs() < tol {
        if let Some(&(_, t1)) = kept.iter().find(|(v, _)| *v < y0) {
            return Some((t0 + t1) / 2.0);
        }
    }
    Some(t0)
}

/// The pointwise limits of Ŝ = `s` with σ = `sigma` (the standard error of
/// log Ŝ) and the normal quantile `z`.
fn limits(s: f64, sigma: f64, z: f64, conf_type: ConfType) -> (Option<f64>, Option<f64>) {
    let finite = |x: f64| x.is_finite().then_some(x);
    match conf_type {
        ConfType::Log => {
            if s == 0.0 {
                return (None, None);
            }
            let e = z * sigma;
            (finite((s.ln() - e).exp()), finite((s.ln() + e).exp()).map(|u| u.min(1.0)))
        }
        ConfType::LogLog => {
            if s == 0.0 || s == 1.0 {
                return (None, None);
            }
            let e = z * sigma / s.ln();
            let c = (-s.ln()).ln();
            (finite((-(c - e).exp()).exp()), finite((-(c + e).exp()).exp()))
        }
        ConfType::Plain => {
            // at Ŝ = 0 the product ∞ · 0 is undefined (R: NA)
            let e = sigma * s * z;
            if e.is_nan() {
                return (None, None);
            }
            (finite((s - e).max(0.0)), finite((s + e).min(1.0)))
        }
    }
}

/// The Kaplan–Meier estimate of `time` (≥ 0) with `event` (true: the event
/// happened; false: censored), limits at `conf_level` on `conf_type` (see
/// the module documentation; R `survfit(Surv(time, event) ~ 1)`).
///
/// Errors: no observations, different lengths, a time that is negative or
/// not finite, a confidence level outside (0, 1).
pub fn kaplan_meier(time: &[f64], event: &[bool], conf_level: f64, conf_type: ConfType) -> StatsResult<KaplanMeier> {
    let what = "Kaplan–Meier estimate";
    check_times(time, event, what)?;
    if time.is_empty() {
        return Err(StatsError::TooFewObservations { what: what.into(), needed: 1, got: 0 });
    }
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: confidence level must be in (0, 1), got {conf_level}"
        )));
    }
    let z = qnorm(1.0 - (1.0 - conf_level) / 2.0, true);
    let order = time_order(time);
    let mut steps: Vec<KmStep> = Vec::new();
    let (mut at_risk, mut s, mut var) = (time.len(), 1.0f64, 0.0f64);
    let mut i = 0;
    while i < order.len() {
        let t = time[order[i]];
        let (mut d, mut c) = (0usize, 0usize);
        while i < order.len() && time[order[i]] == t {
            if event[order[i]] {
                d += 1;
            } else {
                c += 1;
            }
            i += 1;
        }
        if d > 0 {
            s *= 1.0 - d as f64 / at_risk as f64;
            var += if d == at_risk { f64::INFINITY } else { d as f64 / (at_risk as f64 * (at_risk - d) as f64) };
        }
        let sigma = var.sqrt();
        let se = (s > 0.0).then_some(s * sigma).filter(|x| x.is_finite());
        let (ci_low, ci_high) = limits(s, sigma, z, conf_type);
        steps.push(KmStep { time: t, n_risk: at_risk, events: d, censored: c, survival: s, se, ci_low, ci_high });
        at_risk -= d + c;
    }
    let times: Vec<f64> = steps.iter().map(|x| x.time).collect();
    let surv: Vec<Option<f64>> = steps.iter().map(|x| Some(x.survival)).collect();
    let low: Vec<Option<f64>> = steps.iter().map(|x| x.ci_low).collect();
    let high: Vec<Option<f64>> = steps.iter().map(|x| x.ci_high).collect();
    Ok(KaplanMeier {
        n: time.len(),
        events: event.iter().filter(|e| **e).count(),
        median: first_at_half(&surv, &times),
        median_ci_low: first_at_half(&low, &times),
        median_ci_high: first_at_half(&high, &times),
        steps,
        conf_level,
        conf_type,
    })
}

/// The log-rank test of k groups.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogRank {
    /// Observations per group.
    pub n: Vec<usize>,
    /// Observed events per group.
    pub observed: Vec<f64>,
    /// Expected events per group under equal hazards.
    pub expected: Vec<f64>,
    /// The covariance matrix of the observed counts, k × k row-major.
    pub variance: Vec<f64>,
    /// The χ² statistic.
    pub chi2: f64,
    /// Its degrees of freedom: groups with expected events > 0, minus one.
    pub df: f64,
    /// P(χ²(df) ≥ chi2).
    pub p: f64,
}

/// Solves `a x = b` (n × n row-major `a`, overwritten) by Gaussian
/// elimination with partial pivoting; `None` when `a` is singular.
fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> Option<()> {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[pivot * n + col].abs() <= scale * 1e-12 {
            return None;
        }
        if pivot != col {
            for j in 0..n {
                a.swap(pivot * n + j, col * n + j);
            }
            b.swap(pivot, col);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            if f != 0.0 {
                for j in col..n {
                    a[row * n + j] -= f * a[col * n + j];
                }
                b[row] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut x = b[col];
        for j in col + 1..n {
            x -= a[col * n + j] * b[j];
        }
        b[col] = x / a[col * n + col];
    }
    Some(())
}

/// The log-rank test of `groups` (a group index < `k` per observation) on
/// `time` with `event` (see the module documentation; R
/// `survdiff(Surv(time, event) ~ group)`).
///
/// Errors: different lengths, a time that is negative or not finite, a group
/// index ≥ k, fewer than two groups, no events, fewer than two groups at
/// risk at an event time, or a singular covariance matrix (the test is then
/// undefined).
///
/// ```
/// use study::stats::survival::log_rank;
/// // R: survdiff(Surv(t, e) ~ g): chisq = 3.8144659048199006, p = 0.0508118022770074
/// let t = [6.0, 7.0, 10.0, 15.0, 19.0, 25.0, 3.0, 4.0, 5.0, 8.0, 9.0, 12.0];
/// let e = [true, false, true, true, false, true, true, true, true, true, false, true];
/// let g = [0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1];
/// let lr = log_rank(&t, &e, &g, 2).unwrap();
/// assert!((lr.chi2 - 3.814_465_904_819_9).abs() < 1e-10 && (lr.p - 0.050_811_802_277_007).abs() < 1e-10);
/// ```
pub fn log_rank(time: &[f64], event: &[bool], group: &[usize], k: usize) -> StatsResult<LogRank> {
    let what = "log-rank test";
    check_times(time, event, what)?;
    if group.len() != time.len() {
        return Err(StatsError::LengthMismatch { what: what.into(), a: time.len(), b: group.len() });
    }
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: k });
    }
    if let Some(i) = group.iter().position(|g| *g >= k) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: group {} of observation {i} is not below {k}",
            group[i]
        )));
    }
    if !event.iter().any(|e| *e) {
        return Err(StatsError::InvalidArgument(format!("{what}: no events (every observation is censored)")));
    }
    let order = time_order(time);
    let mut risk = vec![0usize; k];
    let mut n = vec![0usize; k];
    for &g in group {
        risk[g] += 1;
        n[g] += 1;
    }
    let mut observed = vec![0.0; k];
    let mut expected = vec![0.0; k];
    let mut variance = vec![0.0; k * k];
    let mut deaths = vec![0usize; k];
    let mut total = time.len();
    let mut i = 0;
    while i < order.len() {
        let t = time[order[i]];
        let start = i;
        deaths.iter_mut().for_each(|d| *d = 0);
        while i < order.len() && time[order[i]] == t {
            if event[order[i]] {
                deaths[group[order[i]]] += 1;
            }
            i += 1;
        }
        let d: usize = deaths.iter().sum();
        if d > 0 {
            let (nt, df) = (total as f64, d as f64);
            let w = if total > 1 { df * (nt - df) / (nt - 1.0) } else { 0.0 };
            for g in 0..k {
                observed[g] += deaths[g] as f64;
                let share = risk[g] as f64 / nt;
                expected[g] += df * share;
                if w != 0.0 && risk[g] > 0 {
                    // the upper triangle; the matrix is symmetric
                    for h in g..k {
                        let delta = if g == h { 1.0 } else { 0.0 };
                        variance[g * k + h] += w * share * (delta - risk[h] as f64 / nt);
                    }
                }
            }
        }
        for &j in &order[start..i] {
            risk[group[j]] -= 1;
        }
        total -= i - start;
    }
    for g in 0..k {
        for h in 0..g {
            variance[g * k + h] = variance[h * k + g];
        }
    }
    let used: Vec<usize> = (0..k).filter(|&g| expected[g] > 0.0).collect();
    if used.len() < 2 {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: fewer than two groups have observations at risk at an event time, the test is undefined"
        )));
    }
    let m = used.len() - 1;
    let mut a: Vec<f64> = used[1..]
        .iter()
        .flat_map(|&g| used[1..].iter().map(move |&h| (g, h)))
        .map(|(g, h)| variance[g * k + h])
        .collect();
    let diff: Vec<f64> = used[1..].iter().map(|&g| observed[g] - expected[g]).collect();
    let mut x = diff.clone();
    solve(&mut a, &mut x, m).ok_or_else(|| StatsError::ZeroVariance { what: what.into() })?;
    let chi2 = x.iter().zip(&diff).map(|(a, b)| a * b).sum::<f64>().max(0.0);
    let df = m as f64;
    let p = chisq_sf(chi2, df)?;
    Ok(LogRank { n, observed, expected, variance, chi2, df, p })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn kaplan_meier_with_ties_and_a_last_event() {
        // R: survfit(Surv(c(1,2,2,3,4), c(1,1,0,1,1)) ~ 1)
        let km =
            kaplan_meier(&[1.0, 2.0, 2.0, 3.0, 4.0], &[true, true, false, true, true], 0.95, ConfType::Log).unwrap();
        let s: Vec<f64> = km.steps.iter().map(|x| x.survival).collect();
        assert_eq!(km.steps.iter().map(|x| x.n_risk).collect::<Vec<_>>(), [5, 4, 2, 1]);
        assert_eq!(km.steps[1].censored, 1);
        for (a, b) in s.iter().zip([0.8, 0.6, 0.3, 0.0]) {
            assert!(close(*a, b, 1e-14));
        }
        assert!(close(km.steps[0].ci_low.unwrap(), 0.51612576, 1e-7));
        assert!(close(km.steps[2].ci_low.unwrap(), 0.06305448, 1e-6));
        assert_eq!(km.steps[0].ci_high, Some(1.0));
        assert_eq!((km.steps[3].se, km.steps[3].ci_low, km.steps[3].ci_high), (None, None, None));
        assert_eq!((km.median, km.median_ci_low, km.median_ci_high), (Some(3.0), Some(2.0), None));
        let ll =
            kaplan_meier(&[1.0, 2.0, 2.0, 3.0, 4.0], &[true, true, false, true, true], 0.95, ConfType::LogLog).unwrap();
        assert!(close(ll.steps[0].ci_low.unwrap(), 0.20380926, 1e-7));
        assert!(close(ll.steps[0].ci_high.unwrap(), 0.9691798, 1e-7));
    }

    #[test]
    fn all_censored_and_a_group_of_one() {
        let km = kaplan_meier(&[1.0, 2.0, 3.0], &[false; 3], 0.95, ConfType::Log).unwrap();
        assert!(km.steps.iter().all(|x| x.survival == 1.0 && x.ci_low == Some(1.0) && x.se == Some(0.0)));
        assert_eq!((km.events, km.median, km.median_ci_low), (0, None, None));
        let one = kaplan_meier(&[5.0], &[true], 0.95, ConfType::Plain).unwrap();
        assert_eq!((one.steps[0].survival, one.median), (0.0, Some(5.0)));
        assert!(kaplan_meier(&[], &[], 0.95, ConfType::Log).is_err());
        assert!(kaplan_meier(&[-1.0], &[true], 0.95, ConfType::Log).is_err());
        assert!(kaplan_meier(&[f64::NAN], &[true], 0.95, ConfType::Log).is_err());
    }

    #[test]
    fn median_on_a_flat_half() {
        // S = 0.5 from t = 2 until the next drop at 4: the median is 3 (R prints 3)
        let km = kaplan_meier(&[1.0, 2.0, 4.0, 5.0], &[true, true, true, false], 0.95, ConfType::Log).unwrap();
        assert_eq!(km.median, Some(3.0));
    }

    #[test]
    fn log_rank_errors_and_no_events_in_a_group() {
        assert!(log_rank(&[1.0, 2.0], &[false, false], &[0, 1], 2).is_err());
        assert!(log_rank(&[1.0, 2.0], &[true, true], &[0, 0], 1).is_err());
        assert!(log_rank(&[1.0, 2.0], &[true, true], &[0, 2], 2).is_err());
        // group 1 has no event: O = 0, E > 0
        let r = log_rank(&[1.0, 2.0, 3.0, 4.0], &[true, false, true, false], &[0, 1, 0, 1], 2).unwrap();
        assert_eq!(r.observed, [2.0, 0.0]);
        assert!(r.expected[1] > 0.0 && r.p < 1.0 && r.df == 1.0);
    }
}
