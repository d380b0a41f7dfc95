//! The angle between two directions, `atan2(s, c)` for `s ≥ 0`, without
//! branches: the spatial model's bending angles (docs/model3d.md).
//!
//! [`f64::atan2`] branches on its arguments' ranges and costs about 20 ns;
//! this costs one division and a degree-10 polynomial, and selects rather
//! than branches, so it overlaps with the rest of a link's arithmetic.
//!
//! Method: with `m = min(s, |c|)`, `M = max(s, |c|)`, the angle
//! `a = atan(m/M) ∈ [0, π/4]` is `atan(t)` with `t = m/M` when
//! `m ≤ tan(π/8) M`, else `π/4 + atan(t)` with `t = (m − M)/(m + M)`; either
//! way `|t| ≤ tan(π/8)`, and `atan(t) = t + t z P(z)`, `z = t²`. `P` is the
//! Chebyshev interpolant of `(atan(√z)/√z − 1)/z` on `[0, tan²(π/8)]` at
//! 11 nodes, computed at 60 digits by `atan_fit.py` (beside this file) and
//! rounded to doubles: 0.51 ulp on the reduced range. Then `π/2 − a` when
//! `s > |c|`, and `π − a` when `c < 0`, with the constants' low parts.
//! Within 2 ulp of [`f64::atan2`] (tested).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// `tan(π/8) = √2 − 1`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// `π/4 − FRAC_PI_4`.
const PI_4_LO: f64 = 3.061_616_997_868_383e-17;

/// `P(z)`'s coefficients, constant term first (`atan_fit.py 10`).
const P: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_955_2,
    -0.142_857_142_846_665_42,
    0.111_111_110_152_563_61,
    -0.090_909_045_781_239_03,
    0.076_921_831_908_260_87,
    -0.066_645_114_473_819_48,
    0.058_581_489_128_022_1,
    -0.050_854_497_379_402_6,
    0.039_231_658_295_587_19,
    -0.019_176_887_119_062_26,
];

/// `atan2(s, c)` for `s ≥ 0` (the angle between two unit vectors, given
/// `s = |a × b|` and `c = a·b`): in `[0, π]`.
#[inline(always)]
pub fn angle(s: f64, c: f64) -> f64 {
    let ax = c.abs();
    let (mn, mx) = (s.min(ax), s.max(ax));
    let big = mn > TAN_PI_8 * mx;
    let t = if big { mn - mx } else { mn } / if big { mn + mx } else { mx };
    let z = t * t;
    let mut p = P[10];
    for k in (0..10).rev() {
        p = p.mul_add(z, P[k]);
    }
    let (hi, lo) = if big {
        (FRAC_PI_4, PI_4_LO)
    } else {
        (0.0, 0.0)
    };
    let a = hi + (t + (t * z * p + lo));
    let a = if s > ax {
        (FRAC_PI_2 - a) + 2.0 * PI_4_LO
    } else {
        a
    };
    if c < 0.0 { (PI - a) + 4.0 * PI_4_LO } else { a }
}

#[cfg(test)]
mod tests {
    use super::angle;

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Against `f64::atan2` over every octant and the edges between them.
    #[test]
    fn within_two_ulp_of_atan2() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut worst = 0;
        for i in 0..400_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let a = if i % 4 == 0 {
                // Near the octant edges and the ends.
                [0.0, 0.125, 0.25, 0.5, 0.75, 1.0][i % 6] * std::f64::consts::PI + (u - 0.5) * 1e-6
            } else {
                u * std::f64::consts::PI
            };
            let a = a.clamp(0.0, std::f64::consts::PI);
            let (s, c) = (a.sin().abs(), a.cos());
            let r = 0.5 + u;
            let (s, c) = (r * s, r * c);
            let want = s.atan2(c);
            let got = angle(s, c);
            worst = worst.max(ulps(got, want));
            assert!(
                ulps(got, want) <= 2 || (got - want).abs() < 1e-300,
                "{s} {c}: {got} {want}"
            );
        }
        assert_eq!(angle(0.0, 1.0), 0.0);
        assert_eq!(angle(0.0, -1.0), std::f64::consts::PI);
        assert_eq!(angle(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        eprintln!("worst {worst} ulp");
    }
}
