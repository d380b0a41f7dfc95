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
