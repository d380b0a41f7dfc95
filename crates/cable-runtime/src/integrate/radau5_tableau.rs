//! Radau IIA of order 5: its nodes, Butcher matrix, the transformation that
//! diagonalises it (Hairer's `T`, with his digits) and the error estimate's
//! weights (*Solving ODEs II*, IV.8).

const SQ6: f64 = 2.449_489_742_783_178;
/// Nodes `c_i`: `(4 ∓ √6)/10` and 1.
pub(super) const C: [f64; 3] = [(4.0 - SQ6) / 10.0, (4.0 + SQ6) / 10.0, 1.0];
/// The Butcher matrix (the method uses it through `T`, `TI` and `DD`).
#[cfg(test)]
pub(super) const A: [[f64; 3]; 3] = [
    [
        (88.0 - 7.0 * SQ6) / 360.0,
        (296.0 - 169.0 * SQ6) / 1800.0,
        (-2.0 + 3.0 * SQ6) / 225.0,
    ],
    [
        (296.0 + 169.0 * SQ6) / 1800.0,
        (88.0 + 7.0 * SQ6) / 360.0,
        (-2.0 - 3.0 * SQ6) / 225.0,
    ],
    [(16.0 - SQ6) / 36.0, (16.0 + SQ6) / 36.0, 1.0 / 9.0],
];
/// The eigenvectors of `A⁻¹` (real, then the real and imaginary parts of the
/// complex pair's), Hairer's `T`, with his digits.
#[allow(clippy::excessive_precision)]
pub(super) const T: [[f64; 3]; 3] = [
    [
        9.123_239_487_089_294_279e-2,
        -0.141_255_295_020_954_208_43,
        -3.002_919_410_514_742_449_2e-2,
    ],
    [
        0.241_717_932_707_107_018_96,
        0.204_129_352_293_799_931_99,
        0.382_942_112_757_261_937_79,
    ],
    [0.966_048_182_615_092_936_19, 1.0, 0.0],
];
/// `T⁻¹`.
#[allow(clippy::excessive_precision)]
pub(super) const TI: [[f64; 3]; 3] = [
    [
        4.325_579_890_063_155_351,
        0.339_199_251_815_809_869_54,
        0.541_770_539_935_874_871_19,
    ],
    [
        -4.178_718_591_551_904_727_3,
        -0.327_682_820_761_062_387_08,
        0.476_623_554_500_550_451_96,
    ],
    [
        -0.502_872_634_945_786_875_95,
        2.571_926_949_855_605_429_2,
        -0.596_039_204_828_224_924_97,
    ],
];

/// `γ`, `α`, `β`: the eigenvalues `γ` and `α ± iβ` of `A⁻¹`.
pub(super) fn eigenvalues() -> (f64, f64, f64) {
    let (c81, c9) = (81f64.cbrt(), 9f64.cbrt());
    let u1 = (6.0 + c81 - c9) / 30.0;
    let (alpha, beta) = ((12.0 - c81 + c9) / 60.0, (c81 + c9) * 3f64.sqrt() / 60.0);
    let cno = alpha * alpha + beta * beta;
    (1.0 / u1, alpha / cno, beta / cno)
}

/// The error estimate's weights on `Z`, `e/γ₀` (`γ₀ = 1/γ`).
pub(super) const DD: [f64; 3] = [
    -(13.0 + 7.0 * SQ6) / 3.0,
    (-13.0 + 7.0 * SQ6) / 3.0,
    -1.0 / 3.0,
];
