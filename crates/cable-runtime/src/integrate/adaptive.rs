//! The adaptive step loop shared by DOPRI5, DOP853 and Radau IIA: error control, the
//! starting step, and frames sampled from each method's continuous extension.

use super::frames::{Frames, combine, first_nonfinite, locate};
use super::outcome::{IntegrateError, Stats};
use super::settings::Adaptive;
use super::switches::{Before, Switches};
use super::system::System;

/// An embedded Runge–Kutta pair with a continuous extension, driven by
/// [`adaptive`]. Stage derivatives live in one flat buffer of `n`-blocks,
/// block 0 being `f(t, y)` at the start of the step.
pub(super) trait Scheme {
    /// Exponent of the step-size law, `1 / (q + 1)` for an error estimate of order `q`.
    const EXPONENT: f64;
    /// PI weight on the previous error (Hairer's `β`; 0 for plain I control).
    const BETA: f64;
    /// Smallest and largest step ratio per step (Hairer's `fac1`, `fac2`).
    const FAC_MIN: f64;
    /// See [`Scheme::FAC_MIN`].
    const FAC_MAX: f64;
    /// Order used by the initial-step estimate (Hairer's `iord`).
    const ORDER: f64;
    /// Evaluations per attempted step.
    const STEP_EVALS: u64;
    /// Extra evaluations to prepare the continuous extension.
    const DENSE_EVALS: u64;
    /// Whether steps end at switching functions' zeros ([`super::switches`]);
    /// needs [`Scheme::dense_attempt`].
    const LOCATES_SWITCHES: bool = false;

    fn new(n: usize) -> Self;
    /// `f(t, y)` at the start of the step, block 0.
    fn f0(&mut self) -> &mut [f64];
    /// `f(t + h, y_new)` after [`Scheme::attempt`].
    fn f_new(&self) -> &[f64];
    /// All stage blocks of an attempt with their nodes, for [`locate`].
    fn stages(&self) -> (&[f64], &[f64]);
    /// Tries a step of `h`: fills `y_new` and `f(t + h, y_new)` and returns the
    /// error norm (≤ 1 to accept; may be NaN).
    fn attempt<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
        tol: &Adaptive,
    ) -> f64;
    /// Builds the interpolant of the accepted step `[t, t + h]`.
    fn prepare_dense<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
    );
    /// The interpolant at `t + θ·h`.
    fn dense(&self, theta: f64, y: &[f64], out: &mut [f64]);
    /// First same as last: `f(t + h, y_new)` becomes the next step's block 0.
    fn accept(&mut self);
    /// Evaluations beyond [`Scheme::STEP_EVALS`] since the last call (an
    /// implicit method's vary from step to step).
    fn take_evals(&mut self) -> u64 {
        0
    }
    /// The next step after an attempt of `h` with error `err`, accepted or
    /// not, for a method with its own step control; `None` for the shared one.
    fn control(&mut self, _h: f64, _err: f64, _accepted: bool) -> Option<f64> {
        None
    }
    /// Whether [`Scheme::dense`] holds for the last attempt, accepted or not.
    fn dense_attempt(&self) -> bool {
        false
    }
    /// The last attempt is retaken shorter to end before a crossing: not a
    /// rejection by the error control.
    fn retarget(&mut self) {}
    /// The last rejection retook the step to end just past a kink it met,
    /// not for its error: the step after it is not held to the retaken one.
    fn retargets(&self) -> bool {
        false
    }
    /// The state was carried across a crossing outside a step; `f(t, y)` is
    /// in [`Scheme::f0`] anew.
    fn resume(&mut self) {}
}

/// Hairer's starting step (`hinit` in DOPRI5/DOP853): a step whose first-order
/// term is 1% of `y`, then limited so the estimated local error
/// `h^order · max(‖f‖, ‖f'‖)` is about 0.01 in the weighted norm, from one
/// explicit Euler trial step.
#[allow(clippy::too_many_arguments)]
fn initial_step<S: System + ?Sized>(
    system: &S,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    y1: &mut [f64],
    f1: &mut [f64],
    tol: &Adaptive,
    order: f64,
    h_max: f64,
) -> f64 {
    let sk = |i: usize| tol.atol + tol.rtol * y0[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..y0.len() {
        dnf += (f0[i] / sk(i)).powi(2);
        dny += (y0[i] / sk(i)).powi(2);
    }
    let h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    }
    .min(h_max);
    combine(y1, y0, h, &[1.0], f0);
    system.rhs(t0 + h, y1, f1);
    let der2 = (0..y0.len())
        .map(|i| ((f1[i] - f0[i]) / sk(i)).powi(2))
        .sum::<f64>()
        .sqrt()
        / h;
    // `max` drops a NaN `der2` (a failed trial evaluation): the step control
    // then sorts it out from the first-order guess.
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    (100.0 * h).min(h1).min(h_max)
}

