//! Interaction-pattern counts: how often each observable event occurred at
//! each level (the handover paper's tables V and VIII).

use std::collections::BTreeSet;

use super::AnalysisRecord;
use crate::analysis::error::AnalysisResult;
use crate::data::Table;

/// Counts the events of `table`'s `events` column (`;`-separated names per
/// row; empty for none) per level of `factor`, for `levels` in that order.
/// Every pattern seen at any level is listed at every level (zero counts
/// included), patterns in alphabetical order.
pub fn count_events(
    table: &Table,
    factor: &str,
    events: &str,
    levels: &[String],
) -> AnalysisResult<Vec<AnalysisRecord>> {
    let factor_cells = table.text_column(factor)?;
    let event_cells = table.optional_text_column(events)?;
    let mut counts = vec![std::collections::BTreeMap::<String, usize>::new(); levels.len()];
    let mut patterns = BTreeSet::new();
    for (level, cell) in factor_cells.iter().zip(&event_cells) {
        let (Some(l), Some(cell)) = (levels.iter().position(|x| x == level), cell) else { continue };
        for pattern in cell.split(';').map(str::trim).filter(|p| !p.is_empty()) {
            *counts[l].entry(pattern.to_string()).or_default() += 1;
            patterns.insert(pattern.to_string());
        }
    }
    let mut records = Vec::with_capacity(levels.len() * patterns.len());
    for (l, level) in levels.iter().enumerate() {
        for pattern in &patterns {
            records.push(AnalysisRecord::from(crate::analysis::kinds::describe::PatternRecord {
                level: level.clone(),
                pattern: pattern.clone(),
                count: counts[l].get(pattern).copied().unwrap_or(0),
            }));
        }
    }
    Ok(records)
}
