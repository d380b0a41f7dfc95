//! An independent oracle for the spatial model (MODEL3D.md): the Lagrangian
//! and the dissipation written straight from the energies in coordinates of
//! its own, differentiated with dual and hyper-dual numbers, solved densely.
//!
//! **Coordinates.** `x = [y, θ_1, φ_1, …, θ_n, φ_n]`: the platform's heave
//! (positive down, `P_0 = (0, 0, −y)`) and two absolute spherical angles per
//! link, `e_i = R_i (sin θ cos φ, sin θ sin φ, −cos θ)`, where the fixed
//! rotation `R_i` (a chart, [`IDENTITY`] or [`TILTED`]) keeps the link's
//! direction far from the chart's poles. Nothing here shares code or
//! formulas with `cable_runtime::space`: the model describes links by unit
//! direction vectors and solves by recursion, the oracle by angles and LU.
//! They meet in coordinate-free quantities: node accelerations, energies and
//! power.

use cable_runtime::model::params::Seabed;
use cable_runtime::{CableParams, DragLaw};
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual64, DualNum, HyperDual64};

/// A fixed rotation of a link's chart, row-major.
pub type Chart = [[f64; 3]; 3];

/// The chart whose poles are straight up and down: for links far from vertical.
pub const IDENTITY: Chart = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A quarter turn about `y`, taking the chart's poles to `∓x`: hanging
/// straight down is `θ = π/2, φ = 0` there.
pub const TILTED: Chart = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];

type V3<D> = [D; 3];

fn zero<D: DualNum<Primitive = f64> + Copy>() -> V3<D> {
    [D::from(0.0); 3]
}

fn add<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn times<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, k: f64) -> V3<D> {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn dot<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn rotate<D: DualNum<Primitive = f64> + Copy>(r: &Chart, u: V3<D>) -> V3<D> {
    let row = |k: usize| u[0] * r[k][0] + u[1] * r[k][1] + u[2] * r[k][2];
    [row(0), row(1), row(2)]
}

/// The angles `(θ, φ)` of the unit direction `e` in `chart`.
pub fn angles(chart: &Chart, e: [f64; 3]) -> (f64, f64) {
    // u = Rᵀ e.
    let u: Vec<f64> = (0..3)
        .map(|k| (0..3).map(|j| chart[j][k] * e[j]).sum())
        .collect();
    (u[0].hypot(u[1]).atan2(-u[2]), u[1].atan2(u[0]))
}

/// Positions and velocities of everything the energies see.
struct Kinematics<D> {
    /// `e_1..e_n`.
    e: Vec<V3<D>>,
    /// `ė_1..ė_n`.
    ed: Vec<V3<D>>,
    /// Link centres `G_1..G_n`, then the end node `P_n`.
    points: Vec<V3<D>>,
    /// Their velocities.
    velocities: Vec<V3<D>>,
}

/// Each link's direction and its rate, from the angles (`u̇ = u_θ θ̇ + u_φ φ̇`).
fn directions<D: DualNum<Primitive = f64> + Copy>(
    charts: &[Chart],
    x: &[D],
    xd: &[D],
) -> (Vec<V3<D>>, Vec<V3<D>>) {
    let mut e = Vec::with_capacity(charts.len());
    let mut ed = Vec::with_capacity(charts.len());
    for (i, chart) in charts.iter().enumerate() {
        let (st, ct) = x[2 * i + 1].sin_cos();
        let (sp, cp) = x[2 * i + 2].sin_cos();
        let (wt, wp) = (xd[2 * i + 1], xd[2 * i + 2]);
        let u = [st * cp, st * sp, -ct];
        let u_theta = [ct * cp, ct * sp, st];
        let u_phi = [-st * sp, st * cp, D::from(0.0)];
        let ud = [
            u_theta[0] * wt + u_phi[0] * wp,
            u_theta[1] * wt + u_phi[1] * wp,
            u_theta[2] * wt + u_phi[2] * wp,
        ];
        e.push(rotate(chart, u));
        ed.push(rotate(chart, ud));
    }
    (e, ed)
}

/// Nodes `P_0..P_n`: a function of `x` alone.
fn nodes<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    x: &[D],
) -> Vec<V3<D>> {
    let (e, _) = directions(charts, x, x);
    let mut node = [D::from(0.0), D::from(0.0), -x[0]];
    let mut out = vec![node];
    for (ei, link) in e.iter().zip(&p.links) {
        node = add(node, times(*ei, link.length));
        out.push(node);
    }
    out
}

