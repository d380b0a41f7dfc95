//! The seabed's stiff contact in the implicit integrator: the exact
//! derivatives of the contact's generalised forces that its Newton matrix
//! takes, and runs that step onto the bed at touchdowns.

use cable_runtime::CableParams;
use cable_runtime::End;
use cable_runtime::model::params::Seabed;
use cable_runtime::physics::contact::PlanarChain;
use cable_tests::{Rng, steel_line};

/// A line of `n` links sloping down onto a bed so that its last third
/// penetrates it by up to a few millimetres, moving at random rates.
fn on_the_bed(n: usize, rng: &mut Rng) -> (CableParams, Vec<f64>, Vec<f64>) {
    let mut p = steel_line(n, 60.0);
    p.end = End::Free;
    let mut bed = Seabed {
        depth: 0.0,
        slope: [0.05, 0.0],
        friction: 0.6,
        friction_axial: 0.4,
        ..Seabed::default()
    };
    let mut q = vec![0.3 * (rng.unit() - 0.5)];
    q.extend((0..n).map(|i| 0.9 + 0.6 * i as f64 / n as f64 + 0.05 * rng.unit()));
    // The bed through the node two thirds down, so that later nodes are in it.
    let (mut x, mut z) = (0.0, -q[0]);
    let l = p.links[0].length;
    for th in &q[1..=2 * n / 3] {
        x += l * th.sin();
        z -= l * th.cos();
    }
    bed.depth = -(z - bed.slope[0] * x) - 0.001;
    p.seabed = Some(bed);
    // Rates: some nodes slide fast, some within the friction's band.
    let qd = (0..=n)
        .map(|i| if i % 3 == 0 { 1e-4 } else { 0.02 } * (rng.unit() - 0.5))
        .collect();
    (p, q, qd)
}

fn forces(p: &CableParams, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let n = p.n();
    let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 1..=n {
        (s[i], c[i]) = q[i].sin_cos();
    }
    let mut out = vec![0.0; n + 1];
    let mut buf = vec![0.0; 2 * n];
    PlanarChain::of(p).add_generalised_forces(
        p.seabed.as_ref().unwrap(),
        q,
        qd,
        &s,
        &c,
        &mut buf,
        &mut out,
    );
    out
}

/// `∂Q/∂q` and `∂Q/∂q̇` against central differences at states where nodes
/// are off the bed, in it, sliding and within the friction's smoothing band.
#[test]
fn the_contact_force_jacobian_is_exact() {
    let mut rng = Rng::new(7);
    for _ in 0..5 {
        let n = 12;
        let (p, q, qd) = on_the_bed(n, &mut rng);
        let dof = n + 1;
        let (mut dq, mut dqd) = (vec![0.0; dof * dof], vec![0.0; dof * dof]);
        PlanarChain::of(&p).force_jacobian(p.seabed.as_ref().unwrap(), &q, &qd, &mut dq, &mut dqd);
        let scale = dq.iter().chain(&dqd).fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1e3, "no node in contact: {scale}");
        for b in 0..dof {
            for (rates, h) in [(false, 1e-7), (true, 1e-9)] {
                let (mut up, mut down) = ((q.clone(), qd.clone()), (q.clone(), qd.clone()));
                if rates {
                    up.1[b] += h;
                    down.1[b] -= h;
                } else {
                    up.0[b] += h;
                    down.0[b] -= h;
                }
                let (fu, fd) = (forces(&p, &up.0, &up.1), forces(&p, &down.0, &down.1));
                for a in 0..dof {
                    let want = (fu[a] - fd[a]) / (2.0 * h);
                    let got = if rates {
                        dqd[a * dof + b]
                    } else {
                        dq[a * dof + b]
                    };
                    assert!(
                        (got - want).abs() <= 1e-5 * scale,
                        "{} [{a}][{b}]: {got} against {want}",
                        if rates { "dQ/dqd" } else { "dQ/dq" }
                    );
                }
            }
        }
    }
}

