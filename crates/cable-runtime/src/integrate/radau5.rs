//! Radau IIA of order 5 (three stages, stage order 3, L-stable), after
//! Hairer and Wanner's RADAU5 (*Solving ODEs II*, IV.8), for stiff problems:
//! the seabed's contact springs and dampers put eigenvalues of −10³…−10⁴ s⁻¹
//! into a cable that otherwise moves on seconds, and an explicit method must
//! resolve them. Stage order 3 keeps its accuracy on driven stiff components
//! (a grounded node's penetration follows the line's load), where a stage
//! order 1 method such as SDIRK4 loses it.
//!
//! The stage increments `Z = h (A ⊗ I) F(y + Z)` are solved by simplified
//! Newton iterations in the variables `W = (T⁻¹ ⊗ I) Z`, where
//! `T⁻¹ A⁻¹ T = diag(γ, [[α, −β], [β, α]])`: each iteration solves one real
//! system with `γ/h − J` and one complex with `(α + iβ)/h − J`. `J` comes
//! from forward differences and is kept across steps while Newton converges
//! fast (the method needs `J` only for convergence, not for its order).
//! The error estimate is Hairer's, filtered through `(γ/h − J)⁻¹`, and again
//! after a rejection; the step control is Gustafsson's predictive one.
//! Frames come from the collocation polynomial (3rd order).

use super::adaptive::Scheme;
use super::kinks::{self, Kinks};
use super::lu::Complex;
use super::newton::Newton;
use super::radau5_tableau::{C, DD, T, TI, eigenvalues};
use super::settings::Adaptive;
use super::system::System;

/// Newton iterations per step before it is given up.
const NIT: usize = 10;
/// `J` is kept for the next step when Newton contracted by this or better
/// (Hairer's `thet`, 0.1 for Jacobians as dear as ours: `2 dof` evaluations).
const THET: f64 = 0.1;
/// The same for a system that splits off its stiff forces, whose `J` is of
/// the smooth rest: slow contraction there is the contact's nonlinearity
/// within the step, which a new `J` does not cure (on `mooring-seabed`, 0.3
/// takes 40 % fewer evaluations than 0.1 in about as many steps).
const THET_SPLIT: f64 = 0.3;
/// On a smooth system, Newton has reached the floor that rounding in `f`
/// sets when an iteration that contracted fast (its first ratio ≤ `THET`)
/// stops contracting (a ratio of `STALL` or more): its updates are then
/// noise. A fixed end's 8e8 kg anchor makes the accelerations' rounding ~1e-8
/// of their size, so at rtol ≲ 1e-9 that floor lies above the Newton
/// tolerance below, and every such iteration failed (paper-fixed at 1e-10:
/// 34 479 failures in 10 s). On a seabed a stall is more often a node
/// switching sides of a kink between iterates; taken as converged, it let a
/// 3D run's steps straddle kinks (1.1e-7 m off DOPRI5 1e-11 became 1.5e-6 m),
/// so there it stays a failure.
const STALL: f64 = 0.5;
/// The floor is accepted as converged when it is below Hairer's largest
/// `fnewt`: the stages are then within 3 % of the error tolerance.
const FLOOR_MAX: f64 = 0.03;
const SAFE: f64 = 0.9;
/// Step ratio limits per step: `h/5 ≤ h_new ≤ 8 h`.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// A new step within `[1, 1.2]·h` keeps `h` and the factors.
const QUOT2: f64 = 1.2;

pub(super) struct Radau5 {
    n: usize,
    /// `f(t, y)`, `F(y + Z_i)` at the latest iterate, `f(t + h, y_new)`.
    f: Vec<f64>,
    /// Stage increments `Z_i`, three blocks; their transforms `W`; the Newton update.
    z: Vec<f64>,
    w: Vec<f64>,
    dw: Vec<f64>,
    /// The collocation polynomial of the last accepted step (`y_new` and
    /// three divided differences), and of the attempt being accepted.
    cont: Vec<f64>,
    cont_new: Vec<f64>,
    scal: Vec<f64>,
    /// The components that feed back into `f`: all but a mechanical tail.
    fed_back: usize,
    stage: Vec<f64>,
    err: Vec<f64>,
    newton: Option<Newton>,
    kinks: Kinks,
    /// The step that failed on a kink and was retaken to end just past it:
    /// the step after the kink may be that long again.
    kink_resume: Option<f64>,
    /// The last attempt failed on a kink and is retaken, not cut for error.
    kink_retake: bool,
    evals: u64,
    /// `J` was formed at the current step's start; it must be formed anew.
    caljac: bool,
    need_jac: bool,
    /// An attempt since the last accepted step (so it was rejected).
    pending: bool,
    /// No step accepted yet.
    first: bool,
    /// The last accepted step, for the starting values.
    h_old: f64,
    /// Newton's contraction and its `θ/(1 − θ)`.
    theta: f64,
    faccon: f64,
    /// The system splits off stiff forces; Newton failures since the last
    /// accepted step.
    split: bool,
    failures: u32,
    /// Iterations of the last attempt; the cut of `h` after Newton failed.
    newt: usize,
    newton_cut: Option<f64>,
    /// `cont_new` holds the last attempt's collocation polynomial.
    dense_ready: bool,
    /// Gustafsson's memory: the last accepted step and its error.
    accepted: u64,
    h_acc: f64,
    err_acc: f64,
}

