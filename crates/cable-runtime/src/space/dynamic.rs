//! docs/model3d.md's O(n) recursion as loops, for an `n` chosen at run time.

use super::SpatialCable;
use super::applied::{self, Applied, get};
use super::coefficients::Coefficients3;
use super::vec3::{
    Sym3, V3, at, axpy, dot, dot_add, put, scale, sub, sym_add_rank1, sym_identity, sym_mul,
    sym_sub_outer, tangent_basis,
};
use crate::model::params::{CableParams, Motion, ParamError};

/// The cable in three dimensions for any number of links: the fallback for
/// sizes not compiled in, and the baseline the generated models are measured
/// against. Every term of docs/model3d.md: springs, dampers, the paper's or
/// Morison drag in a current at any heading, added mass.
#[derive(Debug, Clone)]
pub struct DynamicCable3 {
    params: CableParams,
    coef: Coefficients3,
}

impl DynamicCable3 {
    /// The model of `params` (validated).
    pub fn new(params: &CableParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(DynamicCable3 {
            params: params.clone(),
            coef: Coefficients3::new(params),
        })
    }

    /// Replaces how the platform moves (no coefficient depends on it): what
    /// the coupling stepper does at every step. Refuses invalid signals,
    /// leaving the model as it was.
    pub fn set_motion(&mut self, motion: Motion) -> Result<(), ParamError> {
        let old = std::mem::replace(&mut self.params.platform.motion, motion);
        if let Err(e) = self.params.validate() {
            self.params.platform.motion = old;
            return Err(e);
        }
        Ok(())
    }

    /// `q̈` into `qdd` by the recursion; the power the seabed's contact takes
    /// out, from the same sweep (as a generated model's `sweeps`).
    fn sweeps(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> f64 {
        crate::kernel::scratch::with(PER_LINK * self.coef.n, |s| {
            recursion(&self.coef, &self.params, t, q, qd, qdd, s)
        })
    }
}

/// Values per link in the scratch: e, u, force, couple (3 each) and the
/// joint's couple and rate (4); then the forward sweep's n1, n2, the two
/// gains (3 each), ℓ (1) and the two solved forces (2).
pub const PER_LINK: usize = 31;

impl SpatialCable for DynamicCable3 {
    fn params(&self) -> &CableParams {
        &self.params
    }

    fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
        self.sweeps(t, q, qd, qdd);
    }

    fn dissipated_power(&self, t: f64, q: &[f64], qd: &[f64]) -> f64 {
        super::dissipated_power(&self.coef, &self.params, t, q, qd)
    }

    fn accelerations_and_dissipated_power(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> f64 {
        self.sweeps(t, q, qd, qdd)
            + super::power_apart_from_contact(&self.coef, &self.params, t, q, qd)
    }

    fn coefficients(&self) -> &Coefficients3 {
        &self.coef
    }
}

/// The coefficients the two sweeps read per link, as slices of exactly `n`:
/// held in registers rather than reloaded from [`Coefficients3`] after every
/// store, and, where `n` is a constant (a generated model), free of bounds
/// checks.
#[derive(Debug, Clone, Copy)]
pub struct Links<'a> {
    /// `l_i`.
    pub l: &'a [f64],
    /// `m_i`.
    pub m: &'a [f64],
    /// `m_i + m^a_i`.
    pub m_normal: &'a [f64],
    /// `m^a_i`.
    pub added: &'a [f64],
    /// `(m_i + m^a_i) l_i²/3`.
    pub inertia_top: &'a [f64],
}

/// The per-link arrays of the recursion, in the thread's scratch: what the
/// applied sweep leaves, and what the backward sweep keeps for the forward one.
#[derive(Debug)]
pub struct Sweeps<'a> {
    /// `n`.
    pub n: usize,
    /// The coefficients per link.
    pub links: Links<'a>,
    /// Unit directions, rates, centre forces, couples (3 per link).
    pub applied: Applied<'a>,
    /// The tangent basis `n_1, n_2` (6 per link).
    pub basis: &'a mut [f64],
    /// The rows of `Δ⁻¹ L⁻¹ h` (6 per link).
    pub gain: &'a mut [f64],
    /// `ℓ = d_12/d_11`, of `D = L Δ Lᵀ` (1 per link).
    pub ell: &'a mut [f64],
    /// `Δ⁻¹ L⁻¹ β` (2 per link).
    pub beta: &'a mut [f64],
}

