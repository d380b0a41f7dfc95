//! The stability of a spatial equilibrium: no static divergence along the
//! motions the anchor allows.

use nalgebra::DMatrix;

use super::problem::{Problem, State, unit};
use crate::space::vec3::{V3, dot, scale, sym_add_rank1, sym_identity, sym_mul};

/// A symmetric 3×3 matrix as [`crate::space::vec3`] stores it.
type Sym3 = [f64; 6];

fn sym_sum(a: Sym3, b: Sym3, k: f64) -> Sym3 {
    std::array::from_fn(|i| a[i] + k * b[i])
}

impl Problem {
    /// The unknowns' columns without the reaction: two rotations per link
    /// and the heave.
    fn motions(&self) -> usize {
        2 * self.n() + usize::from(self.y_free)
    }

    /// Whether `s` (an equilibrium) is stable. The stiffness `K = −∂Q/∂x` on
    /// the motions `x` (tangent rotations, heave) with `λ` held, restricted
    /// to those that keep the end at the anchor (`Z`, the null space of the
    /// end's Jacobian). In still water it is symmetric: stable is `Zᵀ K Z`
    /// positive definite. In a current the drag is no potential's, and stable
    /// means every eigenvalue of `(Zᵀ M Z)⁻¹ Zᵀ K Z` has a positive real part.
    pub(super) fn stable(&self, s: &State) -> bool {
        let basis = self.basis(s);
        let m = self.motions();
        let full = self.jacobian(s, &basis);
        // The scaled rows back to forces: −∂Q/∂x.
        let mut k = DMatrix::zeros(m, m);
        for r in 0..m {
            let row_scale = if r < 2 * self.n() {
                self.force_scale * self.k.l[r / 2]
            } else {
                self.force_scale
            };
            for c in 0..m {
                k[(r, c)] = -full[(r, c)] * row_scale;
            }
        }
        let z = self.anchor.map(|_| {
            let length: f64 = self.k.l.iter().sum();
            // The end's Jacobian: the constraint rows, unscaled, transposed.
            let ct = DMatrix::from_fn(m, 3, |r, c| full[(m + c, r)] * length);
            let qr = ct.qr();
            let mut qt = DMatrix::identity(m, m);
            qr.q_tr_mul(&mut qt);
            qt.rows(3, m - 3).transpose()
        });
        let reduce = |a: &DMatrix<f64>| match &z {
            Some(z) => z.transpose() * a * z,
            None => a.clone(),
        };
        let kr = reduce(&k);
        if kr.nrows() == 0 {
            return true;
        }
        if !self.k.any_current {
            let sym = (&kr + kr.transpose()) * 0.5;
            return sym.cholesky().is_some();
        }
        let mr = reduce(&self.mass(s, &basis));
        let Some(a) = mr.cholesky().map(|c| c.solve(&kr)) else {
            return false;
        };
        a.complex_eigenvalues().iter().all(|e| e.re > 0.0)
    }

    /// Whether `s` is on the branch a continuation step may reach: no node
    /// sunk more than ten times its own weight's penetration (and 1 mm) into
    /// the bed, no joint folded past 170°. Newton's full steps can land on a
    /// far root, balanced but not the line's (a mooring 150 m out in 1 m/s
    /// of cross current, on the softened bed: nodes 36 m deep, a joint at
    /// 172°, the anchor's reaction 5e5 N), which the softened beds, left
    /// unchecked for stability, would otherwise pass on.
    pub(super) fn plausible(&self, s: &State) -> bool {
        let n = self.n();
        let folded = (1..n).any(|j| {
            let (a, b) = (
                unit(&s.q[3 * j..3 * j + 3]),
                unit(&s.q[3 * j + 3..3 * j + 6]),
            );
            dot(a, b) < (170f64).to_radians().cos()
        });
        if folded {
            return false;
        }
        let Some(bed) = &self.k.seabed else {
            return true;
        };
        let mut nodes = vec![[0.0; 3]; n + 1];
        crate::space::node_positions(&self.params, &s.q, &mut nodes);
        (1..=n).all(|j| {
            let below = if j < n {
                self.k.weight[j]
            } else {
                self.k.end_weight
            };
            let weight = 0.5 * (self.k.weight[j - 1] + below);
            let sink = weight / (bed.stiffness * self.k.node_area[j - 1]);
            bed.penetration(nodes[j]) <= 10.0 * sink + 1e-3
        })
    }

    /// The inertia on the motions: `Σ J_pᵀ A_p J_p` over the link centres
    /// (mass, and added mass normal to the link) and a free end's body, the
    /// links' rotary inertia about their centres, and the platform's mass.
    /// An anchored end does not move on the allowed motions: its body is
    /// left out, as its 8e8 kg would only carry rounding into the rest.
    fn mass(&self, s: &State, basis: &[(V3, V3)]) -> DMatrix<f64> {
        let (n, m) = (self.n(), self.motions());
        let k = &self.k;
        let point = |j: usize| {
            let e = unit(&s.q[3 * j + 3..3 * j + 6]);
            sym_add_rank1(sym_identity(k.m_normal[j]), -k.added[j], e)
        };
        let end = if self.anchor.is_some() {
            [0.0; 6]
        } else {
            sym_identity(k.end_mass)
        };
        // below[j] = Σ_{i > j} A_i + A_end.
        let mut below = vec![end; n];
        for j in (0..n.saturating_sub(1)).rev() {
            below[j] = sym_sum(below[j + 1], point(j + 1), 1.0);
        }
        // Each column's velocity direction at the points it moves: l_j n_jβ
        // for a link (full below it, half at its own centre), −ẑ for the heave.
        let column = |c: usize| -> (usize, V3) {
            if c < 2 * n {
                let (n1, n2) = basis[c / 2];
                (
                    c / 2,
                    scale(k.l[c / 2], if c.is_multiple_of(2) { n1 } else { n2 }),
                )
            } else {
                (usize::MAX, [0.0, 0.0, -1.0])
            }
        };
        let mut mass = DMatrix::zeros(m, m);
        for a in 0..m {
            let (ja, ua) = column(a);
            for b in a..m {
                let (jb, ub) = column(b);
                let value = if ja == usize::MAX {
                    // The heave moves every point fully.
                    let all = sym_sum(below[0], point(0), 1.0);
                    if jb == usize::MAX {
                        dot(ua, sym_mul(all, ua)) + self.params.platform.mass
                    } else {
                        dot(ua, sym_mul(sym_sum(below[jb], point(jb), 0.5), ub))
                    }
                } else if jb == usize::MAX {
                    dot(ub, sym_mul(sym_sum(below[ja], point(ja), 0.5), ua))
                } else if ja < jb {
                    dot(ua, sym_mul(sym_sum(below[jb], point(jb), 0.5), ub))
                } else {
                    let rotary = if a == b { k.inertia_top[ja] / 4.0 } else { 0.0 };
                    dot(ua, sym_mul(sym_sum(below[ja], point(ja), 0.25), ub)) + rotary
                };
                mass[(a, b)] = value;
                mass[(b, a)] = value;
            }
        }
        mass
    }
}