impl Radau5 {
    /// Hairer's tolerances for the order-3 estimate: `rtol' = 0.1 rtol^(2/3)`,
    /// and `atol` scaled alike, so the global error comes out near `rtol`.
    fn scaled(tol: &Adaptive) -> (f64, f64) {
        let base = if tol.rtol > 0.0 { tol.rtol } else { tol.atol };
        let k = 0.1 * base.powf(-1.0 / 3.0);
        (tol.rtol * k, tol.atol * k)
    }

    /// `Σ_k m[k] · v_k` over the three blocks of `v`, at entry `i`.
    fn mix(m: &[f64; 3], v: &[f64], n: usize, i: usize) -> f64 {
        m[0] * v[i] + m[1] * v[n + i] + m[2] * v[2 * n + i]
    }

    fn rms(&self, v: &[f64]) -> f64 {
        let n = self.n;
        let sum: f64 = v
            .iter()
            .enumerate()
            .map(|(i, x)| (x / self.scal[i % n]).powi(2))
            .sum();
        (sum / v.len() as f64).sqrt()
    }

    /// The size of a Newton update over the components that feed back: a
    /// mechanical system's tail (the work dissipated) follows the others'
    /// iterates exactly and is left out.
    fn newton_norm(&self) -> f64 {
        let n = self.n;
        let m = self.fed_back;
        let sum: f64 = (0..3)
            .flat_map(|k| (0..m).map(move |i| (k, i)))
            .map(|(k, i)| (self.dw[k * n + i] / self.scal[i]).powi(2))
            .sum();
        (sum / (3 * m) as f64).sqrt()
    }

    /// Starting values: the last step's collocation polynomial extrapolated.
    fn start(&mut self, h: f64) {
        let n = self.n;
        if self.first || self.h_old == 0.0 {
            self.z.fill(0.0);
            self.w.fill(0.0);
            return;
        }
        let q = h / self.h_old;
        for i in 0..n {
            for (k, &c) in C.iter().enumerate() {
                self.z[k * n + i] = self.extrapolated(i, c * q);
            }
        }
        for i in 0..n {
            for (k, ti) in TI.iter().enumerate() {
                self.w[k * n + i] = Self::mix(ti, &self.z, n, i);
            }
        }
    }

    /// The last step's collocation polynomial, less its end value, at `s`
    /// of that step past its end: component `i` of `y(t + s h_old) − y(t)`.
    fn extrapolated(&self, i: usize, s: f64) -> f64 {
        let n = self.n;
        let (c1m1, c2m1) = (C[0] - 1.0, C[1] - 1.0);
        let (a1, a2, a3) = (self.cont[n + i], self.cont[2 * n + i], self.cont[3 * n + i]);
        s * (a1 + (s - c2m1) * (a2 + (s - c1m1) * a3))
    }

    /// The attempt's collocation polynomial from its stages `Z`, in Newton
    /// form from the step's end, into `cont_new` (read by [`Scheme::dense`]).
    fn collocation(&mut self, y: &[f64]) {
        let n = self.n;
        let (c1m1, c2m1, c1mc2) = (C[0] - 1.0, C[1] - 1.0, C[0] - C[1]);
        for (i, &yv) in y.iter().enumerate().take(n) {
            let (z1, z2, z3) = (self.z[i], self.z[n + i], self.z[2 * n + i]);
            let d1 = (z2 - z3) / c2m1;
            let ak = (z1 - z2) / c1mc2;
            let a3 = (ak - z1 / C[0]) / C[1];
            let d2 = (ak - d1) / c1m1;
            self.cont_new[i] = yv + z3;
            self.cont_new[n + i] = d1;
            self.cont_new[2 * n + i] = d2;
            self.cont_new[3 * n + i] = d2 - a3;
        }
    }

