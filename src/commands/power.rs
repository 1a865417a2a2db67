//! `study power`: the power of every test of a study's analysis plan at
//! several cohort sizes, by simulation; with `--shard` one slice of the
//! replications for a cluster job array, with `--merge` the slices added up.
//!
//! A report folder holds `power.csv` (see [`crate::power::summary`]),
//! `power.json` (the sweep: study file hash, seed, sizes, replications, α,
//! and every row with its count of failed tests) and `power_curve.png`
//! (power against n of every omnibus test and correlation, with the 80 %
//! line); with rank tests `power_rank_tests.png`, with times to an event
//! or binary outcomes `power_outcomes.png` ([`super::power_outcomes`]). A shard's folder holds its partial file only
//! ([`crate::power::partial`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analysis::kinds;
use crate::analysis::FactorialPlan;
use crate::config::is_folder_name;
use crate::config::StudyFile;
use crate::data::factorial::Role;
use crate::data::Table;
use crate::error::{StudyError, StudyResult};
use crate::models::registry;
use crate::power::outcomes::OutcomeTests;
use crate::power::partial::{self, SweepMeta};
use crate::power::summary::{power_csv, summarise, PowerRow};
use crate::power::sweep::{run_factorial_sweep, run_sweep, Shard, Sweep, SweepConfig};
use crate::power::{CohortTable, PowerCohort, PowerError, PowerResult};
use crate::report::ownership::add_file;
use crate::report::plots::{power_curve, FigureStyle, Labels, PowerCurve, PowerPoint, PowerSeries};
use crate::report::StagedDir;

/// The cohort sizes swept when none are given.
pub const DEFAULT_NS: [usize; 6] = [10, 15, 20, 30, 45, 60];
/// The replications per size when none are given.
pub const DEFAULT_REPS: usize = 1000;
/// The power the figure marks.
pub const TARGET_POWER: f64 = 0.8;

/// What `study power` is asked to do.
#[derive(Debug, Clone)]
pub struct PowerOptions {
    /// The study file (a sweep); `None` with `merge`.
    pub study: Option<PathBuf>,
    /// Cohort sizes.
    pub ns: Vec<usize>,
    /// Replications per size.
    pub reps: usize,
    /// Significance level.
    pub alpha: f64,
    /// Overrides the study file's seed.
    pub seed: Option<u64>,
    /// Worker threads (default: all cores); the output does not depend on it.
    pub threads: Option<usize>,
    /// The report folder (default `reports/<study>-power`, for a shard
    /// `reports/<study>-power-shard-I-of-N`).
    pub out: Option<PathBuf>,
    /// Run only this shard and write its partial results.
    pub shard: Option<Shard>,
    /// Merge the partial results in these folders (or files) instead of
    /// simulating.
    pub merge: Vec<PathBuf>,
    /// Replace `out` even if it is not a previous report.
    pub force: bool,
    /// The study file's profile to apply (`[profile.NAME]`).
    pub profile: Option<String>,
}

impl Default for PowerOptions {
    fn default() -> Self {
        PowerOptions {
            study: None,
            ns: DEFAULT_NS.to_vec(),
            reps: DEFAULT_REPS,
            alpha: 0.05,
            seed: None,
            threads: None,
            out: None,
            shard: None,
            merge: Vec::new(),
            force: false,
            profile: None,
        }
    }
}

/// What `study power` produced.
#[derive(Debug, Clone)]
pub struct PowerReport {
    /// Where the folder was written.
    pub out: PathBuf,
    /// The power rows (empty for a shard, whose counts are partial).
    pub rows: Vec<PowerRow>,
    /// The text to print.
    pub summary: String,
}

/// Progress of a sweep, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PowerProgress {
    /// The sweep starts `total` replications (over all sizes).
    Start {
        /// Replications to run.
        total: u64,
    },
    /// One replication finished (reported from worker threads).
    Step,
}

/// Runs `study power` as `options` say; see the module docs.
pub fn power(options: &PowerOptions) -> StudyResult<PowerReport> {
    power_with_progress(options, &|_| {})
}

