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
use crate::models::registry::load_study_profile;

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
    validate_profile(path, None)
}

/// [`validate`] with the file's profile `profile` applied. Without one,
/// every profile of the file is checked too (each applied in turn), and
/// the summary names them.
pub fn validate_profile(path: &Path, profile: Option<&str>) -> StudyResult<ValidateReport> {
    let file = load_study_profile(path, profile)?;
    // The model's own construction (its distributions) and the memory its
    // cohort needs, as `study run` checks them.
    crate::commands::run::check_memory(&file, file.study.n, 1)?;
    let mut summary = summary_line(&file);
    if profile.is_none() && !file.profiles().is_empty() {
        for name in file.profiles() {
            let applied = file.with_profile(Some(name))?;
            crate::commands::run::check_memory(&applied, applied.study.n, 1)?;
        }
        summary.push_str(&format!("; profiles: {}", file.profiles().join(", ")));
    }
    if let Some(name) = file.profile() {
        summary.push_str(&format!(" with profile {name}"));
    }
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
