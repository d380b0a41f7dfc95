//! The seabed's contact on a cable's nodes: their contact areas from the
//! links, the planar model's contact forces as generalised forces, its
//! contact energy and dissipated power (the contact law itself is
//! [`crate::physics::seabed`]).

use crate::model::params::{CableParams, Link};
use crate::physics::seabed::{Contact, Seabed};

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
