//! `study analyze`: a long-format CSV in, the paper's statistics out.

use std::path::{Path, PathBuf};

use crate::analysis::{run_factorial, run_plan, AnalysisOutput, AnalysisPlan, FactorialPlan};
use crate::data::{input_file, CsvFormat, Table};
use crate::error::{StudyError, StudyResult};
use crate::report::json::{write_results, RunInfo};
use crate::report::render::{render_into, InMemory};
use crate::report::summary::summary;
use crate::report::tables::write_tables;
use crate::report::StagedDir;

/// Where the report folder keeps the analysed data.
const INPUT_COPY: &str = "data/input.csv";

/// What `study analyze` is asked to do.
#[derive(Debug, Clone)]
pub struct AnalyzeOptions {
    /// The long-format CSV file.
    pub data: PathBuf,
    /// The analyses to run.
    pub plan: AnalysisPlan,
    /// The report folder.
    pub out: PathBuf,
    /// Replace `out` even if it is not a previous report.
    pub force: bool,
    /// The CSV uses decimal commas (`3,5`) and `;` between fields.
    pub decimal_comma: bool,
}

/// The files of an analysis.
struct Inputs {
    data: PathBuf,
    out: PathBuf,
    force: bool,
    decimal_comma: bool,
}

/// What `study analyze` produced.
#[derive(Debug, Clone)]
pub struct AnalyzeReport {
    /// Where the report was written.
    pub out: PathBuf,
    /// The results.
    pub output: AnalysisOutput,
    /// The summary to print.
    pub summary: String,
}

/// The default report folder for a data file: `reports/<file stem>`.
pub fn default_out(data: &Path) -> PathBuf {
    let stem = data.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "analysis".into());
    PathBuf::from("reports").join(stem)
}

/// What `study analyze` is asked to do with a design of several factors.
#[derive(Debug, Clone)]
pub struct FactorialOptions {
    /// The long-format CSV file.
    pub data: PathBuf,
    /// The factorial analysis.
    pub plan: FactorialPlan,
    /// The report folder.
    pub out: PathBuf,
    /// Replace `out` even if it is not a previous report.
    pub force: bool,
    /// The CSV uses decimal commas (`3,5`) and `;` between fields.
    pub decimal_comma: bool,
}

/// Reads the data, runs the plan and writes the report (atomically).
pub fn analyze(options: &AnalyzeOptions) -> StudyResult<AnalyzeReport> {
    let (data, out) = (&options.data, &options.out);
    analyze_with(data, out, options.force, options.decimal_comma, |table| Ok(run_plan(table, &options.plan)?))
}

/// [`analyze`] for a design of several factors ([`crate::analysis::run_factorial`]).
pub fn analyze_factorial(options: &FactorialOptions) -> StudyResult<AnalyzeReport> {
    let (data, out) = (&options.data, &options.out);
    analyze_with(data, out, options.force, options.decimal_comma, |table| Ok(run_factorial(table, &options.plan)?))
}

/// Reads `data`, analyses it with `run` and writes the report into `out` (atomically).
fn analyze_with(
    data: &Path,
    out: &Path,
    force: bool,
    decimal_comma: bool,
    run: impl FnOnce(&Table) -> StudyResult<AnalysisOutput>,
) -> StudyResult<AnalyzeReport> {
    let options = Inputs { data: data.to_path_buf(), out: out.to_path_buf(), force, decimal_comma };
    let staged = StagedDir::with_inputs(&options.out, options.force, std::slice::from_ref(&options.data))?;
    let table = Table::read_csv_with(&options.data, CsvFormat { decimal_comma: options.decimal_comma })?;
    let mut output = run(&table)?;
    output.table = Some(INPUT_COPY.into());
    let info = RunInfo {
        profile: None,
        command: "analyze".into(),
        input: options.data.display().to_string(),
        version: env!("CARGO_PKG_VERSION").into(),
        model: None,
        study_sha256: None,
        seed: None,
        n: None,
    };
    staged.fill(|dir| -> StudyResult<_> {
        // Keep the analysed data beside the results, so the report can be
        // re-rendered from the folder alone.
        let copy = dir.join(INPUT_COPY);
        let data_dir = dir.join("data");
        std::fs::create_dir_all(&data_dir).map_err(|e| StudyError::io(&data_dir, e))?;
        // Copied through a checked handle: a path swapped for a FIFO since
        // it was read cannot block the copy.
        let mut source = input_file::open(&options.data, input_file::CSV_FILE)?.file;
        let mut target = std::fs::File::create(&copy).map_err(|e| StudyError::io(&copy, e))?;
        std::io::copy(&mut source, &mut target).map_err(|e| StudyError::io(&copy, e))?;
        write_results(dir, &info, &output)?;
        write_tables(&dir.join("tables"), &output)?;
        // the figures are drawn from the table read above, not from the copy
        let mut memory = InMemory::new();
        memory.add(dir, INPUT_COPY, table.frame(), options.decimal_comma);
        Ok(render_into(dir, &memory, &crate::models::registry::reports())?)
    })?;
    let out = staged.commit()?;
    let summary = summary(&output);
    Ok(AnalyzeReport { out, output, summary })
}
