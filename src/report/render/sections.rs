//! The content of the report: run information, notes, the paper-style
//! tables of each family of test kinds (as the kinds tabulate themselves,
//! [`crate::analysis::kinds::SECTIONS`]), the figures with their captions and
//! the folder's files. Record kinds this version does not know are shown as
//! generic tables, so every record of `results.json` appears.

use serde_json::Value;

use super::document::{Align, Block, Document};
use super::figures::FigureSet;
use super::labels::{self, Measures};
use super::results::Results;
use crate::analysis::kinds;
use crate::analysis::kinds::table::{stat, KindTable, TableContext};

/// Builds the report of `results` with its `figures` and the folder's
/// `files` (`(relative path, description)`), the metrics labelled by
/// `measures` (the run's model's).
pub fn build(results: &Results, figures: &FigureSet, files: &[(String, String)], measures: Measures) -> Document {
    let mut doc = Document { title: title(results), blocks: Vec::new() };
    let mut b = Builder { doc: &mut doc, tables: 0, measures };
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
    measures: Measures,
}

impl Builder<'_> {
    /// Appends `table`, numbered.
    fn table(&mut self, mut table: KindTable) {
        self.tables += 1;
        table.caption = format!("Table {}. {}", self.tables, table.caption);
        self.doc.table(table);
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
    if results.is_factorial() {
        row("Design", "factorial (every combination of the factors' levels)".to_string());
        for f in &results.factors {
            let role = if f.within { "within participants" } else { "between participants" };
            row("Factor", format!("{} ({role}): {}", f.name, f.levels.join(", ")));
        }
    } else {
        row("Design", design.to_string());
        row("Factor", format!("{} (column {})", labels::prettify(&results.factor), results.factor));
        row("Levels analysed", results.levels.join(", "));
    }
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
    if !run.extends.is_empty() {
        row("Study file extends", run.extends.join(", then "));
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
    b.table(KindTable::new(&[], "Run information.", &["Item", "Value"], &[Align::Left, Align::Left], rows, ""));
    if !results.metrics.is_empty() {
        let measures = b.measures;
        let rows = results
            .metrics
            .iter()
            .map(|m| {
                let l = measures.measure(m);
                let unit = l.unit_long();
                vec![l.short.clone(), m.clone(), if unit.is_empty() { "—".into() } else { unit }]
            })
            .collect();
        b.table(KindTable::new(&[], "Metrics analysed.", &["Metric", "Column", "Unit or scale"], &[], rows, ""));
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
// Result tables

/// The results: the summary paragraph, then each family's section
/// ([`kinds::SECTIONS`], tables numbered in order), then records of kinds
/// this version does not know (or cannot read in their type) as generic
/// tables.
fn results_section(b: &mut Builder, results: &Results) {
    b.doc.heading(2, "Results");
    summary(b, results);
    let records = results.typed_records();
    let pattern = |c: &str| labels::pattern(c);
    let measures = b.measures;
    let metric_name = move |m: &str| measures.measure(m).short;
    let ctx = TableContext {
        factor: &results.factor,
        within: results.is_within(),
        levels: &results.levels,
        metric: &metric_name,
        pattern: &pattern,
    };
    for tabulate in kinds::SECTIONS {
        let Some(section) = tabulate(&records, &ctx) else { continue };
        b.doc.heading(3, section.heading);
        for t in section.tables {
            b.table(t);
        }
    }

    // records of kinds this version does not know, and records of a known
    // kind that do not parse as its record type (another version's), which
    // their family's tables, reading the typed record, leave out
    let unread = |t: &str| records.iter().any(|r| r.test == t && r.kind.is_some() && r.typed.is_none());
    let others: Vec<String> =
        results.tests_present().into_iter().filter(|t| kinds::kind(t).is_none() || unread(t)).collect();
    if !others.is_empty() {
        b.doc.heading(3, "Other results");
        for kind in others {
            generic_table(b, results, &kind);
        }
    }
}

/// One paragraph naming the metrics whose omnibus test has p < .05 (each
/// with its kind's APA string).
fn summary(b: &mut Builder, results: &Results) {
    let mut significant = Vec::new();
    let mut tested = 0;
    for record in results.typed_records() {
        let Some(s) = record.summary().filter(|s| s.kind.omnibus) else { continue };
        tested += 1;
        if s.p < 0.05 {
            let name = b.measures.measure(record.text("metric")).short;
            significant.push(format!("{name} ({})", s.apa().unwrap_or_default()));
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
    b.table(KindTable::new(&[kind], format!("Records of kind {kind}."), &header, &[], rows, ""));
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
