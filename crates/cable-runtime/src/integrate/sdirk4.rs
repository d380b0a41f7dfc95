//! SDIRK4: Hairer and Wanner's five-stage, L-stable, stiffly accurate
//! singly diagonally implicit Runge–Kutta method of order 4 with an embedded
//! solution of order 3 (*Solving ODEs II*, Table IV.6.5, `γ = 1/4`), for
//! stiff problems: the seabed's contact springs and dampers put eigenvalues
//! of −10³…−10⁴ s⁻¹ into a cable that otherwise moves on seconds, and an
//! explicit method must resolve them.
//!
//! Each stage solves `Y_i = y + h Σ_{j<i} a_ij k_j + hγ f(Y_i)` by simplified
//! Newton iterations with one factorisation of `I − hγJ` per step size. `J`
//! comes from forward differences and is kept across steps while Newton
//! converges fast (the method needs `J` only for convergence, not for its
//! order); a step whose iterations fail refreshes it. The error estimate is
//! filtered through `(I − hγJ)⁻¹` (Hairer's stiff estimate, here applied
//! twice), so stiff components that decay do not shrink the step. Frames come from the cubic
//! Hermite interpolant through the step's ends (3rd order).

use super::adaptive::Scheme;
use super::newton::Newton;
use super::settings::Adaptive;
use super::system::System;

const GAMMA: f64 = 0.25;
const C: [f64; 5] = [0.25, 0.75, 11.0 / 20.0, 0.5, 1.0];
/// `a_ij` below the diagonal, row by row.
const A: [&[f64]; 5] = [
    &[],
    &[0.5],
    &[17.0 / 50.0, -1.0 / 25.0],
    &[371.0 / 1360.0, -137.0 / 2720.0, 15.0 / 544.0],
    &[25.0 / 24.0, -49.0 / 48.0, 125.0 / 16.0, -85.0 / 12.0],
];
/// `b − b̂`: `b` is the last row of `A` with `γ` (stiffly accurate), `b̂` the
/// embedded third-order weights `(59/48, −17/96, 225/32, −85/12, 0)`.
const E: [f64; 5] = [
    25.0 / 24.0 - 59.0 / 48.0,
    -49.0 / 48.0 + 17.0 / 96.0,
    125.0 / 16.0 - 225.0 / 32.0,
    0.0,
    0.25,
];
/// Newton iterations per stage before the step is given up.
const MAX_ITERATIONS: usize = 7;
/// Newton stops when its estimated remaining error is this fraction of the
/// tolerance (Hairer's `fnewt`).
const KAPPA: f64 = 0.03;

pub(super) struct Sdirk4 {
    n: usize,
    /// Block 0: `f(t, y)`; blocks 1..=5: the stages' `k_i`.
    k: Vec<f64>,
    newton: Option<Newton>,
    /// `J` was formed at the current step's start.
    fresh: bool,
    /// The last step's iterations were slow: form `J` anew.
    stale: bool,
    base: Vec<f64>,
    stage: Vec<f64>,
    delta: Vec<f64>,
    err: Vec<f64>,
    evals: u64,
    /// The accepted step's `(h, y_new)`, for the interpolant.
    dense_h: f64,
    dense_end: Vec<f64>,
}

impl Sdirk4 {
    fn weighted_norm(&self, v: &[f64], y: &[f64], tol: &Adaptive) -> f64 {
        let sum: f64 = v
            .iter()
            .zip(y)
            .map(|(d, yv)| (d / (tol.atol + tol.rtol * yv.abs())).powi(2))
            .sum();
        (sum / self.n as f64).sqrt()
    }

    /// Solves stage `i` into `self.stage` and its `k_i` into block `i + 1`;
    /// `None` if Newton does not converge, else its iteration count.
    #[allow(clippy::too_many_arguments)]
    fn stage<S: System + ?Sized>(
        &mut self,
        system: &S,
        newton: &mut Newton,
        i: usize,
        t: f64,
        h: f64,
        y: &[f64],
        tol: &Adaptive,
    ) -> Option<usize> {
        let n = self.n;
        let hg = h * GAMMA;
        self.base.copy_from_slice(y);
        for (j, &a) in A[i].iter().enumerate() {
            let kj = &self.k[(j + 1) * n..(j + 2) * n];
            for (b, &kv) in self.base.iter_mut().zip(kj) {
                *b += h * a * kv;
            }
        }
        // Start from the latest derivative.
        let guess = i * n;
        for ((s, &b), &kv) in self
            .stage
            .iter_mut()
            .zip(&self.base)
            .zip(&self.k[guess..guess + n])
        {
            *s = b + hg * kv;
        }
        let (mut previous, mut rate) = (f64::NAN, f64::NAN);
        for iteration in 1..=MAX_ITERATIONS {
            system.rhs(t + C[i] * h, &self.stage, &mut self.delta);
            self.evals += 1;
            // −g = base + hγ f(Y) − Y.
            for ((d, &b), &s) in self.delta.iter_mut().zip(&self.base).zip(&self.stage) {
                *d = b + hg * *d - s;
            }
            newton.solve(&mut self.delta);
            for (s, &d) in self.stage.iter_mut().zip(&self.delta) {
                *s += d;
            }
            let size = self.weighted_norm(&self.delta, y, tol);
            if !size.is_finite() {
                return None;
            }
            if iteration > 1 {
                rate = size / previous;
                if rate >= 0.9 {
                    return None;
                }
            }
            let remaining = if rate.is_nan() {
                size
            } else {
                rate / (1.0 - rate) * size
            };
            if remaining <= KAPPA || size <= 1e-3 * KAPPA {
                let k = &mut self.k[(i + 1) * n..(i + 2) * n];
                for ((kv, &s), &b) in k.iter_mut().zip(&self.stage).zip(&self.base) {
                    *kv = (s - b) / hg;
                }
                return Some(iteration);
            }
            previous = size;
        }
        None
    }

