//! The applied forces of docs/model3d.md, link by link from the platform down:
//! wet gravity, joint springs and Rayleigh dampers, the paper's drag couple,
//! Morison drag in the current, and the added mass's velocity terms.
//!
//! The per-link arrays are stored by component (`[x_1..x_n, y_1..y_n,
//! z_1..z_n]`), so that the loops without a recurrence (the directions, the
//! joints' bends and couples) are vectorised across links by the compiler;
//! only the drag, added mass and seabed, which need each node's position and
//! velocity, run link by link.

use super::coefficients::Coefficients3;
use super::vec3::{V3, add, angle_over_sine, at, axpy, cross, dot, near_unit, norm, scale, sub};

/// Three components of `n` 3-vectors.
type Parts<'s> = (&'s mut [f64], &'s mut [f64], &'s mut [f64]);

/// A 3n array stored by component, split into its three parts.
#[inline(always)]
fn parts(s: &mut [f64], n: usize) -> Parts<'_> {
    let (x, rest) = s[..3 * n].split_at_mut(n);
    let (y, z) = rest.split_at_mut(n);
    (x, y, z)
}

/// Vector `j` of a 3n array stored by component.
#[inline(always)]
pub fn get(s: &[f64], n: usize, j: usize) -> V3 {
    [s[j], s[n + j], s[2 * n + j]]
}

/// Stores vector `j` of a 3n array stored by component.
#[inline(always)]
pub fn set(s: &mut [f64], n: usize, j: usize, v: V3) {
    s[j] = v[0];
    s[n + j] = v[1];
    s[2 * n + j] = v[2];
}

#[inline(always)]
fn set_parts(p: &mut Parts<'_>, j: usize, v: V3) {
    p.0[j] = v[0];
    p.1[j] = v[1];
    p.2[j] = v[2];
}

/// What the sweep leaves per link `i` (1-based, at index `i − 1`), in 3n
/// arrays stored by component ([`get`]): the unit direction `e_i`, its rate
/// `ė_i` (normal to `e_i`), the force at the centre `G_i` and the couple on
/// the link; and the end body's force.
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
    /// `|ė_i|²` (first `n`, kept for the recursion), then the couple of
    /// joint `i` on link `i` (next `3n`, by component).
    pub bend: &'a mut [f64],
    /// The power the seabed's contact takes out at the nodes (its damping
    /// and friction), from the same contacts as the forces: the
    /// `dissipated` column's share that would otherwise take a sweep of its own.
    pub contact_power: f64,
}

/// The joints' and the paper drag's coefficients, as slices of exactly `n`.
struct Joints<'a> {
    spring: &'a [f64],
    damper: &'a [f64],
    paper: &'a [f64],
}

/// Joint `j + 1` (between `e_up` and `e`): its spring's couple on link
/// `j + 1`, `−k β (e_j × e_{j+1})/sin β`, and its damper's,
/// `−c (ω_{j+1} − ω_j)`; and the paper's drag couple `−γ (l²/4) |ω| ω`.
#[inline(always)]
fn joint(k: &Joints<'_>, j: usize, e_up: V3, w_up: V3, e: V3, u: V3, w2: f64) -> (V3, V3) {
    let axis = cross(e_up, e);
    let ratio = angle_over_sine(dot(axis, axis).sqrt(), dot(e_up, e));
    let omega = cross(e, u);
    let joint = axpy(
        scale(-k.spring[j] * ratio, axis),
        -k.damper[j],
        sub(omega, w_up),
    );
    let paper = if k.paper[j] != 0.0 {
        -k.paper[j] * w2.sqrt()
    } else {
        0.0
    };
    (axpy(joint, paper, omega), joint)
}

