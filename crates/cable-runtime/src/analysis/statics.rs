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

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::model::CableModel;
use crate::model::DynamicCable;
use crate::model::coefficients::Coefficients;
use crate::model::params::{CableParams, Current, DragLaw, ParamError};
use crate::physics::hydro::Hydrodynamics;
use crate::physics::tension::{self, Tensions};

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
    let problem = Problem::new(params, y0, anchor.map(|[x, z]| [x, -z]), options.current);
    problem.check_reachable()?;
    let mut count = Count::default();
    // 1. The flexible start, then the springs switched on.
    let flexible = match problem.anchor {
        Some(a) => problem.flexible(a, options).map(|(lambda, its)| {
            count.iterations += its;
            (problem.flexible_shape(lambda, a), lambda)
        }),
        None => Ok((problem.hanging(), [0.0, 0.0])),
    };
    let first = match flexible {
        Ok((start, lambda)) => {
            let z = problem.pack(&start, lambda);
            let path = |t: f64| Stage {
                springs: t,
                anchor: problem.anchor,
                current: 0.0,
            };
            match problem.continuation(z, path, options, &mut count) {
                Ok(z) => return problem.in_current(z, options, count),
                Err(e) => e,
            }
        }
        Err(e) => {
            count.iterations += e.iterations;
            e
        }
    };
    // 2. Where that fails (a slack stretch in the spring-free line, or the
    // springs reshaping it too much): continuation from a taut spring-free
    // equilibrium with its end where it lies, moving the anchor into place
    // while the springs are switched on.
    let mut failure = first.clone();
    if let Some(target) = problem.anchor {
        let lambda = problem.taut_pull(target);
        let start = problem.flexible_shape(lambda, target);
        let from = problem.end_node(&start);
        let z = problem.pack(&start, lambda);
        let path = |t: f64| Stage {
            springs: t,
            anchor: Some([
                from[0] + t * (target[0] - from[0]),
                from[1] + t * (target[1] - from[1]),
            ]),
            current: 0.0,
        };
        match problem.continuation(z, path, options, &mut count) {
            Ok(z) => return problem.in_current(z, options, count),
            Err(e) => {
                failure = Failure {
                    residual: first.residual.min(e.residual),
                    iterations: count.iterations,
                    stage: format!("{}; from a taut start, {}", first.stage, e.stage),
                };
            }
        }
    }
    if failure.residual.is_finite() {
        Err(StaticsError::NotConverged {
            residual: failure.residual,
            tolerance: options.tolerance,
            iterations: count.iterations,
            stage: failure.stage,
        })
    } else {
        Err(StaticsError::OnlyUnstable {
            iterations: count.iterations,
            stage: failure.stage,
        })
    }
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
    residual: f64,
    iterations: usize,
    stage: String,
}

/// A point on a continuation path: the springs' scale, the anchor (X, D) and
/// the current's scale.
#[derive(Debug, Clone, Copy)]
struct Stage {
    springs: f64,
    anchor: Option<[f64; 2]>,
    current: f64,
}

/// The equations at a given spring scale, with unknowns
/// `z = [y (if free), θ_1..θ_n, λ_X, λ_D (if anchored)]`.
struct Problem<'a> {
    p: &'a CableParams,
    c: Coefficients,
    y0: f64,
    y_free: bool,
    /// In (X, D).
    anchor: Option<[f64; 2]>,
    force_scale: f64,
    /// The drag at rest in the current, where there is any (Morison drag in a
    /// non-zero current; the paper's drag acts on the joint rates only).
    hydro: Option<Hydrodynamics>,
}

