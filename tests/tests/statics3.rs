//! Static equilibria in space (docs/model3d.md, "Statics in space"): an
//! anchored line in a current that crosses its plane, or on a seabed that
//! slopes across it. Each is checked against what does not depend on the
//! solver: the 3D dynamic model, started there, stays at rest; the whole
//! line's loads balance; a problem turned about `z` gives the turned answer;
//! and a current turned right round, which the continuation reaches through
//! states out of the plane, gives the planar solve's answer.

use cable_runtime::analysis::statics::Options;
use cable_runtime::analysis::statics3;
use cable_runtime::space::{self, DynamicCable3, SpatialCable};
use cable_scenario::{Drag, DragModel, ForcingSpec, Scenario, Shape};

/// `mooring-seabed-3d`'s line, platform held at its prescribed start,
/// anchored from the static shape `x` out along its heading (0°) on the
/// flat bed 100 m down, with `links` links and no sea.
fn mooring(links: usize, x: f64) -> Scenario {
    let mut s = Scenario::preset("mooring-seabed-3d").unwrap();
    s.cable.links = links;
    s.platform.heave = None;
    s.platform.sway = None;
    s.platform.surge = None;
    s.platform.motion = cable_scenario::PlatformMotion::Fixed;
    s.platform.forcing = ForcingSpec::None {};
    s.initial.shape = Shape::Static;
    s.initial.angles.clear();
    s.initial.anchor = Some([x, -100.0]);
    s.simulation.duration = 1.0;
    s.simulation.frame_dt = 0.5;
    s
}

/// In a current of `speed` m/s at `heading` degrees, Morison drag.
fn in_current(s: &mut Scenario, speed: f64, heading: f64) {
    s.drag = Drag::of(DragModel::Morison);
    s.water.current = speed;
    s.water.current_heading = heading;
    s.initial.heading = Some(s.initial.heading.unwrap_or(0.0));
}

/// The 3D dynamic model's node accelerations at the scenario's start, at
/// rest: the largest, m/s². At an equilibrium only the fixed end's 8e8 kg
/// anchor body moves, pulled by the line at `|F_a| / m_c`, and the links
/// follow it.
fn largest_acceleration(s: &Scenario) -> f64 {
    let p = s.params().unwrap();
    let model = DynamicCable3::new(&p).unwrap();
    let (q0, qd0) = s.initial_state_3d().unwrap();
    assert!(qd0.iter().all(|&v| v == 0.0));
    let mut qdd = vec![0.0; model.coordinates()];
    model.accelerations(0.0, &q0, &qd0, &mut qdd);
    let mut node = [qdd[0], qdd[1], qdd[2]];
    let mut largest = node.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, link) in p.links.iter().enumerate() {
        for c in 0..3 {
            node[c] += link.length * qdd[3 * (i + 1) + c];
        }
        largest = largest.max(node.iter().map(|v| v * v).sum::<f64>().sqrt());
    }
    largest
}

/// The sum of every load on the line at rest with the hang-off's and the
/// anchor's forces: zero for an equilibrium. Returned as the largest
/// component over the cable's wet weight.
fn imbalance(s: &Scenario, eq: &cable_runtime::analysis::statics3::Equilibrium3) -> f64 {
    let p = s.params().unwrap();
    let n = p.n();
    let nodes = eq.nodes(&p);
    let k = cable_runtime::space::Coefficients3::new(&p);
    let mut sum = [0.0; 3];
    for j in 0..n {
        let e: [f64; 3] = std::array::from_fn(|c| nodes[j + 1][c] - nodes[j][c]);
        let l = k.l[j];
        let e = e.map(|v| v / l);
        let zc = 0.5 * (nodes[j][2] + nodes[j + 1][2]);
        sum[2] -= k.weight[j];
        let w = k.current_at(zc).map(|v| -v);
        let wt_mag: f64 = (0..3).map(|c| w[c] * e[c]).sum();
        let wt = e.map(|v| v * wt_mag);
        let wn: [f64; 3] = std::array::from_fn(|c| w[c] - wt[c]);
        let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (an, at) = (norm(wn), norm(wt));
        for c in 0..3 {
            sum[c] -= k.normal_drag[j] * an * wn[c] + k.tangential_drag[j] * at * wt[c];
        }
    }
    if let Some(bed) = &p.seabed {
        for (node, &area) in nodes[1..].iter().zip(&k.node_area) {
            let f = bed.contact(*node, [0.0; 3], area, [0.0; 3]).force;
            (0..3).for_each(|c| sum[c] += f[c]);
        }
    }
    // The hang-off pulls the line with −(the line's pull on it); the anchor
    // holds the end with −(the force on the anchor).
    let top = eq.hang_off_force();
    let anchor = eq.anchor_force.unwrap();
    (0..3)
        .map(|c| (sum[c] - top[c] - anchor[c]).abs())
        .fold(0.0, f64::max)
        / k.total_weight
}

