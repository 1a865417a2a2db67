//! `study run`: simulate a study's cohort from its study file, analyse it
//! with the study's plan, and write the report.

use std::path::{Path, PathBuf};

use polars::prelude::DataFrame;

use crate::analysis::{count_events, run_plan, AnalysisOutput};
use crate::config::{load_study, StudyFile};
use crate::data::digest::sha256_hex;
use crate::data::Table;
use crate::error::{StudyError, StudyResult};
use crate::report::frame::write_csv;
use crate::report::json::{write_results, RunInfo};
use crate::report::rows::rows_to_frame;
use crate::report::summary::summary;
use crate::report::tables::write_tables;
use crate::report::StagedDir;
use crate::sim::handover::{self, HandoverStudy};
use crate::sim::transparency::{self, TransparencyStudy};

/// What `study run` is asked to do.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// The study file.
    pub study: PathBuf,
    /// The report folder (default `reports/<study name>`).
    pub out: Option<PathBuf>,
    /// Overrides the study file's seed.
    pub seed: Option<u64>,
    /// Overrides the study file's number of participants.
    pub n: Option<usize>,
    /// Worker threads (default: all cores). The output does not depend on it.
    pub threads: Option<usize>,
    /// Replace `out` even if it is not a previous report.
    pub force: bool,
}

/// What `study run` produced.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Where the report was written.
    pub out: PathBuf,
    /// The results.
    pub output: AnalysisOutput,
    /// The summary to print.
    pub summary: String,
}

/// A simulated cohort as named tidy tables.
pub struct SimulatedTables {
    /// `(name, frame)` in the order they are written; names become `data/NAME.csv`.
    pub tables: Vec<(&'static str, DataFrame)>,
    /// The table the analysis plan runs on (one row per participant × level).
    pub analysis_table: &'static str,
    /// The table with an `events` column, for interaction-pattern counts.
    pub events_table: Option<&'static str>,
}

impl SimulatedTables {
    /// The table called `name`, wrapped for analysis.
    pub fn table(&self, name: &str) -> Option<Table> {
        self.tables
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, frame)| Table::from_frame(format!("simulated table '{n}'"), frame.clone()))
    }
}

/// Simulates `n` participants of the study in `file` with `seed`.
pub fn simulate_tables(file: &StudyFile, seed: u64, n: usize, threads: Option<usize>) -> StudyResult<SimulatedTables> {
    match file.study.model.as_str() {
        "handover" => {
            let study = HandoverStudy::from_file(file)?;
            let out = handover::simulate(&study, seed, n, threads)?;
            let mut tables = Vec::new();
            let mut add = |name: &'static str, frame: Option<DataFrame>| {
                if let Some(frame) = frame {
                    tables.push((name, frame));
                }
            };
            add("runs", rows_to_frame(&out.runs)?);
            add("episodes", rows_to_frame(&out.episodes)?);
            add("episode_metrics", rows_to_frame(&out.episode_metrics)?);
            add("items", rows_to_frame(&out.items)?);
            add("scores", rows_to_frame(&out.scores)?);
            add("participants", rows_to_frame(&out.participants)?);
            add("qtables", rows_to_frame(&out.qtables)?);
            Ok(SimulatedTables { tables, analysis_table: "runs", events_table: Some("episodes") })
        }
        "transparency" => {
            let study = TransparencyStudy::from_file(file)?;
            let out = transparency::simulate(&study, seed, n, threads)?;
            let mut tables = Vec::new();
            for (name, frame) in [
                ("participants", rows_to_frame(&out.participants)?),
                ("attempts", rows_to_frame(&out.attempts)?),
                ("items", rows_to_frame(&out.items)?),
            ] {
                if let Some(frame) = frame {
                    tables.push((name, frame));
                }
            }
            Ok(SimulatedTables { tables, analysis_table: "participants", events_table: None })
        }
        other => {
            Err(StudyError::Usage(format!("{}: no simulator for model \"{other}\"", file.source_path().display())))
        }
    }
}

