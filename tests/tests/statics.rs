//! Static equilibrium: the anchored line against the analytic catenary, the
//! residual checked through the models' own `K` and `G`, damped dynamics
//! settling onto the static shape, and the solves that must fail.

use std::convert::Infallible;

use cable_runtime::analysis::statics::{self, Equilibrium, Options, StaticsError};
use cable_runtime::model::params::{ANCHOR_MASS, CableBuilder, Platform, Segment, Terminal};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, Forcing, Motion, simulate};
use cable_scenario::{Scenario, Shape};

/// The paper's cable, `n` links, anchored, with joint stiffness `k`.
fn anchored(n: usize, k: f64, motion: Motion) -> CableParams {
    CableBuilder::new(End::Fixed)
        .segment(Segment {
            joint_stiffness: k,
            ..Segment::paper(n)
        })
        .platform(Platform {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: Forcing::None,
            motion,
        })
        .terminal(Terminal {
            mass: ANCHOR_MASS,
            wet_mass: 0.0,
            ..Terminal::default()
        })
        .build()
        .unwrap()
}

/// The inextensible catenary `z = a cosh((x − x0)/a) + c` of length `L`
/// through two points, weight `w` per metre.
struct Catenary {
    a: f64,
    x0: f64,
    c: f64,
    u1: f64,
    u2: f64,
    w: f64,
}

