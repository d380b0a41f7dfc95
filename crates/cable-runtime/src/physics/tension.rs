//! The forces the joints transmit: tensions along the cable, the hang-off
//! force on the platform and the reaction at the anchor.
//!
//! Given `q`, `q̇` and `q̈`, a backward recursion from the tip sums Newton's
//! second law over the bodies below each joint. The force the part above node
//! `P_{k−1}` exerts on the sub-chain below it (links `k..n` and the terminal
//! body) is
//!
//! `f_k = Σ_{j≥k} m_j a_Gj + m_c a_Pn − g (Σ_{j≥k} w_j + w_c) ê_D`:
//!
//! dry masses carry inertia, wet masses gravity with upthrust (upthrust acts
//! at the centres, like gravity). Joint springs and dampers and the paper's
//! drag act on the links as couples (generalised torques): they change no
//! resultant, so they do not enter the force balance. In a cable hanging at
//! rest `f_k` points up with the wet weight below node `P_{k−1}`.
//!
//! With ocean physics two more forces act at each centre: Morison drag `F_j`
//! (subtracted: the water pushes), and the added mass's reaction, whose
//! opposite `m^a_j [(a_Gj·n_j − θ̇_j v_t) n_j − θ̇_j v_n e_j]` is the rate of
//! change of the entrained water's momentum `m^a_j v_n n_j` (its Munk moment is a
//! couple). The terminal body's added mass is inertia like its own mass.
//!
//! On a seabed the contact force at node `P_j` (push and friction) joins the
//! external forces of link `j`, whose lower end it is, as in its virtual work
//! (docs/model3d.md, "Seabed"); the end node's acts on the terminal body or
//! anchor. On a line lying on a frictionless bed the tension is then the
//! anchor's horizontal pull along the grounded part, as at rest.

use crate::model::CableModel;
use crate::model::params::CableParams;

/// Joint forces at one state, in the user frame (`x` horizontal, `z` up), N.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tensions {
    /// `joints[k − 1]` is the force the part above node `P_{k−1}` (the platform
    /// for `k = 1`, else link `k − 1`) exerts on the sub-chain below it, for
    /// joints `k = 1..n`.
    pub joints: Vec<[f64; 2]>,
    /// The force link `n` exerts on the body at node `P_n`: the terminal mass
    /// of a free end (zero without one) or, for a fixed end, the pull of the
    /// cable on the anchor.
    pub end: [f64; 2],
}

fn norm([x, z]: [f64; 2]) -> f64 {
    x.hypot(z)
}

impl Tensions {
    /// Number of joints `n`.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether there are no joints (never, for a valid cable).
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// `|f_k|`, the tension at joint `k` (1-based, joint 1 at the hang-off), N.
    pub fn tension(&self, k: usize) -> f64 {
        norm(self.joints[k - 1])
    }

    /// The tension at every joint, `1..n`, N.
    pub fn magnitudes(&self) -> Vec<f64> {
        self.joints.iter().copied().map(norm).collect()
    }

    /// The tension at joint `k` as a component along link `k`, positive when
    /// the link is pulled (it is in tension), negative in compression, N.
    pub fn axial(&self, q: &[f64], k: usize) -> f64 {
        let (s, c) = q[k].sin_cos();
        // −e_k in the user frame: from P_k up the link to P_{k−1}.
        let [fx, fz] = self.joints[k - 1];
        -fx * s + fz * c
    }

    /// Direction of the force at joint `k`, rad from the upward vertical
    /// toward `+x` (0 for a cable hanging straight down).
    pub fn direction(&self, k: usize) -> f64 {
        let [fx, fz] = self.joints[k - 1];
        fx.atan2(fz)
    }

    /// The force the cable exerts on the platform at the hang-off, N.
    pub fn hang_off(&self) -> [f64; 2] {
        let [fx, fz] = self.joints[0];
        [-fx, -fz]
    }

    /// `|f_1|`, the tension at the hang-off, N.
    pub fn top_tension(&self) -> f64 {
        norm(self.joints[0])
    }

    /// `|end|`: the pull on the terminal mass, or on the anchor of a fixed end, N.
    pub fn end_tension(&self) -> f64 {
        norm(self.end)
    }
}

