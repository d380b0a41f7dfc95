//! Unit tests of the integrators on problems with known answers, and on a conservative cable.
//!
//! Errors are measured at frames against the exact solution, as the largest
//! absolute deviation over all frames and components; the oscillator's
//! amplitude is 1, so absolute is also relative.

use std::convert::Infallible;

use super::{
    Adaptive, CableSystem, FnSystem, IntegrateError, Integrator, Stats, System, Trajectory,
};
use crate::{CableModel, CableParams, DynamicCable, End};

/// `x'' = −x` as `y = [x, v]`; from `[1, 0]` at `t = 0` the solution is `[cos t, −sin t]`.
fn oscillator() -> impl System {
    FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    })
}

fn exact(t: f64) -> [f64; 2] {
    [t.cos(), -t.sin()]
}

/// Runs `method` on the oscillator from `t0` and returns the frames and the stats.
pub(super) fn run(method: Integrator, t0: f64, t_end: f64, frame_dt: f64) -> (Trajectory, Stats) {
    let mut traj = Trajectory::new(2);
    let stats = method
        .integrate(
            &oscillator(),
            t0,
            &exact(t0),
            t_end,
            frame_dt,
            traj.record(),
        )
        .expect("the oscillator integrates");
    (traj, stats)
}

/// Largest deviation from the exact solution over all frames.
pub(super) fn max_error(traj: &Trajectory) -> f64 {
    traj.iter()
        .flat_map(|(t, y)| {
            let want = exact(t);
            [(y[0] - want[0]).abs(), (y[1] - want[1]).abs()]
        })
        .fold(0.0, f64::max)
}

/// RK4's global error is `O(h⁴)`: halving the step divides it by 2⁴ = 16. Ten
/// time units at `h = 0.1` and `0.05` are well inside the asymptotic range
/// (`h·ω ≪ 1`); the band 14–18 allows the next term of the expansion.
#[test]
fn rk4_is_fourth_order() {
    let errs: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&dt| max_error(&run(Integrator::rk4(dt), 0.0, 10.0, 1.0).0))
        .collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        eprintln!("rk4: error {:.3e} -> {:.3e}, ratio {ratio:.2}", w[0], w[1]);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
    }
}

/// RK4 takes `frame_dt / ceil(frame_dt / dt)`: `frame_dt = 10·dt` is 10 steps
/// per frame despite `1.0 / 0.1` rounding, and a `dt` that does not divide the
/// frame is shortened.
#[test]
fn rk4_steps_fit_the_frames() {
    let (traj, stats) = run(Integrator::rk4(0.1), 0.0, 10.0, 1.0);
    assert_eq!(stats.accepted, 100);
    assert_eq!(stats.rhs_evals, 400);
    assert_eq!(traj.len(), 11);
    let (_, stats) = run(Integrator::rk4(0.3), 0.0, 10.0, 1.0);
    assert_eq!(stats.accepted, 40, "ceil(1 / 0.3) = 4 steps per frame");
}

/// With local extrapolation the step follows `h ∝ tol^(1/5)` (the 4th-order
/// estimate is held at `tol`) and the 5th-order global error goes as
/// `h⁵ ∝ tol`: "tolerance proportionality", ideally a factor 100 for a factor
/// 100 in `rtol`. A solution that was only 4th-order accurate (a wrong weight)
/// would give `100^(4/5) ≈ 40`; the floor of 60 sits between the two, with
/// room for the controller's discreteness. The global error over 1.6 periods is
/// a few local errors, so a few times `rtol`: the bound is 10×.
#[test]
fn dopri5_error_follows_rtol() {
    let err = |tol: f64| {
        let (traj, stats) = run(Integrator::dopri5(tol, tol), 0.0, 10.0, 0.5);
        let e = max_error(&traj);
        eprintln!(
            "dopri5 rtol {tol:.0e}: error {e:.3e} ({:.2}·rtol), {stats:?}",
            e / tol
        );
        e
    };
    let (coarse, fine) = (err(1e-6), err(1e-8));
    let ratio = coarse / fine;
    eprintln!("dopri5: ratio {ratio:.1}");
    assert!(ratio >= 60.0, "ratio {ratio}");
    assert!(coarse < 10.0 * 1e-6 && fine < 10.0 * 1e-8);
}

