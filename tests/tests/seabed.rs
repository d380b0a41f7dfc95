//! The seabed in the 3D model (docs/model3d.md, "Seabed"): contact energy
//! and dissipation balance, and Coulomb friction against its closed form.

use cable_runtime::End;
use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{Motion, Path, Seabed, Track};
use cable_runtime::simulate::Schedule;
use cable_runtime::space::{self, DynamicCable3, SpatialCable, tension};
use cable_tests::steel_line;

/// Dropped from a slant onto a flat bed with friction off and the contact
/// undamped (the contact damping's force jumps at touchdown, which an
/// adaptive explicit integrator at tight tolerance cannot step across; see
/// the session notes): kinetic + potential (the contact springs' energy
/// included) stays constant.
#[test]
fn contact_keeps_the_energy_balance() {
    let mut p = steel_line(10, 40.0);
    for k in &mut p.links {
        k.drag = 0.0;
        k.damping = 0.0;
    }
    p.platform.damping = 0.0;
    p.platform.motion = Motion::Fixed;
    p.seabed = Some(Seabed {
        depth: 20.0,
        damping: 0.0,
        ..Seabed::default()
    });
    // Links leaning 60° from the vertical, and a little out of the plane.
    let mut q = vec![0.0; 3];
    for i in 0..10 {
        let a = 0.05 * i as f64;
        let s = 0.75f64.sqrt();
        q.extend([s * a.cos(), s * a.sin(), -0.5]);
    }
    let qd = vec![0.0; q.len()];
    let model = DynamicCable3::new(&p).unwrap();
    let (mut first, mut worst, mut scale, mut touched) = (None, 0.0f64, 0.0f64, 0.0f64);
    space::run(
        &model,
        &Integrator::dop853(1e-11, 1e-11),
        Schedule {
            duration: 20.0,
            frame_dt: 0.05,
        },
        &q,
        &qd,
        |f| -> Result<(), ()> {
            let e = f.energy.total() + f.dissipated;
            let e0 = *first.get_or_insert(e);
            worst = worst.max((e - e0).abs());
            scale = scale.max(f.energy.kinetic).max(f.energy.potential.abs());
            touched = touched.max(-f.nodes.iter().map(|v| v[2]).fold(0.0f64, f64::min) - 19.9);
            Ok(())
        },
    )
    .unwrap();
    eprintln!(
        "balance {:.2e} of {scale:.3e} J; reached {touched:.4} m past 19.9 m",
        worst / scale
    );
    assert!(touched > 0.0, "the line must reach the bed 20 m down");
    assert!(worst <= 1e-7 * scale, "{worst:e} of {scale:e}");
}

/// A line lying on a flat bed through the hang-off, pulled along its own
/// axis by its end at 0.1 m/s: once sliding, the pull is
/// `μ_axial · (wet weight on the bottom) · v/√(v² + v_ε²)` within 1 %
/// (friction across the line is `seabed_runs.rs`'s slope test, the linear
/// regime below `v_ε` is tested on the contact law itself,
/// `cable_runtime::physics::seabed`).
#[test]
fn sliding_friction_is_coulomb_along_and_across() {
    let (n, length, v) = (20, 40.0, 0.1);
    for (axial, mu_axial, mu) in [(true, 0.5, 0.8)] {
        let mut p = steel_line(n, length);
        // A pinned hang-off: its spring against the vertical would press
        // the first link into the bed.
        p.links[0].stiffness = 0.0;
        p.seabed = Some(Seabed {
            depth: 0.0,
            friction: mu,
            friction_axial: mu_axial,
            ..Seabed::default()
        });
        // The hang-off moves along −x (axial) or +y (lateral), the line lies along +x.
        let to = if axial {
            [-10.0, 0.0, 0.0]
        } else {
            [0.0, 10.0, 0.0]
        };
        p.platform.motion = Motion::Path(Path::Track(
            Track::new(vec![0.0, 100.0], vec![[0.0; 3], to]).unwrap(),
        ));
        let mut q = vec![0.0; 3];
        let mut qd = vec![0.0; 3];
        for _ in 0..n {
            q.extend([1.0, 0.0, 0.0]);
            qd.extend([0.0; 3]);
        }
        qd[..3].copy_from_slice(&[to[0] / 100.0, to[1] / 100.0, 0.0]);
        let model = DynamicCable3::new(&p).unwrap();
        let mut pulls = Vec::new();
        space::run(
            &model,
            &Integrator::dopri5(1e-8, 1e-8),
            Schedule {
                duration: 40.0,
                frame_dt: 0.5,
            },
            &q,
            &qd,
            |f| -> Result<(), ()> {
                if f.t >= 30.0 {
                    let t = tension::of_state(&model, f.t, f.q, f.qd);
                    let h = t.hang_off();
                    // The pull, and the weight the hang-off holds up.
                    pulls.push(((h[0] * h[0] + h[1] * h[1]).sqrt(), -h[2]));
                }
                Ok(())
            },
        )
        .unwrap();
        let count = pulls.len() as f64;
        let pull = pulls.iter().map(|p| p.0).sum::<f64>() / count;
        let held = pulls.iter().map(|p| p.1).sum::<f64>() / count;
        let wet: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity;
        let mu_used = if axial { mu_axial } else { mu };
        // The wet weight on the bottom: all but what the hang-off holds.
        let want = mu_used * (wet - held) * v / (v * v + 0.01f64 * 0.01).sqrt();
        eprintln!(
            "{}: pull {pull:.3} N, μ W v/√(v²+v_ε²) = {want:.3} N ({:+.2} %)",
            if axial { "axial" } else { "lateral" },
            100.0 * (pull / want - 1.0)
        );
        assert!((pull / want - 1.0).abs() <= 0.01, "{pull} against {want}");
    }
}