    /// After Newton failed on a step of `h` from `y`: the fraction of `h` to
    /// retake it with, just past the first kink on its predicted path
    /// ([`kinks`]). The path is the last step's polynomial extrapolated on a
    /// step's first failure; after that (the prediction did not hold) the
    /// failed iterate's own.
    fn kink_cut<S: System + ?Sized>(&mut self, system: &S, y: &[f64], h: f64) -> Option<f64> {
        if system.kinks() == 0 {
            return None;
        }
        let mut kinks = std::mem::take(&mut self.kinks);
        let theta = if self.failures == 0 && !self.first && self.h_old > 0.0 {
            let q = h / self.h_old;
            kinks.first(system, y, |theta, out| {
                for (i, o) in out.iter_mut().enumerate() {
                    *o = y[i] + self.extrapolated(i, theta * q);
                }
            })
        } else if self.z.iter().all(|v| v.is_finite()) {
            self.collocation(y);
            kinks.first(system, y, |theta, out| self.dense(theta, y, out))
        } else {
            None
        };
        self.kinks = kinks;
        let cut = theta? * (1.0 + kinks::PAST);
        (cut > kinks::NEAREST && cut < 1.0).then_some(cut)
    }

    /// Simplified Newton on the stages; `Err(cut)` with the factor for `h`
    /// if it fails.
    #[allow(clippy::too_many_arguments)]
    fn iterate<S: System + ?Sized>(
        &mut self,
        system: &S,
        newton: &mut Newton,
        t: f64,
        h: f64,
        y: &[f64],
        fnewt: f64,
        shifts: (f64, Complex),
    ) -> Result<(), f64> {
        let n = self.n;
        let (g, ab) = shifts;
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let (mut dynold, mut thqold, mut first_ratio) = (0.0, 0.0, 1.0);
        let floor_ok = system.is_smooth();
        self.newt = 0;
        loop {
            if self.newt >= NIT {
                return Err(0.5);
            }
            for (k, &c) in C.iter().enumerate() {
                for ((s, &yv), &zv) in self.stage.iter_mut().zip(y).zip(&self.z[k * n..]) {
                    *s = yv + zv;
                }
                let fk = &mut self.f[(k + 1) * n..(k + 2) * n];
                system.rhs(t + c * h, &self.stage, fk);
            }
            self.evals += 3;
            let fs = &self.f[n..4 * n];
            for i in 0..n {
                let (w1, w2, w3) = (self.w[i], self.w[n + i], self.w[2 * n + i]);
                self.dw[i] = Self::mix(&TI[0], fs, n, i) - g * w1;
                self.dw[n + i] = Self::mix(&TI[1], fs, n, i) - (ab.re * w2 - ab.im * w3);
                self.dw[2 * n + i] = Self::mix(&TI[2], fs, n, i) - (ab.im * w2 + ab.re * w3);
            }
            let (d1, rest) = self.dw.split_at_mut(n);
            let (d2, d3) = rest.split_at_mut(n);
            newton.solve_real(d1);
            newton.solve_complex(d2, d3);
            self.newt += 1;
            let dyno = self.newton_norm();
            if !dyno.is_finite() {
                return Err(0.5);
            }
            if self.newt > 1 && self.newt < NIT {
                let thq = dyno / dynold;
                if self.newt == 2 {
                    first_ratio = thq;
                } else if floor_ok && first_ratio <= THET && thq >= STALL && dyno <= FLOOR_MAX {
                    // At the rounding floor: the contraction is the first
                    // ratio's, and this update is noise, not taken.
                    self.theta = first_ratio;
                    self.faccon = first_ratio / (1.0 - first_ratio);
                    return Ok(());
                }
                self.theta = if self.newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta >= 0.99 {
                    return Err(0.5);
                }
                self.faccon = self.theta / (1.0 - self.theta);
                let left = (NIT - 1 - self.newt) as i32;
                let dyth = self.faccon * dyno * self.theta.powi(left) / fnewt;
                if dyth >= 1.0 {
                    // It would not converge within NIT: cut h by the predicted shortfall.
                    let q = dyth.clamp(1e-4, 20.0);
                    return Err(0.8 * q.powf(-1.0 / (4.0 + f64::from(left))));
                }
            }
            dynold = dyno.max(f64::EPSILON);
            for (w, &d) in self.w.iter_mut().zip(&self.dw) {
                *w += d;
            }
            for i in 0..n {
                for (k, tk) in T.iter().enumerate() {
                    self.z[k * n + i] = Self::mix(tk, &self.w, n, i);
                }
            }
            if self.newt >= 2 && self.faccon * dyno <= fnewt {
                return Ok(());
            }
        }
    }

