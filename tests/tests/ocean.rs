//! Ocean physics beyond the paper: added mass, Morison drag in a current, a
//! wave-driven or prescribed platform. Checked against the autodiff oracle
//! (whose Lagrangian carries the added mass's kinetic energy and whose drag is
//! mapped by its own Jacobian), virtual work, energy, and analytic results.

use std::convert::Infallible;

use cable_macros::cable_model;
use cable_runtime::generated::Cable60;
use cable_runtime::integrate::Integrator;
use cable_runtime::simulate::Dissipating;
use cable_runtime::{
    CableModel, CableParams, DragLaw, DynamicCable, End, Forcing, Jonswap, Motion, ParamError,
    Waves,
};
use cable_scenario::Scenario;
use cable_tests::{
    Rng, one_link_in_current, oracle, platform_residual, random_ocean_params, rel_diff,
    subtract_joint_couples, xd,
};

cable_model!(n = 1, ocean = true, name = Ocean1);
cable_model!(n = 2, ocean = true, name = Ocean2);
cable_model!(n = 3, ocean = true, name = Ocean3);
cable_model!(n = 5, ocean = true, name = Ocean5);
cable_model!(n = 4, end = fixed, ocean = true, name = OceanFixed4);
cable_model!(n = 6, dense = false, ocean = true, name = OceanFast6);

const STATES: usize = 40;
/// Round-off of O(n²) sums of O(1) terms, with margin (as in the oracle tests).
const TERMS_TOL: f64 = 1e-12;

/// Every term and both acceleration paths of `M` and `DynamicCable` against the
/// oracle, at random states of random cables with added mass, Morison drag and
/// a sheared current.
fn check<M: CableModel>(n: usize, end: End, seed: u64) {
    let mut rng = Rng::new(seed);
    for s in 0..STATES {
        let p = random_ocean_params(n, end, &mut Rng::new(seed * 1000 + (s / 4) as u64));
        let models: [Box<dyn CableModel>; 2] = [
            Box::new(M::new(&p).unwrap()),
            Box::new(DynamicCable::new(&p).unwrap()),
        ];
        let (q, qd) = rng.state(n);
        let o = oracle::terms(&p, &q, &qd);
        let d = n + 1;
        let mut qdd = [vec![0.0; d], vec![0.0; d]];
        for (which, m) in models.iter().enumerate() {
            let ctx = format!("n={n} {end} state {s} model {which}");
            let mut mat = vec![0.0; d * d];
            m.mass_matrix(&q, &mut mat);
            let e = rel_diff(&mat, &o.mass);
            assert!(e <= TERMS_TOL, "{ctx}: I(q) {e:e}");
            let mut v = vec![0.0; d];
            m.coriolis(&q, &qd, &mut v);
            let e = rel_diff(&v, &o.coriolis);
            assert!(e <= TERMS_TOL, "{ctx}: F {e:e}");
            m.drag(&q, &qd, &mut v);
            let e = rel_diff(&v, &o.drag);
            assert!(e <= TERMS_TOL, "{ctx}: T {e:e}");
            m.accelerations(0.0, &q, &qd, &mut qdd[which]);
            let mut dense = vec![0.0; d];
            m.accelerations_dense(0.0, &q, &qd, &mut dense).unwrap();
            if end == End::Free {
                let e = rel_diff(&qdd[which], &o.accelerations);
                assert!(e <= 1e-11, "{ctx}: q̈ O(n) {e:e}");
                let e = rel_diff(&dense, &o.accelerations);
                assert!(e <= 1e-11, "{ctx}: q̈ dense {e:e}");
            } else {
                // The anchor's 8e8 kg makes the dense solve lose ~cond·ε (docs/model.md).
                let e = rel_diff(&qdd[which], &dense);
                assert!(e <= 1e-6, "{ctx}: q̈ O(n) vs dense {e:e}");
            }
        }
        // The same operations in the same order: the same bits.
        assert_eq!(
            qdd[0], qdd[1],
            "n={n} {end} state {s}: generated vs dynamic q̈"
        );
    }
}