/// Checks, before simulating, that `n` participants of the study in `file`
/// (`concurrent` cohorts at a time) fit in the memory available
/// ([`crate::sim::footprint`]); the error says what n, or how many
/// episodes, would fit. `study run`, `study validate` and `study check`
/// make this one check. It builds the model's simulator to know its
/// footprint, so a file the model cannot be built from is refused here too
/// ([`crate::sim::check_study`]).
pub fn check_memory(file: &StudyFile, n: usize, concurrent: usize) -> StudyResult<()> {
    let Some(footprint) = crate::sim::check_study(file)? else { return Ok(()) };
    let budget = crate::sim::footprint::memory_budget();
    crate::sim::footprint::check_memory(&footprint, n, concurrent, budget)
        .map_err(|e| StudyError::Usage(format!("{}: {e}", file.source_path().display())))
}

/// The default report folder of a study: `reports/<study name>`.
pub fn default_out(file: &StudyFile) -> PathBuf {
    Path::new("reports").join(&file.study.name)
}

/// Simulates, analyses and writes the report (atomically).
pub fn run(options: &RunOptions) -> StudyResult<RunReport> {
    run_with_progress(options, &|_| {})
}

/// [`run`], telling `progress` what it is doing at each step (a line such as
/// "simulating 15 participants"), for a progress display.
pub fn run_with_progress(options: &RunOptions, progress: &dyn Fn(&str)) -> StudyResult<RunReport> {
    crate::shared::pool::check_threads(options.threads)?;
    let file = load_study(&options.study)?;
    let seed = options.seed.unwrap_or(file.study.seed);
    let n = options.n.unwrap_or(file.study.n);
    if n == 0 {
        return Err(StudyError::Usage("--n must be at least 1".into()));
    }
    if n > crate::config::MAX_PARTICIPANTS {
        return Err(StudyError::Usage(format!("--n must be at most {}", crate::config::MAX_PARTICIPANTS)));
    }
    check_memory(&file, n, 1)?;
    let out_dir = options.out.clone().unwrap_or_else(|| default_out(&file));
    let staged = StagedDir::with_inputs(&out_dir, options.force, std::slice::from_ref(&options.study))?;

    progress(&format!("simulating {n} participants"));
    let simulated = simulate_tables(&file, seed, n, options.threads)?;
    progress("writing the data tables");
    staged.fill(|dir| -> StudyResult<_> {
        let data_dir = dir.join("data");
        std::fs::create_dir_all(&data_dir).map_err(|e| StudyError::io(&data_dir, e))?;
        for (name, frame) in &simulated.tables {
            write_csv(&mut frame.clone(), &data_dir.join(format!("{name}.csv")))?;
        }
        Ok(())
    })?;

    let plan = &file.analysis;
    let analysed = simulated.table(simulated.analysis_table).ok_or_else(|| {
        StudyError::Internal(format!("the simulation produced no '{}' table", simulated.analysis_table))
    })?;
    progress("analysing");
    let mut output = run_plan(&analysed, plan)?;
    output.table = Some(format!("data/{}.csv", simulated.analysis_table));
    if plan.event_counts {
        let episodes = simulated.events_table.and_then(|name| simulated.table(name)).ok_or_else(|| {
            StudyError::Usage("analysis.event_counts needs a table of episodes with their events; enable it in the study's output settings".into())
        })?;
        let mut levels = plan.describe_levels.clone();
        levels.extend(output.levels.iter().cloned());
        output.analyses.extend(count_events(&episodes, &plan.factor, "events", &levels)?);
    }

    let info = RunInfo {
        command: "run".into(),
        input: options.study.display().to_string(),
        version: env!("CARGO_PKG_VERSION").into(),
        model: Some(file.study.model.clone()),
        study_sha256: Some(sha256_hex(file.source_text().as_bytes())),
        seed: Some(seed),
        n: Some(n),
    };
    progress("writing the report");
    staged.fill(|dir| -> StudyResult<_> {
        write_results(dir, &info, &output)?;
        write_tables(&dir.join("tables"), &output)?;
        let mut memory = crate::report::render::InMemory::new();
        for (name, frame) in &simulated.tables {
            memory.add(dir, &format!("data/{name}.csv"), frame, false);
        }
        Ok(crate::report::render::render_into(dir, &memory)?)
    })?;
    let out = staged.commit()?;
    let summary = summary(&output);
    Ok(RunReport { out, output, summary })
}