/// The kink functions the implicit integrator searches when Newton fails:
/// each grounded node's contact pressure before `max(0, ·)`, `k_b δ + c_b δ̇`,
/// with `δ̇` here by central differences of the penetrations along the
/// motion, and NaN for the nodes above the bed.
#[test]
fn the_kink_functions_are_the_grounded_nodes_pressures() {
    use cable_runtime::physics::contact::{planar_penetrations, planar_pressures};
    let mut rng = Rng::new(11);
    for _ in 0..5 {
        let (p, q, qd) = on_the_bed(30, &mut rng);
        let bed = p.seabed.unwrap();
        let n = p.n();
        let (mut delta, mut ahead, mut behind) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        planar_penetrations(&p, &q, &mut delta);
        let eps = 1e-6;
        let moved = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
        planar_penetrations(&p, &moved(eps), &mut ahead);
        planar_penetrations(&p, &moved(-eps), &mut behind);
        let mut sigma = vec![0.0; n];
        planar_pressures(&p, &q, &qd, &mut sigma);
        let mut grounded = 0;
        for j in 0..n {
            if delta[j] <= 0.0 {
                assert!(
                    sigma[j].is_nan(),
                    "node {}: {} above the bed",
                    j + 1,
                    sigma[j]
                );
                continue;
            }
            grounded += 1;
            let rate = (ahead[j] - behind[j]) / (2.0 * eps);
            let want = bed.stiffness * delta[j] + bed.damping * rate;
            let scale = bed.stiffness * delta[j] + bed.damping * rate.abs();
            assert!(
                (sigma[j] - want).abs() <= 1e-6 * scale,
                "node {}: {} against {want}",
                j + 1,
                sigma[j]
            );
        }
        assert!(grounded >= 5 && grounded < n, "{grounded} of {n} grounded");
    }
}

/// The 3D run's switching and kink functions are the planar run's on the
/// same line in the `x–z` plane: each node's penetration, and its pressure
/// before `max(0, ·)` (NaN above the bed), to rounding.
#[test]
fn the_3d_contact_functions_are_the_planar_ones_in_the_plane() {
    use cable_runtime::physics::contact::{planar_penetrations, planar_pressures};
    use cable_runtime::space::{from_planar, node_contact};
    let mut rng = Rng::new(13);
    for _ in 0..5 {
        let (p, q, qd) = on_the_bed(30, &mut rng);
        let n = p.n();
        let (mut d2, mut s2) = (vec![0.0; n], vec![0.0; n]);
        planar_penetrations(&p, &q, &mut d2);
        planar_pressures(&p, &q, &qd, &mut s2);
        let (q3, qd3) = from_planar(&q, &qd);
        let (mut d3, mut s3) = (vec![0.0; n], vec![0.0; n]);
        node_contact(&p, &q3, Some(&qd3), &mut d3, &mut s3);
        let bed = p.seabed.unwrap();
        let mut grounded = 0;
        for j in 0..n {
            assert!(
                (d3[j] - d2[j]).abs() <= 1e-12,
                "node {}: δ {} against {}",
                j + 1,
                d3[j],
                d2[j]
            );
            if s2[j].is_nan() {
                assert!(s3[j].is_nan(), "node {}: {} above the bed", j + 1, s3[j]);
                continue;
            }
            grounded += 1;
            let scale = bed.stiffness * d2[j].abs() + bed.damping * 1e-2;
            assert!(
                (s3[j] - s2[j]).abs() <= 1e-9 * scale,
                "node {}: {} against {}",
                j + 1,
                s3[j],
                s2[j]
            );
        }
        // Without rates only the penetrations are formed.
        let mut d0 = vec![0.0; n];
        node_contact(&p, &q3, None, &mut d0, &mut []);
        assert_eq!(d0, d3);
        assert!(grounded >= 5, "{grounded} grounded");
    }
}