#[test]
fn ocean_models_match_the_oracle_n1() {
    check::<Ocean1>(1, End::Free, 11);
}

#[test]
fn ocean_models_match_the_oracle_n2() {
    check::<Ocean2>(2, End::Free, 12);
}

#[test]
fn ocean_models_match_the_oracle_n3() {
    check::<Ocean3>(3, End::Free, 13);
}

#[test]
fn ocean_models_match_the_oracle_n5() {
    check::<Ocean5>(5, End::Free, 15);
}

#[test]
fn ocean_models_match_the_oracle_fixed_n4() {
    check::<OceanFixed4>(4, End::Fixed, 24);
}

#[test]
fn ocean_models_match_the_oracle_dense_false_n6() {
    check::<OceanFast6>(6, End::Free, 16);
}

/// `Q·q̇ = Σ F_i·v_i`: the generalised drag does the physical drag forces'
/// work, at random states in a sheared current. And in the water's frame drag
/// only takes energy out: `Σ F_i·(v_i − u_i) ≤ 0`.
#[test]
fn morison_drag_does_the_work_of_the_physical_forces() {
    let mut worst = 0.0f64;
    for (n, end) in [
        (1, End::Free),
        (3, End::Free),
        (5, End::Free),
        (4, End::Fixed),
    ] {
        let mut rng = Rng::new(100 + n as u64);
        for s in 0..50 {
            let p = random_ocean_params(n, end, &mut Rng::new(7000 + s));
            let (q, qd) = rng.state(n);
            let (forces, vels, _) = oracle::morison_forces(&p, &q, &qd);
            let physical: f64 = forces
                .iter()
                .zip(&vels)
                .map(|(f, v)| f[0] * v[0] + f[1] * v[1])
                .sum();
            let scale: f64 = forces
                .iter()
                .zip(&vels)
                .map(|(f, v)| (f[0] * v[0]).abs() + (f[1] * v[1]).abs())
                .sum();
            let models: [Box<dyn CableModel>; 2] = [
                Box::new(DynamicCable::new(&p).unwrap()),
                match n {
                    1 => Box::new(Ocean1::new(&p).unwrap()),
                    3 => Box::new(Ocean3::new(&p).unwrap()),
                    5 => Box::new(Ocean5::new(&p).unwrap()),
                    _ => Box::new(OceanFixed4::new(&p).unwrap()),
                },
            ];
            for m in &models {
                let mut t = vec![0.0; n + 1];
                m.drag(&q, &qd, &mut t);
                let generalised: f64 = t.iter().zip(&qd).map(|(a, b)| a * b).sum();
                let e = (generalised - physical).abs() / scale;
                worst = worst.max(e);
                assert!(
                    e <= 1e-12,
                    "n={n} {end} state {s}: Q·q̇ {generalised} vs ΣF·v {physical}"
                );
            }
            // Dissipation in the water's frame.
            let mut depth = q[0];
            let mut water_power = 0.0;
            for (i, (f, v)) in forces.iter().zip(&vels).enumerate() {
                let d = if i < n {
                    let l = p.links[i].length;
                    let centre = depth + 0.5 * l * q[i + 1].cos();
                    depth += l * q[i + 1].cos();
                    centre
                } else {
                    depth
                };
                let u = p.hydro.current.at(d);
                water_power += f[0] * (v[0] - u) + f[1] * v[1];
            }
            assert!(
                water_power <= 1e-12 * scale,
                "drag put energy in: {water_power}"
            );
        }
    }
    eprintln!("virtual work: worst |Q·q̇ − ΣF·v| / Σ|F·v| = {worst:.1e}");
}

/// Integrates `model` from `(q0, q̇0)` to `t_end` and returns every frame's `q`.
fn frames<M: CableModel>(
    model: &M,
    q0: &[f64],
    qd0: &[f64],
    t_end: f64,
    frame_dt: f64,
    tol: f64,
) -> Vec<(f64, Vec<f64>)> {
    let d = model.dof();
    let mut y0 = q0.to_vec();
    y0.extend_from_slice(qd0);
    y0.push(0.0);
    let mut out = Vec::new();
    Integrator::dopri5(tol, tol)
        .integrate(
            &Dissipating::new(model),
            0.0,
            &y0,
            t_end,
            frame_dt,
            |t, y: &[f64]| {
                out.push((t, y[..d].to_vec()));
                Ok::<(), Infallible>(())
            },
        )
        .unwrap();
    out
}

