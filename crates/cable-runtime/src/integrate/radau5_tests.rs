//! Unit tests of Radau IIA: its constants, its order, a stiff driven
//! problem, and a cable on the seabed against DOP853 and DOPRI5.

use super::tests::{max_error, run};
use super::{FnSystem, Integrator};
use crate::{CableModel, CableParams, DynamicCable, End};

/// `T` diagonalises `A⁻¹` into `diag(γ, [[α, −β], [β, α]])` and `TI` is its
/// inverse, to round-off: the constants behind every Newton iteration.
#[test]
fn radau5_transformation_diagonalises_a() {
    use super::radau5_tableau::{A, T, TI, eigenvalues};
    let mul = |x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]| {
        let mut p = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                p[i][j] = (0..3).map(|k| x[i][k] * y[k][j]).sum();
            }
        }
        p
    };
    let (g, a, b) = eigenvalues();
    let lambda = [[g, 0.0, 0.0], [0.0, a, -b], [0.0, b, a]];
    // A T Λ = T, i.e. T⁻¹ A⁻¹ T = Λ.
    let atl = mul(&mul(&A, &T), &lambda);
    let id = mul(&T, &TI);
    for i in 0..3 {
        for j in 0..3 {
            assert!((atl[i][j] - T[i][j]).abs() < 1e-14, "A T Λ − T at {i},{j}");
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((id[i][j] - want).abs() < 1e-14, "T TI − I at {i},{j}");
        }
    }
    // The collocation conditions: Σ_j a_ij c_j^(k−1) = c_i^k / k, k ≤ 3.
    use super::radau5_tableau::C;
    for i in 0..3 {
        for k in 1..=3 {
            let lhs: f64 = (0..3).map(|j| A[i][j] * C[j].powi(k - 1)).sum();
            assert!((lhs - C[i].powi(k) / f64::from(k)).abs() < 1e-15);
        }
    }
}

/// Radau IIA's global error follows its tolerance. With Hairer's scaled
/// tolerance `0.1 rtol^(2/3)` and an order-3 estimate the step error should
/// go as `rtol^(5/6)`, 46 for two decades; measured at the steps (the last
/// frame) 3.7e-7 and 1.5e-8 at rtol 1e-6 and 1e-8 (ratio 24), both within
/// 2·rtol. The frames between steps come from the 3rd-order collocation
/// polynomial, whose error goes as `h⁴`: it dominates at tight tolerances
/// (1.7 and 13.5·rtol, ratio 12).
#[test]
fn radau5_error_follows_rtol() {
    let err = |tol: f64, frame_dt: f64| {
        let (traj, stats) = run(Integrator::radau5(tol, tol), 0.0, 10.0, frame_dt);
        let e = max_error(&traj);
        eprintln!(
            "radau5 rtol {tol:.0e}, frames {frame_dt}: error {e:.3e} ({:.2}·rtol), {stats:?}",
            e / tol
        );
        e
    };
    let (coarse, fine) = (err(1e-6, f64::INFINITY), err(1e-8, f64::INFINITY));
    let ratio = coarse / fine;
    eprintln!("radau5: ratio {ratio:.1}");
    assert!(ratio >= 15.0, "ratio {ratio}");
    assert!(coarse < 3.0 * 1e-6 && fine < 3.0 * 1e-8);
    let (coarse, fine) = (err(1e-6, 0.5), err(1e-8, 0.5));
    assert!(coarse / fine >= 8.0, "dense ratio {}", coarse / fine);
    assert!(coarse < 20.0 * 1e-6 && fine < 20.0 * 1e-8);
}

