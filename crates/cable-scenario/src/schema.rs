//! The scenario file's schema: the serde types, one per table, with their
//! defaults. Unknown keys are errors everywhere, and every enum table
//! (`platform.forcing`, `platform.heave`, `[drag]`, `[end]`) accepts only the
//! keys of its own kind. The `[platform]` tables are in `schema/platform.rs`,
//! `[seabed]` in `schema/seabed.rs`.

mod platform;
mod seabed;

use std::fmt;
use std::path::PathBuf;

use serde::{Deserialize, Deserializer, Serialize};

use cable_runtime::model::params::{GRAVITY, SEA_WATER_DENSITY, STEEL_DENSITY};

pub use platform::{
    ForcingSpec, HarmonicSpec, HeaveSpec, JonswapSpec, PlatformMotion, PlatformSpec,
};
pub use seabed::SeabedSpec;

/// A whole scenario, as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, used for the output directory: 1 to [`crate::MAX_NAME_LEN`]
    /// letters, digits, `.`, `-` or `_`.
    pub name: String,
    /// `2` (the default): the planar model, in the `x–z` plane; or `3`: the
    /// cable in space (docs/model3d.md), which takes every planar scenario
    /// unchanged and adds the keys marked 3D.
    #[serde(default = "two", skip_serializing_if = "is_two")]
    pub dimensions: u8,
    /// The cable.
    pub cable: CableSpec,
    /// The water.
    #[serde(default)]
    pub water: Water,
    /// The platform, heaving or prescribed.
    #[serde(default)]
    pub platform: PlatformSpec,
    /// The fictitious joints.
    #[serde(default)]
    pub joints: Joints,
    /// Hydrodynamic drag.
    #[serde(default)]
    pub drag: Drag,
    /// The far end.
    pub end: EndSpec,
    /// The seabed, if the cable can reach one (none if not given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seabed: Option<SeabedSpec>,
    /// The state at `t = 0`.
    #[serde(default)]
    pub initial: Initial,
    /// Duration, frames and integrator.
    #[serde(default)]
    pub simulation: Simulation,
    /// What `cable run` writes besides `frames.csv`, `series.csv` and `run.json`.
    #[serde(default)]
    pub output: Output,
    /// The directory the relative paths of the file (`platform.track`) are
    /// read from: the file's own for [`Scenario::from_file`], `None` (the
    /// current directory) for text. Not a key of the file.
    #[serde(skip)]
    pub source_dir: Option<PathBuf>,
}

fn two() -> u8 {
    2
}

fn is_two(d: &u8) -> bool {
    *d == 2
}

/// Optional outputs of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `tensions.csv`: the tension at every joint at every frame.
    #[serde(default)]
    pub tensions: bool,
    /// `frames.png`, `series.png`, `animation.gif` and `viewer.html`.
    #[serde(default = "yes")]
    pub pictures: bool,
    /// The largest estimated size of the CSV files a run may write, bytes;
    /// [`crate::MAX_OUTPUT_BYTES`] if not given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_bytes: Option<u64>,
}

fn yes() -> bool {
    true
}

impl Default for Output {
    fn default() -> Self {
        Output {
            tensions: false,
            pictures: true,
            max_bytes: None,
        }
    }
}

/// A uniform cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableSpec {
    /// Total length `L`, m.
    pub length: f64,
    /// Number of links `n`, 1 to [`cable_runtime::model::params::MAX_LINKS`].
    pub links: usize,
    /// Outer radius `r`, m.
    pub radius: f64,
    /// Density of the cable `ρ_c`, kg/m³.
    pub density: f64,
    /// Added-mass coefficient `C_a` (0, the default, for none): each link
    /// carries `C_a ρ_w π r² l` of water normal to itself.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub added_mass_coefficient: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Sea water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Water {
    /// `ρ_w`, kg/m³.
    pub density: f64,
    /// `g`, m/s².
    pub gravity: f64,
    /// Current at the surface, m/s, horizontal along `+x` (0 for still water),
    /// or in 3D along `current_heading`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub current: f64,
    /// Its shear `dU/dD`, 1/s: `U(D) = current + current_shear · D`, `D` the depth
    /// below the platform's hang-off point. Drag sees it only with `drag.model = "morison"`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub current_shear: f64,
    /// The current's heading, degrees from `+x` towards `+y` (3D only; the
    /// planar model's current flows along `+x`, heading 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub current_heading: f64,
}

