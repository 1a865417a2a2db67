//! The kitchen study's latency sweep (`[kitchen.latency_sweep]`): its
//! summary matches R (t.test and prop.test intervals,
//! tests/reference/kitchen_latency_sweep.R, values in
//! tests/fixtures/kitchen_latency_sweep.json), its rows are the same bytes
//! for any thread count and seeded per latency value and teacher, `study run`
//! writes its table and figure, and bad sweep settings are clear errors.

use std::path::Path;

use study::models::kitchen::sweep::{run_sweep, summarise, value_seed, LatencySweepConfig, SweepRow};
use study::models::kitchen::{simulate_teacher, KitchenStudy};
use study::models::registry::parse_study_profile;

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/kitchen.toml"));
const FIXTURE: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/kitchen_latency_sweep.json"));

fn quick() -> KitchenStudy {
    let file = parse_study_profile(SHIPPED, Path::new("studies/kitchen.toml"), Some("quick")).expect("quick parses");
    KitchenStudy::from_file(&file).expect("resolves")
}

fn row(v: &serde_json::Value) -> SweepRow {
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    SweepRow {
        latency: f("latency"),
        participant: 0,
        condition: v["condition"].as_str().expect("condition").to_string(),
        gaze: "off",
        undo: "off",
        latency_median: f("latency"),
        actions: 600,
        rewards_given: 1,
        misattributed_share: f("misattributed_share"),
        first_goal_reached: f("first_goal_reached") as u8,
        actions_to_first_goal: f("actions_to_first_goal") as usize,
        goals: f("goals") as usize,
        learned: f("learned") as u8,
        quit: 0,
    }
}

#[test]
fn the_summary_matches_r() {
    let fixture: serde_json::Value = serde_json::from_str(FIXTURE).expect("fixture parses");
    let rows: Vec<SweepRow> = fixture["rows"].as_array().expect("rows").iter().map(row).collect();
    let conf = fixture["conf_level"].as_f64().expect("conf");
    let levels = ["plain".to_string(), "undo".to_string()];
    let got = summarise(&rows, &levels, conf).expect("summarises");
    let expected = fixture["expected"].as_array().expect("expected");
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.iter().zip(expected) {
        let what = format!("{} {} {}", g.latency, g.condition, g.metric);
        assert_eq!(g.latency, e["latency"].as_f64().expect("latency"), "{what}");
        assert_eq!(g.condition, e["condition"].as_str().expect("condition"), "{what}");
        assert_eq!(g.metric, e["metric"].as_str().expect("metric"), "{what}");
        assert_eq!(g.teachers as u64, e["teachers"].as_u64().expect("teachers"), "{what}");
        for (x, k) in [(Some(g.mean), "mean"), (g.ci_low, "ci_low"), (g.ci_high, "ci_high")] {
            let want = e[k].as_f64().expect(k);
            let x = x.unwrap_or(f64::NAN);
            assert!((x - want).abs() <= 1e-9 * want.abs().max(1.0), "{what} {k}: {x} vs R {want}");
        }
    }
}

#[test]
fn the_rows_are_the_same_for_any_thread_count_and_seeded_per_value_and_teacher() {
    let s = quick();
    let sweep = LatencySweepConfig { medians: vec![0.6, 2.4], teachers: 6, quitting: Some(false) };
    let one = run_sweep(&s, &sweep, 9, Some(1)).expect("sweeps");
    let two = run_sweep(&s, &sweep, 9, Some(2)).expect("sweeps");
    let bytes = |r: &[SweepRow]| serde_json::to_string(r).expect("serialises");
    assert_eq!(bytes(&one), bytes(&two));
    assert_eq!(one.len(), 12);
    // value j's cohort does not depend on the other values
    let first = run_sweep(&s, &LatencySweepConfig { medians: vec![0.6], ..sweep.clone() }, 9, Some(2)).expect("sweeps");
    assert_eq!(first[..], one[..6]);
    // each value has its own seed: a teacher of one value is not the same teacher at another
    assert_ne!(value_seed(9, 0), value_seed(9, 1));
    // a teacher of the sweep is the study's teacher at that latency, seeded by the value's seed
    let mut at = s.clone();
    at.model.population.latency.median = 2.4;
    at.model.population.motivation.quitting = false;
    at.population = study::models::kitchen::teacher::Population::new(&at.model.population).expect("population");
    let teacher = simulate_teacher(&at, value_seed(9, 1), 3).sessions.remove(0);
    assert_eq!(one[9].misattributed_share, teacher.misattributed_share);
    assert_eq!((one[9].actions, one[9].goals, one[9].latency), (teacher.actions, teacher.goals, 2.4));
}

/// The shipped file with `from` replaced by `to`, parsed.
fn edited(from: &str, to: &str) -> Result<study::config::StudyFile, String> {
    assert!(SHIPPED.contains(from), "{from}");
    study::models::parse_study(&SHIPPED.replacen(from, to, 1), Path::new("kitchen.toml")).map_err(|e| e.to_string())
}

#[test]
fn bad_sweep_settings_name_the_field_and_its_line() {
    let shipped = SHIPPED.lines().find(|l| l.trim_start().starts_with("medians = [")).expect("the shipped sweep");
    for (to, field) in [
        ("medians = []", "kitchen.latency_sweep.medians"),
        ("medians = [1.2, 0.6]", "kitchen.latency_sweep.medians[1]"),
        ("medians = [0.0]", "kitchen.latency_sweep.medians[0]"),
    ] {
        let e = edited(shipped, to).expect_err(to);
        assert!(e.contains(field) && e.contains("kitchen.toml:"), "{to} → {e}");
    }
    let teachers = SHIPPED.lines().find(|l| l.trim_start().starts_with("teachers = ")).expect("teachers");
    let e = edited(teachers, "teachers = 1").expect_err("one teacher");
    assert!(e.contains("kitchen.latency_sweep.teachers"), "{e}");
}

#[test]
fn study_run_writes_the_sweep_table_and_figure() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("report");
    let path = dir.path().join("kitchen.toml");
    std::fs::write(&path, SHIPPED).expect("writes");
    let args = |o: &Path, threads: &str| {
        let o = o.to_str().unwrap_or_default().to_string();
        let p = path.to_str().unwrap_or_default().to_string();
        vec![
            "run".into(),
            p,
            "--profile".into(),
            "quick".into(),
            "--out".into(),
            o,
            "--quiet".into(),
            "--threads".into(),
            threads.into(),
        ]
    };
    let run = |o: &Path, threads: &str| {
        let a: Vec<String> = args(o, threads);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let r = crate::common::study(&a);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    run(&out, "1");
    let table = std::fs::read_to_string(out.join("tables/latency_sweep.csv")).expect("the sweep's table");
    let header = table.lines().next().expect("header");
    assert_eq!(header, "latency,condition,metric,teachers,mean,ci_low,ci_high,interval");
    assert!(table.lines().any(|l| l.contains(",misattributed_share,")));
    assert!(table.lines().any(|l| l.contains(",first_goal_reached,") && l.ends_with(",wilson")));
    let png = crate::common::decode(&out.join("figures/kitchen/latency_sweep.png"));
    assert!(png.distinct_colours() > 5);
    // the same bytes on two threads
    let other = dir.path().join("report2");
    run(&other, "2");
    for f in ["tables/latency_sweep.csv", "data/latency_sweep_teachers.csv"] {
        assert_eq!(std::fs::read(out.join(f)).expect(f), std::fs::read(other.join(f)).expect(f), "{f}");
    }
}