/// The planar model's contact is the 3D model's in the plane: at random
/// planar states with nodes in the bed, above it and sliding on it (friction
/// and contact damping on, a sloped bed), the planar `q̈` mapped into space
/// is the 3D one.
#[test]
fn the_planar_contact_is_the_3d_contact_in_the_plane() {
    use cable_runtime::space::from_planar;
    use cable_runtime::{CableModel, DynamicCable};
    use cable_tests::{Rng, random_params, rel_diff};
    let mut worst = 0.0f64;
    let mut in_contact = 0;
    for n in [2, 5, 9] {
        for case in 0..20u64 {
            let mut p = random_params(n, End::Free, &mut Rng::new(500 + case));
            let mut rng = Rng::new(900 + case);
            let (mut q, qd) = rng.state(n);
            for i in 1..=n {
                let up = if i == 1 { 0.0 } else { q[i - 1] };
                q[i] = up + 0.9 * (q[i] - up).sin().asin();
            }
            // A bed through the middle of the cable's depth range.
            let nodes = {
                let mut out = vec![[0.0; 2]; n + 1];
                cable_runtime::node_positions(&p, &q, &mut out);
                out
            };
            let zs: Vec<f64> = nodes.iter().map(|v| v[1]).collect();
            let (lo, hi) = zs
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(*z), b.max(*z)));
            p.seabed = Some(Seabed {
                depth: -(lo + 0.4 * (hi - lo)),
                slope: [rng.range(-0.2, 0.2), 0.0],
                friction: rng.range(0.0, 1.0),
                friction_axial: rng.range(0.0, 1.0),
                stiffness: 1e4,
                damping: 1e3,
                ..Seabed::default()
            });
            in_contact += zs.iter().filter(|z| **z < lo + 0.4 * (hi - lo)).count();
            let mut planar = vec![0.0; n + 1];
            DynamicCable::new(&p)
                .unwrap()
                .accelerations(0.2, &q, &qd, &mut planar);
            let mut want = vec![0.0; 3 * (n + 1)];
            want[2] = -planar[0];
            for i in 1..=n {
                let (s, c) = q[i].sin_cos();
                let w2 = qd[i] * qd[i];
                want[3 * i] = planar[i] * c - w2 * s;
                want[3 * i + 2] = planar[i] * s + w2 * c;
            }
            let (q3, qd3) = from_planar(&q, &qd);
            let mut got = vec![0.0; 3 * (n + 1)];
            DynamicCable3::new(&p)
                .unwrap()
                .accelerations(0.2, &q3, &qd3, &mut got);
            let d = rel_diff(&got, &want);
            assert!(d <= 1e-10, "n = {n}, case {case}: {d:e}");
            worst = worst.max(d);
        }
    }
    eprintln!("planar against 3D with contact: {worst:.1e} ({in_contact} nodes in the bed)");
    assert!(in_contact > 50);
}

