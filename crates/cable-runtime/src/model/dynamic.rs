//! docs/model.md's algorithms as loops, for an `n` chosen at run time.

use crate::model::CableModel;
use crate::model::coefficients::Coefficients;
use crate::model::params::{CableParams, Motion, ParamError};
use crate::physics::hydro::Hydrodynamics;

/// A cable model for any number of links: the fallback for sizes not compiled
/// in, and the baseline the generated models are measured against. It has
/// all the physics: added mass, Morison drag and current included.
#[derive(Debug, Clone)]
pub struct DynamicCable {
    params: CableParams,
    coef: Coefficients,
    hydro: Hydrodynamics,
}

impl DynamicCable {
    /// The coefficients in use.
    pub fn coefficients(&self) -> &Coefficients {
        &self.coef
    }

    /// Replaces how the platform moves (no coefficient depends on it): what
    /// the coupling stepper does at every step. Refuses what the planar
    /// model cannot follow, leaving the model as it was.
    pub fn set_motion(&mut self, motion: Motion) -> Result<(), ParamError> {
        let old = std::mem::replace(&mut self.params.platform.motion, motion);
        if let Err(e) = self.params.validate_planar() {
            self.params.platform.motion = old;
            return Err(e);
        }
        Ok(())
    }
}

/// Fills the tridiagonal pattern shared by `C` and `K`: platform entry `p`,
/// joint values `j` (joint 1 at the hang-off).
fn joint_matrix(p: f64, j: &[f64], out: &mut [f64]) {
    let n = j.len();
    let d = n + 1;
    out[..d * d].fill(0.0);
    out[0] = p;
    for i in 1..=n {
        let below = if i < n { j[i] } else { 0.0 };
        out[i * d + i] = j[i - 1] + below;
        if i < n {
            out[i * d + i + 1] = -j[i];
            out[(i + 1) * d + i] = -j[i];
        }
    }
}

impl CableModel for DynamicCable {
    fn new(params: &CableParams) -> Result<Self, ParamError> {
        params.validate_planar()?;
        Ok(DynamicCable {
            params: params.clone(),
            coef: Coefficients::new(params),
            hydro: Hydrodynamics::new(params),
        })
    }

    fn params(&self) -> &CableParams {
        &self.params
    }

    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
        let (n, c) = (self.coef.n, &self.coef);
        let d = n + 1;
        // Each angle's sine and cosine once, not once per entry.
        let (mut sn, mut cs) = (vec![0.0; d], vec![0.0; d]);
        for i in 1..=n {
            (sn[i], cs[i]) = q[i].sin_cos();
        }
        out[0] = c.i00;
        for i in 1..=n {
            let (si, ci) = (sn[i], cs[i]);
            out[i] = -c.alpha_l[i - 1] * si;
            out[i * d] = out[i];
            out[i * d + i] = c.diag[i - 1];
            for j in i + 1..=n {
                let v = c.alpha_ll(i - 1, j - 1) * (ci * cs[j] + si * sn[j]);
                out[i * d + j] = v;
                out[j * d + i] = v;
            }
        }
        if self.hydro.has_added_mass() {
            let (s, c) = crate::kernel::trig::angles(q, n);
            self.hydro.added_mass_matrix(&s, &c, out);
        }
    }

    fn damping(&self, out: &mut [f64]) {
        joint_matrix(self.coef.c_m, &self.coef.damper, out)
    }

    fn stiffness(&self, out: &mut [f64]) {
        joint_matrix(self.coef.k_m, &self.coef.spring, out)
    }

    /// `F(q, q̇)` in O(n), as the generated models emit it: with
    /// `α_max(i,j) = α_i` for `j < i` and `α_j` for `j > i`, the sum
    /// `F_i = l_i Σ_j α_max(i,j) l_j sin(θ_i − θ_j) θ̇_j²` splits into prefix
    /// sums over `j < i` and suffix sums over `j > i` of `l_j θ̇_j² (cos θ_j, sin θ_j)`.
    fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let (n, k) = (self.coef.n, &self.coef);
        let d = n + 1;
        let (mut s, mut c) = (vec![0.0; d], vec![0.0; d]);
        let (mut uc, mut us, mut vc, mut vs) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        for j in 1..=n {
            (s[j], c[j]) = q[j].sin_cos();
            let w2 = qd[j] * qd[j];
            uc[j] = k.l[j - 1] * w2 * c[j];
            us[j] = k.l[j - 1] * w2 * s[j];
            vc[j] = k.alpha_l[j - 1] * w2 * c[j];
            vs[j] = k.alpha_l[j - 1] * w2 * s[j];
        }
        // Prefix sums over j < i, suffix sums over j > i.
        let (mut pa, mut pc) = (vec![0.0; d], vec![0.0; d]);
        for i in 2..=n {
            pa[i] = pa[i - 1] + uc[i - 1];
            pc[i] = pc[i - 1] + us[i - 1];
        }
        let (mut sb, mut sd) = (vec![0.0; d], vec![0.0; d]);
        for i in (0..n).rev() {
            sb[i] = sb[i + 1] + vc[i + 1];
            sd[i] = sd[i + 1] + vs[i + 1];
        }
        out[0] = -sb[0];
        for i in 1..=n {
            out[i] = k.l[i - 1]
                * (s[i] * (k.alpha[i - 1] * pa[i] + sb[i])
                    - c[i] * (k.alpha[i - 1] * pc[i] + sd[i]));
        }
        if self.hydro.has_added_mass() {
            let (s, c) = crate::kernel::trig::angles(q, n);
            self.hydro.added_mass_coriolis(&s, &c, qd, out);
        }
    }

    fn gravity(&self, q: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
        for i in 1..=self.coef.n {
            out[i] = self.coef.gravity_l[i - 1] * q[i].sin();
        }
    }

    fn drag(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.hydro.drag_at(q, qd, out);
    }

    /// The articulated-body recursion for a planar chain on a heaving base.
    ///
    /// Backward, from the tip: the force the chain below node `P_{i−1}` exerts on
    /// it is `A_i a_{i−1} + b_i`, with `A` a symmetric 2×2 articulated inertia.
    /// Forward, from the platform: `ÿ`, then each `θ̈_i` and node acceleration.
    /// Generalised forces other than inertia (springs, dampers, wet gravity, drag)
    /// act as couples on the links and a force on the platform. A link's added
    /// mass makes its inertia the tensor `m I + m^a n nᵀ`; the rest of the added
    /// mass's velocity terms arrive as generalised forces. The generated models
    /// run the same operations in the same order.
    fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
        self.accelerations_and_contact_power(t, q, qd, qdd);
    }

    fn accelerations_and_contact_power(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> f64 {
        let n = self.coef.n;
        crate::kernel::scratch::with(7 * (n + 1) + 2 * n, |scratch| {
            self.recursion(t, q, qd, qdd, scratch)
        })
    }
}