impl Default for Water {
    fn default() -> Self {
        Water {
            density: SEA_WATER_DENSITY,
            gravity: GRAVITY,
            current: 0.0,
            current_shear: 0.0,
            current_heading: 0.0,
        }
    }
}

/// Joint springs and dampers; the hang-off joint (joint 1) on its own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joints {
    /// `k_i`, N m/rad, joints 2..n.
    pub stiffness: f64,
    /// `c_i`, N m s/rad, joints 2..n.
    pub damping: f64,
    /// `k_1`, N m/rad (0 pins the hang-off).
    pub hang_off_stiffness: f64,
    /// `c_1`, N m s/rad.
    pub hang_off_damping: f64,
}

impl Default for Joints {
    fn default() -> Self {
        Joints {
            stiffness: 104.7,
            damping: 2.8,
            hang_off_stiffness: 104.7,
            hang_off_damping: 2.8,
        }
    }
}

/// Drag: the paper's Eq. 10, or Morison drag on the velocity relative to the
/// water, each with its own keys. Written as a `[drag]` table tagged by
/// `model`, or as just the law, `drag = "morison"`, with the default coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "model",
    rename_all = "lowercase",
    deny_unknown_fields,
    remote = "Self"
)]
pub enum Drag {
    /// `T_i = −γ_i (l_i²/4) θ̇_i |θ̇_i|`.
    Paper {
        /// `γ_i`.
        #[serde(default = "paper_gamma")]
        gamma: f64,
    },
    /// Normal and tangential drag at each link centre, in the current.
    Morison {
        /// `C_dn`, normal drag coefficient.
        #[serde(default = "morison_normal")]
        normal: f64,
        /// `C_dt`, tangential (skin friction) coefficient.
        #[serde(default = "morison_tangential")]
        tangential: f64,
        /// Hydrodynamic diameter `d`, m; `2 × cable.radius` if not given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        diameter: Option<f64>,
    },
}

/// Which drag law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DragModel {
    /// Eq. 10 of the paper.
    Paper,
    /// Morison drag in the current.
    Morison,
}

impl Drag {
    /// The law with its default coefficients.
    pub fn of(model: DragModel) -> Self {
        match model {
            DragModel::Paper => Drag::Paper {
                gamma: paper_gamma(),
            },
            DragModel::Morison => Drag::Morison {
                normal: morison_normal(),
                tangential: morison_tangential(),
                diameter: None,
            },
        }
    }

    /// Which law.
    pub fn model(&self) -> DragModel {
        match self {
            Drag::Paper { .. } => DragModel::Paper,
            Drag::Morison { .. } => DragModel::Morison,
        }
    }
}

impl Serialize for Drag {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Drag::serialize(self, s)
    }
}

impl<'de> Deserialize<'de> for Drag {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{self, IntoDeserializer};
        struct Either;
        impl<'de> de::Visitor<'de> for Either {
            type Value = Drag;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a `[drag]` table or a drag law, \"paper\" or \"morison\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Drag, E> {
                DragModel::deserialize(v.into_deserializer()).map(Drag::of)
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<Drag, A::Error> {
                Drag::deserialize(de::value::MapAccessDeserializer::new(map))
            }
        }
        d.deserialize_any(Either)
    }
}

/// `γ_i` of the paper.
pub(crate) fn paper_gamma() -> f64 {
    200.0
}

fn morison_normal() -> f64 {
    1.2
}

fn morison_tangential() -> f64 {
    0.008
}

impl Default for Drag {
    fn default() -> Self {
        Drag::of(DragModel::Paper)
    }
}