fn kinematics<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    x: &[D],
    xd: &[D],
) -> Kinematics<D> {
    let (e, ed) = directions(charts, x, xd);
    let mut node = [D::from(0.0), D::from(0.0), -x[0]];
    let mut v = [D::from(0.0), D::from(0.0), -xd[0]];
    let mut points = Vec::with_capacity(e.len() + 1);
    let mut velocities = Vec::with_capacity(e.len() + 1);
    for ((ei, edi), link) in e.iter().zip(&ed).zip(&p.links) {
        let l = link.length;
        points.push(add(node, times(*ei, 0.5 * l)));
        velocities.push(add(v, times(*edi, 0.5 * l)));
        node = add(node, times(*ei, l));
        v = add(v, times(*edi, l));
    }
    points.push(node);
    velocities.push(v);
    Kinematics {
        e,
        ed,
        points,
        velocities,
    }
}

/// `T`: platform, links (centre and thin-rod rotation), the water they carry
/// normal to themselves, and the end body with its isotropic added mass.
/// Without `end_body`, the end body's part is left out (for [`Solve::Augmented`]).
fn kinetic<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    x: &[D],
    xd: &[D],
    end_body: bool,
) -> D {
    let k = kinematics(p, charts, x, xd);
    let mut t = xd[0] * xd[0] * (0.5 * p.platform.mass);
    for (i, link) in p.links.iter().enumerate() {
        let (v, e, ed) = (k.velocities[i], k.e[i], k.ed[i]);
        let v2 = dot(v, v);
        let along = dot(v, e);
        let spin = dot(ed, ed) * (link.length * link.length / 12.0);
        t += (v2 + spin) * (0.5 * link.mass);
        t += (v2 - along * along + spin) * (0.5 * link.added_mass);
    }
    let v = k.velocities[p.n()];
    let body = if end_body { end_mass(p) } else { 0.0 };
    t + dot(v, v) * (0.5 * body)
}

/// The end body's isotropic inertia `m_c + m^a_c`.
fn end_mass(p: &CableParams) -> f64 {
    p.terminal.mass + p.terminal.added_mass
}

/// `β²` for the angle between unit vectors `a` and `b`, smooth through
/// `β = 0`: with `s = |a − b|²/4 = sin²(β/2)`, `β² = 4 asin²(√s)`, by its
/// series `4 s (1 + s/3 + 8 s²/45)` where `√s` has no derivative (s < 1e-10,
/// truncation below 1e-30), else `β = 2 atan2(√s, √c)`, `c = |a + b|²/4`.
fn bend_squared<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> D {
    let (minus, plus) = (sub(a, b), add(a, b));
    let s = dot(minus, minus) * 0.25;
    if s.re() < 1e-10 {
        s * 4.0 * (s * (s * (8.0 / 45.0) + 1.0 / 3.0) + 1.0)
    } else {
        let c = dot(plus, plus) * 0.25;
        let beta = s.sqrt().atan2(c.sqrt()) * 2.0;
        beta * beta
    }
}

/// `V`: platform spring, wet gravity relative to the hang-off, bending springs.
fn potential<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, charts: &[Chart], x: &[D]) -> D {
    let k = kinematics(p, charts, x, x);
    let z0 = -x[0];
    let mut v = x[0] * x[0] * (0.5 * p.platform.stiffness);
    let mut above = [D::from(0.0), D::from(0.0), D::from(-1.0)];
    for (i, link) in p.links.iter().enumerate() {
        v += (k.points[i][2] - z0) * (p.gravity * link.wet_mass);
        v += bend_squared(above, k.e[i]) * (0.5 * link.stiffness);
        above = k.e[i];
    }
    v + (k.points[p.n()][2] - z0) * (p.gravity * p.terminal.wet_mass) + bed_energy(p, charts, x)
}

/// Rayleigh's `R = ½ c_m ẏ² + Σ ½ c_i |ω_i − ω_{i−1}|²`, `ω_i = e_i × ė_i`, `ω_0 = 0`.
fn rayleigh<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    x: &[D],
    xd: &[D],
) -> D {
    let (e, ed) = directions(charts, x, xd);
    let mut r = xd[0] * xd[0] * (0.5 * p.platform.damping);
    let mut above = zero();
    for (i, link) in p.links.iter().enumerate() {
        let w = cross(e[i], ed[i]);
        let rel = sub(w, above);
        r += dot(rel, rel) * (0.5 * link.damping);
        above = w;
    }
    r
}

