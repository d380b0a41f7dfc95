//! Natural frequencies: the hanging chain against the continuous heavy
//! chain's Bessel zeros, the single link exactly, and the linearisation
//! against finite differences of the models' own accelerations (the heavy
//! anchor mass included).

use cable_runtime::analysis::modes::{self, Mode};
use cable_runtime::analysis::statics;
use cable_runtime::model::params::{CableBuilder, Platform, Segment, Terminal};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, Forcing, Link, Motion};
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

fn platform(motion: Motion) -> Platform {
    Platform {
        mass: 6000.0,
        stiffness: 1200.0,
        damping: 237.6,
        forcing: Forcing::None,
        motion,
    }
}

/// The paper's 240 m steel cable, hanging free with no terminal mass, no
/// joint springs or dampers, from a held platform.
fn hanging_chain(n: usize) -> CableParams {
    CableBuilder::new(End::Free)
        .segment(Segment {
            joint_stiffness: 0.0,
            joint_damping: 0.0,
            ..Segment::paper(n)
        })
        .hang_off(0.0, 0.0)
        .platform(platform(Motion::Fixed))
        .terminal(Terminal {
            mass: 0.0,
            wet_mass: 0.0,
            ..Terminal::default()
        })
        .build()
        .unwrap()
}

fn modes_of(p: &CableParams, anchor: Option<[f64; 2]>) -> Vec<Mode> {
    let eq = statics::solve(p, 0.0, anchor).unwrap();
    modes::natural_modes(p, &eq).unwrap()
}

#[test]
fn the_hanging_chain_has_the_bessel_frequencies() {
    // ω_k = (j₀,k / 2) √(g_w / L), g_w = g (1 − ρ_w/ρ_c).
    let g_w: f64 = 9.81 * (1.0 - 1025.0 / 7850.0);
    let exact: Vec<f64> = J0_ZEROS
        .iter()
        .map(|j| 0.5 * j * (g_w / 240.0).sqrt())
        .collect();
    let mut previous: Option<Vec<f64>> = None;
    for n in [25, 50, 100, 200] {
        let modes = modes_of(&hanging_chain(n), None);
        assert_eq!(modes.len(), n, "the held platform removes y");
        let errors: Vec<f64> = (0..5).map(|k| modes[k].omega() / exact[k] - 1.0).collect();
        eprintln!(
            "n = {n:3}: ω = {:?} rad/s, relative error {:?}",
            modes[..5]
                .iter()
                .map(|m| format!("{:.6}", m.omega()))
                .collect::<Vec<_>>(),
            errors
                .iter()
                .map(|e| format!("{e:+.3e}"))
                .collect::<Vec<_>>()
        );
        if let Some(prev) = &previous {
            for k in 0..5 {
                assert!(
                    errors[k].abs() < prev[k].abs(),
                    "mode {}: error {} at n = {n} is not below {}",
                    k + 1,
                    errors[k],
                    prev[k]
                );
            }
        }
        if n == 200 {
            for (k, e) in errors.iter().enumerate() {
                assert!(e.abs() <= 0.005, "mode {}: {e:e}", k + 1);
            }
        }
        // Mass-normalised shapes, y untouched.
        for m in &modes[..5] {
            assert_eq!(m.shape[0], 0.0);
            assert!(m.main_dof >= 1 && m.share > 0.0 && m.share <= 1.0);
        }
        previous = Some(errors);
    }
    eprintln!("exact: {exact:?}");
}

/// With added mass `m^a_1` on the link (strip theory: its centre's normal
/// motion and its rotation, `m^a l²/3` about the hang-off) and `m^a_c` on the
/// terminal body: `ω² = (k_1 + g α^w_1 l) / ((m_1/3 + m^a_1/3 + m_c + m^a_c) l²)`.
#[test]
fn a_single_link_is_a_compound_pendulum_exactly() {
    let (m1, w1, l1) = (30.0, 26.0, 4.0);
    for (a1, a_c) in [(0.0, 0.0), (45.0, 0.0), (45.0, 20.0)] {
        for (m_c, w_c, k1) in [(60.0, 52.0, 0.0), (0.0, 0.0, 0.0), (12.0, 9.0, 250.0)] {
            for motion in [Motion::Fixed, Motion::Heave] {
                let p = CableParams {
                    end: End::Free,
                    links: vec![Link {
                        length: l1,
                        mass: m1,
                        wet_mass: w1,
                        stiffness: k1,
                        damping: 0.0,
                        drag: 0.0,
                        added_mass: a1,
                        diameter: 0.02,
                    }],
                    platform: platform(motion.clone()),
                    terminal: Terminal {
                        mass: m_c,
                        wet_mass: w_c,
                        added_mass: a_c,
                        ..Terminal::default()
                    },
                    gravity: 9.81,
                    hydro: cable_runtime::Hydro::default(),
                    seabed: None,
                };
                let alpha_w = w1 / 2.0 + w_c;
                let inertia = (m1 / 3.0 + a1 / 3.0 + m_c + a_c) * l1 * l1;
                let want = (k1 + 9.81 * alpha_w * l1) / inertia;
                let modes = modes_of(&p, None);
                let pendulum = modes
                    .iter()
                    .find(|m| m.main_dof == 1)
                    .expect("the pendulum mode");
                let err = (pendulum.omega2 / want - 1.0).abs();
                eprintln!(
                    "n = 1, m^a = {a1}, m^a_c = {a_c}, m_c = {m_c}, k_1 = {k1}, {motion:?}: \
                     ω² = {} (want {want}), error {err:.1e}",
                    pendulum.omega2
                );
                assert!(err <= 1e-10, "{err:e}");
                if motion == Motion::Heave {
                    // Hanging straight, the link does not couple to the heave,
                    // and its added mass (normal to it) does not heave either.
                    let heave = modes.iter().find(|m| m.main_dof == 0).unwrap();
                    let want = 1200.0 / (6000.0 + m1 + m_c + a_c);
                    assert!((heave.omega2 / want - 1.0).abs() <= 1e-10);
                    assert_eq!(modes.len(), 2);
                }
            }
        }
    }
}

