//! The content of the report: run information, notes, one paper-style table
//! per kind of analysis record in `results.json`, the figures with their
//! captions and the folder's files. Record kinds this version does not know
//! are shown as generic tables, so every record of `results.json` appears.

use std::collections::{HashMap, HashSet};

use serde_json::Value;

use super::document::{Align, Block, Document, TableBlock};
use super::figures::FigureSet;
use super::labels;
use super::results::{num, text, Results};
use crate::stats::apa::{apa_f, apa_p, apa_t, fmt_fixed, sig, stars};

/// Record kinds that have their own table; any other kind is shown in
/// "Other results".
pub const KNOWN_TESTS: [&str; 12] = [
    "rm_anova",
    "tukey",
    "welch_t",
    "student_t",
    "anova",
    "welch_anova",
    "descriptives",
    "pearson",
    "spearman",
    "correlation_matrix",
    "cronbach_alpha",
    "interaction_pattern",
];

/// Builds the report of `results` with its `figures` and the folder's
/// `files` (`(relative path, description)`).
pub fn build(results: &Results, figures: &FigureSet, files: &[(String, String)]) -> Document {
    let mut doc = Document { title: title(results), blocks: Vec::new() };
    let mut b = Builder { doc: &mut doc, tables: 0 };
    b.doc.heading(1, b.doc.title.clone());
    run_section(&mut b, results);
    notes_section(&mut b, results);
    results_section(&mut b, results);
    figures_section(&mut b, figures);
    if !files.is_empty() {
        b.doc.heading(2, "Files");
        b.doc.paragraph("The folder holds the data and results this report was rendered from; the command study report renders it again from them.");
        b.doc.blocks.push(Block::Files(files.to_vec()));
    }
    doc
}

struct Builder<'d> {
    doc: &'d mut Document,
    tables: usize,
}

impl Builder<'_> {
    /// Appends a numbered table.
    fn table(
        &mut self,
        tests: &[&str],
        caption: &str,
        header: &[&str],
        align: &[Align],
        rows: Vec<Vec<String>>,
        note: &str,
    ) {
        self.tables += 1;
        self.doc.table(TableBlock {
            tests: tests.iter().map(|t| t.to_string()).collect(),
            caption: format!("Table {}. {caption}", self.tables),
            header: header.iter().map(|h| h.to_string()).collect(),
            align: align.to_vec(),
            rows,
            note: note.to_string(),
        });
    }
}

/// "Simulated handover study" or "Analysis of data.csv".
fn title(results: &Results) -> String {
    match (&results.run.model, &results.run.input) {
        (Some(model), _) => format!("Report: simulated {model} study"),
        (None, Some(input)) => {
            let name = std::path::Path::new(input).file_name().map(|n| n.to_string_lossy().into_owned());
            format!("Report: analysis of {}", name.unwrap_or_else(|| input.clone()))
        }
        (None, None) => "Report".to_string(),
    }
}

fn run_section(b: &mut Builder, results: &Results) {
    let run = &results.run;
    b.doc.heading(2, "Run");
    let design = if results.is_within() {
        "within participants (every participant at every level)"
    } else {
        "between participants (each participant at one level)"
    };
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut row = |k: &str, v: String| rows.push(vec![k.to_string(), v]);
    if let Some(c) = &run.command {
        row("Command", format!("study {c} {}", run.input.clone().unwrap_or_default()).trim_end().to_string());
    }
    if let Some(m) = &run.model {
        row("Model", m.clone());
    }
    row("Design", design.to_string());
    row("Factor", format!("{} (column {})", labels::prettify(&results.factor), results.factor));
    row("Levels analysed", results.levels.join(", "));
    let extra = results.extra_levels();
    if !extra.is_empty() {
        row("Levels described only", extra.join(", "));
    }
    row("Participant column", results.subject.clone());
    if let Some(n) = results.n_subjects {
        row("Participants analysed (n)", n.to_string());
    }
    if let Some(n) = run.n {
        row("Participants simulated", n.to_string());
    }
    if let Some(s) = run.seed {
        row("Seed", s.to_string());
    }
    if let Some(h) = &run.study_sha256 {
        row("Study file SHA-256", h.clone());
    }
    if let Some(v) = &run.version {
        row("study version", v.clone());
    }
    if let Some(t) = &results.table {
        row("Analysed table", t.clone());
    }
    b.table(&[], "Run information.", &["Item", "Value"], &[Align::Left, Align::Left], rows, "");
    if !results.metrics.is_empty() {
        let rows = results
            .metrics
            .iter()
            .map(|m| {
                let l = labels::measure(m);
                let unit = l.unit_long();
                vec![l.short.clone(), m.clone(), if unit.is_empty() { "—".into() } else { unit }]
            })
            .collect();
        b.table(&[], "Metrics analysed.", &["Metric", "Column", "Unit or scale"], &[], rows, "");
    }
}

