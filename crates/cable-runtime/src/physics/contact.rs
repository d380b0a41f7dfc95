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

    /// Calls `each(j, p, v, area, tangent)` for nodes `j = 1..n` from the
    /// platform down: the node's position and velocity in the world frame,
    /// its contact area and its tangent (unnormalised, `e_j + e_{j+1}`).
    pub fn nodes(
        &self,
        q: &[f64],
        qd: &[f64],
        s: &[f64],
        c: &[f64],
        mut each: impl FnMut(usize, [f64; 3], [f64; 3], f64, [f64; 3]),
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
            each(j, [x, 0.0, z], [vx, 0.0, vz], area, [ts, 0.0, -tc]);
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
        self.nodes(q, qd, s, c, |j, p, v, area, tangent| {
            each(j, bed.contact(p, v, area, tangent));
        });
    }

    /// Adds the contact forces' generalised forces to `out` (`dof` long):
    /// `Q_0 += Σ F_D`, `Q_k += l_k n_k · Σ_{j≥k} F_j` with `n_k = (cos θ_k, −sin θ_k)`
    /// in `(x, D)`, by a suffix sum kept in `buf` (`2 n` values). Returns the
    /// power the contact takes out, summed from the same evaluations.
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
    ) -> f64 {
        let n = self.links.len();
        let mut power = 0.0;
        self.contacts(bed, q, qd, s, c, |j, contact| {
            buf[2 * (j - 1)] = contact.force[0];
            buf[2 * (j - 1) + 1] = -contact.force[2];
            power += contact.dissipated;
        });
        let (mut sx, mut sd) = (0.0, 0.0);
        for k in (1..=n).rev() {
            sx += buf[2 * (k - 1)];
            sd += buf[2 * (k - 1) + 1];
            out[k] += self.links[k - 1].length * (c[k] * sx - s[k] * sd);
        }
        out[0] += sd;
        power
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
    /// diagonal. O(n²) with two products per entry, allocating: once per
    /// attempt of the implicit method, not per evaluation.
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
        let pick = |m: [[f64; 3]; 3]| [m[0][0], m[0][2], m[2][0], m[2][2]];
        self.nodes(q, qd, &s, &c, |j, p, v, area, tangent| {
            let force = bed.contact(p, v, area, tangent).force;
            let ContactJacobian { position, velocity } = bed.contact_jacobian(p, v, area, tangent);
            jac[j] = (pick(position), pick(velocity), [force[0], force[2]]);
        });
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
        // u_b and w_b for every coordinate.
        let mut uw = vec![([0.0, -1.0], [0.0, 0.0]); dof];
        for (b, (u, w)) in uw.iter_mut().enumerate().skip(1) {
            let l = self.links[b - 1].length;
            *u = [l * c[b], l * s[b]];
            *w = [-l * qd[b] * s[b], l * qd[b] * c[b]];
        }
        // An entry's sums are those of the later of its two coordinates, so
        // each product with them is formed once per coordinate: below the
        // diagonal `u_aᵀ S̄_a` and `u_aᵀ D̄_a` (rows), above it `S̄_b u_b + D̄_b w_b`
        // and `D̄_b u_b` (columns); an entry is then a dot of two 2-vectors.
        let left =
            |m: &[f64; 4], a: [f64; 2]| [m[0] * a[0] + m[2] * a[1], m[1] * a[0] + m[3] * a[1]];
        let right =
            |m: &[f64; 4], b: [f64; 2]| [m[0] * b[0] + m[1] * b[1], m[2] * b[0] + m[3] * b[1]];
        let dot = |x: [f64; 2], y: [f64; 2]| x[0] * y[0] + x[1] * y[1];
        let columns: Vec<([f64; 2], [f64; 2])> = uw
            .iter()
            .enumerate()
            .map(|(b, &(ub, wb))| {
                let (sp, sv, _) = &jac[b.max(1)];
                let (su, dw, du) = (right(sp, ub), right(sv, wb), right(sv, ub));
                ([su[0] + dw[0], su[1] + dw[1]], du)
            })
            .collect();
        for a in 0..dof {
            let ua = uw[a].0;
            let (sp, sv, _) = &jac[a.max(1)];
            let (rs, rd) = (left(sp, ua), left(sv, ua));
            for (b, &(ub, wb)) in uw.iter().enumerate().take(a + 1) {
                dq[a * dof + b] = dot(rs, ub) + dot(rd, wb);
                dqd[a * dof + b] = dot(rd, ub);
            }
            for (b, &(cq, cqd)) in columns.iter().enumerate().skip(a + 1) {
                dq[a * dof + b] = dot(ua, cq);
                dqd[a * dof + b] = dot(ua, cqd);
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
/// `buf` holds `2 n` values. Returns the power the contact takes out (0
/// without a seabed), the same bits as [`planar_power`]'s.
pub fn add_seabed_forces(
    p: &CableParams,
    q: &[f64],
    qd: &[f64],
    s: &[f64],
    c: &[f64],
    buf: &mut [f64],
    out: &mut [f64],
) -> f64 {
    match &p.seabed {
        Some(bed) => PlanarChain::of(p).add_generalised_forces(bed, q, qd, s, c, buf, out),
        None => 0.0,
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

/// Every node's contact pressure before `max(0, ·)` (NaN above the bed),
/// node `j` at index `j − 1`: the kink functions of a run.
pub fn planar_pressures(p: &CableParams, q: &[f64], qd: &[f64], out: &mut [f64]) {
    let Some(bed) = &p.seabed else {
        return;
    };
    let n = p.links.len();
    let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    crate::kernel::trig::sin_cos_slice(&q[1..=n], &mut s[1..], &mut c[1..]);
    PlanarChain::of(p).nodes(q, qd, &s, &c, |j, pos, v, _, _| {
        out[j - 1] = bed.pressure(pos, v).unwrap_or(f64::NAN);
    });
}

/// The power the seabed takes out of the planar model at `(q, q̇)` (0
/// without one), with the caller's buffers for the angles' sines and
/// cosines (`n + 1` each): the dissipated work's integrand, at every
/// evaluation of a run's right-hand side.
pub fn planar_power(p: &CableParams, q: &[f64], qd: &[f64], s: &mut [f64], c: &mut [f64]) -> f64 {
    let Some(bed) = &p.seabed else {
        return 0.0;
    };
    crate::kernel::trig::sin_cos_slice(&q[1..], &mut s[1..], &mut c[1..]);
    energy_and_power(p, bed, q, qd, s, c).1
}

/// The planar model's contact energy and dissipated power at `(q, q̇)`
/// (zeros without a seabed). Allocates the angles' sines and cosines: for
/// frames and checks.
pub fn planar_energy_and_power(p: &CableParams, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let Some(bed) = &p.seabed else {
        return (0.0, 0.0);
    };
    let n = p.n();
    let (mut s, mut c) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 1..=n {
        (s[i], c[i]) = q[i].sin_cos();
    }
    energy_and_power(p, bed, q, qd, &s, &c)
}

/// The contact springs' energy and the power contact and friction take out,
/// summed over the nodes.
fn energy_and_power(
    p: &CableParams,
    bed: &Seabed,
    q: &[f64],
    qd: &[f64],
    s: &[f64],
    c: &[f64],
) -> (f64, f64) {
    let (mut energy, mut power) = (0.0, 0.0);
    PlanarChain::of(p).contacts(bed, q, qd, s, c, |_, contact| {
        energy += contact.energy;
        power += contact.dissipated;
    });
    (energy, power)
}