/// Prothero and Robinson's stiff test, driven: `p' = λ (p − u²) + 2uv` with
/// `λ = −10⁶`, where `(u, v) = (sin t, cos t)` is itself integrated
/// (`u' = v`, `v' = −u`), as a grounded node's penetration follows the
/// line's load. The solution `p = sin² t` is smooth, but an explicit method
/// must keep `h < 3.3/|λ|` (three million steps over 10 s), and a method of
/// stage order 1 (SDIRK4) loses its order on it: its stages put `u²` off by
/// `O(h²)`, which `p` follows. Radau IIA, L-stable with stage order 3, steps
/// as the smooth solution allows and ends within a few `rtol` (measured
/// 2.9e-7 and 6.0e-9 at 1e-6 and 1e-8, in 57 and 115 steps). Between the
/// steps the cubic collocation polynomial cannot follow `sin² t` as
/// closely: 12 and 53·rtol.
#[test]
fn radau5_steps_over_stiffness() {
    let lambda = -1e6;
    let sys = FnSystem::new(3, move |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
        dy[2] = lambda * (y[2] - y[0] * y[0]) + 2.0 * y[0] * y[1];
    });
    for (tol, frame_dt, bound) in [
        (1e-6, f64::INFINITY, 3.0),
        (1e-8, f64::INFINITY, 3.0),
        (1e-6, 0.1, 100.0),
        (1e-8, 0.1, 100.0),
    ] {
        let mut worst = 0.0f64;
        let stats = Integrator::radau5(tol, tol)
            .integrate(
                &sys,
                0.0,
                &[0.0, 1.0, 0.0],
                10.0,
                frame_dt,
                |t, y: &[f64]| -> Result<(), ()> {
                    worst = worst.max((y[2] - t.sin().powi(2)).abs());
                    Ok(())
                },
            )
            .unwrap();
        eprintln!(
            "Prothero–Robinson rtol {tol:.0e}, frames {frame_dt}: error {worst:.2e}, {stats:?}"
        );
        assert!(stats.accepted < 200, "{stats:?}");
        assert!(worst < bound * tol, "{worst:e}");
    }
}

/// A planar line of 12 links hanging from a heaving platform with its lower
/// third on the seabed (MoorDyn's default contact, μ = 0.5): Radau IIA at
/// rtol 1e-7 follows a DOP853 1e-10 run at every node and frame (measured
/// 5.8e-7 m, against 1.0e-7 m for DOPRI5 1e-7), in 33× fewer steps and 10×
/// fewer evaluations than DOPRI5, which the contact damping's fast root
/// holds to its stability bound. The nodes that reach the bed during the
/// run are met by steps that end at their touchdown.
#[test]
fn radau5_follows_a_cable_on_the_seabed() {
    use crate::model::params::Seabed;
    use crate::simulate::Schedule;
    let (n, l) = (12, 5.0);
    let mut p = CableParams::paper(n, End::Free);
    for k in &mut p.links {
        let scale = l / k.length;
        k.length = l;
        k.mass *= scale;
        k.wet_mass *= scale;
    }
    p.terminal = crate::Terminal::default();
    p.platform.forcing = crate::Forcing::Harmonic {
        amplitude: 3000.0,
        omega: 1.0,
        phase: 0.0,
    };
    p.seabed = Some(Seabed {
        depth: 40.0,
        friction: 0.5,
        friction_axial: 0.5,
        ..Seabed::default()
    });
    // Eight links down to 1 cm above the bed, four along it.
    let alpha = (39.99f64 / 40.0).acos();
    let mut q = vec![0.0];
    q.extend((0..8).map(|i| alpha * (1.0 + i as f64 / 8.0)));
    q.extend([std::f64::consts::FRAC_PI_2; 4]);
    let model = DynamicCable::new(&p).expect("valid parameters");
    let qd = vec![0.0; q.len()];
    let schedule = Schedule {
        duration: 3.0,
        frame_dt: 0.05,
    };
    let nodes = |m: Integrator| frames(&model, &m, schedule, &q, &qd);
    let (want, reference) = nodes(Integrator::dop853(1e-10, 1e-10));
    let (dopri, dopri_stats) = nodes(Integrator::dopri5(1e-7, 1e-7));
    let (radau, radau_stats) = nodes(Integrator::radau5(1e-7, 1e-7));
    let off = |got: &[[f64; 2]]| {
        got.iter()
            .zip(&want)
            .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0f64, f64::max)
    };
    let grounded = want[want.len() - n - 1..]
        .iter()
        .filter(|node| node[1] < -39.95)
        .count();
    let (e_dopri, e_radau) = (off(&dopri), off(&radau));
    eprintln!(
        "seabed, {grounded} nodes on the bed at the end: DOP853 1e-10 {reference:?}; \
         DOPRI5 1e-7 {e_dopri:.2e} m, {dopri_stats:?}; Radau5 1e-7 {e_radau:.2e} m, {radau_stats:?}"
    );
    assert!(grounded >= 3, "the line lies on the bed: {grounded} nodes");
    assert!(e_radau < 10.0 * 1e-7, "Radau5 off by {e_radau:e} m");
    assert!(
        radau_stats.accepted * 5 < dopri_stats.accepted,
        "{radau_stats:?} against {dopri_stats:?}"
    );
}