/// The far end of the cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", try_from = "EndTable")]
pub enum EndSpec {
    /// A terminal mass hanging free.
    Free {
        /// `m_c`, kg.
        mass: f64,
        /// Its density, kg/m³ (sets its upthrust; steel if not given).
        density: f64,
        /// Its added mass `m^a_c`, kg, the same in every direction.
        #[serde(default, skip_serializing_if = "is_zero")]
        added_mass: f64,
        /// Its drag area `C_d A`, m² (Morison drag only).
        #[serde(default, skip_serializing_if = "is_zero")]
        drag_area: f64,
        /// Its contact area on the seabed, m², positive (with `[seabed]` only); the
        /// last node's own, `d l_n / 2` (`d` the diameter), if not given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        contact_area: Option<f64>,
    },
    /// Held at the ground where the initial shape ends (docs/model.md's heavy-mass anchor).
    Fixed {
        /// The anchor body's contact area on the seabed, m², positive (with
        /// `[seabed]` only); the last node's own if not given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        contact_area: Option<f64>,
    },
}

impl EndSpec {
    /// `[end] contact_area`, if given.
    pub fn contact_area(&self) -> Option<f64> {
        match self {
            EndSpec::Free { contact_area, .. } | EndSpec::Fixed { contact_area } => *contact_area,
        }
    }
}

/// `[end]` as written, one table for both kinds. An internally tagged enum
/// buffers its fields, so serde could only point at the table for a wrong
/// one; read as a struct, each error points at its own key.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EndTable {
    kind: EndKind,
    mass: Option<f64>,
    density: Option<f64>,
    added_mass: Option<f64>,
    drag_area: Option<f64>,
    contact_area: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum EndKind {
    Free,
    Fixed,
}

impl TryFrom<EndTable> for EndSpec {
    type Error = String;

    fn try_from(end: EndTable) -> Result<Self, String> {
        // Worded as serde's "unknown field `…`", so that the error points at
        // the key's own line, not the table's.
        if let EndKind::Fixed = end.kind {
            for (key, value) in [("added_mass", end.added_mass), ("drag_area", end.drag_area)] {
                if value.is_some() {
                    return Err(format!(
                        "unknown field `{key}`: a fixed end is held still: it has no \
                         `added_mass` or `drag_area`"
                    ));
                }
            }
        }
        match (end.kind, end.mass, end.density) {
            (EndKind::Free, Some(mass), density) => Ok(EndSpec::Free {
                mass,
                density: density.unwrap_or(STEEL_DENSITY),
                added_mass: end.added_mass.unwrap_or(0.0),
                drag_area: end.drag_area.unwrap_or(0.0),
                contact_area: end.contact_area,
            }),
            (EndKind::Free, None, _) => Err("missing field `mass`".into()),
            (EndKind::Fixed, None, None) => Ok(EndSpec::Fixed {
                contact_area: end.contact_area,
            }),
            (EndKind::Fixed, Some(_), _) => {
                Err("unknown field `mass`: a fixed end has no terminal mass".into())
            }
            (EndKind::Fixed, None, Some(_)) => {
                Err("unknown field `density`: a fixed end has no terminal mass".into())
            }
        }
    }
}

/// The initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// The initial shape.
    pub shape: Shape,
    /// Explicit `θ_i(0)`, rad, for `shape = "angles"` only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub angles: Vec<f64>,
    /// `y(0)`, m (positive down). Not with a prescribed motion (its own
    /// start), nor with `shape = "static"` on a heaving platform, whose
    /// equilibrium sets it; a held platform is held at it.
    #[serde(default)]
    pub y: f64,
    /// `ẏ(0)`, m/s. With a fixed end the links' rates are corrected so that
    /// the anchor starts at rest (docs/model.md, "The fixed end").
    #[serde(default)]
    pub y_rate: f64,
    /// `θ̇_i(0)` for every link, rad/s: each link turning in its vertical
    /// plane (the planar shapes only; 0 with `"directions"`). With a fixed
    /// end, plus the smallest correction that keeps the anchor at rest; a
    /// start where that cancels every rate (a straight run of links turning
    /// about the hang-off) is refused.
    #[serde(default)]
    pub angle_rate: f64,
    /// 3D only, for `shape = "directions"`: each link's direction `[x, y, z]`
    /// from its upper to its lower node, one per link, normalised on reading.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub directions: Vec<Vec<f64>>,
    /// 3D only: the planar shape turned about the vertical by this heading,
    /// degrees from `+x` towards `+y`. For `shape = "static"` in a current
    /// it defaults to `water.current_heading`; a free end's must equal it (it
    /// hangs downstream), an anchored line's may differ: its anchor lies in
    /// this plane and the current carries the shape out of it (solved in
    /// space, as on a seabed sloping across the plane).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<f64>,
    /// 3D only: every link starts turning about the vertical at this rate,
    /// rad/s, `ė_i = swing_rate ẑ × e_i` (added to `angle_rate`'s); with a
    /// fixed end, corrected as `angle_rate` is to keep the anchor at rest.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub swing_rate: f64,
    /// For `shape = "static"` with a fixed end only: where the end is held,
    /// `[x, z]` in m (`z` up, origin at the platform's equilibrium hang-off
    /// point; in 3D, in the vertical plane at the static shape's heading).
    /// Other shapes are anchored where they end.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exactly_two"
    )]
    pub anchor: Option<[f64; 2]>,
}

