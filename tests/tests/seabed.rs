//! The seabed in the 3D model (docs/model3d.md, "Seabed"): contact energy
//! and dissipation balance, and Coulomb friction against its closed form.

use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{Motion, Path, Seabed, Track};
use cable_runtime::simulate::Schedule;
use cable_runtime::space::{self, DynamicCable3, tension};
use cable_runtime::{CableParams, End};

/// The paper's steel in `n` links of `length` m total, no terminal mass.
fn line(n: usize, length: f64) -> CableParams {
    let mut p = CableParams::paper(n, End::Free);
    let l = length / n as f64;
    for k in &mut p.links {
        let scale = l / k.length;
        k.length = l;
        k.mass *= scale;
        k.wet_mass *= scale;
    }
    p.terminal = cable_runtime::Terminal::default();
    p
}

/// Dropped from a slant onto a flat bed with friction off and the contact
/// undamped (the contact damping's force jumps at touchdown, which an
/// adaptive explicit integrator at tight tolerance cannot step across; see
/// the session notes): kinetic + potential (the contact springs' energy
/// included) stays constant.
#[test]
fn contact_keeps_the_energy_balance() {
    let mut p = line(10, 40.0);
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
/// (the lateral law and the linear regime below `v_ε` are tested on the
/// contact law itself, `cable_runtime::physics::seabed`).
#[test]
fn sliding_friction_is_coulomb_along_and_across() {
    let (n, length, v) = (20, 40.0, 0.1);
    for (axial, mu_axial, mu) in [(true, 0.5, 0.8)] {
        let mut p = line(n, length);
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
