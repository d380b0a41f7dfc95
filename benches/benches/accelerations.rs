//! Time per call of `accelerations`: generated O(n), generated dense (assembly +
//! Cholesky), and `DynamicCable`'s O(n), at the states of the reference files'
//! distribution. Ratios against `DynamicCable` in the same run are the figures.

use std::hint::black_box;

use cable_bench::state;
use cable_macros::cable_model;
use cable_runtime::{CableModel, CableParams, DynamicCable, End};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

cable_model!(n = 10, name = G10);
cable_model!(n = 20, name = G20);
cable_model!(n = 40, name = G40);
cable_model!(n = 60, name = G60);
cable_model!(n = 80, name = G80);
cable_model!(n = 80, end = fixed, name = G80Fixed);
cable_model!(n = 160, dense = false, name = G160);
cable_model!(n = 320, dense = false, name = G320);
cable_model!(n = 50, dense = false, ocean = true, name = G50Ocean);
cable_model!(
    n = 60,
    end = fixed,
    dense = false,
    seabed = true,
    name = G60Seabed
);

fn variants<M: CableModel>(c: &mut Criterion, label: &str, n: usize, end: End) {
    with_params::<M>(c, label, &CableParams::paper(n, end));
}

fn with_params<M: CableModel>(c: &mut Criterion, label: &str, p: &CableParams) {
    let n = p.n();
    let generated = M::new(p).unwrap();
    let dynamic = DynamicCable::new(p).unwrap();
    let (q, qd) = state(n);
    let mut qdd = vec![0.0; n + 1];
    let mut g = c.benchmark_group(format!("accelerations/{label}"));
    g.bench_function(BenchmarkId::new("generated", n), |b| {
        b.iter(|| generated.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    g.bench_function(BenchmarkId::new("dynamic", n), |b| {
        b.iter(|| dynamic.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    if n <= 80 {
        g.bench_function(BenchmarkId::new("generated-dense", n), |b| {
            b.iter(|| {
                generated
                    .accelerations_dense(0.0, black_box(&q), black_box(&qd), &mut qdd)
                    .unwrap()
            })
        });
    }
    g.finish();
}

fn accelerations(c: &mut Criterion) {
    variants::<G10>(c, "free", 10, End::Free);
    variants::<G20>(c, "free", 20, End::Free);
    variants::<G40>(c, "free", 40, End::Free);
    variants::<G60>(c, "free", 60, End::Free);
    variants::<G80>(c, "free", 80, End::Free);
    variants::<G80Fixed>(c, "fixed", 80, End::Fixed);
    variants::<G160>(c, "free", 160, End::Free);
    variants::<G320>(c, "free", 320, End::Free);
    // Ocean physics: Morison drag in a current, added mass (tether-current).
    let tether = cable_scenario::Scenario::preset("tether-current")
        .unwrap()
        .params()
        .unwrap();
    with_params::<G50Ocean>(c, "ocean", &tether);
    seabed(c);
}

/// mooring-seabed at its start, 23 of its 60 links on the bed with friction.
fn seabed(c: &mut Criterion) {
    let s = cable_scenario::Scenario::preset("mooring-seabed").unwrap();
    let p = s.params().unwrap();
    let (q, qd) = s.initial_state().unwrap();
    let generated = G60Seabed::new(&p).unwrap();
    let dynamic = DynamicCable::new(&p).unwrap();
    let mut qdd = vec![0.0; p.n() + 1];
    let mut g = c.benchmark_group("accelerations/seabed");
    g.bench_function(BenchmarkId::new("generated", 60), |b| {
        b.iter(|| generated.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    g.bench_function(BenchmarkId::new("dynamic", 60), |b| {
        b.iter(|| dynamic.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = accelerations
}
criterion_main!(benches);