impl Catenary {
    fn through(p1: [f64; 2], p2: [f64; 2], length: f64, w: f64) -> Self {
        let (d, h) = (p2[0] - p1[0], p2[1] - p1[1]);
        let chord = (length * length - h * h).sqrt();
        // 2a sinh(d/2a) = √(L² − h²), decreasing in a: bisect on ln a.
        let (mut lo, mut hi) = (1e-6f64.ln(), 1e9f64.ln());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let a = mid.exp();
            if 2.0 * a * (d / (2.0 * a)).sinh() > chord {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let a = (0.5 * (lo + hi)).exp();
        let m = (h / length).atanh();
        let (u1, u2) = (m - d / (2.0 * a), m + d / (2.0 * a));
        Catenary {
            a,
            x0: p1[0] - a * u1,
            c: p1[1] - a * u1.cosh(),
            u1,
            u2,
            w,
        }
    }

    /// The point at arc length `s` from the first end.
    fn at(&self, s: f64) -> [f64; 2] {
        let u = (s / self.a + self.u1.sinh()).asinh();
        [self.x0 + self.a * u, self.a * u.cosh() + self.c]
    }

    fn tensions(&self) -> (f64, f64) {
        let h = self.w * self.a;
        (h * self.u1.cosh(), h * self.u2.cosh())
    }
}

/// docs/model.md's fixed-end geometry: hang-off at the origin, anchor 120 m out
/// and 120 m down, 240 m of cable of w = 21.03 N/m, no seabed, n = 80.
///
/// The analytic catenary and the quasi-static mooring solver (3898.5 N top,
/// 1374.5 N anchor) describe a perfectly flexible line, so the like-for-like
/// model has no joint springs. The paper's springs (k = 104.7 N m/rad, a
/// bending stiffness of ~k l = 314 N m²) bend the line only within
/// √(EI/T) ≈ 0.5 m of where it would kink; they move the shape by
/// centimetres, and the same bounds hold with them.
#[test]
fn the_anchored_line_is_the_catenary() {
    let w = std::f64::consts::PI * 1e-4 * (7850.0 - 1025.0) * 9.81;
    assert!((w - 21.03).abs() < 0.01, "w = {w}");
    let cat = Catenary::through([0.0, 0.0], [120.0, -120.0], 240.0, w);
    let (top_c, anchor_c) = cat.tensions();
    eprintln!(
        "analytic catenary: a = {:.4} m, top {top_c:.2} N, anchor {anchor_c:.2} N",
        cat.a
    );
    for k in [0.0, 104.7] {
        let p = anchored(80, k, Motion::Fixed);
        let eq = statics::solve(&p, 0.0, Some([120.0, -120.0])).unwrap();
        let nodes = eq.nodes(&p);
        let l = 240.0 / 80.0;
        let shape = nodes
            .iter()
            .enumerate()
            .map(|(i, [x, z])| {
                let [cx, cz] = cat.at(i as f64 * l);
                (x - cx).hypot(z - cz)
            })
            .fold(0.0f64, f64::max);
        let top = eq.tensions.top_tension();
        let anchor = eq.anchor_tension().unwrap();
        eprintln!(
            "n = 80, k = {k}: shape within {shape:.4} m ({:.4} % of L) of the catenary at equal \
             arc length; top {top:.3} N ({:+.4} % vs 3898.5), anchor {anchor:.3} N ({:+.4} % vs \
             1374.5); analytic {:+.4} % / {:+.4} %; residual {:.1e}, {} iterations, {} steps",
            100.0 * shape / 240.0,
            100.0 * (top / 3898.5 - 1.0),
            100.0 * (anchor / 1374.5 - 1.0),
            100.0 * (top / top_c - 1.0),
            100.0 * (anchor / anchor_c - 1.0),
            eq.residual,
            eq.iterations,
            eq.continuation_steps
        );
        assert!(shape <= 0.002 * 240.0, "{shape} m");
        assert!((top / 3898.0 - 1.0).abs() <= 0.01, "top {top}");
        assert!((anchor / 1374.0 - 1.0).abs() <= 0.01, "anchor {anchor}");
        assert!(eq.residual <= 1e-11 && eq.stable);
        assert!(eq.position_residual <= 1e-9, "{}", eq.position_residual);
        assert_eq!(nodes[0], [0.0, 0.0], "the platform is held at y = 0");
        // The end node is at the anchor; its force pulls the anchor toward the line.
        let [xn, zn] = nodes[80];
        assert!((xn - 120.0).abs() <= 1e-9 && (zn + 120.0).abs() <= 1e-9);
        // Force balance of the whole line: hang-off + anchor reactions + weight = 0.
        let [hx, hz] = eq.tensions.hang_off();
        let [ax, az] = eq.anchor_force.unwrap();
        let weight = 80.0 * p.links[0].wet_mass * 9.81;
        assert!((hx + ax).abs() <= 1e-9 * weight, "{hx} {ax}");
        assert!(
            (hz + az + weight).abs() <= 1e-9 * weight,
            "{hz} {az} {weight}"
        );
    }
}

/// `K q + G(q) − Jᵀλ` evaluated through a model's own `stiffness` and
/// `gravity`, not the solver's: the largest entry relative to `F l_i`, `F`
/// the cable's whole wet weight plus the anchor force.
fn independent_residual(p: &CableParams, eq: &Equilibrium) -> f64 {
    let model = DynamicCable::new(p).unwrap();
    let d = model.dof();
    let mut k = vec![0.0; d * d];
    let mut g = vec![0.0; d];
    model.stiffness(&mut k);
    model.gravity(&eq.q, &mut g);
    // λ, the anchor's reaction on the cable in (X, D).
    let lam = eq.anchor_force.map_or([0.0, 0.0], |[x, z]| [-x, z]);
    let weight: f64 = p.links.iter().map(|l| l.wet_mass.abs()).sum::<f64>() * p.gravity;
    let force = weight + lam[0].hypot(lam[1]);
    let mut worst = 0.0f64;
    for i in 0..d {
        if i == 0 && !eq.platform_free {
            continue;
        }
        let kq: f64 = (0..d).map(|j| k[i * d + j] * eq.q[j]).sum();
        let jt = if i == 0 {
            lam[1]
        } else {
            let (s, c) = eq.q[i].sin_cos();
            let l = p.links[i - 1].length;
            lam[0] * l * c - lam[1] * l * s
        };
        let scale = if i == 0 {
            force
        } else {
            force * p.links[i - 1].length
        };
        worst = worst.max((kq + g[i] - jt).abs() / scale);
    }
    worst
}

#[test]
fn the_paper_fixed_equilibrium_balances_the_models_own_forces() {
    // The paper's fixed end as it is: joint springs, a heaving platform.
    let s = Scenario::preset("paper-fixed").unwrap();
    let p = s.params().unwrap();
    let eq = s.equilibrium().unwrap();
    let r = independent_residual(&p, &eq);
    let lam_d = eq.anchor_force.unwrap()[1];
    eprintln!(
        "paper-fixed static: y = {:.6} m, top {:.3} N, anchor {:.3} N, residual {:.1e} \
         (solver), {r:.1e} (through DynamicCable's K and G), {} iterations",
        eq.q[0],
        eq.tensions.top_tension(),
        eq.anchor_tension().unwrap(),
        eq.residual,
        eq.iterations
    );
    assert!(eq.platform_free && eq.stable);
    assert!(r <= 1e-10, "{r:e}");
    // k_m y = λ_D: the anchor holds up part of the line, so the platform rises.
    assert!((1200.0 * eq.q[0] - lam_d).abs() <= 1e-9 * lam_d.abs());
    assert!(eq.q[0] < 0.0);
    let nodes = eq.nodes(&p);
    let [xn, zn] = nodes[80];
    assert!((xn - 120.0).abs() <= 1e-9 && (zn + 120.0).abs() <= 1e-9);

    // A lazy-wave riser: a buoyant section in the middle of an anchored line.
    let p = CableBuilder::new(End::Fixed)
        .segment(Segment {
            length: 100.0,
            links: 40,
            ..Segment::paper(40)
        })
        .segment(Segment {
            length: 60.0,
            links: 24,
            radius: 0.05,
            density: 400.0,
            ..Segment::paper(24)
        })
        .segment(Segment {
            length: 100.0,
            links: 40,
            ..Segment::paper(40)
        })
        .terminal(Terminal {
            mass: ANCHOR_MASS,
            wet_mass: 0.0,
            ..Terminal::default()
        })
        .build()
        .unwrap();
    let eq = statics::solve(&p, 0.0, Some([150.0, -140.0])).unwrap();
    let r = independent_residual(&p, &eq);
    let z: Vec<f64> = eq.nodes(&p).iter().map(|n| n[1]).collect();
    let hump = z[40..=64].iter().copied().fold(f64::MIN, f64::max);
    let sag = z[20..=40].iter().copied().fold(f64::MAX, f64::min);
    eprintln!(
        "lazy wave: sag to z = {sag:.2} m, hump at z = {hump:.2} m, top {:.1} N, anchor {:.1} N, \
         residual {:.1e} / {r:.1e}, {} iterations, {} continuation steps, stable {}",
        eq.tensions.top_tension(),
        eq.anchor_tension().unwrap(),
        eq.residual,
        eq.iterations,
        eq.continuation_steps,
        eq.stable
    );
    assert!(r <= 1e-10 && eq.stable, "{r:e}");
    assert!(hump > sag + 5.0, "the buoyant section lifts a hump");
}

#[test]
fn a_free_end_hangs_straight_down() {
    for motion in [Motion::Heave, Motion::Fixed] {
        let mut p = CableParams::paper(60, End::Free);
        let want_y = if motion == Motion::Fixed { 0.5 } else { 0.0 };
        p.platform.motion = motion;
        let eq = statics::solve(&p, 0.5, None).unwrap();
        assert_eq!(eq.q[0], want_y);
        assert!(eq.q[1..].iter().all(|&t| t == 0.0));
        assert_eq!(eq.residual, 0.0);
        assert!(eq.stable && eq.anchor.is_none());
    }
}

#[test]
fn an_unreachable_anchor_is_an_error_not_a_shape() {
    // Held platform: 250 m away with 240 m of cable.
    let p = anchored(20, 104.7, Motion::Fixed);
    let err = statics::solve(&p, 0.0, Some([200.0, -150.0])).unwrap_err();
    eprintln!("{err}");
    assert!(matches!(err, StaticsError::Unreachable { .. }), "{err:?}");
    assert!(err.to_string().contains("only 240"), "{err}");
    // Exactly as far as the cable is long: taut, no equilibrium either (the
    // fixed end laid out horizontally).
    let mut s = Scenario::preset("paper-fixed").unwrap();
    s.cable.links = 20;
    s.platform.motion = cable_scenario::PlatformMotion::Fixed;
    s.initial.shape = Shape::Horizontal;
    assert!(matches!(
        s.equilibrium(),
        Err(StaticsError::Unreachable { .. })
    ));
    // A heaving platform is pulled down to any depth, but not sideways.
    let p = anchored(20, 104.7, Motion::Heave);
    let err = statics::solve(&p, 0.0, Some([245.0, -10.0])).unwrap_err();
    assert!(err.to_string().contains("horizontally"), "{err}");
    // One rigid link reaches only as far as it is long.
    let p = anchored(1, 104.7, Motion::Fixed);
    let err = statics::solve(&p, 0.0, Some([100.0, -100.0])).unwrap_err();
    assert!(matches!(err, StaticsError::TooNear { .. }), "{err:?}");
    // A fixed end needs an anchor.
    let p = anchored(20, 104.7, Motion::Heave);
    assert_eq!(
        statics::solve(&p, 0.0, None).unwrap_err(),
        StaticsError::NoAnchor
    );
}

#[test]
fn an_anchor_straight_below_gives_a_stable_u() {
    // 100 m straight below with 240 m of cable: the spring-free start has a
    // slack bottom and fails; the taut start, moving the anchor into place
    // while the springs come on, finds the U the springs hold. Every step is
    // checked for stability, so no unstable branch is handed back.
    for x in [0.0, 1.0, 5.0] {
        let p = anchored(40, 104.7, Motion::Fixed);
        let eq = statics::solve(&p, 0.0, Some([x, -100.0])).unwrap();
        let r = independent_residual(&p, &eq);
        let deepest = eq.nodes(&p).iter().map(|n| n[1]).fold(f64::MAX, f64::min);
        eprintln!(
            "anchor {x} m out, 100 m down: top {:.1} N, anchor {:.1} N, deepest z = {deepest:.2} m, \
             residual {:.1e} / {r:.1e}, {} iterations, {} continuation steps",
            eq.tensions.top_tension(),
            eq.anchor_tension().unwrap(),
            eq.residual,
            eq.iterations,
            eq.continuation_steps
        );
        assert!(eq.stable && eq.residual <= 1e-11 && r <= 1e-10);
        assert!(deepest < -150.0, "the U hangs below the anchor");
    }
}

#[test]
fn a_solve_that_stops_short_reports_its_residual() {
    // Too few iterations to converge: an error with the residual reached,
    // never a shape.
    let p = anchored(80, 104.7, Motion::Fixed);
    let options = Options {
        max_iterations: 1,
        ..Options::default()
    };
    let err = statics::solve_with(&p, 0.0, Some([120.0, -120.0]), &options).unwrap_err();
    eprintln!("{err}");
    let StaticsError::NotConverged {
        residual,
        tolerance,
        ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert!(residual > tolerance && residual.is_finite());
    assert!(err.to_string().contains("did not converge"));
}

/// Runs `s` on `model` and returns the last frame's `q` and kinetic energy.
fn last_frame<M: CableModel>(model: &M, s: &Scenario) -> (Vec<f64>, f64) {
    let mut last = (Vec::new(), 0.0);
    let (q0, qd0) = s.initial_state().unwrap();
    simulate::run(model, &s.integrator(), s.schedule(), &q0, &qd0, |f| {
        last = (f.q.to_vec(), f.energy.kinetic);
        Ok::<(), Infallible>(())
    })
    .unwrap();
    last
}

fn node_distance(p: &CableParams, a: &[f64], b: &[f64]) -> f64 {
    let n = p.n();
    let (mut na, mut nb) = (vec![[0.0; 2]; n + 1], vec![[0.0; 2]; n + 1]);
    cable_runtime::node_positions(p, a, &mut na);
    cable_runtime::node_positions(p, b, &mut nb);
    na.iter()
        .zip(&nb)
        .map(|(u, v)| (u[0] - v[0]).hypot(u[1] - v[1]))
        .fold(0.0, f64::max)
}

#[test]
fn damped_dynamics_settle_onto_the_static_shape() {
    // The fixed end released from docs/model.md's L (n = 20), heavy anchor mass
    // and all. The paper's dampers barely touch the line's slow modes (modal
    // damping ~0.5 %), so the joints get c = 5e4 N m s/rad (modal damping
    // 16 % to 240 % in the lowest five) and the platform c_m = 6000 N s/m.
    let mut s = Scenario::preset("paper-fixed").unwrap();
    s.cable.links = 20;
    s.joints.damping = 5e4;
    s.joints.hang_off_damping = 5e4;
    s.platform.damping = 6000.0;
    s.simulation.duration = 240.0;
    s.simulation.frame_dt = 10.0;
    s.simulation.rtol = 1e-8;
    s.simulation.atol = 1e-8;
    let p = s.params().unwrap();
    let model = DynamicCable::new(&p).unwrap();
    let eq = s.equilibrium().unwrap();
    let (q, kinetic) = last_frame(&model, &s);
    let mut nodes = vec![[0.0; 2]; 21];
    cable_runtime::node_positions(&p, &q, &mut nodes);
    // The heavy-mass anchor is not quite fixed: it creeps under the line's
    // pull by ½ (T/m_c) t², the model's own error, not the solver's.
    let crept = (nodes[20][0] - 120.0).hypot(nodes[20][1] + 120.0);
    let creep = 0.5 * eq.anchor_tension().unwrap() / ANCHOR_MASS * 240.0f64.powi(2);
    let here = statics::solve(&p, 0.0, Some(nodes[20])).unwrap();
    let settled = node_distance(&p, &q, &here.q);
    let nominal = node_distance(&p, &q, &eq.q);
    let t = cable_runtime::physics::tension::of_state(&model, 240.0, &q, &[0.0; 21]);
    let top = t.top_tension() / here.tensions.top_tension() - 1.0;
    let anchor = t.end_tension() / here.anchor_tension().unwrap() - 1.0;
    eprintln!(
        "after 240 s: nodes within {settled:.2e} m of the static shape for where the anchor \
         mass is, {nominal:.2e} m of the nominal one; anchor mass crept {crept:.3e} m \
         (½ T t²/m_c = {creep:.3e} m); y {:.6} vs {:.6} m; kinetic {kinetic:.1} J (the \
         creeping anchor's ½ m_c v² = {:.1} J); tensions at rest in this shape vs static: \
         top {top:+.1e}, anchor {anchor:+.1e}",
        q[0],
        here.q[0],
        0.5 * ANCHOR_MASS * (2.0 * creep / 240.0).powi(2)
    );
    assert!(settled <= 1e-3, "{settled} m");
    // (The release from the L pushes it a little further early on.)
    assert!((crept - creep).abs() <= 0.1 * creep, "{crept} vs {creep}");
    assert!(nominal <= crept + 1e-3, "{nominal} m");
    assert!(top.abs() <= 1e-3 && anchor.abs() <= 1e-3, "{top} {anchor}");
}

#[test]
fn a_run_from_the_static_shape_stays_there() {
    // The paper's fixed end (generated Cable80) started from its static
    // equilibrium: 2 s later nothing has moved but the creeping anchor mass.
    let mut s = Scenario::preset("paper-fixed").unwrap();
    s.initial.shape = Shape::Static;
    s.initial.anchor = Some([120.0, -120.0]);
    s.validate().unwrap();
    s.simulation.duration = 2.0;
    s.simulation.frame_dt = 0.5;
    let p = s.params().unwrap();
    let model = cable_runtime::generated::Cable80::new(&p).unwrap();
    let (q0, qd0) = s.initial_state().unwrap();
    assert!(qd0.iter().all(|&v| v == 0.0));
    assert_eq!(q0, s.equilibrium().unwrap().q);
    let (q, kinetic) = last_frame(&model, &s);
    let moved = node_distance(&p, &q, &q0);
    eprintln!(
        "2 s from the static shape (n = 80): nodes moved {moved:.2e} m, kinetic {kinetic:.2e} J"
    );
    assert!(moved <= 1e-4, "{moved} m");
    // The scenario records it as static, and a bad anchor is named.
    let text = s.to_toml();
    assert!(text.contains("shape = \"static\"") && text.contains("anchor = [120.0, -120.0]"));
    let mut bad = s.clone();
    bad.initial.anchor = None;
    assert_eq!(bad.validate().unwrap_err()[0].field, "initial.anchor");
    let mut bad = s.clone();
    bad.initial.shape = Shape::L;
    assert_eq!(bad.validate().unwrap_err()[0].field, "initial.anchor");
    let mut far = s.clone();
    far.initial.anchor = Some([300.0, -120.0]);
    assert!(matches!(
        far.initial_state(),
        Err(StaticsError::Unreachable { .. })
    ));
}

/// `mooring-seabed`'s line near slack: the anchor 0.5–1 m beyond the 140 m
/// that would leave its 240 m hanging straight down onto the bed 100 m
/// below, on a flat bed and on beds rising and falling 0.05 toward the
/// anchor. Each had failed (the continuations lost the stable branch, and
/// the laid start was refused for a grounded part pushing on its anchor);
/// each is now laid on the bed and relaxed with the anchor held. Along the
/// frictionless grounded part the axial force grows with height as in the
/// water, `dT = w dz`, so the anchor is pulled by the touchdown's tension
/// plus the climb's weight, or pushed where the bed runs down to it. In a
/// 1 m/s current along the line (Morison drag) it is relaxed into the whole
/// current from there (the continuation in its speed had stalled at 42 %),
/// and the grounded part's axial force falls toward the anchor by the
/// tangential drag on it. And the answer is where the dynamic model, bed
/// and all, rests: 1 s from it (platform forcing off) no node moves by
/// 1e-6 m, ten times the run's tolerance in metres (its node accuracy,
/// BENCHMARKS.md). That run of the 100-link case had never left t = 0: a
/// node resting a hair above the bed, see `integrate::switches`.
#[test]
fn a_mooring_near_slack_is_solved_on_flat_and_sloped_beds() {
    for (links, x, slope, current) in [
        (60, 140.5, 0.0, 0.0),
        (60, 141.0, -0.05, 0.0),
        (100, 140.5, 0.05, 0.0),
        (60, 141.0, 0.0, 1.0),
    ] {
        let mut s = Scenario::preset("mooring-seabed").unwrap();
        s.cable.links = links;
        s.platform.forcing = cable_scenario::ForcingSpec::None {};
        if current != 0.0 {
            s.drag = cable_scenario::Drag::of(cable_scenario::DragModel::Morison);
            s.water.current = current;
        }
        let bed = s.seabed.as_mut().unwrap();
        bed.slope = [slope, 0.0];
        let za = -bed.depth + slope * x;
        s.initial.shape = Shape::Static;
        s.initial.angles.clear();
        s.initial.anchor = Some([x, za]);
        s.simulation.duration = 1.0;
        s.simulation.frame_dt = 0.5;
        s.validate().unwrap();
        let p = s.params().unwrap();
        let eq = s.equilibrium().unwrap();
        assert!(eq.stable);
        assert!(eq.position_residual <= 1e-8, "{}", eq.position_residual);
        let nodes = eq.nodes(&p);
        let elevation = |x: f64| -100.0 + slope * x;
        let touchdown = nodes
            .iter()
            .position(|node| node[1] < elevation(node[0]))
            .expect("a touchdown");
        // Well past the touchdown's bend, to the anchor's link.
        let (k1, k2) = (touchdown + 6, links);
        let w: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity / p.length();
        let climb = w * (nodes[k2 - 1][1] - nodes[k1 - 1][1]);
        let gained = eq.tensions.axial(&eq.q, k2) - eq.tensions.axial(&eq.q, k1);
        let anchor = eq.tensions.axial(&eq.q, k2);
        eprintln!(
            "near slack, {links} links, X = {x} m, slope {slope}: touchdown at node {touchdown}, \
             anchor axial {anchor:.3} N; along the bed the axial force gains {gained:.4} N \
             against w Δz = {climb:.4} N"
        );
        eprintln!(
            "  in a current of {current} m/s: {} iterations",
            eq.iterations
        );
        if current != 0.0 {
            // On the flat bed the current along the line drags the grounded
            // part toward the anchor by its tangential drag alone,
            // `½ ρ_w C_dt π d U²` per metre (MODEL3D.md).
            let cable_scenario::Drag::Morison { tangential, .. } = s.drag else {
                unreachable!()
            };
            let per_metre = 0.5
                * s.water.density
                * tangential
                * std::f64::consts::PI
                * 2.0
                * s.cable.radius
                * current
                * current.abs();
            let dragged = -per_metre
                * p.links[k1 - 1..k2 - 1]
                    .iter()
                    .map(|k| k.length)
                    .sum::<f64>();
            eprintln!("  against the tangential drag's {dragged:.4} N");
            assert!(
                (gained - dragged).abs() <= 0.01 * dragged.abs(),
                "{gained} vs {dragged}"
            );
        } else if (gained - climb).abs() > 0.01 * climb.abs().max(w) {
            panic!("{gained} vs {climb}");
        } else if slope < 0.0 {
            assert!(
                anchor < 0.0,
                "a grounded part running downhill pushes: {anchor}"
            );
        } else {
            assert!(anchor > 0.0, "{anchor}");
        }
        let model = DynamicCable::new(&p).unwrap();
        let (q, _) = last_frame(&model, &s);
        let moved = node_distance(&p, &q, &eq.q);
        eprintln!("  1 s from the static shape: nodes moved {moved:.2e} m");
        assert!(moved <= 1e-6, "{moved} m");
    }
}
