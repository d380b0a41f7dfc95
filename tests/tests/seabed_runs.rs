//! Runs on the seabed (docs/model3d.md, "Seabed"): a line dropped onto the
//! bed settles into the static solver's equilibrium, the planar and the 3D
//! model agree on an in-plane run with contact and friction, a sloped bed
//! turned about `z` gives the turned motion, and friction across the line
//! holds it on a slope as Coulomb's law says; in 3D, Radau5 gets a
//! mechanical system and agrees with a tight DOPRI5 run on the bed.

use cable_runtime::analysis::statics;
use cable_runtime::integrate::{Integrator, System};
use cable_runtime::model::params::{ANCHOR_MASS, Motion, Path, Seabed, Track};
use cable_runtime::simulate::{self, Schedule};
use cable_runtime::space::{self, Dissipating3, DynamicCable3, from_planar, tension};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, Forcing, Terminal, Waves};
use cable_tests::steel_line;

/// A mooring line of `n` links from the hang-off to an anchor on a flat bed
/// `h` down and `x` out, as the `mooring-seabed` preset is built: `grounded`
/// links straight to the anchor from a touchdown `lift` m above the bed, the
/// rest suspended with angles from the vertical growing linearly,
/// `θ_i = α + (i − 1) β`, solved by Newton's method so that the suspended
/// part ends at the touchdown.
fn mooring(
    n: usize,
    length: f64,
    [h, x, lift]: [f64; 3],
    grounded: usize,
) -> (CableParams, Vec<f64>) {
    let mut p = steel_line(n, length);
    p.end = End::Fixed;
    p.terminal = Terminal {
        mass: ANCHOR_MASS,
        ..Default::default()
    };
    p.platform.motion = Motion::Fixed;
    p.seabed = Some(Seabed {
        depth: h,
        ..Seabed::default()
    });
    let l = length / n as f64;
    let hung = n - grounded;
    let run = grounded as f64 * l;
    let along = (run * run - lift * lift).sqrt();
    let reach = x - along;
    let h = h - lift;
    // At β = 0 both unknowns turn a straight line alike: start bent.
    let (mut a, mut b) = ((reach / h).atan(), 0.01);
    for _ in 0..50 {
        let (mut fx, mut fz, mut jx, mut jz) = (-reach, -h, [0.0; 2], [0.0; 2]);
        for i in 0..hung {
            let (s, c) = (a + i as f64 * b).sin_cos();
            fx += l * s;
            fz += l * c;
            jx = [jx[0] + l * c, jx[1] + l * c * i as f64];
            jz = [jz[0] - l * s, jz[1] - l * s * i as f64];
        }
        let det = jx[0] * jz[1] - jx[1] * jz[0];
        a -= (fx * jz[1] - fz * jx[1]) / det;
        b -= (jx[0] * fz - jz[0] * fx) / det;
    }
    let mut q = vec![0.0];
    q.extend((0..hung).map(|i| a + i as f64 * b));
    q.extend((0..grounded).map(|_| along.atan2(lift)));
    (p, q)
}

