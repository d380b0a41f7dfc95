//! Dormand–Prince 5(4) with Shampine's 4th-order continuous extension, as in
//! Hairer's `dopri5.f` (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4–5).

use super::adaptive::Scheme;
use super::frames::combine;
use super::settings::Adaptive;
use super::system::System;

/// Nodes `c_i`; stage 7 is `f(t + h, y_new)`, the next step's first (FSAL).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// `a_ij`, row `s` for stage `s`; row 6 is the 5th-order weights `b`.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// `b − b̂`: 5th- minus 4th-order weights, the local error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Coefficients of the interpolant's last term.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Work space: seven stage blocks, a stage state and four interpolant terms.
pub(super) struct Dopri5 {
    n: usize,
    k: Vec<f64>,
    ytmp: Vec<f64>,
    cont: Vec<f64>,
}

impl Scheme for Dopri5 {
    const EXPONENT: f64 = 1.0 / 5.0 - Self::BETA * 0.75;
    const BETA: f64 = 0.04;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 10.0;
    const ORDER: f64 = 5.0;
    const STEP_EVALS: u64 = 6;
    const DENSE_EVALS: u64 = 0;

    fn new(n: usize) -> Self {
        Dopri5 {
            n,
            k: vec![0.0; 7 * n],
            ytmp: vec![0.0; n],
            cont: vec![0.0; 4 * n],
        }
    }

    fn f0(&mut self) -> &mut [f64] {
        &mut self.k[..self.n]
    }

    fn f_new(&self) -> &[f64] {
        &self.k[6 * self.n..]
    }

    fn stages(&self) -> (&[f64], &[f64]) {
        (&self.k, &C)
    }

    fn attempt<S: System + ?Sized>(
        &mut self,
        system: &S,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
        tol: &Adaptive,
    ) -> f64 {
        let n = self.n;
        for s in 1..7 {
            let (done, rest) = self.k.split_at_mut(s * n);
            let state: &mut [f64] = if s == 6 { y_new } else { &mut self.ytmp };
            combine(state, y, h, &A[s][..s], done);
            system.rhs(t + C[s] * h, state, &mut rest[..n]);
        }
        let mut sum = 0.0;
        for i in 0..n {
            let e: f64 = (0..7).map(|j| E[j] * self.k[j * n + i]).sum();
            let sk = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            sum += (h * e / sk).powi(2);
        }
        (sum / n as f64).sqrt()
    }

    fn prepare_dense<S: System + ?Sized>(
        &mut self,
        _system: &S,
        _t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
    ) {
        let (n, k) = (self.n, &self.k);
        let (r2, rest) = self.cont.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, r5) = rest.split_at_mut(n);
        for i in 0..n {
            let ydiff = y_new[i] - y[i];
            let bspl = h * k[i] - ydiff;
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k[6 * n + i] - bspl;
            r5[i] = h * (0..7).map(|j| D[j] * k[j * n + i]).sum::<f64>();
        }
    }

    fn dense(&self, theta: f64, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        let t1 = 1.0 - theta;
        let r = |m: usize, i: usize| self.cont[m * n + i];
        for (i, o) in out.iter_mut().enumerate() {
            *o = y[i] + theta * (r(0, i) + t1 * (r(1, i) + theta * (r(2, i) + t1 * r(3, i))));
        }
    }

    fn accept(&mut self) {
        let n = self.n;
        self.k.copy_within(6 * n..7 * n, 0);
    }
}
