//! The coupling stepper (docs/coupling.md): the same physics as a run with
//! the hang-off prescribed, repeatable steps, exact checkpoints, and a
//! stiffness that agrees with the static solver and with the catenary.

use cable_runtime::analysis::statics;
use cable_runtime::coupling::{Coupled, CouplingError, static_fairlead_force_3d};
use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{Motion, Path, Seabed, Track};
use cable_runtime::simulate::{self, Schedule};
use cable_runtime::space::{self, DynamicCable3};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, Waves};

/// Knots of the hang-off's track, s apart: also the coupling step.
const KNOT: f64 = 0.1;
/// The RK4 step of both the run and the stepper.
const RK4_DT: f64 = 0.01;

/// A track through smooth surge, sway and heave, knots every [`KNOT`] s over
/// `[0, duration]` (`sway` and `surge` scale those axes).
fn track(duration: f64, surge: f64, sway: f64) -> Track {
    let k = (duration / KNOT).round() as usize;
    let times: Vec<f64> = (0..=k).map(|i| i as f64 * KNOT).collect();
    let points = times
        .iter()
        .map(|&t| {
            [
                surge * (1.5 * (0.7 * t).sin() + 0.3 * (1.9 * t).cos() - 0.3),
                sway * 0.8 * (1.1 * t).sin(),
                -0.9 * (0.9 * t + 0.4).sin() + 0.9 * 0.4f64.sin(),
            ]
        })
        .collect();
    Track::new(times, points).unwrap()
}

/// Drives `c` along `path` at the knots, calling `each` after every step.
fn drive(c: &mut Coupled, path: &Path, steps: usize, mut each: impl FnMut(usize, &Coupled)) {
    for k in 1..=steps {
        let t1 = k as f64 * KNOT;
        let (t, pick) = (c.time(), |v: [f64; 3]| -> Vec<f64> {
            if c.dimensions() == 2 {
                vec![v[0], v[2]]
            } else {
                v.to_vec()
            }
        });
        let (p, v, a) = (
            pick(path.position(t1)),
            pick(path.velocity(t1)),
            pick(path.acceleration(t1)),
        );
        c.step(t, t1 - t, &p, &v, &a).unwrap();
        each(k, c);
    }
}

fn max_distance(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max)
}