impl<'a> Sweeps<'a> {
    /// Splits [`PER_LINK`]` · n` values of scratch, for the `n` links of `k`.
    #[inline(always)]
    pub fn split(k: &'a Coefficients3, n: usize, scratch: &'a mut [f64]) -> Self {
        // Exactly PER_LINK · n: every length below is then a multiple of n.
        let (e, rest) = scratch[..PER_LINK * n].split_at_mut(3 * n);
        let (u, rest) = rest.split_at_mut(3 * n);
        let (force, rest) = rest.split_at_mut(3 * n);
        let (couple, rest) = rest.split_at_mut(3 * n);
        let (bend, rest) = rest.split_at_mut(4 * n);
        let (basis, rest) = rest.split_at_mut(6 * n);
        let (gain, rest) = rest.split_at_mut(6 * n);
        let (ell, rest) = rest.split_at_mut(n);
        Sweeps {
            n,
            links: Links {
                l: &k.l[..n],
                m: &k.m[..n],
                m_normal: &k.m_normal[..n],
                added: &k.added[..n],
                inertia_top: &k.inertia_top[..n],
            },
            applied: Applied {
                e,
                u,
                force,
                couple,
                bend,
                contact_power: 0.0,
            },
            basis,
            gain,
            ell,
            beta: &mut rest[..2 * n],
        }
    }
}

/// The articulated-body recursion over the chain of thin rods.
///
/// Backward, from the tip: the force node `P_{i−1}` exerts on the part below
/// it is `f_i = A_i a_{P(i−1)} + b_i`, `A_i` a symmetric 3×3 articulated
/// inertia. Link `i`'s direction accelerates as
/// `ë_i = c_1 n_1 + c_2 n_2 − |ė_i|² e_i` in a tangent basis `(n_1, n_2)`,
/// with `D c + h a = β` its moment balance about `P_{i−1}`. Forward, from
/// the platform: its acceleration, then every `ë_i`. The generated models
/// call the same two per-link steps, link by link.
pub(crate) fn recursion(
    k: &Coefficients3,
    params: &CableParams,
    t: f64,
    q: &[f64],
    qd: &[f64],
    qdd: &mut [f64],
    scratch: &mut [f64],
) -> f64 {
    let mut s = Sweeps::split(k, k.n, scratch);
    let (mut a, mut b) = start(k, q, qd, &mut s);
    for j in (0..k.n).rev() {
        (a, b) = backward_link(j, a, b, &mut s);
    }
    let mut acc = platform_acceleration(params, k, t, q, qd, a, b);
    put(qdd, 0, acc);
    for j in 0..k.n {
        acc = forward_link(j, acc, &s, qdd);
    }
    s.applied.contact_power
}

/// The applied sweep, and the end body's articulated inertia and bias.
#[inline(always)]
pub fn start(k: &Coefficients3, q: &[f64], qd: &[f64], s: &mut Sweeps<'_>) -> (Sym3, V3) {
    let end = applied::sweep(k, s.n, q, qd, &mut s.applied);
    (sym_identity(k.end_mass), scale(-1.0, end))
}

