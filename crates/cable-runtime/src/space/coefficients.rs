//! What the spatial model computes once from [`CableParams`]: per link, the
//! factors of docs/model3d.md's terms.

use crate::model::params::{CableParams, DragLaw};

/// Per-link and end-body factors of the spatial equations.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients3 {
    /// `n`.
    pub n: usize,
    /// `l_i`.
    pub l: Vec<f64>,
    /// `m_i` (dry): the centripetal part of the bias.
    pub m: Vec<f64>,
    /// `m_i + m^a_i`: inertia normal to the link.
    pub m_normal: Vec<f64>,
    /// `m^a_i`.
    pub added: Vec<f64>,
    /// `(m_i + m^a_i) l_i²/3`: the link's moment of inertia about its upper node.
    pub inertia_top: Vec<f64>,
    /// `w_i g`: the wet weight.
    pub weight: Vec<f64>,
    /// `k_i` (joint 1 against the vertical).
    pub spring: Vec<f64>,
    /// `c_i`.
    pub damper: Vec<f64>,
    /// `γ_i l_i²/4` (the paper's drag; 0 with Morison).
    pub paper: Vec<f64>,
    /// `½ ρ_w C_dn d_i l_i` (0 with the paper's drag).
    pub normal_drag: Vec<f64>,
    /// `½ ρ_w C_dt π d_i l_i`.
    pub tangential_drag: Vec<f64>,
    /// `m_c + m^a_c`, the end body's isotropic inertia.
    pub end_mass: f64,
    /// `w_c g`.
    pub end_weight: f64,
    /// `½ ρ_w C_d A` of the end body.
    pub end_drag: f64,
    /// `g (Σ w_i + w_c)`: the static pull on the platform, cancelled (`G_0 = 0`).
    pub total_weight: f64,
    /// `(cos ψ, sin ψ, 0)`.
    pub current_dir: [f64; 3],
    /// `U(0)`, `dU/dD`.
    pub current: (f64, f64),
    /// Whether the current is non-zero anywhere.
    pub any_current: bool,
    /// The seabed, if any.
    pub seabed: Option<crate::physics::seabed::Seabed>,
    /// Whether any term needs the centres' positions and velocities (Morison
    /// drag, added mass, the seabed): else the applied sweep skips them.
    pub moving_terms: bool,
    /// Node `j`'s contact area (`j = 1..n`, at index `j − 1`).
    pub node_area: Vec<f64>,
}

impl Coefficients3 {
    /// The factors of `p` (validated by the caller).
    pub fn new(p: &CableParams) -> Self {
        let g = p.gravity;
        let rho = p.hydro.water_density;
        let (cn, ct, paper) = match p.hydro.drag {
            DragLaw::Paper => (0.0, 0.0, true),
            DragLaw::Morison { normal, tangential } => (normal, tangential, false),
        };
        let map = |f: &dyn Fn(&crate::Link) -> f64| p.links.iter().map(f).collect::<Vec<f64>>();
        let cur = p.hydro.current;
        let mut k = Coefficients3 {
            moving_terms: true,
            n: p.n(),
            l: map(&|k| k.length),
            m: map(&|k| k.mass),
            m_normal: map(&|k| k.mass + k.added_mass),
            added: map(&|k| k.added_mass),
            inertia_top: map(&|k| (k.mass + k.added_mass) * k.length * k.length / 3.0),
            weight: map(&|k| k.wet_mass * g),
            spring: map(&|k| k.stiffness),
            damper: map(&|k| k.damping),
            paper: map(&|k| {
                if paper {
                    k.drag * k.length * k.length / 4.0
                } else {
                    0.0
                }
            }),
            normal_drag: map(&|k| 0.5 * rho * cn * k.diameter * k.length),
            tangential_drag: map(&|k| {
                0.5 * rho * ct * std::f64::consts::PI * k.diameter * k.length
            }),
            end_mass: p.terminal.mass + p.terminal.added_mass,
            end_weight: p.terminal.wet_mass * g,
            end_drag: if paper {
                0.0
            } else {
                0.5 * rho * p.terminal.drag_area
            },
            total_weight: g
                * (p.links.iter().map(|k| k.wet_mass).sum::<f64>() + p.terminal.wet_mass),
            current_dir: [cur.heading.cos(), cur.heading.sin(), 0.0],
            current: (cur.surface, cur.shear),
            any_current: cur.surface != 0.0 || cur.shear != 0.0,
            seabed: p.seabed,
            node_area: crate::physics::contact::node_areas(p),
        };
        let nonzero = |v: &[f64]| v.iter().any(|&x| x != 0.0);
        k.moving_terms = nonzero(&k.normal_drag)
            || nonzero(&k.tangential_drag)
            || nonzero(&k.added)
            || k.end_drag != 0.0
            || k.seabed.is_some();
        k
    }

    /// The current's velocity at elevation `z` (depth `−z`).
    #[inline(always)]
    pub fn current_at(&self, z: f64) -> [f64; 3] {
        let u = self.current.0 - self.current.1 * z;
        [u * self.current_dir[0], u * self.current_dir[1], 0.0]
    }
}
