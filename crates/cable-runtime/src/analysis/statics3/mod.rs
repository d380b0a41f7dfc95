//! Static equilibrium of the 3D model (docs/model3d.md, "Statics in
//! space"), for a line whose equilibrium leaves every vertical plane: an
//! anchored line in a current that crosses its plane, or on a seabed that
//! slopes across it.
//!
//! # Method
//!
//! The unknowns are each link's direction `e_i`, moved by two rotations in
//! its tangent plane (`e ← (e + a n_1 + b n_2)/|…|`, so no chart is singular),
//! the heave of a free platform, and the anchor's reaction `λ` on the end.
//! The equations are the virtual work of the loads at rest on each
//! direction, projected on its tangent plane,
//!
//! `Q_i = l_i S_i + (l_i/2) F_i + τ_i × e_i`, `(I − e_i e_iᵀ) Q_i = 0`,
//!
//! with `F_i` the force at link `i`'s centre (wet weight, drag in the current
//! at rest, the seabed's push on its lower node), `τ_i` its joint springs'
//! couple, and `S_i` the loads on everything below it (links `i+1..n`, the end
//! body, `λ`); the heave's balance `k_m y = −(S_1)_z − g (Σ w + w_c)` (the
//! static pull cancelled as in the dynamics); and `P_n = a`. They are the
//! dynamic model's own applied sweep at `q̇ = 0`, so a state that solves
//! them is at rest in the simulation too.
//!
//! The solve starts from the planar equilibrium of the same line in still
//! water, the seabed's gradient resolved in its plane ([`from_plane`]), and
//! switches on the current and the gradient across the plane by
//! continuation (interpolated as vectors) on a softened bed ([`Path`]),
//! each step by Newton's method with a central-difference Jacobian, and
//! each step's equilibrium checked plausible and, on the firm bed, stable
//! ([`Problem::stable`]), so the solve follows the stable branch it starts
//! on. Convergence is judged on the residual scaled as the planar solve's:
//! moments over `F l_i`, the heave over `F`, the end's distance over `L`.

mod problem;
mod stability;

use crate::analysis::statics::{self, Options, StaticsError};
use crate::model::params::CableParams;
use crate::space::vec3::{V3, dot, norm, scale, sub};
use problem::{Problem, State, max_abs};

/// A static equilibrium in space.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium3 {
    /// `q = [P_0, e_1..e_n]`, the 3D model's layout.
    pub q: Vec<f64>,
    /// Whether the heave was solved for (a free platform) or held.
    pub platform_free: bool,
    /// Where the end is held, world frame, m.
    pub anchor: Option<V3>,
    /// The force the cable exerts on the anchor, N.
    pub anchor_force: Option<V3>,
    /// The force the part above joint `i − 1` exerts on the part below
    /// (`i = 1..n`, at index `i − 1`): the joint's force at rest, N.
    pub joints: Vec<V3>,
    /// The scaled residual reached.
    pub residual: f64,
    /// Largest tangent moment residual, N m (N for the heave).
    pub force_residual: f64,
    /// Distance of the end node from the anchor, m.
    pub position_residual: f64,
    /// Newton iterations in all.
    pub iterations: usize,
    /// Continuation steps in `s`.
    pub continuation_steps: usize,
    /// Whether the equilibrium is stable (see the module docs).
    pub stable: bool,
}

impl Equilibrium3 {
    /// The nodes `P_0..P_n`, world frame.
    pub fn nodes(&self, params: &CableParams) -> Vec<V3> {
        let mut out = vec![[0.0; 3]; params.n() + 1];
        crate::space::node_positions(params, &self.q, &mut out);
        out
    }

    /// `|joint 1's force|`: the top tension, N.
    pub fn top_tension(&self) -> f64 {
        self.joints.first().map_or(0.0, |&f| norm(f))
    }

    /// The force the cable exerts on the hang-off, N.
    pub fn hang_off_force(&self) -> V3 {
        self.joints.first().map_or([0.0; 3], |&f| scale(-1.0, f))
    }

    /// `|anchor_force|`, N.
    pub fn anchor_tension(&self) -> Option<f64> {
        self.anchor_force.map(norm)
    }

    /// Link `i`'s axial force (`i = 1..n`): positive in tension.
    pub fn axial(&self, i: usize) -> f64 {
        let e = problem::unit(&self.q[3 * i..3 * i + 3]);
        -dot(self.joints[i - 1], e)
    }
}

