//! `study validate`: parse and check a study file without running it.
//!
//! Every check `study run` makes on the file happens here too (TOML syntax,
//! unknown keys with a did-you-mean suggestion, types, ranges, the Latin
//! square, the analysis plan against the model's metrics, and the construction of
//! the model's distributions), so a file that validates is one `study run` accepts.

use std::path::Path;

use crate::config::StudyFile;
use crate::data::Design;
use crate::error::StudyResult;
use crate::models::load_study;

/// What `study validate` found.
#[derive(Debug, Clone)]
pub struct ValidateReport {
    /// The parsed and validated study file.
    pub file: StudyFile,
    /// The line to print: `ok: NAME (model, design, n = N)`.
    pub summary: String,
}

/// Reads, parses and checks the study file at `path`. The error names the
/// file, the field and its line ([`crate::config::ConfigError`]).
pub fn validate(path: &Path) -> StudyResult<ValidateReport> {
    let file = load_study(path)?;
    // The model's own construction (its distributions) and the memory its
    // cohort needs, as `study run` checks them.
    crate::commands::run::check_memory(&file, file.study.n, 1)?;
    let summary = summary_line(&file);
    Ok(ValidateReport { file, summary })
}

/// `within` or `between`, as study files write the design.
pub fn design_name(design: Design) -> &'static str {
    match design {
        Design::Within => "within",
        Design::Between => "between",
    }
}

/// `ok: NAME (model, design, n = N)`.
pub fn summary_line(file: &StudyFile) -> String {
    let design = design_name(file.study.design);
    format!("ok: {} ({}, {design}, n = {})", file.study.name, file.study.model, file.study.n)
}
