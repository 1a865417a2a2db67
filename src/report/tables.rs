//! The CSV tables of a run under `DIR/tables/`, one per kind of result.

use std::path::Path;

use crate::analysis::kinds::anova::{AnovaRecord, RmAnovaRecord, WelchAnovaRecord, ANOVA, WELCH_ANOVA};
use crate::analysis::kinds::correlation::{MatrixRecord, PearsonRecord, SpearmanRecord};
use crate::analysis::kinds::describe::{CronbachAlphaRecord, DescriptivesRecord, PatternRecord};
use crate::analysis::kinds::posthoc::TukeyRecord;
use crate::analysis::kinds::rm_corr::RmCorrRecord;
use crate::analysis::kinds::ttest::{StudentTRecord, WelchTRecord};
use crate::analysis::kinds::typed::KindRecord;
use crate::analysis::{AnalysisOutput, AnalysisRecord};
use crate::report::error::{ReportError, ReportResult};
use crate::report::frame::{write_csv, FrameBuilder};
use crate::stats::apa;

/// Writes every table that `output` has rows for into `dir` (created).
pub fn write_tables(dir: &Path, output: &AnalysisOutput) -> ReportResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    let records = &output.analyses;
    let tables = [
        ("descriptives.csv", descriptives(records)?),
        ("table3.csv", table3(records)?),
        ("rm_anova.csv", rm_anova(records)?),
        ("tukey.csv", tukey(records)?),
        ("ttests.csv", ttests(records)?),
        ("paired_ttests.csv", super::tables_paired::paired_ttests(records)?),
        ("anova.csv", anova(records)?),
        ("correlations.csv", correlations(records)?),
        ("reliability.csv", reliability(records)?),
        ("interaction_patterns.csv", interaction_patterns(records, &output.factor)?),
    ];
    for (name, frame) in tables {
        if let Some(mut frame) = frame {
            write_csv(&mut frame, &dir.join(name))?;
        }
    }
    super::tables_survival::write(dir, records)?;
    super::factorial_tables::write(dir, records)
}

pub(super) type Frame = Option<polars::prelude::DataFrame>;

pub(super) fn build(b: FrameBuilder, rows: usize) -> ReportResult<Frame> {
    if rows == 0 {
        Ok(None)
    } else {
        b.build().map(Some)
    }
}

fn descriptives(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(AnalysisRecord::get::<DescriptivesRecord>)
        .map(|DescriptivesRecord { metric, level, result }| (metric, level, result))
        .collect();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| r.0))
        .text("level", rows.iter().map(|r| r.1))
        .int("n", rows.iter().map(|r| r.2.n as i64))
        .float("mean", rows.iter().map(|r| r.2.mean))
        .float("sd", rows.iter().map(|r| r.2.sd))
        .float("se", rows.iter().map(|r| r.2.se))
        .float("median", rows.iter().map(|r| r.2.median))
        .float("q1", rows.iter().map(|r| r.2.q1))
        .float("q3", rows.iter().map(|r| r.2.q3))
        .float("min", rows.iter().map(|r| r.2.min))
        .float("max", rows.iter().map(|r| r.2.max))
        .float("ci_low", rows.iter().map(|r| r.2.ci_low))
        .float("ci_high", rows.iter().map(|r| r.2.ci_high));
    build(b, rows.len())
}

fn rm_rows(records: &[AnalysisRecord]) -> Vec<(&String, &crate::stats::rm_anova::RmAnova)> {
    records
        .iter()
        .filter_map(AnalysisRecord::get::<RmAnovaRecord>)
        .map(|RmAnovaRecord { metric, result }| (metric, result))
        .collect()
}

/// Table III of the handover paper: metric, df (GG), MSE, F, p (GG), stars.
fn table3(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows = rm_rows(records);
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| r.0))
        .text("df_gg", rows.iter().map(|r| format!("({:.2}, {:.2})", r.1.df1_gg, r.1.df2_gg)))
        .float("df1_gg", rows.iter().map(|r| r.1.df1_gg))
        .float("df2_gg", rows.iter().map(|r| r.1.df2_gg))
        .float("mse", rows.iter().map(|r| r.1.mse))
        .float("F", rows.iter().map(|r| r.1.f))
        .float("p", rows.iter().map(|r| r.1.p_gg))
        .text("sig", rows.iter().map(|r| apa::sig(r.1.p_gg)));
    build(b, rows.len())
}

