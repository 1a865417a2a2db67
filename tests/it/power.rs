//! `study power`: the rows and values of power.csv, byte-identical output for
//! any thread count and any split into shards, clear errors for bad
//! arguments, and the fast path giving exactly the p-values of `run_plan`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use study::analysis::{kinds, run_plan, AnalysisRecord};
use study::commands::run::simulate_tables;
use study::models::{load_study, registry};
use study::power::sweep::Compact;
use study::power::{evaluate, evaluate_decisions, replication_seed, run_sweep, tests, Shard, SweepConfig, Tally};

fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).output().expect("the binary runs")
}

fn run_ok(args: &[&str]) -> Output {
    let o = study(args);
    assert!(o.status.success(), "study {}: {}", args.join(" "), String::from_utf8_lossy(&o.stderr));
    o
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn power_csv_has_one_row_per_test_and_size_with_shares_in_the_unit_interval() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    let handover = shipped("handover.toml");
    run_ok(&["power", path(&handover), "--n", "6,9", "--reps", "24", "--quiet", "--out", path(&out)]);
    let text = String::from_utf8(read(&out.join("power.csv"))).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("n,analysis,metric,a,b,field,reps,significant,power,ci_low,ci_high,median_effect,median_statistic")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 11 metrics × (RM-ANOVA + 6 Tukey pairs) + Pearson + Spearman, for each of 2 sizes
    assert_eq!(rows.len(), 2 * (11 * 7 + 2));
    assert!(rows.iter().all(|r| r.len() == 13));
    assert_eq!(rows.iter().filter(|r| r[0] == "6").count(), 79);
    assert_eq!(rows.iter().filter(|r| r[1] == "rm_anova" && r[5] == "p_gg").count(), 22);
    assert_eq!(rows.iter().filter(|r| r[1] == "tukey" && r[5] == "p_adj").count(), 132);
    let first_pair = rows.iter().find(|r| r[1] == "tukey").unwrap();
    assert_eq!((first_pair[2], first_pair[3], first_pair[4]), ("performance_rate", "patient", "impatient"));
    assert!(rows.iter().any(|r| r[1] == "pearson" && r[2] == "stability vs performance_rate"));
    for r in &rows {
        assert_eq!(r[6], "24");
        let significant: u64 = r[7].parse().unwrap();
        let power: f64 = r[8].parse().unwrap();
        let (lo, hi): (f64, f64) = (r[9].parse().unwrap(), r[10].parse().unwrap());
        assert!(significant <= 24);
        assert!((power - significant as f64 / 24.0).abs() < 1e-6, "{r:?}");
        assert!((0.0..=1.0).contains(&power) && (0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&hi), "{r:?}");
        assert!(lo <= power && power <= hi && hi - lo > 0.0, "{r:?}");
        if r[1] == "rm_anova" {
            let eta: f64 = r[11].parse().unwrap();
            assert!((0.0..=1.0).contains(&eta), "{r:?}");
        }
    }
    // the metric the model moves most strongly is found more often at the larger size
    let conv = |n: &str| -> f64 {
        rows.iter().find(|r| r[0] == n && r[1] == "rm_anova" && r[2] == "avg_convergence").unwrap()[8].parse().unwrap()
    };
    assert!(conv("9") >= conv("6") && conv("9") > 0.5);
    assert!(out.join("power_curve.png").is_file());
    let png = read(&out.join("power_curve.png"));
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn a_between_design_tracks_the_welch_t_test() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("p");
    let transparency = shipped("transparency.toml");
    run_ok(&["power", path(&transparency), "--n", "12", "--reps", "10", "--quiet", "--out", path(&out)]);
    let text = String::from_utf8(read(&out.join("power.csv"))).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6, "{text}");
    assert!(rows.iter().all(|r| r[1] == "welch_t" && r[3] == "C1" && r[4] == "C2" && r[5] == "p"), "{text}");
}