/// The planar model keeps the energy with contact too.
#[test]
fn the_planar_contact_keeps_the_energy_balance() {
    use cable_runtime::simulate;
    use cable_runtime::{CableModel, DynamicCable};
    let mut p = steel_line(10, 40.0);
    for k in &mut p.links {
        k.drag = 0.0;
        k.damping = 0.0;
    }
    p.platform.damping = 0.0;
    p.seabed = Some(Seabed {
        depth: 20.0,
        damping: 0.0,
        ..Seabed::default()
    });
    let q: Vec<f64> = std::iter::once(0.0).chain((0..10).map(|_| 1.0)).collect();
    let qd = vec![0.0; 11];
    let model = DynamicCable::new(&p).unwrap();
    let (mut first, mut worst, mut scale, mut deepest) = (None, 0.0f64, 0.0f64, 0.0f64);
    simulate::run(
        &model,
        &Integrator::dop853(1e-11, 1e-11),
        Schedule {
            duration: 20.0,
            frame_dt: 0.05,
        },
        &q,
        &qd,
        |f| -> Result<(), ()> {
            let e = f.energy.total() + f.dissipated;
            let e0 = *first.get_or_insert(e);
            worst = worst.max((e - e0).abs());
            scale = scale.max(f.energy.kinetic).max(f.energy.potential.abs());
            deepest = deepest.min(f.nodes.iter().map(|v| v[1]).fold(0.0f64, f64::min));
            Ok(())
        },
    )
    .unwrap();
    eprintln!(
        "planar balance {:.2e} of {scale:.3e} J, deepest node {deepest:.4} m",
        worst / scale
    );
    assert!(deepest < -20.0, "the line must reach the bed");
    assert!(worst <= 1e-7 * scale, "{worst:e} of {scale:e}");
    let _ = model.links();
}

/// A steel line of `n` links and `length` m from a held platform to an anchor
/// on a flat bed `h` down (MoorDyn's default contact, μ = 0), with joint
/// springs of `stiffness` N m/rad.
fn moored(n: usize, length: f64, h: f64, stiffness: f64) -> cable_runtime::CableParams {
    let mut p = steel_line(n, length);
    p.end = End::Fixed;
    p.terminal = cable_runtime::Terminal {
        mass: cable_runtime::model::params::ANCHOR_MASS,
        ..Default::default()
    };
    for k in &mut p.links {
        k.stiffness = stiffness;
    }
    p.platform.motion = Motion::Fixed;
    p.seabed = Some(Seabed {
        depth: h,
        ..Seabed::default()
    });
    p
}

/// A stiffer bed puts the residual's rounding floor above the default
/// tolerance: at 3e8 Pa/m a node's spring is 2.4e7 N/m, and the last bit of
/// a 100 m position moves its force by ~1e-6 N. The solve stops at that
/// floor, measured at its best point, instead of failing (it failed at 1e8
/// and 3e8 Pa/m on `mooring-seabed`'s line with 60 links). The tensions
/// agree with the default bed's within 1e-4: the penetration, 0.35 mm at
/// 3e6 Pa/m and 100× less at 3e8, moves the line by less than that
/// fraction of its 100 m depth.
#[test]
fn statics_on_a_stiff_bed_stop_at_the_residual_s_rounding_floor() {
    use cable_runtime::analysis::statics;
    let tensions = |stiffness: f64| {
        let mut p = moored(60, 240.0, 100.0, 104.7);
        p.seabed.as_mut().unwrap().stiffness = stiffness;
        let eq = statics::solve(&p, 0.0, Some([200.0, -100.0]))
            .unwrap_or_else(|e| panic!("{stiffness:e} Pa/m: {e}"));
        (eq.tensions.top_tension(), eq.anchor_tension().unwrap())
    };
    let (top, anchor) = tensions(3e6);
    for stiffness in [3e7, 1e8, 3e8, 1e9] {
        let (t, a) = tensions(stiffness);
        eprintln!("{stiffness:e} Pa/m: top {t:.4} N, anchor {a:.4} N (3e6: {top:.4}, {anchor:.4})");
        assert!(
            (t / top - 1.0).abs() < 1e-4,
            "{stiffness:e}: top {t} against {top}"
        );
        assert!(
            (a / anchor - 1.0).abs() < 1e-4,
            "{stiffness:e}: anchor {a} against {anchor}"
        );
    }
}

