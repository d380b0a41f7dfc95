//! Unit tests of the kernel's sines and cosines against the standard library's `f64::sin_cos`.
//!
//! Errors are counted in ulps: the number of doubles between our result and
//! std's. std (libm) is itself within about half an ulp of the exact value, so
//! a difference of at most 1 means we are within 1 ulp of the correctly rounded
//! result. The slice version must agree bit for bit with the scalar one.

use std::f64::consts::FRAC_PI_2;

use super::{FAST_PATH_LIMIT, sin_cos, sin_cos_slice};

/// Doubles in order as integers, `−0` and `+0` both 0 (sign of zero is checked
/// separately).
fn ordinal(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    if b < 0 { i64::MIN.wrapping_sub(b) } else { b }
}

/// How many doubles apart `a` and `b` are; NaN against NaN is 0, NaN against
/// anything else is `u64::MAX`.
fn ulps(a: f64, b: f64) -> u64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0,
        (false, false) => ordinal(a).abs_diff(ordinal(b)),
        _ => u64::MAX,
    }
}

/// Largest ulp differences from std, for sin and for cos, and where.
#[derive(Debug, Default)]
struct MaxUlps {
    sin: u64,
    sin_at: f64,
    cos: u64,
    cos_at: f64,
    count: usize,
    differing: usize,
}

impl MaxUlps {
    fn add(&mut self, x: f64) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        let (ds, dc) = (ulps(s, s0), ulps(c, c0));
        if ds > self.sin {
            (self.sin, self.sin_at) = (ds, x);
        }
        if dc > self.cos {
            (self.cos, self.cos_at) = (dc, x);
        }
        self.count += 1;
        self.differing += usize::from(ds != 0 || dc != 0);
    }

    fn of(xs: impl IntoIterator<Item = f64>) -> MaxUlps {
        let mut m = MaxUlps::default();
        xs.into_iter().for_each(|x| m.add(x));
        m
    }

    fn assert_within(&self, what: &str, max: u64) {
        println!("{what}: {self:?}");
        assert!(
            self.sin <= max && self.cos <= max,
            "{what}: sin off by {} ulp at {:e}, cos by {} ulp at {:e} (max {max})",
            self.sin,
            self.sin_at,
            self.cos,
            self.cos_at
        );
    }
}

/// xorshift64*: deterministic, no dependencies.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[−a, a)`.
    fn uniform(&mut self, a: f64) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * a
    }

    /// A double with a random sign, exponent in `[−1074, 20]` and mantissa:
    /// every magnitude from the smallest subnormal up to the fast-path limit.
    fn any_magnitude(&mut self) -> f64 {
        let r = self.next();
        let e = (r % 1095) as i32 - 1074;
        let m = 1.0 + (self.next() >> 12) as f64 / (1u64 << 52) as f64;
        // Two factors so that neither under- nor overflows on its own.
        let x = m * 2f64.powi(e.max(-1022)) * 2f64.powi((e + 1022).min(0));
        if r & (1 << 40) != 0 { -x } else { x }
    }
}

/// `n` steps either side of `x`, and `x`.
fn around(x: f64, n: usize) -> Vec<f64> {
    let mut v = vec![x];
    let (mut lo, mut hi) = (x, x);
    for _ in 0..n {
        lo = lo.next_down();
        hi = hi.next_up();
        v.extend([lo, hi]);
    }
    v
}

#[test]
fn a_million_random_angles_in_plus_minus_100_within_one_ulp() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let xs: Vec<f64> = (0..1 << 20).map(|_| rng.uniform(100.0)).collect();
    let m = MaxUlps::of(xs.iter().copied());
    m.assert_within("uniform in [-100, 100]", 1);
    // Most results are the same double as std's; a few percent are 1 ulp off.
    assert!(m.differing * 10 < m.count, "{m:?}");

    // The slice version, in model-sized batches, gives exactly the same bits.
    let (mut s, mut c) = (vec![0.0; xs.len()], vec![0.0; xs.len()]);
    for ((x, s), c) in xs.chunks(80).zip(s.chunks_mut(80)).zip(c.chunks_mut(80)) {
        sin_cos_slice(x, s, c);
    }
    for (i, &x) in xs.iter().enumerate() {
        let (si, ci) = sin_cos(x);
        assert_eq!(
            (s[i].to_bits(), c[i].to_bits()),
            (si.to_bits(), ci.to_bits()),
            "x = {x:e}"
        );
    }
}

#[test]
fn random_magnitudes_from_subnormal_to_the_limit_within_one_ulp() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    MaxUlps::of((0..300_000).map(|_| rng.any_magnitude())).assert_within("all magnitudes", 1);
    MaxUlps::of((0..200_000).map(|_| rng.uniform(FAST_PATH_LIMIT)))
        .assert_within("uniform in [-2^20, 2^20]", 1);
}

