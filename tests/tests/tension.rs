//! Joint forces from the backward recursion: exact for a cable hanging at
//! rest, and consistent with Eq. 9 at random states (each link's moment
//! balance and the platform's force balance, which the recursion does not use).

use cable_runtime::generated::{Cable60, Cable80};
use cable_runtime::model::params::{CableBuilder, Platform, Segment, Terminal};
use cable_runtime::physics::tension::{self, Tensions};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, Forcing, Motion};
use cable_tests::{Rng, platform_residual, random_params, subtract_joint_couples, xd};

/// `g (Σ_{j≥k} w_j + w_c)`, the wet weight below node `P_{k−1}`, for `k = 1..n`.
fn wet_weight_below(p: &CableParams) -> Vec<f64> {
    let mut below = p.terminal.wet_mass;
    let mut out = vec![0.0; p.n()];
    for k in (0..p.n()).rev() {
        below += p.links[k].wet_mass;
        out[k] = p.gravity * below;
    }
    out
}

/// Largest error of the tensions at rest against the wet weight below,
/// relative to the cable's whole wet weight.
fn hanging_error<M: CableModel>(model: &M) -> f64 {
    let p = model.params();
    let d = model.dof();
    let q = vec![0.0; d];
    let t = tension::of_state(model, 0.0, &q, &q);
    let want = wet_weight_below(p);
    let scale = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let mut worst = 0.0f64;
    for k in 1..=p.n() {
        // Straight up with the wet weight below (down, in compression, where
        // what hangs below floats).
        let [fx, fz] = t.joints[k - 1];
        worst = worst.max(fx.abs() / scale);
        worst = worst.max((fz - want[k - 1]).abs() / scale);
        worst = worst.max((t.axial(&q, k) - want[k - 1]).abs() / scale);
        worst = worst.max((t.tension(k) - want[k - 1].abs()).abs() / scale);
    }
    let end = p.gravity * p.terminal.wet_mass;
    worst = worst.max((t.end[1] - end).abs() / scale);
    assert_eq!(t.top_tension(), t.tension(1));
    assert_eq!(t.hang_off(), [-t.joints[0][0], -t.joints[0][1]]);
    worst
}

fn no_terminal(n: usize, motion: Motion) -> CableParams {
    CableBuilder::new(End::Free)
        .segment(Segment::paper(n))
        .platform(Platform {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: Forcing::None,
            motion,
        })
        .terminal(Terminal {
            mass: 0.0,
            wet_mass: 0.0,
            ..Terminal::default()
        })
        .build()
        .unwrap()
}

#[test]
fn a_vertical_cable_at_rest_carries_the_wet_weight_below() {
    let mut worst = 0.0f64;
    let paper60 = CableParams::paper(60, End::Free);
    worst = worst.max(hanging_error(&Cable60::new(&paper60).unwrap()));
    worst = worst.max(hanging_error(&DynamicCable::new(&paper60).unwrap()));
    worst = worst.max(hanging_error(
        &Cable80::new(&CableParams::paper(80, End::Fixed)).unwrap(),
    ));
    for motion in [Motion::Heave, Motion::Fixed] {
        worst = worst.max(hanging_error(
            &DynamicCable::new(&no_terminal(200, motion)).unwrap(),
        ));
    }
    // Unequal links, some buoyant.
    let mut rng = Rng::new(5);
    for n in [1, 2, 7, 30] {
        for end in [End::Free, End::Fixed] {
            let p = random_params(n, end, &mut rng);
            worst = worst.max(hanging_error(&DynamicCable::new(&p).unwrap()));
        }
    }
    eprintln!("hanging at rest: tensions match the wet weight below to {worst:.2e} (relative)");
    assert!(worst <= 1e-10, "{worst:e}");
    // The paper's free end: 60 kg of steel and 240 m of cable below the hang-off.
    let t = tension::of_state(
        &Cable60::new(&paper60).unwrap(),
        0.0,
        &[0.0; 61],
        &[0.0; 61],
    );
    let wet = 60.0 * (1.0 - 1025.0 / 7850.0) + 240.0 * std::f64::consts::PI * 1e-4 * 6825.0;
    let want = 9.81 * wet;
    eprintln!(
        "paper-free top tension at rest: {} N (want {want} N)",
        t.top_tension()
    );
    assert!((t.top_tension() - want).abs() <= 1e-10 * want);
}

