//! `[platform]`: the platform's mass-spring-damper, the wave force on it,
//! and a prescribed motion (a heave, or in 3D a path in space).

use serde::{Deserialize, Serialize};

use cable_runtime::physics::sea::Jonswap;

/// The platform's mass-spring-damper and the wave force on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    /// `M`, kg.
    pub mass: f64,
    /// `k_m`, N/m.
    pub stiffness: f64,
    /// `c_m`, N s/m.
    pub damping: f64,
    /// `T_0(t)`.
    #[serde(default)]
    pub forcing: ForcingSpec,
    /// `"heave"` (the default), `"fixed"`: held at `y(0)`, a fixed support, or
    /// `"prescribed"`: it follows `heave` (and in 3D `surge` and `sway`, or
    /// `track`) whatever the cable does.
    #[serde(default)]
    pub motion: PlatformMotion,
    /// The prescribed heave `y(t)`, m (positive down), for `motion = "prescribed"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave: Option<HeaveSpec>,
    /// The prescribed surge `x(t)` of the hang-off, m, along `+x`
    /// (`dimensions = 3`, `motion = "prescribed"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surge: Option<HeaveSpec>,
    /// The prescribed sway `y(t)` of the hang-off, m, along `+y` (world
    /// frame; not the heave), (`dimensions = 3`, `motion = "prescribed"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sway: Option<HeaveSpec>,
    /// A CSV file of the hang-off's path, header `t,x,y,z` (s, m, world
    /// frame, `z` up), relative to the scenario file's directory; a natural
    /// cubic spline through its rows (`dimensions = 3`, `motion =
    /// "prescribed"`, instead of `surge`, `sway` and `heave`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<String>,
}

/// How the platform moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlatformMotion {
    /// On its mass-spring-damper.
    #[default]
    Heave,
    /// Held still.
    Fixed,
    /// Moved as `platform.heave` (and in 3D `surge`, `sway` or `track`) prescribes.
    Prescribed,
}

impl Default for PlatformSpec {
    fn default() -> Self {
        PlatformSpec {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: ForcingSpec::None {},
            motion: PlatformMotion::Heave,
            heave: None,
            surge: None,
            sway: None,
            track: None,
        }
    }
}

/// The forcing hook: `T_0(t)` on the platform, positive down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ForcingSpec {
    /// No wave force. (A struct variant, so that other keys are errors: serde
    /// lets a unit variant of a tagged enum ignore them.)
    None {},
    /// `F_0 sin(ω t + φ)`, `F_0` in N.
    Harmonic(HarmonicSpec),
    /// An irregular sea: the wave elevation `η(t)` synthesised from a JONSWAP
    /// spectrum, times `gain` (N/m; the platform's hydrostatic stiffness by
    /// default, the long-wave Froude–Krylov force `k_m η`).
    Jonswap(JonswapSpec),
}

impl Default for ForcingSpec {
    fn default() -> Self {
        ForcingSpec::None {}
    }
}

/// A prescribed signal, m: the heave `y(t)` (positive down), or in 3D the
/// surge or sway.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum HeaveSpec {
    /// `a sin(ω t + φ)`, `a` in m.
    Harmonic(HarmonicSpec),
    /// The sea surface of a JONSWAP spectrum: a platform that follows the
    /// waves (no `gain`: the signal is the elevation itself).
    Jonswap(JonswapSpec),
}

/// One sinusoid `a sin(ω t + φ)`: a force (N) or a heave (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSpec {
    /// `a`.
    pub amplitude: f64,
    /// `ω`, rad/s.
    pub omega: f64,
    /// `φ`, rad.
    #[serde(default)]
    pub phase: f64,
}

/// A JONSWAP sea, as [`Jonswap`] describes it, for a force or a heave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JonswapSpec {
    /// Significant wave height `Hs`, m.
    pub hs: f64,
    /// Peak period `Tp`, s.
    pub tp: f64,
    /// Peak enhancement `γ`.
    #[serde(default = "jonswap_gamma")]
    pub gamma: f64,
    /// Seed: the same seed, the same sea.
    #[serde(default)]
    pub seed: u64,
    /// Number of sinusoids.
    #[serde(default = "jonswap_components")]
    pub components: usize,
    /// N per m of elevation, for `platform.forcing` only; `platform.stiffness`
    /// if not given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
}

impl JonswapSpec {
    /// The spectrum, for the runtime.
    pub fn sea(&self) -> Jonswap {
        Jonswap {
            hs: self.hs,
            tp: self.tp,
            gamma: self.gamma,
            seed: self.seed,
            components: self.components,
        }
    }
}

fn jonswap_gamma() -> f64 {
    3.3
}

fn jonswap_components() -> usize {
    200
}
