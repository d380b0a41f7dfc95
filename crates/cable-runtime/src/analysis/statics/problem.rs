//! The equations of the static problem: the unknowns `z`, their residual at a
//! stage of a continuation path and its Jacobian.

use nalgebra::DMatrix;

use crate::model::DynamicCable;
use crate::model::coefficients::Coefficients;
use crate::model::params::{CableParams, Current, DragLaw};
use crate::physics::hydro::Hydrodynamics;

use super::types::{Stage, StaticsError};

/// The equations at a given spring scale, with unknowns
/// `z = [y (if free), θ_1..θ_n, λ_X, λ_D (if anchored)]`.
pub(super) struct Problem<'a> {
    pub(super) p: &'a CableParams,
    pub(super) coef: Coefficients,
    pub(super) y0: f64,
    pub(super) y_free: bool,
    /// In (X, D).
    pub(super) anchor: Option<[f64; 2]>,
    pub(super) force_scale: f64,
    /// The drag at rest in the current, where there is any (Morison drag in a
    /// non-zero current; the paper's drag acts on the joint rates only).
    pub(super) hydro: Option<Hydrodynamics>,
    /// The model whose inertia the stability check in a current needs, built
    /// once (`None` without a current, or if it cannot be built).
    pub(super) inertia: Option<DynamicCable>,
}

impl<'a> Problem<'a> {
    pub(super) fn new(
        p: &'a CableParams,
        y0: f64,
        anchor: Option<[f64; 2]>,
        current: bool,
    ) -> Self {
        let c = Coefficients::new(p);
        let heave = !p.platform.motion.is_kinematic();
        // A heaving platform without stiffness and without an anchor has no
        // preferred y: it stays where it is.
        let y_free = heave && (c.k_m > 0.0 || anchor.is_some());
        let weight = p.gravity
            * (p.links.iter().map(|l| l.wet_mass.abs()).sum::<f64>() + p.terminal.wet_mass.abs());
        let springs = p
            .links
            .iter()
            .map(|l| l.stiffness / l.length)
            .fold(0.0, f64::max);
        let hydro = (current
            && matches!(p.hydro.drag, DragLaw::Morison { .. })
            && p.hydro.current != Current::default())
        .then(|| Hydrodynamics::new(p));
        // Its inertia does not depend on the springs' scale: one model serves
        // every step.
        let inertia = hydro
            .as_ref()
            .and_then(|_| <DynamicCable as crate::model::CableModel>::new(p).ok());
        let mut problem = Problem {
            p,
            coef: c,
            y0,
            y_free,
            anchor,
            force_scale: (weight + springs).max(f64::MIN_POSITIVE),
            hydro,
            inertia,
        };
        // The drag on the cable hanging straight down in the whole current
        // joins the force scale: it may far exceed the weight.
        let hanging = problem.hanging();
        if let Some(forces) = problem.rest_forces(&hanging, 1.0) {
            problem.force_scale += forces.iter().map(|f| f[0].hypot(f[1])).sum::<f64>();
        }
        problem
    }

    /// The drag model in the current scaled by `t`, or `None` without a
    /// current (or at `t = 0`). Built once per residual or Jacobian.
    fn flow(&self, t: f64) -> Option<Hydrodynamics> {
        let hydro = self.hydro.as_ref().filter(|_| t != 0.0)?;
        Some(hydro.with_current_scaled(t))
    }

    /// The drag's generalised forces on the cable at rest (`rest`, all zeros)
    /// at `q` in `flow`.
    fn rest_drag(flow: &Hydrodynamics, q: &[f64], rest: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        flow.drag_at(q, rest, &mut out);
        out
    }

    /// The seabed's contact forces at rest in (X, D): node `j`'s at index
    /// `j − 1` (link `j`'s, the last the terminal body's), or `None` without
    /// a seabed.
    pub(super) fn contact_forces(&self, q: &[f64]) -> Option<Vec<[f64; 2]>> {
        let bed = self.p.seabed.as_ref()?;
        let n = self.n();
        let (mut sn, mut cs) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for i in 1..=n {
            (sn[i], cs[i]) = q[i].sin_cos();
        }
        let chain = crate::physics::contact::PlanarChain::of(self.p);
        let mut out = vec![[0.0; 2]; n + 1];
        chain.contacts(bed, q, &vec![0.0; q.len()], &sn, &cs, |j, c| {
            out[if j == n { n } else { j - 1 }] = [c.force[0], -c.force[2]];
        });
        Some(out)
    }

