//! Hydrodynamics beyond the inertia of the cable itself: the drag laws (the
//! paper's Eq. 10, or Morison drag in a current) and the velocity terms of the
//! added mass, as generalised forces in O(n).
//!
//! Point forces map to generalised forces by virtual work through the
//! link-centre Jacobian: `Q_0 = Σ F_i,D`, `Q_k = l_k n_k · (F_k/2 + Σ_{i>k} F_i)`,
//! with `n_k = (cos θ_k, −sin θ_k) = ∂e_k/∂θ_k` and `e_k = (sin θ_k, cos θ_k)`
//! along link `k`, in `(x, D)` coordinates (`D` positive down).
//!
//! Every function takes `s[i] = sin θ_i`, `c[i] = cos θ_i` for `i = 1..=n`
//! (index 0 unused) and `q̇`, and needs no allocation: velocities are summed
//! forwards once to the tip and then walked back, so that the suffix sums of
//! the forces build up in the same backward pass.

use std::f64::consts::PI;

use crate::model::params::{CableParams, Current, DragLaw};

/// The hydrodynamic coefficients of one cable, computed once per model.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydrodynamics {
    n: usize,
    law: Law,
    l: Vec<f64>,
    /// `m^a_i`.
    added: Vec<f64>,
    /// Whether any `m^a_i` is non-zero.
    any_added: bool,
    /// The current, at depths measured from the platform's equilibrium
    /// hang-off point (`D = y + Σ l cos θ`).
    current: Current,
}

#[derive(Debug, Clone, PartialEq)]
enum Law {
    /// `γ_i l_i²/4`.
    Paper(Vec<f64>),
    /// `½ ρ_w C_dn d_i l_i`, `½ ρ_w C_dt π d_i l_i`, terminal `½ ρ_w C_d A`.
    Morison {
        normal: Vec<f64>,
        tangential: Vec<f64>,
        terminal: f64,
    },
}

impl Hydrodynamics {
    /// The coefficients of `p` (validated).
    pub fn new(p: &CableParams) -> Self {
        let rho = p.hydro.water_density;
        let law = match p.hydro.drag {
            DragLaw::Paper => Law::Paper(
                p.links
                    .iter()
                    .map(|k| k.drag * k.length * k.length / 4.0)
                    .collect(),
            ),
            DragLaw::Morison { normal, tangential } => Law::Morison {
                normal: p
                    .links
                    .iter()
                    .map(|k| 0.5 * rho * normal * k.diameter * k.length)
                    .collect(),
                tangential: p
                    .links
                    .iter()
                    .map(|k| 0.5 * rho * tangential * PI * k.diameter * k.length)
                    .collect(),
                terminal: 0.5 * rho * p.terminal.drag_area,
            },
        };
        Hydrodynamics {
            n: p.n(),
            law,
            l: p.links.iter().map(|k| k.length).collect(),
            added: p.links.iter().map(|k| k.added_mass).collect(),
            any_added: p.links.iter().any(|k| k.added_mass != 0.0),
            current: p.hydro.current,
        }
    }

    /// The same coefficients in the current scaled by `t` (the static solver
    /// switches the current on by continuation).
    pub fn with_current_scaled(&self, t: f64) -> Self {
        let mut h = self.clone();
        h.current.surface *= t;
        h.current.shear *= t;
        h
    }

    /// The drag `T` (generalised forces) at `y = q[0]`, angles `(s, c)`, rates `q̇`.
    pub fn drag(&self, y: f64, s: &[f64], c: &[f64], qd: &[f64], out: &mut [f64]) {
        match &self.law {
            Law::Paper(gamma) => {
                out[0] = 0.0;
                for i in 1..=self.n {
                    out[i] = -gamma[i - 1] * qd[i] * qd[i].abs();
                }
            }
            Law::Morison {
                normal,
                tangential,
                terminal,
            } => self.morison::<false>(normal, tangential, *terminal, y, s, c, qd, out),
        }
    }