#[test]
fn a_mooring_in_a_cross_current_is_at_rest_and_balanced() {
    // The last near slack: on the frictionless bed the current sweeps the
    // grounded part some 50 m downstream, and Newton's full steps there once
    // landed on a far root (nodes 36 m in the bed), now refused.
    for (speed, heading, links, x) in [
        (0.5, 90.0, 40, 200.0),
        (1.0, 60.0, 40, 200.0),
        (0.7, 135.0, 30, 200.0),
        (1.0, 90.0, 30, 150.0),
    ] {
        let mut s = mooring(links, x);
        in_current(&mut s, speed, heading);
        s.validate().unwrap();
        assert!(s.static_leaves_plane());
        let eq = s.equilibrium_3d().unwrap();
        let p = s.params().unwrap();
        let nodes = eq.nodes(&p);
        let sideways = nodes.iter().map(|n| n[1]).fold(f64::NEG_INFINITY, f64::max);
        let balance = imbalance(&s, &eq);
        let accel = largest_acceleration(&s);
        let drift = eq.anchor_tension().unwrap() / cable_runtime::model::params::ANCHOR_MASS;
        eprintln!(
            "{speed} m/s at {heading}°, {links} links, {x} m out: top tension {:.3} N, anchor {:.3} N, \
             bowed {sideways:.3} m downstream, residual {:.1e}, {} iterations, {} steps; \
             imbalance {balance:.1e} of the weight; nodes accelerate at {accel:.1e} m/s² (the anchor body {drift:.1e})",
            eq.top_tension(),
            eq.anchor_tension().unwrap(),
            eq.residual,
            eq.iterations,
            eq.continuation_steps,
        );
        assert!(eq.stable);
        assert!(eq.position_residual <= 1e-8, "{}", eq.position_residual);
        // The current pushes the line downstream, out of its plane (+y).
        assert!(sideways > 1.0, "{sideways}");
        assert!(balance <= 1e-9, "{balance}");
        // A force left over of 1e-3 N on a node of ~10 kg would be 1e-4 m/s².
        assert!(accel <= 3.0 * drift + 1e-6, "{accel} m/s²");
    }
}

