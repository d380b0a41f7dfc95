//! Against the shared reference accelerations (exact to the last bit; see
//! `data/reference/README.md`): the macro-generated models for those sizes, the
//! checked-in models and `DynamicCable`.
//!
//! Tolerances are relative to the largest |q̈| of a file. Free end: 1e-12, a
//! few hundred ulps of round-off. Fixed end: 1e-6; the 8e8 kg anchor against
//! ~10 kg links makes the problem ill-conditioned, and the O(n) recursion's
//! subtraction of the anchor's articulated inertia (8e8 − 8e8 + O(10)) costs about
//! 8 digits. Measured: ≤ 7e-9 with the recursion, ≤ 5e-7 with the dense solve.

use cable_macros::cable_model;
use cable_runtime::{CableModel, CableParams, DynamicCable, End, generated};
use cable_tests::{reference_states, rel_diff};

cable_model!(n = 2, name = Free2);
cable_model!(n = 3, name = Free3);
cable_model!(n = 4, name = Free4);
cable_model!(n = 10, name = Free10);
cable_model!(n = 60, name = Free60);
cable_model!(n = 80, name = Free80);
cable_model!(n = 2, end = fixed, name = Fixed2);
cable_model!(n = 3, end = fixed, name = Fixed3);
cable_model!(n = 4, end = fixed, name = Fixed4);
cable_model!(n = 10, end = fixed, name = Fixed10);
cable_model!(n = 60, end = fixed, name = Fixed60);
cable_model!(n = 80, end = fixed, name = Fixed80);

const FREE_TOL: f64 = 1e-12;
const FIXED_TOL: f64 = 1e-6;

/// Worst error of the O(n) and the dense path over a file, relative to its largest |q̈|.
fn errors(model: &dyn CableModel, end: End, n: usize) -> (f64, f64) {
    let states = reference_states(end.name(), n);
    assert_eq!(states.len(), 10, "reference file for {end} n={n}");
    let want: Vec<f64> = states.iter().flat_map(|s| s.qdd.clone()).collect();
    let mut fast = Vec::new();
    let mut dense = Vec::new();
    for s in &states {
        let mut a = vec![0.0; n + 1];
        model.accelerations(0.0, &s.q, &s.qd, &mut a);
        fast.extend(&a);
        model.accelerations_dense(0.0, &s.q, &s.qd, &mut a).unwrap();
        dense.extend(&a);
    }
    (rel_diff(&fast, &want), rel_diff(&dense, &want))
}

fn check<M: CableModel>(end: End, n: usize) {
    let p = CableParams::paper(n, end);
    let tol = match end {
        End::Free => FREE_TOL,
        End::Fixed => FIXED_TOL,
    };
    let generated = M::new(&p).unwrap();
    let dynamic = DynamicCable::new(&p).unwrap();
    for (name, model) in [
        ("generated", &generated as &dyn CableModel),
        ("dynamic", &dynamic),
    ] {
        let (fast, dense) = errors(model, end, n);
        eprintln!("{end} n={n} {name}: O(n) {fast:.2e}, dense {dense:.2e}");
        assert!(
            fast <= tol,
            "{end} n={n} {name}: O(n) error {fast:e} > {tol:e}"
        );
        if end == End::Free {
            assert!(
                dense <= tol,
                "{end} n={n} {name}: dense error {dense:e} > {tol:e}"
            );
        } else {
            // The recursion must not suffer the dense solve's ill-conditioning.
            assert!(
                fast <= dense,
                "{end} n={n} {name}: O(n) {fast:e} worse than dense {dense:e}"
            );
        }
    }
}

#[test]
fn free_end() {
    check::<Free2>(End::Free, 2);
    check::<Free3>(End::Free, 3);
    check::<Free4>(End::Free, 4);
    check::<Free10>(End::Free, 10);
    check::<Free60>(End::Free, 60);
    check::<Free80>(End::Free, 80);
    check::<generated::Cable60>(End::Free, 60);
}

#[test]
fn fixed_end() {
    check::<Fixed2>(End::Fixed, 2);
    check::<Fixed3>(End::Fixed, 3);
    check::<Fixed4>(End::Fixed, 4);
    check::<Fixed10>(End::Fixed, 10);
    check::<Fixed60>(End::Fixed, 60);
    check::<Fixed80>(End::Fixed, 80);
    check::<generated::Cable80>(End::Fixed, 80);
}