/// Dropped from the geometric shape (a sagging suspended part meeting the
/// bed at a corner), with μ = 0 so that the rest state is unique, the line
/// settles into `cable static`'s equilibrium: every node within 1e-3 m and
/// the anchor tension within 0.1 %.
#[test]
fn a_dropped_line_settles_into_the_static_equilibrium() {
    let (length, h, x) = (120.0, 50.0, 100.0);
    let (mut p, q) = mooring(24, length, [h, x, 3.0], 8);
    // Dampers that bring it to rest in half a minute (the rest state does
    // not depend on them); the paper's quadratic drag fades at small motion.
    for k in &mut p.links {
        k.damping = 8000.0;
    }
    let model = DynamicCable::new(&p).unwrap();
    let mut last = (Vec::new(), Vec::new(), Vec::new(), 0.0);
    let report = simulate::run(
        &model,
        &Integrator::dopri5(1e-8, 1e-8),
        Schedule {
            duration: 40.0,
            frame_dt: 1.0,
        },
        &q,
        &vec![0.0; q.len()],
        |f| -> Result<(), ()> {
            last = (f.nodes.to_vec(), f.q.to_vec(), f.qd.to_vec(), f.t);
            Ok(())
        },
    )
    .unwrap();
    let (nodes, q_end, qd, t) = last;
    // The 8e8 kg anchor body (docs/model.md) is not quite fixed: the line's
    // pull of 1.2 kN moves it by ½ (T/m_c) t² ≈ 1e-3 m in 40 s, so the rest
    // shape is compared with the equilibrium for the anchor where it is.
    let [ax, az] = nodes[p.n()];
    let eq = statics::solve(&p, 0.0, Some([ax, az])).unwrap();
    let want = eq.nodes(&p);
    let off = nodes
        .iter()
        .zip(&want)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0f64, f64::max);
    let start = {
        let mut out = vec![[0.0; 2]; p.n() + 1];
        cable_runtime::node_positions(&p, &q, &mut out);
        out.iter()
            .zip(&want)
            .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0f64, f64::max)
    };
    let tensions = cable_runtime::physics::tension::of_state(&model, t, &q_end, &qd);
    let pull = tensions.end;
    let anchor = pull[0].hypot(pull[1]);
    let static_anchor = eq.anchor_tension().unwrap();
    // Every joint, the grounded ones too: the bed's push and friction are
    // forces on the links in the dynamic recovery as in the static one.
    let joints = (1..=p.n())
        .map(|k| (tensions.tension(k) / eq.tensions.tension(k) - 1.0).abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "dropped {start:.2} m from the equilibrium; after {t} s ({} steps) within {off:.1e} m; \
         anchor {anchor:.2} N against {static_anchor:.2} N, joints within {joints:.1e}; \
         the anchor moved {:.1e} m",
        report.accepted,
        (ax - x).hypot(az + h)
    );
    assert!(start > 1.0, "the drop must start away from the rest shape");
    assert!(off <= 1e-3, "{off:e} m from the static shape");
    assert!((anchor / static_anchor - 1.0).abs() <= 1e-3);
    assert!(joints <= 1e-3, "joint tensions off by {joints:e}");
}