    /// The drag forces at rest (each link's, then the terminal body's) in
    /// (X, D), as [`Hydrodynamics::point_forces`], or `None` without a current;
    /// from the same angles as the residual's drag.
    pub(super) fn rest_forces(&self, q: &[f64], t: f64) -> Option<Vec<[f64; 2]>> {
        let flow = self.flow(t)?;
        let (sn, cs) = crate::kernel::trig::angles(q, self.n());
        Some(flow.point_forces(q[0], &sn, &cs, &vec![0.0; q.len()]))
    }

    pub(super) fn n(&self) -> usize {
        self.coef.n
    }

    pub(super) fn off(&self) -> usize {
        usize::from(self.y_free)
    }

    pub(super) fn size(&self) -> usize {
        self.off() + self.n() + if self.anchor.is_some() { 2 } else { 0 }
    }

    pub(super) fn check_reachable(&self) -> Result<(), StaticsError> {
        let Some([xa, da]) = self.anchor else {
            return Ok(());
        };
        let length = self.p.length();
        let (distance, horizontal) = if self.y_free {
            (xa.abs(), true)
        } else {
            (xa.hypot(da - self.y0), false)
        };
        if distance >= length * (1.0 - 1e-12) {
            return Err(StaticsError::Unreachable {
                distance,
                length,
                horizontal,
            });
        }
        let longest = self.coef.l.iter().copied().fold(0.0, f64::max);
        let min = 2.0 * longest - length;
        if !self.y_free && distance <= min + 1e-12 * length {
            return Err(StaticsError::TooNear { distance, min });
        }
        Ok(())
    }

    /// How much longer the line is than the way from its held hang-off
    /// straight down to a flat bed and along it to an anchor on the bed, and
    /// that way, when it is longer. Such a line is slack: no tension holds
    /// it, and a chain of rigid links has no shape there but with its excess
    /// folded or arched on the bed. A heaving platform is taken where it
    /// holds the line hanging straight down ([`Problem::slack_height`]).
    /// `None` where that does not decide it (a sloped bed, drag in a current).
    pub(super) fn slack_excess(&self) -> Option<(f64, f64)> {
        let bed = self.p.seabed.as_ref()?;
        let [xa, da] = self.anchor?;
        if bed.slope[0] != 0.0 || self.hydro.is_some() {
            return None;
        }
        let length = self.p.length();
        if (da - bed.depth).abs() > 1e-3 * length {
            return None;
        }
        let way = (bed.depth - self.slack_height()?) + xa.abs();
        let excess = length - way;
        (excess > 1e-9 * length).then_some((excess, way))
    }

    /// The end node `(X_n, D_n)`.
    pub(super) fn end_node(&self, q: &[f64]) -> [f64; 2] {
        let mut p = [0.0, q[0]];
        for (k, &l) in self.coef.l.iter().enumerate() {
            let (sn, cs) = q[k + 1].sin_cos();
            p[0] += l * sn;
            p[1] += l * cs;
        }
        p
    }