/// `cable static`'s solver with a seabed against the inextensible catenary
/// with touchdown (MODEL3D.md; no joint springs, platform held, μ = 0): with
/// `H` the horizontal tension, the suspended length is `L_s = √(h² + 2hH/w)`,
/// its span `(H/w) asinh(w L_s/H)`, the rest lies on the bottom; top tension
/// `H + w h`, anchor tension `H`. At n = 200 and the default contact
/// stiffness, mostly suspended to mostly grounded.
#[test]
fn statics_find_the_touchdown_of_the_catenary() {
    use cable_runtime::analysis::statics;
    let (length, h) = (240.0, 100.0);
    for x_anchor in [160.0, 190.0, 205.0] {
        let p = moored(200, length, h, 0.0);
        let w: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity / length;
        // H from the span: X = (L − L_s) + (H/w) asinh(w L_s / H), by bisection.
        let span = |hh: f64| {
            let ls = (h * h + 2.0 * h * hh / w).sqrt();
            (length - ls) + (hh / w) * (w * ls / hh).asinh()
        };
        let (mut lo, mut hi) = (1e-3, 1e6);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if span(mid) < x_anchor {
                lo = mid
            } else {
                hi = mid
            }
        }
        let hh = 0.5 * (lo + hi);
        let ls = (h * h + 2.0 * h * hh / w).sqrt();
        let touchdown = x_anchor - (length - ls);
        let eq = statics::solve(&p, 0.0, Some([x_anchor, -h])).unwrap();
        let nodes = eq.nodes(&p);
        let top = eq.tensions.top_tension();
        let anchor = eq.anchor_tension().unwrap();
        // The length on the bottom is the weight the bed carries over w, and
        // the half link at the anchor, which the anchor holds up (its node
        // sits on the bed's surface); the touchdown is that far from the
        // anchor along the flat bottom.
        let bed = p.seabed.unwrap();
        let areas = cable_runtime::space::coefficients_node_areas(&p);
        let carried: f64 = nodes[1..]
            .iter()
            .zip(&areas)
            .map(|(&[x, z], &a)| bed.contact([x, 0.0, z], [0.0; 3], a, [1.0, 0.0, 0.0]).force[2])
            .sum();
        let found = x_anchor - (carried / w + 0.5 * p.links[p.n() - 1].length);
        let errors = [
            top / (hh + w * h) - 1.0,
            anchor / hh - 1.0,
            found / touchdown - 1.0,
        ];
        eprintln!(
            "X = {x_anchor}: H {hh:.2} N, top {top:.2} N, anchor {anchor:.2} N, touchdown {found:.3} (closed form {touchdown:.3}) m, on the bottom {:.1} m; errors {errors:?}",
            length - ls
        );
        for e in errors {
            assert!(e.abs() <= 0.005, "X = {x_anchor}: {errors:?}");
        }
    }
}

