//! Where a step meets a kink of `f`. A grounded node's contact pressure
//! `k_b δ + c_b δ̇` is cut by `max(0, ·)`: where it changes sign the force is
//! continuous, but its derivative jumps, and the implicit method's Newton
//! matrix holds the node's contact as it was at the step's start. Across the
//! kink that matrix is wrong by the contact's whole stiffness and damping,
//! and Newton stops contracting until the step is short enough for the mass
//! to dominate (`h ≲ m / (c_b a)`, 0.4 ms on the mooring preset). Cutting the
//! step by Newton's shortfall closes in on the kink over several failures;
//! retaking it to end just past the kink, where [`System::kink_values`]
//! changes sign on the step's predicted path, puts the next step's start on
//! the far side, where its matrix is right.
//!
//! Only a failed step is searched, so a node that grazes its kink without
//! troubling Newton costs nothing (locating every crossing chases such nodes
//! without end: BENCHMARKS.md, "Touchdowns as events").

use super::system::System;

/// Samples of the path before bisecting the first interval with a change.
const SAMPLES: usize = 8;
/// Bisections of that interval: the kink to 2⁻²⁰ of `h / 8`, within
/// [`PAST`] of it for kinks no nearer the start than [`NEAREST`].
const BISECTIONS: usize = 20;
/// The retaken step ends this fraction of itself past the kink.
pub(super) const PAST: f64 = 1e-3;
/// Kinks closer than this fraction of the step to its start are left to the
/// step control: the start is on the kink itself.
pub(super) const NEAREST: f64 = 1e-3;

/// The kink functions along a step's path: at the last sample, at the
/// next, and at a bisection's midpoint.
#[derive(Debug, Default)]
pub(super) struct Kinks {
    before: Vec<f64>,
    at: Vec<f64>,
    mid: Vec<f64>,
    probe: Vec<f64>,
}

impl Kinks {
    /// The fraction `θ ∈ (0, 1]` of the step at which the first kink function
    /// changes sign on `path(θ, y_θ)`, the predicted state at `t + θ h`
    /// (`y` at `θ = 0`); `None` if none does. A function that is NaN (no
    /// kink: a node above the bed) at either end of an interval has no
    /// change there.
    pub(super) fn first<S: System + ?Sized>(
        &mut self,
        system: &S,
        y: &[f64],
        mut path: impl FnMut(f64, &mut [f64]),
    ) -> Option<f64> {
        let m = system.kinks();
        if m == 0 {
            return None;
        }
        for v in [&mut self.before, &mut self.at, &mut self.mid] {
            v.resize(m, 0.0);
        }
        self.probe.resize(y.len(), 0.0);
        system.kink_values(y, &mut self.before);
        let mut lo = 0.0;
        for k in 1..=SAMPLES {
            let hi = k as f64 / SAMPLES as f64;
            path(hi, &mut self.probe);
            system.kink_values(&self.probe, &mut self.at);
            if changed(&self.before, &self.at) {
                return Some(self.bisect(system, (lo, hi), &mut path));
            }
            std::mem::swap(&mut self.before, &mut self.at);
            lo = hi;
        }
        None
    }

    /// The end of `(lo, hi)` past the first change of sign from `before`,
    /// of whichever function, narrowed by bisection.
    fn bisect<S: System + ?Sized>(
        &mut self,
        system: &S,
        (mut lo, mut hi): (f64, f64),
        path: &mut impl FnMut(f64, &mut [f64]),
    ) -> f64 {
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            path(mid, &mut self.probe);
            system.kink_values(&self.probe, &mut self.mid);
            if changed(&self.before, &self.mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }
}

/// Whether a function finite at both ends changed sign between them.
fn changed(before: &[f64], after: &[f64]) -> bool {
    before
        .iter()
        .zip(after)
        .any(|(&a, &b)| a.is_finite() && b.is_finite() && (a > 0.0) != (b > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One kink function per coordinate, `σ_k = y_k`, NaN where `y_k` is
    /// above 10 (off the bed).
    struct Line(usize);

    impl System for Line {
        fn dim(&self) -> usize {
            self.0
        }
        fn rhs(&self, _t: f64, _y: &[f64], dy: &mut [f64]) {
            dy.fill(0.0);
        }
        fn kinks(&self) -> usize {
            self.0
        }
        fn kink_values(&self, y: &[f64], sigma: &mut [f64]) {
            for (s, &v) in sigma.iter_mut().zip(y) {
                *s = if v > 10.0 { f64::NAN } else { v };
            }
        }
    }

    /// On straight paths the first change is found where it is, to the
    /// bisection's resolution, and past it; the earliest of several wins;
    /// none is reported where nothing changes sign, or where a function
    /// leaves the bed (turns NaN) instead.
    #[test]
    fn the_first_change_of_sign_is_found_just_past_it() {
        let mut k = Kinks::default();
        let y = [1.0, -2.0, 5.0];
        // y(θ) = y + θ r: zeros at θ = 0.37 (first), 0.8 (second), none (third).
        let r = [-1.0 / 0.37, 2.0 / 0.8, 1.0];
        let path = |theta: f64, out: &mut [f64]| {
            for i in 0..3 {
                out[i] = y[i] + theta * r[i];
            }
        };
        let theta = k.first(&Line(3), &y, path).unwrap();
        let tol = 1.0 / SAMPLES as f64 / f64::powi(2.0, BISECTIONS as i32);
        assert!(theta >= 0.37 && theta - 0.37 <= 2.0 * tol, "{theta}");
        // Nothing changes sign.
        let still = |_: f64, out: &mut [f64]| out.copy_from_slice(&y);
        assert_eq!(k.first(&Line(3), &y, still), None);
        // The first coordinate leaves the bed (to 12, NaN) without crossing zero.
        let up = |theta: f64, out: &mut [f64]| {
            out.copy_from_slice(&y);
            out[0] = 1.0 + 11.0 * theta;
        };
        assert_eq!(k.first(&Line(3), &y, up), None);
        // A change inside the last sample interval is found there too.
        let late = |theta: f64, out: &mut [f64]| {
            out.copy_from_slice(&y);
            out[2] = 5.0 - 5.2 * theta;
        };
        let theta = k.first(&Line(3), &y, late).unwrap();
        assert!((theta - 5.0 / 5.2).abs() <= 2.0 * tol, "{theta}");
    }
}
