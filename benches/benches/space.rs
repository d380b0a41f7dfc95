//! The 3D model's `accelerations`, one call: generated (`dimensions = 3`)
//! and `DynamicCable3` at genuinely 3D states, beside the planar generated
//! model at the same `n` measured in the same run (the 3D/planar ratio is
//! the figure, BENCHMARKS.md "In three dimensions").

use std::hint::black_box;

use cable_bench::state;
use cable_macros::cable_model;
use cable_runtime::space::{DynamicCable3, SpatialCable};
use cable_runtime::{CableModel, CableParams, End};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

cable_model!(n = 80, dense = false, name = P80);
cable_model!(n = 320, dense = false, name = P320);
cable_model!(n = 80, dimensions = 3, name = S80);
cable_model!(n = 320, dimensions = 3, name = S320);

/// [`state`]'s angles as polar angles, each link at its own azimuth, rates
/// in and out of the vertical plane.
fn state_3d(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (q, qd) = state(n);
    let mut q3 = vec![0.0, 0.0, -q[0]];
    let mut qd3 = vec![0.0, 0.0, -qd[0]];
    for i in 1..=n {
        let (st, ct) = q[i].sin_cos();
        let (sp, cp) = (0.3 * i as f64).sin_cos();
        q3.extend([st * cp, st * sp, -ct]);
        let w = qd[i];
        qd3.extend([
            w * ct * cp - 0.2 * st * sp,
            w * ct * sp + 0.2 * st * cp,
            w * st,
        ]);
    }
    (q3, qd3)
}

fn group<P: CableModel, S: SpatialCable>(
    c: &mut Criterion,
    n: usize,
    spatial: fn(&CableParams) -> S,
) {
    let p = CableParams::paper(n, End::Free);
    let planar = P::new(&p).unwrap();
    let generated = spatial(&p);
    let dynamic = DynamicCable3::new(&p).unwrap();
    let (q, qd) = state(n);
    let mut qdd = vec![0.0; n + 1];
    let (q3, qd3) = state_3d(n);
    let mut qdd3 = vec![0.0; q3.len()];
    let mut g = c.benchmark_group("space");
    g.bench_function(BenchmarkId::new("planar-generated", n), |b| {
        b.iter(|| planar.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    g.bench_function(BenchmarkId::new("generated-3d", n), |b| {
        b.iter(|| generated.accelerations(0.0, black_box(&q3), black_box(&qd3), &mut qdd3))
    });
    g.bench_function(BenchmarkId::new("dynamic-3d", n), |b| {
        b.iter(|| dynamic.accelerations(0.0, black_box(&q3), black_box(&qd3), &mut qdd3))
    });
    g.finish();
}

fn space(c: &mut Criterion) {
    group::<P80, S80>(c, 80, |p| S80::new(p).unwrap());
    group::<P320, S320>(c, 320, |p| S320::new(p).unwrap());
}

criterion_group!(benches, space);
criterion_main!(benches);
