//! The spatial static problem at one point of the continuation: its
//! residual, its Jacobian by central differences, and Newton's method.

use nalgebra::{DMatrix, DVector};

use crate::model::params::CableParams;
use crate::space::Coefficients3;
use crate::space::dynamic::PER_LINK;
use crate::space::vec3::{V3, add, axpy, cross, dot, norm, scale, sub, tangent_basis};

/// An iterate: the state `q = [P_0, e_1..e_n]` and the anchor's reaction
/// `λ` on the cable's end (zero for a free end).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct State {
    pub(super) q: Vec<f64>,
    pub(super) lam: V3,
}

/// What the loads at rest give at a state: per link the generalised force on
/// its direction, the force each joint carries, the pull on the hang-off.
#[derive(Debug, Clone)]
pub(super) struct Loads {
    /// `Q_i`, N m per unit rotation: `l_i S_i + (l_i/2) F_i + τ_i × e_i`.
    pub(super) moment: Vec<V3>,
    /// `S_i`: the loads on links `i..n`, the end body and `λ`; the part above
    /// joint `i − 1` pulls on the part below with `−S_i`.
    pub(super) below: Vec<V3>,
}

/// The problem at one point of the path: the coefficients, the anchor, and
/// which unknowns there are.
pub(super) struct Problem {
    pub(super) k: Coefficients3,
    pub(super) params: CableParams,
    pub(super) anchor: Option<V3>,
    /// Whether the heave `y = −z_{P0}` is solved for.
    pub(super) y_free: bool,
    /// The force scale of the moment rows, N (fixed during a solve).
    pub(super) force_scale: f64,
}

impl Problem {
    pub(super) fn new(params: CableParams, anchor: Option<V3>, y_free: bool) -> Self {
        let k = Coefficients3::new(&params);
        Problem {
            k,
            params,
            anchor,
            y_free,
            force_scale: 1.0,
        }
    }

    pub(super) fn n(&self) -> usize {
        self.k.n
    }

    /// Unknowns: two tangent rotations per link, the heave, the reaction.
    pub(super) fn unknowns(&self) -> usize {
        2 * self.n() + usize::from(self.y_free) + if self.anchor.is_some() { 3 } else { 0 }
    }

    /// The loads at rest (`q̇ = 0`): wet weight, joint springs, drag in the
    /// current, the seabed's push (friction is zero at rest).
    pub(super) fn loads(&self, s: &State) -> Loads {
        let n = self.n();
        let rest = vec![0.0; 3 * (n + 1)];
        // The thread's scratch, as the dynamics' recursion takes it: the
        // Jacobian's differences call this 2 (2n + 4) times.
        crate::kernel::scratch::with(PER_LINK * n, |scratch| {
            let mut sw = crate::space::dynamic::Sweeps::split(&self.k, n, scratch);
            let end = crate::space::applied::sweep(&self.k, n, &s.q, &rest, &mut sw.applied);
            let get = crate::space::applied::get;
            let mut moment = vec![[0.0; 3]; n];
            let mut below = vec![[0.0; 3]; n];
            let mut acc = add(end, s.lam);
            for j in (0..n).rev() {
                let (f, tau, e) = (
                    get(sw.applied.force, n, j),
                    get(sw.applied.couple, n, j),
                    get(sw.applied.e, n, j),
                );
                let l = self.k.l[j];
                moment[j] = add(axpy(scale(l, acc), 0.5 * l, f), cross(tau, e));
                acc = add(acc, f);
                below[j] = acc;
            }
            Loads { moment, below }
        })
    }

    /// The end node `P_n`.
    pub(super) fn end(&self, q: &[f64]) -> V3 {
        let mut p = [q[0], q[1], q[2]];
        for j in 0..self.n() {
            p = axpy(p, self.k.l[j], unit(&q[3 * j + 3..3 * j + 6]));
        }
        p
    }

    /// The residual, scaled: each link's tangent moments (in `basis`,
    /// transported to the state's direction) over `F l_i`, the heave's
    /// balance over `F`, the end's distance from the anchor over `L`.
    pub(super) fn residual(&self, s: &State, basis: &[(V3, V3)]) -> Vec<f64> {
        let loads = self.loads(s);
        let mut r = Vec::with_capacity(self.unknowns());
        for (j, (m, &(n1, n2))) in loads.moment.iter().zip(basis).enumerate() {
            let e = unit(&s.q[3 * j + 3..3 * j + 6]);
            let scale_j = self.force_scale * self.k.l[j];
            for b in [n1, n2] {
                // n − (n·e) e: the basis carried to e, smooth in e.
                r.push(dot(axpy(b, -dot(b, e), e), *m) / scale_j);
            }
        }
        if self.y_free {
            let pull = loads.below.first().copied().unwrap_or(s.lam);
            let y = -s.q[2];
            let heave = -self.params.platform.stiffness * y - self.k.total_weight - pull[2];
            r.push(heave / self.force_scale);
        }
        if let Some(a) = self.anchor {
            let length: f64 = self.k.l.iter().sum();
            let d = sub(self.end(&s.q), a);
            r.extend(d.iter().map(|v| v / length));
        }
        r
    }