/// [`power`], reporting its progress to `progress`.
pub fn power_with_progress(
    options: &PowerOptions,
    progress: &(dyn Fn(PowerProgress) + Sync),
) -> StudyResult<PowerReport> {
    if !options.merge.is_empty() {
        if options.study.is_some() || options.shard.is_some() || options.profile.is_some() {
            return Err(StudyError::Usage(
                "--merge adds up finished shards: give it no study file, no --shard and no --profile".into(),
            ));
        }
        return merge(options);
    }
    let study = options.study.as_ref().ok_or_else(|| {
        StudyError::Usage("study power needs a study file (or --merge with the folders of finished shards)".into())
    })?;
    let shard = options.shard.unwrap_or(Shard::WHOLE);
    let file = registry::load_study_profile(study, options.profile.as_deref())?;
    let config = SweepConfig {
        ns: options.ns.clone(),
        reps: options.reps,
        alpha: options.alpha,
        seed: options.seed.unwrap_or(file.study.seed),
        shard,
        threads: options.threads,
    };
    config.check()?;
    super::too_few_for_groups(&file, &config.ns)?;
    let plan = &file.analysis;
    let factorial = file.analysis.factorial();
    let levels = match factorial {
        Some(_) => Vec::new(),
        None => crate::power::sweep::sweep_levels(&file),
    };
    let model = cohort(&file)?;
    // Each worker holds one cohort of the largest size at a time.
    let largest = config.ns.iter().copied().max().unwrap_or(0);
    let workers = options.threads.unwrap_or_else(crate::shared::pool::available_cores);
    let budget = crate::sim::footprint::memory_budget();
    crate::sim::footprint::check_memory(&model.footprint(), largest, workers, budget)
        .map_err(|e| StudyError::Usage(format!("{}: --n {largest}: {e}", study.display())))?;
    let meta = SweepMeta {
        study: file.study.name.clone(),
        model: file.study.model.clone(),
        study_sha256: file.sha256(),
        design: plan.design,
        levels: levels.clone(),
        seed: config.seed,
        ns: config.ns.clone(),
        reps: config.reps,
        alpha: config.alpha,
        profile: file.profile().map(str::to_string),
        factors: factorial.map(factor_names).unwrap_or_default(),
    };
    let out_dir = options.out.clone().unwrap_or_else(|| match options.shard {
        Some(s) => PathBuf::from("reports").join(format!("{}-power-shard-{}-of-{}", meta.study, s.index, s.count)),
        None => default_out(&meta.study),
    });
    let staged = match options.shard {
        // a shard adds its own file to a folder the other shards may share
        Some(_) => None,
        None => Some(StagedDir::with_inputs(&out_dir, options.force, std::slice::from_ref(study))?),
    };

    progress(PowerProgress::Start { total: (shard.len(config.reps) * config.ns.len()) as u64 });
    let step = || progress(PowerProgress::Step);
    let outcomes = OutcomeTests::of_file(&file);
    let sweep = match factorial {
        Some(factorial) => run_factorial_sweep(&model, factorial, outcomes.as_ref(), &config, &step)?,
        None => run_sweep(&model, plan, &levels, outcomes.as_ref(), &config, &step)?,
    };

    if let Some(shard) = options.shard {
        let name = partial::file_name(shard);
        let bytes = partial::encode(&meta, shard, &sweep)?;
        add_file(&out_dir, &name, &bytes, options.force)?;
        let out = out_dir;
        let summary = format!(
            "Shard {}/{} of the power sweep of {}: {} of {} replications per n (n = {}).\n\
             Partial results written to {}; add the shards up with: study power --merge DIR…\n",
            shard.index,
            shard.count,
            meta.study,
            shard.len(meta.reps),
            meta.reps,
            join(&meta.ns),
            out.join(name).display()
        );
        return Ok(PowerReport { out, rows: Vec::new(), summary });
    }
    let staged = staged.ok_or_else(|| StudyError::Internal("a sweep without a report folder".into()))?;
    let rows = staged.fill(|dir| write_report(dir, &meta, &sweep))?;
    let out = staged.commit()?;
    let summary = summary_text(&meta, &rows, &out);
    Ok(PowerReport { out, rows, summary })
}