/// The forces that are not derived from a potential or `R`, at the state:
/// per link the force at its centre and the couple on it, and the force on
/// the end body (all in the world frame).
#[derive(Debug, Clone)]
pub struct Applied {
    /// Morison drag at `G_i`.
    pub forces: Vec<[f64; 3]>,
    /// The paper's drag couple on link `i`.
    pub couples: Vec<[f64; 3]>,
    /// Morison drag on the end body at `P_n`.
    pub end: [f64; 3],
    /// Platform forcing along `y` (down).
    pub heave: f64,
    /// The seabed's force on nodes `P_1..P_n` beyond its springs (whose
    /// energy is in `V`): the normal force's damping part and the friction.
    pub bed: Vec<[f64; 3]>,
}

/// Every applied force of MODEL3D.md from its definition, at time `t`.
pub fn applied(p: &CableParams, charts: &[Chart], t: f64, x: &[f64], xd: &[f64]) -> Applied {
    let k = kinematics(p, charts, x, xd);
    let n = p.n();
    let mut out = Applied {
        forces: vec![[0.0; 3]; n],
        couples: vec![[0.0; 3]; n],
        end: [0.0; 3],
        heave: p.platform.forcing.force(t),
        bed: bed_forces(p, charts, x, xd),
    };
    match p.hydro.drag {
        DragLaw::Paper => {
            for (i, link) in p.links.iter().enumerate() {
                let w = cross(k.e[i], k.ed[i]);
                let size = dot(w, w).sqrt();
                out.couples[i] = times(w, -link.drag * link.length * link.length / 4.0 * size);
            }
        }
        DragLaw::Morison { normal, tangential } => {
            let c = &p.hydro.current;
            let heading = [c.heading.cos(), c.heading.sin(), 0.0];
            let relative = |j: usize| {
                let depth = -k.points[j][2];
                sub(k.velocities[j], times(heading, c.surface + c.shear * depth))
            };
            let rho = p.hydro.water_density;
            for (i, link) in p.links.iter().enumerate() {
                let w = relative(i);
                let wt = times(k.e[i], dot(w, k.e[i]));
                let wn = sub(w, wt);
                let kn = 0.5 * rho * normal * link.diameter * link.length;
                let kt =
                    0.5 * rho * tangential * std::f64::consts::PI * link.diameter * link.length;
                out.forces[i] = add(
                    times(wn, -kn * dot(wn, wn).sqrt()),
                    times(wt, -kt * dot(wt, wt).sqrt()),
                );
            }
            let w = relative(n);
            out.end = times(w, -0.5 * rho * p.terminal.drag_area * dot(w, w).sqrt());
        }
    }
    out
}

/// The virtual power of `a` at the velocity `xd` (forces at centres and
/// end, couples on `ω_i`, forcing on `ẏ`): linear in `xd`, so its gradient
/// in `xd` is the generalised force.
fn virtual_power<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    a: &Applied,
    x: &[D],
    xd: &[D],
) -> D {
    let k = kinematics(p, charts, x, xd);
    let lift = |f: [f64; 3]| f.map(D::from);
    let mut power = xd[0] * a.heave;
    for i in 0..p.n() {
        power += dot(lift(a.forces[i]), k.velocities[i]);
        power += dot(lift(a.couples[i]), cross(k.e[i], k.ed[i]));
    }
    let (_, rates) = node_motion(p, charts, x, xd);
    for (f, v) in a.bed.iter().zip(&rates[1..]) {
        power += dot(lift(*f), *v);
    }
    power + dot(lift(a.end), k.velocities[p.n()])
}

/// Nodes `P_0..P_n` and their velocities.
fn node_motion<D: DualNum<Primitive = f64> + Copy>(
    p: &CableParams,
    charts: &[Chart],
    x: &[D],
    xd: &[D],
) -> (Vec<V3<D>>, Vec<V3<D>>) {
    let (e, ed) = directions(charts, x, xd);
    let mut node = [D::from(0.0), D::from(0.0), -x[0]];
    let mut v = [D::from(0.0), D::from(0.0), -xd[0]];
    let (mut points, mut rates) = (vec![node], vec![v]);
    for ((ei, edi), link) in e.iter().zip(&ed).zip(&p.links) {
        node = add(node, times(*ei, link.length));
        v = add(v, times(*edi, link.length));
        points.push(node);
        rates.push(v);
    }
    (points, rates)
}

