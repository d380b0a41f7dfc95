//! Time integration of `y' = f(t, y)`: classic RK4, Dormand–Prince 5(4),
//! DOP853 and, for stiff problems (a cable on the seabed), the implicit
//! Radau IIA of order 5, for any [`System`]; [`CableSystem`] turns a [`CableModel`] into one.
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

mod adaptive;
mod dop853;
mod dopri5;
mod frames;
mod kinks;
mod lu;
mod newton;
mod radau5;
mod radau5_tableau;
mod rk4;
mod switches;
mod trajectory;

mod outcome;
mod settings;
mod system;

pub use outcome::{IntegrateError, Stats, Stopped};
pub use settings::Adaptive;
pub use system::{CableSystem, FnSystem, System};
pub use trajectory::Trajectory;

use adaptive::adaptive;
use frames::first_nonfinite;
use rk4::rk4;
use settings::finite;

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
    /// Radau IIA of order 5 (Hairer and Wanner's RADAU5: three stages,
    /// stage order 3, L-stable): implicit, so its step is set by accuracy
    /// alone, not by the fastest decaying motion. The choice for stiff contact
    /// (a seabed at MoorDyn's default stiffness and damping). The stages are
    /// solved by simplified Newton iterations with a forward-difference
    /// Jacobian, kept while they converge fast and reduced to `dof × dof`
    /// for mechanical systems ([`System::second_order`]); the error estimate
    /// is Hairer's stiffly filtered one, the step control Gustafsson's; the
    /// tolerances are scaled as in RADAU5 (`0.1 rtol^(2/3)`) so that the
    /// global error comes out near `rtol`; frames come from the collocation
    /// polynomial (3rd order). Counts the Jacobian's and Newton's
    /// evaluations in [`Stats::rhs_evals`].
    Radau5(Adaptive),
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

    /// [`Integrator::Radau5`] with [`Adaptive::new`].
    pub fn radau5(rtol: f64, atol: f64) -> Self {
        Integrator::Radau5(Adaptive::new(rtol, atol))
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
            Integrator::Radau5(opts) => {
                opts.validate()?;
                adaptive::<radau5::Radau5, _, _, _>(
                    opts, system, t0, y0, t_end, frame_dt, observer, stats,
                )
            }
        }
    }
}

#[cfg(test)]
mod radau5_tests;
#[cfg(test)]
mod tests;
