//! `--jobs 2` against `--jobs 1` on the sweep of `benches/sweep.rs`,
//! interleaved (1, 2, 1, 2, …) so that a shared machine's load falls on both
//! alike: each round's times, and the ratio of the fastest of each and of
//! the medians. `cargo bench -p cable-bench --bench sweep_ratio [-- ROUNDS]`.

use std::time::Instant;

use cable_cli::sweep::{Base, CaseStatus, run_cases};

#[path = "sweep_cases.rs"]
mod sweep_cases;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(10);
    let base = Base::load("paper-free").unwrap();
    let cases = sweep_cases::cases();
    let time = |jobs| {
        let t0 = Instant::now();
        let rows = run_cases(&base, &cases, jobs, None, &|_| {}).unwrap();
        let t = t0.elapsed().as_secs_f64();
        assert!(rows.iter().all(|r| r.status == CaseStatus::Completed));
        t
    };
    time(2);
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        one.push(time(1));
        two.push(time(2));
        println!(
            "round {round}: jobs 1 {:.1} ms, jobs 2 {:.1} ms, ratio {:.2}",
            one[round] * 1e3,
            two[round] * 1e3,
            one[round] / two[round]
        );
    }
    let fastest = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "fastest: jobs 1 {:.1} ms, jobs 2 {:.1} ms, throughput ratio {:.2}",
        fastest(&one) * 1e3,
        fastest(&two) * 1e3,
        fastest(&one) / fastest(&two)
    );
    let (m1, m2) = (median(&mut one), median(&mut two));
    println!(
        "median: jobs 1 {:.1} ms, jobs 2 {:.1} ms, throughput ratio {:.2}",
        m1 * 1e3,
        m2 * 1e3,
        m1 / m2
    );
}