/// The seabed plane's upward unit normal `ν` and the penetration of `P`,
/// `δ = ν·(B − P)` for `B` on the plane under the hang-off's equilibrium.
fn penetration<D: DualNum<Primitive = f64> + Copy>(bed: &Seabed, point: V3<D>) -> (V3<f64>, D) {
    let [gx, gy] = bed.slope;
    let size = (1.0 + gx * gx + gy * gy).sqrt();
    let up = [-gx / size, -gy / size, 1.0 / size];
    let on_bed = [D::from(0.0), D::from(0.0), D::from(-bed.depth)];
    (up, dot(sub(on_bed, point), up.map(D::from)))
}

/// Node `j`'s contact area `d λ_j` (`j = 1..n`): half of each link it joins,
/// the end body's `contact_area` at `P_n` if given.
fn contact_area(p: &CableParams, bed: &Seabed, j: usize) -> f64 {
    let half = |l: &cable_runtime::Link| 0.5 * l.diameter * l.length;
    match p.links.get(j) {
        Some(next) => half(&p.links[j - 1]) + half(next),
        None => bed.end_area.unwrap_or(half(&p.links[j - 1])),
    }
}

/// The contact springs' energy `Σ ½ k_b a_j δ_j²` over the nodes below the bed.
fn bed_energy<D: DualNum<Primitive = f64> + Copy>(p: &CableParams, charts: &[Chart], x: &[D]) -> D {
    let Some(bed) = p.seabed else {
        return D::from(0.0);
    };
    let (points, _) = node_motion(p, charts, x, x);
    let mut v = D::from(0.0);
    for (j, point) in points.iter().enumerate().skip(1) {
        let (_, delta) = penetration(&bed, *point);
        if delta.re() > 0.0 {
            v += delta * delta * (0.5 * bed.stiffness * contact_area(p, &bed, j));
        }
    }
    v
}

/// MODEL3D.md's seabed at `P_1..P_n`, less the springs: the normal force
/// `N = max(0, k_b δ + c_b δ̇) a` minus `k_b δ a`, and the friction
/// `−μ N v_s/√(|v_s|² + v_ε²)` resolved along the node's tangent (the
/// bed-plane projection of `e_j + e_{j+1}`, `e_n` at the end) with `μ_axial`
/// and across it with `μ`.
fn bed_forces(p: &CableParams, charts: &[Chart], x: &[f64], xd: &[f64]) -> Vec<[f64; 3]> {
    let n = p.n();
    let Some(bed) = p.seabed else {
        return vec![[0.0; 3]; n];
    };
    let (points, rates) = node_motion(p, charts, x, xd);
    let (e, _) = directions(charts, x, xd);
    let mut out = Vec::with_capacity(n);
    for j in 1..=n {
        let (up, delta) = penetration(&bed, points[j]);
        if delta <= 0.0 {
            out.push([0.0; 3]);
            continue;
        }
        let a = contact_area(p, &bed, j);
        let v = rates[j];
        let sink = -dot(v, up);
        let normal = (bed.stiffness * delta + bed.damping * sink).max(0.0) * a;
        let mut f = times(up, normal - bed.stiffness * delta * a);
        let slide = sub(v, times(up, dot(v, up)));
        let along = if j < n { add(e[j - 1], e[j]) } else { e[j - 1] };
        let flat = sub(along, times(up, dot(along, up)));
        let tangent = times(flat, 1.0 / dot(flat, flat).sqrt());
        let axial = times(tangent, dot(slide, tangent));
        let across = sub(slide, axial);
        let scale = normal / (dot(slide, slide) + bed.friction_velocity.powi(2)).sqrt();
        f = sub(f, times(axial, scale * bed.friction_axial));
        f = sub(f, times(across, scale * bed.friction));
        out.push(f);
    }
    out
}

/// How the oracle solves for `ẍ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solve {
    /// LU of the whole mass matrix `M`.
    Dense,
    /// The end body's inertia `m_b = m_c + m^a_c` kept out of `M`: with its
    /// force `λ = m_b P̈_n` as three more unknowns,
    /// `[M' Jᵀ; J −I/m_b] [ẍ; λ] = [Q'; −ẋᵀHẋ]` (`M'`, `Q'` without the end
    /// body, `J = ∂P_n/∂x`). The same equations, but an 8e8 kg anchor no
    /// longer swamps the cable's O(10) kg entries of `M` when it is formed.
    Augmented,
}

