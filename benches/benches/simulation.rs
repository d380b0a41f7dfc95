//! The presets end to end: `paper-free` (30 s) and `paper-fixed` (15 s) with a
//! frame every 0.005 s, the simulation alone (frames observed, nothing written).

use std::convert::Infallible;
use std::hint::black_box;

use cable_runtime::CableModel;
use cable_runtime::generated::{Cable60, Cable80};
use cable_runtime::simulate;
use cable_scenario::Scenario;
use criterion::{Criterion, criterion_group, criterion_main};

fn run<M: CableModel>(model: &M, s: &Scenario) -> f64 {
    let mut last = 0.0;
    let (q0, qd0) = s.initial_state().unwrap();
    simulate::run(model, &s.integrator(), s.schedule(), &q0, &qd0, |f| {
        last = f.q[0];
        Ok::<(), Infallible>(())
    })
    .unwrap();
    last
}

fn presets(c: &mut Criterion) {
    let free = Scenario::preset("paper-free").unwrap();
    let fixed = Scenario::preset("paper-fixed").unwrap();
    let m60 = Cable60::new(&free.params().unwrap()).unwrap();
    let m80 = Cable80::new(&fixed.params().unwrap()).unwrap();
    let mut g = c.benchmark_group("simulation");
    g.bench_function("paper-free", |b| b.iter(|| black_box(run(&m60, &free))));
    g.bench_function("paper-fixed", |b| b.iter(|| black_box(run(&m80, &fixed))));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = presets
}
criterion_main!(benches);
