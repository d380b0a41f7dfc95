//! The spatial model reduces to the planar one in the `x–z` plane: at random
//! planar states, with every term on, its `q̈` is the planar model's mapped
//! into space (`ë_i = θ̈_i n_i − θ̇_i² e_i`, `P̈_0 = (0, 0, −ÿ)`).

use cable_runtime::space::{DynamicCable3, SpatialCable, from_planar};
use cable_runtime::{CableModel, DynamicCable, End};
use cable_tests::{Rng, random_ocean_params, random_params, rel_diff};

fn planar_accelerations_in_space(
    p: &cable_runtime::CableParams,
    q: &[f64],
    qd: &[f64],
) -> Vec<f64> {
    let n = p.n();
    let mut qdd = vec![0.0; n + 1];
    DynamicCable::new(p)
        .unwrap()
        .accelerations(0.3, q, qd, &mut qdd);
    let mut out = vec![0.0; 3 * (n + 1)];
    out[2] = -qdd[0];
    for i in 1..=n {
        let (s, c) = q[i].sin_cos();
        let w2 = qd[i] * qd[i];
        out[3 * i] = qdd[i] * c - w2 * s;
        out[3 * i + 2] = qdd[i] * s + w2 * c;
    }
    out
}

fn check(ocean: bool) -> f64 {
    let mut worst = 0.0f64;
    for n in 1..=8 {
        for end in [End::Free, End::Fixed] {
            let mut rng = Rng::new(100 + n as u64);
            for s in 0..20 {
                let mut prng = Rng::new(1000 * n as u64 + s);
                let p = if ocean {
                    random_ocean_params(n, end, &mut prng)
                } else {
                    random_params(n, end, &mut prng)
                };
                let (mut q, qd) = rng.state(n);
                // The planar spring is the spatial one while neighbours differ
                // by less than π (docs/model3d.md): keep each bend within that.
                for i in 1..=n {
                    let up = if i == 1 { 0.0 } else { q[i - 1] };
                    q[i] = up + 0.9 * (q[i] - up).sin().asin();
                }
                let want = planar_accelerations_in_space(&p, &q, &qd);
                let (q3, qd3) = from_planar(&q, &qd);
                let mut got = vec![0.0; 3 * (n + 1)];
                DynamicCable3::new(&p)
                    .unwrap()
                    .accelerations(0.3, &q3, &qd3, &mut got);
                let d = rel_diff(&got, &want);
                // docs/model.md, "Numerical facts": the anchor link's
                // articulated inertia 8e8 − 8e8 + O(10) kg costs ~8 digits.
                let tol = if end == End::Free { 1e-11 } else { 1e-6 };
                assert!(d < tol, "n={n} {end} state {s}: {d:e}\n{got:?}\n{want:?}");
                if end == End::Free {
                    worst = worst.max(d);
                }
            }
        }
    }
    worst
}

#[test]
fn planar_states_give_the_planar_accelerations() {
    let w = check(false);
    eprintln!("paper physics: worst {w:e}");
}

#[test]
fn planar_states_give_the_planar_accelerations_with_ocean_physics() {
    let w = check(true);
    eprintln!("ocean physics: worst {w:e}");
}

