//! Against the independent 3D reference trajectories (`data/reference/3d/`,
//! its README: a rigid-body library's model of the same chain, DOP853 at
//! 1e-10, error bars 1.1e-7 m for the swing and 7.4e-9 m for the oblique
//! helix). `DynamicCable3` runs the same scenarios at tight tolerances; its
//! nodes must match within 1e-6 m and the platform heave within 1e-7 m.

use cable_runtime::CableParams;
use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{
    CableBuilder, Current, DragLaw, End, Forcing, Motion, Platform, STEEL_DENSITY, Segment,
    Terminal,
};
use cable_runtime::simulate::Schedule;
use cable_runtime::space::{self, DynamicCable3};
use cable_tests::data;

/// Rows of a CSV file with a header, as numbers.
fn rows(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(data(path)).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// The README's scenarios: MODEL.md's parameters, `k_i = 104.7` on every
/// joint including the hang-off, `c_i = 2.8`, at rest, `y(0) = 0`.
fn params(name: &str) -> CableParams {
    let (length, links, drag_gamma) = match name {
        "ref3d_swing" => (60.0, 12, 200.0),
        _ => (50.0, 10, 0.0),
    };
    let segment = Segment {
        length,
        links,
        radius: 0.01,
        density: STEEL_DENSITY,
        joint_stiffness: 104.7,
        joint_damping: 2.8,
        drag: drag_gamma,
        added_mass_coefficient: 0.0,
    };
    let platform = Platform {
        mass: 6000.0,
        stiffness: 1200.0,
        damping: 237.6,
        forcing: Forcing::None,
        motion: Motion::Heave,
    };
    let b = CableBuilder::new(End::Free)
        .segment(segment)
        .platform(platform);
    match name {
        "ref3d_swing" => b.terminal(Terminal::of_density(60.0, STEEL_DENSITY, 1025.0)),
        _ => b
            .terminal(Terminal {
                drag_area: 0.5,
                ..Terminal::of_density(100.0, STEEL_DENSITY, 1025.0)
            })
            .drag(DragLaw::Morison {
                normal: 1.2,
                tangential: 0.008,
            })
            .current(Current {
                surface: 0.6,
                shear: -0.004,
                heading: 30f64.to_radians(),
            }),
    }
    .build()
    .unwrap()
}

fn check(name: &str, duration: f64) {
    let p = params(name);
    let n = p.n();
    let mut q0 = vec![0.0; 3];
    for r in rows(&format!("reference/3d/directions_{name}.csv")) {
        q0.extend(&r[1..4]);
    }
    assert_eq!(q0.len(), 3 * (n + 1));
    let qd0 = vec![0.0; q0.len()];
    let model = DynamicCable3::new(&p).unwrap();
    let nodes_ref = rows(&format!("reference/3d/nodes_{name}.csv"));
    let traj_ref = rows(&format!("reference/3d/traj_{name}.csv"));
    let (mut worst_node, mut worst_heave) = (0.0f64, 0.0f64);
    let (mut checked_nodes, mut checked_heave) = (0, 0);
    space::run(
        &model,
        &Integrator::dop853(1e-11, 1e-11),
        Schedule {
            duration,
            frame_dt: 0.1,
        },
        &q0,
        &qd0,
        |f| -> Result<(), ()> {
            // Frames every 0.1 s: the trajectory file's rows; every fifth, the nodes file's.
            let k = (f.t / 0.1).round() as usize;
            if let Some(row) = traj_ref.get(k) {
                assert!((row[0] - f.t).abs() < 1e-9);
                worst_heave = worst_heave.max((-f.q[2] - row[1]).abs());
                let tip = f.nodes[n];
                for a in 0..3 {
                    worst_node = worst_node.max((tip[a] - row[2 + a]).abs());
                }
                checked_heave += 1;
            }
            if k.is_multiple_of(5) {
                let row = &nodes_ref[k / 5];
                assert!((row[0] - f.t).abs() < 1e-9);
                for (i, node) in f.nodes.iter().enumerate() {
                    for a in 0..3 {
                        worst_node = worst_node.max((node[a] - row[1 + 3 * i + a]).abs());
                    }
                }
                checked_nodes += 1;
            }
            Ok(())
        },
    )
    .unwrap();
    eprintln!("{name}: nodes {worst_node:.2e} m, heave {worst_heave:.2e} m");
    assert_eq!(checked_heave, traj_ref.len());
    assert_eq!(checked_nodes, nodes_ref.len());
    assert!(worst_node <= 1e-6, "{name}: nodes off by {worst_node:e} m");
    assert!(
        worst_heave <= 1e-7,
        "{name}: heave off by {worst_heave:e} m"
    );
}

#[test]
fn swinging_start_matches_the_reference() {
    check("ref3d_swing", 8.0);
}

#[test]
fn oblique_helix_in_a_sheared_current_matches_the_reference() {
    check("ref3d_oblique", 10.0);
}