/// `start` and `target` mixed at `s`: the seabed's gradient and the current's
/// surface and shear velocities interpolated as vectors. Everything else is
/// `target`'s.
fn blend(start: &CableParams, target: &CableParams, s: f64) -> CableParams {
    let mut p = target.clone();
    if let (Some(bed), Some(a)) = (&mut p.seabed, &start.seabed) {
        let b = bed.slope;
        bed.slope = [0, 1].map(|i| a.slope[i] + s * (b[i] - a.slope[i]));
    }
    let dir = |c: &crate::Current| [c.heading.cos(), c.heading.sin()];
    let (ca, cb) = (start.hydro.current, target.hydro.current);
    let (da, db) = (dir(&ca), dir(&cb));
    let mix = |va: f64, vb: f64| [0, 1].map(|i| (1.0 - s) * va * da[i] + s * vb * db[i]);
    let (surface, shear) = (mix(ca.surface, cb.surface), mix(ca.shear, cb.shear));
    let lead = if surface[0].hypot(surface[1]) > 0.0 {
        surface
    } else {
        shear
    };
    let heading = if lead[0].hypot(lead[1]) > 0.0 {
        lead[1].atan2(lead[0])
    } else {
        cb.heading
    };
    let (sn, cs) = heading.sin_cos();
    p.hydro.current.heading = heading;
    p.hydro.current.surface = surface[0] * cs + surface[1] * sn;
    p.hydro.current.shear = shear[0] * cs + shear[1] * sn;
    p
}

/// The equilibrium in space of `target` (world frame), an anchored line,
/// from its planar equilibrium in still water: `plane` is the same line in
/// the frame of its vertical plane (horizontal axis `u = (cos ψ, sin ψ)`),
/// the bed's gradient resolved along it, solved with the platform at `y0`
/// and the end at `anchor.0` (`[x, z]` in that plane); the shape is turned
/// into the world with its hang-off at `hang_off` (where the planar solve
/// put it if `None`) and its end at `anchor.1`. Then [`solve`] switches on
/// the current and the gradient across the plane.
pub fn from_plane(
    plane: &CableParams,
    y0: f64,
    target: &CableParams,
    u: [f64; 2],
    hang_off: Option<V3>,
    anchor: ([f64; 2], V3),
) -> Result<Equilibrium3, StaticsError> {
    let still = Options {
        current: false,
        ..Default::default()
    };
    let planar = statics::solve_with(plane, y0, Some(anchor.0), &still)?;
    let (mut q, _) = crate::space::from_planar(&planar.q, &vec![0.0; planar.q.len()]);
    for e in q.chunks_exact_mut(3) {
        let (x, y) = (e[0], e[1]);
        e[0] = u[0] * x - u[1] * y;
        e[1] = u[1] * x + u[0] * y;
    }
    if let Some(p) = hang_off {
        q[..3].copy_from_slice(&p);
    }
    // The start in the world: still water, the bed's gradient along the
    // plane only.
    let mut start = target.clone();
    (start.hydro.current.surface, start.hydro.current.shear) = (0.0, 0.0);
    if let Some(bed) = &mut start.seabed {
        let along = bed.slope[0] * u[0] + bed.slope[1] * u[1];
        bed.slope = [along * u[0], along * u[1]];
    }
    // The anchor's reaction on the end, turned into the world.
    let [fx, fz] = planar.anchor_force.unwrap_or_default();
    let reaction = [-fx * u[0], -fx * u[1], -fz];
    solve(
        &start,
        target,
        &q,
        Some(anchor.1),
        reaction,
        planar.platform_free,
        &Options::default(),
    )
}

/// The equilibrium of `target` from `q0`, an equilibrium of `start` (the same
/// line with what crosses the plane left out, see the module docs), with the
/// end held at `anchor` (world frame), whose reaction on the end there is
/// `reaction` (zero if not known), and the heave solved for where `y_free`.
/// Fails with the residual reached where a continuation step cannot converge
/// to a stable equilibrium at the smallest step.
pub fn solve(
    start: &CableParams,
    target: &CableParams,
    q0: &[f64],
    anchor: Option<V3>,
    reaction: V3,
    y_free: bool,
    options: &Options,
) -> Result<Equilibrium3, StaticsError> {
    target.validate()?;
    start.validate()?;
    let n = target.n();
    let needed = crate::analysis::statics::dense_memory(2 * n);
    if needed > crate::analysis::DENSE_MEMORY_CAP {
        return Err(StaticsError::TooLarge {
            needed,
            cap: crate::analysis::DENSE_MEMORY_CAP,
        });
    }
    // Given the start's reaction, the start is balanced to its solve's
    // tolerance. Else Newton's first step finds it (the equations are linear
    // in λ), but a near-slack line's grounded part, whose sideways stiffness
    // is its small tension, then takes that step's rounding sideways.
    let mut state = State {
        q: q0.to_vec(),
        lam: reaction,
    };
    let path = Path {
        start,
        target,
        bed: target.seabed.is_some(),
    };
    let (mut iterations, mut steps) = (0, 0);
    let (mut tau, mut step) = (0.0f64, 0.0f64);
    let mut best = f64::INFINITY;
    // Whether the last step that failed converged to an unstable state.
    let mut unstable = false;
    loop {
        let at = (tau + step).min(path.end());
        let (params, firm) = path.at(at);
        let mut problem = Problem::new(params, anchor, y_free);
        let result = problem.newton(state.clone(), options.tolerance, options.max_iterations);
        let converged = match result {
            // The softened beds on the way hold the line deep, where their
            // push may buckle it: only the firm bed's steps are checked.
            Ok((next, it, _)) if problem.plausible(&next) && (!firm || problem.stable(&next)) => {
                iterations += it;
                state = next;
                true
            }
            Ok((_, it, _)) => {
                iterations += it;
                unstable = true;
                false
            }
            Err((residual, it)) => {
                iterations += it;
                best = best.min(residual);
                unstable = false;
                false
            }
        };
        if converged {
            steps += usize::from(step > 0.0);
            tau = at;
            if tau >= path.end() {
                // The last step's bed is the firm one: checked stable above.
                return Ok(finish(
                    &mut problem,
                    state,
                    iterations,
                    steps.max(1),
                    y_free,
                ));
            }
            step = if step == 0.0 {
                1.0
            } else {
                (2.0 * step).min(1.0)
            };
        } else if step == 0.0 {
            return Err(failure(
                best,
                options.tolerance,
                iterations,
                path.stage(0.0),
            ));
        } else {
            step *= 0.5;
            if step < options.min_step {
                let best = if unstable { f64::INFINITY } else { best };
                return Err(failure(
                    best,
                    options.tolerance,
                    iterations,
                    path.stage(tau),
                ));
            }
        }
    }
}

