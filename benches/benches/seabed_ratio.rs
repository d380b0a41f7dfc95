//! Issue 14's speed target: the `mooring-seabed` preset (planar, 60 s) against
//! the same run without its `[seabed]`, alternated (with, without, with, …)
//! so that a shared machine's load falls on both alike, each timed by the
//! thread's CPU clock (`CLOCK_THREAD_CPUTIME_ID`), which a second process on
//! the other core does not advance. Prints each run's steps, rejections and
//! evaluations, and the median ratio of the CPU times.
//! `cargo bench -p cable-bench --bench seabed_ratio [-- ROUNDS]`.

use cable_bench::median;
use cable_cli::simulation::{self, Hooks, Sink, Status};
use cable_scenario::Scenario;

/// Frames are counted, not kept: the output's cost is not the integrator's.
struct Discard;

impl Sink for Discard {
    fn frame(&mut self, _row: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
}

/// CPU seconds, accepted and rejected steps, evaluations.
fn run(scenario: &Scenario) -> (f64, u64, u64, u64) {
    let p = simulation::prepare(scenario, &scenario.name, false).unwrap();
    let t0 = cpu_time::ThreadTime::now();
    let out = simulation::stream(&p, &mut Discard, Hooks::default()).unwrap();
    let cpu = t0.elapsed().as_secs_f64();
    assert!(matches!(out.status, Status::Completed), "{:?}", out.status);
    let s = out.stats;
    (cpu, s.accepted, s.rejected, s.rhs_evals)
}

fn main() {
    let rounds = cable_bench::rounds(5);
    let bed = Scenario::preset("mooring-seabed").unwrap();
    let bare = Scenario {
        seabed: None,
        ..bed.clone()
    };
    let mut ratios = Vec::new();
    for round in 0..rounds {
        let with = run(&bed);
        let without = run(&bare);
        let ratio = with.0 / without.0;
        println!(
            "round {round}: with the bed {:.3} s CPU, {} steps ({} rejected), {} evaluations; \
             without {:.3} s, {} ({}), {}; ratio {ratio:.2}",
            with.0, with.1, with.2, with.3, without.0, without.1, without.2, without.3,
        );
        ratios.push(ratio);
    }
    println!(
        "median ratio over {rounds} rounds: {:.2} (target ≤ 3)",
        median(ratios)
    );
}