/// The terms of Lagrange's equations in the oracle's coordinates:
/// `M ẍ = applied − damping − potential − bias`.
#[derive(Debug, Clone)]
pub struct Terms {
    /// `∂²T/∂ẋ²`.
    pub mass: DMatrix<f64>,
    /// `(∂²T/∂ẋ∂x) ẋ − ∂T/∂x`.
    pub bias: Vec<f64>,
    /// `∂V/∂x`.
    pub potential: Vec<f64>,
    /// `∂R/∂ẋ`.
    pub damping: Vec<f64>,
    /// The applied forces' generalised forces, by virtual power.
    pub applied: Vec<f64>,
    /// `ẍ`.
    pub xdd: Vec<f64>,
}

impl Terms {
    /// The non-conservative generalised force `Q_nc = applied − ∂R/∂ẋ`.
    pub fn non_conservative(&self) -> Vec<f64> {
        self.applied
            .iter()
            .zip(&self.damping)
            .map(|(a, d)| a - d)
            .collect()
    }
}

/// A cable described in the oracle's coordinates, one chart per link.
#[derive(Debug, Clone)]
pub struct Oracle3<'a> {
    /// The parameters.
    pub params: &'a CableParams,
    /// `R_i`.
    pub charts: Vec<Chart>,
}

fn constant(v: &[f64]) -> Vec<HyperDual64> {
    v.iter().map(|&a| HyperDual64::from_re(a)).collect()
}

fn duals(v: &[f64]) -> Vec<Dual64> {
    v.iter().map(|&a| Dual64::from_re(a)).collect()
}

impl<'a> Oracle3<'a> {
    /// The oracle of `params` in `charts`.
    pub fn new(params: &'a CableParams, charts: Vec<Chart>) -> Self {
        assert_eq!(charts.len(), params.n());
        Oracle3 { params, charts }
    }

    /// Number of coordinates, `1 + 2n`.
    pub fn dof(&self) -> usize {
        1 + 2 * self.params.n()
    }

    /// `T`.
    pub fn kinetic(&self, x: &[f64], xd: &[f64]) -> f64 {
        kinetic(self.params, &self.charts, x, xd, true)
    }

    /// `V`.
    pub fn potential(&self, x: &[f64]) -> f64 {
        potential(self.params, &self.charts, x)
    }

    /// `M = ∂²T/∂ẋ²` and `(∂²T/∂ẋ∂x) ẋ − ∂T/∂x`, the end body's part
    /// included if `end_body`.
    fn inertia(&self, x: &[f64], xd: &[f64], end_body: bool) -> (DMatrix<f64>, Vec<f64>) {
        let (p, ch, d) = (self.params, &self.charts[..], self.dof());
        let mut mass = DMatrix::zeros(d, d);
        let mut bias = vec![0.0; d];
        for a in 0..d {
            // M_ab (symmetric): ε1 on ẋ_a, ε2 on ẋ_b.
            for b in a..d {
                let (hx, mut hxd) = (constant(x), constant(xd));
                hxd[a].eps1 = 1.0;
                hxd[b].eps2 += 1.0;
                mass[(a, b)] = kinetic(p, ch, &hx, &hxd, end_body).eps1eps2;
                mass[(b, a)] = mass[(a, b)];
            }
            // ε1 on ẋ_a, ε2 along ẋ in x: Σ_b ∂²T/∂ẋ_a∂x_b ẋ_b.
            let (mut hx, mut hxd) = (constant(x), constant(xd));
            hxd[a].eps1 = 1.0;
            for (h, &v) in hx.iter_mut().zip(xd) {
                h.eps2 = v;
            }
            let mixed = kinetic(p, ch, &hx, &hxd, end_body).eps1eps2;
            // ε on x_a: ∂T/∂x_a.
            let mut dx = duals(x);
            dx[a].eps = 1.0;
            bias[a] = mixed - kinetic(p, ch, &dx, &duals(xd), end_body).eps;
        }
        (mass, bias)
    }

