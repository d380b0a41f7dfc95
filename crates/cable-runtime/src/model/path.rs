//! A hang-off point that moves in space on a prescribed path: per-axis
//! signals, a table of `t, x, y, z` through a natural cubic spline
//! (docs/model3d.md, "Platform"), or one cubic Hermite piece, which the
//! coupling stepper sets step by step (docs/coupling.md).

use crate::model::ParamError;
use crate::physics::sea::Waves;

/// The hang-off's prescribed path, in the world frame (`z` up, origin at the
/// equilibrium hang-off), with exact velocity and acceleration.
#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    /// Surge along `x`, sway along `y` and heave, each a sum of sinusoids. The
    /// heave is positive down, as `y` in the planar model, so `z = −heave`.
    Signals {
        /// `x(t)`, m.
        surge: Waves,
        /// `y(t)`, m.
        sway: Waves,
        /// Heave, m, positive down.
        heave: Waves,
    },
    /// A table interpolated by a natural cubic spline.
    Track(Track),
    /// One cubic through given positions and velocities at two times.
    Hermite(Hermite),
}

impl Path {
    /// `P_0(t)`, m.
    pub fn position(&self, t: f64) -> [f64; 3] {
        match self {
            Path::Signals { surge, sway, heave } => {
                [surge.value(t), sway.value(t), -heave.value(t)]
            }
            Path::Track(tr) => tr.eval(t).0,
            Path::Hermite(h) => h.eval(t).0,
        }
    }

    /// `Ṗ_0(t)`, m/s.
    pub fn velocity(&self, t: f64) -> [f64; 3] {
        match self {
            Path::Signals { surge, sway, heave } => [surge.rate(t), sway.rate(t), -heave.rate(t)],
            Path::Track(tr) => tr.eval(t).1,
            Path::Hermite(h) => h.eval(t).1,
        }
    }

    /// `P̈_0(t)`, m/s².
    pub fn acceleration(&self, t: f64) -> [f64; 3] {
        match self {
            Path::Signals { surge, sway, heave } => [
                surge.acceleration(t),
                sway.acceleration(t),
                -heave.acceleration(t),
            ],
            Path::Track(tr) => tr.eval(t).2,
            Path::Hermite(h) => h.eval(t).2,
        }
    }

    /// Checks every signal; the error names `field` and the axis.
    pub fn validate(&self, field: &'static str) -> Result<(), ParamError> {
        match self {
            Path::Signals { surge, sway, heave } => {
                let _ = field;
                surge.validate("platform.surge")?;
                sway.validate("platform.sway")?;
                heave.validate("platform.heave")
            }
            Path::Track(_) | Path::Hermite(_) => Ok(()),
        }
    }

    /// Whether the path stays in the `x–z` plane (no sway).
    pub fn is_planar(&self) -> bool {
        match self {
            Path::Signals { sway, .. } => sway.components().iter().all(|w| w.amplitude == 0.0),
            Path::Track(tr) => tr.points.iter().all(|p| p[1] == 0.0),
            Path::Hermite(h) => h.axis_is_still(1),
        }
    }

    /// Whether the path stays on the vertical through the origin (no surge,
    /// no sway): a heave, which the planar model can follow.
    pub fn is_vertical(&self) -> bool {
        match self {
            Path::Signals { surge, .. } => {
                self.is_planar() && surge.components().iter().all(|w| w.amplitude == 0.0)
            }
            Path::Track(tr) => tr.points.iter().all(|p| p[0] == 0.0 && p[1] == 0.0),
            Path::Hermite(h) => h.axis_is_still(0) && h.axis_is_still(1),
        }
    }
}

/// The cubic Hermite curve on `[t0, t1]` through `p0, v0` at `t0` and
/// `p1, v1` at `t1`, continued beyond `t1` with its end acceleration held
/// (and before `t0` likewise), so that the path is defined everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hermite {
    t0: f64,
    t1: f64,
    p0: [f64; 3],
    v0: [f64; 3],
    p1: [f64; 3],
    v1: [f64; 3],
}