/// The same argument for DOP853 (`h ∝ tol^(1/8)`, error `∝ h⁸ ∝ tol`; a
/// 7th-order solution would give `100^(7/8) ≈ 56`, so the floor is 70).
#[test]
fn dop853_error_follows_rtol() {
    let err = |tol: f64| {
        let (traj, stats) = run(Integrator::dop853(tol, tol), 0.0, 10.0, 0.5);
        let e = max_error(&traj);
        eprintln!(
            "dop853 rtol {tol:.0e}: error {e:.3e} ({:.2}·rtol), {stats:?}",
            e / tol
        );
        e
    };
    let (coarse, fine) = (err(1e-7), err(1e-9));
    let ratio = coarse / fine;
    eprintln!("dop853: ratio {ratio:.1}");
    assert!(ratio >= 70.0, "ratio {ratio}");
    assert!(coarse < 10.0 * 1e-7 && fine < 10.0 * 1e-9);
}

/// One step of size `h` from the exact state, forced by `h_init = h_max = h`
/// and tolerances too loose to reject it: the step's local error is
/// `O(h^(p+1))` and the interpolant's at mid-step `O(h^(p*+1))`, `p*` its order.
fn one_step_errors(method: fn(Adaptive) -> Integrator, h: f64) -> (f64, f64) {
    let m = method(Adaptive::new(1.0, 1.0).with_h_init(h).with_h_max(h));
    let (traj, stats) = run(m, 0.0, h, h / 2.0);
    assert_eq!((stats.accepted, stats.rejected), (1, 0));
    let err = |i: usize| {
        let want = exact(traj.times()[i]);
        (traj.state(i)[0] - want[0])
            .abs()
            .max((traj.state(i)[1] - want[1]).abs())
    };
    (err(2), err(1))
}

/// Halving `h` divides the local errors by `2^(p+1)`: 64 for DOPRI5's 5th-order
/// step and 32 for its 4th-order interpolant; 512 and 256 for DOP853. This pins
/// every weight, including the dense-output ones that the tolerance tests
/// barely exercise. The bands allow the next term of each expansion.
#[test]
fn steps_and_interpolants_have_their_order() {
    for (name, method, h, step, mid) in [
        (
            "dopri5",
            Integrator::Dopri5 as fn(Adaptive) -> Integrator,
            0.2,
            64.0,
            32.0,
        ),
        ("dop853", Integrator::Dop853, 0.8, 512.0, 256.0),
    ] {
        let (s1, m1) = one_step_errors(method, h);
        let (s2, m2) = one_step_errors(method, h / 2.0);
        let (rs, rm) = (s1 / s2, m1 / m2);
        eprintln!(
            "{name}: step {s1:.2e} -> {s2:.2e} (ratio {rs:.1}), mid-step {m1:.2e} -> {m2:.2e} (ratio {rm:.1})"
        );
        assert!(
            (0.8 * step..1.25 * step).contains(&rs),
            "{name}: step ratio {rs}"
        );
        assert!(
            (0.8 * mid..1.25 * mid).contains(&rm),
            "{name}: mid-step ratio {rm}"
        );
    }
}

/// Frames are `t0 + k·dt` to the bit (not a running sum, which drifts), and
/// with frames ten to a step most of them come from the continuous extension,
/// which must be as good as the steps: 4th order for DOPRI5 but with an error
/// constant that keeps it near `rtol`, 7th order for DOP853.
#[test]
fn dense_output_lands_on_frames() {
    let (t0, dt, frames) = (0.3, 0.01, 1000u32);
    let t_end = t0 + f64::from(frames) * dt;
    for (name, method, tol) in [
        ("dopri5", Integrator::dopri5(1e-8, 1e-8), 1e-8),
        ("dop853", Integrator::dop853(1e-8, 1e-8), 1e-8),
    ] {
        let (traj, stats) = run(method, t0, t_end, dt);
        assert_eq!(traj.len(), frames as usize + 1);
        let mut sum = t0;
        let mut drifted = false;
        for (k, &t) in traj.times().iter().enumerate() {
            assert_eq!(t.to_bits(), (t0 + k as f64 * dt).to_bits(), "frame {k}");
            drifted |= t != sum;
            sum += dt;
        }
        assert!(drifted, "a running sum would have drifted");
        assert!(stats.accepted * 5 < u64::from(frames), "{name}: {stats:?}");
        let e = max_error(&traj);
        eprintln!(
            "{name} dense: error {e:.3e} ({:.2}·rtol), {stats:?}",
            e / tol
        );
        assert!(e < 10.0 * tol, "{name}: error {e}");
    }
}