impl<'a> Problem<'a> {
    fn new(p: &'a CableParams, y0: f64, anchor: Option<[f64; 2]>, current: bool) -> Self {
        let c = Coefficients::new(p);
        let heave = !p.platform.motion.is_kinematic();
        // A heaving platform without stiffness and without an anchor has no
        // preferred y: it stays where it is.
        let y_free = heave && (c.k_m > 0.0 || anchor.is_some());
        let weight = p.gravity
            * (p.links.iter().map(|l| l.wet_mass.abs()).sum::<f64>() + p.terminal.wet_mass.abs());
        let springs = p
            .links
            .iter()
            .map(|l| l.stiffness / l.length)
            .fold(0.0, f64::max);
        let hydro = (current
            && matches!(p.hydro.drag, DragLaw::Morison { .. })
            && p.hydro.current != Current::default())
        .then(|| Hydrodynamics::new(p));
        let mut problem = Problem {
            p,
            c,
            y0,
            y_free,
            anchor,
            force_scale: (weight + springs).max(f64::MIN_POSITIVE),
            hydro,
        };
        // The drag on the cable hanging straight down in the whole current
        // joins the force scale: it may far exceed the weight.
        let hanging = problem.hanging();
        if let Some(forces) = problem.rest_forces(&hanging, 1.0) {
            problem.force_scale += forces.iter().map(|f| f[0].hypot(f[1])).sum::<f64>();
        }
        problem
    }

    /// The drag model in the current scaled by `t`, or `None` without a
    /// current (or at `t = 0`). Built once per residual or Jacobian.
    fn flow(&self, t: f64) -> Option<Hydrodynamics> {
        let hydro = self.hydro.as_ref().filter(|_| t != 0.0)?;
        Some(hydro.with_current_scaled(t))
    }

    /// The drag's generalised forces on the cable at rest (`rest`, all zeros)
    /// at `q` in `flow`.
    fn rest_drag(flow: &Hydrodynamics, q: &[f64], rest: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        flow.drag_at(q, rest, &mut out);
        out
    }

    /// The drag forces at rest (each link's, then the terminal body's) in
    /// (X, D), as [`Hydrodynamics::point_forces`], or `None` without a current;
    /// from the same angles as the residual's drag.
    fn rest_forces(&self, q: &[f64], t: f64) -> Option<Vec<[f64; 2]>> {
        let flow = self.flow(t)?;
        let (sn, cs) = crate::kernel::trig::angles(q, self.n());
        Some(flow.point_forces(q[0], &sn, &cs, &vec![0.0; q.len()]))
    }

    /// `z`, or the equilibrium next to it with no joint bent by more than half
    /// a turn. Following the current from still water, a slack line's end
    /// that curls up into its anchor can be carried round until a joint is
    /// wound by a turn or more: a balance of the fictitious springs, but a
    /// link folded through its neighbour. Each joint's bend is wrapped into
    /// (−π, π] and Newton's method restarted there; the result is kept if
    /// it converges to a stable equilibrium.
    fn unwound(&self, z: Vec<f64>, stage: Stage, o: &Options, count: &mut Count) -> Vec<f64> {
        let off = self.off();
        let mut trial = z.clone();
        // Rebuilt from the wrapped bends: each angle moves by whole turns,
        // so the shape is the same.
        let (mut above, mut above_new) = (0.0, 0.0);
        let mut wound = false;
        for th in &mut trial[off..off + self.n()] {
            let mut bend = *th - above;
            above = *th;
            if bend.abs() > PI {
                bend -= 2.0 * PI * (bend / (2.0 * PI)).round();
                wound = true;
            }
            *th = above_new + bend;
            above_new = *th;
        }
        if !wound {
            return z;
        }
        match self.newton(&trial, stage, o) {
            Ok((solution, its)) => {
                count.iterations += its;
                let (q, _) = self.unpack(&solution);
                let bent = q[1..]
                    .iter()
                    .scan(0.0, |above, &th| {
                        let bend = th - *above;
                        *above = th;
                        Some(bend.abs())
                    })
                    .fold(0.0f64, f64::max);
                if bent <= PI && self.stable_at(&solution, stage) {
                    solution
                } else {
                    z
                }
            }
            Err((_, its)) => {
                count.iterations += its;
                z
            }
        }
    }

