//! Runs of the spatial model that check what follows from its definitions
//! (docs/model3d.md): energy, rotation about z, and no singular configuration.

use cable_runtime::integrate::{Integrator, Stats};
use cable_runtime::model::params::{DragLaw, Motion, Path};
use cable_runtime::simulate::{Frame, Schedule};
use cable_runtime::space::{self, DynamicCable3, SpatialCable};
use cable_runtime::{CableParams, Current, End, Forcing, Wave, Waves};

/// The paper's cable in `n` links, free end.
fn paper(n: usize) -> CableParams {
    CableParams::paper(n, End::Free)
}

/// A quarter-turn helix inclined `tilt` from the vertical (the oblique
/// reference's start, any `n`), at rest.
fn helix(n: usize, tilt: f64) -> (Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; 3];
    for i in 0..n {
        let phi = std::f64::consts::FRAC_PI_2 * i as f64 / (n - 1).max(1) as f64;
        q.extend([tilt.sin() * phi.cos(), tilt.sin() * phi.sin(), -tilt.cos()]);
    }
    (q.clone(), vec![0.0; q.len()])
}

fn run(
    p: &CableParams,
    q: &[f64],
    qd: &[f64],
    duration: f64,
    integrator: &Integrator,
    mut each: impl FnMut(&Frame<'_, 3>),
) -> Stats {
    let model = DynamicCable3::new(p).unwrap();
    space::run(
        &model,
        integrator,
        Schedule {
            duration,
            frame_dt: 0.5,
        },
        q,
        qd,
        |f| -> Result<(), ()> {
            each(&f);
            Ok(())
        },
    )
    .unwrap()
}

/// With dampers, drag and forcing off, `T + V` of a genuinely 3D swing is
/// constant to 1e-9 of its range over 60 s at tolerance 1e-12.
#[test]
fn a_conservative_swing_keeps_its_energy() {
    let mut p = paper(12);
    for l in &mut p.links {
        l.damping = 0.0;
        l.drag = 0.0;
    }
    p.platform.damping = 0.0;
    let (q, qd) = helix(12, 1.0);
    let mut first = None;
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    run(&p, &q, &qd, 60.0, &Integrator::dop853(1e-12, 1e-12), |f| {
        let e = f.energy.total();
        let e0 = *first.get_or_insert(e);
        worst = worst.max((e - e0).abs());
        scale = scale
            .max(f.energy.kinetic.abs())
            .max(f.energy.potential.abs());
    });
    eprintln!("conservative: drift {:.2e} of {scale:.3e} J", worst / scale);
    assert!(worst <= 1e-9 * scale, "drift {worst:e} J of {scale:e}");
}

/// With every term on (dampers, the paper's drag, forcing; then Morison in
/// a current with added mass, which can put energy in), kinetic + potential
/// + dissipated stays constant.
#[test]
fn kinetic_plus_potential_plus_dissipated_is_constant() {
    let mut paper_case = paper(10);
    paper_case.platform.forcing = Forcing::Harmonic {
        amplitude: 2e4,
        omega: 0.7,
        phase: 0.3,
    };
    let mut ocean = paper(10);
    ocean.hydro.drag = DragLaw::Morison {
        normal: 1.2,
        tangential: 0.01,
    };
    ocean.hydro.current = Current {
        surface: 0.8,
        shear: -0.002,
        heading: 0.7,
    };
    for l in &mut ocean.links {
        l.added_mass = 0.8 * l.mass;
    }
    ocean.terminal.drag_area = 0.4;
    ocean.terminal.added_mass = 20.0;
    for (name, p) in [("paper", paper_case), ("ocean", ocean)] {
        let (q, qd) = helix(10, 0.8);
        let mut first = None;
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        run(&p, &q, &qd, 30.0, &Integrator::dop853(1e-11, 1e-11), |f| {
            let e = f.energy.total() + f.dissipated;
            let e0 = *first.get_or_insert(e);
            worst = worst.max((e - e0).abs());
            scale = scale
                .max(f.energy.kinetic.abs())
                .max(f.energy.potential.abs());
        });
        eprintln!("{name}: balance {:.2e} of {scale:.3e} J", worst / scale);
        assert!(worst <= 1e-8 * scale, "{name}: {worst:e} J of {scale:e}");
    }
}

/// `v` turned by `a` about z.
fn turn(v: [f64; 3], a: f64) -> [f64; 3] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

fn turn_state(q: &[f64], a: f64) -> Vec<f64> {
    q.chunks(3)
        .flat_map(|v| turn([v[0], v[1], v[2]], a))
        .collect()
}

/// A surge and sway signal pair turned by `a`: `x' = c x − s y`, `y' = s x + c y`.
fn turned_signals(surge: &Waves, sway: &Waves, heave: &Waves, a: f64) -> Path {
    let (s, c) = a.sin_cos();
    let mix = |kx: f64, ky: f64| {
        let mut w: Vec<Wave> = surge.scaled(kx).components().to_vec();
        w.extend(sway.scaled(ky).components());
        Waves::new(w)
    };
    Path::Signals {
        surge: mix(c, -s),
        sway: mix(s, c),
        heave: heave.clone(),
    }
}

/// Directions, the current's heading and a prescribed path turned by 40°
/// about z: the motion turns with them, within 1e-8 m.
#[test]
fn a_turned_scenario_moves_turned() {
    let angle = 40f64.to_radians();
    let mut p = paper(8);
    p.hydro.drag = DragLaw::Morison {
        normal: 1.2,
        tangential: 0.008,
    };
    p.hydro.current = Current {
        surface: 0.7,
        shear: -0.003,
        heading: 0.4,
    };
    for l in &mut p.links {
        l.added_mass = l.mass;
    }
    let (surge, sway, heave) = (
        Waves::regular(2.0, 0.6, 0.0),
        Waves::regular(0.5, 0.9, 0.4),
        Waves::regular(0.8, 0.75, 0.0),
    );
    p.platform.motion = Motion::Path(Path::Signals {
        surge: surge.clone(),
        sway: sway.clone(),
        heave: heave.clone(),
    });
    let mut turned = p.clone();
    turned.hydro.current.heading += angle;
    turned.platform.motion = Motion::Path(turned_signals(&surge, &sway, &heave, angle));
    let (mut q, mut qd) = helix(8, 0.9);
    let path = |p: &CableParams| match &p.platform.motion {
        Motion::Path(path) => (path.position(0.0), path.velocity(0.0)),
        _ => unreachable!(),
    };
    let (p0, v0) = path(&p);
    q[..3].copy_from_slice(&p0);
    qd[..3].copy_from_slice(&v0);
    let (q_t, qd_t) = (turn_state(&q, angle), turn_state(&qd, angle));
    // Tight: the two runs' step sequences differ, so their integration
    // errors do (1.4e-8 m at 1e-11).
    let integrator = Integrator::dop853(1e-13, 1e-13);
    let mut want = Vec::new();
    run(&p, &q, &qd, 20.0, &integrator, |f| {
        want.push(f.nodes.iter().map(|&v| turn(v, angle)).collect::<Vec<_>>())
    });
    let (mut k, mut worst) = (0, 0.0f64);
    run(&turned, &q_t, &qd_t, 20.0, &integrator, |f| {
        for (a, b) in f.nodes.iter().zip(&want[k]) {
            for i in 0..3 {
                worst = worst.max((a[i] - b[i]).abs());
            }
        }
        k += 1;
    });
    eprintln!("turned by 40°: {worst:.2e} m");
    assert_eq!(k, want.len());
    assert!(worst <= 1e-8, "{worst:e} m");
}

/// The configurations a chart of angles would find singular are ordinary
/// here: each runs at the default tolerances (DOPRI5 1e-7) without the step
/// collapsing. Returns the step statistics for the notes.
fn runs_smoothly(name: &str, p: &CableParams, q: &[f64], qd: &[f64]) {
    let stats = run(p, q, qd, 20.0, &Integrator::dopri5(1e-7, 1e-7), |f| {
        assert!(f.nodes.iter().all(|v| v.iter().all(|x| x.is_finite())));
    });
    eprintln!("{name}: {stats:?}");
    // The planar paper-free run takes ~1 300 steps in 20 s at these
    // tolerances (its joint stiffness sets the step); a collapsing step
    // would take orders of magnitude more.
    assert!(stats.accepted < 20_000, "{name}: {stats:?}");
}

#[test]
fn no_configuration_is_singular() {
    let n = 20;
    let p = paper(n);
    let (q, qd) = helix(n, 1.0);
    runs_smoothly("helix", &p, &q, &qd);
    // An L whose lower half turns 90° out of the plane of the upper half.
    let mut q = vec![0.0; 3];
    for i in 0..n {
        q.extend(if i < n / 2 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        });
    }
    runs_smoothly("out-of-plane L", &p, &q, &vec![0.0; q.len()]);
    // Hanging straight down and pushed sideways, out of the x–z plane.
    let mut q = vec![0.0; 3];
    let mut qd = vec![0.0; 3];
    for i in 0..n {
        q.extend([0.0, 0.0, -1.0]);
        let v = 0.05 * (i + 1) as f64 / n as f64;
        qd.extend([0.6 * v, v, 0.0]);
    }
    runs_smoothly("hanging, pushed sideways", &p, &q, &qd);
    // Lying horizontal (every link at e_z = 0, where the tangent basis switches).
    let mut q = vec![0.0; 3];
    for i in 0..n {
        let a = 0.3 * i as f64 / n as f64;
        q.extend([a.cos(), a.sin(), 0.0]);
    }
    runs_smoothly("horizontal", &p, &q, &vec![0.0; q.len()]);
}

#[test]
fn the_model_reports_its_coordinates() {
    let m = DynamicCable3::new(&paper(5)).unwrap();
    assert_eq!(m.coordinates(), 18);
    assert_eq!(m.links(), 5);
}
