//! Unit tests of the stepper: time matching, bad steps, threads.

use super::*;

/// A front may move a stepper to another thread (Python releases the GIL).
#[test]
fn a_stepper_can_move_between_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Coupled>();
    send_sync::<CouplingError>();
}

fn stepper() -> Coupled {
    stepper_on(Integrator::rk4(0.01))
}

/// The paper's free cable of 4 links hanging straight at rest.
fn stepper_on(integrator: Integrator) -> Coupled {
    let q0 = vec![0.0; 5];
    Coupled::planar(&CableParams::paper(4, End::Free), integrator, &q0, &q0)
        .expect("a valid stepper")
}

#[test]
fn same_time_is_a_few_ulps() {
    assert!(same_time(0.3, 6.0 * 0.05));
    assert!(same_time(0.0, 0.0));
    assert!(same_time(1.0, 1.0 + 4.0 * f64::EPSILON));
    assert!(!same_time(1.0, 1.0 + 8.0 * f64::EPSILON));
    assert!(!same_time(0.0, 1e-300));
    assert!(!same_time(0.3, 0.3 + 1e-12));
}

/// The caller's clock `k · dt` drifts from the cable's sum of steps by
/// ulps; that is the same time. Far off stays an error.
#[test]
fn a_step_from_the_cables_time_to_rounding_advances() {
    let mut c = stepper();
    let z = [0.0; 2];
    let dt = 0.05;
    for k in 0..40 {
        let t = k as f64 * dt;
        c.step(t, dt, &z, &z, &z)
            .unwrap_or_else(|e| panic!("step {k} from t = {t}: {e}"));
    }
    assert!(same_time(c.time(), 40.0 * dt));
    let now = c.time();
    let err = c.step(now + 1e-9, dt, &z, &z, &z).expect_err("far off");
    assert!(matches!(err, CouplingError::Time { .. }), "{err}");
    assert_eq!(c.time(), now, "a refused step leaves the cable as it was");
}

/// A `dt` too short for the adaptive integrators to resolve against `t`
/// (they stop below 16 ulps of it) is a bad argument, named with `t`,
/// not a failed step; one just above [`STEP_ULPS`] ulps steps.
#[test]
fn a_step_too_short_for_its_time_is_a_bad_argument() {
    let mut c = stepper_on(Integrator::dopri5(1e-8, 1e-8));
    let mut state = c.state();
    state[0] = 1e4;
    c.set_state(&state).unwrap();
    let z = [0.0; 2];
    let ulp = f64::EPSILON * 1e4;
    let err = c.step(1e4, 32.0 * ulp, &z, &z, &z).expect_err("too short");
    assert!(matches!(err, CouplingError::BadStep { .. }), "{err}");
    assert!(err.to_string().contains("ulps of t = 10000"), "{err}");
    assert_eq!(c.time(), 1e4, "a refused step leaves the cable as it was");
    c.step(1e4, 2.0 * STEP_ULPS * ulp, &z, &z, &z)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(c.time() > 1e4);
}

/// At `t = 0` ulps of `t` are zero: below 1 s the shortest step is that of
/// 1 s, so a `dt` of 1e-300 s is refused as the argument it is, where it
/// overflowed the hang-off's cubic into a failed integration.
#[test]
fn a_step_too_short_at_the_start_is_a_bad_argument() {
    let mut c = stepper_on(Integrator::dopri5(1e-8, 1e-8));
    let z = [0.0; 2];
    for dt in [1e-300, 1e-20, 0.5 * shortest_step(0.0)] {
        let err = c.step(0.0, dt, &z, &z, &z).expect_err("too short");
        assert!(
            matches!(err, CouplingError::BadStep { .. }),
            "{dt:e}: {err}"
        );
        assert!(err.to_string().contains("of 1 s while |t| < 1 s"), "{err}");
    }
    assert_eq!(c.time(), 0.0, "a refused step leaves the cable as it was");
    c.step(0.0, 2.0 * shortest_step(0.0), &z, &z, &z)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(c.time() > 0.0);
}

/// A repeat's `t` is matched to rounding too.
#[test]
fn a_repeat_from_the_last_start_to_rounding_repeats() {
    let mut c = stepper();
    let z = [0.0; 2];
    for k in 0..6 {
        c.step(k as f64 * 0.05, 0.05, &z, &z, &z).expect("a step");
    }
    let t = 6.0 * 0.05;
    let pos = [0.0, 0.01];
    let first = c.step(t, 0.05, &pos, &z, &z).expect("a step");
    let near = t + 2.0 * f64::EPSILON * t;
    assert!(near != t && same_time(near, t));
    let again = c
        .step(near, 0.05, &pos, &z, &z)
        .expect("a repeat to rounding");
    for (a, b) in first.iter().zip(&again) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
    }
    assert_eq!(c.time(), near + 0.05);
}
