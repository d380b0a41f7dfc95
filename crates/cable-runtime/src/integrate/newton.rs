//! The linear algebra of the implicit method: the Jacobian `J` of `f` by
//! forward differences, and solves with `s I − J` for a real and a complex
//! shift `s`. Dense, or, for a mechanical system `y = [q, q̇, w]` where
//! `J = [[0, I, 0], [A, B, 0], [C₁, C₂, 0]]`, reduced to the `dof × dof`
//! matrix `s² I − s B − A` (`A = ∂q̈/∂q`, `B = ∂q̈/∂q̇`), eight times
//! cheaper to factor than the whole.

use std::ops::{Add, Div, Mul, Sub};

use super::system::System;

/// A complex number, for the shift `(α + iβ)/h` and what it multiplies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Complex {
    pub(super) re: f64,
    pub(super) im: f64,
}

impl Complex {
    pub(super) const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Complex {
    type Output = Self;
    /// Smith's algorithm: no overflow from squaring the divisor.
    fn div(self, o: Self) -> Self {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}

/// What [`Lu`] factors over: `f64` or [`Complex`].
trait Scalar:
    Copy + Default + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// A magnitude for pivoting (`|re| + |im|` suffices).
    fn size(self) -> f64;
}

impl Scalar for f64 {
    fn size(self) -> f64 {
        self.abs()
    }
}

impl Scalar for Complex {
    fn size(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// A dense LU factorisation with partial pivoting, row-major, in place.
#[derive(Debug, Clone)]
struct Lu<T> {
    n: usize,
    a: Vec<T>,
    pivots: Vec<usize>,
}

impl<T: Scalar> Lu<T> {
    fn new(n: usize) -> Self {
        Lu {
            n,
            a: vec![T::default(); n * n],
            pivots: vec![0; n],
        }
    }

    /// Factors the matrix now in `self.a`; `false` if it is singular.
    fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            for i in k + 1..n {
                if a[i * n + k].size() > a[p * n + k].size() {
                    p = i;
                }
            }
            self.pivots[k] = p;
            let size = a[p * n + k].size();
            if size == 0.0 || !size.is_finite() {
                return false;
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let pivot = a[k * n + k];
            let (upper, lower) = a.split_at_mut((k + 1) * n);
            let pivot_row = &upper[k * n + k + 1..k * n + n];
            for row in lower.chunks_exact_mut(n) {
                let m = row[k] / pivot;
                row[k] = m;
                if m.size() != 0.0 {
                    for (x, &u) in row[k + 1..].iter_mut().zip(pivot_row) {
                        *x = *x - m * u;
                    }
                }
            }
        }
        true
    }

    /// Solves in place with the factors.
    fn solve(&self, x: &mut [T]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            x.swap(k, self.pivots[k]);
        }
        for i in 0..n {
            let mut s = x[i];
            for j in 0..i {
                s = s - a[i * n + j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s = s - a[i * n + j] * x[j];
            }
            x[i] = s / a[i * n + i];
        }
    }
}

/// `J ≈ ∂f/∂y` at a point, and `s I − J` factored for a real and a complex `s`.
#[derive(Debug, Clone)]
pub(super) struct Newton {
    dim: usize,
    /// `Some((dof, tail))` for `y = [q, q̇, tail]`, see [`System::second_order`].
    shape: Option<(usize, usize)>,
    /// Dense: `J`, `dim × dim`. Mechanical: the rows of `q̈` and of the tail
    /// over the columns `q, q̇`, `(dof + tail) × 2 dof`.
    jac: Vec<f64>,
    real: Lu<f64>,
    complex: Lu<Complex>,
    /// The `[0, I]` rows of a mechanical system have been checked.
    checked: bool,
    /// The shifts the factors are for (NaN for none).
    shifts: (f64, Complex),
    /// The complex right-hand side, `dof` or `dim` long.
    work: Vec<Complex>,
    column: Vec<f64>,
    shifted: Vec<f64>,
    /// For a system that splits off stiff forces: the Newton matrix in the
    /// mass-weighted form, see [`Weighted`].
    weighted: Option<Weighted>,
}

/// `M (s² I − s B − A) = s² M − s (M B_s + G_v) − (M A_s + G_p)`: `A_s`, `B_s`
/// from differences of the smooth part, with `M` at the same point, kept
/// while Newton converges; `G_p = ∂Q_s/∂q`, `G_v = ∂Q_s/∂q̇` exact at every
/// factorisation, so that a node that touched down or lifted off since the
/// last Jacobian is in the matrix at once. Solves take `M r`.
#[derive(Debug, Clone)]
struct Weighted {
    mass: Vec<f64>,
    ma: Vec<f64>,
    mb: Vec<f64>,
    gp: Vec<f64>,
    gv: Vec<f64>,
    /// `M B_s + G_v` of the current factors, for the right-hand sides.
    mbg: Vec<f64>,
    f0: Vec<f64>,
    m_r1: Vec<f64>,
    m_r2: Vec<f64>,
}

/// `out = a · b` for `dof × dof` row-major matrices, `b` read as the
/// columns `offset..offset + dof` of rows `cols` long.
fn product(out: &mut [f64], a: &[f64], b: &[f64], dof: usize, cols: usize, offset: usize) {
    out.fill(0.0);
    for i in 0..dof {
        let row = &mut out[i * dof..(i + 1) * dof];
        for k in 0..dof {
            let aik = a[i * dof + k];
            if aik != 0.0 {
                let bk = &b[k * cols + offset..k * cols + offset + dof];
                for (o, &bv) in row.iter_mut().zip(bk) {
                    *o += aik * bv;
                }
            }
        }
    }
}

/// `out = m · x`.
fn apply(out: &mut [f64], m: &[f64], x: &[f64]) {
    let n = x.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o = m[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum();
    }
}

impl Newton {
    pub(super) fn new<S: System + ?Sized>(system: &S) -> Self {
        let dim = system.dim();
        let shape = system.second_order();
        let (rows, cols, lu) = match shape {
            Some((dof, tail)) => (dof + tail, 2 * dof, dof),
            None => (dim, dim, dim),
        };
        Newton {
            dim,
            shape,
            jac: vec![0.0; rows * cols],
            real: Lu::new(lu),
            complex: Lu::new(lu),
            checked: shape.is_none(),
            shifts: (f64::NAN, Complex::new(f64::NAN, f64::NAN)),
            work: vec![Complex::default(); lu],
            column: vec![0.0; dim],
            shifted: vec![0.0; dim],
            weighted: match shape {
                Some((dof, _)) if system.splits_stiff_forces() => {
                    let m = vec![0.0; dof * dof];
                    Some(Weighted {
                        mass: m.clone(),
                        ma: m.clone(),
                        mb: m.clone(),
                        gp: m.clone(),
                        gv: m.clone(),
                        mbg: m,
                        f0: vec![0.0; dim],
                        m_r1: vec![0.0; dof],
                        m_r2: vec![0.0; dof],
                    })
                }
                _ => None,
            },
        }
    }

