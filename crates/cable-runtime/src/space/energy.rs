//! Energies, power and node positions of a spatial state, in O(n).

use super::coefficients::Coefficients3;
use super::vec3::{V3, angle_over_sine, at, axpy, cross, dot, near_unit, norm, scale, sub};
use crate::model::params::{CableParams, Motion};
use crate::physics::energy::Energy;

/// Nodes `P_0..P_n`, from the normalised directions.
pub fn node_positions(p: &CableParams, q: &[f64], out: &mut [[f64; 3]]) {
    let n = p.n();
    assert!(
        q.len() >= 3 * (n + 1) && out.len() > n,
        "need {} nodes",
        n + 1
    );
    let mut pos = at(q, 0);
    out[0] = pos;
    for (i, link) in p.links.iter().enumerate() {
        let raw = at(q, i + 1);
        pos = axpy(pos, link.length / norm(raw), raw);
        out[i + 1] = pos;
    }
}

/// `(e_i, ė_i)` as the equations see them: normalised ([`near_unit`]), the
/// rate projected.
fn direction(q: &[f64], qd: &[f64], i: usize) -> (V3, V3) {
    let e = near_unit(at(q, i));
    let ud = at(qd, i);
    (e, axpy(ud, -dot(ud, e), e))
}

/// Kinetic energy (links, added mass, end body, heaving platform) and
/// potential energy (platform spring, bending springs `½ k β²`, wet gravity
/// relative to the hang-off, so that `G_0 = 0`, and zero hanging straight
/// down, as the planar model's).
pub fn energy(p: &CableParams, q: &[f64], qd: &[f64]) -> Energy {
    let mut kinetic = 0.0;
    let mut potential = 0.0;
    if !matches!(p.platform.motion, Motion::Path(_)) {
        let (y, yd) = (-q[2], -qd[2]);
        kinetic += 0.5 * p.platform.mass * yd * yd;
        potential += 0.5 * p.platform.stiffness * y * y;
    }
    let (mut dz, mut depth, mut v) = (0.0, 0.0, at(qd, 0));
    let mut e_up: V3 = [0.0, 0.0, -1.0];
    for (j, link) in p.links.iter().enumerate() {
        let (e, u) = direction(q, qd, j + 1);
        let l = link.length;
        let vg = axpy(v, 0.5 * l, u);
        let rot = l * l * dot(u, u) / 24.0;
        kinetic += 0.5 * link.mass * dot(vg, vg) + link.mass * rot;
        if link.added_mass != 0.0 {
            let vn = axpy(vg, -dot(vg, e), e);
            kinetic += 0.5 * link.added_mass * dot(vn, vn) + link.added_mass * rot;
        }
        let axis = cross(e_up, e);
        let beta = angle_over_sine(norm(axis), dot(e_up, e)) * norm(axis);
        potential += 0.5 * link.stiffness * beta * beta;
        // Measured from the cable hanging straight down (z_G = −depth), as in
        // the plane: `g w (z_G + depth_G)`.
        potential += p.gravity * link.wet_mass * ((dz + 0.5 * l * e[2]) + (depth + 0.5 * l));
        dz += l * e[2];
        depth += l;
        v = axpy(v, l, u);
        e_up = e;
    }
    kinetic += 0.5 * (p.terminal.mass + p.terminal.added_mass) * dot(v, v);
    potential += p.gravity * p.terminal.wet_mass * (dz + depth);
    // The contact springs' elastic energy is potential.
    potential += seabed_sweep(p, q, qd).0;
    Energy { kinetic, potential }
}

/// Walks the nodes `P_1..P_n` from the hang-off, calling `each(j, P, Ṗ,
/// tangent)` for node `j + 1`: its position and velocity from the
/// directions as the equations see them, and its tangent `e_j + e_{j+1}`
/// (`e_n` alone at the end). Without `qd`, velocities are zero.
fn each_node(
    p: &CableParams,
    q: &[f64],
    qd: Option<&[f64]>,
    mut each: impl FnMut(usize, V3, V3, V3),
) {
    let zero = [0.0; 3];
    let dir = |i: usize| match qd {
        Some(qd) => direction(q, qd, i),
        None => (near_unit(at(q, i)), zero),
    };
    let n = p.n();
    let (mut pos, mut v) = (at(q, 0), qd.map_or(zero, |qd| at(qd, 0)));
    let mut here = dir(1);
    for (j, link) in p.links.iter().enumerate() {
        let (e, u) = here;
        pos = axpy(pos, link.length, e);
        v = axpy(v, link.length, u);
        let tangent = if j + 1 < n {
            here = dir(j + 2);
            super::vec3::add(e, here.0)
        } else {
            e
        };
        each(j, pos, v, tangent);
    }
}

