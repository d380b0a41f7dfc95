//! Small motions about an equilibrium, shared by the static stability check
//! and the natural modes: the stiffness of the Lagrangian's Hessian, the
//! motions an anchor allows, the inertia projected on them, and what the
//! dense matrices of both may cost in memory.

use nalgebra::DMatrix;

use crate::model::CableModel;
use crate::model::DynamicCable;
use crate::model::coefficients::Coefficients;
use crate::model::params::CableParams;
use crate::physics::seabed::Seabed;

/// The most memory, in bytes, the dense analyses (the static solve's
/// Jacobians and stability checks, the modes' eigenproblem) may ask for:
/// beyond it they refuse with an error before allocating anything of size
/// O(n²). 1 GiB.
pub const DENSE_MEMORY_CAP: usize = 1 << 30;

/// Bytes taken by `matrices` dense square matrices of `f64` of the given
/// `order` (saturating: a size that overflows is over any cap).
pub(crate) fn dense_bytes(order: usize, matrices: usize) -> usize {
    order
        .saturating_mul(order)
        .saturating_mul(matrices)
        .saturating_mul(std::mem::size_of::<f64>())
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

    /// The inertia `I(q)` of `model` on the allowed motions: restricted to
    /// [`Linearisation::dofs`], then projected, `Zᵀ I Z` (or not, without an
    /// anchor). Also returns the full `I(q)`, row-major `(n+1) × (n+1)`.
    pub fn reduced_mass(&self, model: &DynamicCable, q: &[f64]) -> (Vec<f64>, DMatrix<f64>) {
        let d = model.dof();
        let mut full = vec![0.0; d * d];
        model.mass_matrix(q, &mut full);
        let dofs = &self.dofs;
        let mass = DMatrix::from_fn(dofs.len(), dofs.len(), |i, j| full[dofs[i] * d + dofs[j]]);
        let reduced = match &self.basis {
            Some(z) => z.transpose() * &mass * z,
            None => mass,
        };
        (full, reduced)
    }
}

/// `∂Q_bed/∂q` of `bed`'s contact on the cable `p` at rest at `q`, `(n+1)²`
/// row-major: exact on the side of the contact's kink each node is on
/// (friction and damping vanish at rest). Its negative is the bed's
/// stiffness: the springs under the grounded nodes and its push's geometric
/// stiffness (a push up on the nodes below a hanging link unloads it as
/// weight loads it). Symmetric: the push is a potential's.
pub(crate) fn seabed_force_jacobian(p: &CableParams, bed: &Seabed, q: &[f64]) -> Vec<f64> {
    let dof = p.n() + 1;
    let (mut dq, mut dqd) = (vec![0.0; dof * dof], vec![0.0; dof * dof]);
    crate::physics::contact::PlanarChain::of(p).force_jacobian(
        bed,
        q,
        &vec![0.0; dof],
        &mut dq,
        &mut dqd,
    );
    dq
}

impl Linearisation {
    /// Adds `p`'s seabed's stiffness at `q` (nothing without one), over
    /// [`Linearisation::dofs`].
    pub fn add_seabed(&mut self, p: &CableParams, q: &[f64]) {
        let Some(bed) = &p.seabed else {
            return;
        };
        let dq = seabed_force_jacobian(p, bed, q);
        let d = p.n() + 1;
        for (a, &i) in self.dofs.iter().enumerate() {
            for (b, &j) in self.dofs.iter().enumerate() {
                self.stiffness[(a, b)] -= 0.5 * (dq[i * d + j] + dq[j * d + i]);
            }
        }
    }
}

/// The Hessian of the Lagrangian at `q` with the anchor reaction `λ` (X, D),
/// the joint springs scaled by `springs` (1 for the model as it is).
pub(crate) fn linearisation(
    c: &Coefficients,
    springs: f64,
    q: &[f64],
    y_free: bool,
    lambda: Option<[f64; 2]>,
) -> Linearisation {
    let n = c.n;
    let k = |i: usize| c.spring[i] * springs;
    let off = usize::from(y_free);
    let m = off + n;
    let lam = lambda.unwrap_or([0.0, 0.0]);
    let mut h = DMatrix::zeros(m, m);
    if y_free {
        h[(0, 0)] = c.k_m;
    }
    for i in 0..n {
        let (sn, cs) = q[i + 1].sin_cos();
        let l = c.l[i];
        let below = if i + 1 < n { k(i + 1) } else { 0.0 };
        let row = off + i;
        h[(row, row)] = k(i) + below + c.gravity_l[i] * cs + lam[0] * l * sn + lam[1] * l * cs;
        if i + 1 < n {
            h[(row, row + 1)] = -k(i + 1);
            h[(row + 1, row)] = -k(i + 1);
        }
    }
    let basis = lambda.map(|_| {
        // Jᵀ: columns ∂X_n/∂q and ∂D_n/∂q.
        let mut jt = DMatrix::zeros(m, 2);
        if y_free {
            jt[(0, 1)] = 1.0;
        }
        for i in 0..n {
            let (sn, cs) = q[i + 1].sin_cos();
            jt[(off + i, 0)] = c.l[i] * cs;
            jt[(off + i, 1)] = -c.l[i] * sn;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::End;
    use crate::model::params::CableParams;

    fn bent(n: usize) -> Vec<f64> {
        (0..=n).map(|i| 0.1 * i as f64).collect()
    }

    #[test]
    fn the_allowed_motions_keep_the_end_node_in_place() {
        let params = CableParams::paper(5, End::Fixed);
        let c = Coefficients::new(&params);
        let q = bent(5);
        let lin = linearisation(&c, 1.0, &q, true, Some([10.0, -20.0]));
        let z = lin.basis.as_ref().expect("anchored");
        assert_eq!((z.nrows(), z.ncols()), (6, 4));
        let ztz = z.transpose() * z;
        assert!((ztz - DMatrix::<f64>::identity(4, 4)).amax() < 1e-12);
        // The end node's motion, J δq, for each basis column.
        for col in z.column_iter() {
            let (mut dx, mut dd) = (0.0, col[0]);
            for k in 0..5 {
                let (sn, cs) = q[k + 1].sin_cos();
                dx += c.l[k] * cs * col[k + 1];
                dd -= c.l[k] * sn * col[k + 1];
            }
            assert!(dx.abs() < 1e-12 && dd.abs() < 1e-12, "{dx} {dd}");
        }
    }

    #[test]
    fn without_an_anchor_the_mass_is_restricted_not_projected() {
        let params = CableParams::paper(4, End::Free);
        let model = DynamicCable::new(&params).unwrap();
        let q = bent(4);
        let lin = linearisation(model.coefficients(), 1.0, &q, false, None);
        assert_eq!(lin.dofs, vec![1, 2, 3, 4]);
        let (full, mass) = lin.reduced_mass(&model, &q);
        for i in 0..4 {
            for j in 0..4 {
                assert_eq!(mass[(i, j)], full[(i + 1) * 5 + j + 1]);
            }
        }
    }

    #[test]
    fn scaled_springs_scale_only_the_joint_terms() {
        let params = CableParams::paper(3, End::Free);
        let c = Coefficients::new(&params);
        let q = bent(3);
        let full = linearisation(&c, 1.0, &q, true, None).stiffness;
        let none = linearisation(&c, 0.0, &q, true, None).stiffness;
        assert_eq!(full[(0, 0)], none[(0, 0)]);
        assert_eq!(full[(1, 2)], -c.spring[1]);
        assert_eq!(none[(1, 2)], 0.0);
        assert_eq!(none[(2, 2)], c.gravity_l[1] * q[2].cos());
    }
}