    /// Hairer's estimate `(γ/h − J)⁻¹ (f(t, y) + Σ DD_k Z_k / h)`, filtered
    /// once more through `f` at the estimate after a rejection (or on the
    /// first step), where transients of stiff components would leak into it.
    fn estimate<S: System + ?Sized>(
        &mut self,
        system: &S,
        newton: &mut Newton,
        t: f64,
        h: f64,
        y: &[f64],
    ) -> f64 {
        let n = self.n;
        // `cont_new`'s first block holds the Z-combination meanwhile.
        for i in 0..n {
            let e = Self::mix(&DD, &self.z, n, i) / h;
            self.cont_new[i] = e;
            self.err[i] = self.f[i] + e;
        }
        newton.solve_real(&mut self.err);
        let mut err = self.rms(&self.err).max(1e-10);
        if err >= 1.0 && (self.first || self.pending) {
            for ((s, &yv), &e) in self.stage.iter_mut().zip(y).zip(&self.err) {
                *s = yv + e;
            }
            system.rhs(t, &self.stage, &mut self.err);
            self.evals += 1;
            for (e, &c) in self.err.iter_mut().zip(&self.cont_new[..n]) {
                *e += c;
            }
            newton.solve_real(&mut self.err);
            err = self.rms(&self.err).max(1e-10);
        }
        err
    }
}

impl Scheme for Radau5 {
    const EXPONENT: f64 = 0.25;
    const BETA: f64 = 0.0;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 8.0;
    // The starting step's order is the error estimate's (`err ∝ h⁴`, the
    // exponent above), not the method's: after a touchdown, whose transient is
    // as fast as the contact's damping, order 5 guessed a step ten times too
    // long, and two rejections followed each landing; order 4, one.
    const ORDER: f64 = 4.0;
    const STEP_EVALS: u64 = 0;
    const DENSE_EVALS: u64 = 0;
    const LOCATES_SWITCHES: bool = true;

    fn new(n: usize) -> Self {
        Radau5 {
            n,
            f: vec![0.0; 5 * n],
            z: vec![0.0; 3 * n],
            w: vec![0.0; 3 * n],
            dw: vec![0.0; 3 * n],
            cont: vec![0.0; 4 * n],
            cont_new: vec![0.0; 4 * n],
            scal: vec![0.0; n],
            fed_back: n,
            stage: vec![0.0; n],
            err: vec![0.0; n],
            newton: None,
            kinks: Kinks::default(),
            kink_resume: None,
            kink_retake: false,
            evals: 0,
            caljac: false,
            need_jac: true,
            pending: false,
            first: true,
            h_old: 0.0,
            theta: 0.0,
            faccon: 1.0,
            newt: 0,
            split: false,
            failures: 0,
            newton_cut: None,
            dense_ready: false,
            accepted: 0,
            h_acc: 0.0,
            err_acc: 0.0,
        }
    }

    fn f0(&mut self) -> &mut [f64] {
        &mut self.f[..self.n]
    }

    fn f_new(&self) -> &[f64] {
        &self.f[4 * self.n..]
    }