/// The planar presets run in space from their planar start: the nodes follow
/// the planar model's within 1e-6 m at DOP853 1e-10, and `y` stays 0 to
/// round-off (every term of the equations is exactly in-plane: no `y`
/// component is ever formed from a non-zero number).
fn reduction(preset: &str, duration: f64) {
    use cable_runtime::integrate::Integrator;
    use cable_runtime::simulate::{self, Schedule};
    use cable_scenario::Scenario;
    let sc = Scenario::preset(preset).unwrap();
    let p = sc.params().unwrap();
    let (q, qd) = sc.initial_state().unwrap();
    let integrator = Integrator::dop853(1e-10, 1e-10);
    let schedule = Schedule {
        duration,
        frame_dt: 0.5,
    };
    let mut planar: Vec<Vec<[f64; 2]>> = Vec::new();
    let model = DynamicCable::new(&p).unwrap();
    simulate::run(
        &model,
        &integrator,
        schedule,
        &q,
        &qd,
        |f| -> Result<(), ()> {
            planar.push(f.nodes.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let (q3, qd3) = from_planar(&q, &qd);
    let model3 = DynamicCable3::new(&p).unwrap();
    let (mut worst, mut worst_y, mut k) = (0.0f64, 0.0f64, 0);
    cable_runtime::space::run(
        &model3,
        &integrator,
        schedule,
        &q3,
        &qd3,
        |f| -> Result<(), ()> {
            for (a, b) in f.nodes.iter().zip(&planar[k]) {
                worst = worst.max((a[0] - b[0]).abs()).max((a[2] - b[1]).abs());
                worst_y = worst_y.max(a[1].abs());
            }
            k += 1;
            Ok(())
        },
    )
    .unwrap();
    eprintln!("{preset}: nodes {worst:.2e} m, |y| {worst_y:e} m over {k} frames");
    assert_eq!(k, planar.len());
    assert!(worst <= 1e-6, "{preset}: {worst:e} m");
    assert!(worst_y <= 1e-12, "{preset}: y = {worst_y:e} m");
}

#[test]
fn paper_free_in_space_is_the_planar_run() {
    reduction("paper-free", 30.0);
}

#[test]
fn paper_fixed_in_space_is_the_planar_run_for_its_first_second() {
    reduction("paper-fixed", 1.0);
}

#[test]
fn tether_current_in_space_is_the_planar_run() {
    reduction("tether-current", 60.0);
}

mod generated {
    use super::*;
    use cable_macros::cable_model;
    use cable_tests::random_ocean_params;

    cable_model!(n = 1, dimensions = 3, name = Space1);
    cable_model!(n = 7, dimensions = 3, name = Space7);
    cable_model!(n = 21, dimensions = 3, unroll = 4, name = Space21x4);
    cable_model!(n = 21, dimensions = 3, unroll = 20, name = Space21x20);
    cable_model!(n = 97, dimensions = 3, name = Space97);

    /// A random genuinely 3D state: directions off every axis, rates normal to them.
    fn state(n: usize, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
        let (mut q, mut qd) = (
            vec![
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ],
            Vec::new(),
        );
        qd.extend([
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ]);
        for _ in 0..n {
            let (t, p) = (rng.range(0.1, 3.0), rng.range(-3.1, 3.1));
            q.extend([t.sin() * p.cos(), t.sin() * p.sin(), -t.cos()]);
            let (a, b) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            qd.extend([
                a * t.cos() * p.cos() - b * p.sin(),
                a * t.cos() * p.sin() + b * p.cos(),
                a * t.sin(),
            ]);
        }
        (q, qd)
    }

    fn same_bits<M: SpatialCable>(new: impl Fn(&cable_runtime::CableParams) -> M, n: usize) {
        let mut rng = Rng::new(n as u64);
        for s in 0..10u64 {
            let end = if s % 2 == 0 { End::Free } else { End::Fixed };
            let mut p = random_ocean_params(n, end, &mut Rng::new(s));
            p.hydro.current.heading = rng.range(-3.0, 3.0);
            if s % 3 == 0 {
                p = random_params(n, end, &mut Rng::new(s));
            }
            let (q, qd) = state(n, &mut rng);
            let mut want = vec![0.0; 3 * (n + 1)];
            let mut got = want.clone();
            DynamicCable3::new(&p)
                .unwrap()
                .accelerations(0.7, &q, &qd, &mut want);
            new(&p).accelerations(0.7, &q, &qd, &mut got);
            assert_eq!(got, want, "n = {n}, case {s}");
            assert!(got.iter().all(|v| v.is_finite()));
            fused(&new(&p), &p, &q, &qd, n, s);
            // On a bed through the middle node, sloped, with friction.
            let mut z = q[2];
            let mut depths = Vec::new();
            for (link, e) in p.links.iter().zip(q[3..].chunks_exact(3)) {
                z += link.length * e[2];
                depths.push(-z);
            }
            depths.sort_by(f64::total_cmp);
            p.seabed = Some(cable_runtime::model::params::Seabed {
                depth: depths[n / 2],
                slope: [rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)],
                friction: 0.6,
                friction_axial: 0.3,
                friction_velocity: 0.05,
                ..Default::default()
            });
            let mut want = vec![0.0; 3 * (n + 1)];
            DynamicCable3::new(&p)
                .unwrap()
                .accelerations(0.7, &q, &qd, &mut want);
            new(&p).accelerations(0.7, &q, &qd, &mut got);
            assert_eq!(got, want, "n = {n}, case {s}, on a bed");
            fused(&new(&p), &p, &q, &qd, n, s);
            fused(&DynamicCable3::new(&p).unwrap(), &p, &q, &qd, n, s);
        }
    }

    /// The right-hand side's fused call gives the accelerations to the bit
    /// and the dissipated power of the separate sweep to rounding (the
    /// contact's share summed along the accelerations' own sweep).
    fn fused<M: SpatialCable>(
        model: &M,
        p: &cable_runtime::CableParams,
        q: &[f64],
        qd: &[f64],
        n: usize,
        case: u64,
    ) {
        let (mut apart, mut fused) = (vec![0.0; 3 * (n + 1)], vec![0.0; 3 * (n + 1)]);
        model.accelerations(0.7, q, qd, &mut apart);
        let power = model.dissipated_power(0.7, q, qd);
        let got = model.accelerations_and_dissipated_power(0.7, q, qd, &mut fused);
        assert_eq!(fused, apart, "n = {n}, case {case}");
        let contact = p.seabed.is_some();
        let scale = power.abs().max(1e-300);
        assert!(
            (got - power).abs() <= 1e-12 * scale,
            "n = {n}, case {case}, bed {contact}: {got} against {power}"
        );
    }

    /// Written out, blocked (blocks of 4 with a remainder; one block of 20
    /// and no loop body left over) and past the unrolling limit: the same
    /// bits as `DynamicCable3`.
    #[test]
    fn generated_models_are_dynamic_cable3_to_the_bit() {
        same_bits(|p| Space1::new(p).unwrap(), 1);
        same_bits(|p| Space7::new(p).unwrap(), 7);
        same_bits(|p| Space21x4::new(p).unwrap(), 21);
        same_bits(|p| Space21x20::new(p).unwrap(), 21);
        same_bits(|p| Space97::new(p).unwrap(), 97);
    }

    #[test]
    fn a_generated_model_refuses_another_size() {
        let err = Space7::new(&cable_runtime::CableParams::paper(8, End::Free)).unwrap_err();
        assert!(err.to_string().contains("7 links"), "{err}");
    }
}

/// The 3D joint forces are the planar ones at planar states (every term on,
/// free end), and at rest hanging straight down each carries the wet weight
/// below its node.
#[test]
fn joint_forces_in_space_are_the_planar_ones() {
    use cable_runtime::physics::tension;
    use cable_runtime::space::tension as tension3;
    let mut worst = 0.0f64;
    for n in [1, 4, 9] {
        for s in 0..10 {
            let p = random_ocean_params(n, End::Free, &mut Rng::new(70 + s));
            let (mut q, qd) = Rng::new(s).state(n);
            for i in 1..=n {
                let up = if i == 1 { 0.0 } else { q[i - 1] };
                q[i] = up + 0.9 * (q[i] - up).sin().asin();
            }
            let planar = tension::of_state(&DynamicCable::new(&p).unwrap(), 0.4, &q, &qd);
            let (q3, qd3) = from_planar(&q, &qd);
            let space = tension3::of_state(&DynamicCable3::new(&p).unwrap(), 0.4, &q3, &qd3);
            let scale = planar.magnitudes().iter().fold(1.0f64, |m, t| m.max(*t));
            for k in 1..=n {
                let [fx, fz] = planar.joints[k - 1];
                let f = space.joints[k - 1];
                worst = worst.max((f[0] - fx).abs().max((f[2] - fz).abs()).max(f[1].abs()) / scale);
            }
            let [ex, ez] = planar.end;
            worst = worst.max((space.end[0] - ex).abs().max((space.end[2] - ez).abs()) / scale);
        }
    }
    eprintln!("3D joint forces against the planar ones: {worst:.1e}");
    assert!(worst <= 1e-12, "{worst:e}");
    let p = cable_runtime::CableParams::paper(6, End::Free);
    let (q3, qd3) = from_planar(&[0.0; 7], &[0.0; 7]);
    let t = tension3::of_state(&DynamicCable3::new(&p).unwrap(), 0.0, &q3, &qd3);
    let wet: f64 = p.links.iter().map(|l| l.wet_mass).sum::<f64>() + p.terminal.wet_mass;
    assert!((t.top_tension() - p.gravity * wet).abs() <= 1e-9 * p.gravity * wet);
    assert!((t.hang_off()[2] + p.gravity * wet).abs() <= 1e-9 * p.gravity * wet);
}