fn notes_section(b: &mut Builder, results: &Results) {
    b.doc.heading(2, "Notes");
    if results.notes.is_empty() {
        b.doc.paragraph("results.json records no notes for this run.");
    } else {
        b.doc.paragraph("What a reader must know about this run (from results.json):");
        b.doc.blocks.push(Block::List(results.notes.clone()));
    }
}

// ---------------------------------------------------------------------------
// Number formatting

/// A statistic with two decimals, or three significant digits below 1
/// (so that small mean squares do not print as 0.00).
pub fn stat(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        return "NA".into();
    }
    if a == 0.0 || a >= 0.995 {
        return fmt_fixed(x, 2);
    }
    let decimals = ((-a.log10()).floor() as i64 + 3).clamp(2, 8) as usize;
    fmt_fixed(x, decimals)
}

/// Decimals that give `reference` about three significant digits (at least
/// two decimals), so a row's estimate, bounds and spread print alike.
fn decimals(reference: f64) -> usize {
    let a = reference.abs();
    if !a.is_finite() || a == 0.0 || a >= 0.995 {
        2
    } else {
        ((-a.log10()).floor() as i64 + 3).clamp(2, 8) as usize
    }
}

/// `x` with [`decimals`] of `reference`.
fn at(x: f64, reference: f64) -> String {
    fmt_fixed(x, decimals(reference))
}

/// p without the "p": ".165", "< .001", "> .999".
pub fn p_cell(p: f64) -> String {
    let s = apa_p(p);
    s.strip_prefix("p = ").map(str::to_string).unwrap_or_else(|| s.trim_start_matches("p ").to_string())
}

/// Degrees of freedom: whole numbers without decimals, others with two.
pub fn df_cell(df: f64) -> String {
    if df.is_finite() && (df - df.round()).abs() < 1e-8 {
        fmt_fixed(df, 0)
    } else {
        fmt_fixed(df, 2)
    }
}

/// A count: a whole number, or "NA".
fn count(x: f64) -> String {
    if x.is_finite() {
        fmt_fixed(x, 0)
    } else {
        "NA".into()
    }
}

/// "[lo, hi]".
fn ci(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", stat(lo), stat(hi))
}

/// The label of a metric for table rows.
fn metric_name(m: &str) -> String {
    labels::measure(m).short
}

/// The confidence level of the records of `test` as a percentage ("95 %").
fn conf(results: &Results, test: &str) -> String {
    let c = results.records(test).map(|r| num(r, "conf_level")).find(|c| c.is_finite()).unwrap_or(0.95);
    format!("{} %", fmt_fixed(100.0 * c, if (100.0 * c).fract() == 0.0 { 0 } else { 1 }))
}

// ---------------------------------------------------------------------------
// Result tables

