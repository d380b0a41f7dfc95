//! `DynamicCable3` against the independent oracle of `cable_tests::oracle3d`
//! (MODEL3D.md's Lagrangian in spherical angles, differentiated by num-dual
//! and solved densely): node accelerations, energies and dissipated power,
//! at random 3D states and at the configurations the model's direction
//! vectors find hardest (horizontal links, nearly parallel and nearly folded
//! neighbours, links hanging straight down), and with a sloped seabed under
//! which some nodes lie, some sliding inside friction's smoothing band.
//!
//! Free end: agreement to a few 1e-14 everywhere. Fixed end: to 1e-7 (the
//! bound asserted is 1e-6). The 8e8 kg anchor makes the anchor link's
//! articulated inertia `8e8 − 8e8 + O(m)`, which costs `ε m_c/m` ≈ 2e-7 for
//! 1 kg links, as in the plane (docs/model.md, "Numerical facts"). Out of
//! the `x–z` plane, the moment balance `D` of the links above the anchor
//! has a rank-one part ~1e8 times its small eigenvalue; an explicit `1/det`
//! inverse there lost every digit (errors O(1), growing as `m_c²`), which
//! these tests caught, and the recursion now factors `D = L Δ Lᵀ`. The
//! oracle's own answer moves by 1e-14 under a 1-ulp change of the state.

use cable_runtime::model::params::Seabed;
use cable_runtime::space::{DynamicCable3, SpatialCable, dissipated_power, energy};
use cable_runtime::{CableParams, End, Forcing};
use cable_tests::oracle3d::{Chart, IDENTITY, Oracle3, Solve, TILTED, angles};
use cable_tests::{Rng, random_ocean_params, random_params, rel_diff};
use std::f64::consts::PI;

/// Paper drag with springs and dampers, or Morison drag in a sheared
/// current with added mass (the model takes one drag law at a time).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Family {
    Paper,
    Morison,
}

const FAMILIES: [Family; 2] = [Family::Paper, Family::Morison];

/// Every term on: random unequal links, a random current heading, and the
/// platform driven harmonically.
fn params(n: usize, end: End, family: Family, rng: &mut Rng) -> CableParams {
    let mut p = match family {
        Family::Paper => random_params(n, end, rng),
        Family::Morison => random_ocean_params(n, end, rng),
    };
    p.hydro.current.heading = rng.range(-PI, PI);
    p.platform.forcing = Forcing::Harmonic {
        amplitude: rng.range(100.0, 5000.0),
        omega: rng.range(0.2, 3.0),
        phase: rng.range(-PI, PI),
    };
    p
}

/// A state in the oracle's coordinates.
#[derive(Debug, Clone)]
struct State {
    charts: Vec<Chart>,
    x: Vec<f64>,
    xd: Vec<f64>,
}

/// A chart keeping `e` more than 25° from its poles (`±z` for the identity,
/// `±x` tilted), `tilted` if both do.
fn chart_for(e: [f64; 3], tilted: bool) -> Chart {
    if (tilted && e[0].abs() < 0.9) || e[2].abs() >= 0.9 {
        TILTED
    } else {
        IDENTITY
    }
}

/// The state with links along `dirs`, in charts chosen by `tilted`, random
/// heave and rates (link rates zero if `at_rest`).
fn state(
    dirs: &[[f64; 3]],
    tilted: impl Fn(usize, [f64; 3]) -> bool,
    at_rest: bool,
    rng: &mut Rng,
) -> State {
    let charts: Vec<Chart> = (dirs.iter().enumerate())
        .map(|(i, &e)| chart_for(e, tilted(i, e)))
        .collect();
    let mut x = vec![rng.range(-2.0, 2.0)];
    let mut xd = vec![rng.range(-1.0, 1.0)];
    for (chart, &e) in charts.iter().zip(dirs) {
        let (theta, phi) = angles(chart, e);
        x.extend([theta, phi]);
        let rate = if at_rest { 0.0 } else { 1.0 };
        xd.extend([rate * rng.range(-1.0, 1.0), rate * rng.range(-1.0, 1.0)]);
    }
    State { charts, x, xd }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| c / r)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn random_unit(rng: &mut Rng) -> [f64; 3] {
    let z = rng.range(-1.0, 1.0);
    let (s, c) = rng.range(-PI, PI).sin_cos();
    let r = (1.0 - z * z).sqrt();
    [r * c, r * s, z]
}

