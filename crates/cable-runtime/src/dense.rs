//! The O(n³) route through Eq. 9: assemble every term, then solve densely.

use nalgebra::{DMatrix, DVector};

use crate::coefficients::Coefficients;
use crate::model::{CableModel, Energy, SolveError};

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
    model.drag(qd, &mut rhs);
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
    let chol = DMatrix::from_row_slice(d, d, &mass)
        .cholesky()
        .ok_or(SolveError::NotPositiveDefinite)?;
    let sol = chol.solve(&DVector::from_vec(rhs));
    qdd[..d].copy_from_slice(sol.as_slice());
    Ok(())
}

/// `½ q̇ᵀ I q̇` and `½ qᵀ K q + g Σ α^w_i l_i (1 − cos θ_i)`, whose gradient is `K q + G`.
pub fn energy<M: CableModel + ?Sized>(model: &M, q: &[f64], qd: &[f64]) -> Energy {
    let d = model.dof();
    let mut mat = vec![0.0; d * d];
    model.mass_matrix(q, &mut mat);
    let kinetic = 0.5 * quadratic_form(&mat, qd);
    model.stiffness(&mut mat);
    let springs = 0.5 * quadratic_form(&mat, q);
    let c = Coefficients::new(model.params());
    let gravity: f64 = (0..c.n)
        .map(|i| c.gravity_l[i] * (1.0 - q[i + 1].cos()))
        .sum();
    Energy {
        kinetic,
        potential: springs + gravity,
    }
}

fn quadratic_form(mat: &[f64], v: &[f64]) -> f64 {
    let d = v.len();
    (0..d)
        .map(|i| v[i] * (0..d).map(|j| mat[i * d + j] * v[j]).sum::<f64>())
        .sum()
}