fn results_section(b: &mut Builder, results: &Results) {
    b.doc.heading(2, "Results");
    summary(b, results);
    let has = |t: &str| results.records(t).next().is_some();
    let r = Align::Right;
    let l = Align::Left;

    if has("rm_anova") {
        b.doc.heading(3, "Repeated-measures ANOVA");
        let recs: Vec<&Value> = results.records("rm_anova").collect();
        let rows = recs
            .iter()
            .map(|x| {
                vec![
                    metric_name(text(x, "metric")),
                    format!("({}, {})", fmt_fixed(num(x, "df1_gg"), 2), fmt_fixed(num(x, "df2_gg"), 2)),
                    stat(num(x, "mse")),
                    fmt_fixed(num(x, "F"), 2),
                    p_cell(num(x, "p_gg")),
                    sig(num(x, "p_gg")).into(),
                ]
            })
            .collect();
        let n = recs
            .first()
            .map(|x| num(x, "n"))
            .filter(|n| n.is_finite())
            .map(|n| format!(", n = {n}"))
            .unwrap_or_default();
        b.table(
            &["rm_anova"],
            &format!("Repeated-measures ANOVA of each metric with {} as the within factor{n} (layout of table III).", results.factor),
            &["Metric", "df (GG)", "MSE", "F", "p", "Sig."],
            &[l, r, r, r, r, l],
            rows,
            "df (GG): Greenhouse–Geisser corrected degrees of freedom; p is the corrected p. MSE: mean square of the error term. Sig.: * p < .05, ** p < .01, *** p < .001, ns not significant.",
        );
        let rows = recs
            .iter()
            .map(|x| {
                vec![
                    metric_name(text(x, "metric")),
                    apa_f(num(x, "F"), num(x, "df1"), num(x, "df2"), num(x, "p")),
                    stat(num(x, "mauchly_w")),
                    p_cell(num(x, "mauchly_p")),
                    stat(num(x, "eps_gg")),
                    stat(num(x, "eps_hf")),
                    p_cell(num(x, "p_gg")),
                    p_cell(num(x, "p_hf")),
                    stat(num(x, "partial_eta_sq")),
                    stat(num(x, "generalized_eta_sq")),
                ]
            })
            .collect();
        b.table(
            &["rm_anova"],
            "Sphericity, corrections and effect sizes of the repeated-measures ANOVAs.",
            &["Metric", "Uncorrected test", "Mauchly W", "p (Mauchly)", "ε (GG)", "ε (HF)", "p (GG)", "p (HF)", "η²p", "η²G"],
            &[l, l, r, r, r, r, r, r, r, r],
            rows,
            "Mauchly's test of sphericity; where it rejects (p < .05), read the Greenhouse–Geisser (GG) or Huynh–Feldt (HF) corrected p. η²p: partial eta squared; η²G: generalised eta squared.",
        );
    }

    if has("anova") || has("welch_anova") {
        b.doc.heading(3, "One-way ANOVA");
        let rows = results
            .analyses
            .iter()
            .filter_map(|x| {
                let kind = match text(x, "test") {
                    "anova" => "Fisher",
                    "welch_anova" => "Welch",
                    _ => return None,
                };
                let (f, df1, df2, p) = (num(x, "F"), num(x, "df1"), num(x, "df2"), num(x, "p"));
                Some(vec![
                    metric_name(text(x, "metric")),
                    kind.to_string(),
                    fmt_fixed(f, 2),
                    df_cell(df1),
                    df_cell(df2),
                    p_cell(p),
                    stat(num(x, "eta_sq")),
                    stat(num(x, "omega_sq")),
                    apa_f(f, df1, df2, p),
                ])
            })
            .collect();
        b.table(
            &["anova", "welch_anova"],
            &format!("One-way ANOVA of each metric across the levels of {}.", results.factor),
            &["Metric", "Test", "F", "df1", "df2", "p", "η²", "ω²", "APA"],
            &[l, l, r, r, r, r, r, r, l],
            rows,
            "Fisher: classical one-way ANOVA; Welch: Welch's ANOVA for unequal variances (no η², ω²: NA).",
        );
    }

    if has("welch_t") || has("student_t") {
        b.doc.heading(3, "t-tests");
        let rows = results
            .analyses
            .iter()
            .filter_map(|x| {
                let kind = match text(x, "test") {
                    "welch_t" => "Welch",
                    "student_t" => "Student",
                    _ => return None,
                };
                let r = num(x, "sd_a").min(num(x, "sd_b"));
                Some(vec![
                    metric_name(text(x, "metric")),
                    kind.to_string(),
                    format!("{} vs {}", text(x, "a"), text(x, "b")),
                    format!("{} ({})", at(num(x, "mean_a"), r), at(num(x, "sd_a"), r)),
                    format!("{} ({})", at(num(x, "mean_b"), r), at(num(x, "sd_b"), r)),
                    format!("{} [{}, {}]", at(num(x, "diff"), r), at(num(x, "ci_low"), r), at(num(x, "ci_high"), r)),
                    fmt_fixed(num(x, "t"), 2),
                    df_cell(num(x, "df")),
                    p_cell(num(x, "p")),
                    stat(num(x, "hedges_g")),
                    apa_t(num(x, "t"), num(x, "df"), num(x, "p")),
                ])
            })
            .collect();
        let c = conf(results, "welch_t");
        b.table(
            &["welch_t", "student_t"],
            &format!("Two-sample t-tests of each metric between the levels of {} (two-sided).", results.factor),
            &["Metric", "Test", "Comparison", "M (SD), first", "M (SD), second", &format!("Difference [{c} CI]"), "t", "df", "p", "Hedges' g", "APA"],
            &[l, l, l, r, r, r, r, r, r, r, l],
            rows,
            "Welch: unequal variances (Welch–Satterthwaite df); Student: pooled variance. Difference: first minus second level.",
        );
    }

    if has("tukey") {
        b.doc.heading(3, "Tukey-adjusted pairwise comparisons");
        let rows = results
            .records("tukey")
            .map(|x| {
                let se = num(x, "se");
                vec![
                    metric_name(text(x, "metric")),
                    format!("{} − {}", text(x, "a"), text(x, "b")),
                    at(num(x, "diff"), se),
                    at(se, se),
                    df_cell(num(x, "df")),
                    fmt_fixed(num(x, "q"), 2),
                    p_cell(num(x, "p_adj")),
                    format!("[{}, {}]", at(num(x, "ci_low"), se), at(num(x, "ci_high"), se)),
                    sig(num(x, "p_adj")).into(),
                ]
            })
            .collect();
        let within = results.is_within();
        b.table(
            &["tukey"],
            "Tukey-adjusted pairwise comparisons of the levels.",
            &["Metric", "Comparison", "Difference", "SE", "df", "q", "p (Tukey)", "95 % CI", "Sig."],
            &[l, l, r, r, r, r, r, r, l],
            rows,
            if within {
                "Within design: on the repeated-measures error term (as emmeans with model = \"univariate\"); q: studentized range statistic."
            } else {
                "Between design: Tukey HSD (Tukey–Kramer for unequal n); q: studentized range statistic."
            },
        );
    }

    if has("pearson") || has("spearman") {
        b.doc.heading(3, "Correlations");
        let mut rows = Vec::new();
        for x in results.records("pearson") {
            let (vx, vy) = (text(x, "x"), text(x, "y"));
            let s = results.records("spearman").find(|s| text(s, "x") == vx && text(s, "y") == vy);
            rows.push(vec![
                metric_name(vx),
                metric_name(vy),
                count(num(x, "n")),
                fmt_fixed(num(x, "r"), 3),
                ci(num(x, "ci_low"), num(x, "ci_high")),
                p_cell(num(x, "p")),
                s.map(|s| fmt_fixed(num(s, "rho"), 3)).unwrap_or_else(|| "—".into()),
                s.map(|s| p_cell(num(s, "p"))).unwrap_or_else(|| "—".into()),
            ]);
        }
        for s in results.records("spearman") {
            let (vx, vy) = (text(s, "x"), text(s, "y"));
            if results.records("pearson").any(|x| text(x, "x") == vx && text(x, "y") == vy) {
                continue;
            }
            rows.push(vec![
                metric_name(vx),
                metric_name(vy),
                count(num(s, "n")),
                "—".into(),
                "—".into(),
                "—".into(),
                fmt_fixed(num(s, "rho"), 3),
                p_cell(num(s, "p")),
            ]);
        }
        let over = if results.is_within() { " over participant × level rows" } else { "" };
        b.table(
            &["pearson", "spearman"],
            &format!("Correlations of the requested pairs{over}."),
            &["X", "Y", "n", "Pearson r", "95 % CI", "p", "Spearman ρ", "p (ρ)"],
            &[l, l, r, r, r, r, r, r],
            rows,
            "Pearson's r with its Fisher-z confidence interval; Spearman's rank correlation ρ. Two-sided p.",
        );
    }

    if has("correlation_matrix") {
        b.doc.heading(3, "Correlation matrix");
        for x in results.records("correlation_matrix") {
            let vars: Vec<String> = x
                .get("variables")
                .and_then(Value::as_array)
                .map(|v| v.iter().filter_map(|s| s.as_str().map(str::to_string)).collect())
                .unwrap_or_default();
            let cell = |key: &str, i: usize, j: usize| {
                x.get(key).and_then(|m| m.get(i)).and_then(|row| row.get(j)).and_then(Value::as_f64).unwrap_or(f64::NAN)
            };
            let mut header: Vec<String> = vec!["Metric".into()];
            header.extend((1..=vars.len()).map(|k| k.to_string()));
            let rows = (0..vars.len())
                .map(|i| {
                    let mut row = vec![format!("{}. {}", i + 1, metric_name(&vars[i]))];
                    for j in 0..vars.len() {
                        row.push(match j.cmp(&i) {
                            std::cmp::Ordering::Less => {
                                format!("{}{}", fmt_fixed(cell("r", i, j), 2), stars(cell("p", i, j)))
                            }
                            std::cmp::Ordering::Equal => "—".into(),
                            std::cmp::Ordering::Greater => String::new(),
                        });
                    }
                    row
                })
                .collect();
            let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
            let mut align = vec![l];
            align.extend(std::iter::repeat_n(r, vars.len()));
            let n = num(x, "n");
            b.table(
                &["correlation_matrix"],
                &format!("Pearson correlation matrix of the metrics (n = {}), lower triangle.", count(n)),
                &header_refs,
                &align,
                rows,
                "Column numbers refer to the numbered rows. * p < .05, ** p < .01, *** p < .001 (two-sided, not adjusted for multiple comparisons).",
            );
        }
    }

    if has("cronbach_alpha") {
        b.doc.heading(3, "Reliability");
        let recs: Vec<&Value> = results.records("cronbach_alpha").collect();
        let items_of = |x: &Value| -> Vec<String> {
            x.get("items")
                .and_then(Value::as_array)
                .map(|v| v.iter().filter_map(|s| s.as_str().map(str::to_string)).collect())
                .unwrap_or_default()
        };
        let rows = recs
            .iter()
            .map(|x| {
                vec![
                    items_of(x).join(", "),
                    count(num(x, "k")),
                    count(num(x, "n")),
                    fmt_fixed(num(x, "alpha"), 3),
                    fmt_fixed(num(x, "alpha_std"), 3),
                    ci(num(x, "ci_low"), num(x, "ci_high")),
                ]
            })
            .collect();
        b.table(
            &["cronbach_alpha"],
            "Internal consistency (Cronbach's α) of the questionnaire items.",
            &["Items", "k", "n", "α", "α (standardised)", "95 % CI (Feldt)"],
            &[l, r, r, r, r, r],
            rows,
            "",
        );
        for x in recs {
            let items = items_of(x);
            let list = |key: &str| -> Vec<f64> {
                x.get(key)
                    .and_then(Value::as_array)
                    .map(|v| v.iter().map(|n| n.as_f64().unwrap_or(f64::NAN)).collect())
                    .unwrap_or_default()
            };
            let (deleted, total) = (list("alpha_if_deleted"), list("item_total_corrected"));
            if deleted.is_empty() && total.is_empty() {
                continue;
            }
            let rows = items
                .iter()
                .enumerate()
                .map(|(i, it)| {
                    vec![
                        it.clone(),
                        total.get(i).map(|v| fmt_fixed(*v, 3)).unwrap_or_else(|| "NA".into()),
                        deleted.get(i).map(|v| fmt_fixed(*v, 3)).unwrap_or_else(|| "NA".into()),
                    ]
                })
                .collect();
            b.table(
                &["cronbach_alpha"],
                &format!("Item statistics of the scale {}.", items.join(", ")),
                &["Item", "Corrected item–total r", "α if item deleted"],
                &[l, r, r],
                rows,
                "",
            );
        }
    }

    if has("interaction_pattern") {
        b.doc.heading(3, "Interaction patterns");
        let recs: Vec<&Value> = results.records("interaction_pattern").collect();
        let mut levels: Vec<String> = results.levels.clone();
        let mut known: HashSet<String> = levels.iter().cloned().collect();
        let mut codes: Vec<&str> = Vec::new();
        let mut seen_codes: HashSet<&str> = HashSet::new();
        let mut counts: HashMap<(&str, &str), f64> = HashMap::new();
        for x in &recs {
            let (lv, code) = (text(x, "level"), text(x, "pattern"));
            if known.insert(lv.to_string()) {
                levels.push(lv.to_string());
            }
            if seen_codes.insert(code) {
                codes.push(code);
            }
            let count = counts.entry((code, lv)).or_insert(0.0);
            let n = num(x, "count");
            if n.is_finite() {
                *count += n;
            }
        }
        let rows = codes
            .iter()
            .map(|c| {
                let mut row = vec![labels::pattern(c)];
                for lv in &levels {
                    row.push(fmt_fixed(counts.get(&(*c, lv.as_str())).copied().unwrap_or(0.0), 0));
                }
                row
            })
            .collect();
        let mut header = vec!["Interaction pattern".to_string()];
        header.extend(levels.iter().cloned());
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut align = vec![l];
        align.extend(std::iter::repeat_n(r, levels.len()));
        b.table(
            &["interaction_pattern"],
            &format!("How often each interaction pattern occurred per level of {} (counts over all episodes; layout of tables V and VIII).", results.factor),
            &header_refs,
            &align,
            rows,
            "",
        );
    }

    if has("descriptives") {
        b.doc.heading(3, "Descriptive statistics");
        let c = conf(results, "descriptives");
        // grouped by metric (in order of first appearance), analysed levels
        // first, then levels that are only described
        let recs: Vec<&Value> = results.records("descriptives").collect();
        // maps, not searches: a report may hold thousands of levels
        let position: HashMap<&str, usize> = results.levels.iter().enumerate().map(|(i, l)| (l.as_str(), i)).collect();
        let mut metric_index: HashMap<&str, usize> = HashMap::new();
        let mut groups: Vec<Vec<&Value>> = Vec::new();
        for x in &recs {
            let i = *metric_index.entry(text(x, "metric")).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[i].push(x);
        }
        let rank = |x: &Value| position.get(text(x, "level")).copied().unwrap_or(usize::MAX);
        let mut ordered: Vec<&Value> = Vec::with_capacity(recs.len());
        for mut group in groups {
            group.sort_by_key(|x| rank(x));
            ordered.extend(group);
        }
        let rows = ordered
            .iter()
            .map(|x| {
                let sd = num(x, "sd");
                let r = if sd > 0.0 { sd } else { num(x, "mean") };
                let level = text(x, "level");
                let level =
                    if position.contains_key(level) { level.to_string() } else { format!("{level} (described only)") };
                vec![
                    metric_name(text(x, "metric")),
                    level,
                    count(num(x, "n")),
                    at(num(x, "mean"), r),
                    at(sd, r),
                    at(num(x, "se"), r),
                    at(num(x, "median"), r),
                    format!("[{}, {}]", at(num(x, "q1"), r), at(num(x, "q3"), r)),
                    format!("{} – {}", at(num(x, "min"), r), at(num(x, "max"), r)),
                    format!("[{}, {}]", at(num(x, "ci_low"), r), at(num(x, "ci_high"), r)),
                ]
            })
            .collect();
        b.table(
            &["descriptives"],
            &format!("Descriptive statistics of each metric per level of {}.", results.factor),
            &["Metric", "Level", "n", "M", "SD", "SE", "Mdn", "[Q1, Q3]", "Min – max", &format!("{c} CI of M")],
            &[l, l, r, r, r, r, r, r, r, r],
            rows,
            "Quartiles of type 7 (R's default); the CI of the mean is t-based.",
        );
    }

    let others: Vec<String> =
        results.tests_present().into_iter().filter(|t| !KNOWN_TESTS.contains(&t.as_str())).collect();
    if !others.is_empty() {
        b.doc.heading(3, "Other results");
        for kind in others {
            generic_table(b, results, &kind);
        }
    }
}

