//! Time-to-event kinds ([`crate::analysis::survival`] decides when they run,
//! [`crate::stats::survival`] computes them):
//!
//! - `kaplan_meier`: the Kaplan–Meier curve of one group with Greenwood's
//!   standard error and pointwise limits (R `survfit`); no test, its
//!   summary is the median survival time with its interval (as
//!   `print(survfit)`: median, 0.95LCL, 0.95UCL);
//! - `logrank`: the log-rank test of equal survival over the groups, χ² on
//!   (groups with expected events) − 1 df (Mantel 1966; R `survdiff`,
//!   rho = 0).

use serde_json::Value;

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed};

/// `χ²(2) = 48.33, p < .001`.
fn apa_logrank(s: &Summary) -> String {
    format!("χ²({}) = {}, {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p))
}

/// The Kaplan–Meier curve of one group.
pub static KAPLAN_MEIER: Kind = Kind {
    name: "kaplan_meier",
    method: "Kaplan–Meier estimate with Greenwood standard errors",
    statistic: None,
    df: &[],
    p: None,
    effect: Some(Named { label: "median", field: "median" }),
    ci: Some(["median_ci_low", "median_ci_high"]),
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect", "level"],
    apa: None,
    omnibus: false,
    read: super::typed::read::<crate::analysis::survival_records::KaplanMeierRecord>,
};

/// The log-rank test of the groups of a grouping.
pub static LOGRANK: Kind = Kind {
    name: "logrank",
    method: "Log-rank test (Mantel–Cox)",
    statistic: Some(Named { label: "χ²", field: "chi2" }),
    df: &["df"],
    p: Some("p"),
    effect: None,
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa_logrank),
    omnibus: false,
    read: super::typed::read::<crate::analysis::survival_records::LogRankRecord>,
};

/// Why the time to an event is analysed by Kaplan–Meier curves and the
/// log-rank test (the report's note under the tables, and the analysis note).
pub const WHY_SURVIVAL: &str = "A censored time (the session ended before the event) is a lower bound, not a value: \
     an ANOVA or t-test on such times treats the bound as the time and is biased toward no difference, so times \
     to an event are compared by Kaplan–Meier curves and the log-rank test, which use a censored observation \
     only for as long as it was observed.";

/// The numbers of a JSON array field (NaN for null).
fn numbers(x: &Record, field: &str) -> Vec<f64> {
    match x.fields.get(field) {
        Some(Value::Array(v)) => v.iter().map(|e| e.as_f64().unwrap_or(f64::NAN)).collect(),
        _ => Vec::new(),
    }
}

/// The texts of a JSON array field.
fn texts(x: &Record, field: &str) -> Vec<String> {
    match x.fields.get(field) {
        Some(Value::Array(v)) => v.iter().map(|e| e.as_str().unwrap_or_default().to_string()).collect(),
        _ => Vec::new(),
    }
}

/// A time cell: "NA" when the curve (or limit) never reaches ½.
fn time_cell(x: f64, reference: f64) -> String {
    if x.is_finite() {
        at(x, reference)
    } else {
        "NA".into()
    }
}

/// The report's tables: the median survival per group, and the log-rank
/// tests with observed and expected events per group.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &KAPLAN_MEIER) && !has(records, &LOGRANK) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    let medians: Vec<Vec<String>> = of(records, &KAPLAN_MEIER)
        .map(|x| {
            let m = x.num("median");
            let reference = if m.is_finite() { m } else { 1.0 };
            let (lo, hi) = (x.num("median_ci_low"), x.num("median_ci_high"));
            vec![
                (ctx.metric)(x.text("metric")),
                x.text("effect").to_string(),
                x.text("level").to_string(),
                fmt_fixed(x.num("n"), 0),
                fmt_fixed(x.num("n_events"), 0),
                time_cell(m, reference),
                format!("[{}, {}]", time_cell(lo, reference), time_cell(hi, reference)),
            ]
        })
        .collect();
    if !medians.is_empty() {
        tables.push(KindTable::new(
            &["kaplan_meier"],
            "Median time to the event per group (Kaplan–Meier).",
            &["Time", "Grouping", "Group", "n", "Events", "Median", "95 % CI"],
            &[l, l, l, r, r, r, r],
            medians,
            "Median: the first time at which the Kaplan–Meier estimate is at most .50; its interval from the pointwise \
             limits on the log scale (Brookmeyer & Crowley 1982), as R's print(survfit). NA: the curve (or limit) \
             does not fall to .50 before the last observation (more than half of the group, or of its limit, had no \
             event).",
        ));
    }
    let tests: Vec<Vec<String>> = of(records, &LOGRANK)
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let groups = texts(x, "groups");
            let (o, e) = (numbers(x, "observed"), numbers(x, "expected"));
            let per: Vec<String> = groups
                .iter()
                .zip(o.iter().zip(&e))
                .map(|(g, (o, e))| format!("{g}: {}/{}", fmt_fixed(*o, 0), stat(*e)))
                .collect();
            vec![
                (ctx.metric)(x.text("metric")),
                x.text("effect").to_string(),
                per.join("; "),
                fmt_fixed(s.statistic, 2),
                df_cell(s.df[0]),
                p_cell(s.p),
                s.apa().unwrap_or_default(),
            ]
        })
        .collect();
    if !tests.is_empty() {
        tables.push(KindTable::new(
            &["logrank"],
            "Log-rank tests of equal survival over the groups.",
            &["Time", "Grouping", "Observed/expected events", "χ²", "df", "p", "APA"],
            &[l, l, l, r, r, r, l],
            tests,
            WHY_SURVIVAL,
        ));
    }
    Some(Section { heading: "Time to event (Kaplan–Meier, log-rank)", tables })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apa_layout() {
        let s = Summary {
            kind: &LOGRANK,
            statistic: 48.3299,
            df: [2.0, f64::NAN],
            df_len: 1,
            p: 3.2e-11,
            effect: f64::NAN,
            ci: [f64::NAN; 2],
        };
        assert_eq!(s.apa().unwrap(), "χ²(2) = 48.33, p < .001");
        assert_eq!(time_cell(f64::NAN, 1.0), "NA");
    }
}