/// Every node's penetration `δ_j` into the seabed (negative above), node `j`
/// at index `j − 1`, and with `qd` given its contact pressure before
/// `max(0, ·)`, `k_b δ + c_b δ̇` (NaN above the bed), into `pressure`: the
/// switching and kink functions of a 3D run. Nothing without a seabed.
pub fn node_contact(
    p: &CableParams,
    q: &[f64],
    qd: Option<&[f64]>,
    penetration: &mut [f64],
    pressure: &mut [f64],
) {
    let Some(bed) = &p.seabed else {
        return;
    };
    each_node(p, q, qd, |j, pos, v, _| {
        if let Some(d) = penetration.get_mut(j) {
            *d = bed.penetration(pos);
        }
        if let Some(s) = pressure.get_mut(j) {
            *s = bed.pressure(pos, v).unwrap_or(f64::NAN);
        }
    });
}

/// The seabed's contact energy and the power contact and friction take out,
/// summed over the nodes (zeros without a seabed).
fn seabed_sweep(p: &CableParams, q: &[f64], qd: &[f64]) -> (f64, f64) {
    let Some(bed) = &p.seabed else {
        return (0.0, 0.0);
    };
    let end_area = bed.end_area;
    let (mut energy, mut power) = (0.0, 0.0);
    each_node(p, q, Some(qd), |j, pos, v, tangent| {
        let area = crate::physics::contact::node_area(&p.links, j + 1, end_area);
        let c = bed.contact(pos, v, area, tangent);
        energy += c.energy;
        power += c.dissipated;
    });
    (energy, power)
}

/// The power the dampers, the drag and the seabed's contact take out, less
/// what the platform's forcing puts in: `Σ c_i |ω_i − ω_{i−1}|² + c_m ẏ² +
/// Σ γ_i (l_i²/4) |ω_i|³ − Σ F_drag·v − F_wave ẏ` and the contact's
/// damping and friction, the integrand of the `dissipated` column.
pub fn dissipated_power(k: &Coefficients3, p: &CableParams, t: f64, q: &[f64], qd: &[f64]) -> f64 {
    power_apart_from_contact(k, p, t, q, qd) + seabed_sweep(p, q, qd).1
}

/// [`dissipated_power`] less the seabed's contact, for a model whose
/// accelerations' sweep gives that share ([`SpatialCable::accelerations_and_dissipated_power`](super::SpatialCable::accelerations_and_dissipated_power)).
pub fn power_apart_from_contact(
    k: &Coefficients3,
    p: &CableParams,
    t: f64,
    q: &[f64],
    qd: &[f64],
) -> f64 {
    let mut power = 0.0;
    let mut v = at(qd, 0);
    let mut z = q[2];
    if matches!(p.platform.motion, Motion::Heave) {
        let yd = -qd[2];
        power += p.platform.damping * yd * yd - p.platform.forcing.force(t) * yd;
    }
    let mut w_up: V3 = [0.0; 3];
    for j in 0..k.n {
        let (e, u) = direction(q, qd, j + 1);
        let l = k.l[j];
        let omega = cross(e, u);
        let rel = sub(omega, w_up);
        power += k.damper[j] * dot(rel, rel) + k.paper[j] * norm(omega).powi(3);
        let vg = axpy(v, 0.5 * l, u);
        if k.normal_drag[j] != 0.0 || k.tangential_drag[j] != 0.0 {
            let w = sub(vg, k.current_at(z + 0.5 * l * e[2]));
            let wt = scale(dot(w, e), e);
            let wn = sub(w, wt);
            let f = axpy(
                scale(-k.normal_drag[j] * norm(wn), wn),
                -k.tangential_drag[j] * norm(wt),
                wt,
            );
            power -= dot(f, vg);
        }
        z += l * e[2];
        v = axpy(v, l, u);
        w_up = omega;
    }
    if k.end_drag != 0.0 {
        let w = sub(v, k.current_at(z));
        power += k.end_drag * norm(w) * dot(w, v);
    }
    power
}