/// A free end longer than the water is deep: the line hangs down to the bed
/// and the rest lies on it. Hung straight through the bed instead, the bed's
/// push stands the line on its end: a column that balances (42 kN of
/// compression and the platform 40 m up, for the paper's 240 m line over a
/// bed 200 m down) but buckles, which the stability check must see. On the
/// answer nothing is deeper in the bed than the terminal body's own
/// penetration, the length on the bottom is what the hanging part leaves
/// (within the bend, two links), and the top tension is the hanging part's
/// weight, `w` times the hang-off's height above the bed (within 1 %).
#[test]
fn a_free_end_longer_than_the_depth_lies_on_the_bed() {
    use cable_runtime::analysis::statics;
    use cable_runtime::model::params::CableParams;
    let (n, depth) = (60, 200.0);
    let mut p = CableParams::paper(n, End::Free);
    p.seabed = Some(Seabed {
        depth,
        ..Seabed::default()
    });
    let eq = statics::solve(&p, 0.0, None).unwrap();
    let nodes = eq.nodes(&p);
    let length = p.length();
    let l = length / n as f64;
    let w: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity / length;
    let height = nodes[0][1] + depth;
    let deepest = nodes
        .iter()
        .map(|node| -depth - node[1])
        .fold(0.0f64, f64::max);
    let grounded = nodes[1..]
        .iter()
        .filter(|node| node[1] < -depth + 0.01)
        .count() as f64
        * l;
    let top = eq.tensions.top_tension();
    eprintln!(
        "free end over a bed {depth} m down: platform y = {:.3} m, top {top:.2} N against \
         w × {height:.3} m = {:.2} N, {grounded} m on the bottom, deepest {deepest:.2e} m, \
         stable {}",
        eq.q[0],
        w * height,
        eq.stable
    );
    assert!(eq.stable);
    assert!(deepest < 0.01, "a node {deepest} m into the bed");
    assert!(
        (grounded - (length - height)).abs() <= 2.0 * l,
        "{grounded} m on the bottom"
    );
    assert!(
        (top / (w * height) - 1.0).abs() <= 0.01,
        "top tension {top} N"
    );
}

