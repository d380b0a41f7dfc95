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
        // but buckles.
        let bed = self.p.seabed.map(|b| crate::physics::seabed::Seabed {
            stiffness: b.stiffness * stage.bed,
            ..b
        });
        lin.add_seabed(self.p, bed.as_ref(), &q);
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