/// One link in a uniform current, normal drag only, settles where the drag
/// moment equals the wet-gravity moment:
/// `½ ρ_w C_dn d l (U cos θ)² · l/2 = α^w_1 g l sin θ`, solved by bisection.
/// Tangential drag acts along the link, through the pivot: it changes nothing.
#[test]
fn one_link_settles_at_the_angle_where_current_balances_gravity() {
    for (u, c_dt, added) in [
        (0.3, 0.0, 0.0),
        (0.6, 0.0, 1.0),
        (0.6, 0.05, 1.0),
        (-0.4, 0.0, 0.0),
    ] {
        let (p, want) = one_link_in_current(u, c_dt, added, Motion::Fixed);
        let model = Ocean1::new(&p).unwrap();
        let run = frames(&model, &[0.0, 0.0], &[0.0, 0.0], 120.0, 1.0, 1e-10);
        let (_, q) = run.last().unwrap();
        let err = (q[1] - want).abs();
        eprintln!(
            "U = {u}, C_dt = {c_dt}, C_a = {added}: θ = {:.9} rad, want {want:.9}, error {err:.1e}",
            q[1]
        );
        assert!(err <= 1e-6, "θ = {} rad, want {want}", q[1]);
    }
}

/// A vertical cable does not couple to the heave (`I_0i = 0` at `θ = 0`), so
/// under `F₀ sin ωt` the platform is a damped oscillator of mass `I_00`:
/// steady amplitude `F₀ / √((k_m − I_00 ω²)² + (c_m ω)²)`, through resonance.
#[test]
fn heave_response_of_a_vertical_cable_is_the_oscillators() {
    let f0 = 200.0;
    let base = CableParams::paper(4, End::Free);
    let i00 =
        base.platform.mass + base.terminal.mass + base.links.iter().map(|l| l.mass).sum::<f64>();
    let (k, c) = (base.platform.stiffness, base.platform.damping);
    let resonance = (k / i00).sqrt();
    let mut worst = 0.0f64;
    for ratio in [0.4, 0.8, 0.95, 1.0, 1.05, 1.3, 2.0] {
        let omega = ratio * resonance;
        let mut p = base.clone();
        p.platform.forcing = Forcing::Harmonic {
            amplitude: f0,
            omega,
            phase: 0.0,
        };
        let model = DynamicCable::new(&p).unwrap();
        // Transients decay as exp(−c t / 2 I_00): 700 s leaves ~1e-5 of them.
        let period = std::f64::consts::TAU / omega;
        let cycles = (100.0 / period).ceil();
        let t_end = 700.0;
        let run = frames(&model, &[0.0; 5], &[0.0; 5], t_end, period / 64.0, 1e-10);
        // Least squares of y on sin and cos over whole periods at the end.
        let start = t_end - cycles * period;
        let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (t, q) in run.iter().filter(|(t, _)| *t >= start - 1e-9) {
            assert!(q[1..].iter().all(|&a| a == 0.0), "the cable stays vertical");
            let (s, co) = (omega * t).sin_cos();
            ss += s * s;
            sc += s * co;
            cc += co * co;
            ys += q[0] * s;
            yc += q[0] * co;
        }
        let det = ss * cc - sc * sc;
        let (a, b) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
        let got = a.hypot(b);
        let want = f0 / ((k - i00 * omega * omega).powi(2) + (c * omega).powi(2)).sqrt();
        let err = (got / want - 1.0).abs();
        worst = worst.max(err);
        eprintln!("ω/ω_n = {ratio}: amplitude {got:.6} m, want {want:.6} m, error {err:.1e}");
        assert!(err <= 1e-3, "ω = {omega}: {got} vs {want}");
    }
    eprintln!("heave response: worst relative error {worst:.1e}");
}