/// The study's cohorts for `study power` and `study check --seeds`
/// ([`registry::power_cohort`]); for a plan of several factors, or one
/// with times to an event or binary outcomes, they also give their
/// analysed table, simulated by the model as `study run` does
/// ([`crate::power::CohortTable`]).
pub fn cohort(file: &StudyFile) -> StudyResult<PowerCohort> {
    let cohort = registry::power_cohort(file)?;
    let needs_table = file.analysis.factorial().is_some() || OutcomeTests::of_file(file).is_some();
    if !needs_table || cohort.has_table() {
        return Ok(cohort);
    }
    let model = registry::find(&file.study.model)
        .ok_or_else(|| StudyError::Internal(format!("no model \"{}\"", file.study.model)))?;
    Ok(cohort.with_table(Box::new(SimulatedTable { file: file.clone(), model })))
}

/// A model's analysed table of a simulated cohort.
struct SimulatedTable {
    file: StudyFile,
    model: &'static dyn crate::models::StudyModel,
}

impl CohortTable for SimulatedTable {
    fn table(&self, seed: u64, n: usize) -> PowerResult<Table> {
        let tables = self.model.simulate(&self.file, seed, n, None).map_err(|e| PowerError::Output(e.to_string()))?;
        tables.table(tables.analysis_table).ok_or_else(|| {
            PowerError::Internal(format!("the simulation produced no '{}' table", tables.analysis_table))
        })
    }
}

/// The factors of a factorial plan as [`SweepMeta::factors`] lists them.
fn factor_names(plan: &FactorialPlan) -> Vec<String> {
    plan.factors
        .iter()
        .map(|f| {
            let role = match f.role {
                Role::Within => "within",
                Role::Between => "between",
            };
            format!("{} ({role})", f.name)
        })
        .collect()
}

/// The default folder of a study's power report: `reports/<study>-power`.
pub fn default_out(study: &str) -> PathBuf {
    Path::new("reports").join(format!("{study}-power"))
}

fn merge(options: &PowerOptions) -> StudyResult<PowerReport> {
    let files = partial::find_partials(&options.merge)?;
    let (meta, sweep) = partial::merge(&files)?;
    let out_dir = match &options.out {
        Some(out) => out.clone(),
        None if is_folder_name(&meta.study) => default_out(&meta.study),
        None => {
            return Err(StudyError::data(
                &files[0],
                format!("names the study \"{}\", which is not a folder name; give --out", meta.study),
            ))
        }
    };
    let staged = StagedDir::with_inputs(&out_dir, options.force, &files)?;
    let rows = staged.fill(|dir| write_report(dir, &meta, &sweep))?;
    let out = staged.commit()?;
    let summary = summary_text(&meta, &rows, &out);
    Ok(PowerReport { out, rows, summary })
}

/// `power.json`.
#[derive(Serialize)]
struct PowerJson<'a> {
    command: &'static str,
    version: &'static str,
    sweep: &'a SweepMeta,
    /// How replication r of size n is seeded.
    seeding: &'static str,
    rows: &'a [PowerRow],
}

/// Writes power.csv, power.json and power_curve.png into `dir`.
fn write_report(dir: &Path, meta: &SweepMeta, sweep: &Sweep) -> StudyResult<Vec<PowerRow>> {
    let rows = summarise(sweep)?;
    let csv = dir.join("power.csv");
    std::fs::write(&csv, power_csv(&rows)).map_err(|e| StudyError::io(&csv, e))?;
    let json = PowerJson {
        command: "power",
        version: env!("CARGO_PKG_VERSION"),
        sweep: meta,
        seeding: "replication r of size n: seed splitmix64(splitmix64(splitmix64(seed) xor n) xor r)",
        rows: &rows,
    };
    let text = serde_json::to_string_pretty(&json).map_err(|e| StudyError::Internal(format!("power.json: {e}")))?;
    let path = dir.join("power.json");
    std::fs::write(&path, text + "\n").map_err(|e| StudyError::io(&path, e))?;
    figure(&dir.join("power_curve.png"), meta, &rows)?;
    super::power_ranks::figure(&dir.join("power_rank_tests.png"), meta, &rows)?;
    super::power_outcomes::figure(&dir.join("power_outcomes.png"), meta, &rows)?;
    Ok(rows)
}

