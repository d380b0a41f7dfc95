//! Frame times, the search for the evaluation that failed, and the stage sum
//! shared by every method.

/// Frame times after `t0`: `t0 + k·dt` from `k` (no drift), then `t_end`.
pub(super) struct Frames {
    t0: f64,
    dt: f64,
    t_end: f64,
    k: u64,
    done: bool,
}

impl Frames {
    pub(super) fn new(t0: f64, dt: f64, t_end: f64) -> Self {
        Frames {
            t0,
            dt,
            t_end,
            k: 1,
            done: t_end <= t0,
        }
    }

    pub(super) fn peek(&self) -> Option<f64> {
        if self.done {
            return None;
        }
        let t = self.t0 + self.k as f64 * self.dt;
        Some(if t >= self.t_end - 1e-9 * self.dt {
            self.t_end
        } else {
            t
        })
    }

    pub(super) fn advance(&mut self) {
        if self.peek() == Some(self.t_end) {
            self.done = true;
        } else {
            self.k += 1;
        }
    }
}

pub(super) fn first_nonfinite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// The first non-finite entry among stage derivatives `k` (blocks of `n`, at
/// nodes `c`), in evaluation order, else in `y_new`: the evaluation that failed.
pub(super) fn locate(k: &[f64], c: &[f64], t: f64, h: f64, y_new: &[f64]) -> Option<(f64, usize)> {
    let n = y_new.len();
    for (s, &cs) in c.iter().enumerate() {
        if let Some(i) = first_nonfinite(&k[s * n..(s + 1) * n]) {
            return Some((t + cs * h, i));
        }
    }
    first_nonfinite(y_new).map(|i| (t + h, i))
}

/// `out = y + h·Σ_j a_j k_j` over blocks `k_j` of `k`. The increment is summed
/// first and added to `y` once, so `y` is rounded once per stage.
pub(super) fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[f64]) {
    let n = y.len();
    out.fill(0.0);
    for (j, &aj) in a.iter().enumerate() {
        if aj != 0.0 {
            for (o, &kv) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *o += aj * kv;
            }
        }
    }
    for (o, &yv) in out.iter_mut().zip(y) {
        *o = yv + h * *o;
    }
}
