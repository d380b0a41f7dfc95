//! Generated models and `DynamicCable` against the autodiff Lagrangian oracle,
//! n = 1..8, both ends, unequal links, 50 random states each.

use cable_macros::cable_model;
use cable_runtime::{CableModel, DynamicCable, End};
use cable_tests::{Rng, oracle, random_params, rel_diff};

cable_model!(n = 1, name = Free1);
cable_model!(n = 2, name = Free2);
cable_model!(n = 3, name = Free3);
cable_model!(n = 4, name = Free4);
cable_model!(n = 5, name = Free5);
cable_model!(n = 6, name = Free6);
cable_model!(n = 7, name = Free7);
cable_model!(n = 8, name = Free8);
cable_model!(n = 1, end = fixed, name = Fixed1);
cable_model!(n = 2, end = fixed, name = Fixed2);
cable_model!(n = 3, end = fixed, name = Fixed3);
cable_model!(n = 4, end = fixed, name = Fixed4);
cable_model!(n = 5, end = fixed, name = Fixed5);
cable_model!(n = 6, end = fixed, name = Fixed6);
cable_model!(n = 7, end = fixed, name = Fixed7);
cable_model!(n = 8, end = fixed, name = Fixed8);
cable_model!(n = 5, dense = false, name = FastFree5);
cable_model!(n = 7, end = fixed, dense = false, name = FastFixed7);

const STATES: usize = 50;
/// Round-off of O(n²) sums of O(1) terms in double precision, with margin.
const TERMS_TOL: f64 = 1e-12;

fn mat_vec(m: &[f64], v: &[f64]) -> Vec<f64> {
    let d = v.len();
    (0..d)
        .map(|i| (0..d).map(|j| m[i * d + j] * v[j]).sum())
        .collect()
}

/// Compares every term of `M` with the oracle's; returns the worst acceleration
/// error of the O(n) path relative to the largest |q̈|.
fn check<M: CableModel>(n: usize, end: End, seed: u64) -> f64 {
    let mut rng = Rng::new(seed);
    let mut worst_acc = 0.0f64;
    for s in 0..STATES {
        // A fresh unequal cable every few states: many layouts, many states.
        let p = random_params(n, end, &mut Rng::new(seed * 1000 + (s / 5) as u64));
        let models: [Box<dyn CableModel>; 2] = [
            Box::new(M::new(&p).unwrap()),
            Box::new(DynamicCable::new(&p).unwrap()),
        ];
        let (q, qd) = rng.state(n);
        let o = oracle::terms(&p, &q, &qd);
        let d = n + 1;
        for (which, m) in models.iter().enumerate() {
            let ctx = format!("n={n} {end} state {s} model {which}");
            let mut mat = vec![0.0; d * d];
            m.mass_matrix(&q, &mut mat);
            assert!(
                rel_diff(&mat, &o.mass) <= TERMS_TOL,
                "{ctx}: I(q) {:e}",
                rel_diff(&mat, &o.mass)
            );
            m.stiffness(&mut mat);
            let kq = mat_vec(&mat, &q);
            assert!(rel_diff(&kq, &o.stiffness_q) <= TERMS_TOL, "{ctx}: K q");
            m.damping(&mut mat);
            let cqd = mat_vec(&mat, &qd);
            assert!(rel_diff(&cqd, &o.damping_qd) <= TERMS_TOL, "{ctx}: C q̇");
            let mut v = vec![0.0; d];
            m.coriolis(&q, &qd, &mut v);
            assert!(
                rel_diff(&v, &o.coriolis) <= TERMS_TOL,
                "{ctx}: F {:e}",
                rel_diff(&v, &o.coriolis)
            );
            m.gravity(&q, &mut v);
            assert!(rel_diff(&v, &o.gravity) <= TERMS_TOL, "{ctx}: G");
            m.drag(&q, &qd, &mut v);
            assert!(rel_diff(&v, &o.drag) <= TERMS_TOL, "{ctx}: T");
            m.accelerations(0.0, &q, &qd, &mut v);
            let e = rel_diff(&v, &o.accelerations);
            worst_acc = worst_acc.max(e);
            let mut dense = vec![0.0; d];
            m.accelerations_dense(0.0, &q, &qd, &mut dense).unwrap();
            if end == End::Free {
                assert!(e <= 1e-11, "{ctx}: q̈ O(n) {e:e}");
                let e = rel_diff(&dense, &o.accelerations);
                assert!(e <= 1e-11, "{ctx}: q̈ dense {e:e}");
            }
        }
    }
    worst_acc
}

macro_rules! oracle_tests {
    ($($test:ident: $model:ty, $n:expr, $end:expr;)*) => {$(
        #[test]
        fn $test() {
            check::<$model>($n, $end, $n as u64 * 7 + ($end == End::Fixed) as u64);
        }
    )*};
}