/// Without dampers or drag, added mass keeps the total energy (its kinetic
/// energy included) constant: its velocity terms come from a Lagrangian.
#[test]
fn added_mass_conserves_energy() {
    let mut p = CableParams::paper(5, End::Free);
    p.platform.damping = 0.0;
    for (i, link) in p.links.iter_mut().enumerate() {
        link.damping = 0.0;
        link.drag = 0.0;
        link.added_mass = link.mass * (0.5 + 0.3 * i as f64);
    }
    p.terminal.added_mass = 25.0;
    let model = Ocean5::new(&p).unwrap();
    let q0 = [0.0, 1.2, 0.9, 0.4, -0.3, 0.2];
    let qd0 = [0.3, 0.0, 0.5, -0.2, 0.0, 0.1];
    let e0 = model.energy(&q0, &qd0).total();
    let run = frames(&model, &q0, &qd0, 30.0, 0.5, 1e-12);
    let mut worst = 0.0f64;
    let mut qd = vec![0.0; 6];
    // Velocities are not in `frames`; integrate again with them.
    let mut y0 = q0.to_vec();
    y0.extend_from_slice(&qd0);
    y0.push(0.0);
    Integrator::dop853(1e-12, 1e-12)
        .integrate(
            &Dissipating::new(&model),
            0.0,
            &y0,
            30.0,
            0.5,
            |_, y: &[f64]| {
                qd.copy_from_slice(&y[6..12]);
                let e = model.energy(&y[..6], &qd).total();
                worst = worst.max((e - e0).abs() / e0.abs());
                Ok::<(), Infallible>(())
            },
        )
        .unwrap();
    assert_eq!(run.len(), 61);
    eprintln!("added mass, conservative: energy drift {worst:.1e} over 30 s");
    assert!(worst <= 1e-9, "drift {worst:e}");
}

/// A prescribed heave moves the platform exactly as told, and the dense solve
/// agrees with the recursion under it.
#[test]
fn a_prescribed_heave_is_followed() {
    let mut p = CableParams::paper(5, End::Free);
    let heave = Waves::regular(1.5, 0.7, 0.3);
    p.platform.motion = Motion::Prescribed(heave.clone());
    let model = DynamicCable::new(&p).unwrap();
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        let (q, qd) = rng.state(5);
        let t = rng.range(0.0, 10.0);
        let (mut a, mut b) = (vec![0.0; 6], vec![0.0; 6]);
        model.accelerations(t, &q, &qd, &mut a);
        model.accelerations_dense(t, &q, &qd, &mut b).unwrap();
        assert_eq!(a[0], heave.acceleration(t));
        assert!(rel_diff(&a, &b) <= 1e-11, "{:e}", rel_diff(&a, &b));
    }
    let q0 = [heave.value(0.0), 0.5, 0.5, 0.5, 0.5, 0.5];
    let qd0 = [heave.rate(0.0), 0.0, 0.0, 0.0, 0.0, 0.0];
    let worst = frames(&model, &q0, &qd0, 20.0, 0.1, 1e-10)
        .iter()
        .map(|(t, q)| (q[0] - heave.value(*t)).abs())
        .fold(0.0f64, f64::max);
    eprintln!("prescribed heave followed to {worst:.1e} m");
    assert!(worst <= 1e-6, "{worst:e} m");
}

