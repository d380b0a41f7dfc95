//! Steps that end where `f` jumps. A node that reaches the seabed at speed
//! `δ̇` meets the contact damping's force `c_b δ̇ a` at once: the right-hand
//! side is discontinuous there, and an error-controlled method that steps
//! across it cuts its step down onto the jump (to 1e-7 s on the mooring
//! preset) before it gets past. Instead, a step that crosses a switching
//! function's zero ([`System::switch_values`]) upwards is retaken to end just
//! before the crossing, found on the attempt's continuous extension; the
//! steps that follow close in on it by linearising `g` along `f`, and once
//! the gap is below [`SLIVER`] of the step, one explicit Euler step of twice
//! the gap carries the state across. That step's error is the jump times the
//! gap, far below the tolerance; the method then starts afresh on the
//! other side, where `f` is smooth again, with a starting step no longer
//! than the one the crossing interrupted.

use super::system::System;

/// The gap, as a fraction of the step the event interrupted, that an Euler
/// step crosses.
const SLIVER: f64 = 1e-9;
/// A retaken step ends this fraction short of the crossing it aims at. Not
/// closer: a node arriving at 0.27 m/s (the mooring preset) stood 1 nm
/// above the bed at the end of a 4 ms step retaken 1e-6 short, Newton's
/// iterates crossed that, met the contact's damping and failed, and each
/// failure halved the step (a touchdown's approach took five of them). A
/// hundredth leaves the iterates a margin, for a step or two more of
/// approach: 3 % fewer attempts on the preset, and 29 % fewer rejections.
const SHORT: f64 = 1e-2;
/// Steps spent closing in on one crossing before it is left to the error
/// control.
const MAX_APPROACH: u32 = 8;

/// The switching functions at a step's ends and the state of an approach.
pub(super) struct Switches {
    g0: Vec<f64>,
    g1: Vec<f64>,
    /// `g` at probe states: ahead along `f0` (and on the extension), behind.
    probe_g: Vec<f64>,
    behind_g: Vec<f64>,
    probe: Vec<f64>,
    /// Steps taken towards the crossing being approached (0: none).
    approach: u32,
    /// An approach was given up after [`MAX_APPROACH`] steps: until a step
    /// is accepted, the error control alone sets the steps, and crossings
    /// are stepped across. (Without it the next attempt found the same
    /// crossing again and began a new approach, for ever: a node at rest a
    /// hair above the bed, which only its acceleration brings down, is never
    /// within a sliver by the linear prediction.)
    abandoned: bool,
    /// The step the crossing interrupted, to resume with on the other side.
    h_resume: f64,
}

/// What the driver does before a step.
pub(super) enum Before {
    /// Take the step as planned (maybe shortened).
    Step(f64),
    /// Cross by an Euler step of this length, then resume with the step given.
    Sliver { tau: f64, resume: f64 },
}

impl Switches {
    /// `None` for a system without switching functions.
    pub(super) fn new<S: System + ?Sized>(system: &S, y: &[f64]) -> Option<Self> {
        let m = system.switches();
        if m == 0 {
            return None;
        }
        let mut sw = Switches {
            g0: vec![0.0; m],
            g1: vec![0.0; m],
            probe_g: vec![0.0; m],
            behind_g: vec![0.0; m],
            probe: vec![0.0; y.len()],
            approach: 0,
            abandoned: false,
            h_resume: 0.0,
        };
        system.switch_values(y, &mut sw.g0);
        Some(sw)
    }

