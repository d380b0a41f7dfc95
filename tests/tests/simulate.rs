//! Scenario runs against the reference trajectory, convergence orders on a
//! cable, and the energy balance with dissipation.

use cable_runtime::generated::Cable60;
use cable_runtime::integrate::Integrator;
use cable_runtime::simulate::{self, Dissipating};
use cable_runtime::{CableModel, DynamicCable};
use cable_scenario::{IntegratorKind, Scenario};
use std::convert::Infallible;

/// `(t, y, tip_x, tip_z)` every 0.1 s from `traj_free60.csv`.
fn reference() -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(cable_tests::data("reference/traj_free60.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            [f[0], f[1], f[2], f[3]]
        })
        .collect()
}

/// Largest tip distance from the reference over the 30 s run.
fn tip_error(scenario: &Scenario) -> f64 {
    let reference = reference();
    let model = Cable60::new(&scenario.params().unwrap()).unwrap();
    let mut nodes = vec![[0.0; 2]; 61];
    let mut worst = 0.0f64;
    let mut next = 0;
    let (q0, qd0) = scenario.initial_state().unwrap();
    simulate::run(
        &model,
        &scenario.integrator(),
        scenario.schedule(),
        &q0,
        &qd0,
        |f| {
            if let Some(r) = reference.get(next).filter(|r| (r[0] - f.t).abs() < 1e-9) {
                model.node_positions(f.q, &mut nodes);
                let [x, z] = nodes[60];
                worst = worst.max(((x - r[2]).powi(2) + (z - r[3]).powi(2)).sqrt());
                next += 1;
            }
            Ok::<(), Infallible>(())
        },
    )
    .unwrap();
    assert_eq!(next, reference.len(), "every reference time was compared");
    worst
}

/// The reference is good to ~1e-7 m; at default tolerances the tip is within 1e-4 m.
#[test]
fn paper_free_matches_reference_at_default_tolerances() {
    let s = Scenario::preset("paper-free").unwrap();
    let e = tip_error(&s);
    eprintln!("paper-free tip error at defaults: {e:.2e} m");
    assert!(e <= 1e-4, "tip error {e:e} m");
}

#[test]
fn paper_free_matches_reference_at_tight_tolerances() {
    let mut s = Scenario::preset("paper-free").unwrap();
    s.simulation.integrator = IntegratorKind::Dop853;
    s.simulation.rtol = 1e-11;
    s.simulation.atol = 1e-11;
    let e = tip_error(&s);
    eprintln!("paper-free tip error at 1e-11: {e:.2e} m");
    assert!(e <= 1e-6, "tip error {e:e} m");
}

/// A 10-link free-end cable, released from the horizontal, without the paper's
/// drag: `θ̇|θ̇|` is only once differentiable at `θ̇ = 0`, which caps any method's
/// order where a rate changes sign.
fn ten_links() -> (DynamicCable, Vec<f64>) {
    let mut s = Scenario::preset("paper-free").unwrap();
    s.cable.links = 10;
    s.drag = cable_scenario::Drag::Paper { gamma: 0.0 };
    let model = DynamicCable::new(&s.params().unwrap()).unwrap();
    let (mut y, qd) = s.initial_state().unwrap();
    y.extend(qd);
    y.push(0.0);
    (model, y)
}

fn final_state(integrator: Integrator, model: &DynamicCable, y0: &[f64], t_end: f64) -> Vec<f64> {
    let mut last = Vec::new();
    integrator
        .integrate(
            &Dissipating::new(model),
            0.0,
            y0,
            t_end,
            t_end,
            |_, y: &[f64]| {
                last = y.to_vec();
                Ok::<(), Infallible>(())
            },
        )
        .unwrap();
    last
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Halving RK4's step cuts the error by 2⁴ = 16 (a band of 14–18 allows the
/// next-order term); the adaptive method's error falls with rtol.
#[test]
fn convergence_orders_on_a_cable() {
    let (model, y0) = ten_links();
    let t = 2.0;
    let exact = final_state(Integrator::dop853(1e-13, 1e-13), &model, &y0, t);
    let e1 = max_diff(&final_state(Integrator::rk4(0.02), &model, &y0, t), &exact);
    let e2 = max_diff(&final_state(Integrator::rk4(0.01), &model, &y0, t), &exact);
    eprintln!("RK4: {e1:.3e} -> {e2:.3e}, ratio {:.2}", e1 / e2);
    assert!((14.0..=18.0).contains(&(e1 / e2)), "RK4 ratio {}", e1 / e2);
    let mut errors = Vec::new();
    for rtol in [1e-6, 1e-8, 1e-10] {
        let y = final_state(Integrator::dopri5(rtol, rtol), &model, &y0, t);
        errors.push(max_diff(&y, &exact));
    }
    eprintln!("DOPRI5 errors at rtol 1e-6, 1e-8, 1e-10: {errors:?}");
    // Each 100× tighter rtol gains at least 30× (global error ∝ rtol^(5/6) or better).
    assert!(
        errors[0] / errors[1] >= 30.0 && errors[1] / errors[2] >= 30.0,
        "{errors:?}"
    );
}

/// With dampers and drag on, kinetic + potential + dissipated work is constant.
#[test]
fn energy_balance_with_dissipation() {
    let mut s = Scenario::preset("paper-free").unwrap();
    s.cable.links = 10;
    s.simulation.duration = 60.0;
    s.simulation.frame_dt = 0.5;
    s.simulation.integrator = IntegratorKind::Dop853;
    s.simulation.rtol = 1e-12;
    s.simulation.atol = 1e-12;
    let model = DynamicCable::new(&s.params().unwrap()).unwrap();
    let mut first = None;
    let mut worst = 0.0f64;
    let mut dissipated = 0.0;
    let (q0, qd0) = s.initial_state().unwrap();
    simulate::run(&model, &s.integrator(), s.schedule(), &q0, &qd0, |f| {
        let total = f.energy.total() + f.dissipated;
        let e0 = *first.get_or_insert(total);
        worst = worst.max((total - e0).abs() / e0.abs());
        dissipated = f.dissipated;
        Ok::<(), Infallible>(())
    })
    .unwrap();
    eprintln!("energy balance drift {worst:.2e}, dissipated {dissipated:.1} J");
    assert!(
        dissipated > 0.1 * first.unwrap(),
        "the dampers and drag did work"
    );
    assert!(worst <= 1e-8, "drift {worst:e}");
}
