//! The steady shape in a current: the static solver with Morison drag on the
//! cable at rest in the flow. Checked against an analytic one-link balance,
//! every link's moment balance with the solver's joint forces, the platform's
//! balance, and the dynamic model, which must find no acceleration there and
//! stay put when started from it.

use std::convert::Infallible;

use cable_runtime::analysis::statics::{self, Equilibrium, Options};
use cable_runtime::integrate::Integrator;
use cable_runtime::simulate::Dissipating;
use cable_runtime::{
    CableBuilder, CableModel, CableParams, Current, DragLaw, DynamicCable, End, Forcing, Motion,
    Platform, Segment, Terminal,
};
use cable_tests::{one_link_in_current, platform_residual, subtract_joint_couples, xd};

/// A tether: `n` links over `length`, heaving platform, Morison drag, the
/// current `U(D) = u + shear·D`, a terminal body with drag area.
fn tether(n: usize, length: f64, end: End, u: f64, shear: f64, c_dt: f64) -> CableParams {
    CableBuilder::new(end)
        .segment(Segment {
            length,
            links: n,
            radius: 0.015,
            density: 1400.0,
            joint_stiffness: 20.0,
            joint_damping: 2.0,
            drag: 0.0,
            added_mass_coefficient: 1.0,
        })
        .platform(Platform {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: Forcing::None,
            motion: Motion::Heave,
        })
        .terminal(Terminal {
            mass: 200.0,
            wet_mass: 200.0 * (1.0 - 1025.0 / 2000.0),
            added_mass: 150.0,
            drag_area: 0.8,
        })
        .drag(DragLaw::Morison {
            normal: 1.2,
            tangential: c_dt,
        })
        .current(Current {
            surface: u,
            shear,
            ..Current::default()
        })
        .build()
        .unwrap()
}

/// The solver stops at a scaled residual of 1e-11 of the whole line's force
/// times a link's length; a link's own terms near the tip are down to about 1 %
/// of that, so its balance relative to its own terms is good to about 1e-9.
const MOMENTS_TOL: f64 = 1e-8;

/// Each link's moment balance about its centre with the solver's joint forces
/// and spring couples (drag and weight act at the centre), relative to the
/// largest term; and the platform's balance.
fn balances(p: &CableParams, eq: &Equilibrium) -> (f64, f64) {
    let (q, n) = (&eq.q, p.n());
    let d = n + 1;
    let model = DynamicCable::new(p).unwrap();
    let zero = vec![0.0; d];
    let mut couples = vec![0.0; d];
    subtract_joint_couples(&model, q, &zero, &mut couples);
    let mut worst = 0.0f64;
    for i in 1..=n {
        let (s, c) = q[i].sin_cos();
        let l = p.links[i - 1].length;
        let top = xd(eq.tensions.joints[i - 1]);
        let bottom = if i < n {
            xd(eq.tensions.joints[i])
        } else {
            xd(eq.tensions.end)
        };
        let arm = |f: [f64; 2]| -0.5 * l * (f[0] * c - f[1] * s);
        let terms = [arm(top), arm(bottom), couples[i]];
        let scale = terms.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        worst = worst.max((terms[0] + terms[1] + terms[2]).abs() / scale);
    }
    let platform = if eq.platform_free {
        platform_residual(p, q, &zero, &zero, &eq.tensions)
    } else {
        0.0
    };
    (worst, platform)
}

/// One link (no springs) in a uniform current settles where the normal drag's
/// moment equals the wet weight's: `½ρC_dn d l (U cos θ)²·l/2 = α^w g l sin θ`
/// (tangential drag acts through the pivot), solved by bisection.
#[test]
fn one_link_matches_the_analytic_balance() {
    for (u, c_dt) in [(0.3, 0.0), (0.8, 0.05), (-0.5, 0.0), (2.0, 0.01)] {
        let (p, want) = one_link_in_current(u, c_dt, 0.0, Motion::Heave);
        let eq = statics::solve(&p, 0.0, None).unwrap();
        let err = (eq.q[1] - want).abs();
        eprintln!(
            "U = {u}, C_dt = {c_dt}: θ = {:.12}, want {want:.12}, error {err:.1e}",
            eq.q[1]
        );
        assert!(err <= 1e-10, "U = {u}: θ = {}, want {want}", eq.q[1]);
        assert!(eq.stable);
    }
}

