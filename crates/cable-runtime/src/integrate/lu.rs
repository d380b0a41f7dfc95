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
/// `Σ a_j b_j` in four interleaved partial sums: the solves' and the Newton
/// right-hand sides' inner products are short (a few dozen terms) and, summed
/// in one chain, wait on each addition's latency; four chains keep the
/// multiply-adds flowing (and vectorise). The order of the sum is fixed, so
/// the result is deterministic.
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        tail += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `Σ (a_j + i b_j) x_j` for the complex solves, the real and imaginary parts
/// of the matrix in two arrays, in two interleaved partial sums each.
#[inline]
fn complex_dot(a: &[f64], b: &[f64], x: &[Complex]) -> Complex {
    let n = a.len().min(b.len()).min(x.len());
    let (a, b, x) = (&a[..n], &b[..n], &x[..n]);
    let (mut re, mut im) = ([0.0f64; 2], [0.0f64; 2]);
    let (ca, cb, cx) = (a.chunks_exact(2), b.chunks_exact(2), x.chunks_exact(2));
    let (ra, rb, rx) = (ca.remainder(), cb.remainder(), cx.remainder());
    for ((p, q), v) in ca.zip(cb).zip(cx) {
        for k in 0..2 {
            re[k] += p[k] * v[k].re - q[k] * v[k].im;
            im[k] += p[k] * v[k].im + q[k] * v[k].re;
        }
    }
    let mut sum = Complex::new(re[0] + re[1], im[0] + im[1]);
    for ((&p, &q), v) in ra.iter().zip(rb).zip(rx) {
        sum = sum + Complex::new(p * v.re - q * v.im, p * v.im + q * v.re);
    }
    sum
}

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
            x[i] -= dot(&a[i * n..i * n + i], &x[..i]);
        }
        for i in (0..n).rev() {
            let s = x[i] - dot(&a[i * n + i + 1..(i + 1) * n], &x[i + 1..]);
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
        for i in 0..n {
            let (re, im) = row(i);
            x[i] = x[i] - complex_dot(&re[..i], &im[..i], &x[..i]);
        }
        for i in (0..n).rev() {
            let (re, im) = row(i);
            let s = x[i] - complex_dot(&re[i + 1..], &im[i + 1..], &x[i + 1..]);
            x[i] = s / Complex::new(re[i], im[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed pseudo-random matrix, diagonally weighted so that it is well
    /// conditioned but still needs pivoting (its largest entries sit off the
    /// diagonal in some columns).
    fn entry(n: usize, i: usize, j: usize, salt: u64) -> f64 {
        let mut z = (i * n + j) as u64 ^ salt.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        let u = (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        if (i + 2 * j).is_multiple_of(7) {
            3.0 * u + 2.0
        } else {
            u
        }
    }

    /// Real and complex solves leave residuals at rounding level for sizes
    /// that exercise every remainder of the interleaved sums (1 to 4 terms
    /// left over) and the mooring preset's 61.
    #[test]
    fn solves_leave_rounding_residuals() {
        for n in [1, 2, 3, 4, 5, 6, 7, 9, 61] {
            let mut lu = Lu::new(n);
            let mut clu = ComplexLu::new(n);
            for i in 0..n {
                for j in 0..n {
                    let d = if i == j { n as f64 } else { 0.0 };
                    lu.a[i * n + j] = entry(n, i, j, 1) + d;
                    clu.set(
                        i * n + j,
                        Complex::new(entry(n, i, j, 2) + d, entry(n, i, j, 3)),
                    );
                }
            }
            let (a, ca) = (lu.a.clone(), (clu.re.clone(), clu.im.clone()));
            assert!(lu.factor() && clu.factor(), "n = {n}");
            let b: Vec<f64> = (0..n).map(|i| entry(n, i, n, 4)).collect();
            let mut x = b.clone();
            lu.solve(&mut x);
            let cb: Vec<Complex> = (0..n)
                .map(|i| Complex::new(entry(n, i, n, 5), entry(n, i, n, 6)))
                .collect();
            let mut cx = cb.clone();
            clu.solve(&mut cx);
            let (mut worst, mut cworst) = (0.0f64, 0.0f64);
            for i in 0..n {
                let r: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>() - b[i];
                worst = worst.max(r.abs());
                let mut s = Complex::default();
                for (j, &v) in cx.iter().enumerate() {
                    s = s + Complex::new(ca.0[i * n + j], ca.1[i * n + j]) * v;
                }
                let d = s - cb[i];
                cworst = cworst.max(d.re.abs() + d.im.abs());
            }
            let scale = n as f64 * f64::EPSILON * 64.0;
            assert!(worst <= scale, "n = {n}: real residual {worst:e}");
            assert!(cworst <= scale, "n = {n}: complex residual {cworst:e}");
        }
    }

    /// The interleaved sum is the plain one to rounding, for every length.
    #[test]
    fn dot_is_the_sum_of_products() {
        for n in 0..40 {
            let a: Vec<f64> = (0..n).map(|i| entry(40, i, 0, 7)).collect();
            let b: Vec<f64> = (0..n).map(|i| entry(40, i, 1, 8)).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let bound: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
            let got = dot(&a, &b);
            assert!(
                (got - plain).abs() <= 2.0 * n as f64 * f64::EPSILON * bound,
                "n = {n}: {got} against {plain}"
            );
        }
    }
}