/// The synthesised sea has the asked-for Hs, its energy where JONSWAP puts it,
/// and the same seed gives the same sea.
#[test]
fn jonswap_sea_is_reproducible_and_has_its_spectrum() {
    let spec = Jonswap {
        hs: 2.5,
        tp: 9.0,
        gamma: 3.3,
        seed: 42,
        components: 200,
    };
    let sea = Waves::jonswap(&spec).unwrap();
    assert_eq!(sea, Waves::jonswap(&spec).unwrap());
    assert_ne!(sea, Waves::jonswap(&Jonswap { seed: 43, ..spec }).unwrap());
    assert!((sea.significant_height() / spec.hs - 1.0).abs() <= 1e-12);
    // The discretised spectrum holds m₀ = Hs²/16 before scaling (DNV's A_γ fit).
    let dw = (5.0 - 0.25) * spec.peak_omega() / 200.0;
    let m0: f64 = (0..4000)
        .map(|k| spec.density(0.25 * spec.peak_omega() + (k as f64 + 0.5) * dw / 20.0) * dw / 20.0)
        .sum();
    assert!(
        (m0 / (spec.hs * spec.hs / 16.0) - 1.0).abs() <= 0.02,
        "m0 {m0}"
    );
    // The largest component sits within one bin of the peak.
    let top = sea
        .components()
        .iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .unwrap();
    assert!(
        (top.omega - spec.peak_omega()).abs() <= dw,
        "peak at {}",
        top.omega
    );
    // The time series' variance is m₀ over an hour.
    let samples: Vec<f64> = (0..7200).map(|i| sea.value(0.5 * i as f64)).collect();
    let var = samples.iter().map(|v| v * v).sum::<f64>() / samples.len() as f64;
    let want = spec.hs * spec.hs / 16.0;
    assert!((var / want - 1.0).abs() <= 0.1, "variance {var} vs {want}");
    // Derivatives are exact: a central difference agrees.
    let h = 1e-4;
    let fd = (sea.value(3.0 + h) - sea.value(3.0 - h)) / (2.0 * h);
    assert!((fd - sea.rate(3.0)).abs() <= 1e-6 * sea.rate(3.0).abs().max(1.0));
}

/// The sea remembers its latest few values: visited in any order, as an
/// implicit step's stages visit them, each time gives the bits a fresh sea
/// (nothing remembered) computes, whether it was remembered or evicted.
#[test]
fn a_remembered_sea_value_is_the_computed_one() {
    let spec = Jonswap {
        hs: 3.0,
        tp: 9.0,
        gamma: 3.3,
        seed: 1,
        components: 200,
    };
    let sea = Waves::jonswap(&spec).unwrap();
    let times = [
        0.0, 0.155, 0.645, 1.0, 0.155, 7.25, 0.645, 0.0, 1.0, -3.5, 7.25, 0.155,
    ];
    for (i, &t) in times.iter().cycle().take(60).enumerate() {
        let fresh = Waves::jonswap(&spec).unwrap().motion(t);
        let got = sea.motion(t);
        assert_eq!(
            got.map(f64::to_bits),
            fresh.map(f64::to_bits),
            "visit {i} at t = {t}"
        );
        assert_eq!(sea.value(t).to_bits(), fresh[0].to_bits());
        assert_eq!(sea.acceleration(t).to_bits(), fresh[2].to_bits());
    }
    // Remembering is not a different function: nearby times differ.
    assert_ne!(sea.value(1.0), sea.value(1.0 + 1e-9));
}