/// Every term and both acceleration paths of two models at the same states.
fn agree(a: &dyn CableModel, b: &dyn CableModel, n: usize, seed: u64) {
    let mut rng = cable_tests::Rng::new(seed);
    let d = n + 1;
    let (mut ma, mut mb) = (vec![0.0; d * d], vec![0.0; d * d]);
    let (mut va, mut vb) = (vec![0.0; d], vec![0.0; d]);
    for state in 0..50 {
        let (q, qd) = rng.state(n);
        let ctx = format!("n={n} state {state}");
        a.mass_matrix(&q, &mut ma);
        b.mass_matrix(&q, &mut mb);
        assert!(rel_diff(&ma, &mb) <= 1e-12, "{ctx}: I(q)");
        a.damping(&mut ma);
        b.damping(&mut mb);
        assert!(rel_diff(&ma, &mb) <= 1e-12, "{ctx}: C");
        a.stiffness(&mut ma);
        b.stiffness(&mut mb);
        assert!(rel_diff(&ma, &mb) <= 1e-12, "{ctx}: K");
        a.coriolis(&q, &qd, &mut va);
        b.coriolis(&q, &qd, &mut vb);
        assert!(rel_diff(&va, &vb) <= 1e-12, "{ctx}: F");
        a.gravity(&q, &mut va);
        b.gravity(&q, &mut vb);
        assert!(rel_diff(&va, &vb) <= 1e-12, "{ctx}: G");
        a.drag(&q, &qd, &mut va);
        b.drag(&q, &qd, &mut vb);
        assert!(rel_diff(&va, &vb) <= 1e-12, "{ctx}: T");
        a.accelerations(0.0, &q, &qd, &mut va);
        b.accelerations(0.0, &q, &qd, &mut vb);
        assert!(
            rel_diff(&va, &vb) <= 1e-12,
            "{ctx}: q̈ {:e}",
            rel_diff(&va, &vb)
        );
        let (ea, eb) = (a.energy(&q, &qd), b.energy(&q, &qd));
        assert!(
            (ea.total() - eb.total()).abs() <= 1e-12 * ea.total().abs(),
            "{ctx}: energy"
        );
    }
}

#[test]
fn macro_checked_in_and_dynamic_agree() {
    for (end, n) in [(End::Free, 60), (End::Fixed, 80)] {
        let p = CableParams::paper(n, end);
        let dynamic = DynamicCable::new(&p).unwrap();
        let (expanded, checked_in): (Box<dyn CableModel>, Box<dyn CableModel>) = match end {
            End::Free => (
                Box::new(Free60::new(&p).unwrap()),
                Box::new(generated::Cable60::new(&p).unwrap()),
            ),
            End::Fixed => (
                Box::new(Fixed80::new(&p).unwrap()),
                Box::new(generated::Cable80::new(&p).unwrap()),
            ),
        };
        agree(expanded.as_ref(), checked_in.as_ref(), n, 11);
        agree(expanded.as_ref(), &dynamic, n, 12);
        agree(checked_in.as_ref(), &dynamic, n, 13);
    }
}

#[test]
fn wrong_size_or_end_is_an_error() {
    let e = Free60::new(&CableParams::paper(61, End::Free)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "this model is compiled for 60 links, but the parameters have 61"
    );
    let e = Free60::new(&CableParams::paper(60, End::Fixed)).unwrap_err();
    assert!(e.to_string().contains("free end"), "{e}");
}

cable_model!(n = 160, dense = false, name = Fast160);

/// O(n) recursion and dense Cholesky agree at random states of the free end,
/// up to n = 160 (the dense solve's own round-off grows with n; measured ≤ 4e-13).
#[test]
fn recursion_and_dense_solve_agree_up_to_160() {
    let mut worst = 0.0f64;
    for n in [10, 60, 80, 120, 160] {
        let p = CableParams::paper(n, End::Free);
        let mut models: Vec<Box<dyn CableModel>> = vec![Box::new(DynamicCable::new(&p).unwrap())];
        match n {
            10 => models.push(Box::new(Free10::new(&p).unwrap())),
            60 => models.push(Box::new(Free60::new(&p).unwrap())),
            80 => models.push(Box::new(Free80::new(&p).unwrap())),
            160 => models.push(Box::new(Fast160::new(&p).unwrap())),
            _ => {}
        }
        let mut rng = cable_tests::Rng::new(n as u64);
        for _ in 0..20 {
            let (q, qd) = rng.state(n);
            for m in &models {
                let (mut fast, mut dense) = (vec![0.0; n + 1], vec![0.0; n + 1]);
                m.accelerations(0.0, &q, &qd, &mut fast);
                m.accelerations_dense(0.0, &q, &qd, &mut dense).unwrap();
                let e = rel_diff(&fast, &dense);
                worst = worst.max(e);
                assert!(e <= 1e-12, "n={n}: O(n) vs dense {e:e}");
            }
        }
    }
    eprintln!("O(n) vs dense, free end, n ≤ 160: worst {worst:.2e}");
}

/// `DynamicCable`'s `F(q, q̇)` is the generated models' O(n) form, operation
/// for operation: the same bits; its `I(q)` agrees to round-off.
#[test]
fn dynamic_terms_match_the_generated_ones() {
    let mut rng = cable_tests::Rng::new(5);
    for (n, end) in [(10, End::Free), (10, End::Fixed), (60, End::Free)] {
        let p = CableParams::paper(n, end);
        let generated: Box<dyn CableModel> = match (n, end) {
            (10, End::Free) => Box::new(Free10::new(&p).unwrap()),
            (10, End::Fixed) => Box::new(Fixed10::new(&p).unwrap()),
            _ => Box::new(Free60::new(&p).unwrap()),
        };
        let dynamic = DynamicCable::new(&p).unwrap();
        let d = n + 1;
        for _ in 0..10 {
            let (q, qd) = rng.state(n);
            let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
            generated.coriolis(&q, &qd, &mut a);
            dynamic.coriolis(&q, &qd, &mut b);
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.to_bits(), y.to_bits(), "n = {n}: F {x:e} against {y:e}");
            }
            let (mut a, mut b) = (vec![0.0; d * d], vec![0.0; d * d]);
            generated.mass_matrix(&q, &mut a);
            dynamic.mass_matrix(&q, &mut b);
            let e = rel_diff(&a, &b);
            assert!(e <= 1e-14, "n = {n}: I(q) differs by {e:e}");
        }
    }
}
