//! The energy of a state, in O(n): the conservative part of Eq. 9, whose
//! balance with the dissipated work is every run's check (docs/model.md).

use crate::model::params::CableParams;

/// Energies of a state, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// `½ q̇ᵀ I(q) q̇`.
    pub kinetic: f64,
    /// Springs, platform spring and wet gravity, zero at `q = 0` for gravity's part.
    pub potential: f64,
}

impl Energy {
    /// Kinetic plus potential.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

/// Kinetic and potential energy in O(n), from the link velocities:
/// `½ M ẏ² + Σ ½ m_i |v_Gi|² + ½ (m_i l_i²/12) θ̇_i² + ½ m_c |v_Pn|²`, plus the
/// added mass's `Σ ½ m^a_i (v_Gi·n_i)² + ½ (m^a_i l_i²/12) θ̇_i² + ½ m^a_c |v_Pn|²`, and
/// `½ k_m y² + Σ ½ k_i (θ_i − θ_{i−1})² + g Σ α^w_i l_i (1 − cos θ_i)`, whose
/// gradient is `K q + G` (zero gravity potential hanging straight down).
pub fn energy(p: &CableParams, q: &[f64], qd: &[f64]) -> Energy {
    sweep(p, q, qd, None)
}

/// [`energy`], and the nodes `P_0..P_n` in the user frame (as
/// [`node_positions`](crate::model::node_positions), the same bits) from the
/// same sines and cosines: a run's frame needs both.
pub fn energy_and_nodes(p: &CableParams, q: &[f64], qd: &[f64], nodes: &mut [[f64; 2]]) -> Energy {
    assert!(nodes.len() > p.n(), "need {} nodes", p.n() + 1);
    sweep(p, q, qd, Some(nodes))
}

fn sweep(p: &CableParams, q: &[f64], qd: &[f64], mut nodes: Option<&mut [[f64; 2]]>) -> Energy {
    let (mut x, mut z) = (0.0, -q[0]);
    if let Some(out) = nodes.as_deref_mut() {
        out[0] = [x, z];
    }
    let mut kinetic = 0.5 * p.platform.mass * qd[0] * qd[0];
    let mut potential = 0.5 * p.platform.stiffness * q[0] * q[0];
    let (mut vx, mut vd) = (0.0, qd[0]);
    let (mut theta_up, mut wet_below) = (0.0, p.terminal.wet_mass);
    let wet_links: f64 = p.links.iter().map(|l| l.wet_mass).sum();
    wet_below += wet_links;
    for (i, link) in p.links.iter().enumerate() {
        let (s, c) = q[i + 1].sin_cos();
        if let Some(out) = nodes.as_deref_mut() {
            x += link.length * s;
            z -= link.length * c;
            out[i + 1] = [x, z];
        }
        let w = qd[i + 1];
        let (dx, dd) = (link.length * c * w, -link.length * s * w);
        let (gx, gd) = (vx + 0.5 * dx, vd + 0.5 * dd);
        kinetic += 0.5 * link.mass * (gx * gx + gd * gd);
        kinetic += link.mass * link.length * link.length * w * w / 24.0;
        if link.added_mass != 0.0 {
            let vn = gx * c - gd * s;
            kinetic += 0.5 * link.added_mass * vn * vn;
            kinetic += link.added_mass * link.length * link.length * w * w / 24.0;
        }
        vx += dx;
        vd += dd;
        let rel = q[i + 1] - theta_up;
        potential += 0.5 * link.stiffness * rel * rel;
        theta_up = q[i + 1];
        // α^w_i = w_i/2 + (wet mass below link i).
        wet_below -= link.wet_mass;
        let alpha_wet = 0.5 * link.wet_mass + wet_below;
        potential += p.gravity * alpha_wet * link.length * (1.0 - c);
    }
    kinetic += 0.5 * (p.terminal.mass + p.terminal.added_mass) * (vx * vx + vd * vd);
    if p.seabed.is_some() {
        // The contact springs' elastic energy is potential.
        potential += crate::physics::contact::planar_energy_and_power(p, q, qd).0;
    }
    Energy { kinetic, potential }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{End, node_positions};

    /// One sweep gives the bits of the two separate ones.
    #[test]
    fn energy_and_nodes_are_the_separate_results() {
        for end in [End::Free, End::Fixed] {
            let p = CableParams::paper(7, end);
            let q: Vec<f64> = (0..8).map(|i| 0.3 * i as f64 - 0.9).collect();
            let qd: Vec<f64> = (0..8).map(|i| 0.11 * i as f64 - 0.2).collect();
            let mut nodes = vec![[0.0; 2]; 8];
            let mut want = vec![[0.0; 2]; 8];
            let e = energy_and_nodes(&p, &q, &qd, &mut nodes);
            node_positions(&p, &q, &mut want);
            assert_eq!(e, energy(&p, &q, &qd));
            assert_eq!(nodes, want);
        }
    }
}