/// A free tether in uniform and sheared currents, both directions: the joint
/// forces balance every link and the platform, the dynamic model finds no
/// acceleration at the solved state, and the tip lies downstream.
#[test]
fn free_tether_in_a_current_is_in_equilibrium() {
    let (mut moments, mut platform, mut accel) = (0.0f64, 0.0f64, 0.0f64);
    for (n, u, shear, c_dt) in [
        (20, 1.0, 0.0, 0.008),
        (20, -0.7, 0.004, 0.0),
        (50, 1.0, 0.0, 0.008),
        (33, 0.4, 0.01, 0.02),
    ] {
        let p = tether(n, 100.0, End::Free, u, shear, c_dt);
        let eq = statics::solve(&p, 0.0, None).unwrap();
        assert!(eq.stable, "n = {n}, U = {u}");
        let (m, pl) = balances(&p, &eq);
        moments = moments.max(m);
        platform = platform.max(pl);
        let model = DynamicCable::new(&p).unwrap();
        let mut qdd = vec![0.0; n + 1];
        model.accelerations(0.0, &eq.q, &vec![0.0; n + 1], &mut qdd);
        accel = accel.max(qdd.iter().fold(0.0f64, |m, a| m.max(a.abs())));
        let tip = eq.nodes(&p)[n];
        let still = statics::solve_with(
            &p,
            0.0,
            None,
            &Options {
                current: false,
                ..Options::default()
            },
        )
        .unwrap();
        let still_tip = still.nodes(&p)[n];
        eprintln!(
            "n = {n}, U = {u}, shear {shear}: tip ({:.3}, {:.3}) m, still water ({:.3}, {:.3}) m",
            tip[0], tip[1], still_tip[0], still_tip[1]
        );
        // Downstream by metres and raised by the drag's lift of the line.
        assert!(tip[0] * u.signum() > 5.0, "tip x = {}", tip[0]);
        assert!(
            tip[1] > still_tip[1] + 0.5,
            "tip z = {} against {}",
            tip[1],
            still_tip[1]
        );
        assert!(still_tip[0].abs() < 1e-9);
    }
    eprintln!(
        "free tether in a current: moments {moments:.1e}, platform {platform:.1e}, |q̈| {accel:.1e}"
    );
    assert!(moments <= MOMENTS_TOL, "{moments:e}");
    assert!(platform <= 1e-9, "{platform:e}");
    // The residual (1e-11 of the weight's moments) over the link inertias.
    assert!(accel <= 1e-8, "{accel:e} rad/s²");
}

/// Tethers anchored downstream and upstream, in a sheared current: the end
/// sits on the anchor, every link balances, and no joint is bent by more than
/// half a turn (from still water, the curl with which the slack line comes up
/// into its anchor at (60, −70) would be carried round to a joint wound by two
/// turns at 0.5 m/s, were it not unwound).
#[test]
fn anchored_tether_in_a_current_is_in_equilibrium() {
    let mut moments = 0.0f64;
    for (anchor, u) in [
        ([60.0, -70.0], 1.0),
        ([60.0, -70.0], 0.5),
        ([60.0, -70.0], 0.3),
        ([-40.0, -85.0], 0.8),
        ([30.0, -90.0], -1.2),
    ] {
        let p = tether(40, 100.0, End::Fixed, u, 0.005, 0.008);
        let eq = statics::solve(&p, 0.0, Some(anchor)).unwrap();
        assert!(eq.stable);
        assert!(eq.position_residual <= 1e-9, "{}", eq.position_residual);
        let (m, _) = balances(&p, &eq);
        moments = moments.max(m);
        let bend = eq.q[1..]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(eq.q[1].abs(), f64::max);
        assert!(
            bend <= std::f64::consts::PI,
            "anchor {anchor:?}, U = {u}: a joint bent {bend} rad"
        );
        let end = eq.nodes(&p)[40];
        assert!((end[0] - anchor[0]).abs() < 1e-8 && (end[1] - anchor[1]).abs() < 1e-8);
        // The anchor takes the drag: its horizontal pull is downstream.
        let f = eq.anchor_force.unwrap();
        eprintln!(
            "anchor {anchor:?}, U = {u}: force on the anchor ({:.1}, {:.1}) N",
            f[0], f[1]
        );
    }
    eprintln!("anchored tether in a current: moments {moments:.1e}");
    assert!(moments <= MOMENTS_TOL, "{moments:e}");
}