    /// From a still-water equilibrium `z`, the current switched on by
    /// continuation in its scale (nothing to do without one), then the result.
    fn in_current(
        &self,
        z: Vec<f64>,
        o: &Options,
        mut count: Count,
    ) -> Result<Equilibrium, StaticsError> {
        if self.hydro.is_none() {
            return Ok(self.finish(&z, count));
        }
        let path = |t: f64| Stage {
            springs: 1.0,
            anchor: self.anchor,
            current: t,
        };
        match self.continuation(z, path, o, &mut count) {
            Ok(z) => {
                let z = self.unwound(z, path(1.0), o, &mut count);
                Ok(self.finish(&z, count))
            }
            Err(e) => Err(StaticsError::NotConverged {
                residual: e.residual,
                tolerance: o.tolerance,
                iterations: count.iterations,
                stage: e.stage,
            }),
        }
    }

    fn n(&self) -> usize {
        self.c.n
    }

    fn off(&self) -> usize {
        usize::from(self.y_free)
    }

    fn size(&self) -> usize {
        self.off() + self.n() + if self.anchor.is_some() { 2 } else { 0 }
    }

    fn check_reachable(&self) -> Result<(), StaticsError> {
        let Some([xa, da]) = self.anchor else {
            return Ok(());
        };
        let length = self.p.length();
        let (distance, horizontal) = if self.y_free {
            (xa.abs(), true)
        } else {
            (xa.hypot(da - self.y0), false)
        };
        if distance >= length * (1.0 - 1e-12) {
            return Err(StaticsError::Unreachable {
                distance,
                length,
                horizontal,
            });
        }
        let longest = self.c.l.iter().copied().fold(0.0, f64::max);
        let min = 2.0 * longest - length;
        if !self.y_free && distance <= min + 1e-12 * length {
            return Err(StaticsError::TooNear { distance, min });
        }
        Ok(())
    }

    /// `v_k = λ + g α^w_k ê_D`, the direction of link `k` on the flexible tension branch.
    fn link_force(&self, lambda: [f64; 2], k: usize) -> [f64; 2] {
        [lambda[0], lambda[1] + self.c.g * self.c.alpha_wet[k]]
    }

