//! The readable summary a command prints: paper-style tables as plain text.

use crate::analysis::kinds::anova::{AnovaRecord, RmAnovaRecord, WelchAnovaRecord};
use crate::analysis::kinds::correlation::{PearsonRecord, SpearmanRecord};
use crate::analysis::kinds::describe::{CronbachAlphaRecord, DescriptivesRecord};
use crate::analysis::kinds::posthoc::TukeyRecord;
use crate::analysis::kinds::ttest::WelchTRecord;
use crate::analysis::{AnalysisOutput, AnalysisRecord};
use crate::data::Design;
use crate::stats::apa;

/// A plain-text table with left-aligned first column and right-aligned rest.
pub(super) struct TextTable {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl TextTable {
    pub(super) fn new(header: &[&str]) -> Self {
        TextTable { header: header.iter().map(|s| s.to_string()).collect(), rows: Vec::new() }
    }

    pub(super) fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    pub(super) fn render(&self) -> String {
        let widths: Vec<usize> = (0..self.header.len())
            .map(|c| {
                std::iter::once(&self.header[c])
                    .chain(self.rows.iter().map(|r| &r[c]))
                    .map(|s| s.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let mut out = String::new();
            for (c, cell) in cells.iter().enumerate() {
                let pad = widths[c] - cell.chars().count();
                if c == 0 {
                    out.push_str(cell);
                    out.push_str(&" ".repeat(pad));
                } else {
                    out.push_str("  ");
                    out.push_str(&" ".repeat(pad));
                    out.push_str(cell);
                }
            }
            out.trim_end().to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len().saturating_sub(1))));
        out.push('\n');
        for row in &self.rows {
            out.push_str(&line(row));
            out.push('\n');
        }
        out
    }
}

/// p without a leading zero, three decimals, as the papers print it.
pub(super) fn p_short(p: f64) -> String {
    apa::apa_p(p).trim_start_matches("p ").trim_start_matches("= ").to_string()
}

/// The Tukey-adjusted comparisons with p < .05, one line each.
fn significant_pairs(output: &AnalysisOutput) -> Vec<String> {
    output
        .analyses
        .iter()
        .filter_map(AnalysisRecord::get::<TukeyRecord>)
        .filter(|t| t.p_adj < 0.05)
        .map(|TukeyRecord { metric, a, b, diff, p_adj, .. }| {
            format!(
                "  {metric}: {a} − {b} = {}, {}",
                apa::fmt_fixed(*diff, 3),
                apa::apa_p(*p_adj).replacen('p', "p(Tukey)", 1)
            )
        })
        .collect()
}

/// The width the summary's free text is wrapped to (its tables are as wide
/// as their cells).
const SUMMARY_WIDTH: usize = 100;

/// `items` joined by `sep` and a space after `prefix`, wrapped at `width`
/// characters with the continuation lines indented under the first item
/// (by four spaces after a prefix longer than a third of the width); ends
/// with a newline. An item longer than a line gets a line of its own.
fn wrap_items(prefix: &str, items: &[String], sep: &str, width: usize) -> String {
    // under the first item when the prefix is short, else a small hanging indent
    let lead = prefix.chars().count();
    let indent = " ".repeat(if lead <= width / 3 { lead } else { 4 });
    let mut out = String::from(prefix);
    let mut column = prefix.chars().count();
    for (k, item) in items.iter().enumerate() {
        let piece = if k + 1 < items.len() { format!("{item}{sep}") } else { item.clone() };
        let len = piece.chars().count();
        if k > 0 {
            if column + 1 + len > width {
                out.push('\n');
                out.push_str(&indent);
                column = indent.chars().count();
            } else {
                out.push(' ');
                column += 1;
            }
        }
        out.push_str(&piece);
        column += len;
    }
    out.push('\n');
    out
}

/// The summary of `output` as text.
pub fn summary(output: &AnalysisOutput) -> String {
    if !output.factors.is_empty() {
        return super::factorial_summary::summary(output);
    }
    let mut text = String::new();
    let paired = super::summary_paired::paired_tests(output);
    match output.design {
        _ if output.factor.is_empty() => text.push_str(&super::summary_paired::unit_head(output)),
        Design::Within if paired.is_some() => text.push_str(paired.as_deref().unwrap_or_default()),
        Design::Within => {
            text.push_str(&wrap_items(
                &format!("Repeated-measures ANOVA, n = {} participants, levels: ", output.n_subjects),
                &output.levels,
                ",",
                SUMMARY_WIDTH,
            ));
            text.push_str("df (GG): Greenhouse–Geisser corrected degrees of freedom; p is the corrected p\n\n");
            let mut t = TextTable::new(&["Metric", "df (GG)", "MSE", "F", "p", "Sig."]);
            for r in &output.analyses {
                if let Some(RmAnovaRecord { metric, result }) = r.get() {
                    t.push(vec![
                        metric.clone(),
                        format!("({:.2}, {:.2})", result.df1_gg, result.df2_gg),
                        crate::analysis::kinds::table::stat(result.mse),
                        apa::fmt_fixed(result.f, 2),
                        p_short(result.p_gg),
                        apa::sig(result.p_gg).to_string(),
                    ]);
                }
            }
            text.push_str(&t.render());
            let significant = significant_pairs(output);
            if !significant.is_empty() {
                text.push_str("\nTukey-adjusted comparisons with p < .05:\n");
                text.push_str(&significant.join("\n"));
                text.push('\n');
            }
        }
        Design::Between => {
            text.push_str(&wrap_items(
                &format!("Between-subjects comparison, n = {} participants, levels: ", output.n_subjects),
                &output.levels,
                ",",
                SUMMARY_WIDTH,
            ));
            text.push('\n');
            let mut t = TextTable::new(&["Metric", "Test", "Result", "Effect"]);
            let mean_sd = |metric: &str| -> Vec<String> {
                output
                    .analyses
                    .iter()
                    .filter_map(|r| r.get::<DescriptivesRecord>())
                    .filter(|d| d.metric == metric)
                    .map(|DescriptivesRecord { level, result, .. }| {
                        format!("{level} {} ({})", apa::fmt_fixed(result.mean, 2), apa::fmt_fixed(result.sd, 2))
                    })
                    .collect()
            };
            let mut means = Vec::new();
            for r in &output.analyses {
                if let Some(WelchTRecord { metric, a, b, result }) = r.get() {
                    t.push(vec![
                        metric.clone(),
                        format!("Welch t ({a} vs {b})"),
                        apa::apa_t(result.t, result.df, result.p),
                        format!("g = {}", apa::fmt_fixed(result.hedges_g, 2)),
                    ]);
                    means.push(wrap_items(&format!("  {metric}: "), &mean_sd(metric), ";", SUMMARY_WIDTH));
                } else if let Some(AnovaRecord { metric, result }) = r.get() {
                    t.push(vec![
                        metric.clone(),
                        "ANOVA".into(),
                        apa::apa_f(result.f, result.df1, result.df2, result.p),
                        format!("η² = {:.3}", result.eta_sq),
                    ]);
                    means.push(wrap_items(&format!("  {metric}: "), &mean_sd(metric), ";", SUMMARY_WIDTH));
                } else if let Some(WelchAnovaRecord { metric, result }) = r.get() {
                    t.push(vec![
                        metric.clone(),
                        "Welch ANOVA".into(),
                        apa::apa_f(result.f, result.df1, result.df2, result.p),
                        String::new(),
                    ])
                }
            }
            if !output.metrics.is_empty() {
                text.push_str(&t.render());
            }
            if !means.is_empty() {
                text.push_str("\nMeans (SD) per condition:\n");
                text.push_str(&means.concat());
            }
            let significant = significant_pairs(output);
            if !significant.is_empty() {
                text.push_str("\nTukey HSD comparisons with p < .05:\n");
                text.push_str(&significant.join("\n"));
                text.push('\n');
            }
        }
    }
    for r in &output.analyses {
        if let Some(line) = super::summary_paired::extra_line(r) {
            text.push_str(&line);
        }
        if let Some(line) = super::summary_survival::line(r) {
            text.push_str(&line);
        }
        if let Some(CronbachAlphaRecord { items, result, scale, .. }) = r.get() {
            text.push_str(&format!(
                "\nCronbach's α{} over {} items (n = {}): α = {:.3} [{:.3}, {:.3}], standardised {:.3}\n",
                scale.as_ref().map(|s| format!(" of {s}")).unwrap_or_default(),
                items.len(),
                result.n,
                result.alpha,
                result.ci_low,
                result.ci_high,
                result.alpha_std
            ))
        } else if let Some(PearsonRecord { x, y, result }) = r.get() {
            let ci = match (result.ci_low, result.ci_high) {
                (Some(lo), Some(hi)) => format!(" [{lo:.3}, {hi:.3}]"),
                _ => String::new(),
            };
            text.push_str(&format!(
                "\n{x} vs {y}: Pearson r = {:.3}{ci}, {}, n = {}\n",
                result.r,
                apa::apa_p(result.p),
                result.n
            ))
        } else if let Some(SpearmanRecord { x, y, result }) = r.get() {
            text.push_str(&format!("{x} vs {y}: Spearman ρ = {:.3}, {}\n", result.rho, apa::apa_p(result.p)))
        }
    }
    if !output.notes.is_empty() {
        text.push_str("\nNotes:\n");
        for note in &output.notes {
            text.push_str(&format!("  - {note}\n"));
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::wrap_items;

    #[test]
    fn items_wrap_under_the_first() {
        let items: Vec<String> =
            ["alpha 1.00 (0.10)", "beta 2.00 (0.20)", "gamma 3.00 (0.30)"].map(String::from).into();
        assert_eq!(
            wrap_items("  m: ", &items, ";", 100),
            "  m: alpha 1.00 (0.10); beta 2.00 (0.20); gamma 3.00 (0.30)\n"
        );
        assert_eq!(
            wrap_items("  m: ", &items, ";", 30),
            "  m: alpha 1.00 (0.10);\n     beta 2.00 (0.20);\n     gamma 3.00 (0.30)\n"
        );
        assert_eq!(wrap_items("  m: ", &[], ";", 30), "  m: \n");
    }
}