/// The angle between unit vectors.
fn bend(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = cross(a, b);
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
        .sqrt()
        .atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
}

/// `v` turned by `angle` about a random axis normal to it (Rodrigues).
fn turn(v: [f64; 3], angle: f64, rng: &mut Rng) -> [f64; 3] {
    let k = unit(cross(v, random_unit(rng)));
    let (s, c) = angle.sin_cos();
    let kv = cross(k, v);
    unit([0, 1, 2].map(|j| v[j] * c + kv[j] * s))
}

const DOWN: [f64; 3] = [0.0, 0.0, -1.0];

/// Random directions, every bend (joint 1 against the vertical) below 170°.
fn random_directions(n: usize, rng: &mut Rng) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = Vec::with_capacity(n);
    for _ in 0..n {
        let above = out.last().copied().unwrap_or(DOWN);
        let e = loop {
            let e = random_unit(rng);
            if bend(above, e) < 170f64.to_radians() {
                break e;
            }
        };
        out.push(e);
    }
    out
}

/// A random state: random directions, each link in a random chart that
/// keeps it away from the poles.
fn random_state(n: usize, rng: &mut Rng) -> State {
    let dirs = random_directions(n, rng);
    let flips: Vec<bool> = (0..n).map(|_| rng.unit() < 0.5).collect();
    state(&dirs, |i, _| flips[i], false, rng)
}

/// The configurations the direction-vector model finds hardest.
#[derive(Debug, Clone, Copy)]
enum Hard {
    /// `|e_z| < 1e-9`, straddling it, and exactly level links in a row.
    Horizontal,
    /// Bends of 0, 3e-5, 1e-6, 1e-4 ± 1 %, 1e-3 (joint 1 against the vertical too).
    Parallel,
    /// Bends of 165–175°.
    Folded,
    /// Straight down, or within 1e-9..1e-3 rad of it.
    Down,
    /// Level, then a 90° bend, then straight down.
    LBend,
    /// A helix.
    Helix,
}

const HARD: [Hard; 6] = [
    Hard::Horizontal,
    Hard::Parallel,
    Hard::Folded,
    Hard::Down,
    Hard::LBend,
    Hard::Helix,
];

fn pick<T: Copy>(values: &[T], rng: &mut Rng) -> T {
    values[(rng.unit() * values.len() as f64) as usize % values.len()]
}

fn hard_directions(kind: Hard, n: usize, rng: &mut Rng) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = Vec::with_capacity(n);
    let azimuth0 = rng.range(-PI, PI);
    let (alpha, delta) = (rng.range(0.3, 1.3), rng.range(0.3, 1.5));
    for i in 0..n {
        let above = out.last().copied().unwrap_or(DOWN);
        let e = match kind {
            Hard::Horizontal => {
                let z: f64 = pick(&[0.0, 1e-12, -1e-12, 0.999e-9, -1.001e-9, 1e-8, -1e-7], rng);
                let a = if i == 0 {
                    azimuth0
                } else {
                    let prev = above[1].atan2(above[0]);
                    prev + pick(&[0.0, 0.0, 1e-6, 1e-3, PI / 2.0, rng.range(-3.0, 3.0)], rng)
                };
                let r = (1.0 - z * z).sqrt();
                [r * a.cos(), r * a.sin(), z]
            }
            Hard::Parallel => {
                let beta = pick(&[0.0, 3e-5, 1e-6, 0.99e-4, 1e-4, 1.01e-4, 1e-3], rng);
                if i == 0 && rng.unit() < 0.5 {
                    random_unit(rng)
                } else {
                    turn(above, beta, rng)
                }
            }
            Hard::Folded => {
                let beta = pick(&[165.0, 169.0, 170.0, 171.0, 175.0], rng);
                turn(above, f64::to_radians(beta), rng)
            }
            Hard::Down => turn(DOWN, pick(&[0.0, 0.0, 1e-9, 1e-6, 1e-3], rng), rng),
            Hard::LBend if i < n / 2 => [azimuth0.cos(), azimuth0.sin(), 0.0],
            Hard::LBend => DOWN,
            Hard::Helix => {
                let (s, c) = (azimuth0 + delta * i as f64).sin_cos();
                [alpha.sin() * c, alpha.sin() * s, -alpha.cos()]
            }
        };
        out.push(e);
    }
    out
}