    /// Every stage of a step of `h`, with `newton` factored for it; the most
    /// iterations a stage took, or `None`.
    fn stages<S: System + ?Sized>(
        &mut self,
        system: &S,
        newton: &mut Newton,
        t: f64,
        h: f64,
        y: &[f64],
        tol: &Adaptive,
    ) -> Option<usize> {
        if newton.factored != h * GAMMA && !newton.factor(h * GAMMA) {
            return None;
        }
        let mut most = 0;
        for i in 0..5 {
            most = most.max(self.stage(system, newton, i, t, h, y, tol)?);
        }
        Some(most)
    }
}

impl Scheme for Sdirk4 {
    const EXPONENT: f64 = 0.25;
    const BETA: f64 = 0.0;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 6.0;
    const ORDER: f64 = 4.0;
    const STEP_EVALS: u64 = 0;
    const DENSE_EVALS: u64 = 0;

    fn new(n: usize) -> Self {
        Sdirk4 {
            n,
            k: vec![0.0; 6 * n],
            newton: None,
            fresh: false,
            stale: true,
            base: vec![0.0; n],
            stage: vec![0.0; n],
            delta: vec![0.0; n],
            err: vec![0.0; n],
            evals: 0,
            dense_h: 0.0,
            dense_end: vec![0.0; n],
        }
    }

    fn f0(&mut self) -> &mut [f64] {
        &mut self.k[..self.n]
    }

    fn f_new(&self) -> &[f64] {
        &self.k[5 * self.n..]
    }

    fn stages(&self) -> (&[f64], &[f64]) {
        (&self.k[self.n..], &C)
    }

    fn take_evals(&mut self) -> u64 {
        std::mem::take(&mut self.evals)
    }

    fn attempt<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
        tol: &Adaptive,
    ) -> f64 {
        let n = self.n;
        let mut newton = self.newton.take().unwrap_or_else(|| Newton::new(system));
        if self.stale && !self.fresh {
            self.evals += newton.jacobian(system, t, y);
            self.fresh = true;
        }
        let mut most = self.stages(system, &mut newton, t, h, y, tol);
        if most.is_none() && !self.fresh {
            // An old J may be what failed: form it here and try once more.
            self.evals += newton.jacobian(system, t, y);
            self.fresh = true;
            most = self.stages(system, &mut newton, t, h, y, tol);
        }
        let Some(most) = most else {
            self.newton = Some(newton);
            self.stale = true;
            return f64::INFINITY;
        };
        self.stale = most > 3;
        // Stiffly accurate: y_new is the last stage.
        y_new.copy_from_slice(&self.stage);
        self.err.fill(0.0);
        for (s, &e) in E.iter().enumerate() {
            let ks = &self.k[(s + 1) * n..(s + 2) * n];
            for (v, &kv) in self.err.iter_mut().zip(ks) {
                *v += h * e * kv;
            }
        }
        // Filtered twice: the embedded solution is not L-stable
        // (R̂(∞) = 10/3), so the transients of stiff components leak into
        // `e`; one filter leaves 0.1–0.2 of them at |hλ| = 10…100, and the
        // step would shrink to resolve what the method damps anyway.
        newton.solve(&mut self.err);
        if std::env::var_os("ONCE").is_none() {
            newton.solve(&mut self.err);
        }
        let sum: f64 = (0..n)
            .map(|i| {
                let sk = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
                (self.err[i] / sk).powi(2)
            })
            .sum();
        self.newton = Some(newton);
        (sum / n as f64).sqrt()
    }

    fn prepare_dense<S: System + ?Sized>(
        &mut self,
        _system: &S,
        _t: f64,
        h: f64,
        _y: &[f64],
        y_new: &[f64],
    ) {
        self.dense_h = h;
        self.dense_end.copy_from_slice(y_new);
    }

    fn dense(&self, theta: f64, y: &[f64], out: &mut [f64]) {
        let (n, h) = (self.n, self.dense_h);
        let (t2, t3) = (theta * theta, theta * theta * theta);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + theta,
            3.0 * t2 - 2.0 * t3,
            t3 - t2,
        );
        for i in 0..n {
            out[i] = h00 * y[i]
                + h * (h10 * self.k[i] + h11 * self.k[5 * n + i])
                + h01 * self.dense_end[i];
        }
    }

    fn accept(&mut self) {
        let n = self.n;
        self.k.copy_within(5 * n..6 * n, 0);
        self.fresh = false;
    }
}
