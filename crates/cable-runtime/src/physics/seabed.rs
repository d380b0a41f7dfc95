//! The seabed (docs/model3d.md, "Seabed"): a plane, penalty contact at the
//! nodes with MoorDyn's stiffness and damping per area, and regularised
//! Coulomb friction that may differ along and across the line. The forces
//! act at the nodes and enter both models by virtual work.

use crate::model::ParamError;
use crate::model::params::finite;
use crate::model::params::non_negative;
use crate::model::params::positive;

/// A plane seabed `h` below the hang-off's equilibrium, optionally sloped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seabed {
    /// `h`, m: the seabed's depth under the hang-off's equilibrium point.
    pub depth: f64,
    /// The gradient of the seabed's elevation, `(∂z/∂x, ∂z/∂y)`: `[0, 0]` is flat.
    pub slope: [f64; 2],
    /// `k_b`, Pa/m (MoorDyn's `kBot`): the normal force per area per metre of penetration.
    pub stiffness: f64,
    /// `c_b`, Pa s/m (MoorDyn's `cBot`).
    pub damping: f64,
    /// `μ` across the line (and along it unless `friction_axial` differs).
    pub friction: f64,
    /// `μ` along the line.
    pub friction_axial: f64,
    /// `v_ε`, m/s: below it the friction is linear in the sliding speed.
    pub friction_velocity: f64,
    /// The end body's contact area, m²; `None` for `d λ_n`, as a node's.
    pub end_area: Option<f64>,
}

impl Default for Seabed {
    /// 100 m down, flat, MoorDyn's default contact, no friction.
    fn default() -> Self {
        Seabed {
            depth: 100.0,
            slope: [0.0, 0.0],
            stiffness: 3e6,
            damping: 3e5,
            friction: 0.0,
            friction_axial: 0.0,
            friction_velocity: 0.01,
            end_area: None,
        }
    }
}

/// The line's tangent projected into the bed's plane (normal `nrm`) and
/// normalised; zero if the line stands normal to the bed.
#[inline]
fn in_plane(tangent: [f64; 3], nrm: [f64; 3]) -> [f64; 3] {
    let tn = tangent[0] * nrm[0] + tangent[1] * nrm[1] + tangent[2] * nrm[2];
    let t = [
        tangent[0] - tn * nrm[0],
        tangent[1] - tn * nrm[1],
        tangent[2] - tn * nrm[2],
    ];
    let tl = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    if tl > 1e-12 {
        [t[0] / tl, t[1] / tl, t[2] / tl]
    } else {
        [0.0; 3]
    }
}

/// What the contact does at one node: the force on it, the contact springs'
/// energy and the power contact and friction take out.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// World frame, N.
    pub force: [f64; 3],
    /// `½ k_b a δ²`, J.
    pub energy: f64,
    /// `−F·v − d(energy)/dt`, W (≥ 0).
    pub dissipated: f64,
}

