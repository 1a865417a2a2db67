//! `study check`: regression-test a study's statistical results against a
//! committed baseline, or measure how they vary over seeds.
//!
//! [`check`] runs the study (into a temporary folder, through
//! [`crate::commands::run`]) or reads an existing run, and compares its
//! `results.json` with the baseline under the study's tolerance policy
//! ([`crate::check::Tolerance`]). The baseline is `--baseline FILE`, else the
//! study file's `[study] baseline` (relative to the study file's folder),
//! else `tests/baselines/NAME.json` with NAME the study's name.
//!
//! [`check_seeds`] simulates and analyses the study at many seeds (no report
//! per seed) and summarises every result with a p-value; seed r is the
//! cohort of replication r of `study power` at the study's seed and n.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::Value;

use crate::analysis::factorial::analyse_factorial;
use crate::analysis::{analyse_long, run_plan};
use crate::check::render::{differences_table, seeds_table};
use crate::check::seeds::{seeds_csv, SeedRow, Summary};
use crate::check::{baseline_document, baseline_text, compare, validate_baseline, Comparison};
use crate::commands::run::{run, RunOptions};
use crate::config::StudyFile;
use crate::data::input_file::{self, InputKind, BASELINE, RESULTS_JSON};
use crate::data::RowReader;
use crate::error::{StudyError, StudyResult};
use crate::models::registry::load_study_profile;
use crate::power::sweep::{replication_seed, sweep_levels};
use crate::power::PowerCohort;
use crate::report::ownership::{replace_file, same_file};
use crate::shared::pool::{available_cores, check_threads, with_threads};

/// Seeds analysed between two additions to the `--seeds` summary (at
/// least; one per thread when there are more threads).
const SEEDS_PER_CHUNK: usize = 64;

/// What `study check` is asked to do.
#[derive(Debug, Clone, Default)]
pub struct CheckOptions {
    /// The study file.
    pub study: PathBuf,
    /// The baseline file (default: see the module documentation).
    pub baseline: Option<PathBuf>,
    /// Write the new results as the baseline (after showing the differences).
    pub update: bool,
    /// Check this report folder's `results.json` instead of running the study.
    pub run: Option<PathBuf>,
    /// Worker threads of the run (default: all cores).
    pub threads: Option<usize>,
    /// The study file's profile to apply (`[profile.NAME]`).
    pub profile: Option<String>,
}

/// How a check ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckOutcome {
    /// Every value is within tolerance of the baseline.
    Passed,
    /// Some value moved beyond tolerance, or results were added or lost.
    Differences,
    /// The baseline was written (`--update`).
    Updated,
}

impl CheckOutcome {
    /// The process exit code: 1 for [`CheckOutcome::Differences`], else 0.
    pub fn exit_code(self) -> i32 {
        match self {
            CheckOutcome::Differences => 1,
            CheckOutcome::Passed | CheckOutcome::Updated => 0,
        }
    }
}

/// What `study check` found.
#[derive(Debug, Clone)]
pub struct CheckReport {
    /// How it ended.
    pub outcome: CheckOutcome,
    /// The baseline file compared with (or written).
    pub baseline: PathBuf,
    /// The comparison (`None` when `--update` found no readable baseline).
    pub comparison: Option<Comparison>,
    /// What to print.
    pub text: String,
}

/// The baseline file of `file`: `explicit`, else `[study] baseline`
/// resolved against the study file's folder, else
/// `tests/baselines/NAME.json` (`NAME-PROFILE.json` with a profile applied).
pub fn baseline_path(file: &StudyFile, explicit: Option<&Path>) -> PathBuf {
    if let Some(p) = explicit {
        return p.to_path_buf();
    }
    if let Some(p) = &file.study.baseline {
        if p.is_absolute() {
            return p.clone();
        }
        let dir = file.source_path().parent().unwrap_or_else(|| Path::new(""));
        return dir.join(p);
    }
    let name = match file.profile() {
        Some(profile) => format!("{}-{profile}.json", file.study.name),
        None => format!("{}.json", file.study.name),
    };
    Path::new("tests").join("baselines").join(name)
}

