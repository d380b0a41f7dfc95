//! The 3D model's modes about a planar equilibrium: the out-of-plane set of
//! `cable_runtime::analysis::modes3` against the hanging chain's in-plane
//! twins and Bessel zeros, and against finite differences of `DynamicCable3`'s
//! own accelerations about a bent equilibrium (free and anchored).

use cable_runtime::analysis::modes::{self, Mode};
use cable_runtime::analysis::modes3::out_of_plane_modes;
use cable_runtime::analysis::statics;
use cable_runtime::model::params::{CableBuilder, Platform, Segment, Terminal};
use cable_runtime::space::{DynamicCable3, SpatialCable, from_planar};
use cable_runtime::{CableParams, End, Forcing, Motion};
use cable_scenario::Scenario;
use nalgebra::DMatrix;

/// The first zeros of J₀.
const J0_ZEROS: [f64; 5] = [
    2.404_825_557_695_773,
    5.520_078_110_286_311,
    8.653_727_912_911_012,
    11.791_534_439_014_281,
    14.930_917_708_487_787,
];

/// The paper's 240 m steel cable hanging free, no joint springs, no
/// terminal mass, from a held platform.
fn hanging_chain(n: usize) -> CableParams {
    CableBuilder::new(End::Free)
        .segment(Segment {
            joint_stiffness: 0.0,
            joint_damping: 0.0,
            ..Segment::paper(n)
        })
        .hang_off(0.0, 0.0)
        .platform(Platform {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: Forcing::None,
            motion: Motion::Fixed,
        })
        .terminal(Terminal::default())
        .build()
        .unwrap()
}

#[test]
fn every_in_plane_mode_of_the_hanging_chain_has_an_out_of_plane_twin() {
    let p = hanging_chain(200);
    let eq = statics::solve(&p, 0.0, None).unwrap();
    let inside = modes::natural_modes(&p, &eq).unwrap();
    let outside = out_of_plane_modes(&p, &eq).unwrap();
    assert_eq!((inside.len(), outside.len()), (200, 200));
    let worst = inside
        .iter()
        .zip(&outside)
        .map(|(a, b)| (b.omega() / a.omega() - 1.0).abs())
        .fold(0.0f64, f64::max);
    let g_w: f64 = 9.81 * (1.0 - 1025.0 / 7850.0);
    let bessel = |k: usize| 0.5 * J0_ZEROS[k] * (g_w / 240.0).sqrt();
    let off: Vec<f64> = (0..5)
        .map(|k| outside[k].omega() / bessel(k) - 1.0)
        .collect();
    eprintln!("twins within {worst:.1e}; out of plane against Bessel: {off:?}");
    assert!(worst <= 1e-9, "{worst:e}");
    for (k, e) in off.iter().enumerate() {
        assert!(e.abs() <= 0.005, "mode {}: {e:e}", k + 1);
    }
}

/// `−∂ψ̈/∂ψ` of `DynamicCable3` at rest about the planar state `q`, by
/// central differences: link `j` turned out of the plane by `±h`, the
/// out-of-plane components `ë_i·ŷ` read back.
fn out_of_plane_jacobian(model: &DynamicCable3, q: &[f64], links: &[usize]) -> DMatrix<f64> {
    let (q3, qd3) = from_planar(q, &vec![0.0; q.len()]);
    let h = 1e-6;
    let mut a = DMatrix::zeros(links.len(), links.len());
    for (col, &j) in links.iter().enumerate() {
        let turned = |sign: f64| {
            let mut s = q3.clone();
            let e = [s[3 * j], s[3 * j + 1], s[3 * j + 2]];
            let (sn, cs) = (sign * h).sin_cos();
            s[3 * j..3 * j + 3].copy_from_slice(&[cs * e[0], sn, cs * e[2]]);
            let mut qdd = vec![0.0; s.len()];
            model.accelerations(0.0, &s, &qd3, &mut qdd);
            qdd
        };
        let (plus, minus) = (turned(1.0), turned(-1.0));
        for (row, &i) in links.iter().enumerate() {
            a[(row, col)] = -(plus[3 * i + 1] - minus[3 * i + 1]) / (2.0 * h);
        }
    }
    a
}

fn eigenvalues(a: DMatrix<f64>) -> Vec<f64> {
    let mut e: Vec<f64> = a.complex_eigenvalues().iter().map(|c| c.re).collect();
    e.sort_by(f64::total_cmp);
    e
}

fn worst(modes: &[Mode], fd: &[f64]) -> f64 {
    modes
        .iter()
        .zip(fd)
        .map(|(m, f)| (m.omega2 / f - 1.0).abs())
        .fold(0.0f64, f64::max)
}