impl Seabed {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        finite("seabed.depth", None, self.depth)?;
        finite("seabed.slope", None, self.slope[0])?;
        finite("seabed.slope", None, self.slope[1])?;
        // A bed without stiffness holds nothing up: the line sinks through it.
        positive("seabed.stiffness", None, self.stiffness)?;
        non_negative("seabed.damping", None, self.damping)?;
        non_negative("seabed.friction", None, self.friction)?;
        non_negative("seabed.friction_axial", None, self.friction_axial)?;
        positive("seabed.friction_velocity", None, self.friction_velocity)?;
        if let Some(a) = self.end_area {
            // Without area the end's node sinks through the bed.
            positive("end.contact_area", None, a)?;
        }
        Ok(())
    }

    /// The unit normal out of the bed (up) and `|(−g_x, −g_y, 1)|`. A flat
    /// bed's are exact without the square root and divisions, which a
    /// contact sweep would otherwise pay at every node of every evaluation.
    #[inline]
    fn normal(&self) -> ([f64; 3], f64) {
        let [gx, gy] = self.slope;
        if gx == 0.0 && gy == 0.0 {
            return ([-gx, -gy, 1.0], 1.0);
        }
        let len = (1.0 + gx * gx + gy * gy).sqrt();
        ([-gx / len, -gy / len, 1.0 / len], len)
    }

    /// `δ |(−g_x, −g_y, 1)|`: the penetration's sign without its division.
    #[inline]
    fn depth_below(&self, p: [f64; 3]) -> f64 {
        let [gx, gy] = self.slope;
        (-self.depth + gx * p[0] + gy * p[1]) - p[2]
    }

    /// The penetration `δ` of a point below the plane, measured normal to it
    /// (negative above).
    #[inline]
    pub fn penetration(&self, p: [f64; 3]) -> f64 {
        let (_, len) = self.normal();
        self.depth_below(p) / len
    }

    /// The contact pressure before `max(0, ·)`, `k_b δ + c_b δ̇`, of a node
    /// in the bed at `p` moving at `v`; `None` above it.
    #[inline]
    pub fn pressure(&self, p: [f64; 3], v: [f64; 3]) -> Option<f64> {
        let delta = self.penetration(p);
        (delta > 0.0).then(|| self.normal_pressure(delta, v).2)
    }

    /// The normal `n`, the velocity along it `v·n` and the pressure before
    /// `max(0, ·)`, `k_b δ − c_b v·n`, at penetration `δ`: the contact's
    /// law, its derivatives and its kink functions all start from these.
    #[inline]
    fn normal_pressure(&self, delta: f64, v: [f64; 3]) -> ([f64; 3], f64, f64) {
        let (nrm, _) = self.normal();
        let vn = v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2];
        (nrm, vn, self.stiffness * delta - self.damping * vn)
    }

    /// The seabed's elevation under `(x, y)`.
    pub fn elevation(&self, x: f64, y: f64) -> f64 {
        -self.depth + self.slope[0] * x + self.slope[1] * y
    }

    /// Contact at a node at `p` moving at `v`, with contact area `area` and
    /// line direction `tangent` (any length; zero for none): the normal force
    /// `max(0, k_b δ + c_b δ̇) a` along the normal, never pulling, and the
    /// friction `−μ N v_s / √(|v_s|² + v_ε²)` on the velocity in the bed's
    /// plane, with `μ_axial` along the tangent's projection and `μ` across it.
    ///
    /// The test for a node above the bed is inlined into the caller's sweep:
    /// most nodes of a line are off the bed, and a call that only returned
    /// nothing for them was most of the sweep's time.
    #[inline(always)]
    pub fn contact(&self, p: [f64; 3], v: [f64; 3], area: f64, tangent: [f64; 3]) -> Contact {
        if self.depth_below(p) <= 0.0 {
            return Contact::default();
        }
        self.contact_in_bed(p, v, area, tangent)
    }

    /// [`Seabed::contact`] for a node at or below the bed's plane.
    fn contact_in_bed(&self, p: [f64; 3], v: [f64; 3], area: f64, tangent: [f64; 3]) -> Contact {
        let delta = self.penetration(p);
        if delta <= 0.0 {
            return Contact::default();
        }
        let (nrm, vn, pressure) = self.normal_pressure(delta, v);
        let rate = -vn;
        let pressure = pressure.max(0.0);
        let normal_force = pressure * area;
        let spring = 0.5 * self.stiffness * area * delta * delta;
        // Normal part of the dissipation: (N − k δ a) δ̇.
        let mut dissipated = (normal_force - self.stiffness * delta * area) * rate;
        let mut force = [
            nrm[0] * normal_force,
            nrm[1] * normal_force,
            nrm[2] * normal_force,
        ];
        if normal_force > 0.0 && (self.friction > 0.0 || self.friction_axial > 0.0) {
            let vs = [v[0] - vn * nrm[0], v[1] - vn * nrm[1], v[2] - vn * nrm[2]];
            let t = in_plane(tangent, nrm);
            let along = vs[0] * t[0] + vs[1] * t[1] + vs[2] * t[2];
            let speed2 = vs[0] * vs[0] + vs[1] * vs[1] + vs[2] * vs[2];
            let scale =
                normal_force / (speed2 + self.friction_velocity * self.friction_velocity).sqrt();
            for k in 0..3 {
                let axial = along * t[k];
                let f = -scale * (self.friction_axial * axial + self.friction * (vs[k] - axial));
                force[k] += f;
                dissipated -= f * v[k];
            }
        }
        Contact {
            force,
            energy: spring,
            dissipated,
        }
    }
}

/// `∂F/∂p` and `∂F/∂v` of [`Seabed::contact`]'s force, row-major 3×3, with
/// the tangent held: what an implicit integrator's Newton matrix needs of
/// the contact, exact wherever the law is smooth (one-sided at its kinks, as
/// the contact set at `(p, v)` has it, and in contact on its boundary).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactJacobian {
    /// `∂F_i/∂p_j` at `[i][j]`.
    pub position: [[f64; 3]; 3],
    /// `∂F_i/∂v_j` at `[i][j]`.
    pub velocity: [[f64; 3]; 3],
}