    /// Whether the factors must be renewed at every step (the stiff forces'
    /// derivatives change with the state).
    pub(super) fn refactors_each_step(&self) -> bool {
        self.weighted.is_some()
    }

    /// Forward differences of `f` about `(t, y)`, given `f0 = f(t, y)`
    /// exactly; the number of evaluations it took.
    ///
    /// A system declared mechanical whose `q` rows are not `[0, I]` (the 3D
    /// cable moves `e_i` with `ė_i` projected normal to it, and that
    /// projection's Jacobian is not the identity off the tangent space) would
    /// get Newton matrices for another system, on which the iterations
    /// diverge: the first Jacobian checks those rows, and if they are off by
    /// more than round-off, the factorisations become dense from then on
    /// (allocated once, here).
    #[allow(clippy::needless_range_loop)]
    pub(super) fn jacobian<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        y: &[f64],
        f_full: &[f64],
    ) -> u64 {
        let (cols, first) = match self.shape {
            Some((dof, _)) => (2 * dof, dof),
            None => (self.dim, 0),
        };
        let mut off = 0.0f64;
        let mut evals = 0;
        let mut weighted = self.weighted.take();
        let smooth = weighted.is_some();
        let f0 = match weighted.as_mut() {
            Some(w) => {
                system.rhs_smooth(t, y, &mut w.f0);
                evals += 1;
                &w.f0[..]
            }
            None => f_full,
        };
        self.shifted.copy_from_slice(y);
        for j in 0..cols {
            let step = (f64::EPSILON * y[j].abs().max(1e-5)).sqrt();
            self.shifted[j] = y[j] + step;
            let step = self.shifted[j] - y[j];
            if smooth {
                system.rhs_smooth(t, &self.shifted, &mut self.column);
            } else {
                system.rhs(t, &self.shifted, &mut self.column);
            }
            self.shifted[j] = y[j];
            for i in first..self.dim {
                self.jac[(i - first) * cols + j] = (self.column[i] - f0[i]) / step;
            }
            if self.checked {
                continue;
            }
            for i in 0..first {
                let want = if j == first + i { 1.0 } else { 0.0 };
                off = off.max(((self.column[i] - f0[i]) / step - want).abs());
            }
        }
        self.shifts.0 = f64::NAN;
        self.checked = true;
        if let (Some(w), Some((dof, _))) = (weighted.as_mut(), self.shape)
            && off <= 1e-6
        {
            system.mass_matrix(y, &mut w.mass);
            product(&mut w.ma, &w.mass, &self.jac, dof, 2 * dof, 0);
            product(&mut w.mb, &w.mass, &self.jac, dof, 2 * dof, dof);
        }
        self.weighted = weighted;
        if off > 1e-6 {
            self.weighted = None;
            let n = self.dim;
            self.shape = None;
            self.jac = vec![0.0; n * n];
            self.real = Lu::new(n);
            self.complex = Lu::new(n);
            self.work = vec![Complex::default(); n];
            return evals + cols as u64 + self.jacobian(system, t, y, f_full);
        }
        evals + cols as u64
    }

