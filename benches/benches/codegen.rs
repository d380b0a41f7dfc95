//! Generation time (spec to formatted file) and emitted lines for each n.

use std::hint::black_box;

use cable_codegen::{EndKind, ModelSpec, generate_file};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn generation(c: &mut Criterion) {
    let mut g = c.benchmark_group("generate");
    for (n, dense) in [
        (10, true),
        (40, true),
        (80, true),
        (160, true),
        (320, false),
    ] {
        let spec = ModelSpec::with_dense(n, EndKind::Free, dense).unwrap();
        let lines = generate_file(&spec).unwrap().lines().count();
        eprintln!("n = {n}, dense = {dense}: {lines} lines");
        let id = if dense { "dense" } else { "fast-only" };
        g.bench_function(BenchmarkId::new(id, n), |b| {
            b.iter(|| generate_file(black_box(&spec)).unwrap())
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = generation
}
criterion_main!(benches);
