//! The linear algebra of the implicit method: the Jacobian `J` of `f` by
//! forward differences, and solves with `s I − J` for a real and a complex
//! shift `s`. Dense, or, for a mechanical system `y = [q, q̇, w]` where
//! `J = [[0, I, 0], [A, B, 0], [C₁, C₂, 0]]`, reduced to the `dof × dof`
//! matrix `s² I − s B − A` (`A = ∂q̈/∂q`, `B = ∂q̈/∂q̇`), eight times
//! cheaper to factor than the whole.

use super::lu::{Complex, ComplexLu, Lu, dot};
use super::system::System;

/// `J ≈ ∂f/∂y` at a point, and `s I − J` factored for a real and a complex `s`.
#[derive(Debug, Clone)]
pub(super) struct Newton {
    dim: usize,
    /// `Some((dof, tail))` for `y = [q, q̇, tail]`, see [`System::second_order`].
    shape: Option<(usize, usize)>,
    /// Dense: `J`, `dim × dim`. Mechanical: the rows of `q̈` and of the tail
    /// over the columns `q, q̇`, `(dof + tail) × 2 dof`.
    jac: Vec<f64>,
    real: Lu,
    complex: ComplexLu,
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
    /// `G_p`, `G_v` of the current factors.
    gp_f: Vec<f64>,
    gv_f: Vec<f64>,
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
    for (o, row) in out.iter_mut().zip(m.chunks_exact(n)) {
        *o = dot(row, x);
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
            complex: ComplexLu::new(lu),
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
                        gp_f: m.clone(),
                        gv_f: m.clone(),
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

    /// Whether `J` is of the smooth part, the stiff forces' derivatives being
    /// exact at each factorisation.
    pub(super) fn splits_stiff_forces(&self) -> bool {
        self.weighted.is_some()
    }

    /// Whether the factors must be renewed for these shifts at `(t, y)`: the
    /// shifts changed, or the stiff forces' derivatives moved by more than
    /// a quarter of their size since the factors were made (a node touched
    /// down or lifted off, or one slid out of the friction's band).
    pub(super) fn needs_factor<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        y: &[f64],
        real: f64,
        complex: Complex,
    ) -> bool {
        let stale = !self.factored_for(real, complex);
        let Some(w) = self.weighted.as_mut() else {
            return stale;
        };
        system.stiff_jacobian(t, y, &mut w.gp, &mut w.gv);
        if stale {
            return true;
        }
        let moved = |now: &[f64], then: &[f64]| {
            let size = then.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            now.iter()
                .zip(then)
                .any(|(a, b)| (a - b).abs() > 0.25 * size)
        };
        moved(&w.gp, &w.gp_f) || moved(&w.gv, &w.gv_f)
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
            self.complex = ComplexLu::new(n);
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
    /// singular. A system with stiff forces has them as the last
    /// [`Newton::needs_factor`] found them.
    pub(super) fn factor(&mut self, real: f64, complex: Complex) -> bool {
        if let Some(w) = self.weighted.as_mut() {
            w.gp_f.copy_from_slice(&w.gp);
            w.gv_f.copy_from_slice(&w.gv);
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
                self.complex.set(
                    k,
                    Complex::new(s2.re * m - complex.re * b - a, s2.im * m - complex.im * b),
                );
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
                        self.complex.set(
                            i * n + j,
                            Complex::new(-complex.re * b - a, -complex.im * b),
                        );
                    }
                    self.real.a[i * n + i] += real * real;
                    let d = self.complex.get(i * n + i) + s2;
                    self.complex.set(i * n + i, d);
                }
            }
            None => {
                for (k, &j) in self.jac.iter().enumerate() {
                    self.real.a[k] = -j;
                    self.complex.set(k, Complex::new(-j, 0.0));
                }
                for i in 0..n {
                    self.real.a[i * n + i] += real;
                    let d = self.complex.get(i * n + i) + complex;
                    self.complex.set(i * n + i, d);
                }
            }
        }
        self.real.factor() && self.complex.factor()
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
                        *x += s * r1[i] - dot(b, r1);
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
                    let c = dot(&row[..dof], r1) + dot(&row[dof..], r2);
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
                        let br1 = Complex::new(dot(b, &re[..dof]), dot(b, &im[..dof]));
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
                    let c = Complex::new(dot(row, &re[..cols]), dot(row, &im[..cols]));
                    let w = 2 * dof + k;
                    let x = (Complex::new(re[w], im[w]) + c) / s;
                    (re[w], im[w]) = (x.re, x.im);
                }
            }
        }
    }
}
