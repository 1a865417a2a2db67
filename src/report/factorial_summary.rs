//! The terminal summary of a factorial analysis: per metric the ANOVA in APA
//! layout (Greenhouse–Geisser df and p for effects with a within part), then
//! the post-hoc contrasts with p < .05 and the notes.

use super::summary::{p_short, TextTable};
use crate::analysis::kinds::factorial::{EmmeansContrastRecord, FactorialAnovaRecord};
use crate::analysis::kinds::table::df_cell;
use crate::analysis::{AnalysisOutput, AnalysisRecord};
use crate::data::factorial::Role;
use crate::stats::apa;

/// The summary of the factorial `output` as text.
pub fn summary(output: &AnalysisOutput) -> String {
    let factors: Vec<String> = output
        .factors
        .iter()
        .map(|f| {
            let role = if f.role == Role::Within { "within" } else { "between" };
            format!("{} ({role}: {})", f.name, f.levels.join(", "))
        })
        .collect();
    let mut text = format!(
        "Factorial ANOVA, n = {} participants, factors: {}\n\
         df and p of effects with a within part are Greenhouse–Geisser corrected\n",
        output.n_subjects,
        factors.join(" × ")
    );
    for metric in &output.metrics {
        text.push_str(&format!("\n{metric}\n"));
        let mut t = TextTable::new(&["Effect", "df", "MSE", "F", "η²G", "p", "Sig."]);
        for r in &output.analyses {
            let Some(FactorialAnovaRecord { metric: m, result }) = r.get() else { continue };
            if m != metric {
                continue;
            }
            let (df1, df2, p) = match &result.within {
                Some(w) => (w.df1_gg, w.df2_gg, w.p_gg),
                None => (result.df1, result.df2, result.p),
            };
            t.push(vec![
                result.effect.clone(),
                format!("({}, {})", df_cell(df1), df_cell(df2)),
                apa::fmt_fixed(result.mse, if result.mse.abs() < 1.0 { 4 } else { 2 }),
                apa::fmt_fixed(result.f, 2),
                apa::fmt_fixed(result.generalized_eta_sq, 3),
                p_short(p),
                apa::sig(p).to_string(),
            ]);
        }
        text.push_str(&t.render());
        let significant: Vec<String> = output
            .analyses
            .iter()
            .filter_map(AnalysisRecord::get::<EmmeansContrastRecord>)
            .filter(|EmmeansContrastRecord { metric: m, result: c }| m == metric && c.p_adj < 0.05)
            .map(|EmmeansContrastRecord { result: c, .. }| {
                let by: Vec<String> = c.by.0.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                let within = if by.is_empty() { String::new() } else { format!(" at {}", by.join(", ")) };
                format!(
                    "  {}: {} − {}{within} = {}, {}",
                    c.effect,
                    c.a,
                    c.b,
                    apa::fmt_fixed(c.estimate, 3),
                    apa::apa_t(c.t, c.df, c.p_adj).replacen("p ", &format!("p({}) ", c.adjust), 1)
                )
            })
            .collect();
        if let Some(EmmeansContrastRecord { result, .. }) = output
            .analyses
            .iter()
            .filter_map(AnalysisRecord::get::<EmmeansContrastRecord>)
            .find(|c| c.metric == *metric)
        {
            let adjusted = match &result.adjusted_for {
                Some(at) => format!(
                    " of the means adjusted to {}",
                    at.0.iter().map(|(c, x)| format!("{c} = {}", apa::fmt_fixed(*x, 2))).collect::<Vec<_>>().join(", ")
                ),
                None => String::new(),
            };
            text.push_str(&format!(
                "Pairwise contrasts{adjusted} ({} model, {}-adjusted) with p < .05:{}\n",
                result.model,
                result.adjust,
                if significant.is_empty() { " none" } else { "" }
            ));
            for line in significant {
                text.push_str(&line);
                text.push('\n');
            }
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