/// Link `j + 1` folded into the part below it: `(A_{j+1}, b_{j+1})` from
/// `(A_{j+2}, b_{j+2})`, keeping what the forward sweep needs.
#[inline(always)]
pub fn backward_link(j: usize, a: Sym3, b: V3, s: &mut Sweeps<'_>) -> (Sym3, V3) {
    let (n, k) = (s.n, s.links);
    let ei = get(s.applied.e, n, j);
    let w2 = s.applied.bend[j];
    let (l, mn) = (k.l[j], k.m_normal[j]);
    let (n1, n2) = tangent_basis(ei);
    // The basis scaled by the lever: D = I_top + (l n)ᵀ A (l n), h = A (l n) + (m̄/2) (l n).
    let (m1, m2) = (scale(l, n1), scale(l, n2));
    let (am1, am2) = (sym_mul(a, m1), sym_mul(a, m2));
    // The bias with the centripetal acceleration −l |ė|² e of the lower node
    // taken in: β_k = Q_k − (l n_k)·b̃.
    let bt = axpy(b, -(l * w2), sym_mul(a, ei));
    let d11 = dot_add(k.inertia_top[j], m1, am1);
    let d12 = dot(m1, am2);
    let d22 = dot_add(k.inertia_top[j], m2, am2);
    // D = L Δ Lᵀ with L = [[1, 0], [ℓ, 1]]: a symmetric factorisation, not an
    // explicit inverse. Below a fixed end's 8e8 kg anchor, D is nearly of
    // rank one off the anchor link's plane; 1/det would cancel there and the
    // Schur update below would multiply that error by m_c².
    // Δ_2 = det/d11 with det = d11 d22 − d12² to two ulps of the rounded
    // entries (det2, Kahan's), so that the two divisions run side by side
    // instead of one after the other. The plain product difference cancelled
    // (the out-of-plane modes above an anchor lost 5e-3 of ω² to it).
    let r1 = 1.0 / d11;
    let ell = d12 * r1;
    let r2 = d11 / det2(d11, d22, d12);
    let h1 = axpy(am1, 0.5 * mn, m1);
    let h2 = axpy(am2, 0.5 * mn, m2);
    // The second row of L⁻¹ h.
    let k2 = axpy(h2, -ell, h1);
    // Generalised forces on the two tangent rotations: the couple's
    // (τ × e)·n_k = τ·(e × n_k), and the centre force's lever l/2.
    let (tau, f) = (get(s.applied.couple, n, j), get(s.applied.force, n, j));
    let pull = axpy(scale(-1.0, bt), 0.5, f);
    let beta1 = dot_add(dot(tau, n2), m1, pull);
    let beta2 = dot_add(-dot(tau, n1), m2, pull);
    // Δ⁻¹ L⁻¹ β and the rows of Δ⁻¹ L⁻¹ h.
    let (z1, z2) = (beta1 * r1, (-ell).mul_add(beta1, beta2) * r2);
    let (g1, g2) = (scale(r1, h1), scale(r2, k2));
    // Fold the link into the part below: b̃ − F − (m l/2) |ė|² e + hᵀ D⁻¹ β
    // and A + m_n I − m^a e eᵀ − hᵀ D⁻¹ h, with hᵀ D⁻¹ = (L⁻¹ h)ᵀ Δ⁻¹ L⁻¹.
    let b = axpy(sub(bt, f), -(0.5 * l * k.m[j] * w2), ei);
    let b = axpy(axpy(b, z1, h1), z2, k2);
    let a = [a[0] + mn, a[1], a[2], a[3] + mn, a[4], a[5] + mn];
    let a = if k.added[j] != 0.0 {
        sym_add_rank1(a, -k.added[j], ei)
    } else {
        a
    };
    let a = sym_sub_outer(sym_sub_outer(a, g1, h1), g2, k2);
    put(s.basis, 2 * j, n1);
    put(s.basis, 2 * j + 1, n2);
    put(s.gain, 2 * j, g1);
    put(s.gain, 2 * j + 1, g2);
    s.ell[j] = ell;
    s.beta[2 * j] = z1;
    s.beta[2 * j + 1] = z2;
    (a, b)
}

/// Link `j + 1`'s `ë` from its upper node's acceleration, into `q̈`; returns
/// its lower node's.
#[inline(always)]
pub fn forward_link(j: usize, acc: V3, s: &Sweeps<'_>, qdd: &mut [f64]) -> V3 {
    // y = Δ⁻¹ L⁻¹ (β − h a), c = L⁻ᵀ y: ë = y_1 n_1 + y_2 (n_2 − ℓ n_1) − |ė|² e.
    // What does not depend on `acc` is formed here, off the sweep's chain,
    // rather than in the backward sweep, which is bound by its throughput.
    let n1 = at(s.basis, 2 * j);
    let m2 = axpy(at(s.basis, 2 * j + 1), -s.ell[j], n1);
    let radial = scale(-s.applied.bend[j], get(s.applied.e, s.n, j));
    let y1 = dot_add(s.beta[2 * j], scale(-1.0, at(s.gain, 2 * j)), acc);
    let y2 = dot_add(s.beta[2 * j + 1], scale(-1.0, at(s.gain, 2 * j + 1)), acc);
    let edd = axpy(axpy(radial, y1, n1), y2, m2);
    put(qdd, j + 1, edd);
    axpy(acc, s.links.l[j], edd)
}

/// `a d − b²` to two ulps whatever the cancellation: Kahan's algorithm, the
/// rounding error of `b²` recovered by a fused multiply-add.
#[inline(always)]
pub fn det2(a: f64, d: f64, b: f64) -> f64 {
    let w = b * b;
    a.mul_add(d, -w) + (-b).mul_add(b, w)
}

/// `a_{P0}`: the heave solved against the cable's articulated response
/// `f_1 = A a + b`, or the prescribed motion.
pub fn platform_acceleration(
    params: &CableParams,
    k: &Coefficients3,
    t: f64,
    q: &[f64],
    qd: &[f64],
    a: Sym3,
    b: V3,
) -> V3 {
    let pf = &params.platform;
    match &pf.motion {
        Motion::Path(path) => path.acceleration(t),
        motion => {
            // y = −z is the heave, positive down. The cable pulls the platform
            // down by f_1·ẑ; its static part g (Σ w + w_c) is cancelled.
            let (y, yd) = (-q[2], -qd[2]);
            let force = pf.forcing.force(t) - pf.damping * yd - pf.stiffness * y;
            let b_d = k.total_weight - b[2];
            let ydd = match motion {
                Motion::Heave => (force - b_d) / (pf.mass + a[5]),
                _ => pf.heave_acceleration(t, force, b_d, a[5]),
            };
            [0.0, 0.0, -ydd]
        }
    }
}
