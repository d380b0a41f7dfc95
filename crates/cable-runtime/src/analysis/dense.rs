//! The O(n³) route through Eq. 9: assemble every term, then solve densely.

use nalgebra::{DMatrix, DVector};

use crate::model::{CableModel, SolveError};

/// `T − C q̇ − K q − F − G`: everything but the inertia, moved to the right-hand side.
pub fn generalized_forces<M: CableModel + ?Sized>(
    model: &M,
    t: f64,
    q: &[f64],
    qd: &[f64],
) -> Vec<f64> {
    let d = model.dof();
    let mut mat = vec![0.0; d * d];
    let mut rhs = vec![0.0; d];
    let mut tmp = vec![0.0; d];
    model.drag(q, qd, &mut rhs);
    rhs[0] += model.params().platform.forcing.force(t);
    model.damping(&mut mat);
    sub_mat_vec(&mut rhs, &mat, qd);
    model.stiffness(&mut mat);
    sub_mat_vec(&mut rhs, &mat, q);
    model.coriolis(q, qd, &mut tmp);
    rhs.iter_mut().zip(&tmp).for_each(|(r, f)| *r -= f);
    model.gravity(q, &mut tmp);
    rhs.iter_mut().zip(&tmp).for_each(|(r, g)| *r -= g);
    rhs
}

fn sub_mat_vec(rhs: &mut [f64], mat: &[f64], v: &[f64]) {
    let d = v.len();
    for (i, r) in rhs.iter_mut().enumerate() {
        *r -= mat[i * d..(i + 1) * d]
            .iter()
            .zip(v)
            .map(|(a, b)| a * b)
            .sum::<f64>();
    }
}

/// Solves `I(q) q̈ = T − C q̇ − K q − F − G` by Cholesky.
pub fn accelerations<M: CableModel + ?Sized>(
    model: &M,
    t: f64,
    q: &[f64],
    qd: &[f64],
    qdd: &mut [f64],
) -> Result<(), SolveError> {
    let d = model.dof();
    let mut mass = vec![0.0; d * d];
    model.mass_matrix(q, &mut mass);
    let rhs = generalized_forces(model, t, q, qd);
    // A held or prescribed platform has ÿ given: solve for the angles alone,
    // with the inertial force of the given ÿ moved to the right-hand side.
    let motion = &model.params().platform.motion;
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