    /// Whether the factors are for these shifts.
    pub(super) fn factored_for(&self, real: f64, complex: Complex) -> bool {
        self.shifts == (real, complex)
    }

    /// Factors `real·I − J` and `complex·I − J`; `false` if either is
    /// singular. A system with stiff forces has their derivatives taken at
    /// `(t, y)` first.
    pub(super) fn factor<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        y: &[f64],
        real: f64,
        complex: Complex,
    ) -> bool {
        if let Some(w) = self.weighted.as_mut() {
            system.stiff_jacobian(t, y, &mut w.gp, &mut w.gv);
        }
        let ok = self.factor_one(real, complex);
        self.shifts = if ok {
            (real, complex)
        } else {
            (f64::NAN, Complex::new(f64::NAN, f64::NAN))
        };
        ok
    }

    fn factor_one(&mut self, real: f64, complex: Complex) -> bool {
        let n = self.real.n;
        if let Some(w) = self.weighted.as_mut() {
            // s² M − s (M B_s + G_v) − (M A_s + G_p).
            let s2 = complex * complex;
            for k in 0..n * n {
                let b = w.mb[k] + w.gv[k];
                let a = w.ma[k] + w.gp[k];
                let m = w.mass[k];
                w.mbg[k] = b;
                self.real.a[k] = real * real * m - real * b - a;
                self.complex.a[k] =
                    Complex::new(s2.re * m - complex.re * b - a, s2.im * m - complex.im * b);
            }
            return self.real.factor() && self.complex.factor();
        }
        match self.shape {
            Some((dof, _)) => {
                // s² I − s B − A, from the rows of q̈.
                let cols = 2 * dof;
                let s2 = complex * complex;
                for i in 0..dof {
                    for j in 0..dof {
                        let a = self.jac[i * cols + j];
                        let b = self.jac[i * cols + dof + j];
                        self.real.a[i * n + j] = -real * b - a;
                        self.complex.a[i * n + j] =
                            Complex::new(-complex.re * b - a, -complex.im * b);
                    }
                    self.real.a[i * n + i] += real * real;
                    self.complex.a[i * n + i] = self.complex.a[i * n + i] + s2;
                }
            }
            None => {
                for ((r, c), &j) in self
                    .real
                    .a
                    .iter_mut()
                    .zip(self.complex.a.iter_mut())
                    .zip(&self.jac)
                {
                    *r = -j;
                    *c = Complex::new(-j, 0.0);
                }
                for i in 0..n {
                    self.real.a[i * n + i] += real;
                    self.complex.a[i * n + i] = self.complex.a[i * n + i] + complex;
                }
            }
        }
        self.real.factor() && self.complex.factor()
    }

    /// `Σ_j row_j x_j` over the first `x.len()` entries of `row`.
    fn dot(row: &[f64], x: &[f64]) -> f64 {
        row.iter().zip(x).map(|(a, b)| a * b).sum()
    }

