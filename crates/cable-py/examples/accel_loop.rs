//! The Rust side of bench/python_overhead.py: the loop `Model.accelerations`
//! runs over a batch, timed in Rust on the same model and states.
//!
//! `accel_loop PRESET STATES.f64 K ROUNDS` reads K states (q then q̇, each
//! `dof` little-endian f64s per state) and prints the median over ROUNDS of
//! the time per state, ns.

use std::time::Instant;

use cable::model::{Chain, choose};
use cable_scenario::Scenario;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let [_, preset, path, k, rounds] = args.as_slice() else {
        return Err("usage: accel_loop PRESET STATES.f64 K ROUNDS".into());
    };
    let s = Scenario::preset(preset).ok_or("no such preset")?;
    let params = s.params().map_err(|e| e.to_string())?;
    let (chain, name) = choose(&params, s.dimensions()).map_err(|e| e.to_string())?;
    let k: usize = k.parse().map_err(|_| "K")?;
    let rounds: usize = rounds.parse().map_err(|_| "ROUNDS")?;
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let values: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
        .collect();
    let dof = values.len() / (2 * k);
    let (q, qd) = values.split_at(k * dof);
    let mut out = vec![0.0; k * dof];
    let mut times = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let start = Instant::now();
        for (i, qdd) in out.chunks_exact_mut(dof).enumerate() {
            let (q, qd) = (&q[i * dof..][..dof], &qd[i * dof..][..dof]);
            match &chain {
                Chain::Planar(m) => m.accelerations(0.0, q, qd, qdd),
                Chain::Spatial(m) => m.accelerations(0.0, q, qd, qdd),
            }
        }
        times.push(start.elapsed().as_secs_f64() * 1e9 / k as f64);
        std::hint::black_box(&out);
    }
    times.sort_by(f64::total_cmp);
    println!("{name} {}", times[rounds / 2]);
    Ok(())
}
