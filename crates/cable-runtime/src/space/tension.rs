//! The forces the joints transmit in space: tensions along the cable, the
//! hang-off force and the pull on the anchor (docs/model3d.md, "Tensions").
//!
//! The recursion's `f_k = A_k a_{P(k−1)} + b_k` is already the physical force
//! node `P_{k−1}` exerts on the part below it (gravity is a force at the
//! centres there, not a couple as in the planar model), but it is not kept.
//! Given `q̈`, a backward pass sums Newton's second law over the bodies below
//! each joint instead: `f_k = Σ_{j≥k} (M_j a_Gj − F_j) + m_c a_Pn − F_c`,
//! with `M_j = m_j 1 + m^a_j (1 − e_j e_jᵀ)` and `F_j` every force at the
//! centre (wet weight, Morison drag, the added mass's velocity terms).
//! Couples (springs, dampers, the paper's drag, the Munk moment) change no
//! resultant.

use super::SpatialCable;
use super::applied::{self, Applied};
use super::vec3::{V3, add, at, axpy, dot, norm, scale, sub};

/// Joint forces at one state, in the world frame, N.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tensions3 {
    /// `joints[k − 1]`: the force the part above node `P_{k−1}` exerts on the
    /// part below it, joints `k = 1..n`.
    pub joints: Vec<V3>,
    /// The force link `n` exerts on the body at `P_n`: for a fixed end, the
    /// pull on the anchor.
    pub end: V3,
}

impl Tensions3 {
    /// `|f_k|`, joint `k` 1-based.
    pub fn tension(&self, k: usize) -> f64 {
        norm(self.joints[k - 1])
    }

    /// `|f_1|`.
    pub fn top_tension(&self) -> f64 {
        self.tension(1)
    }

    /// `|f_end|`.
    pub fn end_tension(&self) -> f64 {
        norm(self.end)
    }

    /// The force the cable exerts on the platform at the hang-off, `−f_1`.
    pub fn hang_off(&self) -> V3 {
        scale(-1.0, self.joints[0])
    }

    /// The tension at joint `k` along link `k`, positive when the link is
    /// pulled: `−f_k · e_k`.
    pub fn axial(&self, q: &[f64], k: usize) -> f64 {
        let e = at(q, k);
        -dot(self.joints[k - 1], e) / norm(e)
    }
}

/// The joint forces of `model` at `(t, q, q̇)`: its `q̈`, then the sums.
pub fn of_state<M: SpatialCable + ?Sized>(model: &M, t: f64, q: &[f64], qd: &[f64]) -> Tensions3 {
    let k = model.coefficients();
    let n = k.n;
    let mut qdd = vec![0.0; q.len()];
    model.accelerations(t, q, qd, &mut qdd);
    let mut buf = vec![0.0; 16 * n];
    let (e, rest) = buf.split_at_mut(3 * n);
    let (u, rest) = rest.split_at_mut(3 * n);
    let (force, rest) = rest.split_at_mut(3 * n);
    let (couple, bend) = rest.split_at_mut(3 * n);
    let mut sweep = Applied {
        e,
        u,
        force,
        couple,
        bend,
        contact_power: 0.0,
    };
    let end_force = applied::sweep(k, n, q, qd, &mut sweep);
    // Forward: every centre's acceleration, and the end's.
    let mut acc = at(&qdd, 0);
    let mut centre = vec![[0.0; 3]; n];
    for (j, c) in centre.iter_mut().enumerate() {
        let edd = at(&qdd, j + 1);
        *c = axpy(acc, 0.5 * k.l[j], edd);
        acc = axpy(acc, k.l[j], edd);
    }
    let end = sub(scale(k.end_mass, acc), end_force);
    let mut joints = vec![[0.0; 3]; n];
    let mut below = end;
    for j in (0..n).rev() {
        let ej = applied::get(sweep.e, n, j);
        let a = centre[j];
        // M a_G = (m + m^a) a_G − m^a (e·a_G) e.
        let inertia = axpy(scale(k.m_normal[j], a), -k.added[j] * dot(ej, a), ej);
        below = add(below, sub(inertia, applied::get(sweep.force, n, j)));
        joints[j] = below;
    }
    Tensions3 { joints, end }
}