impl Seabed {
    /// The derivatives of [`Seabed::contact`]'s force at `(p, v)`; zero off
    /// the bed or where the bed does not push.
    pub fn contact_jacobian(
        &self,
        p: [f64; 3],
        v: [f64; 3],
        area: f64,
        tangent: [f64; 3],
    ) -> ContactJacobian {
        let mut out = ContactJacobian::default();
        let delta = self.penetration(p);
        // On the bed's surface at rest, the side the node is about to take.
        if delta < 0.0 {
            return out;
        }
        let (nrm, vn, pressure) = self.normal_pressure(delta, v);
        if pressure < 0.0 {
            return out;
        }
        let normal_force = pressure * area;
        // N = (k_b δ − c_b v·n) a with ∂δ/∂p = −n: ∂N/∂p = −k_b a n, ∂N/∂v = −c_b a n.
        let (dn_dp, dn_dv) = (-self.stiffness * area, -self.damping * area);
        for i in 0..3 {
            for j in 0..3 {
                out.position[i][j] = nrm[i] * dn_dp * nrm[j];
                out.velocity[i][j] = nrm[i] * dn_dv * nrm[j];
            }
        }
        if self.friction <= 0.0 && self.friction_axial <= 0.0 {
            return out;
        }
        // F_f = −N K v / ρ, K = μ_a t tᵀ + μ (P − t tᵀ), P = I − n nᵀ, ρ = √(|P v|² + v_ε²).
        let t = in_plane(tangent, nrm);
        let mut k = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let proj = f64::from(u8::from(i == j)) - nrm[i] * nrm[j];
                k[i][j] = self.friction_axial * t[i] * t[j] + self.friction * (proj - t[i] * t[j]);
            }
        }
        let vs = [v[0] - vn * nrm[0], v[1] - vn * nrm[1], v[2] - vn * nrm[2]];
        let rho = (vs[0] * vs[0]
            + vs[1] * vs[1]
            + vs[2] * vs[2]
            + self.friction_velocity * self.friction_velocity)
            .sqrt();
        let kv = [0, 1, 2].map(|i| k[i][0] * v[0] + k[i][1] * v[1] + k[i][2] * v[2]);
        for i in 0..3 {
            for j in 0..3 {
                out.position[i][j] -= kv[i] / rho * dn_dp * nrm[j];
                out.velocity[i][j] -= kv[i] / rho * dn_dv * nrm[j]
                    + normal_force * (k[i][j] / rho - kv[i] * vs[j] / (rho * rho * rho));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bed() -> Seabed {
        Seabed {
            depth: 10.0,
            friction: 0.8,
            friction_axial: 0.5,
            ..Seabed::default()
        }
    }

    /// A node resting 1 mm into a flat bed: `N = k δ a`; sliding fast along
    /// the tangent, `μ_axial N`, across it `μ N` (3D), each against the motion.
    #[test]
    fn friction_is_coulomb_along_and_across() {
        let b = bed();
        let (p, a) = ([0.0, 0.0, -10.001], 0.05);
        let n = b.stiffness * 0.001 * a;
        let at_rest = b.contact(p, [0.0; 3], a, [1.0, 0.0, 0.0]);
        assert!((at_rest.force[2] - n).abs() <= 1e-9 * n, "{at_rest:?}");
        let fast = 1e3;
        let along = b.contact(p, [fast, 0.0, 0.0], a, [1.0, 0.0, 0.0]);
        let across = b.contact(p, [0.0, fast, 0.0], a, [1.0, 0.0, 0.0]);
        let reg = fast / (fast * fast + 1e-4f64).sqrt();
        assert!(
            (along.force[0] + 0.5 * n * reg).abs() <= 1e-12 * n,
            "{along:?}"
        );
        assert!(
            (across.force[1] + 0.8 * n * reg).abs() <= 1e-12 * n,
            "{across:?}"
        );
        assert_eq!((along.force[1], across.force[0]), (0.0, 0.0));
        // Both dissipate: −F·v > 0.
        assert!(along.dissipated > 0.0 && across.dissipated > 0.0);
    }

    /// Below `v_ε` the regularised law is linear in the sliding speed: the
    /// force at `v` and `v/2` differ by a factor 2 to within `(3/4)(v/v_ε)²`.
    #[test]
    fn below_the_smoothing_speed_friction_is_linear() {
        let b = bed();
        let (p, a) = ([0.0, 0.0, -10.001], 0.05);
        for v in [1e-6, 1e-5, 1e-4] {
            let f1 = b.contact(p, [v, 0.0, 0.0], a, [1.0, 0.0, 0.0]).force[0];
            let f2 = b.contact(p, [0.5 * v, 0.0, 0.0], a, [1.0, 0.0, 0.0]).force[0];
            let ratio = f1 / f2;
            let bound = (v / b.friction_velocity).powi(2) + 1e-12;
            assert!((ratio - 2.0).abs() <= bound, "v = {v}: {ratio}");
            // And its slope is μ_axial N / v_ε.
            let slope = -f1 / v;
            let want = 0.5 * b.stiffness * 0.001 * a / b.friction_velocity;
            assert!((slope / want - 1.0).abs() <= bound, "{slope} {want}");
        }
    }

    /// Above the bed nothing acts; the normal force never pulls, even when
    /// the node leaves the bed fast.
    #[test]
    fn the_bed_never_pulls() {
        let b = bed();
        let above = b.contact([0.0, 0.0, -9.0], [0.0, 0.0, -1.0], 0.05, [1.0, 0.0, 0.0]);
        assert_eq!(above, Contact::default());
        let leaving = b.contact(
            [0.0, 0.0, -10.0001],
            [0.0, 0.0, 50.0],
            0.05,
            [1.0, 0.0, 0.0],
        );
        assert_eq!(leaving.force, [0.0; 3]);
        assert!(leaving.dissipated >= 0.0);
    }

    /// A sloped bed pushes along its own normal, and penetration is measured
    /// along it.
    #[test]
    fn a_sloped_bed_pushes_along_its_normal() {
        let b = Seabed {
            slope: [0.1, -0.2],
            ..bed()
        };
        let p = [3.0, 4.0, b.elevation(3.0, 4.0) - 0.002];
        let len = (1.0f64 + 0.01 + 0.04).sqrt();
        assert!((b.penetration(p) - 0.002 / len).abs() < 1e-15);
        let f = b.contact(p, [0.0; 3], 0.05, [1.0, 0.0, 0.0]).force;
        let cross = [
            f[1] / len - (0.2 / len) * f[2],
            (-0.1 / len) * f[2] - f[0] / len,
        ];
        assert!(cross[0].abs() < 1e-9 && cross[1].abs() < 1e-9, "{f:?}");
    }

    /// The Jacobian against central differences of the force, on a sloped bed
    /// with unequal friction, sliding in and below the smoothing band.
    #[test]
    fn the_contact_jacobian_is_the_forces_derivative() {
        let b = Seabed {
            slope: [0.1, -0.2],
            ..bed()
        };
        let tangent = [0.8, 0.3, 0.1];
        for v in [[0.3, -0.2, -0.01], [0.004, 0.002, -0.001]] {
            let p = [3.0, 4.0, b.elevation(3.0, 4.0) - 0.002];
            let jac = b.contact_jacobian(p, v, 0.05, tangent);
            for j in 0..3 {
                for (which, h) in [(0, 1e-7), (1, 1e-7)] {
                    let (mut up, mut down) = ((p, v), (p, v));
                    if which == 0 {
                        up.0[j] += h;
                        down.0[j] -= h;
                    } else {
                        up.1[j] += h;
                        down.1[j] -= h;
                    }
                    let fu = b.contact(up.0, up.1, 0.05, tangent).force;
                    let fd = b.contact(down.0, down.1, 0.05, tangent).force;
                    for i in 0..3 {
                        let fd_ij = (fu[i] - fd[i]) / (2.0 * h);
                        let got = if which == 0 {
                            jac.position[i][j]
                        } else {
                            jac.velocity[i][j]
                        };
                        let scale = 1e-6 * (1.0 + fd_ij.abs().max(b.stiffness * 0.05));
                        assert!(
                            (got - fd_ij).abs() <= scale,
                            "{which} {i} {j}: {got} {fd_ij}"
                        );
                    }
                }
            }
        }
        let above = b.contact_jacobian([0.0, 0.0, -9.0], [0.0; 3], 0.05, tangent);
        assert_eq!(above, ContactJacobian::default());
    }

    #[test]
    fn bad_values_name_their_field() {
        let cases: [(Seabed, &str); 4] = [
            (
                Seabed {
                    stiffness: -1.0,
                    ..bed()
                },
                "seabed.stiffness",
            ),
            (
                Seabed {
                    slope: [f64::NAN, 0.0],
                    ..bed()
                },
                "seabed.slope",
            ),
            (
                Seabed {
                    friction: -0.1,
                    ..bed()
                },
                "seabed.friction",
            ),
            (
                Seabed {
                    friction_velocity: 0.0,
                    ..bed()
                },
                "seabed.friction_velocity",
            ),
        ];
        for (b, field) in cases {
            let e = b.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
