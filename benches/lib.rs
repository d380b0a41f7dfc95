//! Benchmarks of `cable` (run with `cargo bench -p cable-bench`): kept out of
//! the test build, since the generated models here take minutes to optimise.

/// A reproducible state of the reference files' distribution: θ in [−π, π],
/// rates in [−1, 1] (xorshift, so that every bench times the same state).
pub fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let q = (0..=n).map(|_| next() * std::f64::consts::PI).collect();
    let qd = (0..=n).map(|_| next()).collect();
    (q, qd)
}

/// The middle of `v` once sorted (the upper one of an even count), NaN for
/// none: what the ratio benches report over their rounds.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// The rounds a ratio bench runs: the first number among its arguments
/// (`cargo bench … -- ROUNDS`), else `default`.
pub fn rounds(default: usize) -> usize {
    std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(default)
}
