//! `analysis::statics::solve` on the seabed: a free end laid on the bed and
//! anchored moorings with part of them on the bottom (the pseudo-transient
//! relaxation), beside the same mooring without a bed (the flexible start and
//! the springs' continuation, which no seabed change touches), measured in
//! the same run, and anchored lines solved in space off their plane; the
//! figures are in BENCHMARKS.md, "Statics on the seabed".

use std::hint::black_box;

use cable_runtime::analysis::statics;
use cable_runtime::model::params::{CableParams, Motion, Seabed};
use cable_runtime::{End, Terminal};
use cable_tests::steel_line;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The paper's steel, `n` links over `length`, free end, on a bed 100 m
/// down sloping by `slope` along `x`.
fn line(n: usize, length: f64, slope: f64) -> CableParams {
    let mut p = steel_line(n, length);
    p.terminal = CableParams::paper(n, End::Free).terminal;
    p.seabed = Some(Seabed {
        depth: 100.0,
        slope: [slope, 0.0],
        ..Seabed::default()
    });
    p
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("statics");
    g.sample_size(10);
    // mooring-seabed's line, anchored 200 m out, held.
    let mut moored = line(60, 240.0, 0.0);
    moored.end = End::Fixed;
    moored.terminal = Terminal {
        mass: cable_runtime::model::params::ANCHOR_MASS,
        ..Default::default()
    };
    moored.platform.motion = Motion::Fixed;
    // The baseline: that line without its bed.
    let mut hanging = moored.clone();
    hanging.seabed = None;
    g.bench_function("anchored-60-no-bed", |b| {
        b.iter(|| statics::solve(black_box(&hanging), 0.0, Some([200.0, -100.0])).unwrap())
    });
    g.bench_function("anchored-60", |b| {
        b.iter(|| statics::solve(black_box(&moored), 0.0, Some([200.0, -100.0])).unwrap())
    });
    // Near slack: 1 m beyond the 140 m that would hang it straight down.
    for n in [60, 100] {
        let mut p = line(n, 240.0, 0.0);
        p.end = End::Fixed;
        p.terminal = moored.terminal;
        p.platform.motion = Motion::Fixed;
        g.bench_function(BenchmarkId::new("anchored-near-slack", n), |b| {
            b.iter(|| statics::solve(black_box(&p), 0.0, Some([141.0, -100.0])).unwrap())
        });
    }
    // In space (`analysis::statics3`): mooring-seabed-3d's line, held,
    // anchored 200 m out along +x, in a current across its plane and on a
    // bed sloping across it; `anchored-60` above is the same line in its
    // plane.
    for (name, current, slope) in [("cross-current", 0.5, 0.0), ("cross-slope", 0.0, 0.05)] {
        let mut s = cable_scenario::Scenario::preset("mooring-seabed-3d").unwrap();
        s.platform.heave = None;
        s.platform.sway = None;
        s.platform.motion = cable_scenario::PlatformMotion::Fixed;
        s.initial.shape = cable_scenario::Shape::Static;
        s.initial.angles.clear();
        s.initial.anchor = Some([200.0, -100.0]);
        s.initial.heading = Some(0.0);
        s.drag = cable_scenario::Drag::of(cable_scenario::DragModel::Morison);
        s.water.current = current;
        s.water.current_heading = 90.0;
        s.seabed.as_mut().unwrap().slope = [0.0, slope];
        assert!(s.static_leaves_plane());
        g.bench_function(BenchmarkId::new("in-space-60", name), |b| {
            b.iter(|| black_box(&s).equilibrium_3d().unwrap())
        });
    }
    for (n, length, slope) in [(60, 240.0, 0.0), (100, 400.0, 0.0), (100, 400.0, -0.1)] {
        let p = line(n, length, slope);
        let id = format!("{n}-links-{length}m-slope{slope}");
        g.bench_function(BenchmarkId::new("free-laid", id), |b| {
            b.iter(|| statics::solve(black_box(&p), 0.0, None).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