/// Started from the steady shape, the dynamic model stays there: 10 s of the
/// 30-link tether move no angle by more than 1e-7 rad.
#[test]
fn the_steady_shape_is_where_the_dynamics_rests() {
    let p = tether(30, 100.0, End::Free, 1.0, 0.0, 0.008);
    let eq = statics::solve(&p, 0.0, None).unwrap();
    let model = DynamicCable::new(&p).unwrap();
    let d = model.dof();
    let mut y0 = eq.q.clone();
    y0.extend(std::iter::repeat_n(0.0, d + 1));
    let mut worst = 0.0f64;
    Integrator::dopri5(1e-10, 1e-10)
        .integrate(
            &Dissipating::new(&model),
            0.0,
            &y0,
            10.0,
            0.5,
            |_, y: &[f64]| {
                for (a, b) in y[..d].iter().zip(&eq.q) {
                    worst = worst.max((a - b).abs());
                }
                Ok::<(), Infallible>(())
            },
        )
        .unwrap();
    eprintln!("drift from the steady shape over 10 s: {worst:.1e}");
    assert!(worst <= 1e-7, "{worst:e}");
}

/// A free tether whose vehicle reaches the bed, in a current (40 m of water,
/// 100 m of tether): the whole line is carried downstream with the vehicle
/// on the bottom, held by the line alone (the static bed has no friction).
/// Relaxed into the current at once (the continuation in its speed crept to
/// a halt at 0.7 % there), the solution must still be an equilibrium of the
/// dynamic model with the bed's contact (no acceleration at rest) and
/// balance the platform. Upstream, the line is laid the other way first.
#[test]
fn a_free_tether_on_the_bed_in_a_current_is_in_equilibrium() {
    for (u, shear) in [(1.0, 0.0), (-0.6, 0.01)] {
        let mut p = tether(50, 100.0, End::Free, u, shear, 0.008);
        p.seabed = Some(cable_runtime::model::params::Seabed {
            depth: 40.0,
            ..Default::default()
        });
        let eq = statics::solve(&p, 0.0, None).unwrap();
        assert!(eq.stable, "U = {u}");
        let nodes = eq.nodes(&p);
        let tip = nodes[50];
        let deepest = nodes.iter().map(|n| -40.0 - n[1]).fold(f64::MIN, f64::max);
        // On the bottom, sunk by the vehicle's wet weight (956 N) on its
        // node's contact area (3 cm × 1 m at 3e6 Pa/m): about 1 cm.
        assert!(
            tip[1] < -40.005 && deepest < 0.015,
            "tip at {tip:?}, deepest {deepest}"
        );
        assert!(tip[0] * u.signum() > 30.0, "tip x = {}", tip[0]);
        let (moments, platform) = balances(&p, &eq);
        let model = DynamicCable::new(&p).unwrap();
        let mut qdd = vec![0.0; 51];
        model.accelerations(0.0, &eq.q, &[0.0; 51], &mut qdd);
        let accel = qdd.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        eprintln!(
            "U = {u}, shear {shear}: tip ({:.3}, {:.3}) m, link moments without the bed \
             {moments:.1e}, platform {platform:.1e}, |q̈| {accel:.1e}, {} iterations",
            tip[0], tip[1], eq.iterations
        );
        // `balances` has no bed: its link moments leave out the contact
        // forces at grounded nodes (the upstream case lays links on the
        // bottom). The dynamic model's accelerations, which have them, are
        // the balance here.
        assert!(platform <= 1e-9, "{platform:e}");
        assert!(accel <= 1e-8, "{accel:e} rad/s²");
    }
}