/// `[x, z]`: an array of exactly two numbers (serde's `[f64; 2]` would drop
/// any more).
fn exactly_two<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v[..] {
        [x, z] => Ok(Some([x, z])),
        _ => Err(serde::de::Error::invalid_length(
            v.len(),
            &"exactly two numbers, [x, z]",
        )),
    }
}

impl Default for Initial {
    fn default() -> Self {
        Initial {
            shape: Shape::Horizontal,
            angles: Vec::new(),
            y: 0.0,
            y_rate: 0.0,
            angle_rate: 0.0,
            directions: Vec::new(),
            heading: None,
            swing_rate: 0.0,
            anchor: None,
        }
    }
}

/// An initial shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// Every `θ_i = π/2`: laid out along the surface.
    Horizontal,
    /// Every `θ_i = 0`: hanging straight down.
    Vertical,
    /// docs/model.md's L: `π/2` for `i ≤ n/2`, then `0`.
    L,
    /// `initial.angles`.
    Angles,
    /// The static equilibrium (`cable static`), with a fixed end held at
    /// `initial.anchor`; `y(0)` is solved for unless the platform is held.
    Static,
    /// 3D only: `initial.directions`, each link's direction in space.
    Directions,
}

/// Duration, frames and integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time, s.
    pub duration: f64,
    /// Interval between frames, s.
    pub frame_dt: f64,
    /// `"dop853"` or `"dopri5"` (adaptive, explicit), `"radau5"` (adaptive,
    /// implicit: for stiff seabed contact), or `"rk4"` (fixed step).
    pub integrator: IntegratorKind,
    /// Relative tolerance (adaptive): at most [`crate::validate::MAX_TOLERANCE`]
    /// (1e-2; the error estimate controls the steps only for errors small
    /// against the state), and 0 (absolute control alone, DOPRI5 and DOP853
    /// only) or at least [`crate::validate::MIN_RTOL`] (10 ε). Default 1e-7.
    #[serde(default = "default_tolerance")]
    pub rtol: f64,
    /// Absolute tolerance (adaptive), in metres, radians and their rates
    /// alike: positive, at most [`crate::validate::MAX_TOLERANCE`]. Default
    /// 1e-7.
    #[serde(default = "default_tolerance")]
    pub atol: f64,
    /// Step (RK4), s. Default 1e-4: only RK4 uses it, so the adaptive
    /// methods' files need not name it.
    #[serde(default = "default_dt")]
    pub dt: f64,
}

fn default_tolerance() -> f64 {
    Simulation::default().rtol
}

fn default_dt() -> f64 {
    Simulation::default().dt
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            duration: 30.0,
            frame_dt: 0.005,
            integrator: IntegratorKind::Dopri5,
            rtol: 1e-7,
            atol: 1e-7,
            dt: 1e-4,
        }
    }
}

/// Which integrator runs the scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// Dormand–Prince 8(5,3), adaptive, with 7th-order dense output.
    Dop853,
    /// Dormand–Prince 5(4), adaptive, with dense output.
    Dopri5,
    /// Classic fixed-step Runge–Kutta.
    Rk4,
    /// Radau IIA of order 5, adaptive and implicit: for stiff seabed contact.
    Radau5,
}
