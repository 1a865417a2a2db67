//! The per-step cost of the emotion study's simulation: one trial of 20 000
//! steps of each controller of the quick configuration (sensing, the emotion
//! model, the trigger, the controller and learning, the move and the food
//! sources), on the benchmark's thread. Divide the time by 20 000 for the
//! cost of one simulated step; the README extrapolates it to the full
//! experiments.
//!
//! Run with `cargo bench --bench emotion`.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use study::models::emotion::trial::run_trial;
use study::models::emotion::EmotionStudy;
use study::models::load_study;

const STEPS: u64 = 20_000;

fn trials(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/emotion_quick.toml");
    let file = load_study(&path).expect("the quick study loads");
    let mut study = EmotionStudy::from_file(&file).expect("resolves");
    study.model.protocol.steps = STEPS;
    study.model.protocol.period = STEPS / 2;
    study.model.protocol.summary_periods = [2, 2];
    study.model.output.triggers_per_trial = 0;
    study.model.output.trace_every = 0;
    let mut group = c.benchmark_group("emotion_trial_20000_steps");
    group.sample_size(10);
    for (level, name) in study.levels.clone().iter().enumerate() {
        group.bench_function(name.as_str(), |b| b.iter(|| black_box(run_trial(&study, 1, level + 4, level))));
    }
    group.finish();
}

criterion_group!(benches, trials);
criterion_main!(benches);
