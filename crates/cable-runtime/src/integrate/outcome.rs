//! What an integration reports: the work done, and why it stopped early.

use std::convert::Infallible;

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
