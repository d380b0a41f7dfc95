//! Time integration of `y' = f(t, y)`: classic RK4, Dormand–Prince 5(4) and
//! DOP853, for any [`System`]; [`CableSystem`] turns a [`CableModel`] into one.
//!
//! Results reach the caller through an observer called at *frames*: at `t0` and
//! at `t0 + k·frame_dt` (each computed from `k`, never accumulated, so frame
//! times do not drift), and last at `t_end`. The adaptive methods take whatever
//! steps the error control wants and sample the frames with their continuous
//! extension, so output spacing and accuracy are independent. Frames are
//! delivered in order as soon as a step covers them; if integration then fails,
//! everything already delivered stays valid.
//!
//! The step loop allocates nothing: stage buffers are allocated once per call.
//!
//! ```
//! use cable_runtime::integrate::{FnSystem, Integrator, Trajectory};
//!
//! // y'' = −y as a first-order system.
//! let sys = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
//!     dy[0] = y[1];
//!     dy[1] = -y[0];
//! });
//! let mut traj = Trajectory::new(2);
//! let stats = Integrator::dopri5(1e-10, 1e-10)
//!     .integrate(&sys, 0.0, &[1.0, 0.0], 1.0, 0.25, traj.record())
//!     .unwrap();
//! assert_eq!(traj.times(), &[0.0, 0.25, 0.5, 0.75, 1.0]);
//! assert!((traj.state(4)[0] - 1f64.cos()).abs() < 1e-9);
//! assert!(stats.accepted > 0);
//! ```

mod dop853;
mod dopri5;

use std::convert::Infallible;
use std::fmt;

use crate::model::CableModel;

/// A first-order system `y' = f(t, y)`, evaluated in place.
pub trait System {
    /// Length of `y`.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dy`; both have [`System::dim`] entries.
    ///
    /// Infallible by design: a model that cannot evaluate should write a NaN,
    /// which the integrators report as [`IntegrateError::NonFinite`] with the
    /// time and component.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// A cable model as a first-order system: `y = [q, q̇]` (`2·dof` entries) and
/// `y' = [q̇, q̈]`, with `q̈` from [`CableModel::accelerations`].
pub struct CableSystem<'a, M: CableModel + ?Sized> {
    model: &'a M,
    dof: usize,
}

impl<'a, M: CableModel + ?Sized> CableSystem<'a, M> {
    /// Wraps `model`.
    pub fn new(model: &'a M) -> Self {
        CableSystem {
            model,
            dof: model.dof(),
        }
    }

    /// The wrapped model.
    pub fn model(&self) -> &'a M {
        self.model
    }

    /// `y = [q, q̇]`.
    pub fn state(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        assert!(
            q.len() == self.dof && qd.len() == self.dof,
            "need {} coordinates and rates",
            self.dof
        );
        [q, qd].concat()
    }

    /// `(q, q̇)` of a state `y`.
    pub fn split<'y>(&self, y: &'y [f64]) -> (&'y [f64], &'y [f64]) {
        assert_eq!(y.len(), 2 * self.dof, "a state has 2·dof entries");
        y.split_at(self.dof)
    }
}

impl<M: CableModel + ?Sized> fmt::Debug for CableSystem<'_, M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CableSystem")
            .field("dof", &self.dof)
            .finish_non_exhaustive()
    }
}

impl<M: CableModel + ?Sized> System for CableSystem<'_, M> {
    fn dim(&self) -> usize {
        2 * self.dof
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (q, qd) = y.split_at(self.dof);
        let (dq, dqd) = dy.split_at_mut(self.dof);
        dq.copy_from_slice(qd);
        self.model.accelerations(t, q, qd, dqd);
    }
}

/// A [`System`] from a closure `f(t, y, dy)`: for test problems and one-offs.
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// A system of `dim` components whose right-hand side is `f`.
    pub fn new(dim: usize, f: F) -> Self {
        FnSystem { dim, f }
    }
}