/// The label of a plotted row (omnibus tests and correlations), else `None`.
fn curve_label(row: &PowerRow) -> Option<String> {
    let kind = kinds::kind(&row.analysis)?;
    if kind.omnibus {
        Some(row.metric.clone())
    } else if super::power_ranks::is_rank_omnibus(row) {
        Some(format!("{} ({})", row.metric, super::power_ranks::compared_test(row).unwrap_or_default()))
    } else if kind == &kinds::factorial::FACTORIAL_ANOVA {
        Some(format!("{}: {}", row.metric, row.a))
    } else if kind == &kinds::correlation::PEARSON {
        Some(format!("{} (Pearson)", row.metric))
    } else if kind == &kinds::correlation::SPEARMAN {
        Some(format!("{} (Spearman)", row.metric))
    } else {
        None
    }
}

/// The most curves of a factorial sweep's figure (whole metrics: all the
/// effects of each shown metric).
const MAX_FACTORIAL_CURVES: usize = 12;

fn figure(path: &Path, meta: &SweepMeta, rows: &[PowerRow]) -> StudyResult<()> {
    let mut series: Vec<PowerSeries> = Vec::new();
    for row in rows {
        let Some(label) = curve_label(row) else { continue };
        if !row.power.is_finite() {
            continue;
        }
        let point = PowerPoint { n: row.n as f64, power: row.power, ci_low: row.ci_low, ci_high: row.ci_high };
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(point),
            None => series.push(PowerSeries { label, points: vec![point] }),
        }
    }
    if series.is_empty() {
        return Ok(());
    }
    // a factorial sweep has a curve per effect of every metric: the figure
    // keeps the metrics whose curves fit its legend, power.csv has them all
    let mut shown = String::new();
    if rows.first().is_some_and(|r| r.analysis == "factorial_anova") && series.len() > MAX_FACTORIAL_CURVES {
        let per_metric = series.len() / rows.iter().map(|r| &r.metric).collect::<std::collections::BTreeSet<_>>().len();
        let keep = (MAX_FACTORIAL_CURVES / per_metric.max(1)).max(1) * per_metric.max(1);
        shown = format!("; the first {} of {} curves, all in power.csv", keep.min(series.len()), series.len());
        series.truncate(keep);
    }
    let labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
    let style = FigureStyle::new(&labels)?;
    let omnibus = match rows.first().map(|r| r.analysis.as_str()) {
        Some("rm_anova") => "repeated-measures ANOVA (GG-corrected p)",
        Some("welch_t") => "Welch t-test",
        Some("anova") => "one-way ANOVA",
        Some("factorial_anova") => "factorial ANOVA, every effect",
        _ => "omnibus test",
    };
    let correlations = if rows.iter().any(|r| r.analysis == "pearson") { " and the correlations" } else { "" };
    let fig = PowerCurve {
        labels: Labels::new(
            format!(
                "Power by simulation, {}: {omnibus} per metric{correlations} (α = {}, {} cohorts per n{shown})",
                meta.study, meta.alpha, meta.reps
            ),
            "Participants (n)",
            "Power (share of cohorts with p < α)",
        ),
        series,
        target: Some(TARGET_POWER),
        target_label: "80 % power".into(),
    };
    power_curve(path, &style, &fig)?;
    Ok(())
}

fn join(ns: &[usize]) -> String {
    ns.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
}

/// A row's label in the printed summary: test, metric (and the effect of
/// a factorial ANOVA, the grouping of an outcome test) and the p-value field.
fn row_label(r: &PowerRow) -> String {
    if r.analysis == kinds::factorial::FACTORIAL_ANOVA.name || super::power_outcomes::label(r).is_some() {
        format!("{} {}: {} ({})", r.analysis, r.metric, r.a, r.field)
    } else {
        format!("{} {} ({})", r.analysis, r.metric, r.field)
    }
}