fn rm_anova(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows = rm_rows(records);
    let col = |f: fn(&crate::stats::rm_anova::RmAnova) -> f64| rows.iter().map(move |r| f(r.1)).collect::<Vec<_>>();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| r.0))
        .float("F", col(|a| a.f))
        .float("df1", col(|a| a.df1))
        .float("df2", col(|a| a.df2))
        .float("p", col(|a| a.p))
        .float("mse", col(|a| a.mse))
        .float("mauchly_w", col(|a| a.mauchly_w))
        .float("mauchly_p", col(|a| a.mauchly_p))
        .float("eps_gg", col(|a| a.eps_gg))
        .float("eps_hf", col(|a| a.eps_hf))
        .float("df1_gg", col(|a| a.df1_gg))
        .float("df2_gg", col(|a| a.df2_gg))
        .float("p_gg", col(|a| a.p_gg))
        .float("p_hf", col(|a| a.p_hf))
        .float("partial_eta_sq", col(|a| a.partial_eta_sq))
        .float("generalized_eta_sq", col(|a| a.generalized_eta_sq));
    build(b, rows.len())
}

fn tukey(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(AnalysisRecord::get::<TukeyRecord>)
        .map(|TukeyRecord { metric, a, b, diff, se, df, q, p_adj, ci_low, ci_high, .. }| {
            (metric, a, b, [*diff, *se, *df, *q, *p_adj, *ci_low, *ci_high])
        })
        .collect();
    let mut b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| r.0))
        .text("a", rows.iter().map(|r| r.1))
        .text("b", rows.iter().map(|r| r.2));
    for (i, name) in ["diff", "se", "df", "q", "p_adj", "ci_low", "ci_high"].iter().enumerate() {
        b = b.float(name, rows.iter().map(|r| r.3[i]));
    }
    let b = b.text("sig", rows.iter().map(|r| apa::sig(r.3[4])));
    build(b, rows.len())
}

fn ttests(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(|r| {
            let welch = r.get::<WelchTRecord>().map(|t| (WelchTRecord::KIND.name, t.fields()));
            welch.or_else(|| r.get::<StudentTRecord>().map(|t| (StudentTRecord::KIND.name, t.fields())))
        })
        .map(|(test, (metric, a, b, result))| (test, metric, a, b, result))
        .collect();
    let b = FrameBuilder::new()
        .text("test", rows.iter().map(|r| r.0))
        .text("metric", rows.iter().map(|r| r.1))
        .text("a", rows.iter().map(|r| r.2))
        .text("b", rows.iter().map(|r| r.3))
        .float("t", rows.iter().map(|r| r.4.t))
        .float("df", rows.iter().map(|r| r.4.df))
        .float("p", rows.iter().map(|r| r.4.p))
        .float("ci_low", rows.iter().map(|r| r.4.ci_low))
        .float("ci_high", rows.iter().map(|r| r.4.ci_high))
        .float("mean_a", rows.iter().map(|r| r.4.mean_a))
        .float("mean_b", rows.iter().map(|r| r.4.mean_b))
        .float("sd_a", rows.iter().map(|r| r.4.sd_a))
        .float("sd_b", rows.iter().map(|r| r.4.sd_b))
        .float("hedges_g", rows.iter().map(|r| r.4.hedges_g))
        .text("apa", rows.iter().map(|r| apa::apa_t(r.4.t, r.4.df, r.4.p)));
    build(b, rows.len())
}