impl DynamicCable {
    /// [`CableModel::accelerations`] with its scratch; every entry it reads is
    /// written first in the same call. Returns the contact's power.
    fn recursion(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
        scratch: &mut [f64],
    ) -> f64 {
        let (n, k) = (self.coef.n, &self.coef);
        let d = n + 1;
        let (s, rest) = scratch.split_at_mut(d);
        let (c, rest) = rest.split_at_mut(d);
        let (tq, rest) = rest.split_at_mut(d);
        let (rec_hx, rest) = rest.split_at_mut(d);
        let (rec_hd, rest) = rest.split_at_mut(d);
        let (rec_beta, rest) = rest.split_at_mut(d);
        let (rec_inv_d, rest) = rest.split_at_mut(d);
        let (mut a_xx, mut a_xd, mut a_dd) = (k.m_c, 0.0, k.m_c);
        let (mut b_x, mut b_d) = (0.0, 0.0);
        let mut jm_below = 0.0;
        crate::kernel::trig::sin_cos_slice(&q[1..=n], &mut s[1..], &mut c[1..]);
        self.hydro.applied(q[0], s, c, qd, tq);
        let contact_power = crate::physics::contact::add_seabed_forces(
            &self.params,
            q,
            qd,
            s,
            c,
            &mut rest[..2 * n],
            tq,
        );
        for i in (1..=n).rev() {
            let j = i - 1;
            let (l, half, half_n, ma) = (k.l[j], k.m_l_half[j], k.inertia_l_half[j], k.added[j]);
            let w2 = qd[i] * qd[i];
            // Joint i's spring and damper; joint 1 acts against the vertical.
            let jm = if i == 1 {
                k.spring[0] * q[1] + k.damper[0] * qd[1]
            } else {
                k.spring[j] * (q[i] - q[i - 1]) + k.damper[j] * (qd[i] - qd[i - 1])
            };
            let (si, ci) = (s[i], c[i]);
            // D = m l²/3 + l² nᵀ A n, n = (cos θ, −sin θ): its coefficients do not
            // depend on A, which shortens the chain from link to link.
            let d = (k.m_l2_third[j] + a_xx * (l * l * (ci * ci)))
                + (a_xd * (-2.0 * l * l * (ci * si)) + a_dd * (l * l * (si * si)));
            let inv_d = 1.0 / d;
            let an_x = a_xx * ci - a_xd * si;
            let an_d = a_xd * ci - a_dd * si;
            let ae_x = a_xx * si + a_xd * ci;
            let ae_d = a_xd * si + a_dd * ci;
            let h_x = half_n * ci + l * an_x;
            let h_d = -half_n * si + l * an_d;
            let beta = tq[i] - k.gravity_l[j] * si - jm + jm_below - l * (ci * b_x - si * b_d)
                + l * l * w2 * (ci * ae_x - si * ae_d);
            b_d += h_d * beta * inv_d - w2 * (half * ci + l * ae_d);
            // The link's own inertia tensor: m I + m^a n nᵀ.
            a_dd = (a_dd + (k.m[j] + ma * (si * si))) - h_d * h_d * inv_d;
            // The platform moves vertically only: after link 1 just the vertical parts count.
            if i > 1 {
                jm_below = jm;
                b_x += h_x * beta * inv_d - w2 * (half * si + l * ae_x);
                a_xx = (a_xx + (k.m[j] + ma * (ci * ci))) - h_x * h_x * inv_d;
                a_xd = (a_xd - ma * (ci * si)) - h_x * h_d * inv_d;
            }
            (rec_hx[i], rec_hd[i], rec_beta[i], rec_inv_d[i]) = (h_x, h_d, beta, inv_d);
        }
        let force = (self.params.platform.forcing.force(t) + tq[0]) - k.c_m * qd[0] - k.k_m * q[0];
        qdd[0] = self.params.platform.heave_acceleration(t, force, b_d, a_dd);
        let (mut acc_x, mut acc_d) = (0.0, qdd[0]);
        for i in 1..=n {
            let thdd = (rec_beta[i] - (rec_hx[i] * acc_x + rec_hd[i] * acc_d)) * rec_inv_d[i];
            qdd[i] = thdd;
            let w2 = qd[i] * qd[i];
            acc_x += k.l[i - 1] * (thdd * c[i] - w2 * s[i]);
            acc_d -= k.l[i - 1] * (thdd * s[i] + w2 * c[i]);
        }
        contact_power
    }
}
