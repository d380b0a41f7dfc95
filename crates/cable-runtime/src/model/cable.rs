//! The trait every cable model implements: generated ones and [`crate::DynamicCable`].

use crate::analysis::dense::{self, SolveError};
use crate::model::params::{CableParams, ParamError};
use crate::physics::energy::{self, Energy};

/// Matrices are `dof × dof`, row-major, in a flat slice; vectors have `dof`
/// entries, index 0 for `y` and `i` for `θ_i`.
///
/// Implementations fill the terms of Eq. 9,
/// `I(q) q̈ + C q̇ + K q + F(q, q̇) + G(q) = T(q, q̇, t)`,
/// in place so that an integrator's hot loop allocates nothing.
pub trait CableModel {
    /// Builds the model, computing every coefficient once.
    fn new(params: &CableParams) -> Result<Self, ParamError>
    where
        Self: Sized;

    /// The parameters the model was built from.
    fn params(&self) -> &CableParams;

    /// Number of links `n`.
    fn links(&self) -> usize {
        self.params().n()
    }

    /// Degrees of freedom, `n + 1`.
    fn dof(&self) -> usize {
        self.links() + 1
    }

    /// `I(q)`, the inertia matrix.
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]);

    /// `C`, the constant damping matrix (platform and joint dampers).
    fn damping(&self, out: &mut [f64]);

    /// `K`, the constant stiffness matrix (platform and joint springs).
    fn stiffness(&self, out: &mut [f64]);

    /// `F(q, q̇)`, the velocity-product terms (Coriolis and centrifugal, the
    /// name robotics gives them). In this chain only centrifugal products
    /// `θ̇_j²` appear (docs/model.md, Eq. 14); with added mass, also its
    /// velocity terms and Munk moment (docs/ocean.md).
    fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]);

    /// `G(q)`, wet gravity with upthrust (`G_0 = 0`: `y` is measured from equilibrium).
    fn gravity(&self, q: &[f64], out: &mut [f64]);

    /// The drag `T(q, q̇)` as generalised forces: the paper's Eq. 10,
    /// `T_i = −γ_i (l_i²/4) θ̇_i |θ̇_i|` with `T_0 = 0`, or Morison drag in a
    /// current (see [`crate::physics::hydro`]). The platform forcing `F_wave(t)` is not in it.
    fn drag(&self, q: &[f64], qd: &[f64], out: &mut [f64]);

    /// `q̈` from Eq. 9 at time `t`, by an O(n) recursion along the chain.
    fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]);

    /// [`CableModel::accelerations`], and the power the seabed's contact
    /// takes out at `(q, q̇)` (0 without a seabed): a run needs both at every
    /// right-hand side. The recursion evaluates the contact at every node
    /// anyway, and models with a seabed return the power from that pass
    /// instead of evaluating the contact again (the same bits).
    fn accelerations_and_contact_power(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> f64 {
        self.accelerations(t, q, qd, qdd);
        let d = q.len();
        crate::kernel::scratch::with(2 * d, |buf| {
            let (s, c) = buf.split_at_mut(d);
            crate::physics::contact::planar_power(self.params(), q, qd, s, c)
        })
    }

    /// `q̈` from Eq. 9 by assembling every term and a dense Cholesky solve:
    /// O(n³), for analysis and cross-checks.
    fn accelerations_dense(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), SolveError> {
        let d = self.dof();
        let mut mass = vec![0.0; d * d];
        self.mass_matrix(q, &mut mass);
        let rhs = self.generalized_forces(t, q, qd);
        dense::solve(&mass, &rhs, &self.params().platform.motion, t, qdd)
    }

    /// `T − C q̇ − K q − F − G`: every term of Eq. 9 but the inertia, moved to
    /// the right-hand side, assembled densely.
    fn generalized_forces(&self, t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let d = self.dof();
        let mut mat = vec![0.0; d * d];
        let mut rhs = vec![0.0; d];
        let mut tmp = vec![0.0; d];
        self.drag(q, qd, &mut rhs);
        rhs[0] += self.params().platform.forcing.force(t);
        self.damping(&mut mat);
        dense::sub_mat_vec(&mut rhs, &mat, qd);
        self.stiffness(&mut mat);
        dense::sub_mat_vec(&mut rhs, &mat, q);
        self.coriolis(q, qd, &mut tmp);
        rhs.iter_mut().zip(&tmp).for_each(|(r, f)| *r -= f);
        self.gravity(q, &mut tmp);
        rhs.iter_mut().zip(&tmp).for_each(|(r, g)| *r -= g);
        rhs
    }

    /// Nodes `P_0..P_n` in the user frame: `x` horizontal, `z = −D` up, origin at
    /// the platform's equilibrium hang-off point.
    fn node_positions(&self, q: &[f64], out: &mut [[f64; 2]]) {
        node_positions(self.params(), q, out)
    }

    /// Kinetic and potential energy (Eq. 9's conservative part), in O(n).
    fn energy(&self, q: &[f64], qd: &[f64]) -> Energy {
        energy::energy(self.params(), q, qd)
    }

    /// [`CableModel::energy`] and [`CableModel::node_positions`] in one sweep
    /// over the links (what a run's every frame needs).
    fn energy_and_nodes(&self, q: &[f64], qd: &[f64], nodes: &mut [[f64; 2]]) -> Energy {
        energy::energy_and_nodes(self.params(), q, qd, nodes)
    }
}

/// A model generated for a fixed number of links.
///
/// `LINKS` and `DOF` are associated constants here rather than on [`CableModel`],
/// because [`crate::DynamicCable`] learns its `n` only at run time.
pub trait CompiledCable: CableModel + Sized {
    /// `n`.
    const LINKS: usize;
    /// `n + 1`.
    const DOF: usize;
    /// The end kind the model was generated for.
    const END: crate::End;
}

/// docs/model.md's node positions, shared by every model.
pub fn node_positions(p: &CableParams, q: &[f64], out: &mut [[f64; 2]]) {
    let n = p.n();
    assert!(
        q.len() > n && out.len() > n,
        "need {} coordinates and nodes",
        n + 1
    );
    let (mut x, mut z) = (0.0, -q[0]);
    out[0] = [x, z];
    for (i, link) in p.links.iter().enumerate() {
        let (s, c) = q[i + 1].sin_cos();
        x += link.length * s;
        z -= link.length * c;
        out[i + 1] = [x, z];
    }
}