fn anova(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(|r| {
            if let Some(AnovaRecord { metric, result }) = r.get() {
                Some((ANOVA.name, metric, [result.f, result.df1, result.df2, result.p]))
            } else if let Some(WelchAnovaRecord { metric, result }) = r.get() {
                Some((WELCH_ANOVA.name, metric, [result.f, result.df1, result.df2, result.p]))
            } else {
                None
            }
        })
        .collect();
    let b = FrameBuilder::new()
        .text("test", rows.iter().map(|r| r.0))
        .text("metric", rows.iter().map(|r| r.1))
        .float("F", rows.iter().map(|r| r.2[0]))
        .float("df1", rows.iter().map(|r| r.2[1]))
        .float("df2", rows.iter().map(|r| r.2[2]))
        .float("p", rows.iter().map(|r| r.2[3]))
        .text("apa", rows.iter().map(|r| apa::apa_f(r.2[0], r.2[1], r.2[2], r.2[3])));
    build(b, rows.len())
}

/// Pairwise correlations: the requested pairs (Pearson and Spearman) and the
/// upper triangle of the metrics' correlation matrix.
fn correlations(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    // method, x, y, r, p, n, adjusted p (the matrix's pairs, when adjusted)
    type Row = (String, String, String, f64, f64, usize, Option<f64>);
    let mut rows: Vec<Row> = Vec::new();
    for r in records {
        if let Some(PearsonRecord { x, y, result }) = r.get() {
            rows.push(("pearson".into(), x.clone(), y.clone(), result.r, result.p, result.n, None))
        } else if let Some(SpearmanRecord { x, y, result }) = r.get() {
            rows.push(("spearman".into(), x.clone(), y.clone(), result.rho, result.p, result.n, None))
        } else if let Some(RmCorrRecord { x, y, result }) = r.get() {
            rows.push(("rm_corr".into(), x.clone(), y.clone(), result.r, result.p, result.n, None))
        } else if let Some(MatrixRecord { variables, r, p, n, p_adjusted, .. }) = r.get() {
            for i in 0..variables.len() {
                for j in i + 1..variables.len() {
                    rows.push((
                        "pearson_matrix".into(),
                        variables[i].clone(),
                        variables[j].clone(),
                        r[i][j],
                        p[i][j],
                        *n,
                        p_adjusted.as_ref().map(|q| q[i][j]),
                    ));
                }
            }
        }
    }
    let b = FrameBuilder::new()
        .text("method", rows.iter().map(|r| &r.0))
        .text("x", rows.iter().map(|r| &r.1))
        .text("y", rows.iter().map(|r| &r.2))
        .float("r", rows.iter().map(|r| r.3))
        .float("p", rows.iter().map(|r| r.4))
        .int("n", rows.iter().map(|r| r.5 as i64))
        .text("stars", rows.iter().map(|r| apa::stars(r.4)));
    // the adjusted p of the matrix's pairs, when the analysis adjusted them
    let b = if rows.iter().any(|r| r.6.is_some()) {
        b.float("p_adjusted", rows.iter().map(|r| r.6.unwrap_or(f64::NAN)))
    } else {
        b
    };
    build(b, rows.len())
}

fn reliability(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(AnalysisRecord::get::<CronbachAlphaRecord>)
        .map(|CronbachAlphaRecord { items, result, .. }| (items.join(";"), result))
        .collect();
    let b = FrameBuilder::new()
        .text("items", rows.iter().map(|r| &r.0))
        .float("alpha", rows.iter().map(|r| r.1.alpha))
        .float("alpha_std", rows.iter().map(|r| r.1.alpha_std))
        .int("k", rows.iter().map(|r| r.1.k as i64))
        .int("n", rows.iter().map(|r| r.1.n as i64))
        .float("ci_low", rows.iter().map(|r| r.1.ci_low))
        .float("ci_high", rows.iter().map(|r| r.1.ci_high));
    build(b, rows.len())
}

/// Interaction-pattern counts: one row per level × pattern.
fn interaction_patterns(records: &[AnalysisRecord], factor: &str) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(AnalysisRecord::get::<PatternRecord>)
        .map(|r| (&r.level, &r.pattern, r.count))
        .collect();
    let b = FrameBuilder::new()
        .text(factor, rows.iter().map(|r| r.0))
        .text("pattern", rows.iter().map(|r| r.1))
        .int("count", rows.iter().map(|r| r.2 as i64));
    build(b, rows.len())
}