#[test]
fn the_same_seed_gives_the_same_bytes_for_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    let args = ["--n", "5,7", "--reps", "30", "--seed", "99", "--quiet"];
    for (dir, threads) in [(&one, "1"), (&two, "2")] {
        let mut a = vec!["power", path(&handover), "--threads", threads, "--out", path(dir)];
        a.extend(args);
        run_ok(&a);
    }
    for file in ["power.csv", "power.json", "power_curve.png"] {
        assert_eq!(read(&one.join(file)), read(&two.join(file)), "{file} differs between 1 and 2 threads");
    }
    // another seed gives other cohorts
    let other = tmp.path().join("other");
    run_ok(&[
        "power",
        path(&handover),
        "--n",
        "5,7",
        "--reps",
        "30",
        "--seed",
        "100",
        "--quiet",
        "--out",
        path(&other),
    ]);
    assert_ne!(read(&one.join("power.csv")), read(&other.join("power.csv")));
}

#[test]
fn shards_merge_to_exactly_the_unsharded_result() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let common = ["--n", "5,8", "--reps", "25", "--seed", "7", "--quiet"];
    let whole = tmp.path().join("whole");
    let mut a = vec!["power", path(&handover), "--out", path(&whole)];
    a.extend(common);
    run_ok(&a);
    let mut shard_dirs = Vec::new();
    for i in 0..3 {
        let dir = tmp.path().join(format!("shard{i}"));
        let spec = format!("{i}/3");
        let mut a = vec!["power", path(&handover), "--shard", &spec, "--threads", "1", "--out", path(&dir)];
        a.extend(common);
        run_ok(&a);
        assert!(dir.join(format!("power-shard-{i}-of-3.part")).is_file());
        assert!(!dir.join("power.csv").exists(), "a shard writes partial results only");
        shard_dirs.push(dir);
    }
    let merged = tmp.path().join("merged");
    // shards given out of order
    let o = run_ok(&[
        "power",
        "--merge",
        path(&shard_dirs[2]),
        path(&shard_dirs[0]),
        path(&shard_dirs[1]),
        "--out",
        path(&merged),
    ]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("rm_anova"));
    for file in ["power.csv", "power.json", "power_curve.png"] {
        assert_eq!(read(&whole.join(file)), read(&merged.join(file)), "merged {file} differs from the unsharded one");
    }

    // an incomplete or doubled set of shards is refused
    let o =
        study(&["power", "--merge", path(&shard_dirs[0]), path(&shard_dirs[1]), "--out", path(&tmp.path().join("x"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("shards missing from the merge: 2/3"));
    let o = study(&[
        "power",
        "--merge",
        path(&shard_dirs[0]),
        path(&shard_dirs[0]),
        path(&shard_dirs[1]),
        path(&shard_dirs[2]),
        "--out",
        path(&tmp.path().join("y")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("given twice"));
    // shards of another sweep do not mix
    let other = tmp.path().join("other");
    run_ok(&[
        "power",
        path(&handover),
        "--shard",
        "2/3",
        "--n",
        "5,8",
        "--reps",
        "25",
        "--seed",
        "8",
        "--quiet",
        "--out",
        path(&other),
    ]);
    let o = study(&[
        "power",
        "--merge",
        path(&shard_dirs[0]),
        path(&shard_dirs[1]),
        path(&other),
        "--out",
        path(&tmp.path().join("z")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweeps"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_arguments_exit_2_with_a_clear_message() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let out = tmp.path().join("out");
    let cases: [(&[&str], &str); 6] = [
        (&["--n", "0"], "every cohort size must be at least 2, got 0"),
        (&["--n", "10,10"], "--n lists 10 twice"),
        (&["--reps", "0"], "--reps must be at least 1"),
        (&["--shard", "3/2"], "--shard takes I/N with 0 ≤ I < N"),
        (&["--alpha", "1.5"], "--alpha must be in (0, 1)"),
        (&["--threads", "0"], "--threads must be at least 1"),
    ];
    for (extra, message) in cases {
        let mut a = vec!["power", path(&handover), "--out", path(&out)];
        a.extend(extra);
        let o = study(&a);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(stderr.contains(message), "{extra:?}: {stderr}");
        assert!(!out.exists(), "{extra:?} left a folder behind");
    }
    let missing = tmp.path().join("no-such-study.toml");
    let o = study(&["power", path(&missing), "--out", path(&out)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no-such-study.toml") && stderr.contains("cannot read the study file"), "{stderr}");
    let o = study(&["power", "--out", path(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let o = study(&["power", "--merge", path(tmp.path()), "--out", path(&out)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no partial results"), "{stderr}");
}

/// (p, effect, statistic) of the `run_plan` record matching `test`, read
/// from the record's own fields (p_gg, p_adj, p; partial η², diff, g, η², r,
/// ρ; F, q, t).
fn record_values(records: &[AnalysisRecord], test: &study::power::PowerTest) -> (f64, f64, f64) {
    let found: Vec<(f64, f64, f64)> = records
        .iter()
        .filter_map(|r| match test.analysis.name {
            "rm_anova" => r
                .get::<kinds::anova::RmAnovaRecord>()
                .filter(|x| x.metric == test.metric)
                .map(|x| (x.result.p_gg, x.result.partial_eta_sq, x.result.f)),
            "anova" => r
                .get::<kinds::anova::AnovaRecord>()
                .filter(|x| x.metric == test.metric)
                .map(|x| (x.result.p, x.result.eta_sq, x.result.f)),
            "tukey" => r
                .get::<kinds::posthoc::TukeyRecord>()
                .filter(|t| t.metric == test.metric && t.a == test.a && t.b == test.b)
                .map(|t| (t.p_adj, t.diff, t.q)),
            "welch_t" => r
                .get::<kinds::ttest::WelchTRecord>()
                .filter(|x| x.metric == test.metric && x.a == test.a && x.b == test.b)
                .map(|x| (x.result.p, x.result.hedges_g, x.result.t)),
            "pearson" => r
                .get::<kinds::correlation::PearsonRecord>()
                .filter(|x| x.x == test.a && x.y == test.b)
                .map(|x| (x.result.p, x.result.r, x.result.t)),
            "spearman" => r
                .get::<kinds::correlation::SpearmanRecord>()
                .filter(|x| x.x == test.a && x.y == test.b)
                .map(|x| (x.result.p, x.result.rho, x.result.t)),
            _ => None,
        })
        .collect();
    assert_eq!(found.len(), 1, "{test:?}");
    found[0]
}

#[test]
fn the_fast_path_gives_exactly_the_p_values_of_run_plan() {
    for (name, seeds, n) in [("handover.toml", [20250315_u64, 3, 11], 15), ("transparency.toml", [20220901, 5, 12], 28)]
    {
        let file = load_study(&shipped(name)).expect("shipped study loads");
        let plan = &file.analysis;
        let model =
            registry::find(&file.study.model).expect("a registered model").power_cohort(&file).expect("model resolves");
        let levels = plan.levels.clone().expect("the shipped plans list their levels");
        let mut reader = model.reader(plan, &levels);
        let tracked = tests(plan, &levels);
        let mut compared = 0;
        for seed in seeds {
            // the full path: every table as polars frames, the plan over the analysed one
            let tables = simulate_tables(&file, seed, n, Some(1)).expect("simulates");
            let table = tables.table(tables.analysis_table).expect("analysed table");
            let Ok(output) = run_plan(&table, plan) else { continue };
            let records = &output.analyses;
            // the fast path: rows of the light simulation straight into the kernels
            let data = model.long_data(seed, n, &mut reader).expect("fast long data");
            assert_eq!(data.subjects, table_subjects(&output));
            let mut outcomes = Vec::new();
            evaluate(&data, plan, &mut outcomes);
            assert_eq!(outcomes.len(), tracked.len());
            for (test, o) in tracked.iter().zip(&outcomes) {
                let (p, effect, statistic) = record_values(records, test);
                assert_eq!(o.p.to_bits(), p.to_bits(), "{name} seed {seed} {test:?}: p {} vs {p}", o.p);
                assert_eq!(o.effect.to_bits(), effect.to_bits(), "{name} seed {seed} {test:?}: effect");
                assert_eq!(o.statistic.to_bits(), statistic.to_bits(), "{name} seed {seed} {test:?}: statistic");
                compared += 1;
            }
            // the sweep's path: the same outcomes, Tukey pairs reduced to their decision
            for alpha in [0.05, 0.01, 0.2] {
                let mut decided = Vec::new();
                evaluate_decisions(&data, plan, alpha, &mut decided);
                assert_eq!(decided.len(), outcomes.len());
                for ((test, o), d) in tracked.iter().zip(&outcomes).zip(&decided) {
                    let what = format!("{name} seed {seed} {test:?} at {alpha}");
                    assert_eq!(Compact::new(d, alpha), Compact::new(o, alpha), "{what}");
                    assert_eq!(d.effect.to_bits(), o.effect.to_bits(), "{what}");
                    assert_eq!(d.statistic.to_bits(), o.statistic.to_bits(), "{what}");
                    if test.analysis.name != "tukey" {
                        assert_eq!(d.p.to_bits(), o.p.to_bits(), "{what}");
                    }
                }
            }
        }
        assert!(compared >= 2 * tracked.len(), "{name}: only {compared} comparisons ran");
    }
}

#[test]
fn the_sweep_tallies_what_the_exact_p_values_decide() {
    // many small cohorts, so that some Tukey pairs are near the critical value
    let file = load_study(&shipped("handover.toml")).expect("shipped study loads");
    let plan = &file.analysis;
    let model =
        registry::find(&file.study.model).expect("a registered model").power_cohort(&file).expect("model resolves");
    let levels = plan.levels.clone().expect("the shipped plan lists its levels");
    let config = SweepConfig { ns: vec![6, 9], reps: 60, alpha: 0.05, seed: 17, shard: Shard::WHOLE, threads: Some(2) };
    let sweep = run_sweep(&model, plan, &levels, None, &config, &|| {}).expect("sweep runs");
    let mut reader = model.reader(plan, &levels);
    let mut outcomes = Vec::new();
    for (tally, &n) in sweep.tallies.iter().zip(&config.ns) {
        let mut exact = Tally::new(n, sweep.tests.len());
        for r in 0..config.reps {
            let data = model.long_data(replication_seed(config.seed, n, r), n, &mut reader).expect("simulates");
            evaluate(&data, plan, &mut outcomes);
            let row: Vec<Compact> = outcomes.iter().map(|o| Compact::new(o, config.alpha)).collect();
            exact.push(&row);
        }
        assert_eq!(*tally, exact, "n = {n}");
        assert!(exact.significant.iter().sum::<u64>() > 100, "n = {n}: some tests are significant");
    }
}

/// Participants analysed by `run_plan`, by their ids (0 … n−1 in order).
fn table_subjects(output: &study::analysis::AnalysisOutput) -> Vec<String> {
    (0..output.n_subjects).map(|i| i.to_string()).collect()
}

/// A size that leaves a between group with fewer than two participants is
/// refused before any cohort is simulated, with the smallest size that fits.
#[test]
fn a_size_too_small_for_the_groups_is_refused_with_the_smallest_that_fits() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let transparency = shipped("transparency.toml");
    let o = study(&["power", path(&transparency), "--n", "3,10", "--reps", "5", "--quiet", "--out", path(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--n 3: a between comparison needs at least 2 participants in each of the study's 2 groups"),
        "{err}"
    );
    assert!(err.contains("give --n 4 or more"), "{err}");
    assert!(!out.exists(), "nothing written");
    let o = study(&["run", path(&transparency), "--n", "3", "--quiet", "--out", path(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("give --n 4 or more"));
    assert!(!out.exists(), "nothing written");
}