/// Fills `out` from the state `(q, q̇)` (layout of [`super::SpatialCable`])
/// and returns the end body's applied force. The directions are normalised
/// ([`near_unit`]: the integrator keeps them within its tolerance of unit
/// length) and their rates projected normal to them first, so that the
/// equations see a point of the state space whatever the round-off.
// Index loops: the compiler vectorises them across links, and did not the
// same loops over `iter().enumerate()` (40 % slower at n = 80).
#[allow(clippy::needless_range_loop)]
#[inline(always)]
pub fn sweep(k: &Coefficients3, n: usize, q: &[f64], qd: &[f64], out: &mut Applied<'_>) -> V3 {
    let (rates, joints) = out.bend[..4 * n].split_at_mut(n);
    let kj = Joints {
        spring: &k.spring[..n],
        damper: &k.damper[..n],
        paper: &k.paper[..n],
    };
    // The directions and rates.
    {
        let (q, qd) = (&q[3..3 * (n + 1)], &qd[3..3 * (n + 1)]);
        let (mut e, mut u) = (parts(out.e, n), parts(out.u, n));
        for j in 0..n {
            let e_j = near_unit(at(q, j));
            let ud = at(qd, j);
            let u_j = axpy(ud, -dot(ud, e_j), e_j);
            set_parts(&mut e, j, e_j);
            set_parts(&mut u, j, u_j);
            rates[j] = dot(u_j, u_j);
        }
    }
    // Every joint's couples and the paper's drag, a square root, a division
    // and a polynomial each, without branches; then each link's couple, its
    // own joint's less the one below.
    let (e, u) = (&*out.e, &*out.u);
    {
        let mut own = parts(out.couple, n);
        let mut jt = parts(joints, n);
        let (c, jc) = joint(
            &kj,
            0,
            [0.0, 0.0, -1.0],
            [0.0; 3],
            get(e, n, 0),
            get(u, n, 0),
            rates[0],
        );
        set_parts(&mut own, 0, c);
        set_parts(&mut jt, 0, jc);
        for j in 1..n {
            let (e_up, e_j) = (get(e, n, j - 1), get(e, n, j));
            let w_up = cross(e_up, get(u, n, j - 1));
            let (c, jc) = joint(&kj, j, e_up, w_up, e_j, get(u, n, j), rates[j]);
            set_parts(&mut own, j, c);
            set_parts(&mut jt, j, jc);
        }
        for j in 0..n - 1 {
            let below = [jt.0[j + 1], jt.1[j + 1], jt.2[j + 1]];
            let c = sub([own.0[j], own.1[j], own.2[j]], below);
            set_parts(&mut own, j, c);
        }
    }
    {
        let (fx, rest) = out.force[..3 * n].split_at_mut(n);
        let (fy, fz) = rest.split_at_mut(n);
        fx.fill(0.0);
        fy.fill(0.0);
        for (f, w) in fz.iter_mut().zip(&k.weight[..n]) {
            *f = -w;
        }
    }
    let mut end: V3 = [0.0, 0.0, -k.end_weight];
    if k.moving_terms {
        (end, out.contact_power) = moving(k, n, q, qd, (out.e, out.u, out.force, out.couple), end);
    } else {
        out.contact_power = 0.0;
    }
    end
}

/// The terms that need each centre's position and velocity: Morison drag,
/// the added mass's velocity terms and the seabed, link by link from the
/// platform down; returns the end body's force with its drag and contact.
/// Not inlined, and given the arrays rather than [`Applied`], so that the
/// caller's arrays stay in registers.
fn moving(
    k: &Coefficients3,
    n: usize,
    q: &[f64],
    qd: &[f64],
    (e_all, u_all, force_all, couple_all): (&[f64], &[f64], &mut [f64], &mut [f64]),
    end: V3,
) -> (V3, f64) {
    let mut p = at(q, 0);
    let mut v = at(qd, 0);
    let mut end_contact: V3 = [0.0; 3];
    let mut contact_power = 0.0;
    for j in 0..n {
        let (e, u) = (get(e_all, n, j), get(u_all, n, j));
        let l = k.l[j];
        let mut force = get(force_all, n, j);
        let mut couple = get(couple_all, n, j);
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
                add(e, get(e_all, n, j + 1))
            } else {
                e
            };
            let c = bed.contact(p, v, k.node_area[j], tangent);
            contact_power += c.dissipated;
            let f = c.force;
            if j + 1 < n {
                force = add(force, f);
                couple = axpy(couple, 0.5 * l, cross(e, f));
            } else {
                end_contact = f;
            }
        }
        set(force_all, n, j, force);
        set(couple_all, n, j, couple);
    }
    let mut end = add(end, end_contact);
    if k.end_drag != 0.0 {
        let w = sub(v, k.current_at(p[2]));
        end = axpy(end, -k.end_drag * norm(w), w);
    }
    (end, contact_power)
}
