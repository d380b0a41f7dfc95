//! The recursion's layouts against each other: written out link by link
//! (`unroll = full`) or a loop over blocks of written-out links, with
//! `DynamicCable`'s loops as the baseline in the same run. This is the
//! measurement behind the generator's default (`cable_codegen::Unroll::Auto`).

use std::hint::black_box;

use cable_bench::state;
use cable_macros::cable_model;
use cable_runtime::{CableModel, CableParams, DynamicCable, End};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

cable_model!(n = 80, dense = false, unroll = full, name = Full80);
cable_model!(n = 80, dense = false, unroll = 16, name = Blocks80x16);
cable_model!(n = 96, dense = false, unroll = full, name = Full96);
cable_model!(n = 96, dense = false, unroll = 16, name = Blocks96x16);
cable_model!(n = 160, dense = false, unroll = full, name = Full160);
cable_model!(n = 160, dense = false, unroll = 16, name = Blocks160x16);
cable_model!(n = 320, dense = false, unroll = full, name = Full320);
cable_model!(n = 320, dense = false, unroll = 8, name = Blocks320x8);
cable_model!(n = 320, dense = false, unroll = 16, name = Blocks320x16);
cable_model!(n = 320, dense = false, unroll = 32, name = Blocks320x32);

/// A layout's name and how to build it.
type Layout<'a> = (&'a str, &'a dyn Fn(&CableParams) -> Box<dyn CableModel>);

fn group(c: &mut Criterion, n: usize, layouts: &[Layout<'_>]) {
    let p = CableParams::paper(n, End::Free);
    let (q, qd) = state(n);
    let mut qdd = vec![0.0; n + 1];
    let mut g = c.benchmark_group("layouts");
    let dynamic = DynamicCable::new(&p).unwrap();
    g.bench_function(BenchmarkId::new("dynamic", n), |b| {
        b.iter(|| dynamic.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
    });
    for (name, make) in layouts {
        let model = make(&p);
        g.bench_function(BenchmarkId::new(*name, n), |b| {
            b.iter(|| model.accelerations(0.0, black_box(&q), black_box(&qd), &mut qdd))
        });
    }
    g.finish();
}

fn layouts(c: &mut Criterion) {
    group(
        c,
        80,
        &[
            ("full", &|p| Box::new(Full80::new(p).unwrap())),
            ("blocks-16", &|p| Box::new(Blocks80x16::new(p).unwrap())),
        ],
    );
    group(
        c,
        96,
        &[
            ("full", &|p| Box::new(Full96::new(p).unwrap())),
            ("blocks-16", &|p| Box::new(Blocks96x16::new(p).unwrap())),
        ],
    );
    group(
        c,
        160,
        &[
            ("full", &|p| Box::new(Full160::new(p).unwrap())),
            ("blocks-16", &|p| Box::new(Blocks160x16::new(p).unwrap())),
        ],
    );
    group(
        c,
        320,
        &[
            ("full", &|p| Box::new(Full320::new(p).unwrap())),
            ("blocks-8", &|p| Box::new(Blocks320x8::new(p).unwrap())),
            ("blocks-16", &|p| Box::new(Blocks320x16::new(p).unwrap())),
            ("blocks-32", &|p| Box::new(Blocks320x32::new(p).unwrap())),
        ],
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = layouts
}
criterion_main!(benches);