    /// The start of a step of `h` from `y` with `f0 = f(t, y)`: while
    /// approaching a crossing, the time to it by linearising `g` along `f0`
    /// decides whether to step short of it, or across it.
    pub(super) fn before<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        y: &[f64],
        f0: &[f64],
        h: f64,
    ) -> Before {
        if self.abandoned {
            return Before::Step(h);
        }
        if self.approach == 0 {
            self.h_resume = h;
        }
        // The rate of g along f0 by central differences: g depends on the
        // positions, which move with the rates, so `f0` is exact for it even
        // on the far side of a jump in the accelerations.
        let s = 1e-3 * self.h_resume;
        for ((p, &yv), &fv) in self.probe.iter_mut().zip(y).zip(f0) {
            *p = yv + s * fv;
        }
        system.switch_values(&self.probe, &mut self.probe_g);
        for ((p, &yv), &fv) in self.probe.iter_mut().zip(y).zip(f0) {
            *p = yv - s * fv;
        }
        system.switch_values(&self.probe, &mut self.behind_g);
        let mut tau = f64::INFINITY;
        for ((&g, &ahead), &behind) in self.g0.iter().zip(&self.probe_g).zip(&self.behind_g) {
            let rate = (ahead - behind) / (2.0 * s);
            if g < 0.0 && rate > 0.0 {
                tau = tau.min(-g / rate);
            }
        }
        // Below a few thousand ulps of the time a gap is round-off.
        let floor =
            (SLIVER * self.h_resume).max(4096.0 * f64::EPSILON * t.abs().max(self.h_resume));
        if tau <= floor {
            self.approach = 0;
            return Before::Sliver {
                tau: 2.0 * tau + floor,
                resume: self.h_resume,
            };
        }
        if self.approach == 0 {
            if tau < h {
                self.approach = 1;
                return Before::Step(tau * (1.0 - SHORT));
            }
            return Before::Step(h);
        }
        // Closing in: after too many steps the error control takes over
        // from the step the crossing interrupted.
        if self.approach >= MAX_APPROACH {
            self.approach = 0;
            self.abandoned = true;
            return Before::Step(h.max(self.h_resume));
        }
        self.approach += 1;
        // The prediction along `f0` sees no crossing (a node starting at rest
        // just above the bed, which only its acceleration brings down): the
        // step cut short of the one the extension found stands. Resuming the
        // interrupted step there would find the same crossing again, and be
        // cut again, for ever.
        if !tau.is_finite() {
            return Before::Step(h);
        }
        // A retaken step may have come out shorter than the gap it aimed at.
        let h = if h > floor { h } else { tau };
        Before::Step(h.min(tau * (1.0 - SHORT)))
    }

    /// After an attempt of `h` ending at `y_new`: the fraction of the step at
    /// which the earliest upward crossing falls, on the attempt's continuous
    /// extension `dense(θ, out)` if it has one (`dense_ok`), if one falls
    /// inside it.
    pub(super) fn crossing<S: System + ?Sized>(
        &mut self,
        system: &S,
        y_new: &[f64],
        dense_ok: bool,
        mut dense: impl FnMut(f64, &mut [f64]),
    ) -> Option<f64> {
        system.switch_values(y_new, &mut self.g1);
        if !dense_ok || self.abandoned {
            return None;
        }
        let mut first = f64::INFINITY;
        for k in 0..self.g0.len() {
            // A node exactly on the bed (g = 0) with no speed into it makes no
            // jump; only starts strictly above it count.
            if !(self.g0[k] < 0.0 && self.g1[k] > 0.0) {
                continue;
            }
            // Illinois false position on θ ∈ (0, 1).
            let (mut a, mut ga, mut b, mut gb) = (0.0, self.g0[k], 1.0, self.g1[k]);
            let mut side = 0;
            for _ in 0..60 {
                let theta = (a * gb - b * ga) / (gb - ga);
                if !(theta > a && theta < b) || b - a <= 1e-13 {
                    break;
                }
                dense(theta, &mut self.probe);
                system.switch_values(&self.probe, &mut self.probe_g);
                let g = self.probe_g[k];
                if g > 0.0 {
                    (b, gb) = (theta, g);
                    if side == -1 {
                        ga *= 0.5;
                    }
                    side = -1;
                } else {
                    (a, ga) = (theta, g);
                    if side == 1 {
                        gb *= 0.5;
                    }
                    side = 1;
                }
            }
            first = first.min(a);
        }
        (first < 1.0).then_some(first)
    }

    /// The step of `h` crossed at `theta`: the step to retake, short of it.
    pub(super) fn retake(&mut self, h: f64, theta: f64) -> f64 {
        if self.approach == 0 {
            self.h_resume = h;
        }
        self.approach += 1;
        h * theta * (1.0 - SHORT)
    }

    /// The step ending at `y_new` was accepted.
    pub(super) fn accept(&mut self) {
        std::mem::swap(&mut self.g0, &mut self.g1);
        self.abandoned = false;
    }

    /// The state changed outside a step (the Euler sliver).
    pub(super) fn reset<S: System + ?Sized>(&mut self, system: &S, y: &[f64]) {
        system.switch_values(y, &mut self.g0);
    }
}