/// A grid time within 1e-9·frame_dt of `t_end` is delivered as `t_end`; an
/// off-grid `t_end` gets a last, shorter interval; `frame_dt = ∞` gives just the
/// ends.
#[test]
fn last_frame_is_t_end() {
    for method in [Integrator::rk4(0.01), Integrator::dopri5(1e-9, 1e-9)] {
        let (traj, _) = run(method, 0.0, 1.0 - 1e-12, 0.1);
        assert_eq!(traj.len(), 11);
        assert_eq!(*traj.times().last().unwrap(), 1.0 - 1e-12);
        let (traj, _) = run(method, 0.0, 1.05, 0.1);
        assert_eq!(traj.len(), 12);
        assert_eq!(traj.times()[10], 1.0);
        assert_eq!(traj.times()[11], 1.05);
        assert!(max_error(&traj) < 1e-8);
        let (traj, _) = run(method, 0.0, 2.0, f64::INFINITY);
        assert_eq!(traj.times(), &[0.0, 2.0]);
        let (traj, stats) = run(method, 0.5, 0.5, 0.1);
        assert_eq!((traj.times(), stats), (&[0.5][..], Stats::default()));
    }
}

/// The cable with every damper and drag off conserves
/// `½ q̇ᵀ I q̇ + springs + wet gravity`. Neither method preserves energy by
/// construction, so the drift is the integration error itself: at
/// `rtol = atol = 1e-12` over 60 s it measured 1.1e-12 (DOPRI5, 6.5k steps) and
/// 1.3e-13 (DOP853, 0.8k steps) of the energy, well inside the 1e-8 required.
/// Energy is read at frames, so it also checks the interpolants on a real model.
#[test]
fn conservative_cable_keeps_its_energy() {
    let mut params = CableParams::paper(10, End::Free);
    for link in &mut params.links {
        link.damping = 0.0;
        link.drag = 0.0;
    }
    params.platform.damping = 0.0;
    let model = DynamicCable::new(&params).expect("valid parameters");
    let sys = CableSystem::new(&model);
    let dof = model.dof();
    let mut q = vec![0.3; dof];
    q[0] = 0.0;
    let y0 = sys.state(&q, &vec![0.0; dof]);
    let e0 = model.energy(&q, &vec![0.0; dof]).total();
    assert!(e0 > 1.0, "the raised cable stores energy: {e0}");
    for (name, method) in [
        ("dopri5", Integrator::dopri5(1e-12, 1e-12)),
        ("dop853", Integrator::dop853(1e-12, 1e-12)),
    ] {
        let mut drift = 0.0f64;
        let mut swing = 0.0f64;
        let stats = method
            .integrate(&sys, 0.0, &y0, 60.0, 0.1, |_t, y: &[f64]| {
                let (q, qd) = sys.split(y);
                drift = drift.max((model.energy(q, qd).total() - e0).abs() / e0);
                swing = swing.max(q[dof - 1].abs());
                Ok::<_, Infallible>(())
            })
            .expect("the cable integrates");
        eprintln!(
            "{name}: energy {e0:.6e} J, relative drift {drift:.2e}, tip angle up to {swing:.2}, {stats:?}"
        );
        assert!(swing > 0.1, "the cable moves");
        assert!(drift < 1e-8, "{name}: drift {drift}");
    }
}

/// A right-hand side that breaks down after `t = 1`. DOPRI5 retries ever
/// smaller steps towards the breakdown before it gives up, so it names a time
/// within round-off of 1; RK4 names the stage time inside its last step.
#[test]
fn non_finite_state_is_reported_with_its_time() {
    let sys = FnSystem::new(2, |t, y: &[f64], dy: &mut [f64]| {
        let bad = if t > 1.0 { f64::NAN } else { 1.0 };
        dy[0] = -y[0];
        dy[1] = -y[1] * bad;
    });
    for (method, near) in [
        (Integrator::dopri5(1e-8, 1e-8), 1e-12),
        (Integrator::dop853(1e-8, 1e-8), 1e-12),
        (Integrator::rk4(0.01), 0.01),
    ] {
        let mut traj = Trajectory::new(2);
        let err = method
            .integrate(&sys, 0.0, &[1.0, 1.0], 2.0, 0.25, traj.record())
            .unwrap_err();
        eprintln!("{method:?}: {err}");
        let IntegrateError::NonFinite { t, index } = err else {
            panic!("{method:?}: {err:?}");
        };
        assert_eq!(index, 1);
        assert!(t > 1.0 && t - 1.0 < near, "{method:?}: t = {t}");
        let before = traj.times().iter().filter(|&&t| t < 1.0).count();
        assert_eq!(before, 4, "{method:?}: frames {:?}", traj.times());
        for (t, y) in traj.iter().filter(|(t, _)| *t < 1.0) {
            assert!((y[0] - (-t).exp()).abs() < 1e-7, "{method:?} at {t}");
        }
    }
}