impl<F> fmt::Debug for FnSystem<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnSystem")
            .field("dim", &self.dim)
            .finish_non_exhaustive()
    }
}

impl<F: Fn(f64, &[f64], &mut [f64])> System for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
}

/// Settings of an adaptive method.
///
/// The error of a step is Hairer's RMS norm,
/// `sqrt(mean((err_i / (atol + rtol·max(|y_i|, |y_new_i|)))²))`, and a step is
/// accepted when it is at most 1. Both tolerances apply to every component, so
/// for a cable, where `y` is in metres and the angles in radians, `atol` is
/// both an absolute length and an absolute angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptive {
    /// Relative tolerance, `≥ 0`.
    pub rtol: f64,
    /// Absolute tolerance, `> 0` (it keeps the error weights finite where `y_i = 0`).
    pub atol: f64,
    /// Largest step, `> 0`; `f64::INFINITY` for no limit other than the span.
    pub h_max: f64,
    /// First step to try; `None` for Hairer's estimate from `f` at the start.
    pub h_init: Option<f64>,
    /// Limit on attempted steps (accepted and rejected) per call.
    pub max_steps: u64,
}

impl Adaptive {
    /// Tolerances with no step limit, Hairer's first step and at most a million steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Adaptive {
            rtol,
            atol,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 1_000_000,
        }
    }

    /// With a largest step.
    pub fn with_h_max(self, h_max: f64) -> Self {
        Adaptive { h_max, ..self }
    }

    /// With a given first step.
    pub fn with_h_init(self, h_init: f64) -> Self {
        Adaptive {
            h_init: Some(h_init),
            ..self
        }
    }

    /// With a limit on attempted steps.
    pub fn with_max_steps(self, max_steps: u64) -> Self {
        Adaptive { max_steps, ..self }
    }
}

/// An integration method and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classic fourth-order Runge–Kutta with a fixed step.
    ///
    /// Frames must fall on steps (RK4 has no interpolant here), so each frame
    /// interval is cut into `ceil(interval / dt)` equal steps: the step used is
    /// `frame_dt / ceil(frame_dt / dt) ≤ dt`. A relative slack of 1e-9 in the
    /// ceiling keeps `frame_dt = 10·dt` at 10 steps despite rounding. A final
    /// partial interval up to `t_end` is cut the same way. No step limit applies:
    /// the step count, `(t_end − t0) / dt`, is the caller's choice.
    Rk4 {
        /// Largest step, `> 0`.
        dt: f64,
    },
    /// Dormand–Prince 5(4) (Hairer's DOPRI5): seven stages with FSAL, so six
    /// evaluations per step; 4th-order continuous extension at no extra cost;
    /// PI step control (`β = 0.04`, safety 0.9, step ratio in `[0.2, 10]`).
    Dopri5(Adaptive),
    /// Dormand–Prince 8(5,3) (Hairer's DOP853): twelve evaluations per step,
    /// 7th-order continuous extension for three more evaluations in steps that
    /// hold a frame; step control with safety 0.9 and ratio in `[1/3, 6]`. The
    /// choice for tight tolerances.
    Dop853(Adaptive),
}

impl Integrator {
    /// [`Integrator::Rk4`].
    pub fn rk4(dt: f64) -> Self {
        Integrator::Rk4 { dt }
    }

    /// [`Integrator::Dopri5`] with [`Adaptive::new`].
    pub fn dopri5(rtol: f64, atol: f64) -> Self {
        Integrator::Dopri5(Adaptive::new(rtol, atol))
    }

    /// [`Integrator::Dop853`] with [`Adaptive::new`].
    pub fn dop853(rtol: f64, atol: f64) -> Self {
        Integrator::Dop853(Adaptive::new(rtol, atol))
    }