fn hard_state(kind: Hard, n: usize, at_rest: bool, rng: &mut Rng) -> State {
    let dirs = hard_directions(kind, n, rng);
    state(&dirs, |_, e| e[2].abs() > 0.5, at_rest, rng)
}

/// The model's node accelerations `P̈_0..P̈_n` from its `q̈`.
fn model_node_accelerations(p: &CableParams, t: f64, q: &[f64], qd: &[f64]) -> Vec<[f64; 3]> {
    let mut qdd = vec![0.0; q.len()];
    DynamicCable3::new(p)
        .unwrap()
        .accelerations(t, q, qd, &mut qdd);
    let mut node = [qdd[0], qdd[1], qdd[2]];
    let mut out = vec![node];
    for (i, link) in p.links.iter().enumerate() {
        node = [0, 1, 2].map(|j| node[j] + link.length * qdd[3 * (i + 1) + j]);
        out.push(node);
    }
    out
}

/// The oracle's solve: dense for the free end; for the fixed end the anchor
/// is kept out of the mass matrix (see [`Solve::Augmented`]), else the
/// oracle itself would lose cond·ε ~ 1e-7 (`augmented_solve_is_the_dense_one`).
fn solve_for(p: &CableParams) -> Solve {
    match p.end {
        End::Free => Solve::Dense,
        End::Fixed => Solve::Augmented,
    }
}

/// Largest node-acceleration difference, relative to the largest `|P̈|`.
fn acceleration_error(p: &CableParams, st: &State, t: f64) -> f64 {
    let oracle = Oracle3::new(p, st.charts.clone());
    let terms = oracle.terms(t, &st.x, &st.xd, solve_for(p));
    let want = oracle.node_accelerations(&st.x, &st.xd, &terms.xdd);
    let (q, qd) = oracle.model_state(&st.x, &st.xd);
    let got = model_node_accelerations(p, t, &q, &qd);
    rel_diff(got.as_flattened(), want.as_flattened())
}

/// Errors for a line of output.
fn row(errors: &[f64]) -> String {
    let cells: Vec<String> = errors.iter().map(|w| format!("{w:.1e}")).collect();
    cells.join(" ")
}

/// The seed of state `s` of size `n`, family `f`.
fn seed(n: usize, s: u64, f: usize, end: End) -> Rng {
    Rng::new(7919 * n as u64 + 104_729 * s + 31 * f as u64 + 17 * end as u64)
}