/// `y' = y²` from `y(0) = 1` is `1 / (1 − t)`: the step size collapses at the pole.
#[test]
fn step_size_collapse_is_reported() {
    let sys = FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0]);
    let err = Integrator::dopri5(1e-8, 1e-8)
        .integrate(&sys, 0.0, &[1.0], 2.0, 0.5, |_, _| Ok::<_, Infallible>(()))
        .unwrap_err();
    eprintln!("{err}");
    match err {
        IntegrateError::StepTooSmall { t, h } => {
            assert!((t - 1.0).abs() < 1e-6 && h < 1e-12, "t = {t}, h = {h}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn step_limit_and_observer_errors_stop_the_run() {
    let limited = Integrator::Dopri5(Adaptive::new(1e-10, 1e-10).with_max_steps(20));
    let mut traj = Trajectory::new(2);
    let err = limited
        .integrate(&oscillator(), 0.0, &[1.0, 0.0], 100.0, 0.05, traj.record())
        .unwrap_err();
    assert!(
        matches!(err, IntegrateError::TooManySteps { steps: 20, .. }),
        "{err:?}"
    );
    assert!(traj.len() > 1, "frames before the limit are kept");

    let mut seen = Vec::new();
    let err = Integrator::dopri5(1e-8, 1e-8)
        .integrate(
            &oscillator(),
            0.0,
            &[1.0, 0.0],
            10.0,
            1.0,
            |t, _: &[f64]| {
                seen.push(t);
                if t >= 3.0 { Err("full") } else { Ok(()) }
            },
        )
        .unwrap_err();
    assert_eq!(
        err,
        IntegrateError::Observer {
            t: 3.0,
            source: "full"
        }
    );
    assert_eq!(seen, [0.0, 1.0, 2.0, 3.0]);
}

#[test]
fn bad_arguments_are_rejected() {
    let none = |_: f64, _: &[f64]| Ok::<_, Infallible>(());
    let osc = oscillator();
    let bad = |m: Integrator, y0: &[f64], t_end: f64, frame_dt: f64| {
        m.integrate(&osc, 0.0, y0, t_end, frame_dt, none)
            .unwrap_err()
    };
    let ok = Integrator::dopri5(1e-6, 1e-6);
    assert!(matches!(
        bad(ok, &[1.0], 1.0, 0.1),
        IntegrateError::Dimension {
            expected: 2,
            found: 1
        }
    ));
    assert!(matches!(
        bad(ok, &[1.0, f64::NAN], 1.0, 0.1),
        IntegrateError::NonFinite { t: 0.0, index: 1 }
    ));
    assert!(matches!(
        bad(ok, &[1.0, 0.0], -1.0, 0.1),
        IntegrateError::Invalid { what: "t_end", .. }
    ));
    assert!(matches!(
        bad(ok, &[1.0, 0.0], 1.0, 0.0),
        IntegrateError::Invalid {
            what: "frame_dt",
            ..
        }
    ));
    assert!(matches!(
        bad(Integrator::dopri5(1e-6, 0.0), &[1.0, 0.0], 1.0, 0.1),
        IntegrateError::Invalid { what: "atol", .. }
    ));
    assert!(matches!(
        bad(Integrator::rk4(0.0), &[1.0, 0.0], 1.0, 0.1),
        IntegrateError::Invalid { what: "dt", .. }
    ));
}

/// Every evaluation is counted: DOPRI5 spends one on `f(t0)`, one on the
/// initial-step trial and six per attempt (FSAL saves the seventh).
#[test]
fn stats_count_the_work() {
    let (_, s) = run(Integrator::dopri5(1e-8, 1e-8), 0.0, 10.0, 1.0);
    assert_eq!(s.rhs_evals, 2 + 6 * (s.accepted + s.rejected), "{s:?}");
    let m = Integrator::Dopri5(Adaptive::new(1e-8, 1e-8).with_h_init(1e-3));
    let (_, s) = run(m, 0.0, 10.0, 1.0);
    assert_eq!(s.rhs_evals, 1 + 6 * (s.accepted + s.rejected), "{s:?}");
}

/// Both adaptive methods agree on a free-end cable with drag (the
/// well-conditioned scenario), through `CableSystem`.
#[test]
fn methods_agree_on_a_damped_cable() {
    let model = DynamicCable::new(&CableParams::paper(10, End::Free)).expect("valid parameters");
    let sys = CableSystem::new(&model);
    let dof = model.dof();
    let mut q = vec![0.3; dof];
    q[0] = 0.0;
    let y0 = sys.state(&q, &vec![0.0; dof]);
    let end = |m: Integrator| {
        let mut traj = Trajectory::new(2 * dof);
        m.integrate(&sys, 0.0, &y0, 10.0, 10.0, traj.record())
            .expect("integrates");
        traj.state(traj.len() - 1).to_vec()
    };
    let a = end(Integrator::dopri5(1e-11, 1e-11));
    let b = end(Integrator::dop853(1e-11, 1e-11));
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    eprintln!("dopri5 vs dop853 at t = 10: {diff:.2e}");
    assert!(diff < 1e-8, "{diff}");
}
