//! Sea states for the platform: sums of sinusoids, regular or synthesised from
//! a JONSWAP spectrum, reproducible from a seed.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use crate::kernel::trig::sin_cos_slice;
use crate::model::ParamError;
use crate::model::params::positive;

/// One sinusoid `a sin(ω t + φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// `a`, in the unit of the signal (m of heave, or N of force).
    pub amplitude: f64,
    /// `ω`, rad/s.
    pub omega: f64,
    /// `φ`, rad.
    pub phase: f64,
}

/// `s(t) = Σ a_k sin(ω_k t + φ_k)`, with exact derivatives: a platform force,
/// or a prescribed heave `y(t)` with its velocity and acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct Waves {
    components: Arc<[Wave]>,
    last: Last,
}

/// The latest few `(t, s(t), ṡ(t), s̈(t))`. A JONSWAP sea is 200 sines, more than a
/// cable's whole right-hand side; an implicit method evaluates it at the same
/// few times over and over (every Newton iteration visits the step's three
/// stage times in turn, every column of a difference Jacobian the step's
/// start), and a run twice per evaluation (the equations and the work the
/// forcing does). With one entry the stages evicted each other; `RECENT`
/// holds a step's start and its three stages. The value is the same bits
/// either way. Each clone has its own; a thread that finds it busy computes.
/// Boxed: a sea stays small where it is one variant of an enum.
#[derive(Default)]
struct Last(Box<std::sync::Mutex<Recent>>);

/// How many recent times [`Last`] remembers.
const RECENT: usize = 4;

/// A ring of `(t.to_bits(), [s, ṡ, s̈](t))`, the oldest overwritten first.
#[derive(Default)]
struct Recent {
    entries: [Option<(u64, [f64; 3])>; RECENT],
    next: usize,
}

impl Clone for Last {
    fn clone(&self) -> Self {
        Last::default()
    }
}

impl PartialEq for Last {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Last {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Last")
    }
}

impl Waves {
    /// A signal from its components.
    pub fn new(components: Vec<Wave>) -> Self {
        Waves {
            components: components.into(),
            last: Last::default(),
        }
    }

    /// One regular wave, `a sin(ω t + φ)`.
    pub fn regular(amplitude: f64, omega: f64, phase: f64) -> Self {
        Self::new(vec![Wave {
            amplitude,
            omega,
            phase,
        }])
    }

    /// The components.
    pub fn components(&self) -> &[Wave] {
        &self.components
    }

    /// The same signal times `k` (e.g. wave elevation to heave force).
    pub fn scaled(&self, k: f64) -> Self {
        Self::new(
            self.components
                .iter()
                .map(|w| Wave {
                    amplitude: w.amplitude * k,
                    ..*w
                })
                .collect(),
        )
    }

    /// `s(t)`.
    pub fn value(&self, t: f64) -> f64 {
        self.motion(t)[0]
    }

    /// `ṡ(t)`.
    pub fn rate(&self, t: f64) -> f64 {
        self.motion(t)[1]
    }

    /// `s̈(t)`.
    pub fn acceleration(&self, t: f64) -> f64 {
        self.motion(t)[2]
    }

    /// `(s, ṡ, s̈)` at `t`, from one sine and cosine per component: a
    /// prescribed heave asks for all three at each evaluation, and an
    /// explicit method's stages are at times of their own, so three libm
    /// passes over a JONSWAP sea's 200 sines were a quarter of a 3D run.
    /// The phases go through [`sin_cos_slice`] in batches (within 1 ulp of
    /// the correctly rounded values); the sums run in the components' order.
    pub fn motion(&self, t: f64) -> [f64; 3] {
        let key = t.to_bits();
        if let Ok(last) = self.last.0.try_lock()
            && let Some((_, v)) = last.entries.iter().flatten().find(|(k, _)| *k == key)
        {
            return *v;
        }
        const BATCH: usize = 64;
        let (mut phase, mut s, mut c) = ([0.0; BATCH], [0.0; BATCH], [0.0; BATCH]);
        let mut sum = [0.0; 3];
        for batch in self.components.chunks(BATCH) {
            let m = batch.len();
            for (p, w) in phase.iter_mut().zip(batch) {
                *p = w.omega * t + w.phase;
            }
            sin_cos_slice(&phase[..m], &mut s[..m], &mut c[..m]);
            for (k, w) in batch.iter().enumerate() {
                sum[0] += w.amplitude * s[k];
                sum[1] += w.amplitude * w.omega * c[k];
                sum[2] -= w.amplitude * w.omega * w.omega * s[k];
            }
        }
        if let Ok(mut last) = self.last.0.try_lock() {
            let i = last.next;
            last.entries[i] = Some((key, sum));
            last.next = (i + 1) % RECENT;
        }
        sum
    }

    /// The significant height `4 √m₀` of the signal, `m₀ = Σ a²/2`.
    pub fn significant_height(&self) -> f64 {
        4.0 * (self
            .components
            .iter()
            .map(|w| 0.5 * w.amplitude * w.amplitude))
        .sum::<f64>()
        .sqrt()
    }