    fn stages(&self) -> (&[f64], &[f64]) {
        const NODES: [f64; 4] = [0.0, C[0], C[1], C[2]];
        (&self.f[..4 * self.n], &NODES)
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
        if let Some((dof, _)) = system.second_order() {
            self.fed_back = 2 * dof;
        }
        self.split = newton.splits_stiff_forces();
        // A failure with an old J: a new one, but with the stiff forces'
        // derivatives exact at every factorisation a failure comes from the
        // contact set changing within the step, not from J; only a second
        // failure in a row asks for one.
        if self.pending && !self.caljac && (!self.split || self.failures >= 2) {
            self.need_jac = true;
        }
        self.pending = true;
        self.newton_cut = None;
        self.dense_ready = false;
        if self.need_jac {
            let (f0, _) = self.f.split_at(n);
            self.evals += newton.jacobian(system, t, y, f0);
            self.caljac = true;
            self.need_jac = false;
        }
        let (rtol, atol) = Self::scaled(tol);
        for (s, &yv) in self.scal.iter_mut().zip(y) {
            *s = atol + rtol * yv.abs();
        }
        // Hairer's `fnewt` is `min(0.03, √rtol')`: a hundredth of it here. The
        // stages' remaining Newton error passes into `y_new` unfiltered and
        // adds up over the steps; at Hairer's value it was 30× the
        // truncation error on the `mooring-seabed` preset.
        let fnewt = (10.0 * f64::EPSILON / rtol).max(0.01 * 0.03f64.min(rtol.sqrt()));
        let (g, a, b) = eigenvalues();
        let shifts = (g / h, Complex::new(a / h, b / h));
        if newton.needs_factor(system, t, y, shifts.0, shifts.1)
            && !newton.factor(shifts.0, shifts.1)
        {
            self.newton = Some(newton);
            self.newton_cut = Some(0.5);
            return f64::INFINITY;
        }
        self.start(h);
        self.kink_retake = false;
        if let Err(cut) = self.iterate(system, &mut newton, t, h, y, fnewt, shifts) {
            self.newton = Some(newton);
            let kink = self.kink_cut(system, y, h);
            self.kink_retake = kink.is_some();
            if self.kink_retake {
                self.kink_resume = Some(h);
            }
            self.newton_cut = Some(kink.unwrap_or(cut));
            self.failures += 1;
            return f64::INFINITY;
        }
        for ((yn, &yv), &z3) in y_new.iter_mut().zip(y).zip(&self.z[2 * n..]) {
            *yn = yv + z3;
        }
        for (i, s) in self.scal.iter_mut().enumerate() {
            *s = atol + rtol * y[i].abs().max(y_new[i].abs());
        }
        let err = self.estimate(system, &mut newton, t, h, y);
        self.newton = Some(newton);
        self.collocation(y);
        self.dense_ready = true;
        if err > 1.0 {
            self.kink_resume = None;
        }
        if err <= 1.0 {
            let (_, f_new) = self.f.split_at_mut(4 * n);
            system.rhs(t + h, y_new, f_new);
            self.evals += 1;
        }
        err
    }

    fn dense_attempt(&self) -> bool {
        self.dense_ready
    }

    fn retargets(&self) -> bool {
        self.kink_retake
    }

    fn retarget(&mut self) {
        // Not a failure: no new Jacobian for it.
        self.pending = false;
        self.newton_cut = None;
    }

    fn resume(&mut self) {
        // The last polynomial is from the other side of a jump in `f`: no
        // starting values from it, and no step prediction from the slivers.
        self.h_old = 0.0;
        self.accepted = 0;
    }

    fn control(&mut self, h: f64, err: f64, accepted: bool) -> Option<f64> {
        if let Some(cut) = self.newton_cut.take() {
            return Some(h * cut);
        }
        let cfac = SAFE * (1 + 2 * NIT) as f64;
        let fac = SAFE.min(cfac / (self.newt + 2 * NIT) as f64);
        let mut quot = (err.powf(0.25) / fac).clamp(FACR, FACL);
        if !accepted {
            return Some(if self.first { 0.1 * h } else { h / quot });
        }
        if self.accepted > 0 {
            let gus = (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / SAFE;
            quot = quot.max(gus.clamp(FACR, FACL));
        }
        self.accepted += 1;
        self.h_acc = h;
        self.err_acc = err.max(1e-2);
        let mut h_new = h / quot;
        if let Some(h_fail) = self.kink_resume.take() {
            // Past the kink, the step it interrupted (and no more).
            h_new = h_new.min(h_fail);
        }
        let ratio = h_new / h;
        Some(if self.theta <= THET && (1.0..=QUOT2).contains(&ratio) {
            h
        } else {
            h_new
        })
    }

    fn prepare_dense<S: System + ?Sized>(
        &mut self,
        _system: &S,
        _t: f64,
        _h: f64,
        _y: &[f64],
        _y_new: &[f64],
    ) {
    }

    fn dense(&self, theta: f64, _y: &[f64], out: &mut [f64]) {
        let n = self.n;
        let s = theta - 1.0;
        let (c1m1, c2m1) = (C[0] - 1.0, C[1] - 1.0);
        let c = &self.cont_new;
        for (i, o) in out.iter_mut().enumerate() {
            *o = c[i] + s * (c[n + i] + (s - c2m1) * (c[2 * n + i] + (s - c1m1) * c[3 * n + i]));
        }
    }

    fn accept(&mut self) {
        let n = self.n;
        self.f.copy_within(4 * n..5 * n, 0);
        std::mem::swap(&mut self.cont, &mut self.cont_new);
        // h_old is the step just accepted: recover it from the control's memory.
        self.h_old = self.h_acc;
        self.first = false;
        self.pending = false;
        self.caljac = false;
        self.failures = 0;
        self.need_jac = self.theta > if self.split { THET_SPLIT } else { THET };
    }
}