oracle_tests! {
    free_n1: Free1, 1, End::Free;
    free_n2: Free2, 2, End::Free;
    free_n3: Free3, 3, End::Free;
    free_n4: Free4, 4, End::Free;
    free_n5: Free5, 5, End::Free;
    free_n6: Free6, 6, End::Free;
    free_n7: Free7, 7, End::Free;
    free_n8: Free8, 8, End::Free;
    fixed_n1: Fixed1, 1, End::Fixed;
    fixed_n2: Fixed2, 2, End::Fixed;
    fixed_n3: Fixed3, 3, End::Fixed;
    fixed_n4: Fixed4, 4, End::Fixed;
    fixed_n5: Fixed5, 5, End::Fixed;
    fixed_n6: Fixed6, 6, End::Fixed;
    fixed_n7: Fixed7, 7, End::Fixed;
    fixed_n8: Fixed8, 8, End::Fixed;
    fast_free_n5: FastFree5, 5, End::Free;
    fast_fixed_n7: FastFixed7, 7, End::Fixed;
}

/// `energy`: kinetic is `½ q̇ᵀ I q̇`; the potential's gradient is `K q + G`
/// (central differences, step 1e-6: truncation ~1e-12, round-off ~1e-10 relative).
#[test]
fn energy_matches_the_equations() {
    let mut rng = Rng::new(99);
    for n in [1, 3, 8, 25] {
        for end in [End::Free, End::Fixed] {
            let p = random_params(n, end, &mut rng);
            let m = DynamicCable::new(&p).unwrap();
            let d = n + 1;
            for _ in 0..10 {
                let (q, qd) = rng.state(n);
                let mut mass = vec![0.0; d * d];
                m.mass_matrix(&q, &mut mass);
                let quad: f64 = 0.5
                    * qd.iter()
                        .zip(mat_vec(&mass, &qd))
                        .map(|(a, b)| a * b)
                        .sum::<f64>();
                let e = m.energy(&q, &qd);
                assert!(
                    (e.kinetic - quad).abs() <= 1e-12 * quad.abs(),
                    "n={n} {end}: kinetic"
                );
                let mut k = vec![0.0; d * d];
                m.stiffness(&mut k);
                let mut g = vec![0.0; d];
                m.gravity(&q, &mut g);
                let want: Vec<f64> = mat_vec(&k, &q).iter().zip(&g).map(|(a, b)| a + b).collect();
                let h = 1e-6;
                let grad: Vec<f64> = (0..d)
                    .map(|i| {
                        let (mut qp, mut qm) = (q.clone(), q.clone());
                        qp[i] += h;
                        qm[i] -= h;
                        (m.energy(&qp, &qd).potential - m.energy(&qm, &qd).potential) / (2.0 * h)
                    })
                    .collect();
                assert!(
                    rel_diff(&grad, &want) <= 1e-7,
                    "n={n} {end}: ∇V {:e}",
                    rel_diff(&grad, &want)
                );
            }
        }
    }
}

/// A held platform (`Motion::Fixed`): `ÿ = 0`, and the recursion matches the
/// oracle's mass matrix solved for the angles alone.
#[test]
fn held_platform() {
    let mut rng = Rng::new(7);
    for n in [1, 4, 8] {
        let mut p = random_params(n, End::Free, &mut rng);
        p.platform.motion = cable_runtime::Motion::Fixed;
        let m = DynamicCable::new(&p).unwrap();
        for _ in 0..10 {
            let (q, qd) = rng.state(n);
            let o = oracle::terms(&p, &q, &qd);
            let d = n + 1;
            let reduced = nalgebra::DMatrix::from_fn(n, n, |i, j| o.mass[(i + 1) * d + j + 1]);
            let rhs: Vec<f64> = (1..d)
                .map(|a| {
                    o.drag[a] - o.damping_qd[a] - o.stiffness_q[a] - o.coriolis[a] - o.gravity[a]
                })
                .collect();
            let want = reduced
                .lu()
                .solve(&nalgebra::DVector::from_vec(rhs))
                .unwrap();
            let mut got = vec![1.0; d];
            m.accelerations(0.0, &q, &qd, &mut got);
            assert_eq!(got[0], 0.0);
            assert!(rel_diff(&got[1..], want.as_slice()) <= 1e-11, "n={n}");
            let mut dense = vec![1.0; d];
            m.accelerations_dense(0.0, &q, &qd, &mut dense).unwrap();
            assert_eq!(dense[0], 0.0);
            assert!(
                rel_diff(&dense[1..], want.as_slice()) <= 1e-11,
                "n={n} dense"
            );
        }
    }
}