    pub(super) fn pack(&self, q: &[f64], lambda: [f64; 2]) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.size());
        if self.y_free {
            z.push(q[0]);
        }
        z.extend_from_slice(&q[1..]);
        if self.anchor.is_some() {
            z.extend_from_slice(&lambda);
        }
        z
    }

    /// How hard the anchor pushes the line's end along its last link, N, if
    /// it pushes (the link in compression): `λ` is the anchor's force on the
    /// end node in `(x, depth)`, the link's direction `(sin θ_n, cos θ_n)`.
    pub(super) fn end_compression(&self, z: &[f64]) -> Option<f64> {
        self.anchor?;
        let (q, lam) = self.unpack(z);
        let (sn, cs) = q[self.n()].sin_cos();
        let axial = lam[0] * sn + lam[1] * cs;
        (axial < 0.0).then_some(-axial)
    }

    /// `(q, λ)` from `z`.
    pub(super) fn unpack(&self, z: &[f64]) -> (Vec<f64>, [f64; 2]) {
        let (n, off) = (self.n(), self.off());
        let mut q = vec![if self.y_free { z[0] } else { self.y0 }];
        q.extend_from_slice(&z[off..off + n]);
        let lambda = if self.anchor.is_some() {
            [z[off + n], z[off + n + 1]]
        } else {
            [0.0, 0.0]
        };
        (q, lambda)
    }

    /// The residual, raw and scaled.
    pub(super) fn residual(&self, z: &[f64], stage: Stage) -> (Vec<f64>, Vec<f64>) {
        let s = stage.springs;
        let (n, off) = (self.n(), self.off());
        let (q, lam) = self.unpack(z);
        let c = &self.coef;
        let mut r = vec![0.0; self.size()];
        let mut x = 0.0;
        let mut d = q[0];
        for k in 0..n {
            let th = q[k + 1];
            let (sn, cs) = th.sin_cos();
            let l = c.l[k];
            let above = if k == 0 { 0.0 } else { q[k] };
            let mut spring = c.spring[k] * (th - above);
            if k + 1 < n {
                spring -= c.spring[k + 1] * (q[k + 2] - th);
            }
            r[off + k] = s * spring + c.gravity_l[k] * sn - (lam[0] * l * cs - lam[1] * l * sn);
            x += l * sn;
            d += l * cs;
        }
        if self.y_free {
            r[0] = c.k_m * q[0] - lam[1];
        }
        if let Some(flow) = self.flow(stage.current) {
            let drag = Self::rest_drag(&flow, &q, &vec![0.0; q.len()]);
            if self.y_free {
                r[0] -= drag[0];
            }
            for k in 0..n {
                r[off + k] -= drag[k + 1];
            }
        }
        if self.p.seabed.is_some() {
            let bed = self.seabed_forces(&q, stage.bed);
            if self.y_free {
                r[0] -= bed[0];
            }
            for k in 0..n {
                r[off + k] -= bed[k + 1];
            }
        }
        if let Some([xa, da]) = stage.anchor {
            r[off + n] = x - xa;
            r[off + n + 1] = d - da;
        }
        let scaled = self.scaled(&r, lam);
        (r, scaled)
    }

    /// The seabed with its contact stiffness scaled by `scale` (a stage of
    /// the continuation), if there is one.
    fn bed_at(&self, scale: f64) -> Option<crate::physics::seabed::Seabed> {
        self.p.seabed.map(|bed| crate::physics::seabed::Seabed {
            stiffness: bed.stiffness * scale,
            ..bed
        })
    }

    /// The seabed's generalised forces on the cable at rest at `q` (zeros
    /// without one): its contact springs (friction and damping vanish at rest).
    fn seabed_forces(&self, q: &[f64], scale: f64) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        let Some(bed) = &self.bed_at(scale) else {
            return out;
        };
        let n = self.n();
        let (mut sn, mut cs) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for i in 1..=n {
            (sn[i], cs[i]) = q[i].sin_cos();
        }
        let chain = crate::physics::contact::PlanarChain::of(self.p);
        let rest = vec![0.0; q.len()];
        let mut buf = vec![0.0; 2 * n];
        chain.add_generalised_forces(bed, q, &rest, &sn, &cs, &mut buf, &mut out);
        out
    }

    /// The residual `r` in dimensionless form (module docs): moment rows by
    /// `F l_k`, the platform row by `F`, the constraints by `L`.
    fn scaled(&self, r: &[f64], lam: [f64; 2]) -> Vec<f64> {
        let (n, off) = (self.n(), self.off());
        let force = self.force_scale + lam[0].hypot(lam[1]);
        let length = self.p.length();
        r.iter()
            .enumerate()
            .map(|(i, v)| {
                if i < off {
                    v / force
                } else if i < off + n {
                    v / (force * self.coef.l[i - off])
                } else {
                    v / length
                }
            })
            .collect()
    }

    /// The residual's Jacobian `∂r/∂z`, dense.
    pub(super) fn jacobian(&self, z: &[f64], stage: Stage) -> DMatrix<f64> {
        let s = stage.springs;
        let (n, off) = (self.n(), self.off());
        let (q, lam) = self.unpack(z);
        let c = &self.coef;
        let m = self.size();
        let mut jac = DMatrix::zeros(m, m);
        for k in 0..n {
            let (sn, cs) = q[k + 1].sin_cos();
            let l = c.l[k];
            let row = off + k;
            let below = if k + 1 < n { c.spring[k + 1] } else { 0.0 };
            jac[(row, row)] =
                s * (c.spring[k] + below) + c.gravity_l[k] * cs + lam[0] * l * sn + lam[1] * l * cs;
            if k > 0 {
                jac[(row, row - 1)] = -s * c.spring[k];
            }
            if k + 1 < n {
                jac[(row, row + 1)] = -s * c.spring[k + 1];
            }
            if self.anchor.is_some() {
                jac[(row, off + n)] = -l * cs;
                jac[(row, off + n + 1)] = l * sn;
                jac[(off + n, row)] = l * cs;
                jac[(off + n + 1, row)] = -l * sn;
            }
        }
        if self.y_free {
            jac[(0, 0)] = c.k_m;
            if self.anchor.is_some() {
                jac[(0, off + n + 1)] = -1.0;
                jac[(off + n + 1, 0)] = 1.0;
            }
        }
        self.drag_jacobian(&q, stage.current, &mut jac);
        self.seabed_jacobian(&q, stage.bed, &mut jac);
        jac
    }

    /// Subtracts `∂Q_seabed/∂q`, exact on the side of the contact's kink
    /// each node is on ([`PlanarChain::force_jacobian`] at rest). Central
    /// differences averaged the two sides for a node within a step of the
    /// surface, so Newton only crept where nodes lift off as a line bends
    /// onto the bed (a free end laid on it: 40 iterations a step).
    ///
    /// [`PlanarChain::force_jacobian`]: crate::physics::contact::PlanarChain::force_jacobian
    fn seabed_jacobian(&self, q: &[f64], scale: f64, jac: &mut DMatrix<f64>) {
        let Some(bed) = self.bed_at(scale) else {
            return;
        };
        let (n, off) = (self.n(), self.off());
        let dof = n + 1;
        let dq = crate::analysis::linear::seabed_force_jacobian(self.p, &bed, q);
        let index = |i: usize| if i == 0 { 0 } else { off + i - 1 };
        for a in 1 - off..=n {
            for b in 1 - off..=n {
                jac[(index(a), index(b))] -= dq[a * dof + b];
            }
        }
    }

    /// Subtracts `∂T_drag/∂q` from the moment (and platform) rows, by central
    /// differences: O(n²) in all, and Newton needs no more than its accuracy
    /// (about 1e-10 relative) to converge on the exact residual.
    pub(super) fn drag_jacobian(&self, q: &[f64], t: f64, jac: &mut DMatrix<f64>) {
        let Some(flow) = self.flow(t) else {
            return;
        };
        let (n, off) = (self.n(), self.off());
        let mut q = q.to_vec();
        let rest = vec![0.0; q.len()];
        // Columns: y (if solved for), then θ_1..θ_n; rows alike.
        let columns = (1 - off..=n).map(|i| (i, if i == 0 { 0 } else { off + i - 1 }));
        for (i, col) in columns {
            let h = 1e-6 * (1.0 + q[i].abs());
            let q_i = q[i];
            q[i] = q_i + h;
            let plus = Self::rest_drag(&flow, &q, &rest);
            q[i] = q_i - h;
            let minus = Self::rest_drag(&flow, &q, &rest);
            q[i] = q_i;
            for (j, (a, b)) in plus.iter().zip(&minus).enumerate() {
                if j == 0 && !self.y_free {
                    continue;
                }
                let row = if j == 0 { 0 } else { off + j - 1 };
                jac[(row, col)] -= (a - b) / (2.0 * h);
            }
        }
    }
}