/// A fixed end's 8e8 kg anchor puts rounding of ~1e-8 of their size into the
/// accelerations, so at rtol 1e-10 Newton's updates stop shrinking above its
/// tolerance. Those iterations are taken as converged once they have
/// contracted fast and then stall below Hairer's largest `fnewt`; before,
/// each of them failed and cut the step. The paper's fixed end, 20 links
/// falling from an L: 237 steps and 224 rejected before, 110 and 11 after,
/// with node errors of 2.8e-8 and 1.6e-8 m against DOP853 1e-12 (the
/// `paper-fixed` preset at 1e-10, 10 s: 20 995 attempts through Newton and
/// 34 479 Newton failures before, 2 513 steps and 210 rejected after).
#[test]
fn radau5_converges_at_the_rounding_floor() {
    use crate::simulate::Schedule;
    let n = 20;
    let mut p = CableParams::paper(n, End::Fixed);
    p.platform.forcing = crate::Forcing::Harmonic {
        amplitude: 3000.0,
        omega: 1.0,
        phase: 0.0,
    };
    let model = DynamicCable::new(&p).expect("valid parameters");
    // The preset's "l": the first half hangs, the second lies out to the anchor.
    let mut q = vec![0.0];
    q.extend((0..n).map(|i| {
        if 2 * i < n {
            0.0
        } else {
            std::f64::consts::FRAC_PI_2
        }
    }));
    let qd = vec![0.0; q.len()];
    let schedule = Schedule {
        duration: 1.0,
        frame_dt: 0.05,
    };
    let nodes = |m: Integrator| frames(&model, &m, schedule, &q, &qd);
    let (want, _) = nodes(Integrator::dop853(1e-12, 1e-12));
    let (got, stats) = nodes(Integrator::radau5(1e-10, 1e-10));
    let off = got
        .iter()
        .zip(&want)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0f64, f64::max);
    eprintln!("fixed end, Radau5 1e-10: {stats:?}, largest node error {off:.2e} m");
    assert!(stats.rejected * 5 < stats.accepted, "{stats:?}");
    assert!(off < 1e-7, "off by {off:e} m");
}

/// Every node of every frame of `model` run by `integrator`, and its work.
fn frames(
    model: &DynamicCable,
    integrator: &Integrator,
    schedule: crate::simulate::Schedule,
    q: &[f64],
    qd: &[f64],
) -> (Vec<[f64; 2]>, super::Stats) {
    let mut all = Vec::new();
    let stats = crate::simulate::run(model, integrator, schedule, q, qd, |f| -> Result<(), ()> {
        all.extend_from_slice(f.nodes);
        Ok(())
    })
    .expect("integrates");
    (all, stats)
}

/// A point mass on a spring-and-damper floor (MoorDyn's law: `max(0, k δ +
/// c δ̇)`, `ω = 100 rad/s`, critically damped), with the floor's touch as a
/// switching function, pulled down by `a` (m/s²) above it.
struct Ball {
    a: f64,
}

impl super::System for Ball {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let (depth, rate) = (-y[0], -y[1]);
        let push = if depth > 0.0 {
            (1e4 * depth + 200.0 * rate).max(0.0)
        } else {
            0.0
        };
        dy[0] = y[1];
        dy[1] = push - self.a;
    }

    fn switches(&self) -> usize {
        1
    }

    fn switch_values(&self, y: &[f64], g: &mut [f64]) {
        g[0] = -y[0];
    }
}