/// A natural cubic spline is cubic between its knots and C¹ at them, so
/// Hermite steps on its knots move the hang-off exactly as the run's path
/// does (to rounding), and RK4 with the same step crosses each frame
/// interval with the same substeps: the nodes agree to rounding, far inside
/// 1e-9 m, in space and in the plane.
#[test]
fn the_stepper_reproduces_a_prescribed_run_in_space() {
    let duration = 3.0;
    let mut p = CableParams::paper(10, End::Free);
    let path = Path::Track(track(duration, 1.0, 1.0));
    p.platform.motion = Motion::Path(path.clone());
    let (mut q0, mut qd0) = space::from_planar(&[0.0; 11], &[0.0; 11]);
    q0[..3].copy_from_slice(&path.position(0.0));
    qd0[..3].copy_from_slice(&path.velocity(0.0));
    let integrator = Integrator::rk4(RK4_DT);
    let mut frames = Vec::new();
    let model = DynamicCable3::new(&p).unwrap();
    let schedule = Schedule {
        duration,
        frame_dt: KNOT,
    };
    space::run(
        &model,
        &integrator,
        schedule,
        &q0,
        &qd0,
        |f| -> Result<(), ()> {
            frames.push(f.nodes.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let mut c = Coupled::spatial(&p, integrator, &q0, &qd0).unwrap();
    let mut worst: f64 = 0.0;
    drive(&mut c, &path, frames.len() - 1, |k, c| {
        worst = worst.max(max_distance(&c.nodes(), &frames[k]));
    });
    // The tip moves by metres: the comparison is not trivially zero.
    assert!(max_distance(&frames[0], &frames[frames.len() - 1]) > 0.5);
    assert!(worst < 1e-9, "largest node deviation {worst:e} m");
    eprintln!("space: largest node deviation {worst:e} m");
}

#[test]
fn the_stepper_reproduces_a_prescribed_heave_in_the_plane() {
    let duration = 3.0;
    let mut p = CableParams::paper(10, End::Free);
    let path = Path::Track(track(duration, 0.0, 0.0));
    p.platform.motion = Motion::Path(path.clone());
    let mut q0 = vec![0.3; 11];
    q0[0] = -path.position(0.0)[2];
    let mut qd0 = vec![0.0; 11];
    qd0[0] = -path.velocity(0.0)[2];
    let integrator = Integrator::rk4(RK4_DT);
    let model = DynamicCable::new(&p).unwrap();
    let mut frames = Vec::new();
    let schedule = Schedule {
        duration,
        frame_dt: KNOT,
    };
    simulate::run(
        &model,
        &integrator,
        schedule,
        &q0,
        &qd0,
        |f| -> Result<(), ()> {
            frames.push(
                f.nodes
                    .iter()
                    .map(|&[x, z]| [x, 0.0, z])
                    .collect::<Vec<_>>(),
            );
            Ok(())
        },
    )
    .unwrap();
    let mut c = Coupled::planar(&p, integrator, &q0, &qd0).unwrap();
    let mut worst: f64 = 0.0;
    drive(&mut c, &path, frames.len() - 1, |k, c| {
        worst = worst.max(max_distance(&c.nodes(), &frames[k]));
    });
    assert!(max_distance(&frames[0], &frames[frames.len() - 1]) > 0.5);
    assert!(worst < 1e-9, "largest node deviation {worst:e} m");
    eprintln!("plane: largest node deviation {worst:e} m");
}

/// Kinematics that are not a spline (a harmonic surge and heave) are only
/// sampled at the steps: between them the Hermite cubic is off by `O(dt⁴)`
/// in position and `O(dt²)` in acceleration, but the acceleration's error
/// averages out over a step: the nodes converge at fourth order (7.4e-7 m
/// at 0.1 s steps, 4.7e-8 m at 0.05 s, for 2 m of surge).
#[test]
fn hermite_steps_converge_on_a_harmonic_motion() {
    let duration = 4.0;
    let mut p = CableParams::paper(10, End::Free);
    let path = Path::Signals {
        surge: Waves::regular(2.0, 1.2, 0.3),
        sway: Waves::new(Vec::new()),
        heave: Waves::regular(1.0, 0.9, 0.0),
    };
    p.platform.motion = Motion::Path(path.clone());
    let (mut q0, mut qd0) = space::from_planar(&[0.0; 11], &[0.0; 11]);
    q0[..3].copy_from_slice(&path.position(0.0));
    qd0[..3].copy_from_slice(&path.velocity(0.0));
    let integrator = Integrator::rk4(RK4_DT);
    let model = DynamicCable3::new(&p).unwrap();
    let mut frames = Vec::new();
    let schedule = Schedule {
        duration,
        frame_dt: KNOT,
    };
    space::run(
        &model,
        &integrator,
        schedule,
        &q0,
        &qd0,
        |f| -> Result<(), ()> {
            frames.push(f.nodes.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let deviation = |per_knot: usize| {
        let mut c = Coupled::spatial(&p, integrator, &q0, &qd0).unwrap();
        let mut worst: f64 = 0.0;
        for k in 1..=(frames.len() - 1) * per_knot {
            let t1 = k as f64 * KNOT / per_knot as f64;
            let t = c.time();
            c.step(
                t,
                t1 - t,
                &path.position(t1),
                &path.velocity(t1),
                &path.acceleration(t1),
            )
            .unwrap();
            if k % per_knot == 0 {
                worst = worst.max(max_distance(&c.nodes(), &frames[k / per_knot]));
            }
        }
        worst
    };
    let (coarse, fine) = (deviation(1), deviation(2));
    eprintln!("harmonic: largest node deviation {coarse:e} m (dt 0.1 s), {fine:e} m (dt 0.05 s)");
    assert!(fine < coarse / 8.0 && coarse < 1e-5, "{coarse:e} {fine:e}");
}

fn spatial_stepper() -> (Coupled, Path) {
    let mut p = CableParams::paper(8, End::Free);
    let path = Path::Track(track(2.0, 1.0, 1.0));
    p.platform.motion = Motion::Path(path.clone());
    let (mut q0, qd0) = space::from_planar(&[0.2; 9], &[0.0; 9]);
    q0[..3].copy_from_slice(&path.position(0.0));
    let c = Coupled::spatial(&p, Integrator::dopri5(1e-9, 1e-9), &q0, &qd0).unwrap();
    (c, path)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A correction step (the same `t` again, other kinematics) restarts from
/// the saved start: repeating with the first guess gives the first result
/// bit for bit, and the run goes on as if no correction had been tried.
#[test]
fn a_repeated_step_starts_again_from_the_saved_start() {
    let (mut a, path) = spatial_stepper();
    let mut b = a.clone();
    drive(&mut a, &path, 5, |_, _| {});
    drive(&mut b, &path, 4, |_, _| {});
    let t = b.time();
    let t1 = 5.0 * KNOT;
    let (p, v, acc) = (path.position(t1), path.velocity(t1), path.acceleration(t1));
    let first = b.step(t, t1 - t, &p, &v, &acc).unwrap();
    let state = b.state();
    let guess = [p[0] + 0.3, p[1] - 0.2, p[2] + 0.1];
    let other = b.step(t, t1 - t, &guess, &v, &acc).unwrap();
    assert_ne!(bits(&other), bits(&first));
    let again = b.step(t, t1 - t, &p, &v, &acc).unwrap();
    assert_eq!(bits(&again), bits(&first));
    assert_eq!(bits(&b.state()), bits(&state));
    assert_eq!(bits(&b.state()), bits(&a.state()));
}

/// A checkpoint restores the cable exactly: the state reads back the same
/// bits, and the steps after it are the same bits as without it.
#[test]
fn a_state_round_trips_bit_for_bit() {
    let (mut a, path) = spatial_stepper();
    drive(&mut a, &path, 3, |_, _| {});
    let saved = a.state();
    assert_eq!(saved.len(), a.state_len());
    let (mut b, _) = spatial_stepper();
    b.set_state(&saved).unwrap();
    assert_eq!(bits(&b.state()), bits(&saved));
    let (mut fa, mut fb) = (Vec::new(), Vec::new());
    let steps = 8;
    let go = |c: &mut Coupled, out: &mut Vec<u64>| {
        for k in 4..=steps {
            let t1 = k as f64 * KNOT;
            let t = c.time();
            let f = c
                .step(
                    t,
                    t1 - t,
                    &path.position(t1),
                    &path.velocity(t1),
                    &path.acceleration(t1),
                )
                .unwrap();
            out.extend(bits(&f));
        }
        out.extend(bits(&c.state()));
    };
    go(&mut a, &mut fa);
    go(&mut b, &mut fb);
    assert_eq!(fa, fb);
}

#[test]
fn bad_calls_are_errors_that_leave_the_cable_as_it_was() {
    let (mut c, path) = spatial_stepper();
    let state = c.state();
    let (p, v, a) = (
        path.position(0.1),
        path.velocity(0.1),
        path.acceleration(0.1),
    );
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = c.step(0.0, dt, &p, &v, &a).unwrap_err();
        assert!(matches!(e, CouplingError::BadStep { .. }), "{e}");
    }
    let nan = [p[0], f64::NAN, p[2]];
    let e = c.step(0.0, 0.1, &nan, &v, &a).unwrap_err();
    assert!(
        matches!(
            e,
            CouplingError::NotFinite {
                what: "pos",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = c.step(0.0, 0.1, &p[..2], &v, &a).unwrap_err();
    assert!(
        matches!(
            e,
            CouplingError::Length {
                what: "pos",
                expected: 3,
                found: 2
            }
        ),
        "{e}"
    );
    let e = c.step(0.5, 0.1, &p, &v, &a).unwrap_err();
    assert!(e.to_string().contains("the cable is at t = 0"), "{e}");
    // A huge time in exponent form, not 301 digits.
    let e = c.step(1e300, 0.1, &p, &v, &a).unwrap_err();
    assert!(e.to_string().contains("ulps of t = 1e300 "), "{e}");
    let e = c.step(1e6, 0.1, &p, &v, &a).unwrap_err();
    assert!(e.to_string().contains("a step from t = 1000000,"), "{e}");
    let e = c.step(0.0, -1e300, &p, &v, &a).unwrap_err();
    assert!(e.to_string().ends_with("got -1e300"), "{e}");
    let e = c.set_state(&state[1..]).unwrap_err();
    assert!(matches!(e, CouplingError::StateLength { .. }), "{e}");
    // A direction that is no unit vector (zero, or scaled) is refused,
    // naming its link; it failed the next step as a non-finite state.
    for scale in [0.0, 1.01] {
        let mut bad = state.clone();
        for v in &mut bad[4 + 3 * 2..4 + 3 * 2 + 3] {
            *v *= scale;
        }
        let e = c.set_state(&bad).unwrap_err();
        assert!(
            matches!(e, CouplingError::StateDirection { link: 2, .. }),
            "{e}"
        );
    }
    assert_eq!(bits(&c.state()), bits(&state));
    // The planar model's hang-off moves only vertically.
    let p2 = CableParams::paper(4, End::Free);
    let mut planar = Coupled::planar(&p2, Integrator::rk4(0.01), &[0.0; 5], &[0.0; 5]).unwrap();
    let e = planar
        .step(0.0, 0.1, &[0.2, 0.0], &[0.0, 0.0], &[0.0, 0.0])
        .unwrap_err();
    assert!(e.to_string().contains("moves only vertically"), "{e}");
    let e = Coupled::planar(&p2, Integrator::rk4(-1.0), &[0.0; 5], &[0.0; 5]).unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
}

/// The paper's fixed-end cable (joint springs scaled by `k`) with the anchor
/// at `anchor` and the hang-off held at the origin, at its static equilibrium.
fn anchored(n: usize, anchor: [f64; 2], k: f64) -> (CableParams, Vec<f64>) {
    let mut p = CableParams::paper(n, End::Fixed);
    p.platform.motion = Motion::Fixed;
    for l in &mut p.links {
        l.stiffness *= k;
    }
    let eq = statics::solve(&p, 0.0, Some(anchor)).unwrap();
    (p, eq.q)
}

/// `K` of `c` against central differences of the static force with a
/// `h` m step, within `tol` of the largest entry; returns `K`.
/// (`y` is left out on a sloped bed, where its steps leave the solver's plane.)
fn check_stiffness(
    c: &Coupled,
    p: &CableParams,
    anchor: Option<[f64; 3]>,
    h: f64,
    tol: f64,
) -> Vec<f64> {
    let k = c.stiffness().unwrap();
    let d = c.dimensions();
    let sloped = p.seabed.is_some_and(|b| b.slope != [0.0, 0.0]);
    let axes: &[usize] = if d == 2 || sloped {
        &[0, 2]
    } else {
        &[0, 1, 2]
    };
    let column = |a: usize| if d == 2 { a / 2 } else { a };
    let mut worst: f64 = 0.0;
    let scale = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for &a in axes {
        let (mut plus, mut minus) = (c.nodes()[0], c.nodes()[0]);
        plus[a] += h;
        minus[a] -= h;
        let fp = static_fairlead_force_3d(p, plus, anchor).unwrap();
        let fm = static_fairlead_force_3d(p, minus, anchor).unwrap();
        for &b in axes {
            let fd = -(fp[b] - fm[b]) / (2.0 * h);
            let (r, s) = (column(b), column(a));
            let err = (k[r * d + s] - fd).abs() / scale;
            assert!(err < tol, "K[{r}][{s}] = {} vs {fd}: {err:e}", k[r * d + s]);
            worst = worst.max(err);
        }
    }
    eprintln!("K against differences of {h} m: {worst:e} of the largest entry");
    k
}

/// On a sloped seabed (the bed moves with the hang-off in the static solve,
/// as seen from it) the stiffness is the static force's derivative too, in
/// the plane and in space; the contact's penalty makes the force less
/// smooth, hence 1e-3.
#[test]
fn the_stiffness_on_a_sloped_seabed() {
    let mut p = CableParams::paper(30, End::Fixed);
    p.platform.motion = Motion::Fixed;
    p.seabed = Some(Seabed {
        depth: 100.0,
        slope: [0.02, 0.0],
        ..Seabed::default()
    });
    let anchor = [200.0, -100.0 + 0.02 * 200.0];
    let q = statics::solve(&p, 0.0, Some(anchor)).unwrap().q;
    let qd = vec![0.0; q.len()];
    let planar = Coupled::planar(&p, Integrator::rk4(0.01), &q, &qd).unwrap();
    let (q3, qd3) = space::from_planar(&q, &qd);
    let spatial = Coupled::spatial(&p, Integrator::rk4(0.01), &q3, &qd3).unwrap();
    let a3 = Some([anchor[0], 0.0, anchor[1]]);
    let k2 = check_stiffness(&planar, &p, a3, 1e-4, 1e-3);
    let k3 = check_stiffness(&spatial, &p, a3, 1e-4, 1e-3);
    eprintln!("seabed: K = {k2:?} (plane), {k3:?} (space)");
    assert!((k3[0] - k2[0]).abs() < 1e-9 * k2[0] && k2[0] > 0.0);
}

/// `K` against central differences of the static fairlead force with a
/// 1e-4 m step (the solver's residual, ~1e-11 of the 5 kN weight, gives
/// them ~1e-3 N/m of noise, against stiffnesses of tens to thousands of
/// N/m): within 1e-4 of the largest entry, in the plane and in space.
#[test]
fn the_stiffness_is_the_derivative_of_the_static_fairlead_force() {
    let (p, q) = anchored(20, [160.0, -150.0], 1.0);
    let qd = vec![0.0; q.len()];
    let planar = Coupled::planar(&p, Integrator::rk4(0.01), &q, &qd).unwrap();
    let (q3, qd3) = space::from_planar(&q, &qd);
    let spatial = Coupled::spatial(&p, Integrator::rk4(0.01), &q3, &qd3).unwrap();
    let anchor = Some(spatial.nodes()[20]);
    for c in [&planar, &spatial] {
        let k = check_stiffness(c, &p, anchor, 1e-4, 1e-4);
        // A line pulls back: positive along the line and upward.
        let d = c.dimensions();
        assert!(k[0] > 0.0 && k[d * d - 1] > 0.0, "{k:?}");
    }
    // Sideways the line turns about its anchor: K_yy = H / ρ (ρ = 160 m).
    let k3 = spatial.stiffness().unwrap();
    let h_pull = spatial.force()[0];
    let ratio = k3[4] / (h_pull / 160.0);
    assert!((ratio - 1.0).abs() < 1e-6, "K_yy / (H/ρ) = {ratio}");
}

/// MoorPy's inextensible catenary (`catenary` with `EA → ∞`, no seabed):
/// with `H`, `V` the fairlead's horizontal and vertical pull, `w` the wet
/// weight per metre and `V_a = V − w L`, `s = √(1 + (V/H)²)`, `s_a = √(1 +
/// (V_a/H)²)`, the spans are `X = (H/w)(asinh(V/H) − asinh(V_a/H))`,
/// `Z = (H/w)(s − s_a)`, and the stiffness is the inverse of their
/// Jacobian in `(H, V)`: `K_xx = (∂Z/∂V) / det J`.
fn catenary_horizontal_stiffness(h: f64, v: f64, w: f64, l: f64) -> f64 {
    let va = v - w * l;
    let (r, ra) = (v / h, va / h);
    let (s, sa) = ((1.0 + r * r).sqrt(), (1.0 + ra * ra).sqrt());
    let dx_dh = (r.asinh() - ra.asinh() - r / s + ra / sa) / w;
    let dx_dv = (1.0 / s - 1.0 / sa) / w;
    let dz_dh = dx_dv;
    let dz_dv = (r / s - ra / sa) / w;
    dz_dv / (dx_dh * dz_dv - dx_dv * dz_dh)
}

/// The catenary's `(H, V)` with spans `(x, z)`, by Newton's method on the
/// spans above with their exact Jacobian.
fn catenary_pull(x: f64, z: f64, w: f64, l: f64) -> (f64, f64) {
    let (mut h, mut v) = (0.5 * w * l, w * l);
    for _ in 0..100 {
        let va = v - w * l;
        let (r, ra) = (v / h, va / h);
        let (s, sa) = ((1.0 + r * r).sqrt(), (1.0 + ra * ra).sqrt());
        let (ex, ez) = (h / w * (r.asinh() - ra.asinh()) - x, h / w * (s - sa) - z);
        let a = (r.asinh() - ra.asinh() - r / s + ra / sa) / w;
        let b = (1.0 / s - 1.0 / sa) / w;
        let d = (r / s - ra / sa) / w;
        let det = a * d - b * b;
        h -= (d * ex - b * ez) / det;
        v -= (a * ez - b * ex) / det;
    }
    (h, v)
}

/// For the inextensible catenary (no joint springs) the horizontal
/// stiffness of the chain of rigid links converges on the catenary's as the
/// links shorten (second order: the chain's weights act at the link centres).
#[test]
fn the_catenary_stiffness_is_moorpys() {
    let mut errors = Vec::new();
    for n in [25, 50, 100] {
        let (p, q) = anchored(n, [200.0, -120.0], 0.0);
        let c = Coupled::planar(&p, Integrator::rk4(0.01), &q, &vec![0.0; q.len()]).unwrap();
        let k = c.stiffness().unwrap();
        let anchor = Some([200.0, 0.0, -120.0]);
        let [fx, _, fz] = static_fairlead_force_3d(&p, [0.0; 3], anchor).unwrap();
        let w = p.gravity * p.links.iter().map(|l| l.wet_mass).sum::<f64>() / p.length();
        // The fairlead's pull on the line is the force on the vessel, reversed.
        let exact = catenary_horizontal_stiffness(fx, -fz, w, p.length());
        let err = (k[0] - exact).abs() / exact;
        eprintln!(
            "n = {n}: K_xx = {} N/m, catenary {exact} N/m, relative {err:e}",
            k[0]
        );
        errors.push(err);
    }
    // The catenary of the same geometry (MoorPy's `catenary` gives
    // 307.27824 N/m here with EA = 1e15).
    let w = 9.81 * (7850.0 - 1025.0) * std::f64::consts::PI * 1e-4;
    let (h, v) = catenary_pull(200.0, 120.0, w, 240.0);
    let exact = catenary_horizontal_stiffness(h, v, w, 240.0);
    assert!((exact - 307.27824).abs() < 1e-4, "{exact}");
    let (p, q) = anchored(100, [200.0, -120.0], 0.0);
    let c = Coupled::planar(&p, Integrator::rk4(0.01), &q, &vec![0.0; q.len()]).unwrap();
    let k = c.stiffness().unwrap()[0];
    let err = (k - exact).abs() / exact;
    eprintln!("n = 100 against the catenary of the same geometry: {k} vs {exact}: {err:e}");
    assert!(err < 1e-4, "{k} vs {exact}");
    assert!(errors[2] < 2e-3, "{errors:?}");
    assert!(
        errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0,
        "{errors:?}"
    );
}

/// A scenario's stepper: the planar and the 3D presets build, step and
/// give a stiffness. A free end's line moves with its hang-off, so no
/// horizontal step of the hang-off changes the static force.
#[test]
fn scenarios_build_steppers() {
    for name in ["paper-free", "tether-crossflow"] {
        let mut s = cable_scenario::Scenario::preset(name).unwrap();
        s.cable.links = 12;
        let mut c = s.coupled().unwrap();
        let d = c.dimensions();
        assert_eq!(d, if name == "paper-free" { 2 } else { 3 });
        let start = c.nodes()[0];
        let pick = |v: [f64; 3]| if d == 2 { vec![v[0], v[2]] } else { v.to_vec() };
        let f = c
            .step(0.0, 0.05, &pick(start), &pick([0.0; 3]), &pick([0.0; 3]))
            .unwrap();
        assert!(f.iter().all(|x| x.is_finite()) && f[d - 1] < 0.0, "{f:?}");
        let k = c.stiffness().unwrap();
        for i in 0..d {
            for j in 0..d - 1 {
                assert!(k[i * d + j].abs() < 1e-3, "{name}: K = {k:?}");
            }
        }
        assert!(c.damping().unwrap().iter().all(|x| x.is_finite()));
    }
}

/// The damping is the drag of the line translated through the water: in a
/// current it resists the hang-off's motion along and across (positive).
#[test]
fn the_damping_is_the_drag_of_the_translated_line() {
    let mut s = cable_scenario::Scenario::preset("tether-current").unwrap();
    s.cable.links = 12;
    let c = s.coupled().unwrap();
    let b = c.damping().unwrap();
    eprintln!("tether-current damping {b:?}");
    assert!(b[0] > 0.0 && b[3] > 0.0, "{b:?}");
}

/// A scenario whose static initial shape has no equilibrium (an anchor 400 m
/// out on a 240 m line) cannot be coupled, and says that its initial shape
/// is why: the same static solve also gives the stiffness, whose name the
/// error used to carry.
#[test]
fn an_unsolvable_initial_shape_is_named_as_such() {
    let text = cable_scenario::preset_toml("paper-fixed").unwrap().replace(
        "shape = \"l\" ",
        "shape = \"static\"\nanchor = [400.0, -100.0]\n",
    );
    assert!(
        text.contains("[400.0, -100.0]"),
        "the preset's shape line moved"
    );
    let scenario = cable_scenario::Scenario::from_toml(&text, "far.toml").unwrap();
    let err = scenario.coupled().unwrap_err();
    let message = err.to_string();
    assert!(matches!(err, CouplingError::InitialShape(_)), "{err:?}");
    assert!(
        message.starts_with("the initial shape: no static equilibrium"),
        "{message}"
    );
}

/// A violent step onto the bed: `mooring-seabed`'s line from its static
/// shape, its hang-off dropped 0.41 m in 0.1 s from rest to rest (on the
/// cubic, up to ~250 m/s²). Radau5 came to a grounded node at rest a hair
/// above the bed, which only its acceleration brings down: the linear
/// prediction never put it within a sliver, the approach was given up after
/// its eight steps, and the next attempt found the same crossing and began
/// another, for ever (a Python `Coupled.step` ran for hours). Given up, an
/// approach now leaves the crossing to the error control until a step is
/// accepted. The step returns, with the force DOPRI5's run of it gives to
/// 1e-4 (both at 1e-7, against a force that changes by 10 kN in the step).
#[test]
fn a_violent_step_onto_the_bed_returns() {
    let mut s = cable_scenario::Scenario::preset("mooring-seabed").unwrap();
    s.initial.shape = cable_scenario::schema::Shape::Static;
    s.initial.angles.clear();
    s.initial.anchor = Some([200.0, -100.0]);
    let params = s.params().unwrap();
    let (q, qd) = s.initial_state().unwrap();
    let step = |integrator: Integrator| {
        let mut c = Coupled::planar(&params, integrator, &q, &qd).unwrap();
        let at_rest = c.force();
        let f = c
            .step(0.0, 0.1, &[0.0, 0.6], &[0.0, 0.0], &[0.0, 0.0])
            .unwrap_or_else(|e| panic!("{e}"));
        (at_rest, f)
    };
    // A cap far above what the step takes, so that a loop fails, not hangs.
    let capped = |i: cable_runtime::integrate::Adaptive| i.with_max_steps(100_000);
    let base = cable_runtime::integrate::Adaptive::new(1e-7, 1e-7);
    let (at_rest, radau) = step(Integrator::Radau5(capped(base)));
    let (_, dopri) = step(Integrator::Dopri5(capped(base)));
    eprintln!("at rest {at_rest:?}, after the drop: Radau5 {radau:?}, DOPRI5 {dopri:?}");
    let size = dopri.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let moved = (0..2).fold(0.0f64, |m, k| m.max((dopri[k] - at_rest[k]).abs()));
    assert!(
        moved > 1e3,
        "the drop moves the force: {at_rest:?} to {dopri:?}"
    );
    for k in 0..2 {
        assert!(
            (radau[k] - dopri[k]).abs() <= 1e-4 * size,
            "{radau:?} against {dopri:?}"
        );
    }
}