    /// Minimises `Φ(λ) − λ·a` (module docs): returns `λ` and the iterations.
    fn flexible(&self, a: [f64; 2], o: &Options) -> Result<([f64; 2], usize), Failure> {
        let k_m = self.c.k_m;
        // A heaving platform without stiffness: λ_D = 0, y takes up the depth.
        let vertical_free = self.y_free && k_m == 0.0;
        let platform = self.y_free && k_m > 0.0;
        let length = self.p.length();
        let target = if self.y_free {
            a
        } else {
            [a[0], a[1] - self.y0]
        };
        // Φ, ∇Φ − a and the Hessian at λ.
        let eval = |lam: [f64; 2]| {
            let (mut phi, mut g, mut h) = (0.0, [0.0; 2], [0.0; 3]);
            for (k, &l) in self.c.l.iter().enumerate() {
                let v = self.link_force(lam, k);
                let r = v[0].hypot(v[1]);
                phi += l * r;
                if r > 0.0 {
                    let e = [v[0] / r, v[1] / r];
                    g[0] += l * e[0];
                    g[1] += l * e[1];
                    h[0] += l * (1.0 - e[0] * e[0]) / r;
                    h[1] -= l * e[0] * e[1] / r;
                    h[2] += l * (1.0 - e[1] * e[1]) / r;
                }
            }
            if platform {
                phi += lam[1] * lam[1] / (2.0 * k_m);
                g[1] += lam[1] / k_m;
                h[2] += 1.0 / k_m;
            }
            phi -= lam[0] * target[0]
                + if vertical_free {
                    0.0
                } else {
                    lam[1] * target[1]
                };
            g[0] -= target[0];
            g[1] = if vertical_free { 0.0 } else { g[1] - target[1] };
            (phi, g, h)
        };
        // Start with a pull toward the anchor of the order of the cable's weight.
        let scale = self.force_scale;
        let dist = target[0].hypot(target[1]).max(f64::MIN_POSITIVE);
        let mut lam = [
            0.5 * scale * target[0] / dist,
            0.5 * scale * target[1] / dist,
        ];
        if vertical_free {
            lam[1] = 0.0;
        }
        let mut best = f64::INFINITY;
        for it in 0..o.max_iterations * 4 {
            let (phi, g, h) = eval(lam);
            let gnorm = g[0].hypot(g[1]) / length;
            best = best.min(gnorm);
            if gnorm <= o.tolerance * 1e-2 {
                return Ok((lam, it));
            }
            // Newton step, regularised where the Hessian is near singular.
            let trace = (h[0] + h[2]).max(f64::MIN_POSITIVE);
            let mut step = [0.0; 2];
            let mut shift = 0.0;
            for _ in 0..60 {
                let (a11, a12, a22) = (h[0] + shift, h[1], h[2] + shift);
                if vertical_free {
                    if a11 > 1e-14 * trace {
                        step = [-g[0] / a11, 0.0];
                        break;
                    }
                } else {
                    let det = a11 * a22 - a12 * a12;
                    if det > 1e-14 * trace * trace {
                        step = [
                            -(a22 * g[0] - a12 * g[1]) / det,
                            -(a11 * g[1] - a12 * g[0]) / det,
                        ];
                        break;
                    }
                }
                shift = if shift == 0.0 {
                    1e-8 * trace
                } else {
                    shift * 10.0
                };
            }
            let slope = step[0] * g[0] + step[1] * g[1];
            let mut alpha = 1.0;
            let mut moved = false;
            while alpha > 1e-12 {
                let trial = [lam[0] + alpha * step[0], lam[1] + alpha * step[1]];
                let (phi_t, _, _) = eval(trial);
                if phi_t <= phi + 1e-4 * alpha * slope || (phi_t - phi).abs() <= 1e-15 * phi.abs() {
                    lam = trial;
                    moved = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !(moved && lam[0].is_finite() && lam[1].is_finite()) {
                return Err(self.stalled(best, it + 1, "in the spring-free start"));
            }
        }
        Err(self.stalled(best, o.max_iterations * 4, "in the spring-free start"))
    }

    fn stalled(&self, residual: f64, iterations: usize, stage: &str) -> Failure {
        Failure {
            residual,
            iterations,
            stage: stage.to_string(),
        }
    }

    /// Whether `z` is a stable equilibrium at `stage`. In still water: the
    /// stiffness on the allowed motions is positive definite. In a current
    /// the drag's `−∂T/∂q` joins the stiffness, which is then not symmetric
    /// (the drag is no potential's): stable there means no static divergence,
    /// every eigenvalue of `M⁻¹K` on the allowed motions with a positive real
    /// part (a cable bowed against the flow has a negative one).
    fn stable_at(&self, z: &[f64], stage: Stage) -> bool {
        let mut p = self.p.clone();
        for link in &mut p.links {
            link.stiffness *= stage.springs;
        }
        let (q, lam) = self.unpack(z);
        let mut lin = linearisation(&p, &q, self.y_free, self.anchor.map(|_| lam));
        if self.hydro.is_none() || stage.current == 0.0 {
            return lin.is_stable();
        }
        self.drag_jacobian(&q, stage.current, &mut lin.stiffness);
        let d = q.len();
        let mut full = vec![0.0; d * d];
        let Ok(model) = DynamicCable::new(&p) else {
            return false;
        };
        model.mass_matrix(&q, &mut full);
        let skip = 1 - self.off();
        let m = d - skip;
        let mass = DMatrix::from_fn(m, m, |i, j| full[(i + skip) * d + j + skip]);
        let (mass, stiffness) = match &lin.basis {
            Some(b) => (b.transpose() * mass * b, lin.reduced_stiffness()),
            None => (mass, lin.stiffness),
        };
        if stiffness.nrows() == 0 {
            return true;
        }
        let Some(a) = mass.cholesky().map(|c| c.solve(&stiffness)) else {
            return false;
        };
        a.complex_eigenvalues().iter().all(|e| e.re > 0.0)
    }

    /// Follows `path(t)`, `t = 0 → 1`, from `z` (a stable solution at `t = 0`)
    /// with adaptive steps, Newton's method at each. A step that lands on an
    /// unstable equilibrium is refused like one that does not converge, so
    /// the path stays on the stable branch it starts from.
    fn continuation(
        &self,
        mut z: Vec<f64>,
        path: impl Fn(f64) -> Stage,
        o: &Options,
        count: &mut Count,
    ) -> Result<Vec<f64>, Failure> {
        let (mut t, mut dt) = (0.0f64, 1.0f64);
        let mut best = f64::INFINITY;
        let mut unstable = false;
        loop {
            let next = (t + dt).min(1.0);
            count.steps += 1;
            let stage = path(next);
            let result = match self.newton(&z, stage, o) {
                Ok((solution, its)) if !self.stable_at(&solution, stage) => {
                    unstable = true;
                    Err((f64::INFINITY, its))
                }
                other => other,
            };
            match result {
                Ok((solution, its)) => {
                    count.iterations += its;
                    z = solution;
                    t = next;
                    if t >= 1.0 {
                        return Ok(z);
                    }
                    dt *= 2.0;
                }
                Err((residual, its)) => {
                    count.iterations += its;
                    best = best.min(residual);
                    dt /= 2.0;
                    if dt < o.min_step {
                        let moving = path(0.0).anchor != path(1.0).anchor;
                        let what = if path(1.0).current != path(0.0).current {
                            format!("with the current at {:.1} % of its speed", 100.0 * t)
                        } else {
                            format!(
                                "with the joint springs at {:.1} % of their stiffness",
                                100.0 * t
                            )
                        };
                        return Err(self.stalled(
                            best,
                            count.iterations,
                            &format!(
                                "{what}{} (continuation step {dt:.1e} too small{})",
                                if moving {
                                    format!(" and the anchor {:.1} % of the way", 100.0 * t)
                                } else {
                                    String::new()
                                },
                                if unstable {
                                    "; the equilibria found beyond are unstable"
                                } else {
                                    ""
                                }
                            ),
                        ));
                    }
                }
            }
        }
    }

    /// A pull on the end that keeps every link of the spring-free line taut:
    /// toward the anchor, twice the cable's weight, never near the vertical
    /// (where the links would all line up).
    fn taut_pull(&self, target: [f64; 2]) -> [f64; 2] {
        let rel = if self.y_free {
            target
        } else {
            [target[0], target[1] - self.y0]
        };
        let dist = rel[0].hypot(rel[1]).max(f64::MIN_POSITIVE);
        let mut dir = [rel[0] / dist, rel[1] / dist];
        if dir[0].abs() < 0.5 {
            let side = if dir[0] < 0.0 { -1.0 } else { 1.0 };
            let down = if dir[1] < 0.0 { -1.0 } else { 1.0 };
            dir = [0.5 * side, 0.75f64.sqrt() * down];
        }
        let pull = 2.0 * self.force_scale;
        let mut lambda = [pull * dir[0], pull * dir[1]];
        if self.y_free && self.c.k_m == 0.0 {
            lambda[1] = 0.0;
        }
        lambda
    }

    /// The end node `(X_n, D_n)`.
    fn end_node(&self, q: &[f64]) -> [f64; 2] {
        let mut p = [0.0, q[0]];
        for (k, &l) in self.c.l.iter().enumerate() {
            let (sn, cs) = q[k + 1].sin_cos();
            p[0] += l * sn;
            p[1] += l * cs;
        }
        p
    }

    /// The flexible equilibrium's `q` for the multiplier `λ`.
    fn flexible_shape(&self, lambda: [f64; 2], a: [f64; 2]) -> Vec<f64> {
        let n = self.n();
        let mut q = vec![0.0; n + 1];
        let mut depth = 0.0;
        for k in 0..n {
            let v = self.link_force(lambda, k);
            q[k + 1] = v[0].atan2(v[1]);
            depth += self.c.l[k] * q[k + 1].cos();
        }
        q[0] = match (self.y_free, self.c.k_m > 0.0) {
            (false, _) => self.y0,
            (true, true) => lambda[1] / self.c.k_m,
            (true, false) => a[1] - depth,
        };
        q
    }

    /// The hanging cable: each link down, or up where what hangs below it floats.
    fn hanging(&self) -> Vec<f64> {
        let mut q = vec![self.y0];
        if self.y_free {
            q[0] = 0.0;
        }
        q.extend(self.c.alpha_wet.iter().map(
            |&a| {
                if a < 0.0 { std::f64::consts::PI } else { 0.0 }
            },
        ));
        q
    }

    fn pack(&self, q: &[f64], lambda: [f64; 2]) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.size());
        if self.y_free {
            z.push(q[0]);
        }
        z.extend_from_slice(&q[1..]);
        if self.anchor.is_some() {
            z.extend_from_slice(&lambda);
        }
        z
    }