/// A free end on a frictionless slope (bed `z = −h + s x`, `s < 0`, the
/// line laid downhill toward `+x`, platform held, no joint springs) against
/// the closed form: the grounded length `L_g` pulls at the touchdown with
/// `T_0 = w L_g sin φ` (`tan φ = |s|`, the weight down the slope), where the
/// suspended part leaves the bed tangent to it, so `H = T_0 cos φ`. From the
/// touchdown toward the hang-off the catenary rises as
/// `(H/w)(cosh(u_0 + w ξ/H) − cosh u_0)` over arc length
/// `(H/w)(sinh(u_0 + w ξ/H) − sinh u_0)`, `sinh u_0 = tan φ`; `H` is the root
/// that brings the hang-off to `(0, 0)` with `L − L_g` of line suspended.
/// Top tension and hang-off pull within 0.5 % at 100 links, the length on
/// the bottom and the touchdown within a link. The
/// lines are long (320 m, 400 m over a bed 100 m down): Newton's method in
/// the springs' continuation crept there (its full steps carry nodes through
/// the bed), 5–20 s and then no answer, as on the flat bed beside them.
#[test]
fn a_free_end_slides_down_a_slope_until_its_catenary_holds_it() {
    use cable_runtime::analysis::statics;
    let h = 100.0;
    for (length, s, springs) in [(320.0, -0.05, 0.0), (400.0, -0.1, 0.0), (400.0, 0.0, 104.7)] {
        let mut p = steel_line(100, length);
        p.platform.motion = Motion::Fixed;
        for k in &mut p.links {
            k.stiffness = springs;
        }
        p.seabed = Some(Seabed {
            depth: h,
            slope: [s, 0.0],
            ..Seabed::default()
        });
        let w: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity / length;
        let eq = statics::solve(&p, 0.0, None).unwrap();
        let nodes = eq.nodes(&p);
        let [fx, _] = eq.tensions.hang_off();
        let top = eq.tensions.top_tension();
        // The first node within 1 cm of the bed (the grounded nodes sink by
        // less than that).
        let bed = |x: f64| -h + s * x;
        let touchdown = nodes
            .iter()
            .position(|&[x, z]| z < bed(x) + 0.01)
            .expect("a touchdown");
        assert!(eq.stable, "L = {length}, s = {s}");
        let deepest = nodes
            .iter()
            .map(|&[x, z]| bed(x) - z)
            .fold(0.0f64, f64::max);
        assert!(
            deepest < 0.01,
            "L = {length}: a node {deepest} m into the bed"
        );
        if s == 0.0 {
            // Flat: nothing pulls; the line hangs straight down to the bed.
            let height = nodes[0][1] + h;
            eprintln!(
                "flat, L = {length}: top {top:.2} N against w h = {:.2} N, pull {fx:.3} N",
                w * height
            );
            assert!((top / (w * h) - 1.0).abs() <= 0.01, "top tension {top} N");
            assert!(
                fx.abs() <= 0.01 * w * h,
                "a pull of {fx} N along a flat bed"
            );
            continue;
        }
        let phi = s.abs().atan();
        let u0 = phi.tan().asinh();
        // For a given H: the grounded length, the span, and how far the
        // catenary's top misses the hang-off's height.
        let shape = |hh: f64| {
            let grounded = hh / (w * phi.sin() * phi.cos());
            let span = hh / w * ((u0.sinh() + w * (length - grounded) / hh).asinh() - u0);
            let rise = hh / w * ((u0 + w * span / hh).cosh() - u0.cosh());
            (grounded, span, rise + bed(span))
        };
        let (mut lo, mut hi) = (1e-6, w * length * phi.sin() * phi.cos());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            // Too little pull leaves too much line hanging: its top is high.
            if shape(mid).2 > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let hh = 0.5 * (lo + hi);
        let (grounded, span, _) = shape(hh);
        let t0 = hh / phi.cos();
        let want_top = t0 + w * -bed(span);
        // The length on the bottom from the weight the bed carries, and the
        // touchdown: each within a link of the closed form (the nodes are a
        // link apart).
        let sea = p.seabed.unwrap();
        let areas = cable_runtime::space::coefficients_node_areas(&p);
        let carried: f64 = nodes[1..]
            .iter()
            .zip(&areas)
            .map(|(&[x, z], &a)| {
                let f = sea.contact([x, 0.0, z], [0.0; 3], a, [1.0, 0.0, 0.0]).force;
                (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
            })
            .sum();
        let on_bottom = carried / (w * phi.cos());
        let found = nodes[touchdown][0];
        let errors = [fx.abs() / hh - 1.0, top / want_top - 1.0];
        eprintln!(
            "L = {length}, s = {s}: H {hh:.2} N against {fx:.2} N, top {top:.2} N against \
             {want_top:.2} N, touchdown x {found:.2} against {span:.2} m, {on_bottom:.2} m on the \
             bottom against {grounded:.2} m; errors {errors:?}"
        );
        for e in errors {
            assert!(e.abs() <= 0.005, "L = {length}, s = {s}: {errors:?}");
        }
        let link = length / p.n() as f64;
        assert!(
            (on_bottom - grounded).abs() <= link,
            "{on_bottom} m on the bottom"
        );
        assert!((found - span).abs() <= link, "touchdown at x = {found}");
    }
}

/// Near slack (240 m of line to an anchor 150 m or 160 m out on a bed 100 m
/// down, 200 links, joint springs of 10 or 30 N m/rad), the line on the
/// bottom lies flat from its touchdown to the anchor, and the top tension is
/// `H + w h` of the catenary (within 0.5 %, `H` the anchor's horizontal
/// pull). Checking the softened beds the solver passes through with their
/// own push turned the first case onto an equilibrium with a link tented
/// 0.86 m up off the bed. The second had no answer: raising the softened bed
/// to its stiffness loses the stable branch there, so the line is laid on the
/// bed from the catenary with touchdown instead.
#[test]
fn a_slack_mooring_lies_flat_on_the_bed() {
    use cable_runtime::analysis::statics;
    let (length, h) = (240.0, 100.0);
    for (x, springs) in [(150.0, 10.0), (160.0, 30.0)] {
        let p = moored(200, length, h, springs);
        let eq = statics::solve(&p, 0.0, Some([x, -h])).unwrap();
        let nodes = eq.nodes(&p);
        let first = nodes
            .iter()
            .position(|node| node[1] < -h)
            .expect("a touchdown");
        let highest = nodes[first..]
            .iter()
            .map(|node| node[1] + h)
            .fold(f64::MIN, f64::max);
        let w: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity / length;
        let pull = eq.anchor_force.unwrap()[0].abs();
        let top = eq.tensions.top_tension();
        eprintln!(
            "slack mooring, X = {x} m, k = {springs} N m/rad: touchdown at node {first}, highest \
             node after it {highest:.2e} m above the bed; top {top:.2} N against H + w h = {:.2} N",
            pull + w * h
        );
        assert!(eq.stable);
        assert!(
            highest < 0.01,
            "X = {x}: a node {highest} m up off the bed after the touchdown"
        );
        assert!(
            (top / (pull + w * h) - 1.0).abs() < 0.005,
            "X = {x}: top tension {top} N"
        );
    }
}
