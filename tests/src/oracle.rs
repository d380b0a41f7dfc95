//! An independent oracle: the Lagrangian written straight from the kinematics
//! (positions of the link centres and the terminal mass, docs/model.md's energies),
//! differentiated automatically with hyper-dual numbers. Nothing here shares code
//! or formulas with the generator or `DynamicCable`.

use cable_runtime::{CableParams, DragLaw};
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual64, DualNum, HyperDual64};

/// Kinetic energy: platform, each link's centre of mass and rotation, terminal mass.
fn kinetic<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, q: &[D], qd: &[D]) -> D {
    let half = D::from(0.5);
    let mut t = half * qd[0] * qd[0] * p.platform.mass;
    // Velocity of the upper node of the current link, (x, D).
    let (mut vx, mut vd) = (D::from(0.0), qd[0]);
    for (i, link) in p.links.iter().enumerate() {
        let (s, c) = q[i + 1].sin_cos();
        let w = qd[i + 1];
        // d/dt of (l sin θ, l cos θ) = (l cos θ θ̇, −l sin θ θ̇).
        let (dx, dd) = (c * w * link.length, -s * w * link.length);
        let (gx, gd) = (vx + dx * 0.5, vd + dd * 0.5);
        t += half * (gx * gx + gd * gd) * link.mass;
        t += half * w * w * (link.mass * link.length * link.length / 12.0);
        // Added mass: the water moving with the link normal to it, along the
        // whole length (strip theory): its centre's normal speed and rotation.
        let vn = gx * c - gd * s;
        t += half * vn * vn * link.added_mass;
        t += half * w * w * (link.added_mass * link.length * link.length / 12.0);
        vx += dx;
        vd += dd;
    }
    t + half * (vx * vx + vd * vd) * (p.terminal.mass + p.terminal.added_mass)
}

/// Positions `(x, D)` of every link centre and of the end node.
fn centres<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, q: &[D]) -> Vec<(D, D)> {
    let (mut x, mut d) = (D::from(0.0), q[0]);
    let mut out = Vec::with_capacity(p.n() + 1);
    for (i, link) in p.links.iter().enumerate() {
        let (s, c) = q[i + 1].sin_cos();
        out.push((x + s * (0.5 * link.length), d + c * (0.5 * link.length)));
        x += s * link.length;
        d += c * link.length;
    }
    out.push((x, d));
    out
}

/// The physical drag forces of the Morison law, each at its point: from the
/// positions' Jacobian (hyper-duals are not needed: one derivative), the
/// velocities relative to the current, and each link's direction.
/// Returns `(forces, velocities, jacobian)`, the Jacobian as `[point][k] = ∂r/∂q_k`.
#[allow(clippy::type_complexity)]
pub fn morison_forces(
    p: &CableParams,
    q: &[f64],
    qd: &[f64],
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<Vec<[f64; 2]>>) {
    let DragLaw::Morison { normal, tangential } = p.hydro.drag else {
        panic!("morison_forces needs Morison drag");
    };
    let d = q.len();
    let points = p.n() + 1;
    // Column k: every point's ∂r/∂q_k, from one dual seed.
    let columns: Vec<Vec<[f64; 2]>> = (0..d)
        .map(|k| {
            let dq: Vec<Dual64> = q
                .iter()
                .enumerate()
                .map(|(j, &v)| {
                    let mut x = Dual64::from_re(v);
                    if j == k {
                        x.eps = 1.0;
                    }
                    x
                })
                .collect();
            centres(p, &dq)
                .into_iter()
                .map(|(x, dd)| [x.eps, dd.eps])
                .collect()
        })
        .collect();
    let jac: Vec<Vec<[f64; 2]>> = (0..points)
        .map(|i| columns.iter().map(|col| col[i]).collect())
        .collect();
    let pos = centres(p, q);
    let rho = p.hydro.water_density;
    let mut forces = Vec::with_capacity(points);
    let mut vels = Vec::with_capacity(points);
    for i in 0..points {
        let v = (0..d).fold([0.0, 0.0], |a, k| {
            [a[0] + jac[i][k][0] * qd[k], a[1] + jac[i][k][1] * qd[k]]
        });
        let u = p.hydro.current.surface + p.hydro.current.shear * pos[i].1;
        let w = [v[0] - u, v[1]];
        let f = if i < p.n() {
            let link = &p.links[i];
            let e = [q[i + 1].sin(), q[i + 1].cos()];
            let wt = w[0] * e[0] + w[1] * e[1];
            let wn = [w[0] - wt * e[0], w[1] - wt * e[1]];
            let wn_abs = wn[0].hypot(wn[1]);
            let kn = 0.5 * rho * normal * link.diameter * link.length;
            let kt = 0.5 * rho * tangential * std::f64::consts::PI * link.diameter * link.length;
            [
                -kn * wn_abs * wn[0] - kt * wt.abs() * wt * e[0],
                -kn * wn_abs * wn[1] - kt * wt.abs() * wt * e[1],
            ]
        } else {
            let k = 0.5 * rho * p.terminal.drag_area * w[0].hypot(w[1]);
            [-k * w[0], -k * w[1]]
        };
        forces.push(f);
        vels.push(v);
    }
    (forces, vels, jac)
}

/// The drag as generalised forces, straight from each law's definition.
fn drag(p: &CableParams, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let d = q.len();
    let mut out = vec![0.0; d];
    match p.hydro.drag {
        DragLaw::Paper => {
            for (i, link) in p.links.iter().enumerate() {
                let w = qd[i + 1];
                out[i + 1] = -link.drag * link.length * link.length / 4.0 * w * w.abs();
            }
        }
        DragLaw::Morison { .. } => {
            // Virtual work: Q_k = Σ_points F · ∂r/∂q_k.
            let (forces, _, jac) = morison_forces(p, q, qd);
            for (k, o) in out.iter_mut().enumerate() {
                *o = forces
                    .iter()
                    .zip(&jac)
                    .map(|(f, j)| f[0] * j[k][0] + f[1] * j[k][1])
                    .sum();
            }
        }
    }
    out
}

