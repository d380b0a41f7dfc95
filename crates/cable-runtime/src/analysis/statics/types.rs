//! What the static solve takes and gives: its options, its result, its
//! errors, and the bookkeeping its stages share.

use crate::model::params::{CableParams, ParamError};
use crate::physics::tension::Tensions;

/// Tolerances and limits of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Largest scaled residual accepted as converged.
    pub tolerance: f64,
    /// Newton iterations per solve (each continuation step is one solve).
    pub max_iterations: usize,
    /// The smallest continuation step in the springs' scale before giving up.
    pub min_step: f64,
    /// Include the drag of a steady current (Morison drag on the cable at rest
    /// in the flow), for the steady deflected shape; `false` for the
    /// still-water problem whatever the parameters say.
    pub current: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-11,
            max_iterations: 60,
            min_step: 1.0 / 4096.0,
            current: true,
        }
    }
}

/// Why no equilibrium was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StaticsError {
    /// The anchor cannot be reached with the cable taut or slack.
    #[error(
        "no static equilibrium: the anchor is {distance:.6} m from the hang-off{}, \
         but the cable is only {length:.6} m long",
        if *.horizontal { " horizontally" } else { "" }
    )]
    Unreachable {
        /// Distance from the hang-off (horizontal only, for a heaving platform), m.
        distance: f64,
        /// The cable's length, m.
        length: f64,
        /// Whether `distance` is the horizontal distance only.
        horizontal: bool,
    },
    /// The anchor is nearer the hang-off than the rigid links can fold.
    #[error(
        "no static equilibrium: the anchor is {distance:.6} m from the hang-off, but the \
         cable's rigid links cannot bring its end nearer than {min:.6} m"
    )]
    TooNear {
        /// Distance from the hang-off, m.
        distance: f64,
        /// `2 l_max − L`, the nearest the end can come, m.
        min: f64,
    },
    /// Newton's method did not reach the tolerance.
    #[error(
        "the static solve did not converge: scaled residual {residual:.3e} \
         (tolerance {tolerance:.1e}) after {iterations} Newton iterations, {stage}"
    )]
    NotConverged {
        /// The smallest scaled residual reached.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// Newton iterations in all.
        iterations: usize,
        /// Where it stopped, e.g. "with the joint springs at 37 % of their stiffness".
        stage: String,
    },
    /// Newton's method converged, but only to unstable equilibria: the
    /// stable branch followed from the start ends (it buckles or folds).
    #[error(
        "the static solve found only unstable equilibria after {iterations} Newton \
         iterations, {stage}"
    )]
    OnlyUnstable {
        /// Newton iterations in all.
        iterations: usize,
        /// Where it stopped.
        stage: String,
    },
    /// A fixed end needs an anchor.
    #[error("a fixed end needs an anchor position for the static solve")]
    NoAnchor,
    /// The anchor position is not finite.
    #[error("the anchor position must be finite, got ({0}, {1})")]
    BadAnchor(f64, f64),
    /// The parameters are invalid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The dense matrices of the solve would take more memory than
    /// [`DENSE_MEMORY_CAP`](crate::analysis::linear::DENSE_MEMORY_CAP); nothing was allocated.
    #[error(
        "the static solve's dense matrices would need {needed} bytes, more than the \
         cap of {cap} bytes (DENSE_MEMORY_CAP)"
    )]
    TooLarge {
        /// Bytes the solve would need ([`dense_memory`](super::dense_memory)).
        needed: usize,
        /// [`DENSE_MEMORY_CAP`](crate::analysis::linear::DENSE_MEMORY_CAP).
        cap: usize,
    },
}

impl StaticsError {
    /// Whether the anchor itself is the problem (out of reach, too near, not
    /// finite, missing), not the solve: a scenario's error then names
    /// `initial.anchor` rather than `initial.shape`.
    pub fn is_about_the_anchor(&self) -> bool {
        matches!(
            self,
            StaticsError::Unreachable { .. }
                | StaticsError::TooNear { .. }
                | StaticsError::BadAnchor(..)
                | StaticsError::NoAnchor
        )
    }
}

/// A static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// `q = [y, θ_1..θ_n]`.
    pub q: Vec<f64>,
    /// Whether `y` was solved for (a heaving platform) or held at `y(0)`.
    pub platform_free: bool,
    /// The anchor in the user frame (`x`, `z` up), for an end held there.
    pub anchor: Option<[f64; 2]>,
    /// The force the cable (with its terminal body) exerts on the anchor, user frame, N.
    pub anchor_force: Option<[f64; 2]>,
    /// Joint forces at rest (see [`Tensions`]).
    pub tensions: Tensions,
    /// The scaled residual reached (dimensionless, see the module docs).
    pub residual: f64,
    /// Largest moment residual `|K q + G − Jᵀλ|`, N m (N for the platform row).
    pub force_residual: f64,
    /// Distance of the end node from the anchor, m.
    pub position_residual: f64,
    /// Newton iterations in all, flexible start included.
    pub iterations: usize,
    /// Continuation steps in the springs' scale (1 when Newton went straight there).
    pub continuation_steps: usize,
    /// Whether the equilibrium is stable: the stiffness `K + ∂G/∂q − Σ λ ∂²c`,
    /// restricted to the motions the constraints allow, is positive definite.
    /// [`solve`](super::solve) follows stable branches only, so what it returns is stable;
    /// the flag is checked again on the final state. In a current the drag's
    /// `−∂T/∂q` joins the stiffness, which is then not symmetric: stable means
    /// every eigenvalue has a positive real part (no static divergence).
    pub stable: bool,
    /// `λ` in (X, D): the anchor's reaction on the cable end.
    pub(crate) reaction: Option<[f64; 2]>,
}

impl Equilibrium {
    /// `|anchor_force|`, N.
    pub fn anchor_tension(&self) -> Option<f64> {
        self.anchor_force.map(|[x, z]| x.hypot(z))
    }

    /// The nodes `P_0..P_n` in the user frame.
    pub fn nodes(&self, params: &CableParams) -> Vec<[f64; 2]> {
        let mut out = vec![[0.0; 2]; params.n() + 1];
        crate::model::node_positions(params, &self.q, &mut out);
        out
    }
}

/// Iterations and continuation steps so far.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Count {
    pub(super) iterations: usize,
    pub(super) steps: usize,
}

/// How a solve stopped short (also the solve in space's,
/// [`crate::analysis::statics3`]).
#[derive(Debug, Clone)]
pub(crate) struct Failure {
    /// The smallest scaled residual reached; infinite when only unstable
    /// equilibria were found.
    pub(super) residual: f64,
    pub(super) iterations: usize,
    pub(super) stage: String,
}

impl Failure {
    pub(crate) fn new(residual: f64, iterations: usize, stage: &str) -> Self {
        Failure {
            residual,
            iterations,
            stage: stage.to_string(),
        }
    }

    /// The error reported after `iterations` Newton iterations in all.
    pub(crate) fn into_error(self, tolerance: f64, iterations: usize) -> StaticsError {
        if self.residual.is_finite() {
            StaticsError::NotConverged {
                residual: self.residual,
                tolerance,
                iterations,
                stage: self.stage,
            }
        } else {
            StaticsError::OnlyUnstable {
                iterations,
                stage: self.stage,
            }
        }
    }
}

/// A point on a continuation path: the springs' scale, the anchor (X, D) and
/// the current's scale.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stage {
    pub(super) springs: f64,
    pub(super) anchor: Option<[f64; 2]>,
    pub(super) current: f64,
    /// The seabed's contact stiffness as a fraction of its own.
    pub(super) bed: f64,
}