/// The planar and the 3D model on the same in-plane run, the line lifting
/// off and touching down as the platform heaves, with friction and the
/// contact's damping: the nodes agree within 1e-6 m.
#[test]
fn planar_and_3d_agree_on_the_bed() {
    let (mut p, q) = mooring(12, 60.0, [25.0, 50.0, 0.0], 4);
    p.platform.motion = Motion::Heave;
    p.platform.forcing = Forcing::Harmonic {
        amplitude: 3000.0,
        omega: 1.2,
        phase: 0.0,
    };
    if let Some(bed) = &mut p.seabed {
        bed.friction = 0.5;
        bed.friction_axial = 0.3;
    }
    let schedule = Schedule {
        duration: 8.0,
        frame_dt: 0.5,
    };
    let tight = Integrator::dopri5(1e-10, 1e-10);
    let mut planar = Vec::new();
    simulate::run(
        &DynamicCable::new(&p).unwrap(),
        &tight,
        schedule,
        &q,
        &vec![0.0; q.len()],
        |f| -> Result<(), ()> {
            planar.push(f.nodes.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let (q3, qd3) = from_planar(&q, &vec![0.0; q.len()]);
    let mut worst = 0.0f64;
    let mut frame = 0;
    space::run(
        &DynamicCable3::new(&p).unwrap(),
        &tight,
        schedule,
        &q3,
        &qd3,
        |f| -> Result<(), ()> {
            for (a, b) in f.nodes.iter().zip(&planar[frame]) {
                worst = worst.max((a[0] - b[0]).hypot(a[2] - b[1]).hypot(a[1]));
            }
            frame += 1;
            Ok(())
        },
    )
    .unwrap();
    eprintln!("planar against 3D on the bed: {worst:.1e} m over {frame} frames");
    assert_eq!(frame, planar.len());
    assert!(worst <= 1e-6, "{worst:e} m");
}

fn turn(v: [f64; 3], a: f64) -> [f64; 3] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

/// A bed sloping in the line's plane and across it, the line sliding with
/// friction as the platform heaves; the same scenario turned by 40° about
/// `z` (the slope's gradient, the line) moves turned, to the integrator's
/// tolerance.
#[test]
fn a_turned_sloped_bed_gives_the_turned_motion() {
    let (mut p, q) = mooring(12, 60.0, [25.0, 50.0, 0.0], 4);
    p.end = End::Free;
    p.terminal = Terminal::default();
    p.platform.motion = Motion::Heave;
    p.platform.forcing = Forcing::Harmonic {
        amplitude: 3000.0,
        omega: 1.2,
        phase: 0.0,
    };
    let slope = [0.08, -0.05];
    let (q3, qd3) = from_planar(&q, &vec![0.0; q.len()]);
    let angle = 40f64.to_radians();
    let mut runs = Vec::new();
    for a in [0.0, angle] {
        let mut p = p.clone();
        if let Some(bed) = &mut p.seabed {
            bed.friction = 0.5;
            bed.friction_axial = 0.3;
            // The gradient is a covector: it turns with the plane.
            let g = turn([slope[0], slope[1], 0.0], a);
            bed.slope = [g[0], g[1]];
            // Deeper by the slope's rise under the initial anchor point.
            bed.depth = 25.0 + slope[0] * 50.0;
        }
        let mut q = q3.clone();
        for e in q[3..].chunks_mut(3) {
            e.copy_from_slice(&turn([e[0], e[1], e[2]], a));
        }
        let mut frames = Vec::new();
        space::run(
            &DynamicCable3::new(&p).unwrap(),
            &Integrator::dopri5(1e-11, 1e-11),
            Schedule {
                duration: 6.0,
                frame_dt: 0.5,
            },
            &q,
            &qd3,
            |f| -> Result<(), ()> {
                frames.push(f.nodes.to_vec());
                Ok(())
            },
        )
        .unwrap();
        runs.push(frames);
    }
    let (mut worst, mut moved) = (0.0f64, 0.0f64);
    for (a, b) in runs[0].iter().zip(&runs[1]) {
        for (u, v) in a.iter().zip(b) {
            let u = turn(*u, angle);
            worst = worst.max((0..3).map(|k| (u[k] - v[k]).abs()).fold(0.0, f64::max));
        }
        moved = moved.max((a.last().unwrap()[1]).abs());
    }
    eprintln!("turned by 40°: {worst:.1e} m; the end moved {moved:.3} m across the plane");
    assert!(
        moved > 0.01,
        "the cross slope must move the line out of its plane"
    );
    assert!(worst <= 1e-7, "{worst:e} m");
}

/// Friction across the line: on a bed sloping across it at `tan θ = μ v /
/// √(v² + v_ε²)` (the regularised law's factor at the sliding speed `v`),
/// the line sliding down the slope at `v` is in balance, so that the
/// hang-off dragging it at `v` pulls almost nothing across the line; with
/// the axial coefficient used across instead (`μ_axial` = μ/4 here), the
/// pull would be ¾ μ of the weight on the bottom.
#[test]
fn friction_across_the_line_holds_it_on_its_slope() {
    let (n, length, v, mu) = (20, 40.0, 0.1, 0.4);
    let factor = v / (v * v + 0.01f64 * 0.01).sqrt();
    let grade = mu * factor;
    let (sin, cos) = (grade / grade.hypot(1.0), 1.0 / grade.hypot(1.0));
    let mut p = steel_line(n, length);
    p.links[0].stiffness = 0.0;
    p.seabed = Some(Seabed {
        depth: 0.0,
        slope: [0.0, -grade],
        friction: mu,
        friction_axial: mu / 4.0,
        ..Seabed::default()
    });
    // Down the slope, across the line, which lies along +x on the bed.
    let down = [0.0, cos, -sin];
    let to = down.map(|c| c * v * 100.0);
    p.platform.motion = Motion::Path(Path::Track(
        Track::new(vec![0.0, 100.0], vec![[0.0; 3], to]).unwrap(),
    ));
    let mut q = vec![0.0; 3];
    let mut qd = down.map(|c| c * v).to_vec();
    for _ in 0..n {
        q.extend([1.0, 0.0, 0.0]);
        qd.extend([0.0; 3]);
    }
    let model = DynamicCable3::new(&p).unwrap();
    let up = [0.0, sin, cos];
    let (mut across, mut held, mut count, mut turned) = (0.0, 0.0, 0.0, 0.0f64);
    space::run(
        &model,
        &Integrator::dopri5(1e-8, 1e-8),
        Schedule {
            duration: 20.0,
            frame_dt: 0.5,
        },
        &q,
        &qd,
        |f| -> Result<(), ()> {
            if f.t >= 10.0 {
                let h = tension::of_state(&model, f.t, f.q, f.qd).hang_off();
                across += h[0] * down[0] + h[1] * down[1] + h[2] * down[2];
                held -= h[0] * up[0] + h[1] * up[1] + h[2] * up[2];
                count += 1.0;
                let e = &f.q[3 * n..];
                turned = turned.max(e[1].abs());
            }
            Ok(())
        },
    )
    .unwrap();
    let (across, held) = (across / count, held / count);
    // The hang-off holds up half of link 1, whose weight's share down the
    // slope no friction balances.
    let want = held * sin / cos;
    let wet: f64 = p.links.iter().map(|k| k.wet_mass).sum::<f64>() * p.gravity;
    let coulomb = mu * factor * wet * cos;
    eprintln!(
        "pull down the slope {across:.4} N against {want:.4} N for the weight the hang-off holds; \
         μ N on the bottom {coulomb:.3} N; the far link turned by {turned:.1e}"
    );
    assert!(
        (across - want).abs() <= 0.01 * coulomb,
        "{across} N against {want} N"
    );
    assert!(turned <= 1e-3);
}

/// `mooring(12, …)` in 3D with its hang-off swaying across the line's plane
/// and heaving, both from rest (so the anchor starts at rest too): the
/// grounded part is dragged sideways with friction, and nodes near the
/// touchdown lift off and land. Its start `(q, q̇)`.
fn swaying_mooring() -> (CableParams, Vec<f64>, Vec<f64>) {
    let (h, lift) = (25.0, 1.0);
    let (mut p, q) = mooring(12, 60.0, [h, 50.0, 0.0], 4);
    let down = -std::f64::consts::FRAC_PI_2;
    // The heave starts at −lift (lift m up): the bed is set that much higher.
    p.platform.motion = Motion::Path(Path::Signals {
        surge: Waves::new(Vec::new()),
        sway: Waves::regular(2.0, 1.0, down),
        heave: Waves::regular(lift, 1.3, down),
    });
    if let Some(bed) = &mut p.seabed {
        bed.depth = h - lift;
        bed.friction = 0.5;
        bed.friction_axial = 0.3;
    }
    let (mut q3, qd3) = from_planar(&q, &vec![0.0; q.len()]);
    q3[..3].copy_from_slice(&[0.0, -2.0, lift]);
    (p, q3, qd3)
}

/// What Radau5's Newton is told holds: a 3D system that calls itself
/// mechanical has `q` rows `[0, I]` (forward differences, as Newton takes
/// them, at a state off the tangent planes, where its iterates go), and
/// the one Radau5 is given is mechanical. The projected flow's are not
/// (`I − e_i e_iᵀ` in the `ė_i` columns), and it does not say it is.
#[test]
fn radau5_gets_a_3d_system_whose_q_rows_are_the_identity() {
    let (p, mut q, mut qd) = swaying_mooring();
    let model = DynamicCable3::new(&p).unwrap();
    for (i, x) in q.iter_mut().enumerate().skip(3) {
        *x *= 1.0 + 1e-3 * (i % 5) as f64;
    }
    for (i, x) in qd.iter_mut().enumerate() {
        *x += 0.01 * (1.0 + (i % 3) as f64);
    }
    let radau = Integrator::radau5(1e-7, 1e-7);
    let reduced = Dissipating3::for_integrator(&model, &radau);
    assert_eq!(reduced.second_order(), Some((q.len(), 1)));
    for system in [Dissipating3::new(&model), reduced] {
        let Some((dof, _)) = system.second_order() else {
            continue;
        };
        let mut y = [q.as_slice(), qd.as_slice(), &[0.0]].concat();
        let (mut f0, mut f) = (vec![0.0; y.len()], vec![0.0; y.len()]);
        system.rhs(0.0, &y, &mut f0);
        let mut off = 0.0f64;
        for j in 0..2 * dof {
            let y0 = y[j];
            y[j] += (f64::EPSILON * y0.abs().max(1e-5)).sqrt();
            let step = y[j] - y0;
            system.rhs(0.0, &y, &mut f);
            y[j] = y0;
            for i in 0..dof {
                let want = if j == dof + i { 1.0 } else { 0.0 };
                off = off.max(((f[i] - f0[i]) / step - want).abs());
            }
        }
        assert!(off <= 1e-6, "q rows off [0, I] by {off:e}");
    }
}

/// Radau5 on a 3D seabed run (contact at MoorDyn's stiffness and damping,
/// friction, lift-off and touchdown) follows DOPRI5 at 1e-11: its nodes
/// within 1e-6 m over 4 s, at 1e-8.
#[test]
fn radau5_follows_dopri5_on_the_bed_in_3d() {
    let (p, q, qd) = swaying_mooring();
    let model = DynamicCable3::new(&p).unwrap();
    let schedule = Schedule {
        duration: 4.0,
        frame_dt: 0.25,
    };
    let run = |integrator: &Integrator| {
        let mut frames = Vec::new();
        let mut depth = 0.0f64;
        let bed = p.seabed.unwrap();
        let stats = space::run(
            &model,
            integrator,
            schedule,
            &q,
            &qd,
            |f| -> Result<(), ()> {
                frames.push(f.nodes.to_vec());
                for node in f.nodes {
                    depth = depth.max(bed.penetration(*node));
                }
                Ok(())
            },
        )
        .unwrap();
        (frames, stats, depth)
    };
    let (tight, tight_stats, depth) = run(&Integrator::dopri5(1e-11, 1e-11));
    let (radau, stats, _) = run(&Integrator::radau5(1e-8, 1e-8));
    assert_eq!(radau.len(), tight.len());
    let mut worst = 0.0f64;
    for (a, b) in radau.iter().zip(&tight) {
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x[0] - y[0]).hypot(x[1] - y[1]).hypot(x[2] - y[2]));
        }
    }
    let moved = tight[0]
        .iter()
        .zip(tight.last().unwrap())
        .map(|(x, y)| (x[1] - y[1]).abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "Radau5 1e-8 against DOPRI5 1e-11 on the bed in 3D: {worst:.1e} m; {} steps ({} \
         rejected) against {}; nodes up to {depth:.1e} m into the bed, moved {moved:.2} m across",
        stats.accepted, stats.rejected, tight_stats.accepted
    );
    // The run does what it is for: nodes in contact, the line dragged across.
    assert!(depth > 1e-5 && moved > 0.5, "{depth} {moved}");
    assert!(worst <= 1e-6, "{worst:e} m");
}

