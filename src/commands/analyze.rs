//! `study analyze`: a long-format CSV in, the paper's statistics out.

use std::path::{Path, PathBuf};

use crate::analysis::unitwise::{run_units, ScaleScores, UnitPlan};
use crate::analysis::{run_factorial, run_plan, AnalysisOutput, AnalysisPlan, FactorialPlan};
use crate::data::wide::{self, Wide};
use crate::data::{input_file, CsvFormat, Table};
use crate::error::{StudyError, StudyResult};
use crate::report::json::{write_results, RunInfo};
use crate::report::render::{render_into, render_into_without_figures, InMemory};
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
    /// How the file is laid out and what the report holds ([`InputOptions`]).
    pub input: InputOptions,
}

/// The layout of the data file and the parts of the report to leave out.
#[derive(Debug, Clone, Default)]
pub struct InputOptions {
    /// The field separator; `None`: detected from the header.
    pub delimiter: Option<u8>,
    /// A wide file: these columns are the levels of the plan's factor, one
    /// row per participant (melted into the plan's factor and its single
    /// metric).
    pub wide: Vec<String>,
    /// Write no figures.
    pub no_figures: bool,
    /// Analyse without a factor (one row per unit): this plan instead of
    /// [`AnalyzeOptions::plan`].
    pub units: Option<UnitPlan>,
    /// The sheet of a workbook data file (`.xlsx`, `.ods`, …); `None`: the
    /// first.
    pub sheet: Option<String>,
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
    /// The field separator and the parts of the report to leave out (a wide
    /// layout and a plan without a factor are refused).
    pub input: InputOptions,
}

/// Reads the data, runs the plan and writes the report (atomically).
pub fn analyze(options: &AnalyzeOptions) -> StudyResult<AnalyzeReport> {
    let inputs =
        Inputs { data: &options.data, out: &options.out, force: options.force, decimal_comma: options.decimal_comma };
    analyze_with(&inputs, &options.input, |table| {
        let table = if options.input.wide.is_empty() { table } else { melt_wide(&table, options)? };
        let (output, scores) = match &options.input.units {
            Some(units) => run_units(&table, units)?,
            None => (run_plan(&table, &options.plan)?, None),
        };
        Ok((table, output, scores))
    })
}

/// [`analyze`] for a design of several factors ([`crate::analysis::run_factorial`]).
pub fn analyze_factorial(options: &FactorialOptions) -> StudyResult<AnalyzeReport> {
    if !options.input.wide.is_empty() || options.input.units.is_some() {
        return Err(StudyError::Usage(
            "the factorial form (--within, --between) reads a long file with one row per participant and cell".into(),
        ));
    }
    let inputs =
        Inputs { data: &options.data, out: &options.out, force: options.force, decimal_comma: options.decimal_comma };
    analyze_with(&inputs, &options.input, |table| {
        let output = run_factorial(&table, &options.plan)?;
        Ok((table, output, None))
    })
}

/// The files of an analysis.
struct Inputs<'a> {
    data: &'a Path,
    out: &'a Path,
    force: bool,
    decimal_comma: bool,
}

/// Reads the data, analyses it with `analyse` (which returns the table it
/// analysed, melted or as read, its results and any scale scores) and writes
/// the report (atomically).
fn analyze_with(
    options: &Inputs<'_>,
    input: &InputOptions,
    analyse: impl FnOnce(Table) -> StudyResult<(Table, AnalysisOutput, Option<ScaleScores>)>,
) -> StudyResult<AnalyzeReport> {
    let staged = StagedDir::with_inputs(options.out, options.force, &[options.data.to_path_buf()])?;
    let format = CsvFormat { decimal_comma: options.decimal_comma, delimiter: input.delimiter };
    let table = Table::read_input(options.data, format, input.sheet.as_deref())?;
    // The copy of the data in the report is the file itself when it is a
    // long comma- (or, with decimal commas, semicolon-) separated file;
    // otherwise (a workbook's sheet, a melted wide file, another separator)
    // the table as read, written as CSV.
    let verbatim =
        input.wide.is_empty() && table.sheet().is_none() && (options.decimal_comma || table.separator() == b',');
    let (table, mut output, scores) = analyse(table)?;
    output.table = Some(INPUT_COPY.into());
    let info = RunInfo {
        profile: None,
        command: "analyze".into(),
        input: options.data.display().to_string(),
        version: env!("CARGO_PKG_VERSION").into(),
        model: None,
        study_sha256: None,
        extends: Vec::new(),
        seed: None,
        n: None,
    };
    staged.fill(|dir| -> StudyResult<_> {
        // Keep the analysed data beside the results, so the report can be
        // re-rendered from the folder alone.
        let copy = dir.join(INPUT_COPY);
        let data_dir = dir.join("data");
        std::fs::create_dir_all(&data_dir).map_err(|e| StudyError::io(&data_dir, e))?;
        if verbatim {
            // Copied through a checked handle: a path swapped for a FIFO since
            // it was read cannot block the copy.
            let mut source = input_file::open(options.data, input_file::CSV_FILE)?.file;
            let mut target = std::fs::File::create(&copy).map_err(|e| StudyError::io(&copy, e))?;
            std::io::copy(&mut source, &mut target).map_err(|e| StudyError::io(&copy, e))?;
        } else {
            let mut frame = table.frame().clone();
            crate::report::frame::write_csv(&mut frame, &copy)?;
        }
        write_results(dir, &info, &output)?;
        write_tables(&dir.join("tables"), &output)?;
        if let Some(scores) = &scores {
            write_scale_scores(&dir.join("tables/scale_scores.csv"), scores)?;
        }
        if input.no_figures || input.units.is_some() {
            return Ok(render_into_without_figures(dir, &crate::models::registry::reports())?);
        }
        // the figures are drawn from the table read above, not from the copy
        let mut memory = InMemory::new();
        memory.add(dir, INPUT_COPY, table.frame(), options.decimal_comma);
        Ok(render_into(dir, &memory, &crate::models::registry::reports())?)
    })?;
    let out = staged.commit()?;
    let summary = summary(&output);
    Ok(AnalyzeReport { out, output, summary })
}

/// Writes each participant's scale scores, one column per scale.
fn write_scale_scores(path: &Path, scores: &ScaleScores) -> StudyResult<()> {
    let mut builder = crate::report::frame::FrameBuilder::new().text("participant", scores.units.iter());
    for (name, values) in &scores.scores {
        builder = builder.float(name, values.iter().copied());
    }
    let mut frame = builder.build()?;
    Ok(crate::report::frame::write_csv(&mut frame, path)?)
}

/// The long table of a wide file: the `--wide` columns become the levels of
/// the plan's factor and their cells the values of its one metric.
fn melt_wide(table: &Table, options: &AnalyzeOptions) -> StudyResult<Table> {
    let plan = &options.plan;
    let [value] = plan.metrics.as_slice() else {
        return Err(StudyError::Usage(format!(
            "--wide melts the columns into one metric: give its name with --metrics (one name, got {})",
            plan.metrics.join(",")
        )));
    };
    let wide = Wide { subject: &plan.subject, levels: &options.input.wide, factor: &plan.factor, value };
    Ok(wide::melt(table, &wide)?)
}