/// Worst node-acceleration error per family and `n = 1..=6` over `count`
/// states drawn by `draw`, printed, then asserted against `tol`.
fn sweep(end: End, tol: f64, count: u64, draw: impl Fn(usize, u64, &mut Rng) -> State) {
    let mut worst = [[0.0f64; 6]; 2];
    let mut failures = Vec::new();
    for (f, family) in FAMILIES.into_iter().enumerate() {
        for n in 1..=6 {
            for s in 0..count {
                let mut rng = seed(n, s, f, end);
                let p = params(n, end, family, &mut rng);
                let st = draw(n, s, &mut rng);
                let err = acceleration_error(&p, &st, rng.range(0.0, 100.0));
                if err.is_nan() || err > tol {
                    failures.push(format!("{family:?} n={n} state {s}: {err:.1e}"));
                }
                worst[f][n - 1] = worst[f][n - 1].max(err);
            }
        }
    }
    for (f, family) in FAMILIES.into_iter().enumerate() {
        eprintln!("{end} {family:?}: worst per n = 1..6: {}", row(&worst[f]));
    }
    let total = 2 * 6 * count as usize;
    assert!(
        failures.is_empty(),
        "{} of {total} states beyond {tol:e}, e.g. {:?}",
        failures.len(),
        &failures[..failures.len().min(5)]
    );
}

fn hard(n: usize, s: u64, rng: &mut Rng) -> State {
    hard_state(HARD[s as usize % HARD.len()], n, s % 4 == 3, rng)
}

#[test]
fn free_end_random_states() {
    sweep(End::Free, 1e-12, 50, |n, _, rng| random_state(n, rng));
}

#[test]
fn free_end_hard_states() {
    sweep(End::Free, 1e-12, 36, hard);
}

/// The fixed end's bound. The oracle's augmented solve is good to ~1e-14
/// (it moves by that under a 1-ulp change of the state), so the bound is
/// the model's: its recursion forms the anchor link's articulated inertia
/// as `8e8 − 8e8 + O(m)` kg, which leaves `ε m_c / m ≈ 2e-7` for the
/// lightest links here (1 kg), as in the planar model (docs/model.md,
/// "Numerical facts worth knowing"). Met in the `x–z` plane (1e-7).
const FIXED_TOL: f64 = 1e-6;

/// A planar shape in the `x–z` plane.
fn planar(n: usize, rng: &mut Rng) -> State {
    let dirs: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            let (s, c) = rng.range(-2.5, 2.5).sin_cos();
            [s, 0.0, -c]
        })
        .collect();
    state(&dirs, |_, e| e[2].abs() > 0.5, false, rng)
}

#[test]
fn fixed_end_planar_states() {
    sweep(End::Fixed, FIXED_TOL, 50, |n, _, rng| planar(n, rng));
}

/// Genuinely 3D states at the fixed end: with an explicit inverse of `D`
/// the errors grew as m_c² (6e-13 at 800 kg, O(1) at 8e8 for n ≥ 3).
#[test]
fn fixed_end_random_states() {
    sweep(End::Fixed, FIXED_TOL, 50, |n, _, rng| random_state(n, rng));
}

/// The hard configurations at the fixed end.
#[test]
fn fixed_end_hard_states() {
    sweep(End::Fixed, FIXED_TOL, 36, hard);
}

/// The model alone, no oracle: a planar fixed-end state turned about `z`
/// by 0.7 rad must give the same node accelerations turned (MODEL3D.md,
/// "Rotation about z"), to the fixed end's round-off.
#[test]
fn fixed_end_turned_about_z() {
    let (s, c) = 0.7f64.sin_cos();
    let turn = |v: &[f64]| -> Vec<f64> {
        v.chunks(3)
            .flat_map(|u| [c * u[0] - s * u[1], s * u[0] + c * u[1], u[2]])
            .collect()
    };
    let mut worst = [0.0f64; 6];
    for n in 1..=6 {
        for k in 0..50 {
            let mut rng = seed(n, k, 0, End::Fixed);
            let mut p = params(n, End::Fixed, Family::Paper, &mut rng);
            p.hydro.current.heading = 0.0;
            let st = planar(n, &mut rng);
            let (q, qd) = Oracle3::new(&p, st.charts.clone()).model_state(&st.x, &st.xd);
            let want = turn(model_node_accelerations(&p, 1.0, &q, &qd).as_flattened());
            let got = model_node_accelerations(&p, 1.0, &turn(&q), &turn(&qd));
            worst[n - 1] = worst[n - 1].max(rel_diff(got.as_flattened(), &want));
        }
    }
    eprintln!(
        "fixed, turned by 0.7 rad: worst per n = 1..6: {}",
        row(&worst)
    );
    assert!(worst.iter().all(|&w| w < FIXED_TOL), "{}", row(&worst));
}