/// The natural modes about a mooring's equilibrium on the bed carry the
/// bed's springs. A grounded stretch of rigid links on node springs
/// `k_b d l` bounces between `ω² = k_b d/m` (the links moving as one) and
/// `3 k_b d/m` (the last link turning about the held anchor; neighbouring
/// nodes in opposition give `3/2`), `m` the mass per metre: 156–270 rad/s
/// on this steel line, where the joint springs alone give a few rad/s. One
/// mode per grounded node must fall in that band (within 10 %), and every
/// mode is stable; out of the plane the bed's push unloads the hanging
/// links' stiffness but leaves it positive.
#[test]
fn the_modes_on_the_bed_carry_its_springs() {
    use cable_runtime::analysis::{modes, modes3};
    let (p, _) = mooring(24, 120.0, [50.0, 100.0, 3.0], 8);
    let eq = statics::solve(&p, 0.0, Some([100.0, -50.0])).unwrap();
    let nodes = eq.nodes(&p);
    let bed = p.seabed.unwrap();
    // Grounded nodes that move (the anchor's is held).
    let grounded = nodes[1..p.n()].iter().filter(|n| n[1] < -bed.depth).count();
    let link = &p.links[0];
    let m = (link.mass + link.added_mass) / link.length;
    let k = bed.stiffness * link.diameter;
    let (lo, hi) = ((k / m).sqrt(), (3.0 * k / m).sqrt());
    let found = modes::natural_modes(&p, &eq).unwrap();
    let omega: Vec<f64> = found.iter().map(|md| md.omega2.sqrt()).collect();
    let in_band = omega
        .iter()
        .filter(|&&w| w >= 0.9 * lo && w <= 1.1 * hi)
        .count();
    let lateral = modes3::out_of_plane_modes(&p, &eq).unwrap();
    eprintln!(
        "{grounded} grounded nodes; bed band {lo:.1}–{hi:.1} rad/s; in-plane ω {:.1}…{:.1} rad/s, \
         {in_band} in the band; out of plane ω² from {:.3e}",
        omega[0],
        omega[omega.len() - 1],
        lateral[0].omega2
    );
    assert!(grounded >= 5, "{grounded} nodes on the bed");
    assert!(found.iter().all(|md| md.omega2 > 0.0));
    assert!(in_band >= grounded, "{in_band} modes in the bed's band");
    assert!(lateral.iter().all(|md| md.omega2 > 0.0));
}
