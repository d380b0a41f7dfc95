//! The solved equilibrium as returned to the caller: residuals, the
//! anchor's reaction and the tensions at rest.

use crate::physics::tension;

use super::newton::inf_norm;
use super::problem::Problem;
use super::types::{Count, Equilibrium, Stage};

impl Problem<'_> {
    /// The final stage: springs, anchor and current all in place.
    pub(super) fn full_stage(&self) -> Stage {
        Stage {
            springs: 1.0,
            anchor: self.anchor,
            current: 1.0,
            bed: 1.0,
        }
    }

    /// The equilibrium `z` (at the full stage) as returned to the caller.
    pub(super) fn finish(&self, z: &[f64], count: Count) -> Equilibrium {
        let (r, rs) = self.residual(z, self.full_stage());
        let (q, lam) = self.unpack(z);
        let (n, off) = (self.n(), self.off());
        let force_residual = inf_norm(&r[..off + n]);
        let position_residual = if self.anchor.is_some() {
            r[off + n].hypot(r[off + n + 1])
        } else {
            0.0
        };
        let g = self.p.gravity;
        let w_c = self.p.terminal.wet_mass;
        // Link n holds the terminal body, which the anchor holds with λ (zero
        // for a free end) and the water pushes with its drag.
        // The seabed's contact forces act at the nodes, each on the link it
        // ends (the last on the end body), as the 3D recursion takes them.
        let forces = match (self.rest_forces(&q, 1.0), self.contact_forces(&q)) {
            (Some(mut drag), Some(bed)) => {
                drag.iter_mut().zip(&bed).for_each(|(d, b)| {
                    d[0] += b[0];
                    d[1] += b[1];
                });
                Some(drag)
            }
            (drag, bed) => drag.or(bed),
        };
        let tensions = match forces {
            Some(forces) => {
                let f_c = forces[n];
                let end = [-lam[0] - f_c[0], -lam[1] - f_c[1] - g * w_c];
                tension::at_rest_in_flow(self.p, end, &forces[..n])
            }
            None => tension::at_rest(self.p, [-lam[0], -lam[1] - g * w_c]),
        };
        let stable = self.stable_at(z, self.full_stage());
        Equilibrium {
            q,
            platform_free: self.y_free,
            anchor: self.anchor.map(|[x, d]| [x, -d]),
            anchor_force: self.anchor.map(|_| [-lam[0], lam[1]]),
            tensions,
            residual: inf_norm(&rs),
            force_residual,
            position_residual,
            iterations: count.iterations,
            continuation_steps: count.steps,
            stable,
            reaction: self.anchor.map(|_| lam),
        }
    }
}
