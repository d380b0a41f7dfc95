//! Generation time (spec to formatted file) and emitted lines for each n.

use std::hint::black_box;

use cable_codegen::{EndKind, ModelSpec, Unroll, generate_file};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn generation(c: &mut Criterion) {
    let mut g = c.benchmark_group("generate");
    // The default layout of the recursion (blocks past 80 links), and the
    // fully unrolled one at 320 for comparison.
    for (n, dense, unroll) in [
        (10, true, Unroll::Auto),
        (40, true, Unroll::Auto),
        (80, true, Unroll::Auto),
        (160, true, Unroll::Auto),
        (80, false, Unroll::Auto),
        (160, false, Unroll::Auto),
        (320, false, Unroll::Auto),
        (320, false, Unroll::Full),
    ] {
        let spec = ModelSpec::with_dense(n, EndKind::Free, dense)
            .unwrap()
            .with_unroll(unroll);
        let lines = generate_file(&spec).unwrap().lines().count();
        eprintln!("n = {n}, dense = {dense}, {unroll:?}: {lines} lines");
        let id = match (dense, unroll) {
            (true, _) => "dense",
            (false, Unroll::Full) => "fast-only-full-unroll",
            (false, _) => "fast-only",
        };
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