/// Spring potential: platform spring and joint springs (joint 1 against the vertical).
fn springs<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, q: &[D]) -> D {
    let half = D::from(0.5);
    let mut v = half * q[0] * q[0] * p.platform.stiffness;
    let mut above = D::from(0.0);
    for (i, link) in p.links.iter().enumerate() {
        let rel = q[i + 1] - above;
        v += half * rel * rel * link.stiffness;
        above = q[i + 1];
    }
    v
}

/// Wet-gravity potential `−g Σ w D`, depths positive down, measured from the
/// platform node: `y` is measured from static equilibrium, where the platform's
/// support balances the whole wet weight, so gravity does no work on `y` alone.
fn gravity_potential<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, q: &[D]) -> D {
    let mut v = D::from(0.0);
    let mut depth = D::from(0.0);
    for (i, link) in p.links.iter().enumerate() {
        let c = q[i + 1].cos();
        v -= (depth + c * (link.length * 0.5)) * (link.wet_mass * p.gravity);
        depth += c * link.length;
    }
    v - depth * (p.terminal.wet_mass * p.gravity)
}

/// Rayleigh dissipation: platform damper and joint dampers.
fn rayleigh<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, qd: &[D]) -> D {
    let half = D::from(0.5);
    let mut r = half * qd[0] * qd[0] * p.platform.damping;
    let mut above = D::from(0.0);
    for (i, link) in p.links.iter().enumerate() {
        let rel = qd[i + 1] - above;
        r += half * rel * rel * link.damping;
        above = qd[i + 1];
    }
    r
}

/// Which argument a seed perturbs.
#[derive(Clone, Copy)]
enum Var {
    Q(usize),
    Qd(usize),
}

fn seeded(q: &[f64], qd: &[f64], a: Var, b: Var) -> (Vec<HyperDual64>, Vec<HyperDual64>) {
    let mut hq: Vec<HyperDual64> = q.iter().map(|&x| HyperDual64::from_re(x)).collect();
    let mut hqd: Vec<HyperDual64> = qd.iter().map(|&x| HyperDual64::from_re(x)).collect();
    match a {
        Var::Q(i) => hq[i].eps1 = 1.0,
        Var::Qd(i) => hqd[i].eps1 = 1.0,
    }
    match b {
        Var::Q(i) => hq[i].eps2 += 1.0,
        Var::Qd(i) => hqd[i].eps2 += 1.0,
    }
    (hq, hqd)
}

/// Every term of Eq. 9 at one state, from the energies.
#[derive(Debug, Clone)]
pub struct Terms {
    /// `∂²T/∂q̇²`, row-major.
    pub mass: Vec<f64>,
    /// `∂²T/∂q̇∂q · q̇ − ∂T/∂q`: the centrifugal vector.
    pub coriolis: Vec<f64>,
    /// `∂V_gravity/∂q`.
    pub gravity: Vec<f64>,
    /// `∂V_springs/∂q = K q`.
    pub stiffness_q: Vec<f64>,
    /// `∂R/∂q̇ = C q̇`.
    pub damping_qd: Vec<f64>,
    /// The drag law's generalised forces, straight from its definition.
    pub drag: Vec<f64>,
    /// `q̈` solving `M q̈ = drag − C q̇ − K q − F − G` (LU, for an independent route).
    pub accelerations: Vec<f64>,
}

/// The oracle's terms at `(q, q̇)`.
pub fn terms(p: &CableParams, q: &[f64], qd: &[f64]) -> Terms {
    let d = q.len();
    let mut mass = vec![0.0; d * d];
    for a in 0..d {
        for b in 0..d {
            let (hq, hqd) = seeded(q, qd, Var::Qd(a), Var::Qd(b));
            mass[a * d + b] = kinetic(p, &hq, &hqd).eps1eps2;
        }
    }
    let mut coriolis = vec![0.0; d];
    let mut gravity = vec![0.0; d];
    let mut stiffness_q = vec![0.0; d];
    let mut damping_qd = vec![0.0; d];
    for a in 0..d {
        let mut mixed = 0.0;
        for b in 0..d {
            let (hq, hqd) = seeded(q, qd, Var::Qd(a), Var::Q(b));
            mixed += kinetic(p, &hq, &hqd).eps1eps2 * qd[b];
        }
        let (hq, hqd) = seeded(q, qd, Var::Q(a), Var::Q(a));
        coriolis[a] = mixed - kinetic(p, &hq, &hqd).eps1;
        gravity[a] = gravity_potential(p, &hq).eps1;
        stiffness_q[a] = springs(p, &hq).eps1;
        let (_, hqd) = seeded(q, qd, Var::Qd(a), Var::Qd(a));
        damping_qd[a] = rayleigh(p, &hqd).eps1;
    }
    let drag = drag(p, q, qd);
    let rhs: Vec<f64> = (0..d)
        .map(|a| drag[a] - damping_qd[a] - stiffness_q[a] - coriolis[a] - gravity[a])
        .collect();
    let accelerations = DMatrix::from_row_slice(d, d, &mass)
        .lu()
        .solve(&DVector::from_vec(rhs))
        .expect("the oracle's mass matrix is invertible")
        .as_slice()
        .to_vec();
    Terms {
        mass,
        coriolis,
        gravity,
        stiffness_q,
        damping_qd,
        drag,
        accelerations,
    }
}