impl Hermite {
    /// The cubic through `(p0, v0)` at `t0` and `(p1, v1)` at `t1 > t0`.
    pub fn new(t0: f64, t1: f64, p0: [f64; 3], v0: [f64; 3], p1: [f64; 3], v1: [f64; 3]) -> Self {
        Hermite {
            t0,
            t1,
            p0,
            v0,
            p1,
            v1,
        }
    }

    /// The path from `t0` on with the constant acceleration `a0`: the cubic
    /// whose end values over one second are `p0 + v0 + a0/2` and `v0 + a0`.
    pub fn accelerating(t0: f64, p0: [f64; 3], v0: [f64; 3], a0: [f64; 3]) -> Self {
        let p1 = std::array::from_fn(|k| p0[k] + v0[k] + 0.5 * a0[k]);
        let v1 = std::array::from_fn(|k| v0[k] + a0[k]);
        Hermite::new(t0, t0 + 1.0, p0, v0, p1, v1)
    }

    fn axis_is_still(&self, k: usize) -> bool {
        self.p0[k] == 0.0 && self.v0[k] == 0.0 && self.p1[k] == 0.0 && self.v1[k] == 0.0
    }

    /// Position, velocity and acceleration at `t`: with `h = t1 − t0`,
    /// `s = (t − t0)/h`, `p = h00 p0 + h h10 v0 + h01 p1 + h h11 v1`.
    fn eval(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let h = self.t1 - self.t0;
        let (s, tau) = if t < self.t0 {
            (0.0, t - self.t0)
        } else if t > self.t1 {
            (1.0, t - self.t1)
        } else {
            ((t - self.t0) / h, 0.0)
        };
        let (s2, s3) = (s * s, s * s * s);
        // The basis, its first and second derivatives in s.
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        );
        let (a00, a10, a01, a11) = (12.0 * s - 6.0, 6.0 * s - 4.0, 6.0 - 12.0 * s, 6.0 * s - 2.0);
        let (mut p, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for k in 0..3 {
            let (p0, v0, p1, v1) = (self.p0[k], self.v0[k], self.p1[k], self.v1[k]);
            p[k] = h00 * p0 + h * h10 * v0 + h01 * p1 + h * h11 * v1;
            v[k] = (d00 * p0 + d01 * p1) / h + d10 * v0 + d11 * v1;
            a[k] = (a00 * p0 + a01 * p1) / (h * h) + (a10 * v0 + a11 * v1) / h;
        }
        // Outside [t0, t1]: the end's position and velocity carried on with
        // its acceleration.
        if tau != 0.0 {
            for k in 0..3 {
                p[k] += v[k] * tau + 0.5 * a[k] * tau * tau;
                v[k] += a[k] * tau;
            }
        }
        (p, v, a)
    }
}

/// Why a track table is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// Fewer than two rows.
    #[error("a track needs at least 2 rows, found {0}")]
    TooShort(usize),
    /// A time or coordinate that is NaN or infinite.
    #[error("row {row}: {column} = {value} is not a finite number")]
    NotFinite {
        /// 1-based data row.
        row: usize,
        /// `t`, `x`, `y` or `z`.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// Times not strictly increasing.
    #[error("row {row}: t = {t} does not come after the previous row's t = {previous}")]
    Unsorted {
        /// 1-based data row.
        row: usize,
        /// Its time.
        t: f64,
        /// The previous row's.
        previous: f64,
    },
}

/// `t, x, y, z` samples through a natural cubic spline: `C²`, its second
/// derivative zero at both ends, continued as straight lines beyond them
/// (so the path stays `C²` everywhere).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    times: Vec<f64>,
    points: Vec<[f64; 3]>,
    /// The spline's second derivative at each sample.
    curvature: Vec<[f64; 3]>,
}