/// The printed summary: power of every omnibus test and correlation per n;
/// pairs are counted, not listed; tests that failed on some cohorts noted.
fn summary_text(meta: &SweepMeta, rows: &[PowerRow], out: &Path) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let design = if meta.factors.is_empty() {
        format!(
            "{} design, levels: {}",
            match meta.design {
                crate::data::Design::Within => "within",
                crate::data::Design::Between => "between",
            },
            meta.levels.join(", ")
        )
    } else {
        format!("factors: {}", meta.factors.join(" × "))
    };
    let _ = writeln!(
        s,
        "Power by simulation, {} ({design}): {} cohorts per n, α = {}, seed {}",
        meta.study, meta.reps, meta.alpha, meta.seed
    );
    let shown: Vec<&PowerRow> =
        rows.iter().filter(|r| curve_label(r).is_some() || super::power_outcomes::label(r).is_some()).collect();
    let mut labels: Vec<String> = Vec::new();
    for r in &shown {
        let label = row_label(r);
        if !labels.contains(&label) {
            labels.push(label);
        }
    }
    let width = labels.iter().map(|l| l.chars().count()).max().unwrap_or(4).max(4);
    let _ = write!(s, "\n{:<width$}", "test");
    for n in &meta.ns {
        let _ = write!(s, "  {:>6}", format!("n={n}"));
    }
    s.push('\n');
    for label in &labels {
        let _ = write!(s, "{label:<width$}");
        for n in &meta.ns {
            let power = shown
                .iter()
                .find(|r| r.n == *n && row_label(r) == *label)
                .map(|r| format!("{:.3}", r.power))
                .unwrap_or_default();
            let _ = write!(s, "  {power:>6}");
        }
        s.push('\n');
    }
    let pairs =
        rows.iter().filter(|r| r.analysis == kinds::posthoc::TUKEY.name && Some(&r.n) == meta.ns.first()).count();
    if pairs > 0 {
        let _ = writeln!(s, "\nplus {pairs} Tukey-adjusted pairwise comparisons per n: see power.csv");
    }
    let mut failed: Vec<String> = Vec::new();
    for r in rows.iter().filter(|r| r.failed > 0) {
        let what = match (r.a.is_empty(), r.b.is_empty()) {
            (true, _) => r.metric.clone(),
            (false, true) => format!("{} {}", r.metric, r.a),
            (false, false) => format!("{} {} − {}", r.metric, r.a, r.b),
        };
        failed.push(format!("{} {what} at n = {}: {} of {}", r.analysis, r.n, r.failed, r.reps));
    }
    if !failed.is_empty() {
        let _ = writeln!(
            s,
            "\nTests that could not be computed on some cohorts (e.g. a metric without variance), counted as not significant:"
        );
        for f in failed.iter().take(12) {
            let _ = writeln!(s, "  {f}");
        }
        if failed.len() > 12 {
            let _ = writeln!(s, "  … and {} more (power.json lists every row's count)", failed.len() - 12);
        }
    }
    let _ = writeln!(s, "\nReport written to {}", out.display());
    s
}

/// A progress bar on stderr for [`power_with_progress`]: replications done
/// of all, elapsed and remaining time. Draws only when stderr is a terminal
/// and `wanted`.
pub struct TerminalProgress {
    bar: Option<indicatif::ProgressBar>,
}

impl TerminalProgress {
    /// A bar if `wanted` and stderr is a terminal, else a no-op.
    pub fn new(wanted: bool) -> TerminalProgress {
        use std::io::IsTerminal;
        if !wanted || !std::io::stderr().is_terminal() {
            return TerminalProgress { bar: None };
        }
        let bar = indicatif::ProgressBar::with_draw_target(Some(0), indicatif::ProgressDrawTarget::stderr());
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cohorts  {elapsed_precise} (~{eta} left)")
        {
            bar.set_style(style);
        }
        TerminalProgress { bar: Some(bar) }
    }

    /// Feeds one progress event to the bar.
    pub fn update(&self, event: PowerProgress) {
        if let Some(bar) = &self.bar {
            match event {
                PowerProgress::Start { total } => bar.set_length(total),
                PowerProgress::Step => bar.inc(1),
            }
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
