//! The Kaplan–Meier figure of each time-to-event analysis: one figure per
//! time column and grouping, drawn from the `kaplan_meier` records of
//! `results.json` (the curves, limits and censoring counts), with the
//! log-rank test of the grouping in the caption.

use serde_json::Value;

use super::Ctx;
use crate::analysis::kinds::Record;
use crate::report::error::ReportResult;
use crate::report::plots::km::{km_plot, KmCurve, KmPlot};
use crate::report::plots::{FigureStyle, Labels};
use crate::report::render::labels;
use crate::report::render::results::{num, text};

/// The numbers of an array field (`None` for null).
fn optional(record: &Value, key: &str) -> Vec<Option<f64>> {
    record.get(key).and_then(Value::as_array).map_or_else(Vec::new, |v| v.iter().map(Value::as_f64).collect())
}

fn numbers(record: &Value, key: &str) -> Vec<f64> {
    optional(record, key).into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()
}

fn counts(record: &Value, key: &str) -> Vec<usize> {
    record
        .get(key)
        .and_then(Value::as_array)
        .map_or_else(Vec::new, |v| v.iter().map(|x| x.as_u64().unwrap_or(0) as usize).collect())
}

/// One Kaplan–Meier figure per (time column, grouping) of the records.
pub(super) fn km_figures(ctx: &mut Ctx) -> ReportResult<()> {
    let results = ctx.results;
    let records: Vec<&Value> = results.records("kaplan_meier").collect();
    let mut seen: Vec<(String, String)> = Vec::new();
    for r in &records {
        let key = (text(r, "metric").to_string(), text(r, "effect").to_string());
        if !seen.contains(&key) {
            seen.push(key);
        }
    }
    for (metric, effect) in seen {
        let group: Vec<&Value> =
            records.iter().copied().filter(|r| text(r, "metric") == metric && text(r, "effect") == effect).collect();
        let curves: Vec<KmCurve> = group
            .iter()
            .map(|r| KmCurve {
                label: text(r, "level").to_string(),
                time: numbers(r, "time"),
                n_risk: counts(r, "n_risk"),
                censored: counts(r, "censored"),
                survival: numbers(r, "survival"),
                lower: optional(r, "ci_low"),
                upper: optional(r, "ci_high"),
            })
            .collect();
        let label = labels::measure(&metric);
        let x = if label.unit.is_empty() { label.short.clone() } else { format!("{} ({})", label.short, label.unit) };
        let event = text(group[0], "event");
        let grouping = labels::prettify(&effect);
        let test = results
            .records("logrank")
            .find(|t| text(t, "metric") == metric && text(t, "effect") == effect)
            .and_then(Record::from_value)
            .and_then(|t| t.summary()?.apa());
        let title = format!("Kaplan–Meier: {} by {grouping}", label.short);
        let level = fmt_level(num(group[0], "conf_level"));
        let medians: Vec<String> = group
            .iter()
            .map(|r| {
                let m = num(r, "median");
                format!("{} {}", text(r, "level"), if m.is_finite() { format!("{m}") } else { "not reached".into() })
            })
            .collect();
        let caption = format!(
            "Kaplan–Meier estimate of the probability that '{event}' has not yet happened against {} (column '{metric}'), \
             per level of {grouping}: step curves with their pointwise {level} confidence band (log transformation, \
             Greenwood standard errors), + at each censoring time, the number at risk at the axis ticks in the legend. \
             Median: {}.{}",
            label.short,
            medians.join("; "),
            test.map(|t| format!(" Log-rank test: {t}.")).unwrap_or_default()
        );
        let fig = KmPlot {
            labels: Labels::new(&title, x, format!("Share without the event ('{event}' = 1)")),
            curves,
            band_label: format!("{level} CI (log)"),
        };
        let labels_in_style = fig.curves.iter().all(|c| ctx.style.palette().conditions().contains(&c.label));
        let style = if labels_in_style {
            ctx.style.clone()
        } else {
            let names: Vec<&str> = fig.curves.iter().map(|c| c.label.as_str()).collect();
            FigureStyle::new(&names)?
        };
        ctx.emit_with(&format!("km_{metric}_{effect}"), &title, caption, &style, move |p, s| km_plot(p, s, &fig))?;
    }
    Ok(())
}

/// "95 %".
fn fmt_level(c: f64) -> String {
    let c = if c.is_finite() { c } else { 0.95 };
    let pct = 100.0 * c;
    if pct.fract() == 0.0 {
        format!("{pct:.0} %")
    } else {
        format!("{pct:.1} %")
    }
}
