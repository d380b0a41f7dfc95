//! Classic fourth-order Runge–Kutta with frames on its steps.

use super::frames::{Frames, combine, first_nonfinite, locate};
use super::outcome::{IntegrateError, Stats};
use super::system::System;

#[allow(clippy::too_many_arguments)]
pub(super) fn rk4<S, E, O>(
    system: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    frame_dt: f64,
    dt: f64,
    observer: &mut O,
    stats: &mut Stats,
) -> Result<(), IntegrateError<E>>
where
    S: System + ?Sized,
    O: FnMut(f64, &[f64]) -> Result<(), E>,
{
    const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
    let n = y0.len();
    let mut y = y0.to_vec();
    let mut k = vec![0.0; 4 * n];
    let mut ytmp = vec![0.0; n];
    observer(t0, &y).map_err(|source| IntegrateError::Observer { t: t0, source })?;
    let mut frames = Frames::new(t0, frame_dt, t_end);
    let mut a = t0;
    while let Some(b) = frames.peek() {
        let ratio = (b - a) / dt;
        let m = (ratio - 1e-9 * ratio.max(1.0)).ceil().max(1.0);
        let h = (b - a) / m;
        for j in 0..m as u64 {
            let t = a + j as f64 * h;
            let (k1, rest) = k.split_at_mut(n);
            let (k2, rest) = rest.split_at_mut(n);
            let (k3, k4) = rest.split_at_mut(n);
            system.rhs(t, &y, k1);
            combine(&mut ytmp, &y, 0.5 * h, &[1.0], k1);
            system.rhs(t + 0.5 * h, &ytmp, k2);
            combine(&mut ytmp, &y, 0.5 * h, &[1.0], k2);
            system.rhs(t + 0.5 * h, &ytmp, k3);
            combine(&mut ytmp, &y, h, &[1.0], k3);
            system.rhs(t + h, &ytmp, k4);
            for i in 0..n {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            stats.accepted += 1;
            stats.rhs_evals += 4;
            if first_nonfinite(&y).is_some() {
                let (t, index) = locate(&k, &C, t, h, &y).expect("a non-finite entry");
                return Err(IntegrateError::NonFinite { t, index });
            }
        }
        observer(b, &y).map_err(|source| IntegrateError::Observer { t: b, source })?;
        frames.advance();
        a = b;
    }
    Ok(())
}