    /// Every term at `(t, x, ẋ)`, and `ẍ` by `solve`.
    pub fn terms(&self, t: f64, x: &[f64], xd: &[f64], solve: Solve) -> Terms {
        let (p, ch, d) = (self.params, &self.charts[..], self.dof());
        let (mass, bias) = self.inertia(x, xd, true);
        let (mut potential_q, mut damping, mut applied_q) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let forces = applied(p, ch, t, x, xd);
        for a in 0..d {
            let mut dx = duals(x);
            dx[a].eps = 1.0;
            potential_q[a] = potential(p, ch, &dx).eps;
            // ε on ẋ_a.
            let mut dxd = duals(xd);
            dxd[a].eps = 1.0;
            damping[a] = rayleigh(p, ch, &duals(x), &dxd).eps;
            applied_q[a] = virtual_power(p, ch, &forces, &duals(x), &dxd).eps;
        }
        let forcing: Vec<f64> = (0..d)
            .map(|a| applied_q[a] - damping[a] - potential_q[a])
            .collect();
        let xdd = match solve {
            Solve::Dense => {
                let rhs = DVector::from_iterator(d, (0..d).map(|a| forcing[a] - bias[a]));
                let xdd = mass.clone().lu().solve(&rhs);
                xdd.expect("the oracle's mass matrix is invertible")
                    .as_slice()
                    .to_vec()
            }
            Solve::Augmented => self.augmented(x, xd, &forcing),
        };
        Terms {
            mass,
            bias,
            potential: potential_q,
            damping,
            applied: applied_q,
            xdd,
        }
    }

    /// [`Solve::Augmented`], `forcing` being `Q` without the inertial terms.
    fn augmented(&self, x: &[f64], xd: &[f64], forcing: &[f64]) -> Vec<f64> {
        let (d, n, m_b) = (self.dof(), self.params.n(), end_mass(self.params));
        assert!(m_b > 0.0, "the augmented solve needs an end body");
        let (cable, bias) = self.inertia(x, xd, false);
        let mut a = DMatrix::zeros(d + 3, d + 3);
        let mut rhs = DVector::zeros(d + 3);
        a.view_mut((0, 0), (d, d)).copy_from(&cable);
        for r in 0..d {
            rhs[r] = forcing[r] - bias[r];
        }
        for c in 0..d {
            let mut h = constant(x);
            h[c].eps1 = 1.0;
            let column = nodes(self.params, &self.charts, &h)[n].map(|v| v.eps1);
            for (k, j) in column.into_iter().enumerate() {
                a[(d + k, c)] = j;
                a[(c, d + k)] = j;
            }
        }
        // ẋᵀ H_n ẋ: the end node's acceleration at ẍ = 0.
        let still = self.node_accelerations(x, xd, &vec![0.0; d])[n];
        for k in 0..3 {
            a[(d + k, d + k)] = -1.0 / m_b;
            rhs[d + k] = -still[k];
        }
        let sol = a
            .lu()
            .solve(&rhs)
            .expect("the augmented system is invertible");
        sol.as_slice()[..d].to_vec()
    }

    /// Node accelerations `P̈_0..P̈_n = J ẍ + ẋᵀ H ẋ`, exactly: one
    /// hyper-dual evaluation with `x + ε1 ẋ + ε2 ẋ + ε1ε2 ẍ`.
    pub fn node_accelerations(&self, x: &[f64], xd: &[f64], xdd: &[f64]) -> Vec<[f64; 3]> {
        let h: Vec<HyperDual64> = (0..x.len())
            .map(|j| HyperDual64::new(x[j], xd[j], xd[j], xdd[j]))
            .collect();
        nodes(self.params, &self.charts, &h)
            .into_iter()
            .map(|n| n.map(|c| c.eps1eps2))
            .collect()
    }

    /// The model's state `q = [P_0, e_1..e_n]`, `q̇ = [Ṗ_0, ė_1..ė_n]`, with
    /// `ė_i` by the chain rule (a dual along `ẋ`).
    pub fn model_state(&self, x: &[f64], xd: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let d: Vec<Dual64> = (0..x.len()).map(|j| Dual64::new(x[j], xd[j])).collect();
        let (e, _) = directions(&self.charts, &d, &d);
        let mut q = vec![0.0, 0.0, -x[0]];
        let mut qd = vec![0.0, 0.0, -xd[0]];
        for ei in e {
            q.extend(ei.map(|c| c.re));
            qd.extend(ei.map(|c| c.eps));
        }
        (q, qd)
    }
}
