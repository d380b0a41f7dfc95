//! `sin` and `cos` together, for the angle loops of the cable models.
//!
//! Each model evaluation needs the sine and cosine of every link angle (about
//! 80 of them). [`f64::sin_cos`] makes two libm calls per angle; here both come
//! out of one argument reduction. The code has no data-dependent branches, so
//! LLVM vectorises the loop in [`sin_cos_slice`], two lanes at a time on the
//! SSE2 baseline (more with AVX).
//!
//! The method is fdlibm's, rewritten without branches:
//!
//! 1. Cody–Waite reduction: `k = round(x·2/π)`, `r = x − k·π/2`, with `π/2`
//!    split into `pio2_1 + pio2_2 + pio2_3 + pio2_3t`. The first three have at
//!    most 33 significant bits, so `k·pio2_i` is exact for `|k| < 2^20`; the
//!    rounding errors of the two subtractions are carried along, and `r` is
//!    kept as a double-double. fdlibm only uses the second and third parts when
//!    it sees cancellation; here they always are.
//! 2. fdlibm's `__kernel_sin` / `__kernel_cos` minimax polynomials (degree 13
//!    and 14) on `[−π/4, π/4]`, with the tail of `r` as their `y` argument.
//! 3. The quadrant `k mod 4` picks and negates the two kernel results with bit
//!    masks rather than branches.
//!
//! The fast path is used for `|x| ≤` [`FAST_PATH_LIMIT`] (`2^20`). Larger,
//! infinite and NaN inputs go to [`f64::sin_cos`]: in [`sin_cos`] through a
//! cold branch, in [`sin_cos_slice`] through a second pass over the slice that
//! only runs if such an input was seen.
//!
//! Accuracy: within 1 ulp of the correctly rounded result (the largest error
//! seen against a 200-bit reference is 0.77 ulp); compared with
//! [`f64::sin_cos`], sin and cos are each the same double for about 97% of
//! inputs and otherwise 1 ulp apart (`tests/tests/trig.rs` measures this).
//! Signs of zero are kept: `sin(−0) = −0`.
//!
//! Cost: the gain comes from vectorising, so batch the angles. With 80 angles
//! per call on the x86-64 baseline, [`sin_cos_slice`] took about 4.2 ns per
//! angle where [`f64::sin_cos`] took 7.4 ns (one Xeon, glibc). One angle at a
//! time, [`sin_cos`] does not vectorise and took about 9 ns: it is there for
//! single angles that must match the slice version bit for bit, not for speed.
//!
//! ```
//! use cable_runtime::__private::trig::{sin_cos, sin_cos_slice};
//!
//! let q = [0.0, -0.5, 1.0, 3.0];
//! let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
//! sin_cos_slice(&q, &mut s, &mut c);
//! for i in 0..q.len() {
//!     assert_eq!((s[i], c[i]), sin_cos(q[i]));
//!     assert!((s[i] - q[i].sin()).abs() <= 2.0 * f64::EPSILON);
//!     assert!((c[i] - q[i].cos()).abs() <= 2.0 * f64::EPSILON);
//! }
//! ```

/// Largest `|x|` that takes the fast path; beyond it, [`f64::sin_cos`] is used.
///
/// It keeps `|k| = |round(x·2/π)| ≤ 667 544 < 2^20`, the range in which the
/// products `k·pio2_i` of the reduction are exact.
pub const FAST_PATH_LIMIT: f64 = 1_048_576.0;

/// `1.5·2^52`: adding and subtracting it rounds a double of magnitude below
/// `2^51` to the nearest integer, and leaves that integer (two's complement) in
/// the low bits of the sum.
const TO_INT: f64 = 6_755_399_441_055_744.0;

/// The sign bit of an `f64`.
const SIGN: u64 = 1 << 63;

/// 53 bits of `2/π`.
const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// First 33 bits of `π/2`.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// Second 33 bits of `π/2`.
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// Third 33 bits of `π/2`.
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// `π/2 − (PIO2_1 + PIO2_2 + PIO2_3)`.
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);

// __kernel_sin: |sin(x)/x − (1 + S1·x² + … + S6·x¹²)| ≤ 2^−58 on [−π/4, π/4].
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);

// __kernel_cos: |cos(x) − (1 − x²/2 + C1·x⁴ + … + C6·x¹⁴)| ≤ 2^−58 on [−π/4, π/4].
const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// `(sin x, cos x)`.
///
/// Branch-free for `|x| ≤` [`FAST_PATH_LIMIT`]; other inputs (including
/// infinities and NaN, which give NaN) are passed to [`f64::sin_cos`].
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if on_fast_path(x) {
        sin_cos_fast(x)
    } else {
        sin_cos_std(x)
    }
}

/// `sin θ_i`, `cos θ_i` of the `n` angles of `q = [y, θ_1..θ_n]` at index `i`
/// (index 0 unused), by [`sin_cos_slice`]: the layout the hydrodynamic sweeps
/// and the tension recursion take.
pub fn angles(q: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s = vec![0.0; n + 1];
    let mut c = vec![0.0; n + 1];
    sin_cos_slice(&q[1..=n], &mut s[1..], &mut c[1..]);
    (s, c)
}

