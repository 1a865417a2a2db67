//! The simulation and analysis of the handover study (n = 15): one cohort
//! with every table (as `study run` simulates it) and with the analysed
//! table only (as `study power` simulates it), the per-episode Q-table
//! metrics of one run, the analysis plan over the runs table, one power
//! replication (cohort and fast-path tests, with the Tukey pairs reduced to
//! their decision as the sweep computes them, and with every p-value), and
//! `study run` without figures in-process (simulate, write the data tables,
//! analyse, write results.json and the tables).
//!
//! Run with `cargo bench --bench study`. Participants run one after the
//! other on the benchmark's thread (no thread pool), so the figures are
//! single-core costs.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rand::RngExt;
use study::analysis::{count_events, run_plan};
use study::commands::run::simulate_tables;
use study::models::handover::robot::phase_space;
use study::models::handover::{simulate_participant, HandoverStudy};
use study::models::{load_study, registry};
use study::power::{evaluate, evaluate_decisions};
use study::report::frame::write_csv;
use study::report::json::{write_results, RunInfo};
use study::report::tables::write_tables;
use study::sim::engine::stream_rng;
use study::sim::learner::{ActionFilter, QTable};
use study::sim::policy_metrics::{snapshot_metrics, MetricScope};

const N: usize = 15;

fn handover(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml");
    let file = load_study(&path).expect("the shipped study loads");
    let seed = file.study.seed;
    let study = HandoverStudy::from_file(&file).expect("resolves");

    c.bench_function("handover_cohort_n15", |b| {
        b.iter(|| (0..N).map(|p| simulate_participant(&study, black_box(seed), p)).collect::<Vec<_>>())
    });

    let model = registry::find(&file.study.model).expect("a registered model").power_cohort(&file).expect("resolves");
    let plan = &file.analysis;
    let levels = plan.levels.clone().expect("the plan lists its levels");
    let mut reader = model.reader(plan, &levels);
    c.bench_function("handover_cohort_n15_runs_only", |b| {
        b.iter(|| model.long_data(black_box(seed), N, &mut reader).expect("simulates"))
    });

    let mut outcomes = Vec::new();
    c.bench_function("power_replication_handover_n15", |b| {
        b.iter(|| {
            let data = model.long_data(black_box(seed), N, &mut reader).expect("simulates");
            evaluate_decisions(&data, plan, 0.05, &mut outcomes);
            outcomes.len()
        })
    });
    c.bench_function("power_replication_handover_n15_exact_p", |b| {
        b.iter(|| {
            let data = model.long_data(black_box(seed), N, &mut reader).expect("simulates");
            evaluate(&data, plan, &mut outcomes);
            outcomes.len()
        })
    });

    // 11 episodes of a learner as a run updates it: the metrics of each
    // snapshot after the previous one
    let snapshots = learner_snapshots(seed, 11);
    c.bench_function("snapshot_metrics_11_episodes", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for pair in snapshots.windows(2) {
                sum += snapshot_metrics(black_box(&pair[0]), &pair[1], 1.0, MetricScope::AllActions).entropy;
            }
            sum
        })
    });

    let tables = simulate_tables(&file, seed, N, Some(1)).expect("simulates");
    let runs = tables.table(tables.analysis_table).expect("runs table");
    c.bench_function("run_plan_handover_n15", |b| b.iter(|| run_plan(black_box(&runs), plan).expect("analyses")));

    let dir = std::env::temp_dir().join(format!("study-bench-run-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("data")).expect("a temporary folder");
    let info = RunInfo {
        command: "run".into(),
        input: path.display().to_string(),
        version: env!("CARGO_PKG_VERSION").into(),
        model: Some(file.study.model.clone()),
        study_sha256: None,
        seed: Some(seed),
        n: Some(N),
        profile: None,
        extends: Vec::new(),
    };
    c.bench_function("study_run_no_figures_handover_n15", |b| {
        b.iter(|| {
            let simulated = simulate_tables(&file, black_box(seed), N, None).expect("simulates");
            for (name, frame) in &simulated.tables {
                write_csv(&mut frame.clone(), &dir.join("data").join(format!("{name}.csv"))).expect("writes");
            }
            let table = simulated.table(simulated.analysis_table).expect("runs table");
            let mut output = run_plan(&table, plan).expect("analyses");
            let episodes = simulated.events_table.and_then(|name| simulated.table(name)).expect("episodes");
            let mut all_levels = plan.describe_levels.clone();
            all_levels.extend(output.levels.iter().cloned());
            output.analyses.extend(count_events(&episodes, &plan.factor, "events", &all_levels).expect("counts"));
            write_results(&dir, &info, &output).expect("writes");
            write_tables(&dir.join("tables"), &output).expect("writes");
        })
    });
    let _ = std::fs::remove_dir_all(&dir);
}

/// `episodes + 1` snapshots of a handover Q-table: random initial values,
/// then per episode TD updates of a few visited states.
fn learner_snapshots(seed: u64, episodes: usize) -> Vec<QTable> {
    let mut rng = stream_rng(seed, 0, 0);
    let mut q = QTable::zeros(&phase_space()).with_filter(ActionFilter::RejectInvalid);
    q.init_uniform(0.01, &mut rng);
    let mut out = vec![q.clone()];
    for _ in 0..episodes {
        for _ in 0..5 {
            let s = rng.random_range(1..q.n_states());
            let acts = q.valid_actions(s).to_vec();
            let a = acts[rng.random_range(0..acts.len())];
            q.td_update(s, a, rng.random::<f64>() - 0.3, Some(0), 0.3, 0.9);
        }
        out.push(q.clone());
    }
    out
}

// No plots: criterion's plotting needs system fonts, which a bare machine lacks.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = handover
}
criterion_main!(benches);