/// A mass all but balanced (pulled down by 1e-6 m/s²), at rest 1e-16 m
/// above the floor, as a grounded node of a static shape rests on the bed:
/// its first step is long and lands it. That step is cut short of the
/// crossing found on its extension, where the prediction along `f` sees none
/// (its rate, the speed, is zero at the start), and the cut step must stand:
/// resuming the interrupted one found the same crossing again, for ever (a
/// mooring started from its static shape never left t = 0). It settles
/// where the floor carries it, `δ = a / k`.
#[test]
fn a_mass_resting_just_above_the_floor_settles_onto_it() {
    let ball = Ball { a: 1e-6 };
    let mut last = [0.0; 2];
    let stats = Integrator::radau5(1e-8, 1e-8)
        .integrate(&ball, 0.0, &[1e-16, 0.0], 1.0, 1.0, |_, y: &[f64]| {
            last.copy_from_slice(y);
            Ok::<(), ()>(())
        })
        .expect("integrates");
    let rest = -ball.a / 1e4;
    eprintln!("settled: {stats:?}, at {:.6e} m, rest {rest:e} m", last[0]);
    assert!(stats.accepted + stats.rejected < 1000, "{stats:?}");
    assert!((last[0] - rest).abs() <= 1e-3 * rest.abs(), "{} m", last[0]);
}

/// The ball on its floor, pulled up by `b t` (m/s²) against the weight `a`:
/// it leaves at the kink, where the floor's push `k δ + c δ̇` reaches zero
/// while the ball is still in it. `kinks` says whether the system tells
/// the integrator where that is.
struct LiftedBall {
    ball: Ball,
    b: f64,
    kinks: bool,
}

impl super::System for LiftedBall {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.ball.rhs(t, y, dy);
        dy[1] += self.b * t;
    }

    fn switches(&self) -> usize {
        1
    }

    fn switch_values(&self, y: &[f64], g: &mut [f64]) {
        self.ball.switch_values(y, g);
    }

    fn is_smooth(&self) -> bool {
        false
    }

    fn kinks(&self) -> usize {
        usize::from(self.kinks)
    }

    fn kink_values(&self, y: &[f64], sigma: &mut [f64]) {
        let (depth, rate) = (-y[0], -y[1]);
        sigma[0] = if depth > 0.0 {
            1e4 * depth + 200.0 * rate
        } else {
            f64::NAN
        };
    }
}

/// Lifted off its floor, the ball follows a tight DOP853 run as closely with
/// the kink located as without, and Radau5 retakes the step that met the
/// kink just past it instead of cutting it down over several failures: the
/// kink costs fewer rejected steps.
#[test]
fn radau5_steps_past_a_kink_it_is_told_of() {
    let run = |integrator: &Integrator, kinks: bool| {
        let system = LiftedBall {
            ball: Ball { a: 9.81 },
            b: 9.81,
            kinks,
        };
        let start = [-9.81 / 1e4, 0.0];
        let mut path = Vec::new();
        let stats = integrator
            .integrate(&system, 0.0, &start, 1.6, 0.05, |_, y: &[f64]| {
                path.push(y[0]);
                Ok::<(), ()>(())
            })
            .expect("integrates");
        (path, stats)
    };
    let (reference, _) = run(&Integrator::dop853(1e-12, 1e-12), false);
    let off = |path: &[f64]| {
        path.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max)
    };
    let (told, with) = run(&Integrator::radau5(1e-8, 1e-8), true);
    let (blind, without) = run(&Integrator::radau5(1e-8, 1e-8), false);
    eprintln!(
        "told: {with:?}, {:.2e} m off; not told: {without:?}, {:.2e} m off; height {:.3} m",
        off(&told),
        off(&blind),
        reference.last().unwrap()
    );
    // It left the floor and rose.
    assert!(*reference.last().unwrap() > 0.1);
    assert!(off(&told) <= 1e-6, "{:e} m", off(&told));
    assert!(off(&told) <= 2.0 * off(&blind).max(1e-8));
    assert!(
        with.rejected < without.rejected,
        "{with:?} against {without:?}"
    );
}
