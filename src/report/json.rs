//! `results.json`: every result of a run, in the schema scripts rely on.

use std::path::Path;

use serde::Serialize;

use crate::analysis::AnalysisOutput;
use crate::report::error::{ReportError, ReportResult};

/// What produced a run: the tool's version and, for `study run`, the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInfo {
    /// The command that produced the results (`analyze`, `run`).
    pub command: String,
    /// The input: the CSV file or the study file.
    pub input: String,
    /// `study`'s version.
    pub version: String,
    /// The simulation model (`study run`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// SHA-256 of the study file's bytes (`study run`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study_sha256: Option<String>,
    /// The files the study file extends, nearest first, as resolved
    /// (`study run` of a file with `extends`; absent otherwise).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub extends: Vec<String>,
    /// The seed the cohort was simulated with (`study run`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The number of simulated participants (`study run`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    /// The study file's profile applied (`--profile NAME`); absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<String>,
}

#[derive(Serialize)]
struct ResultsFile<'a> {
    run: &'a RunInfo,
    #[serde(flatten)]
    output: &'a AnalysisOutput,
}

/// The text of `results.json`: `{"run": …, "design": …, "levels": …,
/// "n_subjects": …, "analyses": [ … ], "notes": [ … ]}`, pretty-printed.
pub fn results_json(info: &RunInfo, output: &AnalysisOutput) -> ReportResult<String> {
    serde_json::to_string_pretty(&ResultsFile { run: info, output })
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| ReportError::Internal(format!("serialising results: {e}")))
}

/// Writes `results.json` into `dir`.
pub fn write_results(dir: &Path, info: &RunInfo, output: &AnalysisOutput) -> ReportResult<()> {
    let path = dir.join("results.json");
    std::fs::write(&path, results_json(info, output)?).map_err(|e| ReportError::io(&path, e))
}