/// The largest node distance between two 3D states.
fn node_distance(p: &cable_runtime::CableParams, a: &[f64], b: &[f64]) -> f64 {
    let n = p.n();
    let (mut na, mut nb) = (vec![[0.0; 3]; n + 1], vec![[0.0; 3]; n + 1]);
    space::node_positions(p, a, &mut na);
    space::node_positions(p, b, &mut nb);
    na.iter()
        .zip(&nb)
        .map(|(u, v)| (0..3).map(|k| (u[k] - v[k]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
}

/// From a cross-current or cross-slope equilibrium, the continuation turned
/// back to a problem in the plane passes through states out of it and must
/// land on the planar solver's answer, which the closed-form catenary
/// checks (tests/statics.rs).
#[test]
fn solved_back_into_the_plane_it_lands_on_the_planar_answer() {
    let mut cross = mooring(40, 200.0);
    in_current(&mut cross, 0.8, 70.0);
    let mut planar = mooring(40, 200.0);
    in_current(&mut planar, 0.8, 0.0);
    let mut sloped = mooring(40, 200.0);
    sloped.seabed.as_mut().unwrap().slope = [0.0, 0.04];
    for (name, from, to, away_at_least) in [
        ("current", &cross, &planar, 10.0),
        ("slope", &sloped, &mooring(40, 200.0), 0.3),
    ] {
        let away = from.equilibrium_3d().unwrap();
        let (start, target) = (from.params().unwrap(), to.params().unwrap());
        let back = statics3::solve(
            &start,
            &target,
            &away.q,
            from.anchor_3d(),
            away.anchor_force.unwrap().map(|f| -f),
            false,
            &Options::default(),
        )
        .unwrap();
        let (q, _) = to.initial_state_3d().unwrap();
        let off = node_distance(&target, &back.q, &q);
        let out = node_distance(&target, &away.q, &q);
        eprintln!(
            "{name}: {out:.3} m out of the plane, back within {off:.1e} m of the planar \
             solve, {} iterations, {} steps",
            back.iterations, back.continuation_steps
        );
        assert!(out > away_at_least, "{out}");
        assert!(back.stable);
        assert!(off <= 1e-8, "{off} m");
    }
}

/// A line on a seabed sloping across its plane: the frictionless bed lets
/// the grounded part slide downhill (−y) until the tension's turn holds it.
/// At rest in the dynamic model, its loads balanced, and the same problem
/// turned by 40° gives the turned answer.
#[test]
fn a_mooring_on_a_bed_sloping_across_it_slides_downhill_and_turns_with_it() {
    let mut s = mooring(40, 200.0);
    s.seabed.as_mut().unwrap().slope = [0.0, 0.05];
    s.validate().unwrap();
    assert!(s.static_leaves_plane());
    let eq = s.equilibrium_3d().unwrap();
    let p = s.params().unwrap();
    let nodes = eq.nodes(&p);
    let downhill = nodes.iter().map(|n| n[1]).fold(f64::INFINITY, f64::min);
    let accel = largest_acceleration(&s);
    let drift = eq.anchor_tension().unwrap() / cable_runtime::model::params::ANCHOR_MASS;
    let balance = imbalance(&s, &eq);
    eprintln!(
        "slope 0.05 across: top {:.3} N, anchor {:.3} N, the grounded part {downhill:.3} m \
         downhill, {} iterations, {} steps; imbalance {balance:.1e}; accelerations {accel:.1e} \
         (anchor body {drift:.1e})",
        eq.top_tension(),
        eq.anchor_tension().unwrap(),
        eq.iterations,
        eq.continuation_steps
    );
    assert!(eq.stable);
    // A string under the bed's ~2.3 kN pull, loaded across by the slope's
    // share of the weight (1 N/m over 64 m), bows by q L²/8H ≈ 0.23 m; the
    // suspended part gives way too.
    assert!(downhill < -0.3, "{downhill}");
    assert!(balance <= 1e-9, "{balance}");
    assert!(accel <= 3.0 * drift + 1e-6, "{accel}");
    // Turned: the shape's heading and the gradient by 40°.
    let a = 40f64.to_radians();
    let (sn, cs) = a.sin_cos();
    let mut turned = s.clone();
    turned.initial.heading = Some(40.0);
    turned.seabed.as_mut().unwrap().slope = [-0.05 * sn, 0.05 * cs];
    let te = turned.equilibrium_3d().unwrap();
    let tn = te.nodes(&turned.params().unwrap());
    let worst = nodes
        .iter()
        .zip(&tn)
        .map(|(u, v)| {
            let r = [cs * u[0] - sn * u[1], sn * u[0] + cs * u[1], u[2]];
            (0..3).map(|k| (r[k] - v[k]).powi(2)).sum::<f64>().sqrt()
        })
        .fold(0.0, f64::max);
    eprintln!("  turned by 40°: within {worst:.1e} m of the turned shape");
    assert!(worst <= 1e-8, "{worst}");
}

/// The coupling stepper of a mooring in a cross current starts from the
/// shape solved in space, its force at rest is the static fairlead force,
/// and its stiffness, solved in space at each difference, tends to the
/// planar one (checked against the catenary in tests/coupling.rs) as the
/// current fades, and turns with the scenario.
#[test]
fn a_cross_current_mooring_s_stiffness_is_solved_in_space() {
    let stiffness = |speed: f64, turn: f64| {
        let mut s = mooring(20, 200.0);
        in_current(&mut s, speed, 90.0 + turn);
        s.initial.heading = Some(turn);
        let c = s.coupled().unwrap();
        let p = s.params().unwrap();
        let top = c.nodes()[0];
        let f = cable_runtime::coupling::static_fairlead_force_3d(&p, top, s.anchor_3d()).unwrap();
        let at_rest = c.force();
        let off = (0..3)
            .map(|k| (f[k] - at_rest[k]).abs())
            .fold(0.0, f64::max);
        assert!(off <= 1e-6 * f[2].abs(), "{f:?} against {at_rest:?}");
        c.stiffness().unwrap()
    };
    let still = {
        let mut s = mooring(20, 200.0);
        s.initial.heading = Some(0.0);
        s.coupled().unwrap().stiffness().unwrap()
    };
    let faint = stiffness(1e-3, 0.0);
    let worst = (0..9)
        .map(|i| (faint[i] - still[i]).abs())
        .fold(0.0, f64::max);
    let scale = still.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!("still water K = {still:.3?}\n1 mm/s across: within {worst:.2e} N/m of it");
    // The differences' noise: the solves' 1e-11 residual over a 1 cm step,
    // ~1e-3 N/m on stiffnesses of up to 1e3 N/m.
    assert!(worst <= 1e-5 * scale, "{faint:?} against {still:?}");
    let k = stiffness(0.8, 0.0);
    let kt = stiffness(0.8, 30.0);
    let (sn, cs) = 30f64.to_radians().sin_cos();
    let r = [[cs, -sn, 0.0], [sn, cs, 0.0], [0.0, 0.0, 1.0]];
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let turned: f64 = (0..3)
                .flat_map(|a| (0..3).map(move |b| (a, b)))
                .map(|(a, b)| r[i][a] * k[a * 3 + b] * r[j][b])
                .sum();
            worst = worst.max((turned - kt[i * 3 + j]).abs());
        }
    }
    eprintln!("0.8 m/s across: K = {k:.3?}; turned by 30°, within {worst:.2e} N/m");
    assert!(k.iter().all(|v| v.is_finite()));
    assert!(worst <= 1e-5 * scale, "{kt:?}");
    // The current across changes the line's sideways stiffness (13.1
    // against 11.5 N/m: it pulls it taut) and couples the axes.
    assert!((k[4] - still[4]).abs() > 1e-3 * still[4].abs(), "{k:?}");
    assert!(k[1].abs() > 1e-3 * scale, "{k:?}");
}