/// The sea's value, rate and acceleration, summed in one pass from one sine
/// and cosine per component, are the sums of libm's sines and cosines to
/// rounding (each term within 1 ulp, so the sums within `200 ε Σ|a ωᵏ|`),
/// and the rate and acceleration are the derivatives of what precedes them
/// (central differences of step `δ` are off by `δ² s⁽ᵏ⁺³⁾/6`, bounded by
/// `δ² Σ|a| ω_max^(k+3)/6`).
#[test]
fn a_sea_s_rate_and_acceleration_are_its_derivatives() {
    let spec = Jonswap {
        hs: 3.0,
        tp: 9.0,
        gamma: 3.3,
        seed: 7,
        components: 200,
    };
    let sea = Waves::jonswap(&spec).unwrap();
    let parts = sea.components();
    let bound = |k: i32| {
        parts
            .iter()
            .map(|w| (w.amplitude * w.omega.powi(k)).abs())
            .sum::<f64>()
    };
    let w_max = parts.iter().map(|w| w.omega).fold(0.0, f64::max);
    let delta = 1e-4;
    for t in [0.0, 0.37, 12.5, 1234.5, -40.0] {
        let [s, v, a] = sea.motion(t);
        let libm: [f64; 3] = [0, 1, 2].map(|k| {
            parts
                .iter()
                .map(|w| {
                    let x = w.omega * t + w.phase;
                    let f = [x.sin(), x.cos(), -x.sin()][k];
                    w.amplitude * w.omega.powi(k as i32) * f
                })
                .sum()
        });
        for (k, (&got, &want)) in [s, v, a].iter().zip(&libm).enumerate() {
            let tol = 200.0 * f64::EPSILON * bound(k as i32);
            assert!(
                (got - want).abs() <= tol,
                "t {t}, derivative {k}: {got} against {want}"
            );
        }
        let ahead = sea.motion(t + delta);
        let behind = sea.motion(t - delta);
        for k in 0..2 {
            let diff = (ahead[k] - behind[k]) / (2.0 * delta);
            let truncation = delta * delta * bound(k as i32) * w_max.powi(3) / 6.0;
            let rounding = 4.0 * f64::EPSILON * bound(k as i32) / delta;
            let got = [v, a][k];
            assert!(
                (diff - got).abs() <= truncation + rounding,
                "t {t}: derivative {} is {got}, differences give {diff}",
                k + 1
            );
        }
    }
}

/// A paper model refuses what it was not generated for, naming it.
#[test]
fn paper_models_refuse_ocean_parameters() {
    let mut p = CableParams::paper(60, End::Free);
    p.links[3].added_mass = 1.0;
    assert_eq!(
        Cable60::new(&p).unwrap_err(),
        ParamError::Unsupported {
            feature: "added mass"
        }
    );
    let mut p = CableParams::paper(60, End::Free);
    p.hydro.drag = DragLaw::Morison {
        normal: 1.2,
        tangential: 0.0,
    };
    let e = Cable60::new(&p).unwrap_err();
    assert!(e.to_string().contains("Morison drag"), "{e}");
    assert!(DynamicCable::new(&p).is_ok());
}

/// Bad ocean input names the field and its line.
#[test]
fn bad_ocean_input_names_the_field() {
    let base = cable_scenario::preset_toml("tether-current").unwrap();
    let cases = [
        (
            "normal = 1.2 ",
            "normal = -1.2 ",
            "drag.normal",
            "not negative",
        ),
        (
            "current = 1.0 ",
            "current = nan ",
            "water.current",
            "finite",
        ),
        (
            "forcing = { kind = \"none\" }",
            "forcing = { kind = \"jonswap\", hs = 2.0, tp = 0.0 }",
            "platform.forcing.tp",
            "positive",
        ),
        (
            "drag_area = 0.8",
            "drag_area = -0.8",
            "end.drag_area",
            "not negative",
        ),
        (
            "added_mass_coefficient = 1.0",
            "added_mass_coefficient = -1.0",
            "cable.added_mass_coefficient",
            "not negative",
        ),
        (
            "motion = \"heave\"",
            "motion = \"prescribed\"",
            "platform.heave",
            "needs",
        ),
    ];
    for (from, to, field, words) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let e = Scenario::from_toml(&text, "t.toml").unwrap_err();
        let d = &e.diagnostics()[0];
        let line = text
            .lines()
            .position(|l| l.contains(to.trim()))
            .map(|i| i + 1);
        assert_eq!(d.field.as_deref(), Some(field), "{e}");
        assert!(d.message.contains(words), "{e}");
        if field != "platform.heave" {
            assert_eq!(d.line, line, "{e}");
        }
    }
    // And at the parameter level.
    let mut p = CableParams::paper(3, End::Free);
    p.hydro.drag = DragLaw::Morison {
        normal: -1.0,
        tangential: 0.0,
    };
    assert!(
        p.validate()
            .unwrap_err()
            .to_string()
            .contains("drag.normal")
    );
    p.hydro.drag = DragLaw::Paper;
    p.hydro.current.shear = f64::INFINITY;
    assert!(
        p.validate()
            .unwrap_err()
            .to_string()
            .contains("current.shear")
    );
    let bad = Jonswap {
        hs: 1.0,
        tp: -3.0,
        gamma: 3.3,
        seed: 0,
        components: 10,
    };
    assert!(
        Waves::jonswap(&bad)
            .unwrap_err()
            .to_string()
            .contains("jonswap.tp")
    );
}

