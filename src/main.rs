//! The `study` command line: parses arguments, calls the library, maps errors
//! to exit codes (0 success, 1 a check found a difference, 2 bad input or usage,
//! 3 an internal error).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use study::analysis::families::Tests;
use study::analysis::AnalysisPlan;
use study::commands::analyze::{analyze, default_out, AnalyzeOptions, InputOptions};
use study::commands::run::{run_with_progress, RunOptions};
use study::data::Design;
use study::StudyError;

/// Simulate and analyse human–robot-interaction studies.
#[derive(Parser)]
#[command(name = "study", version = VERSION, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct ValidateArgs {
    /// The study file (e.g. studies/handover.toml), or a shipped study by name (handover).
    study: PathBuf,
    #[command(flatten)]
    profile: ProfileArg,
}

/// `--profile NAME`: a profile of the study file (`[profile.NAME]`).
#[derive(Args)]
struct ProfileArg {
    /// Apply the study file's profile NAME ([profile.NAME] tables override the file's).
    #[arg(long, value_name = "NAME")]
    profile: Option<String>,
}

fn run_validate(args: ValidateArgs) -> Result<(), StudyError> {
    let report = study::commands::validate::validate_profile(&locate(&args.study), args.profile.profile.as_deref())?;
    say(&format!("{}\n", report.summary));
    Ok(())
}