    /// Every component finite; `field` names the signal in the error.
    pub fn validate(&self, field: &'static str) -> Result<(), ParamError> {
        for w in self.components.iter() {
            for v in [w.amplitude, w.omega, w.phase] {
                if !v.is_finite() {
                    return Err(ParamError::NotFinite {
                        field,
                        link: None,
                        value: v,
                    });
                }
            }
        }
        Ok(())
    }

    /// A wave elevation (m) synthesised from `spec`: see [`Jonswap`].
    pub fn jonswap(spec: &Jonswap) -> Result<Self, ParamError> {
        spec.validate()?;
        let wp = TAU / spec.tp;
        // From 0.25 ωp to 5 ωp the spectrum holds all but ~1e-6 of its energy.
        let (lo, hi) = (0.25 * wp, 5.0 * wp);
        let n = spec.components;
        let dw = (hi - lo) / n as f64;
        let mut rng = SplitMix(spec.seed);
        let mut waves: Vec<Wave> = (0..n)
            .map(|k| {
                // A random frequency within each bin: the sea does not repeat
                // with period 2π/Δω.
                let omega = lo + (k as f64 + rng.unit()) * dw;
                Wave {
                    amplitude: (2.0 * spec.density(omega) * dw).sqrt(),
                    omega,
                    phase: TAU * rng.unit(),
                }
            })
            .collect();
        // Scale to the requested Hs exactly (the discretised spectrum holds
        // m₀ to within a percent or so).
        let hs = 4.0
            * waves
                .iter()
                .map(|w| 0.5 * w.amplitude * w.amplitude)
                .sum::<f64>()
                .sqrt();
        let k = spec.hs / hs;
        for w in &mut waves {
            w.amplitude *= k;
        }
        Ok(Self::new(waves))
    }
}

/// The most sinusoids a [`Jonswap`] sea is synthesised from (each is summed
/// at every evaluation of the force or heave).
pub const MAX_COMPONENTS: usize = 100_000;

/// An irregular sea: the JONSWAP spectrum (DNV-RP-C205 §3.5.5)
/// `S(ω) = A_γ (5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴) γ^r`,
/// `r = exp(−(ω − ωp)² / (2 σ² ωp²))`, `σ = 0.07` below `ωp` and `0.09` above,
/// `A_γ = 1 − 0.287 ln γ`, synthesised as `components` sinusoids with random
/// phases and frequencies from `seed`, then scaled to `Hs` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonswap {
    /// Significant wave height `Hs`, m.
    pub hs: f64,
    /// Peak period `Tp`, s.
    pub tp: f64,
    /// Peak enhancement `γ` (3.3 for the North Sea; 1 gives Pierson–Moskowitz).
    pub gamma: f64,
    /// Seed of the phases and frequencies: the same seed gives the same sea.
    pub seed: u64,
    /// Number of sinusoids.
    pub components: usize,
}

impl Jonswap {
    /// `S(ω)`, m² s.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = TAU / self.tp;
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
        let a_gamma = 1.0 - 0.287 * self.gamma.ln();
        a_gamma * 5.0 / 16.0 * self.hs * self.hs * wp.powi(4) / omega.powi(5)
            * (-1.25 * (wp / omega).powi(4)).exp()
            * self.gamma.powf(r)
    }

    /// `Hs > 0`, `Tp > 0`, `1 ≤ γ ≤ 7` (the range the fit holds for), 1 to
    /// [`MAX_COMPONENTS`] components: the first of [`Jonswap::errors`].
    pub fn validate(&self) -> Result<(), ParamError> {
        self.errors().into_iter().next().map_or(Ok(()), Err)
    }

    /// Every value out of its range (see [`Jonswap::validate`]).
    pub fn errors(&self) -> Vec<ParamError> {
        let mut errors: Vec<ParamError> = [
            positive("jonswap.hs", None, self.hs),
            positive("jonswap.tp", None, self.tp),
        ]
        .into_iter()
        .filter_map(Result::err)
        .collect();
        if !(self.gamma.is_finite() && (1.0..=7.0).contains(&self.gamma)) {
            errors.push(ParamError::Layout(format!(
                "jonswap.gamma must be between 1 and 7, got {}",
                self.gamma
            )));
        }
        if self.components == 0 {
            errors.push(ParamError::Layout(
                "jonswap.components must be at least 1, got 0".into(),
            ));
        } else if self.components > MAX_COMPONENTS {
            errors.push(ParamError::Layout(format!(
                "jonswap.components must be at most {MAX_COMPONENTS}, got {}",
                self.components
            )));
        }
        errors
    }

    /// The peak frequency `ωp = 2π/Tp`, rad/s.
    pub fn peak_omega(&self) -> f64 {
        2.0 * PI / self.tp
    }
}

/// SplitMix64: a tiny, fixed generator, so a seed means the same sea everywhere.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}
