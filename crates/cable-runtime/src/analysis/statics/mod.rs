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
//!    On a seabed the bed's stiffness is raised after each of these from
//!    1e-6 of its own, so the line first hangs through a soft bed.
//! 4. **Laid on the bed.** An anchored line that reaches the bed starts,
//!    before all else, from the inextensible catenary with touchdown laid on
//!    the bed (`Problem::laid_to_anchor`), and is relaxed from there to the
//!    full problem by pseudo-transient continuation with the anchor held
//!    exactly (below). Near slack the steps above lose the stable branch: the
//!    grounded part, sunk into the soft bed, buckles under its push. Where
//!    the relaxation fails, steps 1–3 follow, and last the springs are
//!    switched on from the laid start at the bed's own stiffness. A grounded
//!    part that runs downhill to its anchor near slack pushes on it: its
//!    weight down the slope exceeds what the touchdown pulls, and the joint
//!    springs hold the compressed stretch. (A free end longer than the water is deep starts
//!    laid on the bed before all else, and is relaxed from there to the
//!    full problem by pseudo-transient continuation, `(J + σ D) δ = −r` with
//!    `J + σ D` positive definite and `σ` falling with the residual: Newton's
//!    line search creeps there, its full steps carrying nodes through the
//!    bed. The springs' continuation is its fallback. In a current such a
//!    line, laid downstream on a flat bed, is relaxed into the whole current
//!    at once, before the continuation of step 5.)
//!
//! 5. **A current.** With Morison drag in a current, the drag on the cable at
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
mod relax;
mod stability;

mod result;
mod types;

pub use types::{Equilibrium, Options, StaticsError};

use crate::analysis::linear::{DENSE_MEMORY_CAP, dense_bytes};
use crate::model::params::CableParams;

use problem::Problem;
use types::Count;
pub(crate) use types::Failure;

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
    // 0. A free end longer than the water is deep: laid on the bed, relaxed.
    let grounded = match problem.start_grounded(options, &mut count) {
        Some(Ok(z)) => return problem.in_current(z, options, count),
        Some(Err(e)) => Some(e),
        None => None,
    };
    // 0. An anchored line that reaches the bed: laid on it, relaxed.
    if let Some(z) = problem.laid_relaxed(options, &mut count) {
        return problem.in_current(z, options, count);
    }
    // 1. The flexible start, then the springs switched on.
    let first = match problem
        .start_flexible(options, &mut count)
        .and_then(|z| problem.onto_seabed(z, options, &mut count))
    {
        Ok(z) => return problem.in_current(z, options, count),
        Err(e) => e,
    };
    // 2. Where that fails (a slack stretch in the spring-free line, or the
    // springs reshaping it too much): continuation from a taut spring-free
    // equilibrium with its end where it lies, moving the anchor into place
    // while the springs are switched on.
    let failure = match problem.anchor {
        Some(target) => match problem
            .start_taut(target, options, &mut count)
            .and_then(|z| problem.onto_seabed(z, options, &mut count))
        {
            Ok(z) => return problem.in_current(z, options, count),
            // 3. Near slack on a bed: laid on it from the catenary with
            // touchdown, the springs switched on at the bed's own stiffness.
            Err(e) => {
                let laid = match problem.start_laid(options, &mut count) {
                    Some(Ok(z)) => return problem.in_current(z, options, count),
                    Some(Err(l)) => Some(l),
                    None => None,
                };
                Failure {
                    residual: first
                        .residual
                        .min(e.residual)
                        .min(laid.as_ref().map_or(f64::INFINITY, |l| l.residual)),
                    iterations: count.iterations,
                    stage: match laid {
                        Some(l) => format!(
                            "{}; from a taut start, {}; laid on the bed, {}",
                            first.stage, e.stage, l.stage
                        ),
                        None => format!("{}; from a taut start, {}", first.stage, e.stage),
                    },
                }
            }
        },
        None => match grounded {
            Some(e) => Failure {
                residual: first.residual.min(e.residual),
                iterations: count.iterations,
                stage: format!("laid on the bed, {}; hanging, {}", e.stage, first.stage),
            },
            None => first,
        },
    };
    let failure = match problem.slack_excess() {
        Some((excess, way)) => Failure {
            stage: format!(
                "{}; the line is slack: its {:.3} m are {:.3} m more than the {:.3} m from the \
                 hang-off straight down to the bed and along it to the anchor, so no tension \
                 holds it and its rigid links have no shape but with the excess folded or \
                 arched on the bed (move the anchor {excess:.3} m farther out, or shorten the \
                 line)",
                failure.stage,
                problem.p.length(),
                excess,
                way,
            ),
            ..failure
        },
        None => failure,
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

    /// The anchor's multiplier `λ` is its force on the line's end node in
    /// `(x, depth)`: the residual of the last link changes by that force's
    /// virtual work, `λ·∂P_n/∂θ_n`. So on a last link lying along `+x`, a
    /// `λ` toward the platform pushes it (compression, which the failure
    /// message reports) and one away from it pulls.
    #[test]
    fn the_anchor_pushing_the_line_s_end_is_compression() {
        use problem::Problem;
        use types::Stage;
        let params = CableParams::paper(4, End::Fixed);
        let problem = Problem::new(&params, 0.0, Some([10.0, 5.0]), false);
        let q = [0.0, 0.3, 0.6, 1.2, std::f64::consts::FRAC_PI_2];
        let stage = Stage {
            springs: 1.0,
            anchor: Some([10.0, 5.0]),
            current: 0.0,
            bed: 1.0,
        };
        let last = problem.off() + problem.n() - 1;
        let r = |lam: [f64; 2]| problem.residual(&problem.pack(&q, lam), stage).0[last];
        let l = params.links[3].length;
        let (sn, cs) = q[4].sin_cos();
        let virtual_work = |[fx, fd]: [f64; 2]| fx * l * cs - fd * l * sn;
        for lam in [[-10.0, 0.0], [3.0, -2.0]] {
            let change = r(lam) - r([0.0, 0.0]);
            assert!((change + virtual_work(lam)).abs() < 1e-9, "{change}");
        }
        let push = problem.end_compression(&problem.pack(&q, [-10.0, 0.0]));
        assert!(push.is_some_and(|p| (p - 10.0).abs() < 1e-12), "{push:?}");
        assert_eq!(
            problem.end_compression(&problem.pack(&q, [10.0, 0.0])),
            None
        );
    }
}
