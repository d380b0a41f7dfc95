//! The out-of-plane modes of a cable whose equilibrium lies in a vertical
//! plane (docs/model3d.md, "Modes"): with the in-plane modes of
//! [`crate::analysis::modes`], every small motion of the 3D model about it.
//!
//! About a planar equilibrium `θ*` the 3D model's small motions split by the
//! plane's reflection symmetry into the planar ones and rotations `ψ_i` of
//! each link out of the plane, `e_i = cos ψ_i e*_i + sin ψ_i ŷ`:
//! - node `k` moves out of the plane by `Σ_{i≤k} l_i ψ_i` whatever `θ*`, so
//!   the inertia is the planar `I` of the cable hanging straight down
//!   (every direction `ŷ` is normal to the link, so the added mass counts
//!   fully), without the heave, which stays in the plane;
//! - the wet weight and an anchor's reaction give the same diagonal
//!   stiffness as in the plane, `g α^w_i l_i cos θ_i + λ·(l_i sin θ_i, l_i cos θ_i)`:
//!   lifting a link out of the plane raises it as turning it in the plane does;
//! - joint `i`, bent in the plane by `Δ = θ_i − θ_{i−1}`, bends by
//!   `β ≈ Δ + [cos Δ (ψ_{i−1}² + ψ_i²)/2 − ψ_{i−1} ψ_i] / sin Δ`, so its spring
//!   `½ k β²` adds `k (Δ/sin Δ) cos Δ` to both diagonals and `−k Δ/sin Δ` off
//!   them (`k` and `−k` for a straight joint, as in the plane);
//! - a held end node stays put: `Σ l_i ψ_i = 0`;
//! - a seabed's push `F̄_i` on the nodes below link `i` adds
//!   `l_i e*_i · F̄_i` to its diagonal, as the anchor's reaction does.

use nalgebra::DMatrix;

use crate::analysis::linear::{DENSE_MEMORY_CAP, linearisation};
use crate::analysis::modes::{Mode, ModesError, dense_memory, modes_of};
use crate::analysis::statics::Equilibrium;
use crate::model::coefficients::Coefficients;
use crate::model::params::CableParams;
use crate::{CableModel, DynamicCable, Terminal};

/// `Δ/sin Δ`, 1 at 0.
fn over_sine(d: f64) -> f64 {
    if d.abs() < 1e-4 {
        1.0 + d * d / 6.0
    } else {
        d / d.sin()
    }
}

/// The modes out of the equilibrium's plane, ascending in `ω²`. Each
/// [`Mode::shape`] is `[0, ψ_1..ψ_n]` (the platform does not move out of
/// the plane), normalised to unit inertia.
pub fn out_of_plane_modes(params: &CableParams, eq: &Equilibrium) -> Result<Vec<Mode>, ModesError> {
    let needed = dense_memory(params.n());
    if needed > DENSE_MEMORY_CAP {
        return Err(ModesError::TooLarge {
            needed,
            cap: DENSE_MEMORY_CAP,
        });
    }
    let c = Coefficients::new(params);
    let n = c.n;
    // The planar Hessian without the platform: its diagonal's gravity and
    // anchor terms carry over; the joints' are replaced.
    let mut k = linearisation(&c, 1.0, &eq.q, false, eq.reaction).stiffness;
    let theta = |i: usize| if i == 0 { 0.0 } else { eq.q[i] };
    for i in 0..n {
        let below = if i + 1 < n { c.spring[i + 1] } else { 0.0 };
        k[(i, i)] -= c.spring[i] + below;
        if i + 1 < n {
            k[(i, i + 1)] = 0.0;
            k[(i + 1, i)] = 0.0;
        }
    }
    for j in 1..=n {
        let d = theta(j) - theta(j - 1);
        let (f, cs) = (over_sine(d), d.cos());
        let kj = c.spring[j - 1];
        k[(j - 1, j - 1)] += kj * f * cs;
        if j > 1 {
            k[(j - 2, j - 2)] += kj * f * cs;
            k[(j - 2, j - 1)] -= kj * f;
            k[(j - 1, j - 2)] -= kj * f;
        }
    }
    if let Some(bed) = &params.seabed {
        // The bed's push on the nodes below link i, F̄_i, lifts out of the
        // plane as it turns in it: `l_i e*_i · F̄_i` joins the diagonal (its
        // springs act along the normal, which a flat or in-plane slope keeps
        // in the plane: they take no part).
        let (sn, cs) = crate::kernel::trig::angles(&eq.q, n);
        let mut push = vec![[0.0; 2]; n + 1];
        let rest = vec![0.0; n + 1];
        crate::physics::contact::PlanarChain::of(params).contacts(
            bed,
            &eq.q,
            &rest,
            &sn,
            &cs,
            |j, contact| push[j] = [contact.force[0], contact.force[2]],
        );
        let mut below = [0.0; 2];
        for i in (1..=n).rev() {
            below = [below[0] + push[i][0], below[1] + push[i][1]];
            k[(i - 1, i - 1)] += c.l[i - 1] * (sn[i] * below[0] - cs[i] * below[1]);
        }
    }
    let basis = eq.reaction.map(|_| {
        let jt = DMatrix::from_fn(n, 1, |i, _| c.l[i]);
        let qr = jt.qr();
        let mut qt = DMatrix::identity(n, n);
        qr.q_tr_mul(&mut qt);
        qt.rows(1, n - 1).transpose()
    });
    // The inertia of the cable hanging straight down, the heave left out.
    let mut inertial = params.clone();
    if eq.reaction.is_some() {
        inertial.terminal = Terminal::default();
    }
    let model = DynamicCable::new(&inertial)?;
    let d = n + 1;
    let mut full = vec![0.0; d * d];
    let mut straight = vec![0.0; d];
    straight[0] = eq.q[0];
    model.mass_matrix(&straight, &mut full);
    let dofs: Vec<usize> = (1..=n).collect();
    let mass = DMatrix::from_fn(n, n, |i, j| full[(i + 1) * d + j + 1]);
    let (m_r, k_r) = match &basis {
        Some(z) => (z.transpose() * &mass * z, z.transpose() * &k * z),
        None => (mass, k),
    };
    modes_of(&full, d, &dofs, m_r, &k_r, basis.as_ref())
}

/// The lowest out-of-plane `ω²` of the planar equilibrium `eq` where it is
/// negative beyond the rounding of the largest (the equilibrium buckles out
/// of its plane), else `None`, also where the modes cannot be formed. The
/// static solve and its stability check are planar: a stretch pushed along a
/// bed in compression balances in its plane but buckles sideways.
pub fn out_of_plane_instability(params: &CableParams, eq: &Equilibrium) -> Option<f64> {
    let modes = out_of_plane_modes(params, eq).ok()?;
    let largest = modes.iter().map(|m| m.omega2.abs()).fold(0.0, f64::max);
    let lowest = modes.first()?.omega2;
    (lowest < -super::modes::NEUTRAL * largest).then_some(lowest)
}