/// One paragraph naming the metrics whose omnibus test has p < .05.
fn summary(b: &mut Builder, results: &Results) {
    let mut significant = Vec::new();
    let mut tested = 0;
    for x in &results.analyses {
        let (metric, p, what) = match text(x, "test") {
            "rm_anova" => (
                text(x, "metric"),
                num(x, "p_gg"),
                apa_f(num(x, "F"), num(x, "df1_gg"), num(x, "df2_gg"), num(x, "p_gg")),
            ),
            "welch_t" => (text(x, "metric"), num(x, "p"), apa_t(num(x, "t"), num(x, "df"), num(x, "p"))),
            "anova" => (text(x, "metric"), num(x, "p"), apa_f(num(x, "F"), num(x, "df1"), num(x, "df2"), num(x, "p"))),
            _ => continue,
        };
        tested += 1;
        if p < 0.05 {
            significant.push(format!("{} ({what})", metric_name(metric)));
        }
    }
    if tested == 0 {
        return;
    }
    let test = if results.is_within() {
        "repeated-measures ANOVA, Greenhouse–Geisser corrected"
    } else if results.levels.len() == 2 {
        "Welch's t-test"
    } else {
        "one-way ANOVA"
    };
    let text = if significant.is_empty() {
        format!(
            "No metric differs between the levels of {} at p < .05 ({test}; {tested} {} tested).",
            results.factor,
            if tested == 1 { "metric" } else { "metrics" }
        )
    } else {
        format!(
            "{} of {tested} metrics differ between the levels of {} at p < .05 ({test}, not adjusted across metrics): {}.",
            significant.len(),
            results.factor,
            significant.join("; ")
        )
    };
    b.doc.paragraph(text);
}

