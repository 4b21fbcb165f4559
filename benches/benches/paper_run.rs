//! Criterion benchmark: one whole paper run (seed 0, one agent, no trace), world generation included.
//! `cargo bench -p cleansweep-bench`

use cleansweep_sim::{run, RunConfig};
use criterion::{criterion_group, criterion_main, Criterion};

fn paper_run(c: &mut Criterion) {
    let mut cfg = RunConfig::paper(0);
    cfg.record_trace = false;
    c.bench_function("paper_run_seed0", |b| {
        b.iter(|| run(&cfg).unwrap().summary.steps)
    });
    cfg.record_trace = true;
    c.bench_function("paper_run_seed0_with_trace", |b| {
        b.iter(|| run(&cfg).unwrap().summary.steps)
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = paper_run
}
criterion_main!(benches);
