//! Pseudo-transient continuation (Kelley and Keyes, SIAM J. Numer. Anal. 35,
//! 1998): implicit Euler steps along the flow `D ż = −r(z)` toward a
//! minimum of the potential whose gradient `r` is, the step growing into
//! Newton's as the residual falls. For a line laid on the bed (a free end,
//! or an anchored one with the anchor held exactly), where the bed's node
//! springs (2.4e5 N/m) against the line's weight make Newton's method with
//! a line search creep (its full steps carry nodes through the bed, and are
//! cut to 1/128 and less), and the springs' continuation takes thousands of
//! steps or, near slack, loses the stable branch.

use nalgebra::DVector;

use super::newton::{Converged, NewtonError, at_floor, inf_norm};
use super::problem::Problem;
use super::types::{Options, Stage};

/// Iterations before giving up.
const MAX_ITERATIONS: usize = 4000;
/// Iterations without a new best residual after which a solve within
/// [`FLOOR`] of the tolerance, or of the residual's rounding floor, has
/// reached that floor.
const STALL: usize = 50;
/// The pseudo-time's inverse at the start, in the residual's scale: the
/// first step turns a link by about its scaled moment.
const SIGMA_START: f64 = 1.0;

impl Problem<'_> {
    /// The metric of the flow: each unknown by its residual's scale (moment
    /// rows by `F l_k`, the platform row by `F`), so `σ` is dimensionless.
    fn metric(&self) -> Vec<f64> {
        let (n, off) = (self.n(), self.off());
        let force = self.force_scale;
        let mut d = vec![force; off];
        d.extend((0..n).map(|k| force * self.coef.l[k]));
        d
    }

    /// Pseudo-transient continuation at `stage` from `z0`: for a free end,
    /// its unknowns `y` and the angles, its Jacobian the potential's Hessian
    /// in still water (in a current, that and the drag's derivatives). Each
    /// step solves `(J + σ D) δ = −r` with `J + σ D` positive definite (else
    /// `σ` grows tenfold), so it runs downhill toward a stable equilibrium.
    /// An anchored end's step keeps the anchor's constraints exact to first
    /// order: `σ D` joins the angles' (and `y`'s) block of the saddle-point
    /// system `[[K + σ D, −Cᵀ], [C, 0]]` only, that block tested positive
    /// definite, and the multipliers `λ` solved with the rest, so the flow is
    /// the potential's descent along the motions the anchor allows. `σ`
    /// follows the residual
    /// (switched evolution relaxation, `σ ← σ |r_new| / |r|`, and a further
    /// 0.7 per step while it falls), to Newton's step near the solution. A
    /// step that multiplies the residual tenfold is refused, `σ` raised.
    pub(super) fn relax(
        &self,
        z0: &[f64],
        stage: Stage,
        o: &Options,
    ) -> Result<Converged, NewtonError> {
        let d = self.metric();
        let primal = d.len();
        let mut z = z0.to_vec();
        let (mut r, mut rs) = self.residual(&z, stage);
        let mut sigma = SIGMA_START;
        let mut best = f64::INFINITY;
        let (mut best_z, mut best_at) = (z.clone(), 0);
        let norm2 = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for it in 0..MAX_ITERATIONS {
            let norm = inf_norm(&rs);
            if norm < best {
                (best, best_at) = (norm, it);
                best_z.clone_from(&z);
            }
            if norm <= o.tolerance {
                return Ok(Converged { z, iterations: it });
            }
            // Checked once per STALL iterations without a new best: the
            // floor costs three residuals.
            if it - best_at >= STALL
                && (it - best_at) % STALL == 0
                && at_floor(best, &best_z, o.tolerance, |z| self.residual(z, stage))
            {
                return Ok(Converged {
                    z: best_z,
                    iterations: it,
                });
            }
            if !norm.is_finite() {
                return Err(NewtonError::NotFinite {
                    best,
                    iterations: it,
                });
            }
            if sigma > 1e12 {
                return Err(NewtonError::NoDescent {
                    best,
                    iterations: it,
                });
            }
            // A free end in still water: `J` is the potential's Hessian,
            // symmetric (a test below), and its Cholesky factor tests that
            // the step runs downhill and gives it. In a current the drag is
            // no potential's, and with an anchor the matrix is a saddle
            // point: the factor of the angles' block's symmetric part tests
            // that `J + σ D` is positive real there, and LU gives the step.
            let mut a = self.jacobian(&z, stage);
            for (i, di) in d.iter().enumerate() {
                a[(i, i)] += sigma * di;
            }
            let rhs = DVector::from_iterator(r.len(), r.iter().map(|v| -v));
            let dz = if self.anchor.is_none() && stage.current == 0.0 {
                a.cholesky().map(|chol| chol.solve(&rhs))
            } else {
                let block = a.view((0, 0), (primal, primal));
                ((block + block.transpose()) * 0.5)
                    .cholesky()
                    .and_then(|_| a.lu().solve(&rhs))
            };
            let Some(dz) = dz else {
                sigma *= 10.0;
                continue;
            };
            let trial: Vec<f64> = z.iter().zip(dz.iter()).map(|(a, b)| a + b).collect();
            let (rt, rst) = self.residual(&trial, stage);
            let (now, next) = (norm2(&rs), norm2(&rst));
            if !(next.is_finite() && next <= 10.0 * now) {
                sigma *= 10.0;
                continue;
            }
            let ratio = next / now;
            // Switched evolution relaxation, and a steady fall while the
            // residual falls: it creeps where the stiffness is small (the
            // foot of a hanging line on a frictionless bed).
            let fac = if ratio < 1.0 { 0.7 * ratio } else { ratio };
            sigma = (sigma * fac).clamp(sigma * 0.1, sigma * 10.0).max(1e-14);
            z = trial;
            (r, rs) = (rt, rst);
        }
        Err(NewtonError::IterationLimit {
            best,
            iterations: MAX_ITERATIONS,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::End;
    use crate::analysis::statics::problem::Problem;
    use crate::analysis::statics::types::Stage;
    use crate::model::params::{CableParams, Seabed};

    /// The relaxation factors `J + σ D` by Cholesky, which reads one
    /// triangle: `J` must be symmetric. It is the Hessian of the potential
    /// (gravity, upthrust, the joint springs, the platform's spring, the
    /// bed's contact springs) for a free end in still water, here with a
    /// heaving platform on a sloped bed, at the laid start and part way to
    /// the answer.
    #[test]
    fn a_free_end_s_jacobian_is_symmetric() {
        let mut p = CableParams::paper(40, End::Free);
        p.seabed = Some(Seabed {
            depth: 100.0,
            slope: [-0.1, 0.0],
            ..Seabed::default()
        });
        let problem = Problem::new(&p, 0.0, None, false);
        assert!(problem.y_free);
        let stage = Stage {
            springs: 1.0,
            anchor: None,
            current: 0.0,
            bed: 1.0,
        };
        let start = problem.grounded().expect("the line reaches the bed");
        let mut z = problem.pack(&start, [0.0, 0.0]);
        for round in 0..2 {
            let jac = problem.jacobian(&z, stage);
            let scale = jac.amax();
            let asym = (&jac - jac.transpose()).amax();
            assert!(
                asym <= 1e-13 * scale,
                "round {round}: {asym} against {scale}"
            );
            // Move part way: a few relaxation-sized steps along −r.
            let (r, _) = problem.residual(&z, stage);
            for (zi, ri) in z.iter_mut().zip(&r) {
                *zi -= 1e-6 * ri;
            }
        }
    }
}
