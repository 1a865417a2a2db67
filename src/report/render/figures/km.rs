//! The Kaplan–Meier figure of each time-to-event analysis: one figure per
//! time column and grouping, drawn from the `kaplan_meier` records of
//! `results.json` (the curves, limits and censoring counts), with the
//! log-rank test of the grouping in the caption.

use super::Ctx;
use crate::analysis::kinds::Record;
use crate::analysis::survival_records::{KaplanMeierRecord, LogRankRecord};
use crate::report::error::ReportResult;
use crate::report::plots::km::{km_plot, KmCurve, KmPlot};
use crate::report::plots::{FigureStyle, Labels};
use crate::report::render::labels;

/// A limit as the plot takes it: NaN (null in `results.json`) is no limit.
fn limits(xs: &[Option<f64>]) -> Vec<Option<f64>> {
    xs.iter().map(|x| x.filter(|x| !x.is_nan())).collect()
}

/// One Kaplan–Meier figure per (time column, grouping) of the records, read
/// back in their own types (a record that does not parse is not drawn).
pub(super) fn km_figures(ctx: &mut Ctx) -> ReportResult<()> {
    let results = ctx.results;
    let read: Vec<Record> = results.records("kaplan_meier").filter_map(Record::from_value).collect();
    let records: Vec<&KaplanMeierRecord> = read.iter().filter_map(Record::get).collect();
    let tests: Vec<Record> = results.records("logrank").filter_map(Record::from_value).collect();
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for r in &records {
        let key = (r.metric.as_str(), r.effect.as_str());
        if !seen.contains(&key) {
            seen.push(key);
        }
    }
    for (metric, effect) in seen {
        let group: Vec<&KaplanMeierRecord> =
            records.iter().copied().filter(|r| r.metric == metric && r.effect == effect).collect();
        let curves: Vec<KmCurve> = group
            .iter()
            .map(|r| KmCurve {
                label: r.level.clone(),
                time: r.time.clone(),
                n_risk: r.n_risk.clone(),
                censored: r.censored.clone(),
                survival: r.survival.clone(),
                lower: limits(&r.ci_low),
                upper: limits(&r.ci_high),
            })
            .collect();
        let label = ctx.measures.measure(metric);
        let x = if label.unit.is_empty() { label.short.clone() } else { format!("{} ({})", label.short, label.unit) };
        let event = group[0].event.as_str();
        let grouping = labels::prettify(effect);
        let test = tests
            .iter()
            .find(|t| t.get::<LogRankRecord>().is_some_and(|t| t.metric == metric && t.effect == effect))
            .and_then(|t| t.summary()?.apa());
        let title = format!("Kaplan–Meier: {} by {grouping}", label.short);
        let level = fmt_level(group[0].conf_level);
        let medians: Vec<String> = group
            .iter()
            .map(|r| {
                let m = r.median.filter(|m| m.is_finite());
                format!("{} {}", r.level, m.map_or_else(|| "not reached".into(), |m| format!("{m}")))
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