/// The joint forces at `(q, q̇, q̈)`, where `q̈` satisfies Eq. 9 (see
/// [`of_state`] to compute it too). O(n).
///
/// For a fixed end held by the heavy terminal mass, [`Tensions::end`] is
/// `m_c a_Pn − w_c g ê_D`, the force that holds the anchor mass; its rounding
/// error is `m_c` times that of `a_Pn`.
///
/// Builds the hydrodynamic coefficients and its vectors on every call: for
/// many states of one cable, [`TensionRecovery`] does the same once.
pub fn from_motion(p: &CableParams, q: &[f64], qd: &[f64], qdd: &[f64]) -> Tensions {
    TensionRecovery::new(p).from_motion(q, qd, qdd).clone()
}

/// The joint forces of one cable at state after state: [`from_motion`] and
/// [`of_state`] with the hydrodynamic coefficients computed once and the
/// vectors reused, the same arithmetic in the same order (the same bits).
#[derive(Debug, Clone)]
pub struct TensionRecovery {
    params: CableParams,
    hydro: crate::physics::hydro::Hydrodynamics,
    s: Vec<f64>,
    c: Vec<f64>,
    drag: Vec<[f64; 2]>,
    centre: Vec<[f64; 2]>,
    water: Vec<[f64; 2]>,
    /// The seabed's force on each node `P_1..P_n`, (X, D).
    bed: Vec<[f64; 2]>,
    qdd: Vec<f64>,
    tensions: Tensions,
}

impl TensionRecovery {
    /// For the cable `p` (validated).
    pub fn new(p: &CableParams) -> Self {
        let n = p.n();
        TensionRecovery {
            params: p.clone(),
            hydro: crate::physics::hydro::Hydrodynamics::new(p),
            s: vec![0.0; n + 1],
            c: vec![0.0; n + 1],
            drag: vec![[0.0; 2]; n + 1],
            centre: vec![[0.0; 2]; n],
            water: vec![[0.0; 2]; n],
            bed: vec![[0.0; 2]; n],
            qdd: vec![0.0; n + 1],
            tensions: Tensions {
                joints: vec![[0.0; 2]; n],
                end: [0.0; 2],
            },
        }
    }

    /// The cable's parameters.
    pub fn params(&self) -> &CableParams {
        &self.params
    }

