//! An independent oracle: the Lagrangian written straight from the kinematics
//! (positions of the link centres and the terminal mass, MODEL.md's energies),
//! differentiated automatically with hyper-dual numbers. Nothing here shares code
//! or formulas with the generator or `DynamicCable`.

use cable_runtime::CableParams;
use nalgebra::{DMatrix, DVector};
use num_dual::{DualNum, HyperDual64};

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
        vx += dx;
        vd += dd;
    }
    t + half * (vx * vx + vd * vd) * p.terminal.mass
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
    /// The paper's drag, Eq. 10, straight from its definition.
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
    let mut drag = vec![0.0; d];
    for (i, link) in p.links.iter().enumerate() {
        let w = qd[i + 1];
        drag[i + 1] = -link.drag * link.length * link.length / 4.0 * w * w.abs();
    }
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
