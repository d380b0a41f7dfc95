//! The seabed's contact on a cable's nodes: their contact areas from the
//! links, the planar model's contact forces as generalised forces, its
//! contact energy and dissipated power (the contact law itself is
//! [`crate::physics::seabed`]).

use crate::model::params::{CableParams, Link};
use crate::physics::seabed::{Contact, ContactJacobian, Seabed};

/// The contact area of node `j` (1-based): `(d_j l_j + d_{j+1} l_{j+1})/2`,
/// the end node's `end_area` if given.
#[inline]
pub fn node_area(links: &[Link], j: usize, end_area: Option<f64>) -> f64 {
    let own = 0.5 * links[j - 1].diameter * links[j - 1].length;
    match links.get(j) {
        Some(next) => own + 0.5 * next.diameter * next.length,
        None => end_area.unwrap_or(own),
    }
}

/// Every node's contact area ([`node_area`]), node `j` at index `j − 1`.
pub fn node_areas(p: &CableParams) -> Vec<f64> {
    let end = p.seabed.and_then(|b| b.end_area);
    (1..=p.n()).map(|j| node_area(&p.links, j, end)).collect()
}

/// The planar model's contact: node `j`'s position, velocity and force in
/// the world frame (`y = 0`), from the angles' sines `s` and cosines `c`
/// (index `i` for `θ_i`), `q[0] = y` (positive down).
#[derive(Debug, Clone, Copy)]
pub struct PlanarChain<'a> {
    /// The links, `links[0]` link 1.
    pub links: &'a [Link],
    /// The end body's contact area, if not its half link's.
    pub end_area: Option<f64>,
}

impl<'a> PlanarChain<'a> {
    /// The chain of `p`.
    pub fn of(p: &'a CableParams) -> Self {
        PlanarChain {
            links: &p.links,
            end_area: p.seabed.and_then(|b| b.end_area),
        }
    }

    /// Calls `each(j, contact)` for nodes `j = 1..n` from the platform down.
    pub fn contacts(
        &self,
        bed: &Seabed,
        q: &[f64],
        qd: &[f64],
        s: &[f64],
        c: &[f64],
        mut each: impl FnMut(usize, Contact),
    ) {
        let n = self.links.len();
        let (mut x, mut z) = (0.0, -q[0]);
        let (mut vx, mut vz) = (0.0, -qd[0]);
        for j in 1..=n {
            let l = self.links[j - 1].length;
            x += l * s[j];
            z -= l * c[j];
            vx += l * c[j] * qd[j];
            vz += l * s[j] * qd[j];
            let (ts, tc) = if j < n {
                (s[j] + s[j + 1], c[j] + c[j + 1])
            } else {
                (s[j], c[j])
            };
            let area = node_area(self.links, j, self.end_area);
            let contact = bed.contact([x, 0.0, z], [vx, 0.0, vz], area, [ts, 0.0, -tc]);
            each(j, contact);
        }
    }

    /// Adds the contact forces' generalised forces to `out` (`dof` long):
    /// `Q_0 += Σ F_D`, `Q_k += l_k n_k · Σ_{j≥k} F_j` with `n_k = (cos θ_k, −sin θ_k)`
    /// in `(x, D)`, by a suffix sum kept in `buf` (`2 n` values).
    #[allow(clippy::too_many_arguments)]
    pub fn add_generalised_forces(
        &self,
        bed: &Seabed,
        q: &[f64],
        qd: &[f64],
        s: &[f64],
        c: &[f64],
        buf: &mut [f64],
        out: &mut [f64],
    ) {
        let n = self.links.len();
        self.contacts(bed, q, qd, s, c, |j, contact| {
            buf[2 * (j - 1)] = contact.force[0];
            buf[2 * (j - 1) + 1] = -contact.force[2];
        });
        let (mut sx, mut sd) = (0.0, 0.0);
        for k in (1..=n).rev() {
            sx += buf[2 * (k - 1)];
            sd += buf[2 * (k - 1) + 1];
            out[k] += self.links[k - 1].length * (c[k] * sx - s[k] * sd);
        }
        out[0] += sd;
    }
}

