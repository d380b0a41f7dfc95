//! Why the stepper refuses a call.

use crate::analysis::statics::StaticsError;
use crate::model::params::ParamError;

/// What went wrong in a [`super::Coupled`] call; the cable is left as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// `t` is NaN or infinite.
    #[error("t must be finite, got {}", crate::shown(*.0))]
    BadTime(f64),
    /// `dt` is not positive and finite, or too small against `t` for the
    /// integrators to resolve ([`super::STEP_ULPS`] ulps of `t`, or of 1 s
    /// before `t` = 1 s: [`super::shortest_step`]).
    #[error(
        "dt must be positive and finite, and longer than {} ulps of t = {} (of 1 s while |t| < 1 s): {:e} s, got {}",
        super::STEP_ULPS,
        crate::shown(*t),
        super::shortest_step(*t),
        crate::shown(*dt)
    )]
    BadStep {
        /// The step given.
        dt: f64,
        /// The time it starts from.
        t: f64,
    },
    /// A vector of the wrong length.
    #[error("{what} has {found} components, expected {expected}")]
    Length {
        /// `pos`, `vel`, `acc`, `q0`, `qd0`.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A component that is NaN or infinite.
    #[error("{what}[{index}] = {value} is not finite")]
    NotFinite {
        /// `pos`, `vel`, `acc`, `q0`, `qd0`.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Horizontal motion given to the planar model.
    #[error(
        "the planar model's hang-off moves only vertically: {what}[0] (x) must be 0, got \
         {value} (the 3D model, dimensions = 3, takes surge and sway)"
    )]
    Surge {
        /// `pos`, `vel` or `acc`.
        what: &'static str,
        /// The horizontal component given.
        value: f64,
    },
    /// A step that starts neither where the cable is nor where the last step started.
    #[error(
        "a step from t = {}, but the cable is at t = {now}{}",
        crate::shown(*t),
        match repeatable {
            Some(t0) => format!(" (and the last step, which can be repeated, started at t = {t0})"),
            None => String::new(),
        }
    )]
    Time {
        /// The `t` given.
        t: f64,
        /// Where the cable is.
        now: f64,
        /// Where the last step started, if it can be repeated.
        repeatable: Option<f64>,
    },
    /// The integration failed (or the force went non-finite).
    #[error("the cable's integration failed: {0}")]
    Integrate(String),
    /// A state of the wrong length for [`super::Coupled::set_state`].
    #[error("a state of this cable has {expected} numbers, got {found}")]
    StateLength {
        /// [`super::Coupled::state_len`].
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A state entry that is NaN or infinite.
    #[error("state[{index}] = {value} is not finite")]
    StateNotFinite {
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A 3D state whose link direction is not a unit vector (the model
    /// moves each `e_i` on the unit sphere; another length is no cable).
    #[error(
        "state: link {link}'s direction e_{link} has length {norm}, not 1 (state[{index}..{}])",
        index + 3
    )]
    StateDirection {
        /// The link, from 1.
        link: usize,
        /// Its first entry in the state.
        index: usize,
        /// `|e_i|`.
        norm: f64,
    },
    /// The parameters cannot make the model.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The static solve behind the stiffness failed.
    #[error("stiffness: {0}")]
    Statics(#[from] StaticsError),
    /// The scenario's initial shape, a static equilibrium, could not be solved.
    #[error("the initial shape: {0}")]
    InitialShape(StaticsError),
    /// The stiffness of this case is not something the planar static solve can give.
    #[error("stiffness: {0}")]
    Stiffness(String),
}