impl Track {
    /// The spline through the samples; times must increase strictly.
    pub fn new(times: Vec<f64>, points: Vec<[f64; 3]>) -> Result<Self, TrackError> {
        let n = times.len().min(points.len());
        if n < 2 {
            return Err(TrackError::TooShort(n));
        }
        for (row, (t, p)) in times.iter().zip(&points).enumerate() {
            for (column, value) in [("t", *t), ("x", p[0]), ("y", p[1]), ("z", p[2])] {
                if !value.is_finite() {
                    return Err(TrackError::NotFinite {
                        row: row + 1,
                        column,
                        value,
                    });
                }
            }
            if row > 0 && *t <= times[row - 1] {
                return Err(TrackError::Unsorted {
                    row: row + 1,
                    t: *t,
                    previous: times[row - 1],
                });
            }
        }
        let curvature = natural_spline(&times, &points);
        Ok(Track {
            times,
            points,
            curvature,
        })
    }

    /// The first and last sample times.
    pub fn span(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// Position, velocity and acceleration at `t`.
    fn eval(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (ts, ps, ms) = (&self.times, &self.points, &self.curvature);
        let last = ts.len() - 1;
        // Beyond the ends: the straight line the natural spline leaves along
        // (its second derivative is zero there, so the path stays C²).
        if t < ts[0] || t > ts[last] {
            let k = if t < ts[0] { 0 } else { last };
            let (p, v, _) = self.eval(ts[k]);
            let dt = t - ts[k];
            return (
                [p[0] + v[0] * dt, p[1] + v[1] * dt, p[2] + v[2] * dt],
                v,
                [0.0; 3],
            );
        }
        let i = match ts.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(last - 1),
            Err(i) => i - 1,
        };
        let h = ts[i + 1] - ts[i];
        let (a, b) = ((ts[i + 1] - t) / h, (t - ts[i]) / h);
        let mut p = [0.0; 3];
        let mut v = [0.0; 3];
        let mut acc = [0.0; 3];
        for k in 0..3 {
            let (y0, y1, m0, m1) = (ps[i][k], ps[i + 1][k], ms[i][k], ms[i + 1][k]);
            p[k] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
            v[k] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
            acc[k] = a * m0 + b * m1;
        }
        (p, v, acc)
    }
}