/// The oracle's fixed-end answer is well conditioned: a 1-ulp change of
/// every coordinate moves it by round-off (n ≥ 2; with one link the
/// anchor locks the cable and the problem itself is touchier). The
/// model's moves by as much as it differs from the oracle (printed).
#[test]
fn fixed_end_oracle_is_stable() {
    let (mut oracle_moves, mut model_moves) = (0.0f64, 0.0f64);
    for (f, family) in FAMILIES.into_iter().enumerate() {
        for n in 2..=6 {
            for k in 0..20 {
                let mut rng = seed(n, k, f, End::Fixed);
                let p = params(n, End::Fixed, family, &mut rng);
                let a = random_state(n, &mut rng);
                let mut b = a.clone();
                b.x.iter_mut().for_each(|v| *v *= 1.0 + f64::EPSILON);
                let run = |st: &State| {
                    let o = Oracle3::new(&p, st.charts.clone());
                    let xdd = o.terms(1.0, &st.x, &st.xd, Solve::Augmented).xdd;
                    let (q, qd) = o.model_state(&st.x, &st.xd);
                    let model = model_node_accelerations(&p, 1.0, &q, &qd);
                    (o.node_accelerations(&st.x, &st.xd, &xdd), model)
                };
                let ((oa, ma), (ob, mb)) = (run(&a), run(&b));
                oracle_moves = oracle_moves.max(rel_diff(ob.as_flattened(), oa.as_flattened()));
                model_moves = model_moves.max(rel_diff(mb.as_flattened(), ma.as_flattened()));
            }
        }
    }
    eprintln!("1 ulp moves the oracle by {oracle_moves:.1e}, the model by {model_moves:.1e}");
    assert!(oracle_moves < 1e-12, "{oracle_moves:e}");
}

/// The augmented solve against the dense one: to 1e-12 with a 800 kg end
/// body, and to the dense solve's cond·ε with the 8e8 kg anchor.
#[test]
fn augmented_solve_is_the_dense_one() {
    for (mass, tol) in [
        (8e2, 1e-12),
        (cable_runtime::model::params::ANCHOR_MASS, 1e-6),
    ] {
        let mut worst = 0.0f64;
        for (f, family) in FAMILIES.into_iter().enumerate() {
            for n in 1..=6 {
                for s in 0..20 {
                    let mut rng = seed(n, s, f, End::Fixed);
                    let mut p = params(n, End::Fixed, family, &mut rng);
                    p.terminal.mass = mass;
                    let st = random_state(n, &mut rng);
                    let oracle = Oracle3::new(&p, st.charts.clone());
                    let acc = |solve| {
                        let xdd = oracle.terms(1.0, &st.x, &st.xd, solve).xdd;
                        oracle.node_accelerations(&st.x, &st.xd, &xdd)
                    };
                    let (dense, aug) = (acc(Solve::Dense), acc(Solve::Augmented));
                    worst = worst.max(rel_diff(dense.as_flattened(), aug.as_flattened()));
                }
            }
        }
        eprintln!("end body {mass:e} kg: dense against augmented {worst:.1e}");
        assert!(worst < tol, "{mass:e} kg: {worst:e}");
    }
}