    /// What the O(n) recursion takes as applied generalised forces: the drag
    /// ([`Hydrodynamics::drag`]) plus the added mass's velocity terms
    /// ([`Hydrodynamics::added_mass_bias`]), into `out`. With Morison drag
    /// both come from one sweep: the same operations as the two calls, in
    /// the same order (the same bits), with the link velocities summed once.
    pub fn applied(&self, y: f64, s: &[f64], c: &[f64], qd: &[f64], out: &mut [f64]) {
        match &self.law {
            Law::Morison {
                normal,
                tangential,
                terminal,
            } if self.any_added => {
                self.morison::<true>(normal, tangential, *terminal, y, s, c, qd, out)
            }
            _ => {
                self.drag(y, s, c, qd, out);
                self.added_mass_bias(s, c, qd, out);
            }
        }
    }

    /// Morison drag on link `i` (1-based) with centre velocity `(gx, gd)` at
    /// depth `depth`, direction `e = (s, c)` and normal `n = (c, −s)`: `(f_x, f_D)`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn link_drag(
        &self,
        normal: &[f64],
        tangential: &[f64],
        i: usize,
        gx: f64,
        gd: f64,
        depth: f64,
        s: f64,
        c: f64,
    ) -> (f64, f64) {
        let (ex, ed, nx, nd) = (s, c, c, -s);
        let (wx, wd) = (gx - self.current.at(depth), gd);
        let (wt, wn) = (wx * ex + wd * ed, wx * nx + wd * nd);
        let (ft, fn_) = (
            -tangential[i - 1] * wt * wt.abs(),
            -normal[i - 1] * wn * wn.abs(),
        );
        (ft * ex + fn_ * nx, ft * ed + fn_ * nd)
    }

    /// The physical drag forces in `(x, D)`: one per link centre, then the
    /// terminal body's; all zero for the paper's drag, whose `T_i` are couples.
    /// O(n), allocating: for tensions and checks, not the integrator's loop.
    pub fn point_forces(&self, y: f64, s: &[f64], c: &[f64], qd: &[f64]) -> Vec<[f64; 2]> {
        let mut out = vec![[0.0; 2]; self.n + 1];
        self.point_forces_into(y, s, c, qd, &mut out);
        out
    }

    /// [`Hydrodynamics::point_forces`] into `out` (`n + 1` long), without allocating.
    pub fn point_forces_into(
        &self,
        y: f64,
        s: &[f64],
        c: &[f64],
        qd: &[f64],
        out: &mut [[f64; 2]],
    ) {
        let n = self.n;
        assert_eq!(
            out.len(),
            n + 1,
            "point_forces_into: one force a link and the end"
        );
        let Law::Morison {
            normal,
            tangential,
            terminal,
        } = &self.law
        else {
            out.fill([0.0; 2]);
            return;
        };
        let (mut vx, mut vd, mut depth) = (0.0, qd[0], y);
        for i in 1..=n {
            let (l, w) = (self.l[i - 1], qd[i]);
            let (gx, gd) = (vx + 0.5 * l * w * c[i], vd - 0.5 * l * w * s[i]);
            out[i - 1] = self
                .link_drag(
                    normal,
                    tangential,
                    i,
                    gx,
                    gd,
                    depth + 0.5 * l * c[i],
                    s[i],
                    c[i],
                )
                .into();
            vx += l * w * c[i];
            vd -= l * w * s[i];
            depth += l * c[i];
        }
        let (wx, wd) = (vx - self.current.at(depth), vd);
        let k = terminal * wx.hypot(wd);
        out[n] = [-k * wx, -k * wd];
    }

    /// [`Hydrodynamics::drag`] from `q` itself: the angles' sines and cosines
    /// are computed (and allocated) only for Morison drag, which needs them.
    pub fn drag_at(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        match self.law {
            Law::Paper(_) => self.drag(q[0], &[], &[], qd, out),
            Law::Morison { .. } => {
                let (s, c) = crate::kernel::trig::angles(q, self.n);
                self.drag(q[0], &s, &c, qd, out);
            }
        }
    }

    /// Morison drag's generalised forces; with `BIAS`, plus the added mass's
    /// velocity terms as [`Hydrodynamics::added_mass_bias`] computes them.
    #[allow(clippy::too_many_arguments)]
    fn morison<const BIAS: bool>(
        &self,
        normal: &[f64],
        tangential: &[f64],
        terminal: f64,
        y: f64,
        s: &[f64],
        c: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) {
        let n = self.n;
        // Forwards to the tip: its velocity and depth.
        let (mut vx, mut vd, mut depth) = (0.0, qd[0], y);
        for i in 1..=n {
            let lw = self.l[i - 1] * qd[i];
            vx += lw * c[i];
            vd -= lw * s[i];
            depth += self.l[i - 1] * c[i];
        }
        // The terminal body: `−½ ρ C_d A |w| w` on its velocity relative to the water.
        let (wx, wd) = (vx - self.current.at(depth), vd);
        let k = terminal * wx.hypot(wd);
        let (mut sx, mut sd) = (-k * wx, -k * wd);
        // The added mass's suffix sums (with `BIAS`).
        let (mut bx, mut bd) = (0.0, 0.0);
        for i in (1..=n).rev() {
            let (l, w) = (self.l[i - 1], qd[i]);
            let (nx, nd) = (c[i], -s[i]);
            // Back up to the link's upper node, then to its centre.
            vx -= l * w * nx;
            vd -= l * w * nd;
            depth -= l * c[i];
            let (gx, gd) = (vx + 0.5 * l * w * nx, vd + 0.5 * l * w * nd);
            let (fx, fd) = self.link_drag(
                normal,
                tangential,
                i,
                gx,
                gd,
                depth + 0.5 * l * c[i],
                s[i],
                c[i],
            );
            out[i] = l * (nx * (0.5 * fx + sx) + nd * (0.5 * fd + sd));
            sx += fx;
            sd += fd;
            if BIAS {
                // As in `added_mass_terms` with `Centripetal::InTheRecursion`.
                let (a, ex, ed) = (self.added[i - 1], s[i], c[i]);
                let (vt, vn) = (gx * ex + gd * ed, gx * nx + gd * nd);
                let (fx, fd, couple) = bias_at(a, w, vt, vn, [ex, ed], [nx, nd]);
                out[i] += l * (nx * (0.5 * fx + bx) + nd * (0.5 * fd + bd)) + couple;
                bx += fx;
                bd += fd;
            }
        }
        out[0] = sd;
        if BIAS {
            out[0] += bd;
        }
    }

    /// Whether any link carries added mass (its velocity terms are then non-zero).
    pub fn has_added_mass(&self) -> bool {
        self.any_added
    }

    /// The added mass's part of `F(q, q̇)`, added to `out`: for link `i`,
    /// `T_a = ½ m^a_i (v_Gi·n_i)² + ½ (m^a_i l_i²/12) θ̇_i²`, whose Euler–Lagrange
    /// velocity terms are the generalised force of
    /// `g_i = m^a_i [(c_Gi·n_i − θ̇_i v_t) n_i − θ̇_i v_n e_i]` at the centre
    /// (`c_Gi` its centripetal acceleration) plus `m^a_i v_n v_t` on `θ_i`
    /// (the Munk moment).
    pub fn added_mass_coriolis(&self, s: &[f64], c: &[f64], qd: &[f64], out: &mut [f64]) {
        self.added_mass_terms(s, c, qd, out, Centripetal::Included)
    }

    /// The generalised forces the articulated-body recursion needs on top of
    /// the links' inertia tensors `m I + m^a n nᵀ`: minus the added mass's
    /// velocity terms other than the centripetal ones, which the recursion's
    /// accelerations already carry. Added to `out`.
    pub fn added_mass_bias(&self, s: &[f64], c: &[f64], qd: &[f64], out: &mut [f64]) {
        self.added_mass_terms(s, c, qd, out, Centripetal::InTheRecursion)
    }

    fn added_mass_terms(
        &self,
        s: &[f64],
        c: &[f64],
        qd: &[f64],
        out: &mut [f64],
        centripetal: Centripetal,
    ) {
        if !self.any_added {
            return;
        }
        let n = self.n;
        let (mut vx, mut vd) = (0.0, qd[0]);
        let (mut ax, mut ad) = (0.0, 0.0);
        for i in 1..=n {
            let (lw, lw2) = (self.l[i - 1] * qd[i], self.l[i - 1] * qd[i] * qd[i]);
            vx += lw * c[i];
            vd -= lw * s[i];
            ax -= lw2 * s[i];
            ad -= lw2 * c[i];
        }
        let (mut sx, mut sd) = (0.0, 0.0);
        for i in (1..=n).rev() {
            let (l, w, a) = (self.l[i - 1], qd[i], self.added[i - 1]);
            let (ex, ed, nx, nd) = (s[i], c[i], c[i], -s[i]);
            vx -= l * w * nx;
            vd -= l * w * nd;
            ax += l * w * w * ex;
            ad += l * w * w * ed;
            let (gx, gd) = (vx + 0.5 * l * w * nx, vd + 0.5 * l * w * nd);
            let (vt, vn) = (gx * ex + gd * ed, gx * nx + gd * nd);
            let (fx, fd, couple) = if centripetal == Centripetal::Included {
                // Centripetal acceleration of the centre, along n.
                let cn = (ax - 0.5 * l * w * w * ex) * nx + (ad - 0.5 * l * w * w * ed) * nd;
                let along_n = a * (cn - w * vt);
                let along_e = -a * w * vn;
                (
                    along_n * nx + along_e * ex,
                    along_n * nd + along_e * ed,
                    a * vn * vt,
                )
            } else {
                bias_at(a, w, vt, vn, [ex, ed], [nx, nd])
            };
            out[i] += l * (nx * (0.5 * fx + sx) + nd * (0.5 * fd + sd)) + couple;
            sx += fx;
            sd += fd;
        }
        out[0] += sd;
    }

    /// The added mass's part of `I(q)`, added to `out` (row-major, `n + 1`
    /// square): `Σ_i m^a_i J_i J_iᵀ + diag(m^a_i l_i²/12)`, with `J_i` the
    /// Jacobian of `v_Gi·n_i`, summed in O(n²) through the suffix sums
    /// `A_k = Σ_{i>k} m^a_i`, `P_k = Σ_{i>k} m^a_i cos 2θ_i`, `R_k = Σ_{i>k} m^a_i sin 2θ_i`.
    pub fn added_mass_matrix(&self, s: &[f64], c: &[f64], out: &mut [f64]) {
        let n = self.n;
        let d = n + 1;
        // a[k] = A_k, p[k] = P_k, r[k] = R_k for k = 0..=n.
        let mut a = vec![0.0; d];
        let mut p = vec![0.0; d];
        let mut r = vec![0.0; d];
        for k in (0..n).rev() {
            let (ai, si, ci) = (self.added[k], s[k + 1], c[k + 1]);
            a[k] = a[k + 1] + ai;
            p[k] = p[k + 1] + ai * (ci * ci - si * si);
            r[k] = r[k + 1] + ai * (2.0 * si * ci);
        }
        out[0] += 0.5 * (a[0] - p[0]);
        for k in 1..=n {
            let lk = self.l[k - 1];
            let b = a[k] + self.added[k - 1];
            let v = -0.5 * lk * (b * s[k] + r[k] * c[k] - p[k] * s[k]);
            out[k] += v;
            out[k * d] += v;
            let (c2, s2) = (c[k] * c[k] - s[k] * s[k], 2.0 * s[k] * c[k]);
            out[k * d + k] +=
                lk * lk * (0.5 * (a[k] + p[k] * c2 + r[k] * s2) + self.added[k - 1] / 3.0);
            for j in 1..k {
                let lj = self.l[j - 1];
                let cos_diff = c[j] * c[k] + s[j] * s[k];
                let cos_sum = c[j] * c[k] - s[j] * s[k];
                let sin_sum = s[j] * c[k] + c[j] * s[k];
                let v = 0.5 * lj * lk * (b * cos_diff + p[k] * cos_sum + r[k] * sin_sum);
                out[j * d + k] += v;
                out[k * d + j] += v;
            }
        }
    }
}

/// The added mass's velocity force at a link centre without its centripetal
/// part, `m^a θ̇ (v_t n + v_n e)`, and the Munk couple `−m^a v_n v_t`: what
/// [`Hydrodynamics::added_mass_bias`] and the fused sweep of
/// [`Hydrodynamics::applied`] both add, for the link's mass `a`, rate `w`,
/// centre velocity `(v_t, v_n)` along `e` and `n`.
#[inline]
fn bias_at(a: f64, w: f64, vt: f64, vn: f64, e: [f64; 2], n: [f64; 2]) -> (f64, f64, f64) {
    let (along_n, along_e) = (a * w * vt, a * w * vn);
    (
        along_n * n[0] + along_e * e[0],
        along_n * n[1] + along_e * e[1],
        -a * vn * vt,
    )
}

/// Whether the added mass's velocity terms include the centripetal ones: the
/// dense `F(q, q̇)` does; the recursion's accelerations already carry them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Centripetal {
    /// All of the velocity terms (the dense `F`).
    Included,
    /// Without the centripetal part, which the recursion carries.
    InTheRecursion,
}