/// A table of every field of the records of `kind`.
fn generic_table(b: &mut Builder, results: &Results, kind: &str) {
    let recs: Vec<&Value> = results.records(kind).collect();
    let mut keys: Vec<String> = Vec::new();
    for x in &recs {
        if let Some(o) = x.as_object() {
            for k in o.keys() {
                if k != "test" && !keys.contains(k) {
                    keys.push(k.clone());
                }
            }
        }
    }
    let rows = recs
        .iter()
        .map(|x| {
            keys.iter()
                .map(|k| match x.get(k) {
                    None | Some(Value::Null) => String::new(),
                    Some(Value::Number(n)) => n.as_f64().map(stat).unwrap_or_else(|| n.to_string()),
                    Some(Value::String(s)) => s.clone(),
                    Some(other) => other.to_string(),
                })
                .collect()
        })
        .collect();
    let header: Vec<&str> = keys.iter().map(String::as_str).collect();
    b.table(&[kind], &format!("Records of kind {kind}."), &header, &[], rows, "");
}

fn figures_section(b: &mut Builder, figures: &FigureSet) {
    b.doc.heading(2, "Figures");
    if figures.figures.is_empty() {
        b.doc.paragraph("No figure could be drawn from this folder's files.");
    }
    for (i, f) in figures.figures.iter().enumerate() {
        b.doc.blocks.push(Block::Figure {
            number: i + 1,
            file: f.file.clone(),
            title: f.title.clone(),
            caption: f.caption.clone(),
            width: f.width,
            height: f.height,
        });
    }
    if !figures.skipped.is_empty() {
        b.doc.heading(3, "Figures not drawn");
        b.doc.blocks.push(Block::List(figures.skipped.clone()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_cells() {
        assert_eq!(stat(33081.371), "33081.37");
        assert_eq!(stat(0.0312), "0.0312");
        assert_eq!(stat(0.5), "0.500");
        assert_eq!(stat(-1.234), "\u{2212}1.23");
        assert_eq!(stat(f64::NAN), "NA");
        assert_eq!(p_cell(0.1654), ".165");
        assert_eq!(p_cell(0.0001), "< .001");
        assert_eq!(p_cell(0.99999), "> .999");
        assert_eq!(df_cell(42.0), "42");
        assert_eq!(df_cell(37.0037), "37.00");
    }
}
