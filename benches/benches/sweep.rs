//! `cable sweep`'s throughput: the same 20 cases of a short paper-free run
//! (20 links, 10 s in frames of 0.05 s, harmonic forcing of 20 amplitudes)
//! on 1 and on 2 threads. The ratio of the two times is the speed-up.

use std::hint::black_box;

use cable_cli::sweep::{Base, CaseStatus, run_cases};
use criterion::{Criterion, criterion_group, criterion_main};

/// The 20 cases: every setting of one case written out, as `--set` gives them.
fn cases() -> Vec<(usize, Vec<(String, String)>)> {
    (1..=20)
        .map(|k| {
            let forcing = format!(
                "{{ kind = \"harmonic\", amplitude = {}, omega = 0.6, phase = 0.0 }}",
                1000 * k
            );
            let settings = [
                ("cable.links", "20".to_string()),
                ("simulation.duration", "10.0".to_string()),
                ("simulation.frame_dt", "0.05".to_string()),
                ("platform.forcing", forcing),
            ];
            (
                k - 1,
                settings
                    .into_iter()
                    .map(|(key, v)| (key.to_string(), v))
                    .collect(),
            )
        })
        .collect()
}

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
