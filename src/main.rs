//! The `study` command line: parses arguments, calls the library, maps errors
//! to exit codes (0 success, 1 a check found a difference, 2 bad input or usage).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use study::analysis::AnalysisPlan;
use study::commands::analyze::{analyze, default_out, AnalyzeOptions};
use study::commands::run::{run_with_progress, RunOptions};
use study::data::Design;
use study::StudyError;

/// Simulate and analyse human–robot-interaction studies.
#[derive(Parser)]
#[command(name = "study", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Analyse a long-format CSV: RM-ANOVA and Tukey (within), t-tests or ANOVA (between), α, correlations.
    Analyze(AnalyzeArgs),
    /// Simulate a study's cohort from its study file, analyse it and write the report.
    Run(RunArgs),
}

#[derive(Args)]
struct RunArgs {
    /// The study file (e.g. studies/handover.toml).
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
}

#[derive(Args)]
struct AnalyzeArgs {
    /// Long-format CSV: one row per participant × level (within) or per participant (between).
    data: PathBuf,
    /// Whether the factor varies within or between participants.
    #[arg(long, value_enum)]
    design: Design,
    /// Column naming the participant.
    #[arg(long)]
    subject: String,
    /// Column naming the level of the factor.
    #[arg(long)]
    factor: String,
    /// Metric columns to analyse, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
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
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

fn run_analyze(args: AnalyzeArgs) -> Result<(), StudyError> {
    if !args.correlate.is_empty() && args.correlate.len() != 2 {
        return Err(StudyError::Usage(format!(
            "--correlate takes two columns, X,Y; got {}",
            args.correlate.join(",")
        )));
    }
    let correlate = match args.correlate.as_slice() {
        [x, y] => vec![(x.clone(), y.clone())],
        _ => Vec::new(),
    };
    let plan = AnalysisPlan {
        design: args.design,
        subject: args.subject,
        factor: args.factor,
        levels: (!args.levels.is_empty()).then_some(args.levels),
        describe_levels: Vec::new(),
        metrics: args.metrics,
        items: args.items,
        correlate,
        conf_level: args.conf_level,
        correlation_matrix: true,
        event_counts: false,
    };
    let out = args.out.unwrap_or_else(|| default_out(&args.data));
    let report = analyze(&AnalyzeOptions { data: args.data, plan, out, force: args.force })?;
    if !args.quiet {
        print!("{}", report.summary);
        println!("\nReport written to {}", report.out.display());
    }
    Ok(())
}

fn run_study(args: RunArgs) -> Result<(), StudyError> {
    let options = RunOptions {
        study: args.study,
        out: args.out,
        seed: args.seed,
        n: args.n,
        threads: args.threads,
        force: args.force,
    };
    let progress = Progress::new(!args.quiet);
    let report = run_with_progress(&options, &|step| progress.step(step));
    progress.finish();
    let report = report?;
    if !args.quiet {
        print!("{}", report.summary);
        println!("\nReport written to {}", report.out.display());
    }
    Ok(())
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze(args) => run_analyze(args),
        Command::Run(args) => run_study(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