#[test]
fn zeros_keep_their_sign() {
    let (s, c) = sin_cos(0.0);
    assert_eq!((s.to_bits(), c), (0.0f64.to_bits(), 1.0));
    let (s, c) = sin_cos(-0.0);
    assert_eq!((s.to_bits(), c), ((-0.0f64).to_bits(), 1.0));

    let (mut s, mut c) = ([1.0; 2], [0.0; 2]);
    sin_cos_slice(&[-0.0, 0.0], &mut s, &mut c);
    assert_eq!(s.map(f64::to_bits), [(-0.0f64).to_bits(), 0.0f64.to_bits()]);
    assert_eq!(c, [1.0, 1.0]);
}

#[test]
fn tiny_angles_give_sin_x_exactly_and_cos_one() {
    let tiny = [
        1e-300,
        f64::MIN_POSITIVE,
        f64::MIN_POSITIVE / 3.0, // subnormal
        5e-324,                  // the smallest subnormal
        1e-200,
        1e-20,
        2f64.powi(-27),
        1e-9,
    ];
    for x in tiny.into_iter().flat_map(|x| [x, -x]) {
        let (s, c) = sin_cos(x);
        assert_eq!((s.to_bits(), c), (x.to_bits(), 1.0), "x = {x:e}");
        assert_eq!((s, c), x.sin_cos(), "x = {x:e}");
    }
}

#[test]
fn near_multiples_of_half_pi_within_one_ulp() {
    // Here sin or cos is tiny and every bit of the reduction counts.
    let mut ks: Vec<i64> = (-5000..=5000).collect();
    // The largest multiples on the fast path, |k| up to 2^20·(2/π) ≈ 667 544.
    ks.extend((5000..=667_544).step_by(997).flat_map(|k| [k, -k]));
    ks.extend([667_543, -667_543, 667_544, -667_544]);
    let xs = ks.iter().flat_map(|&k| around(k as f64 * FRAC_PI_2, 3));
    MaxUlps::of(xs).assert_within("k·π/2 ± 3 ulp", 1);

    let special = [
        FRAC_PI_2,
        std::f64::consts::PI,
        std::f64::consts::TAU,
        std::f64::consts::FRAC_PI_4, // the kernels' edge
        3.0 * std::f64::consts::FRAC_PI_4,
    ];
    MaxUlps::of(
        special
            .into_iter()
            .flat_map(|x| around(x, 5))
            .flat_map(|x| [x, -x]),
    )
    .assert_within("π/4, π/2, π, 2π ± 5 ulp", 1);
}

#[test]
fn large_arguments_on_and_past_the_limit() {
    let fast = [1e5, 1e6, FAST_PATH_LIMIT, 123_456.789, 999_999.999];
    MaxUlps::of(
        fast.into_iter()
            .flat_map(|x| around(x, 4))
            .flat_map(|x| [x, -x]),
    )
    .assert_within("±1e5, ±1e6, ±2^20", 1);

    // Past the limit std's own result is returned, bit for bit.
    let slow = [
        FAST_PATH_LIMIT.next_up(),
        2e6,
        1e7,
        1e22,
        6_381_956_970_095_103.0 * 2f64.powi(797), // the hardest case for reduction
        1e300,
        f64::MAX,
    ];
    for x in slow.into_iter().flat_map(|x| [x, -x]) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (s0.to_bits(), c0.to_bits()),
            "x = {x:e}"
        );
    }
}

#[test]
fn nan_and_infinities_give_nan() {
    for x in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}: ({s}, {c})");
    }
}

#[test]
fn slice_takes_the_fallback_only_where_needed() {
    // Fast and slow inputs mixed, at odd positions and lengths.
    let x = [
        0.5,
        f64::NAN,
        -3.0,
        1e7,
        f64::INFINITY,
        -0.0,
        1e300,
        FAST_PATH_LIMIT,
        2.5,
        f64::NEG_INFINITY,
        -1e6,
    ];
    for n in 0..=x.len() {
        let (mut s, mut c) = (vec![9.0; n], vec![9.0; n]);
        sin_cos_slice(&x[..n], &mut s, &mut c);
        for i in 0..n {
            let (si, ci) = sin_cos(x[i]);
            assert_eq!(ulps(s[i], si), 0, "sin, x = {:e}", x[i]);
            assert_eq!(ulps(c[i], ci), 0, "cos, x = {:e}", x[i]);
            assert_eq!(
                s[i].is_sign_negative(),
                si.is_sign_negative(),
                "x = {:e}",
                x[i]
            );
        }
    }
}

#[test]
#[should_panic(expected = "lengths differ")]
fn slice_lengths_must_match() {
    let (mut s, mut c) = ([0.0; 3], [0.0; 2]);
    sin_cos_slice(&[1.0, 2.0, 3.0], &mut s, &mut c);
}