#[test]
fn out_of_plane_modes_match_the_3d_models_accelerations() {
    // In still water a free end hangs straight down; the fixed end's
    // equilibrium, anchored 120 m out, is bent at every joint.
    let mut s = Scenario::preset("paper-free").unwrap();
    s.cable.links = 8;
    let p = s.params().unwrap();
    let eq = s.equilibrium().unwrap();
    let modes = out_of_plane_modes(&p, &eq).unwrap();
    let fd = eigenvalues(out_of_plane_jacobian(
        &DynamicCable3::new(&p).unwrap(),
        &eq.q,
        &(1..=8).collect::<Vec<_>>(),
    ));
    let free = worst(&modes, &fd);
    assert_eq!(modes.len(), 8);

    let mut s = Scenario::preset("paper-fixed").unwrap();
    s.cable.links = 8;
    let p = s.params().unwrap();
    let eq = s.equilibrium().unwrap();
    let modes = out_of_plane_modes(&p, &eq).unwrap();
    assert_eq!(modes.len(), 7, "the held end node removes one motion");
    let fd = eigenvalues(out_of_plane_jacobian(
        &DynamicCable3::new(&p).unwrap(),
        &eq.q,
        &(1..=8).collect::<Vec<_>>(),
    ));
    // The 8e8 kg anchor's own out-of-plane swing sits at ω² ≈ 0.
    let (anchor, cable) = fd.split_at(1);
    let fixed = worst(&modes, cable);
    eprintln!(
        "out of plane vs finite differences: free {free:.1e}, fixed {fixed:.1e} (anchor ω² {anchor:?})"
    );
    assert!(free <= 1e-6, "{free:e}");
    assert!(anchor[0].abs() <= 1e-5, "{anchor:?}");
    assert!(fixed <= 1e-4, "{fixed:e}");
    let _ = SpatialCable::links(&DynamicCable3::new(&p).unwrap());
}

/// `Scenario::equilibrium` in 3D asks the modes out of the solving plane too:
/// `mooring-seabed-3d`'s line near slack (1 m beyond the line hanging
/// straight down onto the bed) pushes its grounded part into the anchor, a
/// stretch in compression on the frictionless bed of the static solve that
/// balances in its plane but buckles sideways. Its planar twin is stable, as
/// is the preset's own anchor 200 m out, in 3D.
#[test]
fn a_3d_equilibrium_that_buckles_out_of_its_plane_is_unstable() {
    let mut three = Scenario::preset("mooring-seabed-3d").unwrap();
    let ([_, _, z0], _) = three
        .prescribed_start()
        .unwrap()
        .expect("a prescribed heave");
    three.initial.shape = cable_scenario::Shape::Static;
    three.initial.angles.clear();
    // The anchor is measured from the hang-off's start, in 2D as in 3D.
    let stable_at = |s: &Scenario, x: f64| {
        let mut s = s.clone();
        s.initial.anchor = Some([x, -100.0 - z0]);
        s.validate().unwrap();
        let eq = s.equilibrium().unwrap();
        let p = s.planar_params().unwrap();
        let sideways = cable_runtime::analysis::modes3::out_of_plane_instability(&p, &eq);
        (eq.stable, sideways)
    };
    let (near, omega2) = stable_at(&three, 141.0);
    eprintln!("near slack in 3D: stable {near}, out-of-plane ω² {omega2:?}");
    assert!(
        !near && omega2.is_some_and(|w| w < 0.0),
        "{near} {omega2:?}"
    );
    let mut two = three.clone();
    two.dimensions = 2;
    two.platform.sway = None;
    assert!(stable_at(&two, 141.0).0, "the planar twin");
    assert_eq!(stable_at(&three, 200.0), (true, None));
}

/// A free line whose end lies on a frictionless flat bed (`paper-free-3d`'s
/// 240 m line and 60 kg end over a bed 230 m down, its last ~10 m on the
/// bottom) may turn about the vertical for nothing: a neutral mode. The eigen
/// solver gave it as ω² = −2e-12 rad²/s², which `cable modes` called an
/// instability while `cable static` said stable. Within the rounding of the
/// largest ω² it is 0, and the equilibrium is stable in both.
#[test]
fn a_line_laid_on_a_frictionless_bed_turns_about_the_vertical_for_nothing() {
    let mut s = Scenario::preset("paper-free-3d").unwrap();
    s.initial.shape = cable_scenario::Shape::Static;
    s.initial.angles.clear();
    s.initial.directions.clear();
    s.seabed = Some(cable_scenario::schema::SeabedSpec {
        depth: 230.0,
        slope: [0.0, 0.0],
        stiffness: 3e6,
        damping: 3e5,
        friction: 0.5,
        friction_axial: None,
        friction_velocity: 0.01,
    });
    s.validate().unwrap();
    let eq = s.equilibrium().unwrap();
    let p = s.planar_params().unwrap();
    let modes = out_of_plane_modes(&p, &eq).unwrap();
    let (lowest, next) = (modes[0].omega2, modes[1].omega2);
    eprintln!("out of the plane: ω² {lowest:e}, then {next:e} rad²/s²");
    assert!(eq.stable);
    assert_eq!(lowest, 0.0, "the neutral turn");
    assert!(next > 1e-3, "{next}");
    assert_eq!(
        cable_runtime::analysis::modes3::out_of_plane_instability(&p, &eq),
        None
    );
}