impl PlanarChain<'_> {
    /// `∂Q/∂q` and `∂Q/∂q̇` of the contact's generalised forces `Q` at
    /// `(q, q̇)`, `dof × dof` row-major each, for an implicit integrator's
    /// Newton matrix (the nodes' tangents held). Node `j` moves with
    /// `u_b = ∂P_j/∂q_b`, the same for every `j ≥ b`, so with the contact
    /// Jacobians summed from the end, `S̄_m = Σ_{j≥m} ∂F_j/∂p` and
    /// `D̄_m = Σ_{j≥m} ∂F_j/∂v`, an entry is `u_aᵀ (S̄_m u_b + D̄_m w_b)`
    /// (`m = max(a, b)`, `w_b = q̇_b ∂u_b/∂θ_b` from the velocity's
    /// dependence on the angles), plus `(∂u_a/∂θ_a)·Σ_{j≥a} F_j` on the
    /// diagonal. O(n²), allocating: once per factorisation, not per step.
    pub fn force_jacobian(
        &self,
        bed: &Seabed,
        q: &[f64],
        qd: &[f64],
        dq: &mut [f64],
        dqd: &mut [f64],
    ) {
        let n = self.links.len();
        let dof = n + 1;
        let (mut s, mut c) = (vec![0.0; dof], vec![0.0; dof]);
        for i in 1..dof {
            (s[i], c[i]) = q[i].sin_cos();
        }
        // Per node, in (x, z): ∂F/∂p, ∂F/∂v (2×2, [xx, xz, zx, zz]) and F.
        let mut jac = vec![([0.0; 4], [0.0; 4], [0.0; 2]); dof];
        let mut j = 0;
        self.contacts(bed, q, qd, &s, &c, |node, contact| {
            jac[node].2 = [contact.force[0], contact.force[2]];
            j = node;
        });
        debug_assert_eq!(j, n);
        let (mut x, mut z) = (0.0, -q[0]);
        let (mut vx, mut vz) = (0.0, -qd[0]);
        for j in 1..=n {
            let l = self.links[j - 1].length;
            x += l * s[j];
            z -= l * c[j];
            vx += l * c[j] * qd[j];
            vz += l * s[j] * qd[j];
            let (ts, tc) = if j < n {
                (s[j] + s[j + 1], c[j] + c[j + 1])
            } else {
                (s[j], c[j])
            };
            let area = node_area(self.links, j, self.end_area);
            let ContactJacobian { position, velocity } =
                bed.contact_jacobian([x, 0.0, z], [vx, 0.0, vz], area, [ts, 0.0, -tc]);
            let pick = |m: [[f64; 3]; 3]| [m[0][0], m[0][2], m[2][0], m[2][2]];
            (jac[j].0, jac[j].1) = (pick(position), pick(velocity));
        }
        // Suffix sums, in place: jac[m] becomes the sums over j ≥ m.
        for m in (1..n).rev() {
            let next = jac[m + 1];
            let here = &mut jac[m];
            for k in 0..4 {
                here.0[k] += next.0[k];
                here.1[k] += next.1[k];
            }
            here.2[0] += next.2[0];
            here.2[1] += next.2[1];
        }
        let u = |b: usize| -> [f64; 2] {
            if b == 0 {
                [0.0, -1.0]
            } else {
                let l = self.links[b - 1].length;
                [l * c[b], l * s[b]]
            }
        };
        let w = |b: usize| -> [f64; 2] {
            if b == 0 {
                [0.0, 0.0]
            } else {
                let l = self.links[b - 1].length * qd[b];
                [-l * s[b], l * c[b]]
            }
        };
        let form = |m: &[f64; 4], a: [f64; 2], b: [f64; 2]| {
            a[0] * (m[0] * b[0] + m[1] * b[1]) + a[1] * (m[2] * b[0] + m[3] * b[1])
        };
        for a in 0..dof {
            let ua = u(a);
            for b in 0..dof {
                let (sp, sv, _) = &jac[a.max(b).max(1)];
                let ub = u(b);
                dq[a * dof + b] = form(sp, ua, ub) + form(sv, ua, w(b));
                dqd[a * dof + b] = form(sv, ua, ub);
            }
            if a > 0 {
                let l = self.links[a - 1].length;
                let f = jac[a].2;
                dq[a * dof + a] += l * (-s[a] * f[0] + c[a] * f[1]);
            }
        }
    }
}

/// The seabed's generalised forces added to `out`, if `p` has a seabed (else
/// nothing): the step the O(n) recursion takes after the drag, shared by
/// `DynamicCable` and the generated `seabed = true` models (the same bits).
/// `buf` holds `2 n` values.
pub fn add_seabed_forces(
    p: &CableParams,
    q: &[f64],
    qd: &[f64],
    s: &[f64],
    c: &[f64],
    buf: &mut [f64],
    out: &mut [f64],
) {
    if let Some(bed) = &p.seabed {
        PlanarChain::of(p).add_generalised_forces(bed, q, qd, s, c, buf, out);
    }
}

/// Every node's penetration `δ_j` into the seabed (negative above it), node
/// `j` at index `j − 1`; nothing without a seabed. The switching functions
/// of a run: where one turns positive, the contact force starts.
pub fn planar_penetrations(p: &CableParams, q: &[f64], out: &mut [f64]) {
    let Some(bed) = &p.seabed else {
        return;
    };
    let (mut x, mut z) = (0.0, -q[0]);
    for (j, (link, d)) in p.links.iter().zip(out.iter_mut()).enumerate() {
        let (s, c) = q[j + 1].sin_cos();
        x += link.length * s;
        z -= link.length * c;
        *d = bed.penetration([x, 0.0, z]);
    }
}

/// The planar model's contact energy and dissipated power at `(q, q̇)`
/// (zeros without a seabed). Allocates the angles' sines and cosines: for
/// frames and checks, and for the dissipated work's integrand until it
/// shares the recursion's sweep.
pub fn planar_energy_and_power(p: &CableParams, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let Some(bed) = &p.seabed else {
        return (0.0, 0.0);
    };
    let n = p.n();
    let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 1..=n {
        (s[i], c[i]) = q[i].sin_cos();
    }
    let (mut energy, mut power) = (0.0, 0.0);
    PlanarChain::of(p).contacts(bed, q, qd, &s, &c, |_, contact| {
        energy += contact.energy;
        power += contact.dissipated;
    });
    (energy, power)
}
