//! The cost of the kitchen study's simulation: one teacher's session of the
//! shipped study (up to 600 actions on the real-time clock, the Q-learner,
//! the teacher, the credit rules and the rows of every table), a cohort of
//! 80 teachers with the analysis of its sessions table (the two-way
//! analysis of the shipped file; no figures, no reference runs, no latency
//! sweep), and the environment-only reference agent's 5 000
//! episodes × 20 seeds, all on the benchmark's thread(s).
//!
//! Run with `cargo bench --bench kitchen`.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use study::analysis::{run_factorial, run_plan};
use study::data::Table;
use study::models::kitchen::reference::run_reference;
use study::models::kitchen::{simulate, simulate_teacher, KitchenStudy};
use study::models::load_study;
use study::report::rows::rows_to_frame;

fn study() -> (study::config::StudyFile, KitchenStudy) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/kitchen.toml");
    let file = load_study(&path).expect("the shipped study loads");
    let study = KitchenStudy::from_file(&file).expect("resolves");
    (file, study)
}

fn session(c: &mut Criterion) {
    let (_, study) = study();
    let mut i = 0usize;
    c.bench_function("kitchen_one_session", |b| {
        b.iter(|| {
            i = (i + 1) % 80;
            black_box(simulate_teacher(&study, 20050709, i))
        })
    });
}

fn cohort(c: &mut Criterion) {
    let (file, mut study) = study();
    study.model.output.reference = false;
    study.model.latency_sweep = None;
    let mut group = c.benchmark_group("kitchen_cohort_80_with_analysis");
    group.sample_size(10);
    group.bench_function("one_thread", |b| {
        b.iter(|| {
            let out = simulate(&study, 20050709, 80, Some(1)).expect("simulates");
            let frame = rows_to_frame(&out.sessions).expect("frame").expect("rows");
            let table = Table::from_frame("sessions", frame);
            // the analysis `study run` makes of this file: the factorial form when it has one
            let analysed = match file.analysis.factorial() {
                Some(plan) => run_factorial(&table, plan),
                None => run_plan(&table, &file.analysis),
            };
            black_box(analysed.expect("analyses"))
        })
    });
    group.finish();
}

fn reference(c: &mut Criterion) {
    let (_, study) = study();
    let mut group = c.benchmark_group("kitchen_reference_5000_episodes_x_20_seeds");
    group.sample_size(10);
    group.bench_function("one_thread", |b| {
        b.iter(|| black_box((0..20).map(|r| run_reference(&study, 20050709, r).len()).sum::<usize>()))
    });
    group.finish();
}

criterion_group!(benches, session, cohort, reference);
criterion_main!(benches);