    /// `s` moved by `dx` in the unknowns' coordinates about `basis`.
    pub(super) fn moved(&self, s: &State, basis: &[(V3, V3)], dx: &[f64]) -> State {
        let n = self.n();
        let mut t = s.clone();
        for (j, &(n1, n2)) in basis.iter().enumerate() {
            let e = unit(&s.q[3 * j + 3..3 * j + 6]);
            let e = unit(&axpy(axpy(e, dx[2 * j], n1), dx[2 * j + 1], n2));
            t.q[3 * j + 3..3 * j + 6].copy_from_slice(&e);
        }
        let mut i = 2 * n;
        if self.y_free {
            t.q[2] -= dx[i];
            i += 1;
        }
        if self.anchor.is_some() {
            for c in 0..3 {
                t.lam[c] += dx[i + c] * self.force_scale;
            }
        }
        t
    }

    /// The tangent bases of a state's directions.
    pub(super) fn basis(&self, s: &State) -> Vec<(V3, V3)> {
        (0..self.n())
            .map(|j| tangent_basis(unit(&s.q[3 * j + 3..3 * j + 6])))
            .collect()
    }

    /// `∂r/∂x` by central differences (`r` of [`Problem::residual`]).
    pub(super) fn jacobian(&self, s: &State, basis: &[(V3, V3)]) -> DMatrix<f64> {
        let m = self.unknowns();
        let mut jac = DMatrix::zeros(m, m);
        let mut dx = vec![0.0; m];
        for c in 0..m {
            let h = 1e-6;
            dx[c] = h;
            let plus = self.residual(&self.moved(s, basis, &dx), basis);
            dx[c] = -h;
            let minus = self.residual(&self.moved(s, basis, &dx), basis);
            dx[c] = 0.0;
            for r in 0..m {
                jac[(r, c)] = (plus[r] - minus[r]) / (2.0 * h);
            }
        }
        jac
    }

    /// The force scale of the moment rows: the cable's wet weight, the
    /// reaction, and the drag of the current on the cable broadside.
    pub(super) fn set_force_scale(&mut self, s: &State) {
        let u = self.k.current.0.abs() + self.k.current.1.abs() * self.k.l.iter().sum::<f64>();
        let drag: f64 = self.k.normal_drag.iter().sum::<f64>() * u * u;
        self.force_scale = self.k.total_weight.abs() + norm(s.lam) + drag + 1e-12;
    }

    /// Newton's method from `s`: first [`FULL_STEPS`] full steps, then from
    /// the best point they reached a backtracking line search. The state
    /// where the scaled residual's largest entry is below `tolerance` and
    /// the iterations it took, or the smallest residual reached.
    ///
    /// Full steps first, because the seabed's stiffness makes the residual
    /// a poor merit function: a step that turns the suspended part out of
    /// its plane moves the grounded nodes by the rotations' second order,
    /// and a centimetre into the bed outweighs the whole step's gain, so a
    /// line search creeps (steps of 1/256) where the linear spring's error
    /// is gone after one more full step.
    pub(super) fn newton(
        &mut self,
        mut s: State,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(State, usize, f64), (f64, usize)> {
        self.set_force_scale(&s);
        let mut basis = self.basis(&s);
        let mut r = self.residual(&s, &basis);
        let mut best = (l2(&r), s.clone());
        let mut lowest = (max_abs(&r), s.clone());
        // Within FLOOR of the tolerance, a solve that can no longer descend
        // has met the residual's rounding floor (the bed's node springs under
        // positions of 100 m, 200 links): it is converged.
        let floor = |lowest: (f64, State), iterations: usize| {
            if lowest.0 <= FLOOR * tolerance {
                Ok((lowest.1, iterations, lowest.0))
            } else {
                Err((lowest.0, iterations))
            }
        };
        for it in 0..max_iterations {
            let size = max_abs(&r);
            if size < lowest.0 {
                lowest = (size, s.clone());
            }
            if size <= tolerance {
                return Ok((s, it, size));
            }
            if it == FULL_STEPS && best.0 < l2(&r) {
                s = best.1.clone();
                basis = self.basis(&s);
                r = self.residual(&s, &basis);
            }
            let jac = self.jacobian(&s, &basis);
            let Some(dx) = jac.lu().solve(&-DVector::from_column_slice(&r)) else {
                return Err((max_abs(&r), it));
            };
            let norm0 = l2(&r);
            let mut alpha = 1.0;
            loop {
                let step: Vec<f64> = dx.iter().map(|v| alpha * v).collect();
                let t = self.moved(&s, &basis, &step);
                let tb = self.basis(&t);
                let rt = self.residual(&t, &tb);
                let finite = rt.iter().all(|v| v.is_finite());
                let norm = l2(&rt);
                if finite && (it < FULL_STEPS || norm <= (1.0 - 1e-4 * alpha) * norm0) {
                    if norm < best.0 {
                        best = (norm, t.clone());
                    }
                    (s, basis, r) = (t, tb, rt);
                    break;
                }
                alpha *= 0.5;
                if alpha < 1e-4 {
                    return floor(lowest, it + 1);
                }
            }
        }
        let size = max_abs(&r);
        if size < lowest.0 {
            lowest = (size, s);
        }
        floor(lowest, max_iterations)
    }
}

/// Newton's full steps before its line search (see [`Problem::newton`]).
const FULL_STEPS: usize = 8;

/// How far above the tolerance a stalled Newton solve is taken as converged,
/// as in the planar solve.
const FLOOR: f64 = 4.0;

/// `v / |v|` of a 3-slice.
pub(super) fn unit(v: &[f64]) -> V3 {
    let v = [v[0], v[1], v[2]];
    scale(1.0 / norm(v), v)
}

pub(super) fn max_abs(r: &[f64]) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn l2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum::<f64>().sqrt()
}