/// The `tether-current` preset runs on its compiled-in model and drifts downstream.
#[test]
fn tether_current_preset_runs_downstream() {
    let s = Scenario::preset("tether-current").unwrap();
    let p = s.params().unwrap();
    assert!(p.needs_ocean().is_some());
    let model = DynamicCable::new(&p).unwrap();
    let (q0, qd0) = s.initial_state().unwrap();
    let run = frames(&model, &q0, &qd0, 20.0, 1.0, 1e-7);
    let mut nodes = vec![[0.0; 2]; 51];
    model.node_positions(&run.last().unwrap().1, &mut nodes);
    // The current is along +x: every node below the top moves downstream.
    assert!(nodes[1..].iter().all(|n| n[0] > 0.0), "{nodes:?}");
    assert!(nodes[50][0] > 5.0, "tip at {:?}", nodes[50]);
}

/// With drag, current and added mass the joint forces still satisfy each
/// link's moment balance about its centre, `(m + m^a) l²/12 θ̈ = −(l/2)(f_k +
/// f_{k+1})·n_k + τ_k − m^a v_n v_t` (drag and the added mass's force act at
/// the centre; the Munk moment is a couple), and the platform's own equation
/// `M ÿ + c_m ẏ + k_m y − T_0 = −(f_1,D + g W)`, which the recursion does not use.
#[test]
fn joint_forces_balance_with_ocean_physics() {
    let mut rng = Rng::new(77);
    let (mut moments, mut platform) = (0.0f64, 0.0f64);
    for n in [1, 2, 5, 12] {
        for _ in 0..20 {
            let p = random_ocean_params(n, End::Free, &mut rng);
            let model = DynamicCable::new(&p).unwrap();
            let (q, qd) = rng.state(n);
            let d = n + 1;
            let mut qdd = vec![0.0; d];
            model.accelerations(0.0, &q, &qd, &mut qdd);
            let t = cable_runtime::physics::tension::from_motion(&p, &q, &qd, &qdd);
            // Joint couples: −K q − C q̇ (no drag: Morison drag is a force).
            let mut couple = vec![0.0; d];
            subtract_joint_couples(&model, &q, &qd, &mut couple);
            let mut v = [0.0, qd[0]];
            for k in 1..=n {
                let link = &p.links[k - 1];
                let (s, c) = q[k].sin_cos();
                let (l, w) = (link.length, qd[k]);
                let g = [v[0] + 0.5 * l * w * c, v[1] - 0.5 * l * w * s];
                let (vt, vn) = (g[0] * s + g[1] * c, g[0] * c - g[1] * s);
                v = [v[0] + l * w * c, v[1] - l * w * s];
                let top = xd(t.joints[k - 1]);
                let bottom = if k < n { xd(t.joints[k]) } else { xd(t.end) };
                let arm = |f: [f64; 2]| -0.5 * l * (f[0] * c - f[1] * s);
                let inertia = (link.mass + link.added_mass) * l * l / 12.0 * qdd[k];
                let munk = -link.added_mass * vn * vt;
                let terms = [inertia, arm(top), arm(bottom), couple[k], munk];
                let scale = terms.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let r = inertia - arm(top) - arm(bottom) - couple[k] - munk;
                moments = moments.max(r.abs() / scale);
            }
            platform = platform.max(platform_residual(&p, &q, &qd, &qdd, &t));
        }
    }
    eprintln!("ocean joint forces: link moments {moments:.1e}, platform {platform:.1e}");
    assert!(moments <= 1e-9, "{moments:e}");
    assert!(platform <= 1e-9, "{platform:e}");
}