/// A folder under the system's temporary folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> StudyResult<TempDir> {
        let base = std::env::temp_dir();
        let stamp =
            std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
        let mut last = None;
        for attempt in 0..100u32 {
            let path = base.join(format!("study-check-{}-{stamp}-{attempt}", std::process::id()));
            match std::fs::create_dir(&path) {
                Ok(()) => return Ok(TempDir(path)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => return Err(StudyError::io(&path, e)),
            }
        }
        Err(StudyError::io(&base, last.unwrap_or_else(|| std::io::Error::other("no free temporary folder name"))))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The JSON document at `path`, a `kind` file ([`input_file::read_text`]:
/// a regular file within the kind's size cap).
fn read_json(path: &Path, kind: InputKind) -> StudyResult<Value> {
    let text = input_file::read_text(path, kind)?;
    serde_json::from_str::<Value>(&text)
        .map_err(|e| StudyError::data(path, format!("the {} is not valid JSON: {e}", kind.what)))
}

/// The `results.json` of the run to check: `options.run`'s, or a fresh run's.
fn results(options: &CheckOptions) -> StudyResult<Value> {
    if let Some(dir) = &options.run {
        let path = dir.join("results.json");
        if !input_file::exists(&path, RESULTS_JSON)? {
            return Err(StudyError::Usage(format!(
                "{} has no results.json; --run takes a report folder written by `study run`",
                dir.display()
            )));
        }
        return read_json(&path, RESULTS_JSON);
    }
    let tmp = TempDir::new()?;
    let report = run(&RunOptions {
        study: options.study.clone(),
        out: Some(tmp.0.join("report")),
        seed: None,
        n: None,
        threads: options.threads,
        force: true,
        profile: options.profile.clone(),
        shard: None,
    })?;
    read_json(&report.out.join("results.json"), RESULTS_JSON)
}

/// Runs (or reads) the study's results and compares them with the baseline;
/// with `update`, writes them as the new baseline afterwards.
///
/// Errors (exit code 2): the study file is invalid, the run fails, the
/// baseline is missing (without `update`) or is not a baseline.
pub fn check(options: &CheckOptions) -> StudyResult<CheckReport> {
    check_threads(options.threads)?;
    let file = load_study_profile(&options.study, options.profile.as_deref())?;
    let tolerance = file.check.clone().unwrap_or_default();
    let baseline_file = baseline_path(&file, options.baseline.as_deref());
    // The baseline is read first, so a missing one is reported before the run.
    let mut text = String::new();
    if same_file(&baseline_file, &options.study) {
        return Err(StudyError::Usage(format!(
            "the baseline {} is the study file itself; give another --baseline (a .json file)",
            baseline_file.display()
        )));
    }
    let previous = if baseline_file.is_file() {
        match read_json(&baseline_file, BASELINE).and_then(|doc| {
            validate_baseline(&doc)
                .map(|()| doc)
                .map_err(|e| StudyError::data(&baseline_file, format!("not a baseline: {e}")))
        }) {
            Ok(doc) => Some(doc),
            // --update replaces a baseline only: never a file it cannot read
            Err(e) if options.update => return Err(not_a_baseline(&baseline_file, &e)),
            Err(e) => return Err(e),
        }
    } else if input_file::exists(&baseline_file, BASELINE)? {
        // Not a regular file: a folder, a FIFO, a device, a dangling link.
        input_file::check(&baseline_file, BASELINE)?;
        return Err(StudyError::data(&baseline_file, "is not a file; --baseline takes a baseline file"));
    } else if options.update {
        None
    } else {
        let flag = options.baseline.as_ref().map(|b| format!(" --baseline {}", b.display())).unwrap_or_default();
        return Err(StudyError::data(
            &baseline_file,
            format!("no baseline here; write one with `study check {}{flag} --update`", options.study.display()),
        ));
    };

    let results = results(options)?;
    let now = baseline_document(&file.study.name, &results)
        .map_err(|e| StudyError::data(options.run.clone().unwrap_or_default().join("results.json"), e))?;

    let comparison = match &previous {
        Some(doc) => Some(compare(doc, &now, &tolerance).map_err(|e| StudyError::data(&baseline_file, e))?),
        None => None,
    };
    let name = &file.study.name;
    if let Some(c) = &comparison {
        for note in &c.notes {
            text.push_str(&format!("note: {note}\n"));
        }
        if c.passed() {
            text.push_str(&format!(
                "{name}: {} analyses, {} values within tolerance of {}\n",
                c.analyses,
                c.values,
                baseline_file.display()
            ));
        } else {
            let moved: std::collections::BTreeSet<&str> = c.differences.iter().map(|d| d.analysis.as_str()).collect();
            text.push_str(&format!(
                "{name}: {} difference(s) in {} analyses from {} ({} analyses, {} values compared):\n\n",
                c.differences.len(),
                moved.len(),
                baseline_file.display(),
                c.analyses,
                c.values
            ));
            text.push_str(&differences_table(&c.differences));
        }
    }

    let outcome = if options.update {
        write_baseline(&baseline_file, &now, &options.study)?;
        let count = now.get("analyses").and_then(Value::as_array).map_or(0, Vec::len);
        text.push_str(&format!("{name}: baseline written to {} ({count} analyses)\n", baseline_file.display()));
        CheckOutcome::Updated
    } else if comparison.as_ref().is_some_and(Comparison::passed) {
        CheckOutcome::Passed
    } else {
        CheckOutcome::Differences
    };
    Ok(CheckReport { outcome, baseline: baseline_file, comparison, text })
}

/// The error of `--update` for a file at the baseline's path that is not a
/// baseline (or cannot be read): it is left as it is.
fn not_a_baseline(path: &Path, e: &StudyError) -> StudyError {
    let why = e.to_string();
    let why = why.strip_prefix(&format!("{}: ", path.display())).unwrap_or(&why);
    StudyError::Usage(format!(
        "{} exists and is not a baseline written by study ({why}); --update leaves it as it is: \
         give another --baseline, or move the file away first",
        path.display()
    ))
}

/// Writes `doc` to `path` atomically, replacing only a baseline
/// ([`replace_file`]): never the study file, nor a file that is not one.
fn write_baseline(path: &Path, doc: &Value, study: &Path) -> StudyResult<()> {
    let text = baseline_text(doc).map_err(StudyError::Output)?;
    replace_file(path, text.as_bytes(), "a baseline", &[study.to_path_buf()], |bytes| {
        let doc: Value = serde_json::from_slice(bytes).map_err(|e| format!("not valid JSON: {e}"))?;
        validate_baseline(&doc).map_err(|e| format!("not a baseline: {e}"))
    })?;
    Ok(())
}

/// What `study check --seeds` is asked to do.
#[derive(Debug, Clone, Default)]
pub struct SeedsOptions {
    /// The study file.
    pub study: PathBuf,
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// Worker threads (default: all cores). The output does not depend on it.
    pub threads: Option<usize>,
    /// Folder for `seeds.csv` (with `shard`: the folder the shards share).
    pub out: Option<PathBuf>,
    /// The study file's profile to apply (`[profile.NAME]`).
    pub profile: Option<String>,
    /// Analyse only the seeds at positions p ≡ I (mod N) of the list and
    /// write their partial results into `out` for `study merge`.
    pub shard: Option<crate::power::Shard>,
}

/// What `study check --seeds` found.
#[derive(Debug, Clone)]
pub struct SeedsReport {
    /// One row per result with a p-value.
    pub rows: Vec<SeedRow>,
    /// Seeds whose simulation or analysis failed, with the error.
    pub failures: Vec<(u64, String)>,
    /// Where `seeds.csv` was written.
    pub csv: Option<PathBuf>,
    /// What to print.
    pub text: String,
}

/// The analyses of replication `r` as `{"analyses": [ … ]}`: the cohort
/// `study power` simulates as replication r of the study's n (seed
/// [`replication_seed`]`(study seed, n, r)`), its analysed rows read by the
/// sweep's reader, analysed by every test of the plan ([`analyse_long`]).
/// A plan of several factors analyses the cohort's factorial layout
/// ([`crate::power::factorial::cohort`]) as `study run` does
/// ([`analyse_factorial`], then the correlations and outcome tests of
/// [`crate::config::FactorialSection::run_extras`]); a one-factor plan with
/// times to an event or binary outcomes analyses the cohort's table as
/// `study run` does ([`run_plan`]).
fn analyse_replication(file: &StudyFile, model: &PowerCohort, reader: &RowReader, r: u64) -> StudyResult<Value> {
    let n = file.study.n;
    let seed = replication_seed(file.study.seed, n, r as usize);
    let output = match (file.analysis.factorial(), file.analysis.factorial_section()) {
        (Some(plan), Some(section)) => {
            let (table, data) = crate::power::factorial::cohort(model, plan, seed, n)?;
            let mut output = analyse_factorial(&data, plan)?;
            section.run_extras(&table, &file.analysis, &mut output)?;
            output
        }
        _ if crate::power::outcomes::OutcomeTests::of_file(file).is_some() => {
            run_plan(&model.table(seed, n)?, &file.analysis)?
        }
        _ => analyse_long(&model.long_data(seed, n, &mut reader.clone())?, &file.analysis)?,
    };
    let analyses = serde_json::to_value(&output.analyses)
        .map_err(|e| StudyError::Internal(format!("serialising results: {e}")))?;
    Ok(serde_json::json!({ "analyses": analyses }))
}

/// Simulates and analyses the study at every seed and summarises each
/// result with a p-value over the seeds. Seed r is replication r of a power
/// sweep at the study's seed and n, simulated and read by the sweep's
/// machinery ([`analyse_replication`]). Seeds run in parallel; the result
/// does not depend on the number of threads. A seed whose analysis fails
/// (say a metric without variance) is reported and left out; if every seed
/// fails the first error is returned.
pub fn check_seeds(options: &SeedsOptions) -> StudyResult<SeedsReport> {
    check_threads(options.threads)?;
    let file = load_study_profile(&options.study, options.profile.as_deref())?;
    if options.seeds.is_empty() {
        return Err(StudyError::Usage("--seeds names no seed".into()));
    }
    if let Some(shard) = options.shard {
        return super::seeds_shard::run_shard(options, &file, shard);
    }
    let mut summary = Summary::new();
    let mut analysed = 0usize;
    let mut failures = Vec::new();
    let mut first_error = None;
    analyse_seeds(&file, &options.seeds, options.threads, |seed, outcome| match outcome {
        Ok(doc) => {
            summary.add(&doc);
            analysed += 1;
        }
        Err(e) => {
            failures.push((seed, e.to_string()));
            first_error.get_or_insert(e);
        }
    })?;
    if analysed == 0 {
        if let Some(e) = first_error {
            return Err(e);
        }
    }
    let tally = SeedsTally { summary, analysed, failures };
    seeds_report(&file.study.name, file.study.n, tally, options.out.as_deref(), std::slice::from_ref(&options.study))
}

/// Simulates and analyses the study in `file` at each of `seeds` (in
/// parallel, a chunk at a time, so memory holds one chunk of documents)
/// and hands every seed's document or error to `each`, in seed-list order.
pub(crate) fn analyse_seeds(
    file: &StudyFile,
    seeds: &[u64],
    threads: Option<usize>,
    mut each: impl FnMut(u64, StudyResult<Value>),
) -> StudyResult<()> {
    let model = super::power::cohort(file)?;
    let reader = model.reader(&file.analysis, &sweep_levels(file));
    // one cohort in memory per thread at a time
    let concurrent = threads.unwrap_or_else(available_cores).min(seeds.len());
    let budget = crate::sim::footprint::memory_budget();
    crate::sim::footprint::check_memory(&model.footprint(), file.study.n, concurrent, budget)
        .map_err(|e| StudyError::Usage(format!("{}: {e}", file.source_path().display())))?;
    let chunk = SEEDS_PER_CHUNK.max(threads.unwrap_or_else(available_cores));
    for seeds in seeds.chunks(chunk) {
        let work = || {
            seeds.par_iter().map(|&seed| (seed, analyse_replication(file, &model, &reader, seed))).collect::<Vec<_>>()
        };
        for (seed, outcome) in with_threads(threads, work)? {
            each(seed, outcome);
        }
    }
    Ok(())
}

/// What the seeds of a `--seeds` sweep added up to.
pub(crate) struct SeedsTally {
    /// The summary of the analysed seeds.
    pub summary: Summary,
    /// Seeds analysed.
    pub analysed: usize,
    /// Seeds that failed, with the error, in seed-list order.
    pub failures: Vec<(u64, String)>,
}

/// The report of a `--seeds` sweep of study `name` (n per seed): the printed
/// text and, with `out`, `out/seeds.csv` (never replacing one of `inputs`).
pub(crate) fn seeds_report(
    name: &str,
    n: usize,
    tally: SeedsTally,
    out: Option<&Path>,
    inputs: &[PathBuf],
) -> StudyResult<SeedsReport> {
    let SeedsTally { summary, analysed, failures } = tally;
    let rows = summary.rows();
    let mut text = format!("{name}: n = {n} per seed\n");
    text.push_str(&seeds_table(&rows, analysed));
    if !failures.is_empty() {
        text.push_str(&format!("\n{} seed(s) failed and are left out:\n", failures.len()));
        for (seed, e) in &failures {
            text.push_str(&format!("  seed {seed}: {e}\n"));
        }
    }
    let csv = match out {
        Some(dir) => {
            let path = write_seeds_csv(dir, &rows, inputs)?;
            text.push_str(&format!("\nWritten to {}\n", path.display()));
            Some(path)
        }
        None => None,
    };
    Ok(SeedsReport { rows, failures, csv, text })
}

/// Writes `dir/seeds.csv` atomically, replacing only a `seeds.csv` that
/// `study` wrote (its header line) and never the study file.
fn write_seeds_csv(dir: &Path, rows: &[SeedRow], inputs: &[PathBuf]) -> StudyResult<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    let path = dir.join("seeds.csv");
    let csv = seeds_csv(rows);
    let header = csv.lines().next().unwrap_or_default().as_bytes();
    let ours = |bytes: &[u8]| match bytes.split(|&b| b == b'\n').next() {
        Some(first) if first == header => Ok(()),
        _ => Err("its first line is not the header of study check --seeds".to_string()),
    };
    replace_file(&path, csv.as_bytes(), "a seeds.csv", inputs, ours)?;
    Ok(path)
}