    /// Integrates `system` from `(t0, y0)` forward to `t_end`, calling
    /// `observer(t, y)` at `t0`, at every `t0 + k·frame_dt` before `t_end`, and at
    /// `t_end`. A grid time within `1e-9·frame_dt` of `t_end` is delivered as
    /// `t_end` itself, so the last frame is always at `t_end` exactly; if `t_end`
    /// is off the grid, it is an extra, shorter last interval. `frame_dt` may be
    /// `f64::INFINITY` for just `t0` and `t_end`.
    ///
    /// An observer error stops the integration and is returned with its time.
    /// Pass `&mut f` to keep using a closure afterwards.
    pub fn integrate<S, E, O>(
        &self,
        system: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        frame_dt: f64,
        observer: O,
    ) -> Result<Stats, IntegrateError<E>>
    where
        S: System + ?Sized,
        O: FnMut(f64, &[f64]) -> Result<(), E>,
    {
        self.integrate_counted(system, t0, y0, t_end, frame_dt, observer)
            .map_err(|stopped| stopped.error)
    }

    /// [`Integrator::integrate`], whose error also tells the work done up to it.
    pub fn integrate_counted<S, E, O>(
        &self,
        system: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        frame_dt: f64,
        mut observer: O,
    ) -> Result<Stats, Stopped<E>>
    where
        S: System + ?Sized,
        O: FnMut(f64, &[f64]) -> Result<(), E>,
    {
        let mut stats = Stats::default();
        match self.integrate_into(system, t0, y0, t_end, frame_dt, &mut observer, &mut stats) {
            Ok(()) => Ok(stats),
            Err(error) => Err(Stopped { error, stats }),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn integrate_into<S, E, O>(
        &self,
        system: &S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        frame_dt: f64,
        observer: &mut O,
        stats: &mut Stats,
    ) -> Result<(), IntegrateError<E>>
    where
        S: System + ?Sized,
        O: FnMut(f64, &[f64]) -> Result<(), E>,
    {
        finite("t0", t0, t0.is_finite())?;
        finite("t_end", t_end, t_end.is_finite() && t_end >= t0)?;
        finite("frame_dt", frame_dt, frame_dt > 0.0)?;
        if y0.len() != system.dim() {
            return Err(IntegrateError::Dimension {
                expected: system.dim(),
                found: y0.len(),
            });
        }
        if let Some(index) = first_nonfinite(y0) {
            return Err(IntegrateError::NonFinite { t: t0, index });
        }
        match self {
            Integrator::Rk4 { dt } => {
                finite("dt", *dt, dt.is_finite() && *dt > 0.0)?;
                rk4(system, t0, y0, t_end, frame_dt, *dt, observer, stats)
            }
            Integrator::Dopri5(opts) => {
                opts.validate()?;
                adaptive::<dopri5::Dopri5, _, _, _>(
                    opts, system, t0, y0, t_end, frame_dt, observer, stats,
                )
            }
            Integrator::Dop853(opts) => {
                opts.validate()?;
                adaptive::<dop853::Dop853, _, _, _>(
                    opts, system, t0, y0, t_end, frame_dt, observer, stats,
                )
            }
        }
    }
}

impl Adaptive {
    fn validate<E>(&self) -> Result<(), IntegrateError<E>> {
        finite("rtol", self.rtol, self.rtol.is_finite() && self.rtol >= 0.0)?;
        finite("atol", self.atol, self.atol.is_finite() && self.atol > 0.0)?;
        finite("h_max", self.h_max, self.h_max > 0.0)?;
        if let Some(h) = self.h_init {
            finite("h_init", h, h.is_finite() && h > 0.0)?;
        }
        Ok(())
    }
}

fn finite<E>(what: &'static str, value: f64, ok: bool) -> Result<(), IntegrateError<E>> {
    if ok {
        Ok(())
    } else {
        Err(IntegrateError::Invalid { what, value })
    }
}

/// Work done by one call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Steps taken.
    pub accepted: u64,
    /// Steps tried and rejected by the error control (or for a non-finite value).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
}

/// Why an integration stopped early. `E` is the observer's error type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrateError<E = Infallible> {
    /// A component of the state, or of `f`, is NaN or infinite. With an adaptive
    /// method this is reported only once smaller steps cannot avoid it; `t` is
    /// then the time of the first evaluation that failed.
    #[error("component {index} of the state went non-finite at t = {t}")]
    NonFinite {
        /// Time of the failing evaluation or state.
        t: f64,
        /// Index into `y` (for a cable, `index < dof` is `q`, the rest `q̇`).
        index: usize,
    },
    /// The error control asked for a step too small to advance `t` meaningfully
    /// (below `16·ε·max(|t|, t_end − t0)`): a singularity, or tolerances finer
    /// than round-off allows.
    #[error("the step size fell to {h:e} at t = {t}")]
    StepTooSmall {
        /// Where the integration stuck.
        t: f64,
        /// The step that was too small.
        h: f64,
    },
    /// [`Adaptive::max_steps`] attempts did not reach `t_end`.
    #[error("gave up at t = {t} after {steps} steps")]
    TooManySteps {
        /// How far the integration got.
        t: f64,
        /// Steps attempted.
        steps: u64,
    },
    /// The observer returned an error.
    #[error("the observer failed at t = {t}")]
    Observer {
        /// The frame time it was called with.
        t: f64,
        /// Its error.
        #[source]
        source: E,
    },
    /// An argument or setting out of range.
    #[error("invalid {what}: {value}")]
    Invalid {
        /// Its name.
        what: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// `y0` does not have [`System::dim`] entries.
    #[error("the system has {expected} components, the initial state {found}")]
    Dimension {
        /// `system.dim()`.
        expected: usize,
        /// `y0.len()`.
        found: usize,
    },
}

/// An [`IntegrateError`] with the work done up to it
/// ([`Integrator::integrate_counted`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct Stopped<E = Infallible> {
    /// Why the integration stopped.
    pub error: IntegrateError<E>,
    /// Steps and evaluations up to then.
    pub stats: Stats,
}

