//! Dense LU factorisations with partial pivoting for the implicit method's
//! Newton matrices: real, and complex with the real and imaginary parts in
//! separate arrays, so that the elimination's inner loop is four streams of
//! real multiply-adds the compiler vectorises (the complex matrix is most of
//! a Radau step's linear algebra).

use std::ops::{Add, Div, Mul, Sub};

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

/// A dense LU factorisation with partial pivoting, row-major, in place.
#[derive(Debug, Clone)]
pub(super) struct Lu {
    pub(super) n: usize,
    pub(super) a: Vec<f64>,
    pivots: Vec<usize>,
}

impl Lu {
    pub(super) fn new(n: usize) -> Self {
        Lu {
            n,
            a: vec![0.0; n * n],
            pivots: vec![0; n],
        }
    }

    /// Factors the matrix now in `self.a`; `false` if it is singular.
    pub(super) fn factor(&mut self) -> bool {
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
            let size = a[p * n + k].abs();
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
    pub(super) fn solve(&self, x: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            x.swap(k, self.pivots[k]);
        }
        for i in 0..n {
            let mut s = x[i];
            for j in 0..i {
                s -= a[i * n + j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s -= a[i * n + j] * x[j];
            }
            x[i] = s / a[i * n + i];
        }
    }
}

/// [`Lu`] over complex entries stored as two real arrays, so that the
/// elimination vectorises.
#[derive(Debug, Clone)]
pub(super) struct ComplexLu {
    pub(super) n: usize,
    pub(super) re: Vec<f64>,
    pub(super) im: Vec<f64>,
    pivots: Vec<usize>,
}

impl ComplexLu {
    pub(super) fn new(n: usize) -> Self {
        ComplexLu {
            n,
            re: vec![0.0; n * n],
            im: vec![0.0; n * n],
            pivots: vec![0; n],
        }
    }

    pub(super) fn get(&self, k: usize) -> Complex {
        Complex::new(self.re[k], self.im[k])
    }

    pub(super) fn set(&mut self, k: usize, v: Complex) {
        (self.re[k], self.im[k]) = (v.re, v.im);
    }

    /// Factors the matrix now in `re`, `im`; `false` if it is singular.
    pub(super) fn factor(&mut self) -> bool {
        let n = self.n;
        let (re, im) = (&mut self.re, &mut self.im);
        for k in 0..n {
            let mut p = k;
            let size = |i: usize| re[i * n + k].abs() + im[i * n + k].abs();
            for i in k + 1..n {
                if size(i) > size(p) {
                    p = i;
                }
            }
            self.pivots[k] = p;
            let top = size(p);
            if top == 0.0 || !top.is_finite() {
                return false;
            }
            if p != k {
                for j in 0..n {
                    re.swap(k * n + j, p * n + j);
                    im.swap(k * n + j, p * n + j);
                }
            }
            let pivot = Complex::new(re[k * n + k], im[k * n + k]);
            let (re_up, re_low) = re.split_at_mut((k + 1) * n);
            let (im_up, im_low) = im.split_at_mut((k + 1) * n);
            let (ur, ui) = (
                &re_up[k * n + k + 1..k * n + n],
                &im_up[k * n + k + 1..k * n + n],
            );
            for (rr, ri) in re_low.chunks_exact_mut(n).zip(im_low.chunks_exact_mut(n)) {
                let m = Complex::new(rr[k], ri[k]) / pivot;
                (rr[k], ri[k]) = (m.re, m.im);
                if m.re.abs() + m.im.abs() != 0.0 {
                    for (((xr, xi), &a), &b) in rr[k + 1..]
                        .iter_mut()
                        .zip(ri[k + 1..].iter_mut())
                        .zip(ur)
                        .zip(ui)
                    {
                        *xr -= m.re * a - m.im * b;
                        *xi -= m.re * b + m.im * a;
                    }
                }
            }
        }
        true
    }

    /// Solves in place with the factors.
    pub(super) fn solve(&self, x: &mut [Complex]) {
        let n = self.n;
        for k in 0..n {
            x.swap(k, self.pivots[k]);
        }
        let row = |i: usize| (&self.re[i * n..(i + 1) * n], &self.im[i * n..(i + 1) * n]);
        let less = |s: Complex, re: &[f64], im: &[f64], x: &[Complex]| {
            re.iter().zip(im).zip(x).fold(s, |s, ((&a, &b), v)| {
                Complex::new(s.re - (a * v.re - b * v.im), s.im - (a * v.im + b * v.re))
            })
        };
        for i in 0..n {
            let (re, im) = row(i);
            x[i] = less(x[i], &re[..i], &im[..i], &x[..i]);
        }
        for i in (0..n).rev() {
            let (re, im) = row(i);
            let s = less(x[i], &re[i + 1..], &im[i + 1..], &x[i + 1..]);
            x[i] = s / Complex::new(re[i], im[i]);
        }
    }
}