/// Second derivatives of the natural cubic spline through `(t, p)`, by the
/// tridiagonal (Thomas) solve.
fn natural_spline(t: &[f64], p: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = t.len();
    let mut m = vec![[0.0; 3]; n];
    if n < 3 {
        return m;
    }
    let mut diag = vec![0.0; n];
    let mut rhs = vec![[0.0; 3]; n];
    for i in 1..n - 1 {
        let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        diag[i] = 2.0 * (h0 + h1);
        for k in 0..3 {
            rhs[i][k] = 6.0 * ((p[i + 1][k] - p[i][k]) / h1 - (p[i][k] - p[i - 1][k]) / h0);
        }
    }
    // Forward elimination over the interior rows: sub- and super-diagonals h_i.
    for i in 2..n - 1 {
        let w = (t[i] - t[i - 1]) / diag[i - 1];
        diag[i] -= w * (t[i] - t[i - 1]);
        let above = rhs[i - 1];
        for (r, a) in rhs[i].iter_mut().zip(above) {
            *r -= w * a;
        }
    }
    for i in (1..n - 1).rev() {
        let h1 = t[i + 1] - t[i];
        for k in 0..3 {
            m[i][k] = (rhs[i][k] - h1 * m[i + 1][k]) / diag[i];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline reproduces a cubic's samples, and its derivatives are the
    /// finite differences of its values.
    #[test]
    fn derivatives_are_the_interpolants() {
        let times: Vec<f64> = (0..12)
            .map(|i| i as f64 * 0.7 + 0.1 * (i % 3) as f64)
            .collect();
        let points: Vec<[f64; 3]> = times
            .iter()
            .map(|&t| [t.sin(), (0.3 * t).cos(), 0.1 * t * t])
            .collect();
        let tr = Track::new(times.clone(), points.clone()).unwrap();
        for (t, p) in times.iter().zip(&points) {
            let (q, _, _) = tr.eval(*t);
            for k in 0..3 {
                assert!((q[k] - p[k]).abs() < 1e-12, "{t} {k}");
            }
        }
        let eps = 1e-6;
        for j in 0..200 {
            let t = -1.0 + j as f64 * 0.047;
            let (p0, v, a) = tr.eval(t);
            let (pm, vm, _) = tr.eval(t - eps);
            let (pp, vp, _) = tr.eval(t + eps);
            for k in 0..3 {
                assert!(
                    ((pp[k] - pm[k]) / (2.0 * eps) - v[k]).abs() < 1e-6,
                    "v {t} {k}"
                );
                assert!(
                    ((vp[k] - vm[k]) / (2.0 * eps) - a[k]).abs() < 1e-5,
                    "a {t} {k}"
                );
                assert!(p0[k].is_finite());
            }
        }
    }

    /// The Hermite piece is the cubic through its end values: it reproduces
    /// any cubic, and beyond its ends it carries on with the end's
    /// acceleration; `accelerating` starts with the acceleration asked for.
    #[test]
    fn a_hermite_piece_is_the_cubic_through_its_ends() {
        let cubic = |t: f64| {
            (
                [
                    1.0 + 2.0 * t - 0.5 * t * t + 0.25 * t * t * t,
                    -t,
                    0.3 * t * t,
                ],
                [2.0 - t + 0.75 * t * t, -1.0, 0.6 * t],
                [-1.0 + 1.5 * t, 0.0, 0.6],
            )
        };
        let (t0, t1) = (0.4, 1.3);
        let (p0, v0, _) = cubic(t0);
        let (p1, v1, a1) = cubic(t1);
        let h = Path::Hermite(Hermite::new(t0, t1, p0, v0, p1, v1));
        for j in 0..=10 {
            let t = t0 + (t1 - t0) * j as f64 / 10.0;
            let (p, v, a) = cubic(t);
            for k in 0..3 {
                assert!((h.position(t)[k] - p[k]).abs() < 1e-14, "p {t} {k}");
                assert!((h.velocity(t)[k] - v[k]).abs() < 1e-13, "v {t} {k}");
                assert!((h.acceleration(t)[k] - a[k]).abs() < 1e-12, "a {t} {k}");
            }
        }
        let after = t1 + 0.5;
        for k in 0..3 {
            let p = p1[k] + v1[k] * 0.5 + 0.5 * a1[k] * 0.25;
            assert!((h.position(after)[k] - p).abs() < 1e-13, "{k}");
            assert!((h.acceleration(after)[k] - a1[k]).abs() < 1e-12, "{k}");
        }
        let a0 = [0.3, -2.0, 9.0];
        let g = Path::Hermite(Hermite::accelerating(2.0, p0, v0, a0));
        for k in 0..3 {
            assert!((g.acceleration(2.0)[k] - a0[k]).abs() < 1e-14, "{k}");
            assert_eq!(g.position(2.0)[k], p0[k]);
        }
        assert!(!h.is_planar() && !h.is_vertical());
        let heave = Hermite::new(
            0.0,
            1.0,
            [0.0, 0.0, 1.0],
            [0.0; 3],
            [0.0, 0.0, 2.0],
            [0.0; 3],
        );
        assert!(Path::Hermite(heave).is_vertical());
    }

    #[test]
    fn bad_tables_are_named() {
        assert_eq!(
            Track::new(vec![0.0], vec![[0.0; 3]]),
            Err(TrackError::TooShort(1))
        );
        assert!(matches!(
            Track::new(vec![0.0, 1.0, 1.0], vec![[0.0; 3]; 3]),
            Err(TrackError::Unsorted { row: 3, .. })
        ));
        assert!(matches!(
            Track::new(vec![0.0, 1.0], vec![[0.0; 3], [f64::NAN, 0.0, 0.0]]),
            Err(TrackError::NotFinite {
                row: 2,
                column: "x",
                ..
            })
        ));
    }
}
