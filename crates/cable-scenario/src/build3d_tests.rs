use std::f64::consts::{FRAC_PI_2, PI};

use cable_runtime::model::params::Motion;

use super::*;
use crate::schema::{DragModel, HarmonicSpec};

fn preset(name: &str) -> Scenario {
    Scenario::preset(name).unwrap_or_else(|| panic!("{name}"))
}

fn spatial(name: &str) -> Scenario {
    let mut s = preset(name);
    s.dimensions = 3;
    s
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// Link `i`'s (1-based) direction and rate in a 3D state.
fn link(v: &[f64], i: usize) -> [f64; 3] {
    [v[3 * i], v[3 * i + 1], v[3 * i + 2]]
}

#[test]
fn unit_directions_are_scaled_safely() {
    assert_eq!(unit_direction(&[0.0, 3.0, -4.0]), Ok([0.0, 0.6, -0.8]));
    assert_eq!(unit_direction(&[5e-324, 0.0, 0.0]), Ok([1.0, 0.0, 0.0]));
    assert_eq!(unit_direction(&[1e308, 1e308, 0.0]).map(|e| e[2]), Ok(0.0));
    assert!(unit_direction(&[0.0, -0.0, 0.0]).is_err());
    assert!(unit_direction(&[1.0, 2.0]).is_err());
    assert!(unit_direction(&[1.0, f64::NEG_INFINITY, 0.0]).is_err());
}

#[test]
fn folds_are_bends_of_exactly_180_degrees() {
    assert_eq!(folds(&[[0.0, 0.0, 1.0]]), [1]);
    assert_eq!(folds(&[[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]]), [2]);
    assert_eq!(
        folds(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        Vec::<usize>::new()
    );
    let h = 0.5f64.sqrt();
    assert_eq!(folds(&[[h, h, 0.0], [-h, -h, 0.0], [h, h, 0.0]]), [2, 3]);
    assert!(same_heading(90.0, -270.0) && same_heading(0.0, 720.0));
    assert!(!same_heading(90.0, 90.001));
}

#[test]
fn a_planar_preset_in_3d_starts_as_its_planar_state_mapped() {
    for name in ["paper-free", "paper-fixed", "tether-current"] {
        let s = spatial(name);
        assert_eq!(s.dimensions(), 3);
        let (q, qd) = s.initial_state().unwrap();
        let (q3, qd3) = from_planar(&q, &qd);
        assert_eq!(s.initial_state_3d().unwrap(), (q3, qd3), "{name}");
        let p = s.params().unwrap();
        assert_eq!(p, preset(name).params().unwrap(), "{name}");
        assert_eq!(
            s.anchor_3d(),
            s.anchor().map(|[x, z]| [x, 0.0, z]),
            "{name}"
        );
    }
    // paper-fixed's L ends 120 m out and 120 m down, to rounding.
    let a = spatial("paper-fixed").anchor_3d().unwrap();
    assert!(close(&a, &[120.0, 0.0, -120.0], 1e-9), "{a:?}");
}

#[test]
fn a_heading_turns_the_planar_shape_and_its_anchor_about_z() {
    let mut s = spatial("paper-fixed");
    s.initial.heading = Some(90.0);
    let mut free = s.clone();
    free.end = preset("paper-free").end;
    free.initial.angle_rate = 0.2;
    let (q, qd) = free.initial_state_3d().unwrap();
    // The L: horizontal links along +y now, then straight down.
    assert!(close(&link(&q, 1), &[0.0, 1.0, 0.0], 1e-15));
    assert!(close(&link(&q, 80), &[0.0, 0.0, -1.0], 1e-15));
    // θ̇ turns each link in its vertical plane, now the y–z plane (of a
    // free end: a fixed one's anchor would hold the L still).
    assert!(close(&link(&qd, 1), &[0.0, 0.0, 0.2], 1e-15));
    assert!(close(&link(&qd, 80), &[0.0, 0.2, 0.0], 1e-15));
    let a = s.anchor_3d().unwrap();
    assert!(close(&a, &[0.0, 120.0, -120.0], 1e-9), "{a:?}");
}

#[test]
fn a_swing_turns_every_link_about_the_vertical() {
    let mut s = spatial("paper-free");
    s.initial.heading = Some(30.0);
    s.initial.swing_rate = 0.01;
    s.initial.angle_rate = 0.5;
    let (q, qd) = s.initial_state_3d().unwrap();
    let psi = 30f64.to_radians();
    for i in 1..=60 {
        let e = link(&q, i);
        assert!(close(&e, &[psi.cos(), psi.sin(), 0.0], 1e-15), "{e:?}");
        // θ̇ = 0.5 tips the horizontal link down; the swing turns it sideways.
        let want = [-0.01 * psi.sin(), 0.01 * psi.cos(), 0.5];
        assert!(close(&link(&qd, i), &want, 1e-15), "{:?}", link(&qd, i));
    }
    assert_eq!(preset("paper-free-3d").initial.swing_rate, 0.01);
}

#[test]
fn directions_are_normalised_and_start_from_initial_y() {
    let mut s = spatial("paper-fixed");
    s.cable.links = 3;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![
        vec![0.0, 3.0, -4.0],
        vec![2.0, 0.0, 0.0],
        vec![0.0, 0.0, -0.5],
    ];
    s.initial.y = 0.5;
    s.initial.y_rate = -0.1;
    s.initial.swing_rate = 1.0;
    s.initial.angle_rate = 0.0;
    assert_eq!(s.validate(), Ok(()));
    let (q, qd) = s.initial_state_3d().unwrap();
    assert_eq!(
        q,
        [
            0.0, 0.0, -0.5, 0.0, 0.6, -0.8, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0
        ]
    );
    // The rates as given on a free end; a fixed one's anchor is held.
    let mut free = s.clone();
    free.end = preset("paper-free").end;
    assert_eq!(
        free.initial_state_3d().unwrap().1,
        [0.0, 0.0, 0.1, -0.6, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    );
    let (v, _) = s.end_velocity(&q, &qd);
    assert!(
        v.iter().all(|x| x.abs() < 1e-12),
        "the anchor moves at {v:?}"
    );
    // 80 m links: the end 80 m along each direction from the hang-off.
    let a = s.anchor_3d().unwrap();
    assert!(close(&a, &[80.0, 48.0, -0.5 - 64.0 - 80.0], 1e-12), "{a:?}");
    assert_eq!(s.anchor(), Some([a[0], a[2]]));
    // Out of the x–z plane there is no planar state.
    assert!(s.initial_state().is_err());
    s.initial.directions[0] = vec![3.0, 0.0, -4.0];
    let (q, _) = s.initial_state().unwrap();
    assert!(
        close(&q[1..], &[0.6f64.atan2(0.8), FRAC_PI_2, 0.0], 1e-15),
        "{q:?}"
    );
}

#[test]
fn surge_and_heave_make_a_path_that_starts_the_hang_off() {
    let s = preset("tether-crossflow");
    assert_eq!(s.dimensions(), 3);
    let p = s.params().unwrap();
    assert_eq!(p.hydro.current.heading, FRAC_PI_2);
    let Motion::Path(path) = &p.platform.motion else {
        panic!("{:?}", p.platform.motion);
    };
    let (w1, w2) = (2.0 * PI / 10.0, 2.0 * PI / 8.0);
    assert!(close(&path.velocity(0.0), &[2.0 * w1, 0.0, -w2], 1e-15));
    assert!(close(
        &path.position(2.5),
        &[2.0, 0.0, -(2.5 * w2).sin()],
        1e-15
    ));
    assert!(p.validate().is_ok() && p.validate_planar().is_err());
    let (q, qd) = s.initial_state_3d().unwrap();
    assert_eq!(q.len(), 3 * 51);
    assert_eq!(&q[..3], &[0.0, 0.0, 0.0]);
    assert!(close(&qd[..3], &[2.0 * w1, 0.0, -w2], 1e-15));
    assert!(close(&q[3..6], &[0.0, 0.0, -1.0], 0.0));
    assert!(qd[3..].iter().all(|v| *v == 0.0));
    // Sway alone, with a phase.
    let mut s = s;
    s.platform.surge = None;
    s.platform.heave = None;
    s.platform.sway = Some(HeaveSpec::Harmonic(HarmonicSpec {
        amplitude: 3.0,
        omega: 1.0,
        phase: FRAC_PI_2,
    }));
    let (q, _) = s.initial_state_3d().unwrap();
    assert!(close(&q[..3], &[0.0, 3.0, 0.0], 1e-15), "{:?}", &q[..3]);
}

#[test]
fn a_heave_alone_stays_the_planar_prescribed_heave_in_3d() {
    let mut s = spatial("tether-current");
    s.platform.motion = PlatformMotion::Prescribed;
    s.platform.heave = Some(HeaveSpec::Harmonic(HarmonicSpec {
        amplitude: 1.0,
        omega: 0.8,
        phase: FRAC_PI_2,
    }));
    let p = s.params().unwrap();
    assert!(matches!(p.platform.motion, Motion::Prescribed(_)));
    assert!(p.validate_planar().is_ok());
    let (q, qd) = s.initial_state_3d().unwrap();
    assert!(close(&q[..3], &[0.0, 0.0, -1.0], 1e-15));
    assert!(close(&qd[..3], &[0.0, 0.0, 0.0], 1e-15));
}

#[test]
fn a_track_file_is_the_path() {
    let dir = std::env::temp_dir().join(format!("cable-scenario-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("t.csv"),
        "t,x,y,z\n-1,0,0,0\n0,1,2,-3\n100,1,2,-3\n",
    )
    .unwrap();
    let mut s = preset("tether-crossflow");
    s.platform.surge = None;
    s.platform.heave = None;
    s.platform.track = Some("t.csv".into());
    s.source_dir = Some(dir.clone());
    assert_eq!(s.validate(), Ok(()));
    let p = s.params().unwrap();
    assert!(matches!(p.platform.motion, Motion::Path(Path::Track(_))));
    let (q, _) = s.initial_state_3d().unwrap();
    assert!(close(&q[..3], &[1.0, 2.0, -3.0], 1e-12), "{:?}", &q[..3]);
    // Written back as given, relative.
    assert!(s.to_toml().contains("track = \"t.csv\""));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_static_shape_in_3d_is_the_planar_equilibrium_turned_downstream() {
    let mut s = spatial("tether-current");
    s.initial.shape = Shape::Static;
    s.water.current_heading = 90.0;
    let planar = {
        let mut p = s.clone();
        p.water.current_heading = 0.0;
        let (q, qd) = p.initial_state().unwrap();
        from_planar(&q, &qd)
    };
    assert_eq!(s.shape_heading(), 90.0);
    let (q, qd) = s.initial_state_3d().unwrap();
    for i in 1..=50 {
        let (e, f) = (link(&q, i), link(&planar.0, i));
        assert!(close(&e, &[-f[1], f[0], f[2]], 1e-15), "{i}: {e:?} {f:?}");
        // Downstream is +y.
        assert!(e[1] > 0.0 && e[0].abs() < 1e-15, "{i}: {e:?}");
    }
    assert_eq!(&q[..3], &planar.0[..3]);
    assert_eq!(qd, planar.1);
    // Still water: initial.heading turns it.
    s.water.current = 0.0;
    s.initial.heading = Some(45.0);
    assert_eq!(s.shape_heading(), 45.0);
    // The paper's drag sees no current: the heading is free.
    let mut s = spatial("tether-current");
    s.drag = crate::schema::Drag::of(DragModel::Paper);
    s.initial.shape = Shape::Static;
    assert!(!s.has_current());
}

#[test]
fn a_fixed_end_s_static_shape_off_the_current_s_plane_is_solved_in_space() {
    let mut s = spatial("paper-fixed");
    s.cable.links = 20;
    s.initial.shape = Shape::Static;
    s.initial.anchor = Some([120.0, -120.0]);
    s.drag = crate::schema::Drag::of(DragModel::Morison);
    s.water.current = 0.2;
    s.water.current_heading = -90.0;
    // The plane follows the current: the anchor at −y.
    let a = s.anchor_3d().unwrap();
    assert!(close(&a, &[0.0, -120.0, -120.0], 1e-12), "{a:?}");
    let (q, _) = s.initial_state_3d().unwrap();
    let l = 240.0 / 20.0;
    let end: Vec<f64> = (0..3)
        .map(|k| q[k] + (1..=20).map(|i| l * q[3 * i + k]).sum::<f64>())
        .collect();
    assert!(close(&end, &a, 1e-6), "{end:?} {a:?}");
    assert!(!s.static_leaves_plane());
    // Anchored along +x, the current across toward −y: the shape leaves
    // its plane downstream, its end held at the anchor.
    s.initial.heading = Some(0.0);
    assert!(s.static_leaves_plane());
    let a = s.anchor_3d().unwrap();
    assert!(close(&a, &[120.0, 0.0, -120.0], 1e-12), "{a:?}");
    let (q, qd) = s.initial_state_3d().unwrap();
    assert!(qd.iter().all(|&v| v == 0.0));
    let mut end = [q[0], q[1], q[2]];
    let mut downstream = 0.0f64;
    for i in 1..=20 {
        (0..3).for_each(|k| end[k] += l * q[3 * i + k]);
        downstream = downstream.min(end[1]);
    }
    assert!(close(&end, &a, 1e-8), "{end:?} {a:?}");
    assert!(downstream < -0.1, "{downstream}");
}

#[test]
fn the_3d_keys_round_trip_through_toml() {
    let mut s = spatial("paper-fixed");
    s.cable.links = 2;
    s.initial.shape = Shape::Directions;
    s.initial.directions = vec![vec![1.0, 2.0, -3.0], vec![0.0, -1.0, 0.0]];
    s.initial.swing_rate = -0.25;
    s.water.current_heading = 12.5;
    s.platform.motion = PlatformMotion::Prescribed;
    let h = HarmonicSpec {
        amplitude: 1.0,
        omega: 0.5,
        phase: 0.25,
    };
    s.platform.surge = Some(HeaveSpec::Harmonic(h));
    s.platform.sway = Some(HeaveSpec::Harmonic(HarmonicSpec { phase: 1.0, ..h }));
    s.platform.heave = Some(HeaveSpec::Harmonic(HarmonicSpec { omega: 2.0, ..h }));
    assert_eq!(s.validate(), Ok(()));
    let text = s.to_toml();
    assert!(
        text.starts_with("name = \"paper-fixed\"\ndimensions = 3\n"),
        "{text}"
    );
    assert_eq!(Scenario::from_toml(&text, "again").unwrap(), s, "{text}");
    s.platform.surge = None;
    s.platform.sway = None;
    s.platform.heave = None;
    s.platform.track = Some("a/b.csv".into());
    s.initial.shape = Shape::L;
    s.initial.directions.clear();
    s.initial.heading = Some(-30.0);
    assert_eq!(Scenario::parse(&s.to_toml(), "again").unwrap(), s);
    // The planar defaults are left out.
    let text = preset("paper-free").to_toml();
    for key in [
        "dimensions",
        "heading",
        "swing_rate",
        "directions",
        "surge",
        "track",
    ] {
        assert!(!text.contains(key), "{key} in\n{text}");
    }
}

/// A fixed end with a prescribed hang-off starts with its anchor at rest:
/// the links' start rates cancel the hang-off's start velocity at the end
/// node, and stay normal to their links.
#[test]
fn a_prescribed_start_leaves_the_anchor_at_rest() {
    let s = preset("mooring-seabed-3d");
    let (q, qd) = s.initial_state_3d().unwrap();
    let n = q.len() / 3 - 1;
    let l = s.cable.length / n as f64;
    let mut v = [qd[0], qd[1], qd[2]];
    assert!(
        v.iter().any(|x| x.abs() > 0.1),
        "the hang-off starts moving: {v:?}"
    );
    for i in 1..=n {
        let (e, u) = (link(&q, i), link(&qd, i));
        assert!((e[0] * u[0] + e[1] * u[1] + e[2] * u[2]).abs() < 1e-12);
        for k in 0..3 {
            v[k] += l * u[k];
        }
    }
    assert!(
        v.iter().all(|x| x.abs() < 1e-12),
        "the anchor moves at {v:?}"
    );
}

/// With a seabed, the links lying on it take no share of holding the
/// anchor: the 23 grounded links of mooring-seabed-3d start at rest (shared
/// over all links, their nodes started into the bed at up to 0.92 m/s), and
/// the 37 suspended ones hold the anchor alone.
#[test]
fn a_line_on_the_bed_starts_at_rest_on_it() {
    let s = preset("mooring-seabed-3d");
    let (q, qd) = s.initial_state_3d().unwrap();
    let n = q.len() / 3 - 1;
    let l = s.cable.length / n as f64;
    let mut v = [qd[0], qd[1], qd[2]];
    let (mut z, mut resting) = (q[2], 0);
    for i in 1..=n {
        let on_the_bed = (z + 100.0).abs() < 1e-9;
        z += l * q[3 * i + 2];
        let u = link(&qd, i);
        if on_the_bed {
            assert_eq!(u, [0.0; 3], "link {i} lies on the bed but moves");
            resting += 1;
        }
        for k in 0..3 {
            v[k] += l * u[k];
        }
        if i == 37 {
            assert!(
                v.iter().all(|x| x.abs() < 1e-12),
                "the touchdown moves at {v:?}"
            );
        }
    }
    assert_eq!(resting, 23);
}

/// A 3D mooring turned to 30° on a bed sloping along its plane solves the
/// planar equilibrium of the unturned one; with a slope across the plane it
/// is solved in space, from the planar one on the slope along it.
#[test]
fn a_sloped_bed_turns_with_the_static_plane() {
    let mut two = preset("mooring-seabed");
    two.initial.shape = Shape::Static;
    two.initial.anchor = Some([200.0, -100.0 + 0.05 * 200.0]);
    two.seabed.as_mut().unwrap().slope = [0.05, 0.0];
    let mut three = two.clone();
    three.dimensions = 3;
    three.initial.heading = Some(30.0);
    let (s, c) = 30f64.to_radians().sin_cos();
    three.seabed.as_mut().unwrap().slope = [0.05 * c, 0.05 * s];
    let slope = three.planar_params().unwrap().seabed.unwrap().slope;
    assert!(
        (slope[0] - 0.05).abs() < 1e-16 && slope[1] == 0.0,
        "{slope:?}"
    );
    let (a, b) = (two.equilibrium().unwrap(), three.equilibrium().unwrap());
    assert!(close(&a.q, &b.q, 1e-12), "{:?} against {:?}", a.q, b.q);
    assert!(!three.static_leaves_plane());
    three.seabed.as_mut().unwrap().slope = [0.05, 0.0];
    assert!(three.static_leaves_plane());
    let slope = three.planar_params().unwrap().seabed.unwrap().slope;
    assert!((slope[0] - 0.05 * c).abs() < 1e-16, "{slope:?}");
}

/// The planar anchor's velocity `(ẋ, ż)`: `ẋ = Σ l cos θ_i θ̇_i`,
/// `ż = −ẏ + Σ l sin θ_i θ̇_i`.
fn planar_end_velocity(s: &Scenario, q: &[f64], qd: &[f64]) -> [f64; 2] {
    let l = s.cable.length / s.cable.links as f64;
    let mut v = [0.0, -qd[0]];
    for i in 1..q.len() {
        let (sn, cs) = q[i].sin_cos();
        v[0] += l * cs * qd[i];
        v[1] += l * sn * qd[i];
    }
    v
}

/// A fixed end given start rates starts with its anchor at rest in the
/// planar model: the hang-off keeps the `ẏ(0)` asked for (paper-fixed's
/// anchor, 8e8 kg, kept it), the links take the smallest correction, and
/// on mooring-seabed's bent line `angle_rate` keeps a share of its turn.
#[test]
fn planar_start_rates_leave_a_fixed_end_s_anchor_at_rest() {
    for (name, y_rate, angle_rate) in [
        ("paper-fixed", 0.5, 0.0),
        ("mooring-seabed", 0.0, 0.01),
        ("mooring-seabed", -0.3, 0.02),
    ] {
        let mut s = preset(name);
        s.initial.y_rate = y_rate;
        s.initial.angle_rate = angle_rate;
        assert_eq!(s.validate(), Ok(()), "{name}");
        let (q, qd) = s.initial_state().unwrap();
        assert_eq!(qd[0], y_rate);
        let v = planar_end_velocity(&s, &q, &qd);
        assert!(
            v.iter().all(|x| x.abs() < 1e-12),
            "{name}, ẏ {y_rate}, θ̇ {angle_rate}: the anchor moves at {v:?}"
        );
        assert!(qd[1..].iter().any(|r| r.abs() > 1e-4), "{name}: {qd:?}");
    }
    // On the L the smallest correction is l t_i · w, t_i = (cos θ_i, sin θ_i):
    // one rate for the links along the surface, one for those hanging.
    let mut s = preset("paper-fixed");
    s.initial.y_rate = 0.5;
    let (_, qd) = s.initial_state().unwrap();
    assert!(qd[1..=40].iter().all(|r| (r - qd[1]).abs() < 1e-15));
    assert!(qd[41..].iter().all(|r| (r - qd[80]).abs() < 1e-15));
    // ż of the anchor: −ẏ + Σ_surface l θ̇ = 0, so θ̇ = 0.5/120 on top.
    assert!(
        (qd[1] - 0.5 / 120.0).abs() < 1e-15 && qd[80].abs() < 1e-15,
        "{qd:?}"
    );
}

/// The 3D model holds the anchor against a swing and against the planar
/// rates alike, and a planar start in 3D is the planar one mapped.
#[test]
fn a_swing_leaves_a_fixed_end_s_anchor_at_rest() {
    let mut s = spatial("paper-fixed");
    s.initial.swing_rate = 0.01;
    s.initial.y_rate = 0.2;
    assert_eq!(s.validate(), Ok(()));
    let (q, qd) = s.initial_state_3d().unwrap();
    let (v, _) = s.end_velocity(&q, &qd);
    assert!(
        v.iter().all(|x| x.abs() < 1e-12),
        "the anchor moves at {v:?}"
    );
    // The links along the surface still swing across the plane, the
    // hanging ones back: the swing of the whole L would carry the anchor.
    assert!(qd[4] > 1e-3 && qd[3 * 80 + 1] < -1e-3, "{qd:?}");

    s.initial.swing_rate = 0.0;
    let (q3, qd3) = s.initial_state_3d().unwrap();
    s.dimensions = 2;
    let (q2, qd2) = s.initial_state().unwrap();
    let (q2, qd2) = from_planar(&q2, &qd2);
    assert!(close(&q3, &q2, 1e-15) && close(&qd3, &qd2, 1e-15));

    let mut bed = spatial("mooring-seabed-3d");
    bed.initial.swing_rate = 0.01;
    assert_eq!(bed.validate(), Ok(()));
    let (q, qd) = bed.initial_state_3d().unwrap();
    let (v, _) = bed.end_velocity(&q, &qd);
    assert!(
        v.iter().all(|x| x.abs() < 1e-12),
        "the anchor moves at {v:?}"
    );
}

/// A start whose anchor cannot be held is refused, naming the rate and the
/// speed it gives the anchor: a straight line turned or moved along itself,
/// and the L turned by `angle_rate`, whose held start would be at rest. A
/// start at rest is left to the bit as it was.
#[test]
fn a_start_that_cannot_hold_its_anchor_is_refused() {
    let mut s = preset("paper-fixed");
    s.initial.shape = Shape::Vertical;
    assert_eq!(s.validate(), Ok(()));
    assert!(s.initial_state().unwrap().1.iter().all(|&v| v == 0.0));
    s.initial.angle_rate = 0.01;
    let problems = s.validate().unwrap_err();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert_eq!(problems[0].field, "initial.angle_rate");
    assert!(
        problems[0]
            .message
            .contains("would start moving at 2.4 m/s")
            && problems[0].message.contains("runs straight"),
        "{problems:?}"
    );
    s.initial.angle_rate = 0.0;
    s.initial.y_rate = 0.5;
    let problems = s.validate().unwrap_err();
    assert_eq!(problems[0].field, "initial.y_rate", "{problems:?}");
    assert!(problems[0].message.contains("at 0.5 m/s"), "{problems:?}");

    let mut s = preset("paper-fixed");
    s.initial.angle_rate = 0.01;
    let problems = s.validate().unwrap_err();
    assert_eq!(problems[0].field, "initial.angle_rate", "{problems:?}");
    assert!(
        problems[0].message.contains("at 1.69706 m/s")
            && problems[0].message.contains("would start at rest"),
        "{problems:?}"
    );
}

/// A static start under a prescribed motion that starts off `y = 0` (the
/// preset's JONSWAP heave starts 0.42 m down, its sway across) is solved with
/// the hang-off at its start, where the run moves it, and the bed where it
/// is: every node of the run's first state lies above the bed or in it by
/// no more than the contact's penetration under the line's weight
/// (`w/(k_b d)`, 0.35 mm), and more than a fifth of the line lies on it.
/// `initial.anchor` moves with the hang-off's start, so it is given 0.42 m
/// up to lie on the bed. Solved with the bed 100 m below the start instead,
/// the grounded part started 0.42 m above it, its last links slanting down.
#[test]
fn a_static_start_under_a_prescribed_motion_lies_on_the_bed() {
    let mut s = preset("mooring-seabed-3d");
    s.initial.shape = Shape::Static;
    let (p0, _) = s.prescribed_start().unwrap().unwrap();
    s.initial.anchor = Some([200.0 - p0[0], -100.0 - p0[2]]);
    let depth = s.seabed.as_ref().unwrap().depth;
    let l = s.cable.length / s.cable.links as f64;
    let check = |nodes: Vec<f64>, what: &str| {
        let deepest = nodes.iter().map(|z| -depth - z).fold(f64::MIN, f64::max);
        let on = nodes.iter().filter(|&&z| z < -depth + 1e-3).count();
        assert!(deepest < 1e-3, "{what}: a node {deepest} m into the bed");
        assert!(
            on as f64 * l > 0.2 * s.cable.length,
            "{what}: {on} nodes on the bed"
        );
    };
    // 3D: the nodes' z from the hang-off's start.
    let (q, _) = s.initial_state_3d().unwrap();
    let mut z = q[2];
    let nodes: Vec<f64> = q[3..]
        .chunks_exact(3)
        .map(|e| {
            z += l * e[2];
            z
        })
        .collect();
    assert!(q[2] < -0.1, "the heave starts the hang-off down: {}", q[2]);
    check(nodes, "3D");
    // The plane: a prescribed heave alone, y(0) > 0 down.
    let mut planar = s.clone();
    planar.dimensions = 2;
    planar.platform.sway = None;
    let (q, _) = planar.initial_state().unwrap();
    let mut z = -q[0];
    let nodes: Vec<f64> = q[1..]
        .iter()
        .map(|th| {
            z -= l * th.cos();
            z
        })
        .collect();
    check(nodes, "2D");
}

/// A bed sloping across the static plane (the current's heading, 90°) is
/// refused with the slope along the plane to use instead, `[0, 0]` here,
/// not its rounding (`cos 90°` is 6e-17).
#[test]
fn the_slope_suggested_along_the_static_plane_is_clean() {
    let mut s = preset("tether-crossflow");
    s.initial.shape = Shape::Static;
    let mut bed = s.seabed.clone().unwrap_or_else(|| {
        crate::Scenario::preset("mooring-seabed")
            .unwrap()
            .seabed
            .unwrap()
    });
    bed.depth = 50.0;
    bed.slope = [0.05, 0.0];
    s.seabed = Some(bed);
    let e = s.initial_state_3d().unwrap_err().to_string();
    assert!(e.contains("slope the bed along the plane, [0, 0]"), "{e}");
}
