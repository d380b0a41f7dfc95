//! Newton's method with a backtracking line search on `½|r_scaled|²`, for
//! any system given by its residual (raw and scaled) and Jacobian.

use nalgebra::{DMatrix, DVector};

use super::types::Options;

/// How far above the tolerance, or above the residual's rounding floor
/// ([`rounding_floor`]), a stalled solve may stop: the rounding of the
/// residual itself (a seabed's 2.4e5 N/m node springs under positions of
/// 100 m and more) reaches 1e-11 near a slack touchdown at 100–200 links.
pub(super) const FLOOR: f64 = 4.0;

/// The scaled residual's rounding floor at `z`, where it is `rs`: how much
/// it moves when every unknown moves by its last bit (two sign patterns).
/// No solve can resolve the residual below this, since `z` itself cannot
/// come closer; it grows with the bed's stiffness (3e8 Pa/m puts it near
/// 1e-11, the default tolerance, at 60 links).
pub(super) fn rounding_floor(
    z: &[f64],
    rs: &[f64],
    residual: impl Fn(&[f64]) -> (Vec<f64>, Vec<f64>),
) -> f64 {
    (0..2)
        .map(|k| {
            let trial: Vec<f64> = z
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let sign = if (i + k) % 2 == 0 { 1.0 } else { -1.0 };
                    v + sign * f64::EPSILON * v.abs()
                })
                .collect();
            let (_, moved) = residual(&trial);
            moved
                .iter()
                .zip(rs)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        })
        .fold(0.0, f64::max)
}

/// Whether a stalled solve's `best` residual, at `best_z`, is at its
/// rounding floor: within [`FLOOR`] of the tolerance, or of the floor.
pub(super) fn at_floor(
    best: f64,
    best_z: &[f64],
    tolerance: f64,
    residual: impl Fn(&[f64]) -> (Vec<f64>, Vec<f64>),
) -> bool {
    if best <= FLOOR * tolerance {
        return true;
    }
    let (_, rs) = residual(best_z);
    best <= FLOOR * rounding_floor(best_z, &rs, residual)
}

/// A converged Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Converged {
    /// The solution.
    pub z: Vec<f64>,
    /// Newton iterations taken (0 when the start already met the tolerance).
    pub iterations: usize,
}

/// Why a Newton solve stopped short of the tolerance. Each carries the
/// smallest scaled residual reached (`best`) and the iterations taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum NewtonError {
    /// The iteration limit was reached.
    IterationLimit { best: f64, iterations: usize },
    /// The residual is not finite.
    NotFinite { best: f64, iterations: usize },
    /// The Jacobian is singular, or the step it gives not finite.
    Singular { best: f64, iterations: usize },
    /// The line search found no step that reduces the residual.
    NoDescent { best: f64, iterations: usize },
}

impl NewtonError {
    /// The smallest scaled residual reached.
    pub fn best(&self) -> f64 {
        match *self {
            NewtonError::IterationLimit { best, .. }
            | NewtonError::NotFinite { best, .. }
            | NewtonError::Singular { best, .. }
            | NewtonError::NoDescent { best, .. } => best,
        }
    }

    /// Newton iterations taken.
    pub fn iterations(&self) -> usize {
        match *self {
            NewtonError::IterationLimit { iterations, .. }
            | NewtonError::NotFinite { iterations, .. }
            | NewtonError::Singular { iterations, .. }
            | NewtonError::NoDescent { iterations, .. } => iterations,
        }
    }
}

