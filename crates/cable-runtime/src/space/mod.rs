//! The cable in three dimensions (docs/model3d.md): thin rods with two
//! degrees of freedom each, described by their unit directions.
//!
//! **Coordinates.** A state is `q = [P_0, e_1, …, e_n]` and
//! `q̇ = [Ṗ_0, ė_1, …, ė_n]`, `3 (n + 1)` numbers each: the hang-off point in
//! the world frame (`z` up, origin at its equilibrium) and each link's unit
//! direction from its upper to its lower node. Directions need no chart, so
//! no configuration is singular: a cable hanging straight down, lying
//! horizontal, bent through 90° or coiled as a helix is an ordinary point.
//! The price is redundancy: `|e_i| = 1` and `e_i·ė_i = 0` are invariants of
//! the equations, which the integrator keeps only to its tolerance. The model
//! normalises each `e_i` and projects `ė_i` before using them, so the
//! equations never leave the state space.
//!
//! `q̈` holds `P̈_0` and each `ë_i`, whose part along `e_i` is `−|ė_i|²`: node
//! accelerations are `P̈_i = P̈_{i−1} + l_i ë_i`.

pub(crate) mod applied;
mod coefficients;
pub(crate) mod dynamic;
mod energy;
mod simulate;
pub mod tension;
pub(crate) mod vec3;

pub use crate::physics::contact::node_areas as coefficients_node_areas;
pub use coefficients::Coefficients3;
pub use dynamic::DynamicCable3;
pub use energy::{
    dissipated_power, energy, node_contact, node_positions, power_apart_from_contact,
};
pub use simulate::{Dissipating3, run, run_counted};

use crate::model::params::{CableParams, ParamError};
use crate::physics::energy::Energy;

/// What every spatial cable model does: generated ones and [`DynamicCable3`].
pub trait SpatialCable {
    /// The parameters the model was built from.
    fn params(&self) -> &CableParams;

    /// Number of links `n`.
    fn links(&self) -> usize {
        self.params().n()
    }

    /// The coefficients the model computed from its parameters.
    fn coefficients(&self) -> &Coefficients3;

    /// Length of `q`, `q̇` and `q̈`: `3 (n + 1)`.
    fn coordinates(&self) -> usize {
        3 * (self.links() + 1)
    }

    /// `q̈` at time `t`, by an O(n) recursion along the chain.
    fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]);

    /// Nodes `P_0..P_n` in the world frame.
    fn node_positions(&self, q: &[f64], out: &mut [[f64; 3]]) {
        node_positions(self.params(), q, out)
    }

    /// Kinetic and potential energy, in O(n).
    fn energy(&self, q: &[f64], qd: &[f64]) -> Energy {
        energy(self.params(), q, qd)
    }

    /// The power the dampers and drag take out less what the forcing puts
    /// in (see [`dissipated_power`]).
    fn dissipated_power(&self, t: f64, q: &[f64], qd: &[f64]) -> f64;

    /// [`SpatialCable::accelerations`] into `qdd`, and
    /// [`SpatialCable::dissipated_power`]: what a run's right-hand side
    /// needs at once. A model may take the seabed's share of the power from
    /// the contacts its accelerations' sweep evaluates, instead of a second
    /// sweep of the nodes (a sixth of a 3D run on the bed).
    fn accelerations_and_dissipated_power(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> f64 {
        self.accelerations(t, q, qd, qdd);
        self.dissipated_power(t, q, qd)
    }
}

/// What a generated 3D model's `new` calls: validates `params`, checks they
/// have `n` links, and computes the coefficients.
pub fn for_compiled(params: &CableParams, n: usize) -> Result<Coefficients3, ParamError> {
    params.validate()?;
    if params.n() != n {
        return Err(ParamError::LinkCount {
            expected: n,
            found: params.n(),
        });
    }
    Ok(Coefficients3::new(params))
}

/// The planar state `(y, θ_1..θ_n)`, `(ẏ, θ̇_1..θ̇_n)` as a spatial one in the
/// `x–z` plane: `P_0 = (0, 0, −y)`, `e_i = (sin θ_i, 0, −cos θ_i)`.
pub fn from_planar(q: &[f64], qd: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = q.len() - 1;
    let mut q3 = vec![0.0; 3 * (n + 1)];
    let mut qd3 = vec![0.0; 3 * (n + 1)];
    q3[2] = -q[0];
    qd3[2] = -qd[0];
    for i in 1..=n {
        let (s, c) = q[i].sin_cos();
        q3[3 * i..3 * i + 3].copy_from_slice(&[s, 0.0, -c]);
        qd3[3 * i..3 * i + 3].copy_from_slice(&[qd[i] * c, 0.0, qd[i] * s]);
    }
    (q3, qd3)
}