/// Each link's moment balance about its centre, with the joint forces from
/// the recursion: `(m l²/12) θ̈ = −(l/2) (f_k + f_{k+1})·n_k + τ_k`, where
/// `n_k = (cos θ_k, −sin θ_k)` and `τ_k` are the couples (springs, dampers,
/// drag). Returns the largest residual relative to the largest term.
fn moment_residual<M: CableModel>(
    model: &M,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    t: &Tensions,
) -> f64 {
    let p = model.params();
    let (n, d) = (p.n(), model.dof());
    let mut couple = vec![0.0; d];
    model.drag(q, qd, &mut couple);
    subtract_joint_couples(model, q, qd, &mut couple);
    let mut worst = 0.0f64;
    for k in 1..=n {
        let link = &p.links[k - 1];
        let (s, c) = q[k].sin_cos();
        let top = xd(t.joints[k - 1]);
        let bottom = if k < n { xd(t.joints[k]) } else { xd(t.end) };
        let arm = |f: [f64; 2]| -0.5 * link.length * (f[0] * c - f[1] * s);
        let inertia = link.mass * link.length * link.length / 12.0 * qdd[k];
        let terms = [inertia, arm(top), arm(bottom), couple[k]];
        let scale = terms.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let r = inertia - arm(top) - arm(bottom) - couple[k];
        worst = worst.max(r.abs() / scale);
    }
    worst
}

#[test]
fn joint_forces_satisfy_every_link_moment_and_the_platform_balance() {
    let mut rng = Rng::new(55);
    let (mut moments, mut platform, mut dense) = (0.0f64, 0.0f64, 0.0f64);
    for n in [1, 2, 5, 12, 40] {
        for end in [End::Free, End::Fixed] {
            for _ in 0..20 {
                let p = random_params(n, end, &mut rng);
                let model = DynamicCable::new(&p).unwrap();
                let (q, qd) = rng.state(n);
                let mut qdd = vec![0.0; n + 1];
                model.accelerations(0.0, &q, &qd, &mut qdd);
                let t = tension::from_motion(&p, &q, &qd, &qdd);
                assert_eq!(t, tension::of_state(&model, 0.0, &q, &qd));
                // The heavy anchor mass multiplies the rounding of its own
                // acceleration: its link's balance is checked on its own below.
                if end == End::Free {
                    moments = moments.max(moment_residual(&model, &q, &qd, &qdd, &t));
                    platform = platform.max(platform_residual(&p, &q, &qd, &qdd, &t));
                    // The dense solve's accelerations give the same forces.
                    let mut qdd_dense = vec![0.0; n + 1];
                    model
                        .accelerations_dense(0.0, &q, &qd, &mut qdd_dense)
                        .unwrap();
                    let td = tension::from_motion(&p, &q, &qd, &qdd_dense);
                    let got: Vec<f64> = t.joints.iter().flatten().copied().collect();
                    let want: Vec<f64> = td.joints.iter().flatten().copied().collect();
                    dense = dense.max(cable_tests::rel_diff(&got, &want));
                }
            }
        }
    }
    eprintln!(
        "random states (free end): link moments {moments:.2e}, platform {platform:.2e}, \
         recursive vs dense q̈ {dense:.2e} (relative)"
    );
    assert!(moments <= 1e-9, "{moments:e}");
    assert!(platform <= 1e-9, "{platform:e}");
    assert!(dense <= 1e-8, "{dense:e}");
}

#[test]
fn the_fixed_end_forces_balance_the_links_in_a_moving_paper_cable() {
    // The paper's fixed end (n = 80) 0.5 s after release from the L, where
    // the cable moves fast: each link's moment balance holds, the anchor's
    // link included. Every joint force carries `m_c a_Pn`, the 8e8 kg anchor
    // mass times the rounding of its acceleration (~1e-12 m/s²): ~1e-3 N, so
    // the balance holds to ~1e-5 of the smallest links' terms. (With q̈ from
    // the dense solve of Eq. 9, good to ~1e-6, the residual is of order 1.)
    let p = CableParams::paper(80, End::Fixed);
    let model = Cable80::new(&p).unwrap();
    let mut s = cable_scenario::Scenario::preset("paper-fixed").unwrap();
    s.simulation.duration = 0.5;
    s.simulation.frame_dt = 0.5;
    let mut state = None;
    let (q0, qd0) = s.initial_state().unwrap();
    cable_runtime::simulate::run(&model, &s.integrator(), s.schedule(), &q0, &qd0, |f| {
        state = Some((f.q.to_vec(), f.qd.to_vec()));
        Ok::<(), std::convert::Infallible>(())
    })
    .unwrap();
    let (q, qd) = state.unwrap();
    let mut qdd = vec![0.0; 81];
    model.accelerations(0.5, &q, &qd, &mut qdd);
    let t = tension::from_motion(&p, &q, &qd, &qdd);
    let moments = moment_residual(&model, &q, &qd, &qdd, &t);
    let platform = platform_residual(&p, &q, &qd, &qdd, &t);
    eprintln!(
        "paper-fixed at 0.5 s: top {:.1} N, anchor {:.1} N; link moments {moments:.2e}, \
         platform {platform:.2e}",
        t.top_tension(),
        t.end_tension()
    );
    assert!(moments <= 1e-4, "{moments:e}");
    assert!(platform <= 1e-9, "{platform:e}");
}