/// `drag = "morison"` is short for a `[drag]` table with the default
/// coefficients; a wrong law or key is named at its line either way.
#[test]
fn the_drag_law_may_be_given_alone() {
    let paper = cable_scenario::preset_toml("paper-free").unwrap();
    let start = paper.find("[drag]").unwrap();
    let end = start + paper[start..].find("\n\n").unwrap();
    let short = format!("{}{}", &paper[..start], &paper[end + 2..]);
    let short = short.replacen(
        "name = \"paper-free\"",
        "name = \"short\"\ndrag = \"morison\"",
        1,
    );
    let s = Scenario::from_toml(&short, "short.toml").unwrap();
    let p = s.params().unwrap();
    assert_eq!(
        p.hydro.drag,
        DragLaw::Morison {
            normal: 1.2,
            tangential: 0.008
        }
    );
    // It reads back from its own TOML, as the table.
    assert_eq!(Scenario::from_toml(&s.to_toml(), "again.toml").unwrap(), s);
    let bad = short.replacen("drag = \"morison\"", "drag = \"stokes\"", 1);
    let e = Scenario::from_toml(&bad, "bad.toml").unwrap_err();
    let d = &e.diagnostics()[0];
    assert_eq!(d.field.as_deref(), Some("drag"), "{e}");
    assert_eq!(d.line, Some(4), "{e}");
    assert!(d.message.contains("stokes"), "{e}");
    let table = paper.replacen("gamma = 200.0", "gamma = 200.0\ncolour = 1", 1);
    let e = Scenario::from_toml(&table, "t.toml").unwrap_err();
    let d = &e.diagnostics()[0];
    assert_eq!(d.field.as_deref(), Some("drag.colour"), "{e}");
    let line = table.lines().position(|l| l.starts_with("colour")).unwrap() + 1;
    assert_eq!(d.line, Some(line), "{e}");
}

/// The recursion's one-sweep drag and added-mass terms are the two separate
/// calls' operations, bit for bit, for both drag laws.
#[test]
fn the_fused_hydrodynamic_sweep_gives_the_same_bits() {
    let mut rng = Rng::new(31);
    for n in [1, 2, 7, 30] {
        for paper in [false, true] {
            let mut p = random_ocean_params(n, End::Free, &mut rng);
            if paper {
                p.hydro.drag = DragLaw::Paper;
            }
            let h = cable_runtime::Hydrodynamics::new(&p);
            for _ in 0..10 {
                let (q, qd) = rng.state(n);
                let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
                for i in 1..=n {
                    (s[i], c[i]) = q[i].sin_cos();
                }
                let (mut fused, mut apart) = (vec![0.0; n + 1], vec![0.0; n + 1]);
                h.applied(q[0], &s, &c, &qd, &mut fused);
                h.drag(q[0], &s, &c, &qd, &mut apart);
                h.added_mass_bias(&s, &c, &qd, &mut apart);
                for (i, (a, b)) in fused.iter().zip(&apart).enumerate() {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "n = {n}, paper {paper}, T[{i}]: {a:e} against {b:e}"
                    );
                }
            }
        }
    }
}

/// One `TensionRecovery` reused state after state gives the bits of the
/// one-shot functions at each state, with ocean physics and without.
#[test]
fn a_reused_tension_recovery_gives_the_one_shot_bits() {
    use cable_runtime::physics::tension::{self, TensionRecovery};
    let mut rng = Rng::new(91);
    for n in [1, 3, 12] {
        for end in [End::Free, End::Fixed] {
            let p = random_ocean_params(n, end, &mut rng);
            let model = DynamicCable::new(&p).unwrap();
            let mut recovery = TensionRecovery::new(&p);
            for _ in 0..10 {
                let (q, qd) = rng.state(n);
                let mut qdd = vec![0.0; n + 1];
                model.accelerations(0.0, &q, &qd, &mut qdd);
                let once = tension::from_motion(&p, &q, &qd, &qdd);
                assert_eq!(recovery.from_motion(&q, &qd, &qdd), &once);
                assert_eq!(recovery.of_state(&model, 0.0, &q, &qd), &once);
                assert_eq!(tension::of_state(&model, 0.0, &q, &qd), once);
            }
        }
    }
}
