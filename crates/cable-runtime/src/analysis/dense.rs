//! The O(n³) route through Eq. 9: given every term assembled, a dense
//! Cholesky solve for `q̈` (the trait's `accelerations_dense`).

use nalgebra::{DMatrix, DVector};

use crate::model::params::Motion;

/// `rhs −= mat · v`, `mat` row-major `d × d`.
pub fn sub_mat_vec(rhs: &mut [f64], mat: &[f64], v: &[f64]) {
    let d = v.len();
    for (i, r) in rhs.iter_mut().enumerate() {
        *r -= mat[i * d..(i + 1) * d]
            .iter()
            .zip(v)
            .map(|(a, b)| a * b)
            .sum::<f64>();
    }
}

/// Solves `I(q) q̈ = Q` by Cholesky, given `I(q)` (`mass`, row-major) and
/// the generalised forces `Q = T − C q̇ − K q − F − G` (`rhs`).
pub fn solve(
    mass: &[f64],
    rhs: &[f64],
    motion: &Motion,
    t: f64,
    qdd: &mut [f64],
) -> Result<(), SolveError> {
    let d = rhs.len();
    // A held or prescribed platform has ÿ given: solve for the angles alone,
    // with the inertial force of the given ÿ moved to the right-hand side.
    let first = usize::from(motion.is_kinematic());
    let ydd = motion.acceleration(t);
    let m = d - first;
    let chol = DMatrix::from_fn(m, m, |i, j| mass[(i + first) * d + j + first])
        .cholesky()
        .ok_or(SolveError::NotPositiveDefinite)?;
    let rhs: Vec<f64> = (first..d)
        .map(|i| rhs[i] - first as f64 * mass[i * d] * ydd)
        .collect();
    let sol = chol.solve(&DVector::from_column_slice(&rhs));
    qdd[..first].fill(ydd);
    qdd[first..d].copy_from_slice(sol.as_slice());
    Ok(())
}

/// Why a dense solve of Eq. 9 failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// Cholesky found `I(q)` not positive definite (non-finite state or parameters).
    #[error("the mass matrix is not positive definite at this state")]
    NotPositiveDefinite,
}