    /// [`from_motion`] of this cable at `(q, q̇, q̈)`.
    pub fn from_motion(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> &Tensions {
        let p = &self.params;
        let n = p.n();
        assert!(
            q.len() > n && qd.len() > n && qdd.len() > n,
            "need {} coordinates, rates and accelerations",
            n + 1
        );
        // Forward: the acceleration of every node and link centre, in (X, D), and
        // the hydrodynamic forces at each centre.
        let (s, c) = (&mut self.s, &mut self.c);
        crate::kernel::trig::sin_cos_slice(&q[1..=n], &mut s[1..], &mut c[1..]);
        let drag = &mut self.drag;
        self.hydro.point_forces_into(q[0], s, c, qd, drag);
        let (centre, water) = (&mut self.centre, &mut self.water);
        let mut node = [0.0, qdd[0]];
        let mut vel = [0.0, qd[0]];
        for (i, link) in p.links.iter().enumerate() {
            let (s, c) = (s[i + 1], c[i + 1]);
            let (w, wd) = (qd[i + 1], qdd[i + 1]);
            let l = link.length;
            let step = [l * (wd * c - w * w * s), -l * (wd * s + w * w * c)];
            let a = [node[0] + 0.5 * step[0], node[1] + 0.5 * step[1]];
            let v = [vel[0] + 0.5 * l * w * c, vel[1] - 0.5 * l * w * s];
            centre[i] = a;
            // −(force of the water on the link) = d/dt (m^a v_n n) − F_drag.
            let (e, nrm) = ([s, c], [c, -s]);
            let (vt, vn) = (v[0] * e[0] + v[1] * e[1], v[0] * nrm[0] + v[1] * nrm[1]);
            let an = a[0] * nrm[0] + a[1] * nrm[1];
            let ma = link.added_mass;
            let along_n = ma * (an - w * vt);
            let along_e = -ma * w * vn;
            water[i] = [
                along_n * nrm[0] + along_e * e[0] - drag[i][0],
                along_n * nrm[1] + along_e * e[1] - drag[i][1],
            ];
            node = [node[0] + step[0], node[1] + step[1]];
            vel = [vel[0] + l * w * c, vel[1] - l * w * s];
        }
        let g = p.gravity;
        let t = &p.terminal;
        let m_c = t.mass + t.added_mass;
        let mut end = [
            m_c * node[0] - drag[n][0],
            m_c * node[1] - g * t.wet_mass - drag[n][1],
        ];
        if let Some(bed) = &p.seabed {
            let forces = &mut self.bed;
            crate::physics::contact::PlanarChain::of(p).contacts(bed, q, qd, s, c, |j, contact| {
                forces[j - 1] = [contact.force[0], -contact.force[2]];
            });
            for (w, f) in water.iter_mut().zip(forces.iter()).take(n - 1) {
                *w = [w[0] - f[0], w[1] - f[1]];
            }
            end = [end[0] - forces[n - 1][0], end[1] - forces[n - 1][1]];
        }
        backward_into(p, end, |i| (centre[i], water[i]), &mut self.tensions);
        &self.tensions
    }

    /// [`of_state`] of this cable: `q̈` from `model`'s recursion (a model of
    /// this cable), then [`TensionRecovery::from_motion`].
    pub fn of_state<M: CableModel + ?Sized>(
        &mut self,
        model: &M,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> &Tensions {
        let mut qdd = std::mem::take(&mut self.qdd);
        qdd.resize(model.dof(), 0.0);
        qdd.fill(0.0);
        model.accelerations(t, q, qd, &mut qdd);
        self.from_motion(q, qd, &qdd);
        self.qdd = qdd;
        &self.tensions
    }
}

/// The joint forces of a cable at rest (`q̇ = q̈ = 0`), given the force link `n`
/// exerts on the body at `P_n` in the (X, D) frame (`D` down): for a free end
/// `(0, −w_c g)`, for an end held at an anchor minus the anchor's reaction.
pub fn at_rest(p: &CableParams, end_xd: [f64; 2]) -> Tensions {
    backward(p, end_xd, |_| ([0.0, 0.0], [0.0, 0.0]))
}

/// [`at_rest`] in a steady flow: `forces[k]` is the water's force on link `k`
/// (at its centre, (X, D)), and `end_xd` includes the terminal body's drag.
pub fn at_rest_in_flow(p: &CableParams, end_xd: [f64; 2], forces: &[[f64; 2]]) -> Tensions {
    backward(p, end_xd, |i| ([0.0, 0.0], [-forces[i][0], -forces[i][1]]))
}

/// `f_k = f_{k+1} + m_k a_Gk + h_k − w_k g ê_D`, from the tip up, with `h_k`
/// minus the water's force on link `k`; `end`, the accelerations and `h` in
/// (X, D), the result in the user frame.
fn backward(
    p: &CableParams,
    end: [f64; 2],
    centre: impl Fn(usize) -> ([f64; 2], [f64; 2]),
) -> Tensions {
    let mut t = Tensions {
        joints: vec![[0.0; 2]; p.n()],
        end: [0.0; 2],
    };
    backward_into(p, end, centre, &mut t);
    t
}

/// [`backward`] into `out`, whose `joints` are `n` long.
fn backward_into(
    p: &CableParams,
    end: [f64; 2],
    centre: impl Fn(usize) -> ([f64; 2], [f64; 2]),
    out: &mut Tensions,
) {
    let n = p.n();
    let g = p.gravity;
    out.joints.resize(n, [0.0; 2]);
    let mut f = end;
    for i in (0..n).rev() {
        let link = &p.links[i];
        let (a, h) = centre(i);
        f = [
            f[0] + link.mass * a[0] + h[0],
            f[1] + link.mass * a[1] + h[1] - g * link.wet_mass,
        ];
        out.joints[i] = [f[0], -f[1]];
    }
    out.end = [end[0], -end[1]];
}

/// The joint forces of `model` at time `t` and state `(q, q̇)`: `q̈` from the
/// model's O(n) recursion, then [`from_motion`].
pub fn of_state<M: CableModel + ?Sized>(model: &M, t: f64, q: &[f64], qd: &[f64]) -> Tensions {
    let mut qdd = vec![0.0; model.dof()];
    model.accelerations(t, q, qd, &mut qdd);
    from_motion(model.params(), q, qd, &qdd)
}
