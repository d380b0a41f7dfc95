//! The O(n³) route through Eq. 9: assemble every term, then solve densely.

use nalgebra::{DMatrix, DVector};

use crate::model::{CableModel, Energy, SolveError};
use crate::params::CableParams;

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

/// Kinetic and potential energy in O(n), from the link velocities:
/// `½ M ẏ² + Σ ½ m_i |v_Gi|² + ½ (m_i l_i²/12) θ̇_i² + ½ m_c |v_Pn|²`, plus the
/// added mass's `Σ ½ m^a_i (v_Gi·n_i)² + ½ (m^a_i l_i²/12) θ̇_i² + ½ m^a_c |v_Pn|²`, and
/// `½ k_m y² + Σ ½ k_i (θ_i − θ_{i−1})² + g Σ α^w_i l_i (1 − cos θ_i)`, whose
/// gradient is `K q + G` (zero gravity potential hanging straight down).
pub fn energy(p: &CableParams, q: &[f64], qd: &[f64]) -> Energy {
    let mut kinetic = 0.5 * p.platform.mass * qd[0] * qd[0];
    let mut potential = 0.5 * p.platform.stiffness * q[0] * q[0];
    let (mut vx, mut vd) = (0.0, qd[0]);
    let (mut theta_up, mut wet_below) = (0.0, p.terminal.wet_mass);
    let wet_links: f64 = p.links.iter().map(|l| l.wet_mass).sum();
    wet_below += wet_links;
    for (i, link) in p.links.iter().enumerate() {
        let (s, c) = q[i + 1].sin_cos();
        let w = qd[i + 1];
        let (dx, dd) = (link.length * c * w, -link.length * s * w);
        let (gx, gd) = (vx + 0.5 * dx, vd + 0.5 * dd);
        kinetic += 0.5 * link.mass * (gx * gx + gd * gd);
        kinetic += link.mass * link.length * link.length * w * w / 24.0;
        if link.added_mass != 0.0 {
            let vn = gx * c - gd * s;
            kinetic += 0.5 * link.added_mass * vn * vn;
            kinetic += link.added_mass * link.length * link.length * w * w / 24.0;
        }
        vx += dx;
        vd += dd;
        let rel = q[i + 1] - theta_up;
        potential += 0.5 * link.stiffness * rel * rel;
        theta_up = q[i + 1];
        // α^w_i = w_i/2 + (wet mass below link i).
        wet_below -= link.wet_mass;
        let alpha_wet = 0.5 * link.wet_mass + wet_below;
        potential += p.gravity * alpha_wet * link.length * (1.0 - c);
    }
    kinetic += 0.5 * (p.terminal.mass + p.terminal.added_mass) * (vx * vx + vd * vd);
    Energy { kinetic, potential }
}