/// Solves `r(z) = 0` from `z0`: `residual(z)` gives `r` raw and scaled,
/// `jacobian(z)` gives `∂r/∂z`. The Newton step solves with the raw residual;
/// convergence (`|r_scaled|_∞ ≤ tolerance`) and the line search judge the
/// scaled one.
pub(super) fn solve(
    z0: &[f64],
    residual: impl Fn(&[f64]) -> (Vec<f64>, Vec<f64>),
    jacobian: impl Fn(&[f64]) -> DMatrix<f64>,
    o: &Options,
) -> Result<Converged, NewtonError> {
    let mut z = z0.to_vec();
    let (mut r, mut rs) = residual(&z);
    let mut best = f64::INFINITY;
    let mut best_z = z.clone();
    // A solve that can no longer descend, within FLOOR of the tolerance or
    // of the residual's rounding floor, has reached that floor: it is
    // converged.
    let floor = |best: f64, best_z: Vec<f64>, iterations: usize, e: NewtonError| {
        if at_floor(best, &best_z, o.tolerance, &residual) {
            Ok(Converged {
                z: best_z,
                iterations,
            })
        } else {
            Err(e)
        }
    };
    for it in 0..=o.max_iterations {
        let norm = inf_norm(&rs);
        if norm < best {
            best = norm;
            best_z.clone_from(&z);
        }
        if norm <= o.tolerance {
            return Ok(Converged { z, iterations: it });
        }
        if !norm.is_finite() {
            return Err(NewtonError::NotFinite {
                best,
                iterations: it,
            });
        }
        if it == o.max_iterations {
            return floor(
                best,
                best_z,
                it,
                NewtonError::IterationLimit {
                    best,
                    iterations: it,
                },
            );
        }
        let jac = jacobian(&z);
        let rhs = DVector::from_iterator(r.len(), r.iter().map(|v| -v));
        let Some(dz) = jac
            .lu()
            .solve(&rhs)
            .filter(|d| d.iter().all(|v| v.is_finite()))
        else {
            return Err(NewtonError::Singular {
                best,
                iterations: it,
            });
        };
        let phi = half_square(&rs);
        let mut alpha = 1.0;
        loop {
            let trial: Vec<f64> = z
                .iter()
                .zip(dz.iter())
                .map(|(a, b)| a + alpha * b)
                .collect();
            let (rt, rst) = residual(&trial);
            // The scale moves with λ; compare both residuals on the same scale.
            let phi_t = half_square(&rst);
            if phi_t <= (1.0 - 1e-4 * alpha) * phi || inf_norm(&rst) <= o.tolerance {
                z = trial;
                (r, rs) = (rt, rst);
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-10 {
                return floor(
                    best,
                    best_z,
                    it + 1,
                    NewtonError::NoDescent {
                        best,
                        iterations: it + 1,
                    },
                );
            }
        }
    }
    unreachable!("the loop returns at its last iteration")
}

/// `max |v_i|`.
pub(super) fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn half_square(v: &[f64]) -> f64 {
    0.5 * v.iter().map(|x| x * x).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(max_iterations: usize) -> Options {
        Options {
            tolerance: 1e-12,
            max_iterations,
            ..Options::default()
        }
    }

    /// `r(z) = (z_0² − 2, z_1 − 3)`.
    fn residual(z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let r = vec![z[0] * z[0] - 2.0, z[1] - 3.0];
        (r.clone(), r)
    }

    fn jacobian(z: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[2.0 * z[0], 0.0, 0.0, 1.0])
    }

    #[test]
    fn converges_on_a_smooth_system() {
        let sol = solve(&[1.0, 0.0], residual, jacobian, &options(30)).unwrap();
        assert!((sol.z[0] - 2f64.sqrt()).abs() < 1e-12, "{:?}", sol.z);
        assert_eq!(sol.z[1], 3.0);
        assert!(sol.iterations > 0);
    }

    #[test]
    fn a_converged_start_takes_no_iterations() {
        let z = [2f64.sqrt(), 3.0];
        let sol = solve(&z, residual, jacobian, &options(30)).unwrap();
        assert_eq!(
            sol,
            Converged {
                z: z.to_vec(),
                iterations: 0
            }
        );
    }

    #[test]
    fn the_iteration_limit_is_reported() {
        let err = solve(&[1.0, 0.0], residual, jacobian, &options(1)).unwrap_err();
        assert!(
            matches!(err, NewtonError::IterationLimit { iterations: 1, .. }),
            "{err:?}"
        );
        assert!(err.best() > 0.0 && err.best().is_finite());
    }

    #[test]
    fn a_singular_jacobian_is_reported() {
        let err = solve(&[0.0, 0.0], residual, jacobian, &options(30)).unwrap_err();
        assert_eq!(
            err,
            NewtonError::Singular {
                best: 3.0,
                iterations: 0
            }
        );
    }

    #[test]
    fn a_residual_that_is_not_finite_is_reported() {
        let inf = |_: &[f64]| (vec![f64::INFINITY], vec![f64::INFINITY]);
        let err = solve(
            &[0.0],
            inf,
            |_: &[f64]| DMatrix::identity(1, 1),
            &options(30),
        );
        assert!(matches!(
            err,
            Err(NewtonError::NotFinite { iterations: 0, .. })
        ));
    }

    #[test]
    fn a_step_that_cannot_descend_is_reported() {
        // The Jacobian points the wrong way: every step makes |r| larger.
        let r = |z: &[f64]| (vec![z[0] - 1.0], vec![z[0] - 1.0]);
        let wrong = |_: &[f64]| DMatrix::from_element(1, 1, -1.0);
        let err = solve(&[0.0], r, wrong, &options(30)).unwrap_err();
        assert_eq!(
            err,
            NewtonError::NoDescent {
                best: 1.0,
                iterations: 1
            }
        );
    }
}
