//! Continuation: the paths from a spring-free start to the full problem (the
//! springs switched on, the anchor moved into place, the current switched
//! on), followed in adaptive steps with Newton's method at each, on stable
//! equilibria only.

use std::f64::consts::PI;

use super::types::{Count, Equilibrium, Failure, Options, Stage, StaticsError};

use super::newton::{self, Converged, NewtonError};
use super::problem::Problem;

/// The seabed's stiffness the continuation starts from, as a fraction of
/// its own: soft enough that the line hangs through it nearly as without it.
const BED_START: f64 = 1e-6;

/// How one continuation step ended.
enum Step {
    /// Newton's method converged on a stable equilibrium.
    Landed(Converged),
    /// Newton's method converged, on an unstable equilibrium.
    Unstable { iterations: usize },
    /// Newton's method did not converge.
    Failed(NewtonError),
}

impl Problem<'_> {
    /// Newton's method on the equations at `stage`, from `z0`.
    pub(super) fn newton(
        &self,
        z0: &[f64],
        stage: Stage,
        o: &Options,
    ) -> Result<Converged, NewtonError> {
        newton::solve(
            z0,
            |z| self.residual(z, stage),
            |z| self.jacobian(z, stage),
            o,
        )
    }

    /// Step 1 of the module docs: the flexible start (the hanging cable for a
    /// free end), then the springs switched on, in still water.
    pub(super) fn start_flexible(
        &self,
        o: &Options,
        count: &mut Count,
    ) -> Result<Vec<f64>, Failure> {
        let (start, lambda) = match self.anchor {
            Some(a) => match self.flexible(a, o) {
                Ok((lambda, its)) => {
                    count.iterations += its;
                    (self.flexible_shape(lambda, a), lambda)
                }
                Err(e) => {
                    count.iterations += e.iterations;
                    return Err(e);
                }
            },
            None => (self.hanging(), [0.0, 0.0]),
        };
        let z = self.pack(&start, lambda);
        let path = |t: f64| Stage {
            springs: t,
            anchor: self.anchor,
            current: 0.0,
            bed: BED_START,
        };
        self.continuation(z, path, o, count)
    }

    /// Step 3 of the module docs: from a taut spring-free equilibrium with
    /// its end where it lies, the anchor moved into place at `target` while
    /// the springs are switched on, in still water.
    pub(super) fn start_taut(
        &self,
        target: [f64; 2],
        o: &Options,
        count: &mut Count,
    ) -> Result<Vec<f64>, Failure> {
        let lambda = self.taut_pull(target);
        let start = self.flexible_shape(lambda, target);
        let from = self.end_node(&start);
        let z = self.pack(&start, lambda);
        let path = |t: f64| Stage {
            springs: t,
            anchor: Some([
                from[0] + t * (target[0] - from[0]),
                from[1] + t * (target[1] - from[1]),
            ]),
            current: 0.0,
            bed: BED_START,
        };
        self.continuation(z, path, o, count)
    }

    /// A free end laid on the bed ([`Problem::grounded`]), relaxed to the
    /// full problem ([`Problem::relax`]); where that does not land on a
    /// stable equilibrium, the springs switched on from there by
    /// continuation, on the bed at its own stiffness, in still water. `None`
    /// where that start does not apply.
    pub(super) fn start_grounded(
        &self,
        o: &Options,
        count: &mut Count,
    ) -> Option<Result<Vec<f64>, Failure>> {
        let start = self.grounded()?;
        let z = self.pack(&start, [0.0, 0.0]);
        let full = Stage {
            springs: 1.0,
            anchor: None,
            current: 0.0,
            bed: 1.0,
        };
        // Pseudo-transient continuation at the full problem first: the
        // springs' continuation from the laid start creeps (thousands of
        // steps of tens of Newton iterations) and for long lines fails.
        if let Some(z) = self.relaxed(&z, full, o, count) {
            return Some(Ok(z));
        }
        let path = |t: f64| Stage {
            springs: t,
            anchor: None,
            current: 0.0,
            bed: 1.0,
        };
        Some(self.continuation(z, path, o, count))
    }

    /// An anchored line laid on the bed from its catenary with touchdown
    /// ([`Problem::laid_to_anchor`]), relaxed to the full problem in still
    /// water ([`Problem::relax`], the anchor held exactly), if that lands on
    /// a stable equilibrium. `None` where it does not, or where that start
    /// does not apply.
    pub(super) fn laid_relaxed(&self, o: &Options, count: &mut Count) -> Option<Vec<f64>> {
        let (start, lambda) = self.laid_to_anchor()?;
        let full = Stage {
            springs: 1.0,
            anchor: self.anchor,
            current: 0.0,
            bed: 1.0,
        };
        self.relaxed(&self.pack(&start, lambda), full, o, count)
    }

    /// An anchored line laid on the bed from its catenary with touchdown
    /// ([`Problem::laid_to_anchor`]): the springs switched on from there, on
    /// the bed at its own stiffness, in still water. `None` where that start
    /// does not apply.
    pub(super) fn start_laid(
        &self,
        o: &Options,
        count: &mut Count,
    ) -> Option<Result<Vec<f64>, Failure>> {
        let (start, lambda) = self.laid_to_anchor()?;
        let z = self.pack(&start, lambda);
        let path = |t: f64| Stage {
            springs: t,
            anchor: self.anchor,
            current: 0.0,
            bed: 1.0,
        };
        Some(self.continuation(z, path, o, count))
    }

    /// From an equilibrium on a seabed softer by [`BED_START`], the bed's
    /// stiffness raised to its own by continuation in its logarithm (the
    /// line sinks into the soft bed and rises as it stiffens); nothing to do
    /// without a seabed.
    pub(super) fn onto_seabed(
        &self,
        z: Vec<f64>,
        o: &Options,
        count: &mut Count,
    ) -> Result<Vec<f64>, Failure> {
        if self.p.seabed.is_none() {
            return Ok(z);
        }
        let path = |t: f64| Stage {
            springs: 1.0,
            anchor: self.anchor,
            current: 0.0,
            bed: BED_START.powf(1.0 - t),
        };
        self.continuation(z, path, o, count)
    }

    /// From a still-water equilibrium `z`, the current switched on by
    /// continuation in its scale (nothing to do without one), then the result.
    pub(super) fn in_current(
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
            bed: 1.0,
        };
        // A line that reaches the bed (a free end, or an anchored one, laid
        // on it): relaxed into the whole current first, as in still water
        // (the continuation in the current's speed creeps there, and near
        // slack stalls).
        if (self.grounded().is_some() || self.laid_to_anchor().is_some())
            && let Some(z) = self.relaxed(&z, path(1.0), o, &mut count)
        {
            return Ok(self.finish(&z, count));
        }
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

    /// [`Problem::relax`] at `stage` from `z`, if it lands on a stable
    /// equilibrium; its iterations are counted either way.
    fn relaxed(&self, z: &[f64], stage: Stage, o: &Options, count: &mut Count) -> Option<Vec<f64>> {
        match self.relax(z, stage, o) {
            Ok(c) => {
                count.iterations += c.iterations;
                self.stable_at(&c.z, stage).then_some(c.z)
            }
            Err(e) => {
                count.iterations += e.iterations();
                None
            }
        }
    }

    /// One continuation step: Newton's method at `stage` from `z`, and the
    /// stability of what it lands on.
    fn step(&self, z: &[f64], stage: Stage, o: &Options) -> Step {
        match self.newton(z, stage, o) {
            Ok(solution) if !self.stable_at(&solution.z, stage) => Step::Unstable {
                iterations: solution.iterations,
            },
            Ok(solution) => Step::Landed(solution),
            Err(e) => Step::Failed(e),
        }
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
            let (residual, iterations) = match self.step(&z, path(next), o) {
                Step::Landed(solution) => {
                    count.iterations += solution.iterations;
                    z = solution.z;
                    t = next;
                    if t >= 1.0 {
                        return Ok(z);
                    }
                    dt *= 2.0;
                    continue;
                }
                Step::Unstable { iterations } => {
                    unstable = true;
                    (f64::INFINITY, iterations)
                }
                Step::Failed(e) => (e.best(), e.iterations()),
            };
            count.iterations += iterations;
            best = best.min(residual);
            dt /= 2.0;
            if dt < o.min_step {
                let mut stage = stalled_at(&path, t, dt, unstable);
                // A grounded end pushed by its anchor (a current toward it):
                // the solve's frictionless bed lets rigid links buckle.
                if let Some(push) = self.end_compression(&z) {
                    stage += &format!(
                        "; there the anchor pushes on the line's end with {push:.3} N along its \
                         last link, a compression that the static solve's bed, which leaves \
                         friction out, cannot hold (a run from `angles`, whose bed has \
                         friction, may settle)"
                    );
                }
                return Err(Failure::new(best, count.iterations, &stage));
            }
        }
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
            Ok(solution) => {
                count.iterations += solution.iterations;
                let (q, _) = self.unpack(&solution.z);
                if largest_bend(&q) <= PI && self.stable_at(&solution.z, stage) {
                    solution.z
                } else {
                    z
                }
            }
            Err(e) => {
                count.iterations += e.iterations();
                z
            }
        }
    }
}

/// The largest bend `|θ_k − θ_{k−1}|` of `q = [y, θ_1..θ_n]` (`θ_0 = 0`).
fn largest_bend(q: &[f64]) -> f64 {
    q[1..]
        .iter()
        .scan(0.0, |above, &th| {
            let bend = th - *above;
            *above = th;
            Some(bend.abs())
        })
        .fold(0.0f64, f64::max)
}

/// Where a continuation along `path` stopped, at `t` with the step `dt` too
/// small, for [`Failure::stage`].
fn stalled_at(path: &impl Fn(f64) -> Stage, t: f64, dt: f64, unstable: bool) -> String {
    let moving = path(0.0).anchor != path(1.0).anchor;
    let what = if path(1.0).current != path(0.0).current {
        format!("with the current at {:.1} % of its speed", 100.0 * t)
    } else if path(1.0).bed != path(0.0).bed {
        format!("with the seabed at {:.1e} of its stiffness", path(t).bed)
    } else {
        format!(
            "with the joint springs at {:.1} % of their stiffness",
            100.0 * t
        )
    };
    format!(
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
    )
}
