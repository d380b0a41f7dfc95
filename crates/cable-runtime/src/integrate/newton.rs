//! The linear algebra of the implicit method: the Jacobian of `f` by
//! forward differences, and solves with `I − hγJ`, either dense or, for a
//! mechanical system `y = [q, q̇, W]`, reduced to the `dof × dof` matrix
//! `I − hγB − (hγ)²A` (`A = ∂q̈/∂q`, `B = ∂q̈/∂q̇`), eight times cheaper to
//! factor than the whole.

use super::system::System;

/// A dense LU factorisation with partial pivoting, row-major, in place.
#[derive(Debug, Clone)]
pub(super) struct Lu {
    n: usize,
    a: Vec<f64>,
    pivots: Vec<usize>,
}

impl Lu {
    fn new(n: usize) -> Self {
        Lu {
            n,
            a: vec![0.0; n * n],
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
                if a[i * n + k].abs() > a[p * n + k].abs() {
                    p = i;
                }
            }
            self.pivots[k] = p;
            if a[p * n + k] == 0.0 || !a[p * n + k].is_finite() {
                return false;
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            let (upper, lower) = a.split_at_mut((k + 1) * n);
            let pivot_row = &upper[k * n + k + 1..k * n + n];
            for row in lower.chunks_exact_mut(n) {
                let m = row[k] * inv;
                row[k] = m;
                if m != 0.0 {
                    for (x, &u) in row[k + 1..].iter_mut().zip(pivot_row) {
                        *x -= m * u;
                    }
                }
            }
        }
        true
    }

    /// Solves in place with the factors.
    fn solve(&self, x: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            x.swap(k, self.pivots[k]);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| a[i * n + j] * x[j]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| a[i * n + j] * x[j]).sum();
            x[i] = (x[i] - s) / a[i * n + i];
        }
    }
}

/// `J ≈ ∂f/∂y` at a point, and `I − hγJ` factored for one `hγ`.
#[derive(Debug, Clone)]
pub(super) struct Newton {
    dim: usize,
    /// `Some((dof, tail))` for `y = [q, q̇, tail]`, see [`System::second_order`].
    shape: Option<(usize, usize)>,
    /// Dense: `J`, `dim × dim`. Mechanical: the rows of `q̈` and of the tail
    /// over the columns `q, q̇`, `(dof + tail) × 2 dof`.
    jac: Vec<f64>,
    lu: Lu,
    /// The `hγ` the factors are for (NaN for none).
    pub(super) factored: f64,
    column: Vec<f64>,
    shifted: Vec<f64>,
    base: Vec<f64>,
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
            lu: Lu::new(lu),
            factored: f64::NAN,
            column: vec![0.0; dim],
            shifted: vec![0.0; dim],
            base: vec![0.0; dim],
        }
    }

    /// Forward differences of `f` about `(t, y)`; the number of evaluations
    /// it took. `f(t, y)` is evaluated here: the caller's is an implicit
    /// method's Newton iterate, off by its convergence tolerance, which a
    /// difference quotient would divide by the tiny step.
    pub(super) fn jacobian<S: System + ?Sized>(&mut self, system: &S, t: f64, y: &[f64]) -> u64 {
        let mut f0 = std::mem::take(&mut self.base);
        system.rhs(t, y, &mut f0);
        let cols = match self.shape {
            Some((dof, _)) => 2 * dof,
            None => self.dim,
        };
        self.shifted.copy_from_slice(y);
        for j in 0..cols {
            let step = (f64::EPSILON * y[j].abs().max(1e-5)).sqrt();
            self.shifted[j] = y[j] + step;
            let step = self.shifted[j] - y[j];
            system.rhs(t, &self.shifted, &mut self.column);
            self.shifted[j] = y[j];
            match self.shape {
                Some((dof, tail)) => {
                    for i in 0..dof + tail {
                        self.jac[i * cols + j] = (self.column[dof + i] - f0[dof + i]) / step;
                    }
                }
                None => {
                    for i in 0..self.dim {
                        self.jac[i * cols + j] = (self.column[i] - f0[i]) / step;
                    }
                }
            }
        }
        self.base = f0;
        self.factored = f64::NAN;
        cols as u64 + 1
    }

    /// Factors `I − hγJ` for `hg = hγ`; `false` if it is singular.
    pub(super) fn factor(&mut self, hg: f64) -> bool {
        let n = self.lu.n;
        match self.shape {
            Some((dof, _)) => {
                // I − hγ B − (hγ)² A, from the rows of q̈.
                let cols = 2 * dof;
                for i in 0..dof {
                    for j in 0..dof {
                        let a = self.jac[i * cols + j];
                        let b = self.jac[i * cols + dof + j];
                        self.lu.a[i * n + j] = -hg * b - hg * hg * a;
                    }
                    self.lu.a[i * n + i] += 1.0;
                }
            }
            None => {
                for (w, &j) in self.lu.a.iter_mut().zip(&self.jac) {
                    *w = -hg * j;
                }
                for i in 0..n {
                    self.lu.a[i * n + i] += 1.0;
                }
            }
        }
        let ok = self.lu.factor();
        self.factored = if ok { hg } else { f64::NAN };
        ok
    }

    /// Solves `(I − hγJ) x = r` in place, with the factors of [`Newton::factor`].
    pub(super) fn solve(&mut self, r: &mut [f64]) {
        let hg = self.factored;
        match self.shape {
            None => self.lu.solve(r),
            Some((dof, tail)) => {
                // x₁ − hγ x₂ = r₁ and −hγ(A x₁ + B x₂) + x₂ = r₂ give
                // (I − hγB − (hγ)²A) x₂ = r₂ + hγ A r₁, then x₁ = r₁ + hγ x₂;
                // the tail's rows, x_w = r_w + hγ (C₁ x₁ + C₂ x₂).
                let cols = 2 * dof;
                let (r1, rest) = r.split_at_mut(dof);
                let (r2, rw) = rest.split_at_mut(dof);
                for (i, x) in r2.iter_mut().enumerate() {
                    let row = &self.jac[i * cols..i * cols + dof];
                    *x += hg * row.iter().zip(r1.iter()).map(|(a, b)| a * b).sum::<f64>();
                }
                self.lu.solve(r2);
                for (x1, &x2) in r1.iter_mut().zip(r2.iter()) {
                    *x1 += hg * x2;
                }
                for (k, x) in rw.iter_mut().enumerate().take(tail) {
                    let row = &self.jac[(dof + k) * cols..(dof + k + 1) * cols];
                    let s: f64 = row[..dof]
                        .iter()
                        .zip(r1.iter())
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
                        + row[dof..]
                            .iter()
                            .zip(r2.iter())
                            .map(|(a, b)| a * b)
                            .sum::<f64>();
                    *x += hg * s;
                }
            }
        }
    }
}
