//! Static equilibrium: `K q + G(q) = 0`, with the end node held at an anchor
//! as an exact constraint for a fixed end.
//!
//! # Method
//!
//! For an end held at the anchor `a = (x_a, d_a)` (the heavy terminal mass of
//! the dynamic model plays no part), the unknowns are `q` and the anchor's
//! reaction on the cable end, `λ = (λ_X, λ_D)` in the (X, D) frame, a Lagrange
//! multiplier for the two constraints `X_n(q) = x_a`, `D_n(q) = d_a`:
//!
//! `K q + G(q) − J(q)ᵀ λ = 0`, `c(q) = (X_n − x_a, D_n − d_a) = 0`,
//!
//! `J = ∂c/∂q`. A held platform keeps `y = y(0)`; a heaving one is solved
//! for (`k_m y = λ_D`: the anchor pulls it down). A free end has no
//! constraint and no multiplier.
//!
//! 1. **Flexible start.** Without joint springs the equilibrium is explicit
//!    given `λ`: each link lies along the force it carries,
//!    `e_k ∥ λ + g α^w_k ê_D` (the tension branch). The end lands at
//!    `∇Φ(λ)` with `Φ(λ) = Σ l_k |λ + g α^w_k ê_D| (+ λ_D²/2k_m)`, a convex
//!    function, so `λ` is the minimiser of `Φ(λ) − λ·a`, found by Newton's
//!    method with a line search from any start. It exists exactly when the
//!    anchor is nearer than the cable is long. A free end's flexible
//!    equilibrium is the hanging cable (`λ = 0`).
//! 2. **Joint springs** are then switched on: Newton's method with a
//!    backtracking line search on the full system above, from the flexible
//!    solution; where that fails, by continuation in the springs' scale
//!    `s = 0 → 1`, with adaptive steps.
//! 3. **Taut start.** Where the flexible start has no tension-branch solution
//!    (a slack stretch: an anchor nearly straight below the hang-off, or
//!    links too coarse to hang) or step 2 fails, the continuation starts
//!    instead from the flexible equilibrium under a firm pull toward the
//!    anchor, whose end lies elsewhere, and moves the anchor into place as
//!    the springs are switched on.
//!
//! 4. **A current.** With Morison drag in a current, the drag on the cable at
//!    rest, `T_drag(q, 0)`, joins the equations (`K q + G − T_drag − Jᵀλ =
//!    0`): from the still-water solution the current is switched on by
//!    continuation in its speed, the drag's Jacobian by central differences.
//!    A joint the continuation has wound by more than half a turn is unwound
//!    and the solve restarted there (kept if it converges, stable).
//!    (`Options::current = false` keeps the still-water problem.)
//!
//! Every continuation step must land on a stable equilibrium (the stiffness
//! restricted to the motions the anchor allows is positive definite; in a
//! current, no eigenvalue of `M⁻¹K` there has a negative real part), so the
//! solver follows the stable branch it starts from and does not return a
//! buckled or inverted shape that merely balances.
//!
//! Convergence is judged on the residual scaled to dimensionless form (each
//! moment row by `F l_k`, `F` the cable's wet weight plus `|λ|` (plus, in a
//! current, the drag on the cable hanging straight down), the platform
//! row by `F`, the constraints by `L`). A solve that does not reach the
//! tolerance is an error carrying the residual it reached: no shape is
//! returned that is not an equilibrium.

mod continuation;
mod flexible;
mod newton;
mod problem;
mod stability;

use crate::analysis::linear::{DENSE_MEMORY_CAP, dense_bytes};
use crate::model::params::{CableParams, ParamError};
use crate::physics::tension::{self, Tensions};

use newton::inf_norm;
use problem::Problem;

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
    /// [`DENSE_MEMORY_CAP`]; nothing was allocated.
    #[error(
        "the static solve's dense matrices would need {needed} bytes, more than the \
         cap of {cap} bytes (DENSE_MEMORY_CAP)"
    )]
    TooLarge {
        /// Bytes the solve would need ([`dense_memory`]).
        needed: usize,
        /// [`DENSE_MEMORY_CAP`].
        cap: usize,
    },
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
    /// [`solve`] follows stable branches only, so what it returns is stable;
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

/// Solves for the static equilibrium with default [`Options`].
///
/// `y0` is the platform's `y` when it is held (and when a heaving platform
/// without stiffness has no restoring force to fix it); `anchor` is where the
/// end is held, in the user frame (`z` up), and is required for a fixed end.
/// A free end with an anchor is held there too.
pub fn solve(
    params: &CableParams,
    y0: f64,
    anchor: Option<[f64; 2]>,
) -> Result<Equilibrium, StaticsError> {
    solve_with(params, y0, anchor, &Options::default())
}

/// [`solve`] with explicit options.
pub fn solve_with(
    params: &CableParams,
    y0: f64,
    anchor: Option<[f64; 2]>,
    options: &Options,
) -> Result<Equilibrium, StaticsError> {
    params.validate()?;
    if params.end == crate::End::Fixed && anchor.is_none() {
        return Err(StaticsError::NoAnchor);
    }
    if let Some([x, z]) = anchor
        && !(x.is_finite() && z.is_finite())
    {
        return Err(StaticsError::BadAnchor(x, z));
    }
    let needed = dense_memory(params.n());
    if needed > DENSE_MEMORY_CAP {
        return Err(StaticsError::TooLarge {
            needed,
            cap: DENSE_MEMORY_CAP,
        });
    }
    let problem = Problem::new(params, y0, anchor.map(|[x, z]| [x, -z]), options.current);
    problem.check_reachable()?;
    let mut count = Count::default();
    // 1. The flexible start, then the springs switched on.
    let first = match problem.start_flexible(options, &mut count) {
        Ok(z) => return problem.in_current(z, options, count),
        Err(e) => e,
    };
    // 2. Where that fails (a slack stretch in the spring-free line, or the
    // springs reshaping it too much): continuation from a taut spring-free
    // equilibrium with its end where it lies, moving the anchor into place
    // while the springs are switched on.
    let failure = match problem.anchor {
        Some(target) => match problem.start_taut(target, options, &mut count) {
            Ok(z) => return problem.in_current(z, options, count),
            Err(e) => Failure {
                residual: first.residual.min(e.residual),
                iterations: count.iterations,
                stage: format!("{}; from a taut start, {}", first.stage, e.stage),
            },
        },
        None => first,
    };
    Err(failure.into_error(options.tolerance, count.iterations))
}