/// Safety factor of the shared step control.
const SAFETY: f64 = 0.9;

/// The step after an accepted one of `h` with error `err`: the method's own
/// control, or the shared PI law.
fn next_step<Sc: Scheme>(sc: &mut Sc, h: f64, err: f64, err_old: f64) -> f64 {
    sc.control(h, err, true).unwrap_or_else(|| {
        let fac = (err.powf(Sc::EXPONENT) / err_old.powf(Sc::BETA) / SAFETY)
            .clamp(1.0 / Sc::FAC_MAX, 1.0 / Sc::FAC_MIN);
        h / fac
    })
}

/// `f(t0, y0)` into the scheme, and the first step.
#[allow(clippy::too_many_arguments)]
fn start<Sc: Scheme, S: System + ?Sized, E>(
    sc: &mut Sc,
    opts: &Adaptive,
    system: &S,
    (t0, y): (f64, &[f64]),
    h_max: f64,
    (y_new, out): (&mut [f64], &mut [f64]),
    stats: &mut Stats,
) -> Result<f64, IntegrateError<E>> {
    system.rhs(t0, y, sc.f0());
    stats.rhs_evals += 1;
    if let Some(index) = first_nonfinite(sc.f0()) {
        return Err(IntegrateError::NonFinite { t: t0, index });
    }
    Ok(match opts.h_init {
        Some(h) => h.min(h_max),
        None => {
            stats.rhs_evals += 1;
            let f0 = &*sc.f0();
            initial_step(system, t0, y, f0, y_new, out, opts, Sc::ORDER, h_max)
        }
    })
}

/// The frames that fall in the accepted step `[t, t_new]` (`t_new = t + h`
/// but for the last), from the method's continuous extension.
#[allow(clippy::too_many_arguments)]
fn step_frames<Sc, S, E, O>(
    sc: &mut Sc,
    system: &S,
    frames: &mut Frames,
    observer: &mut O,
    (t, h, t_new): (f64, f64, f64),
    y: &[f64],
    y_new: &[f64],
    out: &mut [f64],
    stats: &mut Stats,
) -> Result<(), IntegrateError<E>>
where
    Sc: Scheme,
    S: System + ?Sized,
    O: FnMut(f64, &[f64]) -> Result<(), E>,
{
    let mut dense_ready = false;
    while let Some(tf) = frames.peek() {
        if tf > t_new {
            break;
        }
        let frame = if tf == t_new {
            y_new
        } else {
            if !dense_ready {
                sc.prepare_dense(system, t, h, y, y_new);
                stats.rhs_evals += Sc::DENSE_EVALS;
                dense_ready = true;
            }
            sc.dense((tf - t) / h, y, out);
            if let Some(index) = first_nonfinite(out) {
                return Err(IntegrateError::NonFinite { t: tf, index });
            }
            &*out
        };
        observer(tf, frame).map_err(|source| IntegrateError::Observer { t: tf, source })?;
        frames.advance();
    }
    Ok(())
}

/// Before a step of `h` at `t`: the step shortened to end short of a
/// crossing ([`super::switches`]), or `y` carried across one by an explicit
/// Euler step, with the frames inside it, `f(t, y)` renewed, a starting
/// step in `h` and `Ok(true)`.
#[allow(clippy::too_many_arguments)]
fn switch<Sc, S, E, O>(
    sw: &mut Switches,
    sc: &mut Sc,
    system: &S,
    frames: &mut Frames,
    observer: &mut O,
    (t, h, t_end): (&mut f64, &mut f64, f64),
    y: &mut [f64],
    (out, scratch): (&mut [f64], &mut [f64]),
    (opts, h_max): (&Adaptive, f64),
    stats: &mut Stats,
) -> Result<bool, IntegrateError<E>>
where
    Sc: Scheme,
    S: System + ?Sized,
    O: FnMut(f64, &[f64]) -> Result<(), E>,
{
    let (tau, resume) = match sw.before(system, *t, y, sc.f0(), *h) {
        Before::Step(planned) => {
            *h = planned;
            return Ok(false);
        }
        Before::Sliver { tau, resume } => (tau, resume),
    };
    *h = resume;
    if *t + tau >= t_end {
        return Ok(false);
    }
    while let Some(tf) = frames.peek() {
        if tf > *t + tau {
            break;
        }
        combine(out, y, tf - *t, &[1.0], sc.f0());
        observer(tf, out).map_err(|source| IntegrateError::Observer { t: tf, source })?;
        frames.advance();
    }
    combine(out, y, tau, &[1.0], sc.f0());
    y.copy_from_slice(out);
    *t += tau;
    system.rhs(*t, y, sc.f0());
    sc.resume();
    sw.reset(system, y);
    stats.rhs_evals += 2;
    stats.accepted += 1;
    // Past the jump the solution starts afresh, with a transient as fast as
    // the contact's damping (a node's `m / (c_b a)`, 0.4 ms on the mooring
    // preset): the step is chosen as at a start, from `f` there, and no
    // longer than the one the crossing interrupted (resuming that one cost
    // four failed Newton iterations and four rejections per touchdown).
    let f0 = &*sc.f0();
    *h = initial_step(system, *t, y, f0, out, scratch, opts, Sc::ORDER, h_max).min(resume);
    Ok(true)
}