/// The seabed's stiffness while what crosses the plane is switched on, as a
/// fraction of its own. A step that turns the suspended part out of its
/// plane moves the grounded nodes by the rotations' second order, and on
/// the firm bed a centimetre of that is a force larger than the step's
/// loads: Newton's full steps overshoot and its line search creeps. On a
/// bed a hundred times softer both are gone, and the stiffness is then
/// raised back, which only lifts the grounded nodes.
const SOFT_BED: f64 = 1e-2;

/// The continuation's path in `τ`: on a seabed, `τ ∈ [0, 1]` softens it
/// (geometrically, to [`SOFT_BED`]), `[1, 2]` switches on what crosses the
/// plane, `[2, 3]` firms the bed again; without one, `τ ∈ [1, 2]` alone.
struct Path<'a> {
    start: &'a CableParams,
    target: &'a CableParams,
    bed: bool,
}

impl Path<'_> {
    fn end(&self) -> f64 {
        if self.bed { 3.0 } else { 1.0 }
    }

    /// What crosses the plane, `s ∈ [0, 1]`, at `τ`.
    fn crossing(&self, tau: f64) -> f64 {
        if self.bed {
            (tau - 1.0).clamp(0.0, 1.0)
        } else {
            tau
        }
    }

    /// Where the path stopped at `τ`, for the error.
    fn stage(&self, tau: f64) -> String {
        let percent = |t: f64| 100.0 * t.clamp(0.0, 1.0);
        if !self.bed || (1.0..2.0).contains(&tau) {
            format!(
                "in space, with what crosses the static plane (the current's velocity and the \
                 seabed's slope across it) at {:.1} % of its size",
                percent(self.crossing(tau))
            )
        } else if tau < 1.0 {
            format!(
                "in space, softening the seabed for the crossing loads ({:.1} % of the way)",
                percent(tau)
            )
        } else {
            format!(
                "in space, with the crossing loads on, raising the softened seabed's stiffness \
                 back to its own ({:.1} % of the way, in its logarithm)",
                percent(tau - 2.0)
            )
        }
    }

    /// The problem at `τ`, and whether its bed is the firm one.
    fn at(&self, tau: f64) -> (CableParams, bool) {
        let mut p = blend(self.start, self.target, self.crossing(tau));
        let softening = if !self.bed {
            0.0
        } else if tau <= 1.0 {
            tau
        } else {
            (3.0 - tau).clamp(0.0, 1.0)
        };
        if let Some(bed) = &mut p.seabed {
            bed.stiffness *= SOFT_BED.powf(softening);
        }
        (p, softening == 0.0)
    }
}

/// The error of a path that stopped at `stage`: the smallest residual
/// reached, or infinite where only unstable equilibria were.
fn failure(residual: f64, tolerance: f64, iterations: usize, stage: String) -> StaticsError {
    statics::Failure::new(residual, iterations, &stage).into_error(tolerance, iterations)
}

/// The equilibrium's report: joint forces, anchor force, residuals. Stable,
/// as every state the path ends on has been checked so.
fn finish(
    problem: &mut Problem,
    state: State,
    iterations: usize,
    steps: usize,
    y_free: bool,
) -> Equilibrium3 {
    let basis = problem.basis(&state);
    let r = problem.residual(&state, &basis);
    let n = problem.n();
    let force_residual = (0..2 * n)
        .map(|i| r[i].abs() * problem.force_scale * problem.k.l[i / 2])
        .chain(y_free.then(|| r[2 * n].abs() * problem.force_scale))
        .fold(0.0, f64::max);
    let loads = problem.loads(&state);
    Equilibrium3 {
        platform_free: y_free,
        anchor: problem.anchor,
        anchor_force: problem.anchor.map(|_| scale(-1.0, state.lam)),
        joints: loads.below.iter().map(|&b| scale(-1.0, b)).collect(),
        residual: max_abs(&r),
        force_residual,
        position_residual: problem
            .anchor
            .map_or(0.0, |a| norm(sub(problem.end(&state.q), a))),
        iterations,
        continuation_steps: steps,
        stable: true,
        q: state.q,
    }
}