/// An observer that keeps every frame, for tests and small runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    dim: usize,
    times: Vec<f64>,
    states: Vec<f64>,
}

impl Trajectory {
    /// Empty, for states of `dim` components.
    pub fn new(dim: usize) -> Self {
        Trajectory {
            dim,
            times: Vec::new(),
            states: Vec::new(),
        }
    }

    /// The observer to pass to [`Integrator::integrate`].
    pub fn record(&mut self) -> impl FnMut(f64, &[f64]) -> Result<(), Infallible> + '_ {
        |t, y| {
            self.times.push(t);
            self.states.extend_from_slice(y);
            Ok(())
        }
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether no frame was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Frame times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The state of frame `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// `(t, y)` of every frame.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.times
            .iter()
            .copied()
            .zip(self.states.chunks_exact(self.dim.max(1)))
    }
}

/// Frame times after `t0`: `t0 + k·dt` from `k` (no drift), then `t_end`.
struct Frames {
    t0: f64,
    dt: f64,
    t_end: f64,
    k: u64,
    done: bool,
}

impl Frames {
    fn new(t0: f64, dt: f64, t_end: f64) -> Self {
        Frames {
            t0,
            dt,
            t_end,
            k: 1,
            done: t_end <= t0,
        }
    }

    fn peek(&self) -> Option<f64> {
        if self.done {
            return None;
        }
        let t = self.t0 + self.k as f64 * self.dt;
        Some(if t >= self.t_end - 1e-9 * self.dt {
            self.t_end
        } else {
            t
        })
    }

    fn advance(&mut self) {
        if self.peek() == Some(self.t_end) {
            self.done = true;
        } else {
            self.k += 1;
        }
    }
}

fn first_nonfinite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// The first non-finite entry among stage derivatives `k` (blocks of `n`, at
/// nodes `c`), in evaluation order, else in `y_new`: the evaluation that failed.
fn locate(k: &[f64], c: &[f64], t: f64, h: f64, y_new: &[f64]) -> Option<(f64, usize)> {
    let n = y_new.len();
    for (s, &cs) in c.iter().enumerate() {
        if let Some(i) = first_nonfinite(&k[s * n..(s + 1) * n]) {
            return Some((t + cs * h, i));
        }
    }
    first_nonfinite(y_new).map(|i| (t + h, i))
}

/// `out = y + h·Σ_j a_j k_j` over blocks `k_j` of `k`. The increment is summed
/// first and added to `y` once, so `y` is rounded once per stage.
fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[f64]) {
    let n = y.len();
    out.fill(0.0);
    for (j, &aj) in a.iter().enumerate() {
        if aj != 0.0 {
            for (o, &kv) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *o += aj * kv;
            }
        }
    }
    for (o, &yv) in out.iter_mut().zip(y) {
        *o = yv + h * *o;
    }
}

#[allow(clippy::too_many_arguments)]
fn rk4<S, E, O>(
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

/// An embedded Runge–Kutta pair with a continuous extension, driven by
/// [`adaptive`]. Stage derivatives live in one flat buffer of `n`-blocks,
/// block 0 being `f(t, y)` at the start of the step.
trait Scheme {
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

#[allow(clippy::too_many_arguments)]
fn adaptive<Sc, S, E, O>(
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
    const SAFETY: f64 = 0.9;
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
    system.rhs(t0, &y, sc.f0());
    stats.rhs_evals += 1;
    if let Some(index) = first_nonfinite(sc.f0()) {
        return Err(IntegrateError::NonFinite { t: t0, index });
    }
    let span = t_end - t0;
    let h_max = opts.h_max.min(span);
    let mut h = match opts.h_init {
        Some(h) => h.min(h_max),
        None => {
            stats.rhs_evals += 1;
            let f0 = &*sc.f0();
            initial_step(
                system,
                t0,
                &y,
                f0,
                &mut y_new,
                &mut out,
                opts,
                Sc::ORDER,
                h_max,
            )
        }
    };
    let mut t = t0;
    let mut err_old: f64 = 1e-4;
    let mut rejected_last = false;
    // The failure behind the latest rejection, if it was a non-finite value.
    let mut nonfinite: Option<(f64, usize)> = None;
    loop {
        let steps = stats.accepted + stats.rejected;
        if steps >= opts.max_steps {
            return Err(IntegrateError::TooManySteps { t, steps });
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
        stats.rhs_evals += Sc::STEP_EVALS;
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
        let fac11 = err.powf(Sc::EXPONENT);
        if err <= 1.0 {
            let fac = (fac11 / err_old.powf(Sc::BETA) / SAFETY)
                .clamp(1.0 / Sc::FAC_MAX, 1.0 / Sc::FAC_MIN);
            let mut h_new = (h / fac).min(h_max);
            if rejected_last {
                h_new = h_new.min(h);
            }
            err_old = err.max(1e-4);
            let t_new = if last { t_end } else { t + h };
            let mut dense_ready = false;
            while let Some(tf) = frames.peek() {
                if tf > t_new {
                    break;
                }
                let frame = if tf == t_new {
                    &y_new
                } else {
                    if !dense_ready {
                        sc.prepare_dense(system, t, h, &y, &y_new);
                        stats.rhs_evals += Sc::DENSE_EVALS;
                        dense_ready = true;
                    }
                    sc.dense((tf - t) / h, &y, &mut out);
                    if let Some(index) = first_nonfinite(&out) {
                        return Err(IntegrateError::NonFinite { t: tf, index });
                    }
                    &out
                };
                observer(tf, frame).map_err(|source| IntegrateError::Observer { t: tf, source })?;
                frames.advance();
            }
            sc.accept();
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
            h /= (fac11 / SAFETY).min(1.0 / Sc::FAC_MIN);
            stats.rejected += 1;
            rejected_last = true;
        }
    }
}
