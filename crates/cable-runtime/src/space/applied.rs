//! The applied forces of docs/model3d.md, link by link from the platform down:
//! wet gravity, joint springs and Rayleigh dampers, the paper's drag couple,
//! Morison drag in the current, and the added mass's velocity terms.

use super::coefficients::Coefficients3;
use super::vec3::{
    V3, add, angle_over_sine, at, axpy, cross, dot, near_unit, norm, put, scale, sub,
};

/// What the sweep leaves per link `i` (1-based), in flat arrays of 3-vectors:
/// the unit direction `e_i`, its rate `ė_i` (normal to `e_i`), the force at the
/// centre `G_i` and the couple on the link; and the end body's force.
#[derive(Debug)]
pub struct Applied<'a> {
    /// `e_i`, normalised.
    pub e: &'a mut [f64],
    /// `ė_i`, normal to `e_i`.
    pub u: &'a mut [f64],
    /// The force at the centre `G_i`.
    pub force: &'a mut [f64],
    /// The couple on link `i`.
    pub couple: &'a mut [f64],
    /// Per joint, `|e_{i−1} × e_i|²` then `β_i / sin β_i` (first `n`), and
    /// `e_{i−1}·e_i` (next `n`): the bending angles, computed for every joint
    /// in one loop that the compiler vectorises; then `|ė_i|² ` and `|ω_i|`
    /// (last `n`).
    pub bend: &'a mut [f64],
}

/// Fills `out` from the state `(q, q̇)` (layout of [`super::SpatialCable`])
/// and returns the end body's applied force. The directions are normalised
/// ([`near_unit`]: the integrator keeps them within its tolerance of unit
/// length) and their rates projected normal to them first, so that the
/// equations see a point of the state space whatever the round-off.
#[inline(always)]
pub fn sweep(k: &Coefficients3, q: &[f64], qd: &[f64], out: &mut Applied<'_>) -> V3 {
    let n = k.n;
    // The directions and rates, and each joint's bend.
    let mut e_up: V3 = [0.0, 0.0, -1.0];
    let (sines, rest) = out.bend.split_at_mut(n);
    let (cosines, rates) = rest.split_at_mut(n);
    for j in 0..n {
        let e = near_unit(at(q, j + 1));
        let ud = at(qd, j + 1);
        let u = axpy(ud, -dot(ud, e), e);
        put(out.e, j, e);
        put(out.u, j, u);
        let axis = cross(e_up, e);
        sines[j] = dot(axis, axis);
        cosines[j] = dot(e_up, e);
        rates[j] = dot(u, u);
        e_up = e;
    }
    // β/sin β of every joint at once (a square root, a division and a
    // polynomial each, without branches), and |ω| = |ė|.
    for ((s2, c), w) in sines.iter_mut().zip(cosines.iter()).zip(rates.iter_mut()) {
        *s2 = angle_over_sine(s2.sqrt(), *c);
        *w = w.sqrt();
    }
    let mut p = at(q, 0);
    let mut v = at(qd, 0);
    let mut e_up: V3 = [0.0, 0.0, -1.0];
    let mut w_up: V3 = [0.0; 3];
    let mut end_contact: V3 = [0.0; 3];
    for j in 0..n {
        let (e, u) = (at(out.e, j), at(out.u, j));
        let l = k.l[j];
        let omega = cross(e, u);
        let mut force: V3 = [0.0, 0.0, -k.weight[j]];
        // The paper's drag couple, −γ (l²/4) |ω| ω.
        let mut couple = if k.paper[j] != 0.0 {
            scale(-k.paper[j] * rates[j], omega)
        } else {
            [0.0; 3]
        };
        // Joint j + 1 bends e_j towards e_{j+1} by β; its spring's couple on
        // link j + 1 is −k β (e_j × e_{j+1})/sin β, its damper's −c (ω_{j+1} − ω_j).
        let axis = cross(e_up, e);
        let joint = add(
            scale(-k.spring[j] * sines[j], axis),
            scale(-k.damper[j], sub(omega, w_up)),
        );
        couple = add(couple, joint);
        if j > 0 {
            let up = sub(at(out.couple, j - 1), joint);
            put(out.couple, j - 1, up);
        }
        let vg = axpy(v, 0.5 * l, u);
        let zg = p[2] + 0.5 * l * e[2];
        if k.normal_drag[j] != 0.0 || k.tangential_drag[j] != 0.0 {
            let w = sub(vg, k.current_at(zg));
            let wt = scale(dot(w, e), e);
            let wn = sub(w, wt);
            force = axpy(force, -k.normal_drag[j] * norm(wn), wn);
            force = axpy(force, -k.tangential_drag[j] * norm(wt), wt);
        }
        if k.added[j] != 0.0 {
            // From ½ m^a |v_G − (e·v_G) e|²: the force m^a [(ė·v_G) e + (e·v_G) ė]
            // at G and the Munk couple −m^a (e·v_G) e × v_G.
            let s = dot(e, vg);
            force = add(force, scale(k.added[j], axpy(scale(dot(u, vg), e), s, u)));
            couple = axpy(couple, -k.added[j] * s, cross(e, vg));
        }
        p = axpy(p, l, e);
        v = axpy(v, l, u);
        if let Some(bed) = &k.seabed {
            // The seabed at node P_{j+1}, the link's lower end: at the end
            // body for the last, else a force at the centre and its couple.
            let tangent = if j + 1 < n {
                add(e, at(out.e, j + 1))
            } else {
                e
            };
            let f = bed.contact(p, v, k.node_area[j], tangent).force;
            if j + 1 < n {
                force = add(force, f);
                couple = axpy(couple, 0.5 * l, cross(e, f));
            } else {
                end_contact = f;
            }
        }
        put(out.force, j, force);
        put(out.couple, j, couple);
        e_up = e;
        w_up = omega;
    }
    let mut end: V3 = add([0.0, 0.0, -k.end_weight], end_contact);
    if k.end_drag != 0.0 {
        let w = sub(v, k.current_at(p[2]));
        end = axpy(end, -k.end_drag * norm(w), w);
    }
    end
}
