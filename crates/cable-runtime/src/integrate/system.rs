//! What is integrated: a first-order system `y' = f(t, y)`, and a cable
//! model or a closure as one.

use std::fmt;

use crate::model::CableModel;

/// A first-order system `y' = f(t, y)`, evaluated in place.
pub trait System {
    /// Length of `y`.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dy`; both have [`System::dim`] entries.
    ///
    /// Infallible by design: a model that cannot evaluate should write a NaN,
    /// which the integrators report as [`IntegrateError::NonFinite`] with the
    /// time and component.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);

    /// `Some((dof, tail))` for a mechanical system `y = [q, q̇, w]`: `q`
    /// moves with `q̇` exactly (a projection, such as the 3D cable's of each
    /// `ė_i` normal to `e_i`, cannot be neglected: Newton's matrices would be
    /// another system's) and the `tail` components `w`
    /// (integrals such as the work dissipated) feed back into nothing. Lets
    /// [`Integrator::Radau5`](super::Integrator::Radau5) factor `dof × dof`
    /// matrices instead of `dim × dim`.
    fn second_order(&self) -> Option<(usize, usize)> {
        None
    }

    /// Whether the system splits off stiff local forces `Q_s` (the seabed's
    /// contact): then [`System::rhs_smooth`], [`System::mass_matrix`] and
    /// [`System::stiff_jacobian`] describe a mechanical system
    /// ([`System::second_order`]) as `M(q) q̈ = Q(q, q̇) + Q_s(q, q̇)`, and an
    /// implicit method builds its Newton matrix from a difference Jacobian
    /// of the smooth part, which it may keep for many steps, and the exact
    /// derivatives of `Q_s` at each step. Differences of the whole `f` would
    /// straddle the contact's switches and kinks near a touchdown.
    fn splits_stiff_forces(&self) -> bool {
        false
    }

    /// `f` without the stiff forces `Q_s`.
    fn rhs_smooth(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs(t, y, dy);
    }

    /// `M(q)`, `dof × dof` row-major.
    fn mass_matrix(&self, _y: &[f64], _out: &mut [f64]) {}

    /// `∂Q_s/∂q` and `∂Q_s/∂q̇`, `dof × dof` row-major each.
    fn stiff_jacobian(&self, _t: f64, _y: &[f64], _dq: &mut [f64], _dqd: &mut [f64]) {}

    /// Whether `f` is smooth in `y`. A seabed's contact law is not (its
    /// `max(0, ·)` kinks, its jump at touchdown): there a Newton iteration
    /// that stops contracting may be a node switching sides between
    /// iterates, not rounding, and must fail to cut the step.
    fn is_smooth(&self) -> bool {
        true
    }

    /// How many kink functions [`System::kink_values`] gives.
    fn kinks(&self) -> usize {
        0
    }

    /// The kink functions `σ_k(y)`: where one changes sign, `f` is
    /// continuous but its derivative jumps (a grounded node's contact
    /// pressure `k_b δ + c_b δ̇` reaching zero, where `max(0, ·)` cuts it).
    /// NaN where there is no kink to meet (a node above the bed).
    fn kink_values(&self, _y: &[f64], _sigma: &mut [f64]) {}

    /// How many switching functions `g_k(y)` [`System::switch_values`] gives.
    fn switches(&self) -> usize {
        0
    }

    /// The switching functions `g_k(y)`: where one crosses zero upwards at
    /// a nonzero rate, `f` jumps (a node reaching the seabed meets the
    /// contact damping's `c_b δ̇` at once). An implicit method ends a step
    /// there instead of cutting its step down onto the jump.
    fn switch_values(&self, _y: &[f64], _g: &mut [f64]) {}
}

/// A cable model as a first-order system: `y = [q, q̇]` (`2·dof` entries) and
/// `y' = [q̇, q̈]`, with `q̈` from [`CableModel::accelerations`].
pub struct CableSystem<'a, M: CableModel + ?Sized> {
    model: &'a M,
    dof: usize,
}

impl<'a, M: CableModel + ?Sized> CableSystem<'a, M> {
    /// Wraps `model`.
    pub fn new(model: &'a M) -> Self {
        CableSystem {
            model,
            dof: model.dof(),
        }
    }

    /// The wrapped model.
    pub fn model(&self) -> &'a M {
        self.model
    }

    /// `y = [q, q̇]`.
    pub fn state(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        assert!(
            q.len() == self.dof && qd.len() == self.dof,
            "need {} coordinates and rates",
            self.dof
        );
        [q, qd].concat()
    }

    /// `(q, q̇)` of a state `y`.
    pub fn split<'y>(&self, y: &'y [f64]) -> (&'y [f64], &'y [f64]) {
        assert_eq!(y.len(), 2 * self.dof, "a state has 2·dof entries");
        y.split_at(self.dof)
    }
}

impl<M: CableModel + ?Sized> fmt::Debug for CableSystem<'_, M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CableSystem")
            .field("dof", &self.dof)
            .finish_non_exhaustive()
    }
}

impl<M: CableModel + ?Sized> System for CableSystem<'_, M> {
    fn dim(&self) -> usize {
        2 * self.dof
    }

    fn second_order(&self) -> Option<(usize, usize)> {
        Some((self.dof, 0))
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (q, qd) = y.split_at(self.dof);
        let (dq, dqd) = dy.split_at_mut(self.dof);
        dq.copy_from_slice(qd);
        self.model.accelerations(t, q, qd, dqd);
    }
}

/// A [`System`] from a closure `f(t, y, dy)`: for test problems and one-offs.
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// A system of `dim` components whose right-hand side is `f`.
    pub fn new(dim: usize, f: F) -> Self {
        FnSystem { dim, f }
    }
}

impl<F> fmt::Debug for FnSystem<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnSystem")
            .field("dim", &self.dim)
            .finish_non_exhaustive()
    }
}

impl<F: Fn(f64, &[f64], &mut [f64])> System for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
}
