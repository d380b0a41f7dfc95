//! `--jobs 2` against `--jobs 1` on the sweep of `benches/sweep.rs`,
//! interleaved (1, 2, 1, 2, …) so that a shared machine's load falls on both
//! alike. Each round times both and reads, on Linux, how much CPU other
//! processes took meanwhile (`/proc/stat` less this process's own time), so
//! that rounds the machine was busy in can be told apart: the ratios are
//! given over all rounds and over the quiet ones (others below 5 % of the
//! two cores). `cargo bench -p cable-bench --bench sweep_ratio [-- ROUNDS]`.

use std::time::Instant;

use cable_bench::median;
use cable_cli::sweep::{Base, CaseStatus, run_cases};

#[path = "sweep_cases.rs"]
mod sweep_cases;

/// CPU ticks: the machine's busy ones and this process's own (`None` off Linux).
fn ticks() -> Option<(u64, u64)> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let cpu: Vec<u64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .filter_map(|v| v.parse().ok())
        .collect();
    // user nice system idle iowait irq softirq steal …
    let busy = cpu
        .iter()
        .take(8)
        .enumerate()
        .filter(|(i, _)| *i != 3 && *i != 4)
        .map(|(_, v)| v)
        .sum();
    let own = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command's closing parenthesis; utime, stime are 14th, 15th.
    let rest: Vec<u64> = own
        .rsplit_once(')')?
        .1
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|v| v.parse().ok())
        .collect();
    Some((busy, rest.iter().sum()))
}

fn main() {
    let rounds = cable_bench::rounds(20);
    let base = Base::load("paper-free").unwrap();
    let cases = sweep_cases::cases();
    // Wall time of three sweeps on `jobs` threads, and the share of the two
    // cores that other processes used meanwhile.
    let time = |jobs| {
        let before = ticks();
        let t0 = Instant::now();
        for _ in 0..3 {
            let rows = run_cases(&base, &cases, jobs, None, &|_| {}).unwrap();
            assert!(rows.iter().all(|r| r.status == CaseStatus::Completed));
        }
        let wall = t0.elapsed().as_secs_f64() / 3.0;
        let others = match (before, ticks()) {
            (Some((b0, o0)), Some((b1, o1))) => {
                let others = b1.saturating_sub(b0).saturating_sub(o1 - o0) as f64 / 100.0;
                others / (2.0 * 3.0 * wall)
            }
            _ => f64::NAN,
        };
        (wall, others)
    };
    time(2);
    let mut all = Vec::new();
    let mut quiet = Vec::new();
    for round in 0..rounds {
        let (one, busy1) = time(1);
        let (two, busy2) = time(2);
        let ratio = one / two;
        println!(
            "round {round}: jobs 1 {:.1} ms (others {:.0} %), jobs 2 {:.1} ms (others {:.0} %), ratio {ratio:.2}",
            one * 1e3,
            busy1 * 100.0,
            two * 1e3,
            busy2 * 100.0,
        );
        all.push(ratio);
        if busy1 < 0.05 && busy2 < 0.05 {
            quiet.push(ratio);
        }
    }
    println!("median ratio, all {} rounds: {:.2}", all.len(), median(all));
    println!(
        "median ratio, {} quiet rounds (others < 5 %): {:.2}",
        quiet.len(),
        median(quiet)
    );
}
