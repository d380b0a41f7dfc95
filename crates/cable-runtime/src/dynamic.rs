//! MODEL.md's algorithms as loops, for an `n` chosen at run time.

use crate::coefficients::Coefficients;
use crate::model::CableModel;
use crate::params::{CableParams, ParamError};

/// A cable model for any number of links: the fallback for sizes not compiled
/// in, and the baseline the generated models are measured against.
#[derive(Debug, Clone)]
pub struct DynamicCable {
    params: CableParams,
    c: Coefficients,
}

impl DynamicCable {
    /// The coefficients in use.
    pub fn coefficients(&self) -> &Coefficients {
        &self.c
    }
}

/// Fills the tridiagonal pattern shared by `C` and `K`: platform entry `p`,
/// joint values `j` (joint 1 at the hang-off).
fn joint_matrix(p: f64, j: &[f64], out: &mut [f64]) {
    let n = j.len();
    let d = n + 1;
    out[..d * d].fill(0.0);
    out[0] = p;
    for i in 1..=n {
        let below = if i < n { j[i] } else { 0.0 };
        out[i * d + i] = j[i - 1] + below;
        if i < n {
            out[i * d + i + 1] = -j[i];
            out[(i + 1) * d + i] = -j[i];
        }
    }
}

impl CableModel for DynamicCable {
    fn new(params: &CableParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(DynamicCable {
            params: params.clone(),
            c: Coefficients::new(params),
        })
    }

    fn params(&self) -> &CableParams {
        &self.params
    }

    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
        let (n, c) = (self.c.n, &self.c);
        let d = n + 1;
        out[0] = c.i00;
        for i in 1..=n {
            let (si, ci) = q[i].sin_cos();
            out[i] = -c.alpha_l[i - 1] * si;
            out[i * d] = out[i];
            out[i * d + i] = c.diag[i - 1];
            for j in i + 1..=n {
                let (sj, cj) = q[j].sin_cos();
                let v = c.alpha_ll[(i - 1) * n + j - 1] * (ci * cj + si * sj);
                out[i * d + j] = v;
                out[j * d + i] = v;
            }
        }
    }

    fn damping(&self, out: &mut [f64]) {
        joint_matrix(self.c.c_m, &self.c.c, out)
    }

    fn stiffness(&self, out: &mut [f64]) {
        joint_matrix(self.c.k_m, &self.c.k, out)
    }

    fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let (n, c) = (self.c.n, &self.c);
        out[0] = -(1..=n)
            .map(|k| c.alpha_l[k - 1] * q[k].cos() * qd[k] * qd[k])
            .sum::<f64>();
        for i in 1..=n {
            out[i] = (1..=n)
                .filter(|&j| j != i)
                .map(|j| c.alpha_ll[(i - 1) * n + j - 1] * (q[i] - q[j]).sin() * qd[j] * qd[j])
                .sum();
        }
    }

    fn gravity(&self, q: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
        for i in 1..=self.c.n {
            out[i] = self.c.gravity_l[i - 1] * q[i].sin();
        }
    }

    fn drag(&self, qd: &[f64], out: &mut [f64]) {
        out[0] = 0.0;
        for i in 1..=self.c.n {
            out[i] = -self.c.drag[i - 1] * qd[i] * qd[i].abs();
        }
    }

    /// The articulated-body recursion for a planar chain on a heaving base.
    ///
    /// Backward, from the tip: the force the chain below node `P_{i−1}` exerts on
    /// it is `A_i a_{i−1} + b_i`, with `A` a symmetric 2×2 articulated inertia.
    /// Forward, from the platform: `ÿ`, then each `θ̈_i` and node acceleration.
    /// Generalised forces other than inertia (springs, dampers, wet gravity, drag)
    /// act as couples on the links and a force on the platform.
    fn accelerations(&self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
        let (n, c) = (self.c.n, &self.c);
        let mut links = Vec::with_capacity(n);
        for i in 0..n {
            let (s, co) = q[i + 1].sin_cos();
            links.push((s, co));
        }
        // Joint moments: spring and damper of joint i (θ_0 = 0: the vertical).
        let joint = |i: usize| {
            let (th_up, w_up) = if i == 0 { (0.0, 0.0) } else { (q[i], qd[i]) };
            c.k[i] * (q[i + 1] - th_up) + c.c[i] * (qd[i + 1] - w_up)
        };
        let mut below_moment = 0.0;
        let mut rec = vec![Step::default(); n];
        let mut a = Sym2 {
            xx: c.m_c,
            xd: 0.0,
            dd: c.m_c,
        };
        let mut b = [0.0, 0.0];
        for i in (0..n).rev() {
            let (s, co) = links[i];
            let w = qd[i + 1];
            let jm = joint(i);
            let moment = -c.drag[i] * w * w.abs() - c.gravity_l[i] * s - jm + below_moment;
            below_moment = jm;
            let l = c.l[i];
            let e = [s, co];
            let nv = [co, -s];
            let an = a.mul(nv);
            let ae = a.mul(e);
            let d = c.m_l2_third[i] + l * l * dot(nv, an);
            let beta = moment - l * dot(nv, b) + l * l * w * w * dot(nv, ae);
            let h = [
                c.m_l_half[i] * nv[0] + l * an[0],
                c.m_l_half[i] * nv[1] + l * an[1],
            ];
            let inv_d = 1.0 / d;
            let w2 = w * w;
            b = [
                b[0] + h[0] * beta * inv_d - w2 * (c.m_l_half[i] * e[0] + l * ae[0]),
                b[1] + h[1] * beta * inv_d - w2 * (c.m_l_half[i] * e[1] + l * ae[1]),
            ];
            a = Sym2 {
                xx: a.xx + c.m[i] - h[0] * h[0] * inv_d,
                xd: a.xd - h[0] * h[1] * inv_d,
                dd: a.dd + c.m[i] - h[1] * h[1] * inv_d,
            };
            rec[i] = Step { h, beta, inv_d };
        }
        // Joint 1's moment acts on the platform too, which cannot rotate.
        let platform = self.params.platform.forcing.force(t) - c.c_m * qd[0] - c.k_m * q[0];
        let ydd = (platform - b[1]) / (c.platform_mass + a.dd);
        qdd[0] = ydd;
        let mut acc = [0.0, ydd];
        for i in 0..n {
            let (s, co) = links[i];
            let Step { h, beta, inv_d } = rec[i];
            let thdd = (beta - dot(h, acc)) * inv_d;
            qdd[i + 1] = thdd;
            let (l, w2) = (c.l[i], qd[i + 1] * qd[i + 1]);
            acc = [
                acc[0] + l * (thdd * co - w2 * s),
                acc[1] + l * (-thdd * s - w2 * co),
            ];
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Step {
    h: [f64; 2],
    beta: f64,
    inv_d: f64,
}

#[derive(Debug, Clone, Copy)]
struct Sym2 {
    xx: f64,
    xd: f64,
    dd: f64,
}

impl Sym2 {
    fn mul(&self, v: [f64; 2]) -> [f64; 2] {
        [
            self.xx * v[0] + self.xd * v[1],
            self.xd * v[0] + self.dd * v[1],
        ]
    }
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