/// `(s[i], c[i]) = (sin x[i], cos x[i])` for every `i`, as [`sin_cos`] computes
/// them, but in a loop that vectorises.
///
/// # Panics
///
/// If the three slices differ in length.
pub fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    assert!(
        s.len() == x.len() && c.len() == x.len(),
        "sin_cos_slice: lengths differ (x: {}, s: {}, c: {})",
        x.len(),
        s.len(),
        c.len()
    );
    // Every element goes through the fast path, whatever its size (the
    // arithmetic is harmless for any input); the rare ones it is not valid for
    // are flagged and redone afterwards.
    let mut slow = false;
    for ((&xi, si), ci) in x.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
        (*si, *ci) = sin_cos_fast(xi);
        slow |= !on_fast_path(xi);
    }
    if slow {
        redo_slow(x, s, c);
    }
}

/// `|x| ≤ FAST_PATH_LIMIT`: false for infinities and NaN.
#[inline(always)]
fn on_fast_path(x: f64) -> bool {
    x.abs() <= FAST_PATH_LIMIT
}

/// The fallback of [`sin_cos`].
#[cold]
#[inline(never)]
fn sin_cos_std(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// The fallback pass of [`sin_cos_slice`].
#[cold]
#[inline(never)]
fn redo_slow(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    for ((&xi, si), ci) in x.iter().zip(s.iter_mut()).zip(c.iter_mut()) {
        if !on_fast_path(xi) {
            (*si, *ci) = xi.sin_cos();
        }
    }
}

/// `(sin x, cos x)` for `|x| ≤ FAST_PATH_LIMIT`, without branches. For other
/// inputs the result is meaningless (but computing it is harmless).
#[inline(always)]
fn sin_cos_fast(x: f64) -> (f64, f64) {
    let (q, hi, lo) = reduce(x);
    let sk = kernel_sin(hi, lo);
    let ck = kernel_cos(hi, lo);

    // Quadrant q: sin x = ( sk,  ck, −sk, −ck)[q],
    //             cos x = ( ck, −sk, −ck,  sk)[q].
    // Odd quadrants swap the two (xor-swap under a mask); bit 1 of q flips the
    // sign of sin, bit 1 of q + 1, i.e. bit 1 xor bit 0 of q, that of cos.
    let (sb, cb) = (sk.to_bits(), ck.to_bits());
    let swap = 0u64.wrapping_sub(q & 1); // all ones in the odd quadrants
    let d = (sb ^ cb) & swap;
    let sin_sign = (q << 62) & SIGN;
    let cos_sign = sin_sign ^ (q << 63);
    (
        f64::from_bits(sb ^ d ^ sin_sign),
        f64::from_bits(cb ^ d ^ cos_sign),
    )
}

/// `x = k·π/2 + hi − lo` with `k = round(x·2/π)`; returns `(q, hi, lo)`, where
/// the low two bits of `q` are `k mod 4`, `|hi| ≤ π/4` (up to rounding) and
/// `|lo| ≲ ulp(hi)`. The pair is not renormalised: the kernels are linear in
/// the tail, so that would only cost three more operations.
///
/// Exactness for `|k| < 2^20`, i.e. `|x| ≲ 1.6e6`:
/// - `k·PIO2_1`, `k·PIO2_2`, `k·PIO2_3` are exact (33-bit constants).
/// - `r1 = x − k·PIO2_1` is exact (Sterbenz: both are within a factor 2 for
///   `k ≠ 0`).
/// - `r2 = r1 − w2` and `r3 = r2 − w3` are Fast2Sum steps, their errors `e2`,
///   `e3` exact: either `|r1| ≥ |w2|` (`|r2| ≥ |w3|`), or the difference is
///   below `2^−12` (`2^−44`) and a multiple of `2^−65` (`2^−96`), hence
///   representable, so the step is exact and the error term is 0.
/// - So `e2 ≠ 0` only if `|r2| ≥ 2^−14`; when `x` is close to a multiple of
///   `π/2` and `r3` is tiny, `e2 = e3 = 0` and only `k·PIO2_3T` is rounded.
///
/// The subtractions are arranged so that `x = −0` gives `hi = −0`, `lo = +0`.
#[inline(always)]
fn reduce(x: f64) -> (u64, f64, f64) {
    let t = x * INV_PIO2 + TO_INT;
    let k = t - TO_INT;
    let q = t.to_bits();

    let r1 = x - k * PIO2_1;
    let w2 = k * PIO2_2;
    let r2 = r1 - w2;
    let e2 = (r1 - r2) - w2;
    let w3 = k * PIO2_3;
    let r3 = r2 - w3;
    let e3 = (r2 - r3) - w3;
    let lo = k * PIO2_3T - (e2 + e3);
    (q, r3, lo)
}

/// fdlibm's `__kernel_sin(x, y, 1)` with `y = −ny`: `sin(x − ny)` for
/// `|x| ≲ π/4`, `|ny| ≲ ulp(x)`. Written for `−ny`, but every operation rounds
/// exactly as fdlibm's does. Keeps the sign of a zero `x` when `ny = +0`.
#[inline(always)]
fn kernel_sin(x: f64, ny: f64) -> f64 {
    let z = x * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    let v = z * x;
    x - ((ny - z * (0.5 * ny + v * r)) - v * S1)
}

/// fdlibm's `__kernel_cos(x, y)` with `y = −ny` (the FreeBSD form, without the
/// `qx` branch): `cos(x − ny)` for `|x| ≲ π/4`, `|ny| ≲ ulp(x)`.
#[inline(always)]
fn kernel_cos(x: f64, ny: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r + x * ny))
}

#[cfg(test)]
#[path = "trig_tests.rs"]
mod tests;
