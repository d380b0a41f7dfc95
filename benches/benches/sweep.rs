//! `cable sweep`'s throughput: the same 20 cases of a short paper-free run
//! (40 links, its 30 s in frames of 0.05 s, harmonic forcing of 20 amplitudes)
//! on 1 and on 2 threads. The ratio of the two times is the speed-up.

use std::hint::black_box;

use cable_cli::sweep::{Base, CaseStatus, run_cases};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "sweep_cases.rs"]
mod sweep_cases;
use sweep_cases::cases;

fn sweep(c: &mut Criterion) {
    let base = Base::load("paper-free").unwrap();
    let cases = cases();
    let rows = run_cases(&base, &cases, 1, None, &|_| {}).unwrap();
    assert!(rows.iter().all(|r| r.status == CaseStatus::Completed));
    let mut g = c.benchmark_group("sweep-20");
    for jobs in [1, 2] {
        g.bench_function(format!("jobs-{jobs}"), |b| {
            b.iter(|| black_box(run_cases(&base, &cases, jobs, None, &|_| {}).unwrap()))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = sweep
}
criterion_main!(benches);
