//! A within design's `binary` columns (`[analysis] binary` with `design =
//! "within"`, `study analyze --binary`): McNemar's test for two levels and
//! Cochran's Q for three or more, the R-checked kernels' values
//! (tests/reference/mcnemar.R, tests/fixtures/cli/binary_expected.json)
//! through the plan; `study power` tracks them with the p-values of the
//! analysis, and a value that is not 0/1 is an error.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{analyze_args, study};
use study::analysis::{analyse_long, AnalysisPlan};
use study::data::{Design, LongData, RowReader};
use study::power::{run_sweep, CohortRows, PowerCohort, PowerResult, Shard, SweepConfig};
use study::sim::footprint::Footprint;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli").join(name)
}

fn analyze(data: &str, levels: &str, metrics: &str, binary: &str, extra: &[&str], out: &Path) -> Value {
    let path = fixture(data);
    let mut args = analyze_args(path.to_str().unwrap(), "within", "participant", "trial", metrics);
    args.extend(["--levels", levels, "--binary", binary, "--quiet", "--out", out.to_str().unwrap()]);
    args.extend(extra);
    let o = study(&args);
    assert!(o.status.success(), "study analyze {data}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

use crate::common::records_of as records;

#[test]
fn declared_binary_within_columns_get_mcnemar_or_cochran_as_r_computes_them() {
    let want: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(fixture("binary_expected.json")).unwrap()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    // the paired t-test of `success` is the metric; both 0/1 columns are declared binary
    let two = analyze("binary2.csv", "before,after", "success", "success,kept", &[], &tmp.path().join("two"));
    let three = analyze("binary3.csv", "t1,t2,t3", "success", "success", &[], &tmp.path().join("three"));
    for w in &want {
        let res = if w["test"] == "cochran_q" { &three } else { &two };
        let got = records(res, w["test"].as_str().unwrap());
        let got = got.iter().find(|r| r["metric"] == w["metric"]).unwrap_or_else(|| panic!("no record like {w}"));
        for (field, value) in w.as_object().unwrap() {
            match value {
                Value::Number(n) => {
                    let (g, e) = (got[field].as_f64().unwrap(), n.as_f64().unwrap());
                    let tol = if field.starts_with('p') { 1e-8 } else { 1e-10 };
                    assert!((g - e).abs() <= tol * e.abs().max(1e-12), "{}.{field}: {g} vs R {e}", w["metric"]);
                }
                _ => assert_eq!(&got[field], value, "{}.{field}", w["metric"]),
            }
        }
    }
    assert_eq!(records(&two, "mcnemar").len(), 2);
    assert!(records(&two, "fisher_exact").is_empty() && records(&two, "chi_square").is_empty(), "no between tests");
    // with the rank tests, a binary metric gets its test once
    let both =
        analyze("binary2.csv", "before,after", "success", "success,kept", &["--nonparametric"], &tmp.path().join("np"));
    assert_eq!(records(&both, "mcnemar").len(), 2);
}

#[test]
fn a_declared_binary_column_that_is_not_binary_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli/within.csv");
    let out = tmp.path().join("w");
    let mut args = analyze_args(path.to_str().unwrap(), "within", "participant", "personality", "score");
    args.extend(["--binary", "score", "--quiet", "--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("binary column 'score'") && stderr.contains("must be 0 or 1"), "{stderr}");
    // a time to an event needs a between design
    let mut args = analyze_args(path.to_str().unwrap(), "within", "participant", "personality", "score");
    args.extend(["--survival", "score:score2", "--quiet", "--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Cohorts of a within design at three levels with a continuous metric `y`
/// and a binary outcome `hit` whose rate rises over the levels.
struct Binary;

impl CohortRows for Binary {
    fn footprint(&self) -> Footprint {
        Footprint { fixed_cells: 8, cells_per_episode: 0, episodes: 0, per_episode_note: "" }
    }

    fn long_data(&self, seed: u64, n: usize, _reader: &mut RowReader) -> PowerResult<LongData> {
        let mut state = seed;
        let mut unit = move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let k = 3;
        let (mut y, mut hit, mut cells) = (Vec::new(), Vec::new(), Vec::new());
        for s in 0..n {
            for l in 0..k {
                cells.push((s, l));
                y.push(unit() + 0.2 * l as f64);
                hit.push(f64::from(unit() < 0.3 + 0.2 * l as f64));
            }
        }
        Ok(LongData {
            design: Design::Within,
            levels: vec!["a".into(), "b".into(), "c".into()],
            subjects: (0..n).map(|s| format!("s{s}")).collect(),
            dropped_subjects: Vec::new(),
            columns: vec![("y".into(), y), ("hit".into(), hit)],
            cells,
        })
    }
}

fn plan() -> AnalysisPlan {
    AnalysisPlan {
        design: Design::Within,
        subject: "participant".into(),
        factor: "level".into(),
        levels: Some(vec!["a".into(), "b".into(), "c".into()]),
        describe_levels: Vec::new(),
        metrics: vec!["y".into()],
        items: Vec::new(),
        correlate: Vec::new(),
        conf_level: 0.95,
        correlation_matrix: false,
        event_counts: false,
        tests: Default::default(),
        choices: Default::default(),
        survival: Vec::new(),
        binary: vec!["hit".into()],
    }
}

#[test]
fn the_sweep_tracks_cochrans_q_with_the_p_values_of_the_analysis() {
    let plan = plan();
    let levels = plan.levels.clone().unwrap();
    let model = PowerCohort::new("rows", Box::new(Binary));
    let tests = study::power::tests(&plan, &levels);
    assert_eq!(tests.last().map(|t| (t.analysis.name, t.metric.as_str())), Some(("cochran_q", "hit")));
    let config =
        SweepConfig { ns: vec![10, 20], reps: 30, alpha: 0.05, seed: 4, shard: Shard::WHOLE, threads: Some(2) };
    let sweep = run_sweep(&model, &plan, &levels, None, &config, &|| {}).unwrap();
    let q = sweep.tests.iter().position(|t| t.analysis.name == "cochran_q").unwrap();
    for tally in &sweep.tallies {
        let mut significant = 0;
        for r in 0..config.reps {
            let data = model
                .long_data(study::power::replication_seed(4, tally.n, r), tally.n, &mut model.reader(&plan, &levels))
                .unwrap();
            let output = analyse_long(&data, &plan).unwrap();
            let record = output.analyses.iter().find(|x| x.kind().name == "cochran_q").expect("a Cochran record");
            let p = record.summary().p;
            let mut out = Vec::new();
            study::power::evaluate(&data, &plan, &mut out);
            assert_eq!(out[q].p.to_bits(), p.to_bits());
            significant += u64::from(p < 0.05);
        }
        assert_eq!(tally.significant[q], significant, "n = {}", tally.n);
    }
    assert!(sweep.tallies[1].significant[q] > 0, "a rising rate is found in some cohorts");
    // two levels: McNemar
    let mut two = plan.clone();
    two.levels = Some(vec!["a".into(), "b".into()]);
    let t = study::power::tests(&two, &["a".to_string(), "b".to_string()]);
    assert_eq!(t.last().map(|t| (t.analysis.name, t.a.as_str(), t.b.as_str())), Some(("mcnemar", "a", "b")));
}

/// A shipped within study with a continuous metric declared binary: the
/// study file is valid (the column exists), and `study run`, `study power`
/// and `check --seeds` each stop with the same clear error.
#[test]
fn every_command_refuses_a_declared_binary_within_metric_that_is_not_binary() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml")).unwrap();
    let from = "conf_level = 0.95\n";
    assert_eq!(text.matches(from).count(), 1);
    let file = tmp.path().join("handover.toml");
    std::fs::write(&file, text.replacen(from, &format!("{from}binary = [\"performance_rate\"]\n"), 1)).unwrap();
    let f = file.to_str().unwrap();
    let o = study(&["validate", f]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = tmp.path().join("out");
    let o_s = out.to_str().unwrap();
    for args in [
        vec!["run", f, "--n", "4", "--quiet", "--out", o_s],
        vec!["power", f, "--n", "4", "--reps", "2", "--quiet", "--out", o_s],
        vec!["check", f, "--seeds", "0..2"],
    ] {
        let o = study(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}");
        assert!(
            stderr.contains("binary column 'performance_rate'") && stderr.contains("must be 0 or 1"),
            "{args:?}: {stderr}"
        );
    }
}
