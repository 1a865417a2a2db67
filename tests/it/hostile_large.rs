//! A large within-design CSV (10⁶ rows by default) through the reader and
//! the analysis: it is read once, its numeric columns are not copied more
//! than the analysis needs, and it reports elapsed time and the peak memory
//! of the process. Ignored by default (it writes a 40 MB file); run with
//! `cargo test --release --test it hostile_large:: -- --ignored --nocapture`
//! (`STUDY_LARGE_ROWS` sets the number of rows).

use std::io::Write;
use std::time::Instant;

use crate::common;

use study::analysis::{run_plan, AnalysisPlan};
use study::data::{Design, LongData, Table};

const LEVELS: [&str; 4] = ["patient", "impatient", "leader", "follower"];

/// Peak resident memory of this process so far, in MiB (Linux `VmHWM`).
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Writes `rows` rows (rows / 4 participants × 4 levels) with three metrics
/// and an extra text column; the metric at level i has mean i.
fn write_file(path: &std::path::Path, rows: usize) {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(w, "participant,personality,performance_rate,stability,fluency_score,note").unwrap();
    let mut state = common::SplitMix64(0x9E37_79B9_7F4A_7C15);
    // mapped to [-0.5, 0.5)
    let mut noise = || state.unit() - 0.5;
    for p in 0..rows / 4 {
        for (i, level) in LEVELS.iter().enumerate() {
            writeln!(w, "P{p:07},{level},{:.4},{:.5},{:.3},x", i as f64 + noise(), 0.5 + noise(), 4.0 + noise())
                .unwrap();
        }
    }
}

#[test]
#[ignore = "writes and analyses a 40 MB file; run with --ignored"]
fn a_million_rows_stream_through_the_reader_and_the_analysis() {
    let rows: usize = std::env::var("STUDY_LARGE_ROWS").ok().and_then(|v| v.parse().ok()).unwrap_or(1_000_000);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("large.csv");
    write_file(&path, rows);
    let size = std::fs::metadata(&path).unwrap().len() as f64 / (1 << 20) as f64;
    let before = peak_mib();

    // Polars alone, for comparison: the structural check costs the difference.
    let start = Instant::now();
    let frame = polars::prelude::CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(Some(0))
        .try_into_reader_with_file_path(Some(path.clone()))
        .and_then(polars::prelude::SerReader::finish)
        .expect("polars reads the file");
    let polars_only = start.elapsed();
    assert_eq!(frame.height(), rows / 4 * 4);
    drop(frame);

    let start = Instant::now();
    let table = Table::read_csv(&path).expect("the file reads");
    let read = start.elapsed();
    assert_eq!(table.height(), rows / 4 * 4);
    let after_read = peak_mib();

    let metrics: Vec<String> = ["performance_rate", "stability", "fluency_score"].map(String::from).to_vec();
    let start = Instant::now();
    let data = LongData::from_table(&table, Design::Within, "participant", "personality", &metrics, None).unwrap();
    let long = start.elapsed();
    assert_eq!(data.subjects.len(), rows / 4);
    assert_eq!(data.column("stability").map(<[f64]>::len), Some(rows / 4 * 4));
    drop(data);
    let after_long = peak_mib();

    let plan = AnalysisPlan {
        design: Design::Within,
        subject: "participant".into(),
        factor: "personality".into(),
        levels: None,
        describe_levels: Vec::new(),
        metrics,
        items: Vec::new(),
        correlate: vec![("stability".into(), "performance_rate".into())],
        conf_level: 0.95,
        correlation_matrix: true,
        event_counts: false,
        tests: Default::default(),
        choices: Default::default(),
        survival: Vec::new(),
        binary: Vec::new(),
    };
    let start = Instant::now();
    let output = run_plan(&table, &plan).expect("the analysis runs");
    let analysis = start.elapsed();
    assert_eq!(output.n_subjects, rows / 4);
    // The metric's level means are 0, 1, 2, 3: the F of performance_rate is huge.
    let f = output
        .analyses
        .iter()
        .find_map(|r| match serde_json::to_value(r).ok()? {
            v if v["test"] == "rm_anova" && v["metric"] == "performance_rate" => v["F"].as_f64(),
            _ => None,
        })
        .expect("an RM-ANOVA of performance_rate");
    assert!(f > 1000.0, "F = {f}");

    let mib = |m: Option<f64>| m.map_or("?".to_string(), |m| format!("{m:.0} MiB"));
    println!(
        "{rows} rows, {size:.1} MiB: polars alone {:.2} s, read with the structural check {:.2} s, long format {:.2} s, full analysis {:.2} s; peak memory before {}, after read {}, after long format {}, at end {}",
        polars_only.as_secs_f64(),
        read.as_secs_f64(),
        long.as_secs_f64(),
        analysis.as_secs_f64(),
        mib(before),
        mib(after_read),
        mib(after_long),
        mib(peak_mib())
    );
}