/// Dense `f64` matrices of the solve's order (`n + 3` at most: `y`, the
/// angles and the anchor's reaction) alive at once at its peak, with a
/// margin. The peak is the stability check of an anchored cable in a current,
/// which holds the stiffness, the basis of the allowed motions, the full
/// inertia and its projection with their products, and the eigenproblem's
/// copies: measured at 6.8 to 7.8 such matrices (100 to 400 links, O(n)
/// terms included); still water, or a free end, takes 2 to 6.
const PEAK_MATRICES: usize = 9;

/// The bytes [`solve`] needs for its dense matrices with `links` links, an
/// upper bound; [`solve`] refuses with [`StaticsError::TooLarge`] above
/// [`DENSE_MEMORY_CAP`].
pub fn dense_memory(links: usize) -> usize {
    dense_bytes(links.saturating_add(3), PEAK_MATRICES)
}

/// Iterations and continuation steps so far.
#[derive(Debug, Clone, Copy, Default)]
struct Count {
    iterations: usize,
    steps: usize,
}

/// How a solve stopped short.
#[derive(Debug, Clone)]
struct Failure {
    /// The smallest scaled residual reached; infinite when only unstable
    /// equilibria were found.
    residual: f64,
    iterations: usize,
    stage: String,
}

impl Failure {
    fn new(residual: f64, iterations: usize, stage: &str) -> Self {
        Failure {
            residual,
            iterations,
            stage: stage.to_string(),
        }
    }

    /// The error reported after `iterations` Newton iterations in all.
    fn into_error(self, tolerance: f64, iterations: usize) -> StaticsError {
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
struct Stage {
    springs: f64,
    anchor: Option<[f64; 2]>,
    current: f64,
}

impl Problem<'_> {
    /// The final stage: springs, anchor and current all in place.
    fn full_stage(&self) -> Stage {
        Stage {
            springs: 1.0,
            anchor: self.anchor,
            current: 1.0,
        }
    }

    /// The equilibrium `z` (at the full stage) as returned to the caller.
    fn finish(&self, z: &[f64], count: Count) -> Equilibrium {
        let (r, rs) = self.residual(z, self.full_stage());
        let (q, lam) = self.unpack(z);
        let (n, off) = (self.n(), self.off());
        let force_residual = inf_norm(&r[..off + n]);
        let position_residual = if self.anchor.is_some() {
            r[off + n].hypot(r[off + n + 1])
        } else {
            0.0
        };
        let g = self.p.gravity;
        let w_c = self.p.terminal.wet_mass;
        // Link n holds the terminal body, which the anchor holds with λ (zero
        // for a free end) and the water pushes with its drag.
        let tensions = match self.rest_forces(&q, 1.0) {
            Some(forces) => {
                let f_c = forces[n];
                let end = [-lam[0] - f_c[0], -lam[1] - f_c[1] - g * w_c];
                tension::at_rest_in_flow(self.p, end, &forces[..n])
            }
            None => tension::at_rest(self.p, [-lam[0], -lam[1] - g * w_c]),
        };
        let stable = self.stable_at(z, self.full_stage());
        Equilibrium {
            q,
            platform_free: self.y_free,
            anchor: self.anchor.map(|[x, d]| [x, -d]),
            anchor_force: self.anchor.map(|_| [-lam[0], lam[1]]),
            tensions,
            residual: inf_norm(&rs),
            force_residual,
            position_residual,
            iterations: count.iterations,
            continuation_steps: count.steps,
            stable,
            reaction: self.anchor.map(|_| lam),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::End;
    use crate::model::params::MAX_LINKS;

    #[test]
    fn the_memory_estimate_grows_as_the_square_of_the_links() {
        assert_eq!(dense_memory(0), 3 * 3 * 8 * PEAK_MATRICES);
        assert_eq!(dense_memory(97), 100 * 100 * 8 * PEAK_MATRICES);
        assert_eq!(dense_memory(usize::MAX), usize::MAX);
        assert!(dense_memory(60) < DENSE_MEMORY_CAP);
        assert!(dense_memory(MAX_LINKS) > DENSE_MEMORY_CAP);
    }

    #[test]
    fn a_solve_over_the_memory_cap_is_refused_before_it_starts() {
        let params = CableParams::paper(MAX_LINKS, End::Free);
        let start = std::time::Instant::now();
        let err = solve(&params, 0.0, None).unwrap_err();
        // Refused before anything of size n² is built: far quicker than one
        // dense factorisation at 5000 unknowns.
        assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
        let needed = dense_memory(MAX_LINKS);
        assert_eq!(
            err,
            StaticsError::TooLarge {
                needed,
                cap: DENSE_MEMORY_CAP
            }
        );
        let message = err.to_string();
        assert!(message.contains(&needed.to_string()), "{message}");
        assert!(message.contains(&DENSE_MEMORY_CAP.to_string()), "{message}");
    }
}
