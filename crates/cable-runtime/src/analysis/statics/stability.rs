//! The stability of an equilibrium: no static divergence.

use crate::analysis::linear::linearisation;

use super::problem::Problem;
use super::types::Stage;

impl Problem<'_> {
    /// Whether `z` is a stable equilibrium at `stage`. In still water: the
    /// stiffness on the allowed motions is positive definite. In a current
    /// the drag's `−∂T/∂q` joins the stiffness, which is then not symmetric
    /// (the drag is no potential's): stable there means no static divergence,
    /// every eigenvalue of `M⁻¹K` on the allowed motions with a positive real
    /// part (a cable bowed against the flow has a negative one).
    pub(super) fn stable_at(&self, z: &[f64], stage: Stage) -> bool {
        let (q, lam) = self.unpack(z);
        let reaction = self.anchor.map(|_| lam);
        let mut lin = linearisation(&self.coef, stage.springs, &q, self.y_free, reaction);
        // The bed's springs under the grounded nodes, and its push's
        // geometric stiffness: a column stood on its end in the bed balances,
        // but buckles. Only on the bed as it is: the softened beds the
        // continuation passes through hold the line metres deep, where near
        // slack their push buckles it, though the way up from there to the
        // real bed is smooth and stable (a mooring 150 m out, 200 links,
        // was turned onto a branch with a link tented 0.86 m up off the bed).
        if stage.bed == 1.0 {
            lin.add_seabed(self.p, &q);
        }
        if self.hydro.is_none() || stage.current == 0.0 {
            return lin.is_stable();
        }
        self.drag_jacobian(&q, stage.current, &mut lin.stiffness);
        // The inertia does not depend on the springs: one model for every stage.
        let Some(model) = &self.inertia else {
            return false;
        };
        let (_, mass) = lin.reduced_mass(model, &q);
        let stiffness = lin.reduced_stiffness();
        if stiffness.nrows() == 0 {
            return true;
        }
        let Some(a) = mass.cholesky().map(|c| c.solve(&stiffness)) else {
            return false;
        };
        a.complex_eigenvalues().iter().all(|e| e.re > 0.0)
    }
}
