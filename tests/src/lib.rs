//! Shared helpers for the integration tests: reference data and random states.

use std::path::PathBuf;

/// A state with its exact accelerations, from `data/reference/acc_*.csv`.
#[derive(Debug, Clone)]
pub struct RefState {
    /// `[y, θ_1..θ_n]`.
    pub q: Vec<f64>,
    /// `[ẏ, θ̇_1..θ̇_n]`.
    pub qd: Vec<f64>,
    /// `[ÿ, θ̈_1..θ̈_n]`.
    pub qdd: Vec<f64>,
}

/// Path of a file in `tests/data/`.
pub fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data").join(path)
}

/// Reads `acc_<end>_n<n>.csv`.
pub fn reference_states(end: &str, n: usize) -> Vec<RefState> {
    let path = data(&format!("reference/acc_{end}_n{n}.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let names = |p: &str, y: &str| {
        std::iter::once(y.to_string()).chain((1..=n).map(|i| format!("{p}{i}"))).collect::<Vec<_>>()
    };
    let (qn, qdn, qddn) = (names("th", "y"), names("thd", "yd"), names("thdd", "ydd"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let get = |cols: &[String]| cols.iter().map(|c| f[col(c)].parse::<f64>().expect("number")).collect();
            RefState { q: get(&qn), qd: get(&qdn), qdd: get(&qddn) }
        })
        .collect()
}

/// Largest absolute difference relative to the largest `|reference|`.
pub fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    got.iter().zip(want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale
}
