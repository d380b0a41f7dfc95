//! The few operations on 3-vectors the spatial model needs, written out so
//! that the compiler sees straight-line arithmetic, their products and sums
//! as fused multiply-adds: the recursion is bound by its multiplications as
//! much as by its chain (BENCHMARKS.md), and `mul_add` rounds the same on
//! every target (an instruction with FMA, libm's `fma` without).

/// A 3-vector.
pub type V3 = [f64; 3];

#[inline(always)]
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub fn scale(k: f64, a: V3) -> V3 {
    [k * a[0], k * a[1], k * a[2]]
}

/// `a + k b`.
#[inline(always)]
pub fn axpy(a: V3, k: f64, b: V3) -> V3 {
    [
        k.mul_add(b[0], a[0]),
        k.mul_add(b[1], a[1]),
        k.mul_add(b[2], a[2]),
    ]
}

#[inline(always)]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2] * b[2]))
}

/// `c + a·b`.
#[inline(always)]
pub fn dot_add(c: f64, a: V3, b: V3) -> f64 {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2].mul_add(b[2], c)))
}

#[inline(always)]
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// `v` loaded from `s[3k..3k + 3]`.
#[inline(always)]
pub fn at(s: &[f64], k: usize) -> V3 {
    [s[3 * k], s[3 * k + 1], s[3 * k + 2]]
}

/// `v` stored into `s[3k..3k + 3]`.
#[inline(always)]
pub fn put(s: &mut [f64], k: usize, v: V3) {
    s[3 * k..3 * k + 3].copy_from_slice(&v);
}

/// A symmetric 3×3 matrix, `[xx, xy, xz, yy, yz, zz]`.
pub type Sym3 = [f64; 6];

/// `S v`.
#[inline(always)]
pub fn sym_mul(s: Sym3, v: V3) -> V3 {
    [
        s[0].mul_add(v[0], s[1].mul_add(v[1], s[2] * v[2])),
        s[1].mul_add(v[0], s[3].mul_add(v[1], s[4] * v[2])),
        s[2].mul_add(v[0], s[4].mul_add(v[1], s[5] * v[2])),
    ]
}

/// `k I`.
#[inline(always)]
pub fn sym_identity(k: f64) -> Sym3 {
    [k, 0.0, 0.0, k, 0.0, k]
}

/// `S + k a aᵀ`, the rank-one update: `k a` once, then one product and a
/// sum per entry.
#[inline(always)]
pub fn sym_add_rank1(s: Sym3, k: f64, a: V3) -> Sym3 {
    let ka = scale(k, a);
    [
        s[0] + ka[0] * a[0],
        s[1] + ka[0] * a[1],
        s[2] + ka[0] * a[2],
        s[3] + ka[1] * a[1],
        s[4] + ka[1] * a[2],
        s[5] + ka[2] * a[2],
    ]
}

/// `S − g hᵀ` for `g` parallel to `h` (so symmetric up to rounding): the
/// upper triangle, one multiply-add per entry.
#[inline(always)]
pub fn sym_sub_outer(s: Sym3, g: V3, h: V3) -> Sym3 {
    [
        (-g[0]).mul_add(h[0], s[0]),
        (-g[0]).mul_add(h[1], s[1]),
        (-g[0]).mul_add(h[2], s[2]),
        (-g[1]).mul_add(h[1], s[3]),
        (-g[1]).mul_add(h[2], s[4]),
        (-g[2]).mul_add(h[2], s[5]),
    ]
}

/// An orthonormal basis `(n_1, n_2)` of the plane normal to the unit vector
/// `e`, with `n_2 = e × n_1`, continuous except across `e_z = 0`, with no
/// division by a small number (Duff et al., "Building an orthonormal basis,
/// revisited", 2017). For `e = (sin θ, 0, −cos θ)`, `cos θ > 0`, `n_1` is the
/// planar model's normal `(cos θ, 0, sin θ)`.
#[inline(always)]
pub fn tangent_basis(e: V3) -> (V3, V3) {
    let sign = 1.0f64.copysign(e[2]);
    let a = -1.0 / (sign + e[2]);
    let b = e[0] * e[1] * a;
    (
        [1.0 + sign * e[0] * e[0] * a, sign * b, -sign * e[0]],
        [b, sign + e[1] * e[1] * a, -e[1]],
    )
}

/// `β / sin β` for the angle `β` between two unit vectors, given
/// `s = |a × b| = sin β` and `c = a·b = cos β`: smooth through `β = 0`.
#[inline(always)]
pub fn angle_over_sine(s: f64, c: f64) -> f64 {
    // asin(s)/s = 1 + s²/6 + 3s⁴/40 + …: below s = 1e-4 the next term is
    // under 1e-22 (and β < π/2 there when c > 0).
    let series = 1.0 + s * s * (1.0 / 6.0 + s * s * (3.0 / 40.0));
    let exact = crate::kernel::atan::angle(s, c) / s;
    if s < 1e-4 && c > 0.0 { series } else { exact }
}

/// `a / |a|` for `|a|` within a few 1e-8 of 1, as the integrator keeps the
/// directions: one Newton step of `1/√x` from 1, `a (3 − |a|²)/2`, off the
/// exact quotient by `3δ²/8` for `|a|² = 1 + δ` (4e-21 at δ = 1e-10), with
/// no square root and no division.
#[inline(always)]
pub fn near_unit(a: V3) -> V3 {
    scale(0.5 * (3.0 - dot(a, a)), a)
}