#[allow(clippy::too_many_arguments)]
pub(super) fn adaptive<Sc, S, E, O>(
    opts: &Adaptive,
    system: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    frame_dt: f64,
    observer: &mut O,
    stats: &mut Stats,
) -> Result<(), IntegrateError<E>>
where
    Sc: Scheme,
    S: System + ?Sized,
    O: FnMut(f64, &[f64]) -> Result<(), E>,
{
    let n = y0.len();
    let mut sc = Sc::new(n);
    let mut y = y0.to_vec();
    let mut y_new = vec![0.0; n];
    let mut out = vec![0.0; n];
    observer(t0, &y).map_err(|source| IntegrateError::Observer { t: t0, source })?;
    let mut frames = Frames::new(t0, frame_dt, t_end);
    if frames.peek().is_none() {
        return Ok(());
    }
    let span = t_end - t0;
    let h_max = opts.h_max.min(span);
    let mut h = start(
        &mut sc,
        opts,
        system,
        (t0, &y),
        h_max,
        (&mut y_new, &mut out),
        stats,
    )?;
    let mut t = t0;
    let mut switches = Switches::new(system, &y).filter(|_| Sc::LOCATES_SWITCHES);
    let mut err_old: f64 = 1e-4;
    let mut rejected_last = false;
    // The failure behind the latest rejection, if it was a non-finite value.
    let mut nonfinite: Option<(f64, usize)> = None;
    loop {
        let steps = stats.accepted + stats.rejected;
        if steps >= opts.max_steps {
            return Err(IntegrateError::TooManySteps { t, steps });
        }
        if let Some(sw) = switches.as_mut()
            && switch(
                sw,
                &mut sc,
                system,
                &mut frames,
                observer,
                (&mut t, &mut h, t_end),
                &mut y,
                (&mut out, &mut y_new),
                (opts, h_max),
                stats,
            )?
        {
            continue;
        }
        // Take the rest in one step when it is barely longer than `h`, so the
        // last step is never a sliver.
        let last = t + 1.01 * h >= t_end;
        if last {
            h = t_end - t;
        }
        if h < 16.0 * f64::EPSILON * t.abs().max(span) {
            return Err(match nonfinite {
                Some((t, index)) => IntegrateError::NonFinite { t, index },
                None => IntegrateError::StepTooSmall { t, h },
            });
        }
        let err = sc.attempt(system, t, h, &y, &mut y_new, opts);
        stats.rhs_evals += Sc::STEP_EVALS + sc.take_evals();
        nonfinite = if err.is_finite()
            && first_nonfinite(&y_new).is_none()
            && first_nonfinite(sc.f_new()).is_none()
        {
            None
        } else {
            let (k, c) = sc.stages();
            locate(k, c, t, h, &y_new)
        };
        if nonfinite.is_some() {
            // Maybe the step overshot into where the model breaks down: retry
            // smaller; the error is reported once the step collapses.
            stats.rejected += 1;
            rejected_last = true;
            h *= Sc::FAC_MIN;
            continue;
        }
        if let Some(sw) = switches.as_mut()
            && let Some(theta) = sw.crossing(
                system,
                &y_new,
                err.is_finite() && sc.dense_attempt(),
                |theta, out| sc.dense(theta, &y, out),
            )
        {
            stats.rejected += 1;
            h = sw.retake(h, theta);
            sc.retarget();
            continue;
        }
        let fac11 = err.powf(Sc::EXPONENT);
        if err <= 1.0 {
            let mut h_new = next_step(&mut sc, h, err, err_old).min(h_max);
            if rejected_last {
                h_new = h_new.min(h);
            }
            err_old = err.max(1e-4);
            let t_new = if last { t_end } else { t + h };
            step_frames(
                &mut sc,
                system,
                &mut frames,
                observer,
                (t, h, t_new),
                &y,
                &y_new,
                &mut out,
                stats,
            )?;
            sc.accept();
            if let Some(sw) = switches.as_mut() {
                sw.accept();
            }
            std::mem::swap(&mut y, &mut y_new);
            t = t_new;
            stats.accepted += 1;
            if last {
                return Ok(());
            }
            h = h_new;
            rejected_last = false;
        } else {
            // `min` also maps a NaN `fac11` (an overflowed norm) to the largest cut.
            h = sc
                .control(h, err, false)
                .unwrap_or_else(|| h / (fac11 / SAFETY).min(1.0 / Sc::FAC_MIN));
            stats.rejected += 1;
            rejected_last = !sc.retargets();
        }
    }
}