#[derive(Subcommand)]
enum Command {
    /// Analyse a long-format CSV: RM-ANOVA and Tukey (within), t-tests or ANOVA (between), α, correlations.
    Analyze(Box<AnalyzeArgs>),
    /// Simulate a study's cohort from its study file, analyse it and write the report.
    Run(RunArgs),
    /// Parse and check a study file without running it: prints "ok: NAME (model, design, n = N)" or the error.
    Validate(ValidateArgs),
    #[command(
        about = "Render the figures, report.md and index.html of a report folder again from its files, without simulating again"
    )]
    Report {
        /** Report folder written by study run or study analyze. */
        dir: PathBuf,
        /** Print nothing but errors. */
        #[arg(long, short)]
        quiet: bool,
    },
    /// Compare a study's results with its baseline (exit 1 when a value moved beyond tolerance), or summarise them over seeds.
    Check(CheckArgs),
    /// Power of every test of the study's analysis plan at several cohort sizes, by simulation.
    Power(PowerArgs),
    /// List the shipped studies (run one by name: study run handover).
    List,
    /// Write a shipped study file to edit (never replaces a file).
    Init {
        /** The shipped study (see study list). */
        name: String,
        /** The file to write (default NAME.toml). */
        file: Option<PathBuf>,
    },
    /// Print a shell completion script (e.g. study completions bash > ~/.local/share/bash-completion/completions/study).
    Completions {
        /** The shell. */
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the JSON Schema of the study file, for editors (Taplo, VS Code's Even Better TOML).
    Schema,
    /// Add up the partial results that the shards of a sweep wrote into a folder (run, power, check --seeds).
    Merge {
        /** The folder the shards wrote into (or their .part files). */
        #[arg(required = true, value_name = "DIR")]
        inputs: Vec<PathBuf>,
        /** Where the merged output goes (run: default reports/<study>; power: reports/<study>-power; seeds: DIR). */
        #[arg(long)]
        out: Option<PathBuf>,
        /** Replace --out even if it is not a previous report of study. */
        #[arg(long)]
        force: bool,
        /** Print nothing but errors. */
        #[arg(long, short)]
        quiet: bool,
    },
    /// Print the manual page in roff (e.g. study man > study.1; man ./study.1).
    Man {
        /** A subcommand whose page to print instead (e.g. run). */
        subcommand: Option<String>,
    },
}

/// The file a study argument names: the path when it exists, else
/// `NAME.toml` or `studies/NAME.toml` for a bare name, else the argument
/// (read as the shipped study of that name, or reported as missing).
fn locate(arg: &std::path::Path) -> PathBuf {
    study::config::shipped::locate(arg)
}

/// The version line: the package version and, when built from a git
/// checkout, the commit.
const VERSION: &str = match option_env!("STUDY_COMMIT") {
    Some(_) => concat!(env!("CARGO_PKG_VERSION"), " (commit ", env!("STUDY_COMMIT"), ")"),
    None => env!("CARGO_PKG_VERSION"),
};

#[derive(Args)]
struct PowerArgs {
    /// The study file (e.g. studies/handover.toml); not with --merge.
    #[arg(required_unless_present = "merge")]
    study: Option<PathBuf>,
    /// Cohort sizes, comma-separated.
    #[arg(long = "n", value_delimiter = ',', default_values_t = study::commands::power::DEFAULT_NS)]
    n: Vec<usize>,
    /// Simulated cohorts (replications) per cohort size.
    #[arg(long, default_value_t = study::commands::power::DEFAULT_REPS)]
    reps: usize,
    /// Significance level: a replication counts as significant when p < alpha.
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    /// Seed of the sweep (overrides the study file's).
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (default: all cores); the output is the same for any number.
    #[arg(long)]
    threads: Option<usize>,
    /// Report folder (default: reports/<study name>-power).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only replications r ≡ I (mod N), shards numbered from 0, and write their raw results for study merge; "slurm" takes I and N from the Slurm job array.
    #[arg(long, value_name = "I/N|slurm")]
    shard: Option<String>,
    /// Add up the partial results of finished shards (their --out folders or .part files) into one report.
    #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["study", "shard", "seed", "n", "reps", "alpha", "threads", "profile"])]
    merge: Vec<PathBuf>,
    #[command(flatten)]
    profile: ProfileArg,
    /// Replace --out even if it is not a previous report of study.
    #[arg(long)]
    force: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct CheckArgs {
    /// The study file (e.g. studies/handover.toml), or a shipped study by name (handover).
    study: PathBuf,
    /// The baseline file (default: the study file's `baseline`, else tests/baselines/<study name>.json).
    #[arg(long)]
    baseline: Option<PathBuf>,
    /// Write the results as the new baseline after showing the differences.
    #[arg(long)]
    update: bool,
    /// Check the results.json of this report folder instead of running the study.
    #[arg(long)]
    run: Option<PathBuf>,
    /// Worker threads (default: all cores); the output is the same for any number.
    #[arg(long)]
    threads: Option<usize>,
    /// Run the study at these seeds (A..B, B excluded, or a comma list) and summarise every result with a p-value.
    #[arg(long, conflicts_with_all = ["baseline", "update", "run"])]
    seeds: Option<String>,
    /// With --seeds: folder to write seeds.csv into (with --shard: the folder the shards share).
    #[arg(long, requires = "seeds")]
    out: Option<PathBuf>,
    /// With --seeds: analyse only the seeds at positions p ≡ I (mod N) of the list and write their results into --out for study merge; "slurm" takes I and N from the Slurm job array.
    #[arg(long, value_name = "I/N|slurm", requires_all = ["seeds", "out"])]
    shard: Option<String>,
    #[command(flatten)]
    profile: ProfileArg,
}

#[derive(Args)]
struct RunArgs {
    /// The study file (e.g. studies/handover.toml), or a shipped study by name (handover).
    study: PathBuf,
    /// Report folder (default: reports/<study name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed of the simulation (overrides the study file).
    #[arg(long)]
    seed: Option<u64>,
    /// Number of participants (overrides the study file).
    #[arg(long)]
    n: Option<usize>,
    /// Worker threads (default: all cores); the output is the same for any number.
    #[arg(long)]
    threads: Option<usize>,
    /// Replace --out even if it is not a previous report of study.
    #[arg(long)]
    force: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
    #[command(flatten)]
    profile: ProfileArg,
    /// Simulate only participants ⌊I·n/N⌋ … ⌊(I+1)·n/N⌋ − 1 and write them into --out (default reports/<study>-shards) for study merge; "slurm" takes I and N from the Slurm job array.
    #[arg(long, value_name = "I/N|slurm")]
    shard: Option<String>,
}

/// `--design`: the command line's spelling of [`Design`].
#[derive(Clone, Copy, ValueEnum)]
enum DesignArg {
    /// Repeated measures: every participant contributes one row per level.
    Within,
    /// Independent groups: every participant contributes one row.
    Between,
}

impl From<DesignArg> for Design {
    fn from(d: DesignArg) -> Self {
        match d {
            DesignArg::Within => Design::Within,
            DesignArg::Between => Design::Between,
        }
    }
}

#[derive(Args)]
struct AnalyzeArgs {
    /// Long-format CSV (or TSV, ';'-separated, or a workbook: .xlsx, .xlsm, .xlsb, .xls, .ods): one row per participant × level (within) or per participant (between).
    data: PathBuf,
    /// Whether the factor varies within or between participants (one-factor form, with --factor; see --within/--between).
    #[arg(long, value_enum, requires = "factor", conflicts_with_all = ["within", "between"])]
    design: Option<DesignArg>,
    /// Column naming the participant.
    #[arg(long)]
    subject: Option<String>,
    /// Column naming the level of the factor (one-factor form; without it and without --within/--between: one row per unit, for --items, --scale, --correlate, --icc).
    #[arg(long, conflicts_with_all = ["within", "between"])]
    factor: Option<String>,
    #[command(flatten)]
    factorial: FactorialArgs,
    /// Metric columns to analyse, comma-separated.
    #[arg(long, value_delimiter = ',')]
    metrics: Vec<String>,
    /// Questionnaire item columns for Cronbach's α, comma-separated.
    #[arg(long, value_delimiter = ',')]
    items: Vec<String>,
    /// Two columns to correlate (Pearson and Spearman): X,Y.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    correlate: Vec<String>,
    /// Levels to analyse, in this order (default: all, in order of first appearance).
    #[arg(long, value_delimiter = ',')]
    levels: Vec<String>,
    /// Confidence level of the intervals.
    #[arg(long, default_value_t = 0.95)]
    conf_level: f64,
    /// Report folder (default: reports/<data file name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace --out even if it is not a previous report of study.
    #[arg(long)]
    force: bool,
    /// Numbers use a decimal comma (3,5) and fields are separated by ';', as spreadsheets export them in many locales.
    #[arg(long)]
    decimal_comma: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
    #[command(flatten)]
    families: TestFamilyArgs,
    #[command(flatten)]
    real: RealDataArgs,
    #[command(flatten)]
    outcomes: OutcomeArgs,
    #[command(flatten)]
    workbook: WorkbookArgs,
}

/// Workbook input and per-level correlations of `study analyze`.
#[derive(Args)]
struct WorkbookArgs {
    /// The sheet of a workbook data file (.xlsx, .xlsm, .xlsb, .xls, .ods) to analyse (default: the first).
    #[arg(long, value_name = "NAME")]
    sheet: Option<String>,
    /// With --correlate in a within design, also Pearson's r within each level (one row per participant), adjusted over the levels by --correlation-adjust.
    #[arg(long, requires = "correlate")]
    per_level: bool,
}

/// Times to an event and binary outcomes of `study analyze` (between design).
#[derive(Args)]
struct OutcomeArgs {
    /// A time to an event, TIME:EVENT (EVENT 1: it happened at TIME, 0: censored at TIME): Kaplan–Meier curves and the log-rank test over the levels of --factor; repeatable.
    #[arg(long, value_name = "TIME:EVENT")]
    survival: Vec<String>,
    /// Binary (0/1) outcome columns, comma-separated: Fisher's exact test (two levels) and Pearson's χ² over the levels of --factor.
    #[arg(long, value_delimiter = ',', value_name = "COL,…")]
    binary: Vec<String>,
}

impl OutcomeArgs {
    fn is_empty(&self) -> bool {
        self.survival.is_empty() && self.binary.is_empty()
    }
}

/// Which families of tests `study analyze` runs.
#[derive(Args)]
struct TestFamilyArgs {
    /// Run the rank-based tests beside the parametric ones, with the assumption checks (as --tests both).
    #[arg(long, conflicts_with = "tests")]
    nonparametric: bool,
    /// The families of tests: parametric (the default), nonparametric, or both (with the assumption checks).
    #[arg(long, value_enum)]
    tests: Option<TestsArg>,
    /// Run the assumption checks (Shapiro–Wilk, Levene / Brown–Forsythe, Games–Howell) beside the parametric tests.
    #[arg(long)]
    assumptions: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum TestsArg {
    Parametric,
    Nonparametric,
    Both,
}

impl TestFamilyArgs {
    fn tests(&self) -> Tests {
        let tests = match (self.nonparametric, self.tests) {
            (true, _) | (_, Some(TestsArg::Both)) => Tests::BOTH,
            (_, Some(TestsArg::Nonparametric)) => Tests::NONPARAMETRIC,
            _ => Tests::PARAMETRIC,
        };
        if self.assumptions {
            tests.with_assumptions()
        } else {
            tests
        }
    }
}

/// The factorial form of `study analyze`: several within and between factors.
#[derive(Args)]
#[group(skip)]
#[command(group(clap::ArgGroup::new("factorial_form").multiple(true).args(["within", "between"])))]
struct FactorialArgs {
    /// Within-subject factor columns, comma-separated (factorial form; with or instead of --between).
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    within: Vec<String>,
    /// Between-subject factor columns, comma-separated (factorial form).
    #[arg(long, value_delimiter = ',', value_name = "G")]
    between: Vec<String>,
    /// Several rows of a participant in one within cell: average them (afex's fun_aggregate = mean).
    #[arg(long, value_enum, requires = "factorial_form")]
    aggregate: Option<AggregateArg>,
    /// Type of the sums of squares: 3 (default) or 2 (between-subjects designs only).
    #[arg(long, value_parser = clap::value_parser!(u8).range(2..=3), requires = "factorial_form")]
    ss_type: Option<u8>,
    /// Model of the post-hoc contrasts: multivariate (default of the factorial form; each contrast its own SE, valid without sphericity) or univariate. With --design/--factor it switches to emmeans contrasts (multivariate with Holm or Bonferroni: paired t-tests).
    #[arg(long, value_enum)]
    posthoc_model: Option<PosthocModelArg>,
    /// Adjustment of the post-hoc contrasts within each family (default tukey).
    #[arg(long, value_enum)]
    adjust: Option<AdjustArg>,
    #[command(flatten)]
    ancova: AncovaArgs,
}

/// The ANCOVA of the factorial form.
#[derive(Args)]
#[group(skip)]
struct AncovaArgs {
    /// Numeric covariate columns of a between-subjects design, comma-separated (an ANCOVA: the covariates enter additively, the marginal means are adjusted to their means).
    #[arg(long, value_delimiter = ',', value_name = "X", requires = "between")]
    covariate: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum AggregateArg {
    /// The mean of the rows.
    Mean,
}

#[derive(Clone, Copy, ValueEnum)]
enum PosthocModelArg {
    /// emmeans' multivariate model (afex's default).
    Multivariate,
    /// emmeans' univariate model: pooled error strata, Satterthwaite df.
    Univariate,
}

#[derive(Clone, Copy, ValueEnum)]
enum AdjustArg {
    /// Tukey's studentized range.
    Tukey,
    /// Holm's step-down adjustment.
    Holm,
    /// Bonferroni's adjustment.
    Bonferroni,
}

/// `study analyze --within/--between`: the factorial analysis; also the
/// one-factor form (`one`: the factor, its role and levels) asked for
/// `--posthoc-model` or `--adjust`.
fn run_factorial_analyze(args: AnalyzeArgs, one: Option<(String, Design, Vec<String>)>) -> Result<(), StudyError> {
    use study::analysis::factorial::{Adjust, PosthocModel};
    use study::data::factorial::{Aggregate, FactorSpec, Role};
    let form = if one.is_some() {
        "--posthoc-model and --adjust analyse the metrics only"
    } else {
        "the factorial form (--within, --between) analyses the metrics"
    };
    let levels_given = one.is_none() && !args.levels.is_empty();
    for (flag, given) in
        [("--items", !args.items.is_empty()), ("--correlate", !args.correlate.is_empty()), ("--levels", levels_given)]
    {
        if given {
            return Err(StudyError::Usage(format!(
                "{flag} belongs to the one-factor form (--design, --factor); {form}"
            )));
        }
    }
    let Some(subject) = args.subject.clone() else {
        return Err(StudyError::Usage("--subject names the participant column; the factorial form needs it".into()));
    };
    if args.metrics.is_empty() {
        return Err(StudyError::Usage(format!("--metrics names the columns to analyse; {form}")));
    }
    if !args.families.tests().is_default() {
        return Err(StudyError::Usage(format!(
            "--nonparametric, --tests and --assumptions belong to the one-factor form; {form}"
        )));
    }
    if !args.real.wide.is_empty() || !args.real.scales.is_empty() || args.real.icc.is_some() {
        return Err(StudyError::Usage(format!("--wide, --scale and --icc belong to the one-factor form; {form}")));
    }
    if !matches!(args.real.missing, MissingArg::Listwise) || args.real.paired_anova {
        return Err(StudyError::Usage(format!(
            "--missing and --paired-anova belong to the one-factor form (this form leaves out incomplete \
             participants listwise and names them); {form}"
        )));
    }
    let f = args.factorial;
    let factors = match one {
        Some((name, design, levels)) => {
            let role = if design == Design::Within { Role::Within } else { Role::Between };
            vec![FactorSpec { name, role, levels: (!levels.is_empty()).then_some(levels) }]
        }
        None => f
            .within
            .iter()
            .map(|n| (n, Role::Within))
            .chain(f.between.iter().map(|n| (n, Role::Between)))
            .map(|(name, role)| FactorSpec { name: name.clone(), role, levels: None })
            .collect(),
    };
    let plan = study::analysis::FactorialPlan {
        subject,
        factors,
        metrics: args.metrics,
        aggregate: if f.aggregate.is_some() { Aggregate::Mean } else { Aggregate::None },
        ss_type: f.ss_type.unwrap_or(3),
        posthoc_model: match f.posthoc_model.unwrap_or(PosthocModelArg::Multivariate) {
            PosthocModelArg::Multivariate => PosthocModel::Multivariate,
            PosthocModelArg::Univariate => PosthocModel::Univariate,
        },
        adjust: match f.adjust.unwrap_or(AdjustArg::Tukey) {
            AdjustArg::Tukey => Adjust::Tukey,
            AdjustArg::Holm => Adjust::Holm,
            AdjustArg::Bonferroni => Adjust::Bonferroni,
        },
        conf_level: args.conf_level,
        covariates: f.ancova.covariate,
    };
    let out = args.out.unwrap_or_else(|| default_out(&args.data));
    let report = study::commands::analyze::analyze_factorial(&study::commands::analyze::FactorialOptions {
        data: args.data,
        plan,
        out,
        force: args.force,
        decimal_comma: args.decimal_comma,
        input: study::commands::analyze::InputOptions {
            delimiter: args.real.delimiter,
            no_figures: args.real.no_figures,
            sheet: args.workbook.sheet,
            ..Default::default()
        },
    })?;
    if !args.quiet {
        say(&format!("{}\nReport written to {}\n", report.summary, report.out.display()));
    }
    Ok(())
}

/// `--missing`: the command line's spelling of [`study::data::Missing`].
#[derive(Clone, Copy, ValueEnum)]
enum MissingArg {
    /// Each analysis leaves out the participants with a missing value in its columns, and names them.
    Listwise,
    /// As listwise, but a correlation matrix uses every pair's complete rows.
    Pairwise,
    /// A missing value is an error naming its row and line.
    Fail,
}

impl From<MissingArg> for study::data::Missing {
    fn from(m: MissingArg) -> Self {
        match m {
            MissingArg::Listwise => study::data::Missing::Listwise,
            MissingArg::Pairwise => study::data::Missing::Pairwise,
            MissingArg::Fail => study::data::Missing::Fail,
        }
    }
}

/// The flags of `study analyze` for real data files: missing values, the
/// file's layout, the paired design and the figures.
#[derive(Args)]
struct RealDataArgs {
    /// Missing values (empty cells, NA, NaN, N/A, NULL, …).
    #[arg(long, value_enum, default_value = "listwise")]
    missing: MissingArg,
    /// Field separator: ',', ';', 'tab' or '|' (default: detected from the header line).
    #[arg(long, value_parser = study::data::delimiter::parse)]
    delimiter: Option<u8>,
    /// A wide file: these columns are the levels of the within factor --factor names (one row per participant; --metrics names the value).
    #[arg(long, value_delimiter = ',', value_name = "COL1,COL2,…")]
    wide: Vec<String>,
    /// With two within levels, report the repeated-measures ANOVA (F = t², same p) beside the paired t-test.
    #[arg(long)]
    paired_anova: bool,
    /// Write no figures (report.md and index.html only), for batch use.
    #[arg(long)]
    no_figures: bool,
    /// A questionnaire scale, NAME=ITEM1,ITEM2,-ITEM3 ('-' reverse-keys an item on the scale's range); repeatable.
    #[arg(long = "scale", value_name = "NAME=I1,I2,-I3")]
    scales: Vec<String>,
    /// Intraclass correlations of the one metric: this column names the rater, --subject the rated target.
    #[arg(long, value_name = "RATER_COLUMN")]
    icc: Option<String>,
    /// Adjust the correlation matrix's p-values over its pairs (R's p.adjust); the heat map's stars use them.
    #[arg(long, value_enum)]
    correlation_adjust: Option<CorrelationAdjustArg>,
}

/// `--correlation-adjust`: the command line's spelling of [`study::stats::pairwise::PAdjust`].
#[derive(Clone, Copy, ValueEnum)]
enum CorrelationAdjustArg {
    /// Holm's step-down adjustment.
    Holm,
    /// Bonferroni's adjustment.
    Bonferroni,
}

impl From<CorrelationAdjustArg> for study::stats::pairwise::PAdjust {
    fn from(a: CorrelationAdjustArg) -> Self {
        match a {
            CorrelationAdjustArg::Holm => study::stats::pairwise::PAdjust::Holm,
            CorrelationAdjustArg::Bonferroni => study::stats::pairwise::PAdjust::Bonferroni,
        }
    }
}

/// The plan of an analysis without a factor (`--items`, `--scale`,
/// `--correlate`, `--icc` or `--metrics` alone): one row per unit.
fn unit_plan(
    args: &AnalyzeArgs,
    correlate: &[(String, String)],
) -> Result<study::analysis::unitwise::UnitPlan, StudyError> {
    let scales = args
        .real
        .scales
        .iter()
        .map(|s| study::analysis::unitwise::Scale::parse(s))
        .collect::<Result<Vec<_>, String>>()
        .map_err(StudyError::Usage)?;
    if args.items.is_empty()
        && scales.is_empty()
        && correlate.is_empty()
        && args.real.icc.is_none()
        && args.metrics.is_empty()
    {
        return Err(StudyError::Usage(
            "nothing to analyse: name a factor (--design, --subject, --factor, --metrics), or without one \
             --items, --scale, --correlate, --icc or --metrics"
                .into(),
        ));
    }
    Ok(study::analysis::unitwise::UnitPlan {
        subject: args.subject.clone(),
        metrics: args.metrics.clone(),
        items: args.items.clone(),
        scales,
        correlate: correlate.to_vec(),
        icc_rater: args.real.icc.clone(),
        conf_level: args.conf_level,
        missing: args.real.missing.into(),
        correlation_adjust: args.real.correlation_adjust.map(Into::into),
    })
}

fn run_analyze(args: AnalyzeArgs) -> Result<(), StudyError> {
    let factorial = args.factorial.posthoc_model.is_some() || args.factorial.adjust.is_some();
    if !args.outcomes.is_empty() && (args.factor.is_none() || factorial) {
        return Err(StudyError::Usage(
            "--survival and --binary compare the groups of one between factor (the one-factor form): give --design between, --subject and --factor".into(),
        ));
    }
    if !args.factorial.within.is_empty() || !args.factorial.between.is_empty() {
        return run_factorial_analyze(args, None);
    }
    if let (Some(design), Some(factor)) = (args.design, args.factor.clone()) {
        if args.factorial.posthoc_model.is_some() || args.factorial.adjust.is_some() {
            let levels = args.levels.clone();
            return run_factorial_analyze(args, Some((factor, design.into(), levels)));
        }
    }
    if !args.correlate.is_empty() && args.correlate.len() != 2 {
        return Err(StudyError::Usage(format!("--correlate takes two columns, X,Y; got {}", args.correlate.join(","))));
    }
    let correlate = match args.correlate.as_slice() {
        [x, y] => vec![(x.clone(), y.clone())],
        _ => Vec::new(),
    };
    let units = match &args.factor {
        None => Some(unit_plan(&args, &correlate)?),
        Some(_) => None,
    };
    if units.is_none() {
        let lacking: Vec<&str> = [
            ("--design", args.design.is_none()),
            ("--subject", args.subject.is_none()),
            ("--metrics", args.metrics.is_empty() && args.outcomes.is_empty()),
        ]
        .into_iter()
        .filter_map(|(flag, absent)| absent.then_some(flag))
        .collect();
        if !lacking.is_empty() {
            return Err(StudyError::Usage(format!("--factor needs {} too", lacking.join(" and "))));
        }
        if !args.real.scales.is_empty() || args.real.icc.is_some() {
            return Err(StudyError::Usage("--scale and --icc analyse one row per unit: leave out --factor".into()));
        }
    }
    if args.workbook.per_level && (units.is_some() || !matches!(args.design, Some(DesignArg::Within))) {
        return Err(StudyError::Usage(
            "--per-level correlates the --correlate pair within each level of a within factor: give --design within and --factor"
                .into(),
        ));
    }
    let plan = AnalysisPlan {
        design: args.design.map_or(Design::Between, Design::from),
        subject: args.subject.clone().unwrap_or_default(),
        factor: args.factor.clone().unwrap_or_default(),
        levels: (!args.levels.is_empty()).then_some(args.levels),
        describe_levels: Vec::new(),
        metrics: args.metrics.clone(),
        items: args.items.clone(),
        correlate,
        conf_level: args.conf_level,
        correlation_matrix: true,
        event_counts: false,
        tests: args.families.tests(),
        choices: study::analysis::choices::Choices {
            missing: args.real.missing.into(),
            paired_anova: args.real.paired_anova,
            correlation_adjust: args.real.correlation_adjust.map(Into::into),
            per_level_correlations: args.workbook.per_level,
        },
        survival: args
            .outcomes
            .survival
            .iter()
            .map(|s| study::analysis::survival::SurvivalSpec::parse(s))
            .collect::<Result<_, _>>()
            .map_err(|e| StudyError::Usage(format!("--survival: {e}")))?,
        binary: args.outcomes.binary.clone(),
    };
    if let Some((field, message)) = study::analysis::survival::fault(&plan) {
        let flag = field.split('[').next().unwrap_or_default();
        return Err(StudyError::Usage(format!("--{flag}: {message}")));
    }
    // The study file's checks of `[analysis]`, named by the flag here.
    if let Some(fault) = plan.fault() {
        return Err(StudyError::Usage(format!("--{}: {}", fault.list().replace('_', "-"), fault.message())));
    }
    let out = args.out.unwrap_or_else(|| default_out(&args.data));
    let input = InputOptions {
        delimiter: args.real.delimiter,
        wide: args.real.wide,
        no_figures: args.real.no_figures,
        units,
        sheet: args.workbook.sheet,
    };
    let report = analyze(&AnalyzeOptions {
        data: args.data,
        plan,
        out,
        force: args.force,
        decimal_comma: args.decimal_comma,
        input,
    })?;
    if !args.quiet {
        say(&format!("{}\nReport written to {}\n", report.summary, report.out.display()));
    }
    Ok(())
}

fn run_study(args: RunArgs) -> Result<(), StudyError> {
    let shard = args.shard.as_deref().map(study::commands::shard::parse_shard).transpose()?;
    let options = RunOptions {
        study: locate(&args.study),
        out: args.out,
        seed: args.seed,
        n: args.n,
        threads: args.threads,
        force: args.force,
        profile: args.profile.profile,
        shard,
    };
    let progress = Progress::new(!args.quiet);
    let report = run_with_progress(&options, &|step| progress.step(step));
    progress.finish();
    let report = report?;
    if !args.quiet && shard.is_some() {
        say(&report.summary);
    } else if !args.quiet {
        say(&format!("{}\nReport written to {}\n", report.summary, report.out.display()));
    }
    Ok(())
}

fn run_power(args: PowerArgs) -> Result<(), StudyError> {
    use study::commands::power::{power_with_progress, PowerOptions, TerminalProgress};
    let shard = args.shard.as_deref().map(study::commands::shard::parse_shard).transpose()?;
    let options = PowerOptions {
        study: args.study.as_deref().map(locate),
        ns: args.n,
        reps: args.reps,
        alpha: args.alpha,
        seed: args.seed,
        threads: args.threads,
        out: args.out,
        shard,
        merge: args.merge,
        force: args.force,
        profile: args.profile.profile,
    };
    let progress = TerminalProgress::new(!args.quiet);
    let report = power_with_progress(&options, &|event| progress.update(event));
    progress.finish();
    let report = report?;
    if !args.quiet {
        say(&report.summary);
    }
    Ok(())
}

fn run_check(args: CheckArgs) -> ExitCode {
    use study::commands::check::{check, check_seeds, CheckOptions, SeedsOptions};
    let profile = args.profile.profile;
    let result = match args.seeds {
        Some(seeds) => study::check::seeds::parse_seeds(&seeds)
            .map_err(|e| StudyError::Usage(format!("--seeds: {e}")))
            .and_then(|seeds| {
                let shard = args.shard.as_deref().map(study::commands::shard::parse_shard).transpose()?;
                check_seeds(&SeedsOptions {
                    study: locate(&args.study),
                    seeds,
                    threads: args.threads,
                    out: args.out,
                    profile,
                    shard,
                })
            })
            .map(|report| {
                say(&report.text);
                0
            }),
        None => check(&CheckOptions {
            study: locate(&args.study),
            baseline: args.baseline,
            update: args.update,
            run: args.run,
            threads: args.threads,
            profile,
        })
        .map(|report| {
            say(&report.text);
            report.outcome.exit_code()
        }),
    };
    match result {
        Ok(code) => ExitCode::from(code as u8),
        Err(e) => {
            complain(&format!("error: {e}"));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Writes `text` to standard output. A reader that has gone away (`study …
/// | head`) is not an error, as for other command-line tools: the work is
/// done by the time anything is printed, so the rest of the text is dropped
/// and the command ends with its own exit code (`check` still exits 1 on a
/// difference). Any other failure to write is an error.
fn say(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            return;
        }
        complain(&format!("error: cannot write to standard output: {e}"));
        std::process::exit(2);
    }
}

/// Writes a message line to standard error; a closed standard error is
/// ignored (there is nowhere left to say it).
fn complain(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// A spinner on stderr naming the current step; it appears only on a
/// terminal and only once the command has run for a second.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(wanted: bool) -> Progress {
        use std::io::IsTerminal;
        if !wanted || !std::io::stderr().is_terminal() {
            return Progress { bar: None };
        }
        let bar = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::hidden());
        if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {elapsed} {msg}") {
            bar.set_style(style);
        }
        let shown = bar.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs(1));
            if !shown.is_finished() {
                shown.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                shown.enable_steady_tick(std::time::Duration::from_millis(120));
            }
        });
        Progress { bar: Some(bar) }
    }

    fn step(&self, message: &str) {
        if let Some(bar) = &self.bar {
            bar.set_message(message.to_string());
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// The manual page of `study` (or of one subcommand, as `study-NAME`), in
/// roff, on stdout.
fn write_man(subcommand: Option<String>) -> Result<(), StudyError> {
    let command = <Cli as clap::CommandFactory>::command();
    let page = match subcommand {
        None => command,
        Some(name) => {
            let names: Vec<String> = command.get_subcommands().map(|c| c.get_name().to_string()).collect();
            let Some(sub) = command.find_subcommand(&name) else {
                return Err(StudyError::Usage(format!("no subcommand \"{name}\"; subcommands: {}", names.join(", "))));
            };
            // The page is made once per process: its name may live as long.
            sub.clone().name(&*format!("study-{name}").leak())
        }
    };
    let mut out = Vec::new();
    clap_mangen::Man::new(page).render(&mut out).map_err(|e| StudyError::Output(format!("man page: {e}")))?;
    say(&String::from_utf8_lossy(&out));
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze(args) => run_analyze(*args),
        Command::Run(args) => run_study(args),
        Command::Report { dir, quiet } => study::commands::report::report(&dir).map(|r| {
            if !quiet {
                say(&r.summary)
            }
        }),
        Command::Check(args) => return run_check(args),
        Command::Validate(args) => run_validate(args),
        Command::Power(args) => run_power(args),
        Command::List => study::commands::list::list().map(|text| say(&text)),
        Command::Init { name, file } => study::commands::init::init(&name, file.as_deref()).map(|path| {
            say(&format!("Wrote {}; run it with: study run {}\n", path.display(), path.display()));
        }),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut <Cli as clap::CommandFactory>::command(), "study", &mut script);
            say(&String::from_utf8_lossy(&script));
            Ok(())
        }
        Command::Man { subcommand } => write_man(subcommand),
        Command::Schema => {
            say(&study::models::registry::study_schema_text());
            Ok(())
        }
        Command::Merge { inputs, out, force, quiet } => {
            let options = study::commands::merge::MergeOptions { inputs, out, force };
            study::commands::merge::merge(&options).map(|text| {
                if !quiet {
                    say(&text);
                }
            })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            complain(&format!("error: {e}"));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