    /// Solves `(s I − J) x = r` in place for the real shift `s` of [`Newton::factor`].
    pub(super) fn solve_real(&mut self, r: &mut [f64]) {
        let s = self.shifts.0;
        match self.shape {
            None => self.real.solve(r),
            Some((dof, tail)) => {
                // s x₁ − x₂ = r₁ and −A x₁ + (s − B) x₂ = r₂ give
                // (s² − s B − A) x₁ = r₂ + (s − B) r₁, then x₂ = s x₁ − r₁;
                // the tail's rows, s x_w − C₁ x₁ − C₂ x₂ = r_w.
                let cols = 2 * dof;
                let (r1, rest) = r.split_at_mut(dof);
                let (r2, rw) = rest.split_at_mut(dof);
                if let Some(w) = self.weighted.as_mut() {
                    // M (r₂ + s r₁) − (M B_s + G_v) r₁.
                    for (x, &v) in r2.iter_mut().zip(r1.iter()) {
                        *x += s * v;
                    }
                    apply(&mut w.m_r1, &w.mass, r2);
                    apply(&mut w.m_r2, &w.mbg, r1);
                    for ((x, &a), &b) in r2.iter_mut().zip(&w.m_r1).zip(&w.m_r2) {
                        *x = a - b;
                    }
                } else {
                    for (i, x) in r2.iter_mut().enumerate() {
                        let b = &self.jac[i * cols + dof..(i + 1) * cols];
                        *x += s * r1[i] - Self::dot(b, r1);
                    }
                }
                self.real.solve(r2);
                for (x1, x2) in r1.iter_mut().zip(r2.iter_mut()) {
                    let v = *x2;
                    *x2 = s * v - *x1;
                    *x1 = v;
                }
                for (k, x) in rw.iter_mut().enumerate().take(tail) {
                    let row = &self.jac[(dof + k) * cols..(dof + k + 1) * cols];
                    let c = Self::dot(&row[..dof], r1) + Self::dot(&row[dof..], r2);
                    *x = (*x + c) / s;
                }
            }
        }
    }

    /// Solves `(s I − J)(x + i x') = r + i r'` in place for the complex shift
    /// `s` of [`Newton::factor`], `re` holding `r` then `x`, `im` `r'` then `x'`.
    pub(super) fn solve_complex(&mut self, re: &mut [f64], im: &mut [f64]) {
        let s = self.shifts.1;
        match self.shape {
            None => {
                for ((w, &a), &b) in self.work.iter_mut().zip(re.iter()).zip(im.iter()) {
                    *w = Complex::new(a, b);
                }
                self.complex.solve(&mut self.work);
                for ((w, a), b) in self.work.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
                    (*a, *b) = (w.re, w.im);
                }
            }
            Some((dof, tail)) => {
                let cols = 2 * dof;
                if let Some(w) = self.weighted.as_mut() {
                    // M (r₂ + s r₁) − (M B_s + G_v) r₁, real and imaginary parts.
                    for part in 0..2 {
                        let (v, other) = if part == 0 {
                            (&*re, &*im)
                        } else {
                            (&*im, &*re)
                        };
                        // Part of r₂ + s r₁: Re = r₂ + s.re r₁ − s.im r₁', Im = r₂' + s.re r₁' + s.im r₁.
                        let sign = if part == 0 { -1.0 } else { 1.0 };
                        for i in 0..dof {
                            w.m_r1[i] = v[dof + i] + s.re * v[i] + sign * s.im * other[i];
                        }
                        apply(&mut w.m_r2, &w.mass, &w.m_r1);
                        apply(&mut w.m_r1, &w.mbg, &v[..dof]);
                        for (k, x) in self.work.iter_mut().enumerate() {
                            let val = w.m_r2[k] - w.m_r1[k];
                            if part == 0 {
                                x.re = val;
                            } else {
                                x.im = val;
                            }
                        }
                    }
                } else {
                    for (i, w) in self.work.iter_mut().enumerate() {
                        let b = &self.jac[i * cols + dof..(i + 1) * cols];
                        let r1 = Complex::new(re[i], im[i]);
                        let r2 = Complex::new(re[dof + i], im[dof + i]);
                        let br1 = Complex::new(Self::dot(b, &re[..dof]), Self::dot(b, &im[..dof]));
                        *w = r2 + s * r1 - br1;
                    }
                }
                self.complex.solve(&mut self.work);
                for (i, &x1) in self.work.iter().enumerate() {
                    let x2 = s * x1 - Complex::new(re[i], im[i]);
                    (re[i], im[i]) = (x1.re, x1.im);
                    (re[dof + i], im[dof + i]) = (x2.re, x2.im);
                }
                for k in 0..tail {
                    let row = &self.jac[(dof + k) * cols..(dof + k + 1) * cols];
                    let c = Complex::new(Self::dot(row, &re[..cols]), Self::dot(row, &im[..cols]));
                    let w = 2 * dof + k;
                    let x = (Complex::new(re[w], im[w]) + c) / s;
                    (re[w], im[w]) = (x.re, x.im);
                }
            }
        }
    }
}
