//! `study run`: simulate a study's cohort from its study file, analyse it
//! with the study's plan, and write the report. A plan of several factors
//! (`[analysis] within`/`between`) runs the factorial analysis of `study
//! analyze --within/--between` ([`run_factorial`]) on the analysed table.

use std::path::{Path, PathBuf};

use crate::analysis::{count_events, run_factorial, run_plan, AnalysisOutput};
use crate::config::StudyFile;
use crate::error::{StudyError, StudyResult};
use crate::models::registry::{self, load_study_profile};
use crate::report::frame::write_csv;
use crate::report::json::{write_results, RunInfo};
use crate::report::summary::summary;
use crate::report::tables::write_tables;
use crate::report::StagedDir;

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
    /// The study file's profile to apply (`[profile.NAME]`).
    pub profile: Option<String>,
    /// Simulate only this slice of the units and write it into `out` (the
    /// folder the shards share) for `study merge` ([`super::run_shard`]).
    pub shard: Option<crate::power::Shard>,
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

pub use crate::models::SimulatedTables;

/// Simulates `n` participants of the study in `file` with `seed`, with the
/// model the file names ([`crate::models::StudyModel::simulate`]).
pub fn simulate_tables(file: &StudyFile, seed: u64, n: usize, threads: Option<usize>) -> StudyResult<SimulatedTables> {
    match registry::find(&file.study.model) {
        Some(model) => model.simulate(file, seed, n, threads),
        None => Err(StudyError::Usage(format!(
            "{}: no simulator for model \"{}\"",
            file.source_path().display(),
            file.study.model
        ))),
    }
}

/// Checks, before simulating, that `n` participants of the study in `file`
/// (`concurrent` cohorts at a time) fit in the memory available
/// ([`crate::sim::footprint`]); the error says what n, or how many
/// episodes, would fit. `study run`, `study validate` and `study check`
/// make this one check. It builds the model's simulator to know its
/// footprint, so a file the model cannot be built from is refused here too
/// ([`registry::check_study`]).
pub fn check_memory(file: &StudyFile, n: usize, concurrent: usize) -> StudyResult<()> {
    let Some(footprint) = registry::check_study(file)? else { return Ok(()) };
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
    let file = load_study_profile(&options.study, options.profile.as_deref())?;
    let seed = options.seed.unwrap_or(file.study.seed);
    let n = options.n.unwrap_or(file.study.n);
    if n == 0 {
        return Err(StudyError::Usage("--n must be at least 1".into()));
    }
    if n > crate::config::MAX_PARTICIPANTS {
        return Err(StudyError::Usage(format!("--n must be at most {}", crate::config::MAX_PARTICIPANTS)));
    }
    super::too_few_for_groups(&file, &[n])?;
    // A shard holds only its own units.
    let units = options.shard.map_or(n, |shard| super::run_shard::units(shard, n).len().max(1));
    check_memory(&file, units, 1)?;
    if let Some(shard) = options.shard {
        progress(&format!("simulating shard {}/{} of {n} participants", shard.index, shard.count));
        return super::run_shard::run_shard(options, &file, seed, n, shard);
    }
    let out_dir = options.out.clone().unwrap_or_else(|| default_out(&file));
    // The study file and the files it extends are inputs the report may not replace.
    let mut inputs = vec![options.study.clone()];
    inputs.extend(file.bases().iter().map(|b| b.path.clone()));
    let staged = StagedDir::with_inputs(&out_dir, options.force, &inputs)?;

    progress(&format!("simulating {n} participants"));
    let simulated = simulate_tables(&file, seed, n, options.threads)?;
    finish_run(options, &file, seed, n, staged, simulated, progress)
}

/// Writes the report of the simulated cohort `simulated` (of the study in
/// `file`, seed `seed`, `n` units) into `staged`: the data tables, the
/// analysis, results.json, the tables and the rendered report; what
/// `study run` does after simulating, and `study merge` after stacking the
/// shards' tables.
pub(crate) fn finish_run(
    options: &RunOptions,
    file: &StudyFile,
    seed: u64,
    n: usize,
    staged: StagedDir,
    simulated: SimulatedTables,
    progress: &dyn Fn(&str),
) -> StudyResult<RunReport> {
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
    let mut output = match file.analysis.factorial() {
        Some(factorial) => run_factorial(&analysed, factorial)?,
        None => run_plan(&analysed, plan)?,
    };
    if let Some(section) = file.analysis.factorial_section() {
        // the correlations, times to an event and binary outcomes ([`crate::config::FactorialSection::run_extras`])
        section.run_extras(&analysed, plan, &mut output)?;
    }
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
        profile: file.profile().map(str::to_string),
        command: "run".into(),
        input: options.study.display().to_string(),
        version: env!("CARGO_PKG_VERSION").into(),
        model: Some(file.study.model.clone()),
        study_sha256: Some(file.sha256()),
        extends: file.bases().iter().map(|b| b.path.display().to_string()).collect(),
        seed: Some(seed),
        n: Some(n),
    };
    progress("writing the report");
    staged.fill(|dir| -> StudyResult<_> {
        write_results(dir, &info, &output)?;
        write_tables(&dir.join("tables"), &output)?;
        if let Some(model) = registry::find(&file.study.model) {
            model.extra_outputs(file, &simulated, dir)?;
        }
        let mut memory = crate::report::render::InMemory::new();
        for (name, frame) in &simulated.tables {
            memory.add(dir, &format!("data/{name}.csv"), frame, false);
        }
        Ok(crate::report::render::render_into(dir, &memory, &registry::reports())?)
    })?;
    let out = staged.commit()?;
    let summary = summary(&output);
    Ok(RunReport { out, output, summary })
}