    /// `(q, λ)` from `z`.
    fn unpack(&self, z: &[f64]) -> (Vec<f64>, [f64; 2]) {
        let (n, off) = (self.n(), self.off());
        let mut q = vec![if self.y_free { z[0] } else { self.y0 }];
        q.extend_from_slice(&z[off..off + n]);
        let lambda = if self.anchor.is_some() {
            [z[off + n], z[off + n + 1]]
        } else {
            [0.0, 0.0]
        };
        (q, lambda)
    }

    /// The residual, raw and scaled.
    fn residual(&self, z: &[f64], stage: Stage) -> (Vec<f64>, Vec<f64>) {
        let s = stage.springs;
        let (n, off) = (self.n(), self.off());
        let (q, lam) = self.unpack(z);
        let c = &self.c;
        let mut r = vec![0.0; self.size()];
        let mut x = 0.0;
        let mut d = q[0];
        for k in 0..n {
            let th = q[k + 1];
            let (sn, cs) = th.sin_cos();
            let l = c.l[k];
            let above = if k == 0 { 0.0 } else { q[k] };
            let mut spring = c.k[k] * (th - above);
            if k + 1 < n {
                spring -= c.k[k + 1] * (q[k + 2] - th);
            }
            r[off + k] = s * spring + c.gravity_l[k] * sn - (lam[0] * l * cs - lam[1] * l * sn);
            x += l * sn;
            d += l * cs;
        }
        if self.y_free {
            r[0] = c.k_m * q[0] - lam[1];
        }
        if let Some(flow) = self.flow(stage.current) {
            let drag = Self::rest_drag(&flow, &q, &vec![0.0; q.len()]);
            if self.y_free {
                r[0] -= drag[0];
            }
            for k in 0..n {
                r[off + k] -= drag[k + 1];
            }
        }
        if let Some([xa, da]) = stage.anchor {
            r[off + n] = x - xa;
            r[off + n + 1] = d - da;
        }
        let force = self.force_scale + lam[0].hypot(lam[1]);
        let length = self.p.length();
        let scaled = r
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if i < off {
                    v / force
                } else if i < off + n {
                    v / (force * c.l[i - off])
                } else {
                    v / length
                }
            })
            .collect();
        (r, scaled)
    }

    fn jacobian(&self, z: &[f64], stage: Stage) -> DMatrix<f64> {
        let s = stage.springs;
        let (n, off) = (self.n(), self.off());
        let (q, lam) = self.unpack(z);
        let c = &self.c;
        let m = self.size();
        let mut jac = DMatrix::zeros(m, m);
        for k in 0..n {
            let (sn, cs) = q[k + 1].sin_cos();
            let l = c.l[k];
            let row = off + k;
            let below = if k + 1 < n { c.k[k + 1] } else { 0.0 };
            jac[(row, row)] =
                s * (c.k[k] + below) + c.gravity_l[k] * cs + lam[0] * l * sn + lam[1] * l * cs;
            if k > 0 {
                jac[(row, row - 1)] = -s * c.k[k];
            }
            if k + 1 < n {
                jac[(row, row + 1)] = -s * c.k[k + 1];
            }
            if self.anchor.is_some() {
                jac[(row, off + n)] = -l * cs;
                jac[(row, off + n + 1)] = l * sn;
                jac[(off + n, row)] = l * cs;
                jac[(off + n + 1, row)] = -l * sn;
            }
        }
        if self.y_free {
            jac[(0, 0)] = c.k_m;
            if self.anchor.is_some() {
                jac[(0, off + n + 1)] = -1.0;
                jac[(off + n + 1, 0)] = 1.0;
            }
        }
        self.drag_jacobian(&q, stage.current, &mut jac);
        jac
    }

    /// Subtracts `∂T_drag/∂q` from the moment (and platform) rows, by central
    /// differences: O(n²) in all, and Newton needs no more than its accuracy
    /// (about 1e-10 relative) to converge on the exact residual.
    fn drag_jacobian(&self, q: &[f64], t: f64, jac: &mut DMatrix<f64>) {
        let Some(flow) = self.flow(t) else {
            return;
        };
        let (n, off) = (self.n(), self.off());
        let mut q = q.to_vec();
        let rest = vec![0.0; q.len()];
        // Columns: y (if solved for), then θ_1..θ_n; rows alike.
        let columns = (1 - off..=n).map(|i| (i, if i == 0 { 0 } else { off + i - 1 }));
        for (i, col) in columns {
            let h = 1e-6 * (1.0 + q[i].abs());
            let q_i = q[i];
            q[i] = q_i + h;
            let plus = Self::rest_drag(&flow, &q, &rest);
            q[i] = q_i - h;
            let minus = Self::rest_drag(&flow, &q, &rest);
            q[i] = q_i;
            for (j, (a, b)) in plus.iter().zip(&minus).enumerate() {
                if j == 0 && !self.y_free {
                    continue;
                }
                let row = if j == 0 { 0 } else { off + j - 1 };
                jac[(row, col)] -= (a - b) / (2.0 * h);
            }
        }
    }

    /// Newton's method with a backtracking line search on `½|r_scaled|²`, at
    /// spring scale `s`. Ok with the solution and iterations, or Err with the
    /// best scaled residual and iterations.
    fn newton(
        &self,
        z0: &[f64],
        stage: Stage,
        o: &Options,
    ) -> Result<(Vec<f64>, usize), (f64, usize)> {
        let mut z = z0.to_vec();
        let (mut r, mut rs) = self.residual(&z, stage);
        let mut best = f64::INFINITY;
        for it in 0..=o.max_iterations {
            let norm = inf_norm(&rs);
            best = best.min(norm);
            if norm <= o.tolerance {
                return Ok((z, it));
            }
            if it == o.max_iterations || !norm.is_finite() {
                return Err((best, it));
            }
            let jac = self.jacobian(&z, stage);
            let rhs = DVector::from_iterator(r.len(), r.iter().map(|v| -v));
            let Some(dz) = jac
                .lu()
                .solve(&rhs)
                .filter(|d| d.iter().all(|v| v.is_finite()))
            else {
                return Err((best, it));
            };
            let phi = half_square(&rs);
            let mut alpha = 1.0;
            loop {
                let trial: Vec<f64> = z
                    .iter()
                    .zip(dz.iter())
                    .map(|(a, b)| a + alpha * b)
                    .collect();
                let (rt, rst) = self.residual(&trial, stage);
                // The scale moves with λ; compare both residuals on the same scale.
                let phi_t = half_square(&rst);
                if phi_t <= (1.0 - 1e-4 * alpha) * phi || inf_norm(&rst) <= o.tolerance {
                    z = trial;
                    (r, rs) = (rt, rst);
                    break;
                }
                alpha *= 0.5;
                if alpha < 1e-10 {
                    return Err((best, it + 1));
                }
            }
        }
        Err((best, o.max_iterations))
    }

    fn finish(&self, z: &[f64], count: Count) -> Equilibrium {
        let (r, rs) = self.residual(
            z,
            Stage {
                springs: 1.0,
                anchor: self.anchor,
                current: 1.0,
            },
        );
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
        let stable = self.stable_at(
            z,
            Stage {
                springs: 1.0,
                anchor: self.anchor,
                current: 1.0,
            },
        );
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

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn half_square(v: &[f64]) -> f64 {
    0.5 * v.iter().map(|x| x * x).sum::<f64>()
}

/// The stiffness of small motions about an equilibrium, over the coordinates
/// that move (`y` only if the platform is free, then `θ_1..θ_n`).
#[derive(Debug, Clone)]
pub(crate) struct Linearisation {
    /// Indices into `q` of the coordinates that move.
    pub dofs: Vec<usize>,
    /// `K + ∂G/∂q − Σ λ_k ∂²c_k/∂q²`, the Hessian of the Lagrangian.
    pub stiffness: DMatrix<f64>,
    /// Orthonormal basis of the motions the anchor allows (columns), if anchored.
    pub basis: Option<DMatrix<f64>>,
}

impl Linearisation {
    /// The stiffness on the allowed motions: `Zᵀ H Z`, or `H`.
    pub fn reduced_stiffness(&self) -> DMatrix<f64> {
        match &self.basis {
            Some(z) => z.transpose() * &self.stiffness * z,
            None => self.stiffness.clone(),
        }
    }

    /// Positive definite on the allowed motions.
    pub fn is_stable(&self) -> bool {
        let k = self.reduced_stiffness();
        k.nrows() == 0 || k.cholesky().is_some()
    }
}

/// The Hessian of the Lagrangian at `q` with the anchor reaction `λ` (X, D).
pub(crate) fn linearisation(
    p: &CableParams,
    q: &[f64],
    y_free: bool,
    lambda: Option<[f64; 2]>,
) -> Linearisation {
    let c = Coefficients::new(p);
    let n = c.n;
    let off = usize::from(y_free);
    let m = off + n;
    let lam = lambda.unwrap_or([0.0, 0.0]);
    let mut h = DMatrix::zeros(m, m);
    if y_free {
        h[(0, 0)] = c.k_m;
    }
    for k in 0..n {
        let (sn, cs) = q[k + 1].sin_cos();
        let l = c.l[k];
        let below = if k + 1 < n { c.k[k + 1] } else { 0.0 };
        let row = off + k;
        h[(row, row)] = c.k[k] + below + c.gravity_l[k] * cs + lam[0] * l * sn + lam[1] * l * cs;
        if k + 1 < n {
            h[(row, row + 1)] = -c.k[k + 1];
            h[(row + 1, row)] = -c.k[k + 1];
        }
    }
    let basis = lambda.map(|_| {
        // Jᵀ: columns ∂X_n/∂q and ∂D_n/∂q.
        let mut jt = DMatrix::zeros(m, 2);
        if y_free {
            jt[(0, 1)] = 1.0;
        }
        for k in 0..n {
            let (sn, cs) = q[k + 1].sin_cos();
            jt[(off + k, 0)] = c.l[k] * cs;
            jt[(off + k, 1)] = -c.l[k] * sn;
        }
        let qr = jt.qr();
        let mut qt = DMatrix::identity(m, m);
        qr.q_tr_mul(&mut qt);
        // Rows 2.. of Qᵀ span the null space of J.
        qt.rows(2, m.saturating_sub(2)).transpose()
    });
    Linearisation {
        dofs: (1 - off..=n).collect(),
        stiffness: h,
        basis,
    }
}