/// `−∂q̈/∂q` at `q` (at rest) by central differences of the model's O(n)
/// recursion, over the coordinates in `dofs`.
fn stiffness_over_inertia<M: CableModel>(model: &M, q: &[f64], dofs: &[usize]) -> DMatrix<f64> {
    let d = model.dof();
    let h = 1e-6;
    let zero = vec![0.0; d];
    let mut a = DMatrix::zeros(dofs.len(), dofs.len());
    for (j, &dj) in dofs.iter().enumerate() {
        let (mut plus, mut minus) = (q.to_vec(), q.to_vec());
        plus[dj] += h;
        minus[dj] -= h;
        let (mut ap, mut am) = (vec![0.0; d], vec![0.0; d]);
        model.accelerations(0.0, &plus, &zero, &mut ap);
        model.accelerations(0.0, &minus, &zero, &mut am);
        for (i, &di) in dofs.iter().enumerate() {
            a[(i, j)] = -(ap[di] - am[di]) / (2.0 * h);
        }
    }
    a
}

/// The real parts of the eigenvalues, ascending.
fn eigenvalues(a: DMatrix<f64>) -> Vec<f64> {
    let mut e: Vec<f64> = a.complex_eigenvalues().iter().map(|c| c.re).collect();
    e.sort_by(f64::total_cmp);
    e
}

#[test]
fn the_linearisation_matches_the_free_models_accelerations() {
    // The paper's free end at n = 8 (springs, heaving platform, 60 kg).
    let mut s = Scenario::preset("paper-free").unwrap();
    s.cable.links = 8;
    let p = s.params().unwrap();
    let eq = s.equilibrium().unwrap();
    let modes = modes::natural_modes(&p, &eq).unwrap();
    let model = DynamicCable::new(&p).unwrap();
    let fd = eigenvalues(stiffness_over_inertia(
        &model,
        &eq.q,
        &(0..=8).collect::<Vec<_>>(),
    ));
    let worst = modes
        .iter()
        .zip(&fd)
        .map(|(m, f)| (m.omega2 / f - 1.0).abs())
        .fold(0.0f64, f64::max);
    eprintln!("free end, n = 8: ω² vs finite differences of q̈: {worst:.1e}");
    assert_eq!(modes.len(), 9);
    assert!(worst <= 1e-6, "{worst:e}");
}

#[test]
fn the_anchored_modes_are_the_heavy_anchor_masss_modes() {
    // The paper's fixed end at n = 8, anchored where the L ends (120 m out,
    // 120 m down), heaving platform. The constrained modes (end node held,
    // terminal mass irrelevant) against finite differences of the heavy-mass
    // model's q̈ about the same shape: 7 modes alike, and 2 more of the
    // 8e8 kg mass itself, at ω² ≈ 0.
    let mut s = Scenario::preset("paper-fixed").unwrap();
    s.cable.links = 8;
    let p = s.params().unwrap();
    let eq = s.equilibrium().unwrap();
    let modes = modes::natural_modes(&p, &eq).unwrap();
    assert_eq!(modes.len(), 7);
    let model = DynamicCable::new(&p).unwrap();
    let fd = eigenvalues(stiffness_over_inertia(
        &model,
        &eq.q,
        &(0..=8).collect::<Vec<_>>(),
    ));
    let (anchor, cable) = fd.split_at(2);
    let worst = modes
        .iter()
        .zip(cable)
        .map(|(m, f)| (m.omega2 / f - 1.0).abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "fixed end, n = 8: constrained ω² {:?}; heavy-mass model: anchor modes ω² = {anchor:?}, \
         the others within {worst:.1e}",
        modes
            .iter()
            .map(|m| format!("{:.5}", m.omega2))
            .collect::<Vec<_>>()
    );
    assert!(anchor.iter().all(|a| a.abs() <= 1e-5), "{anchor:?}");
    assert!(worst <= 1e-4, "{worst:e}");
    // The end node does not move in any mode.
    for m in &modes {
        let moved = m.node_shape(&p, &eq.q)[8];
        assert!(moved[0].hypot(moved[1]) <= 1e-9, "{moved:?}");
    }
}