/// `(θ̇, φ̇)` of the rate `ed` of the direction `e` in `chart`.
fn rates(chart: &Chart, e: [f64; 3], ed: [f64; 3]) -> (f64, f64) {
    let (theta, phi) = angles(chart, e);
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    let ud: Vec<f64> = (0..3)
        .map(|k| (0..3).map(|j| chart[j][k] * ed[j]).sum())
        .collect();
    let dot = |a: [f64; 3]| a[0] * ud[0] + a[1] * ud[1] + a[2] * ud[2];
    (dot([ct * cp, ct * sp, st]), dot([-sp, cp, 0.0]) / st)
}

/// The oracle's node accelerations do not depend on its charts: every link
/// that can be is described in the other chart, same directions and rates.
#[test]
fn oracle_is_chart_independent() {
    let mut worst = 0.0f64;
    for (f, family) in FAMILIES.into_iter().enumerate() {
        for n in 1..=6 {
            for s in 0..20 {
                let mut rng = seed(n, s, f, End::Free);
                let p = params(n, End::Free, family, &mut rng);
                let a = random_state(n, &mut rng);
                let (q, qd) = Oracle3::new(&p, a.charts.clone()).model_state(&a.x, &a.xd);
                let mut b = a.clone();
                for i in 0..n {
                    let e = [q[3 * i + 3], q[3 * i + 4], q[3 * i + 5]];
                    let ed = [qd[3 * i + 3], qd[3 * i + 4], qd[3 * i + 5]];
                    b.charts[i] = chart_for(e, a.charts[i] == IDENTITY);
                    let ((th, ph), (wt, wp)) =
                        (angles(&b.charts[i], e), rates(&b.charts[i], e, ed));
                    b.x[2 * i + 1..2 * i + 3].copy_from_slice(&[th, ph]);
                    b.xd[2 * i + 1..2 * i + 3].copy_from_slice(&[wt, wp]);
                }
                let acc = |st: &State| {
                    let o = Oracle3::new(&p, st.charts.clone());
                    let xdd = o.terms(2.0, &st.x, &st.xd, Solve::Dense).xdd;
                    o.node_accelerations(&st.x, &st.xd, &xdd)
                };
                worst = worst.max(rel_diff(acc(&b).as_flattened(), acc(&a).as_flattened()));
            }
        }
    }
    eprintln!("oracle in other charts: {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Every state the comparisons of energy and power run over: random and
/// hard, both ends, both families.
fn for_every_state(mut check: impl FnMut(&CableParams, &State, f64)) {
    for end in [End::Free, End::Fixed] {
        for (f, family) in FAMILIES.into_iter().enumerate() {
            for n in 1..=6 {
                for s in 0..24 {
                    let mut rng = seed(n, s, f, end);
                    let p = params(n, end, family, &mut rng);
                    let st = if s % 2 == 0 {
                        random_state(n, &mut rng)
                    } else {
                        hard(n, s / 2, &mut rng)
                    };
                    check(&p, &st, rng.range(0.0, 100.0));
                }
            }
        }
    }
}

#[test]
fn energies_match_the_oracle() {
    let (mut worst_t, mut worst_v) = (0.0f64, 0.0f64);
    for_every_state(|p, st, _| {
        let oracle = Oracle3::new(p, st.charts.clone());
        let (q, qd) = oracle.model_state(&st.x, &st.xd);
        let got = energy(p, &q, &qd);
        let (t, v) = (oracle.kinetic(&st.x, &st.xd), oracle.potential(&st.x));
        // The model measures gravity's potential from the cable hanging
        // straight down, as the planar model does; the oracle from the
        // hang-off. They differ by g (Σ w_i depth(G_i) + w_c L) hanging down.
        let mut depth = 0.0;
        let mut offset = 0.0;
        for l in &p.links {
            offset += l.wet_mass * (depth + 0.5 * l.length);
            depth += l.length;
        }
        let v = v + p.gravity * (offset + p.terminal.wet_mass * depth);
        // V's scale: its terms' sizes (gravity's can cancel between links).
        let reach: f64 = p.links.iter().map(|l| l.length).sum();
        let weights: f64 = p
            .links
            .iter()
            .map(|l| l.wet_mass.abs() * l.length)
            .sum::<f64>()
            + p.terminal.wet_mass.abs() * reach;
        let scale_v = v.abs() + p.gravity * weights;
        let (et, ev) = (
            (got.kinetic - t).abs() / t,
            (got.potential - v).abs() / scale_v,
        );
        assert!(et < 1e-13 && ev < 1e-13, "T {et:e} V {ev:e}: {st:?}");
        (worst_t, worst_v) = (worst_t.max(et), worst_v.max(ev));
    });
    eprintln!("energy: T {worst_t:.1e}, V {worst_v:.1e}");
}

#[test]
fn dissipated_power_matches_the_oracle() {
    let mut worst = 0.0f64;
    for_every_state(|p, st, t| {
        let oracle = Oracle3::new(p, st.charts.clone());
        let (q, qd) = oracle.model_state(&st.x, &st.xd);
        let model = DynamicCable3::new(p).unwrap();
        let got = dissipated_power(model.coefficients(), p, t, &q, &qd);
        let q_nc = oracle
            .terms(t, &st.x, &st.xd, Solve::Dense)
            .non_conservative();
        let parts: Vec<f64> = q_nc.iter().zip(&st.xd).map(|(a, b)| -a * b).collect();
        let want: f64 = parts.iter().sum();
        let scale: f64 = parts.iter().map(|v| v.abs()).sum();
        let err = (got - want).abs() / scale;
        assert!(err < 1e-13, "{err:e}: {got} against {want}, {st:?}");
        worst = worst.max(err);
    });
    eprintln!("dissipated power: {worst:.1e}");
}

/// A seabed through the state's nodes: random slope, contact and friction,
/// placed so that about half of the nodes are below it. The stiffness is
/// small enough that penetrations of metres give forces of gravity's size
/// (the law is MoorDyn's at any stiffness), and `v_ε` is of the nodes'
/// speeds, so that some slide inside the smoothing band and some beyond it.
fn with_seabed(p: &mut CableParams, st: &State, rng: &mut Rng) {
    let (q, _) = Oracle3::new(p, st.charts.clone()).model_state(&st.x, &st.xd);
    let slope = [rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)];
    let mut node = [q[0], q[1], q[2]];
    let mut heights = Vec::new();
    for (i, link) in p.links.iter().enumerate() {
        node = [0, 1, 2].map(|k| node[k] + link.length * q[3 + 3 * i + k]);
        heights.push(node[2] - slope[0] * node[0] - slope[1] * node[1]);
    }
    heights.sort_by(f64::total_cmp);
    let m = heights.len() / 2;
    let level = if heights.len() == 1 {
        heights[0] + rng.range(-0.5, 0.5)
    } else {
        0.5 * (heights[m - 1] + heights[m])
    };
    p.seabed = Some(Seabed {
        depth: -level,
        slope,
        stiffness: rng.range(1e2, 1e4),
        damping: rng.range(10.0, 1e3),
        friction: rng.range(0.1, 1.0),
        friction_axial: rng.range(0.1, 1.0),
        friction_velocity: rng.range(0.05, 2.0),
        end_area: (rng.unit() < 0.5).then(|| rng.range(0.01, 0.5)),
    });
}

/// Every state of the seabed comparisons: random and hard, both ends, both
/// families, with [`with_seabed`]; how many nodes were in contact, in the
/// friction's smoothing band and free is counted and printed.
fn for_every_bed_state(mut check: impl FnMut(&CableParams, &State, f64)) {
    let (mut below, mut band, mut free) = (0, 0, 0);
    for end in [End::Free, End::Fixed] {
        for (f, family) in FAMILIES.into_iter().enumerate() {
            for n in 1..=6 {
                for s in 0..16 {
                    let mut rng = seed(n, 1000 + s, f, end);
                    let mut p = params(n, end, family, &mut rng);
                    let st = if s % 2 == 0 {
                        random_state(n, &mut rng)
                    } else {
                        hard(n, s / 2, &mut rng)
                    };
                    with_seabed(&mut p, &st, &mut rng);
                    let bed = p.seabed.unwrap();
                    let (q, qd) = Oracle3::new(&p, st.charts.clone()).model_state(&st.x, &st.xd);
                    let (mut node, mut rate) = ([q[0], q[1], q[2]], [qd[0], qd[1], qd[2]]);
                    for (i, link) in p.links.iter().enumerate() {
                        node = [0, 1, 2].map(|k| node[k] + link.length * q[3 + 3 * i + k]);
                        rate = [0, 1, 2].map(|k| rate[k] + link.length * qd[3 + 3 * i + k]);
                        if bed.penetration(node) <= 0.0 {
                            free += 1;
                        } else if rate[0].hypot(rate[1]) < bed.friction_velocity {
                            band += 1;
                        } else {
                            below += 1;
                        }
                    }
                    check(&p, &st, rng.range(0.0, 100.0));
                }
            }
        }
    }
    eprintln!("nodes: {below} sliding in contact, {band} in the smoothing band, {free} free");
    assert!(below > 50 && band > 20 && free > 50);
}

/// The seabed's forces through the oracle's own node Jacobians: node
/// accelerations as tight as without a bed (free end 1e-12, fixed end the
/// anchor's bound of 1e-6).
#[test]
fn seabed_contact_matches_the_oracle() {
    let (mut free, mut fixed) = (0.0f64, 0.0f64);
    for_every_bed_state(|p, st, t| {
        let err = acceleration_error(p, st, t);
        let (worst, tol) = match p.end {
            End::Free => (&mut free, 1e-12),
            End::Fixed => (&mut fixed, 1e-6),
        };
        assert!(err <= tol, "{err:e} ({}): {st:?}, {:?}", p.end, p.seabed);
        *worst = worst.max(err);
    });
    eprintln!("with a seabed: free end {free:.1e}, fixed end {fixed:.1e}");
}

/// The contact springs' energy is potential, and the contact damping and
/// friction are in the dissipated power, as the oracle has them.
#[test]
fn seabed_energy_and_power_match_the_oracle() {
    let (mut worst_v, mut worst_p) = (0.0f64, 0.0f64);
    for_every_bed_state(|p, st, t| {
        let bare = CableParams {
            seabed: None,
            ..p.clone()
        };
        let (q, qd) = Oracle3::new(p, st.charts.clone()).model_state(&st.x, &st.xd);
        let got = energy(p, &q, &qd).potential - energy(&bare, &q, &qd).potential;
        let oracle = Oracle3::new(p, st.charts.clone());
        let want =
            oracle.potential(&st.x) - Oracle3::new(&bare, st.charts.clone()).potential(&st.x);
        let scale = want.abs() + energy(&bare, &q, &qd).potential.abs();
        let ev = (got - want).abs() / scale;
        assert!(ev < 1e-13, "contact energy {got} against {want}");
        let model = DynamicCable3::new(p).unwrap();
        let power = dissipated_power(model.coefficients(), p, t, &q, &qd);
        let q_nc = oracle
            .terms(t, &st.x, &st.xd, Solve::Dense)
            .non_conservative();
        let parts: Vec<f64> = q_nc.iter().zip(&st.xd).map(|(a, b)| -a * b).collect();
        let want: f64 = parts.iter().sum();
        let ep = (power - want).abs() / parts.iter().map(|v| v.abs()).sum::<f64>();
        assert!(ep < 1e-13, "dissipated power {power} against {want}");
        (worst_v, worst_p) = (worst_v.max(ev), worst_p.max(ep));
    });
    eprintln!("with a seabed: contact energy {worst_v:.1e}, dissipated power {worst_p:.1e}");
}
