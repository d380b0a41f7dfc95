//! Scenario files: a cable, its surroundings, an initial shape and a run, in SI
//! units with MODEL.md's names. Unknown keys are errors; every error names the
//! file, the line and the field.

pub mod output;
use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use cable_runtime::analysis::statics::{Equilibrium, StaticsError};
use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{
    ANCHOR_MASS, CableBuilder, CableParams, Current, DragLaw, End, Forcing, Motion, Platform,
    STEEL_DENSITY, Segment, Terminal,
};
use cable_runtime::physics::sea::{Jonswap, Waves};
use cable_runtime::simulate::Schedule;

/// A whole scenario, as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, used for the output directory.
    pub name: String,
    /// The cable.
    pub cable: CableSpec,
    /// The water.
    #[serde(default)]
    pub water: Water,
    /// The heaving platform.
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
    /// The state at `t = 0`.
    #[serde(default)]
    pub initial: Initial,
    /// Duration, frames and integrator.
    #[serde(default)]
    pub simulation: Simulation,
    /// What `cable run` writes besides `frames.csv`, `series.csv` and `run.json`.
    #[serde(default)]
    pub output: Output,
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
}

fn yes() -> bool {
    true
}

impl Default for Output {
    fn default() -> Self {
        Output {
            tensions: false,
            pictures: true,
        }
    }
}

/// A uniform cable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableSpec {
    /// Total length `L`, m.
    pub length: f64,
    /// Number of links `n`.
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
    /// Current at the surface, m/s, horizontal along `+x` (0 for still water).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub current: f64,
    /// Its shear `dU/dD`, 1/s: `U(D) = current + current_shear · D`, `D` the depth
    /// below the platform's hang-off point. Drag sees it only with `drag.model = "morison"`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub current_shear: f64,
}

impl Default for Water {
    fn default() -> Self {
        Water {
            density: cable_runtime::model::params::SEA_WATER_DENSITY,
            gravity: cable_runtime::model::params::GRAVITY,
            current: 0.0,
            current_shear: 0.0,
        }
    }
}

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
    /// `"prescribed"`: it follows `heave` whatever the cable does.
    #[serde(default)]
    pub motion: PlatformMotion,
    /// The prescribed heave `y(t)`, m (positive down), for `motion = "prescribed"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heave: Option<HeaveSpec>,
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
    /// Moved as `platform.heave` prescribes.
    Prescribed,
}

impl Default for PlatformSpec {
    fn default() -> Self {
        PlatformSpec {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: ForcingSpec::None,
            motion: PlatformMotion::Heave,
            heave: None,
        }
    }
}

/// The forcing hook: `T_0(t)` on the platform, positive down.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ForcingSpec {
    /// No wave force.
    #[default]
    None,
    /// `F_0 sin(ω t + φ)`.
    Harmonic {
        /// `F_0`, N.
        amplitude: f64,
        /// `ω`, rad/s.
        omega: f64,
        /// `φ`, rad.
        #[serde(default)]
        phase: f64,
    },
    /// An irregular sea: the wave elevation `η(t)` synthesised from a JONSWAP
    /// spectrum, times `gain` (N/m; the platform's hydrostatic stiffness by
    /// default, the long-wave Froude–Krylov force `k_m η`).
    Jonswap {
        /// Significant wave height `Hs`, m.
        hs: f64,
        /// Peak period `Tp`, s.
        tp: f64,
        /// Peak enhancement `γ`.
        #[serde(default = "jonswap_gamma")]
        gamma: f64,
        /// Seed: the same seed, the same sea.
        #[serde(default)]
        seed: u64,
        /// Number of sinusoids.
        #[serde(default = "jonswap_components")]
        components: usize,
        /// N per m of elevation; `platform.stiffness` if not given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gain: Option<f64>,
    },
}

fn jonswap_gamma() -> f64 {
    3.3
}

fn jonswap_components() -> usize {
    200
}

/// A prescribed heave `y(t)`, m, positive down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum HeaveSpec {
    /// `a sin(ω t + φ)`.
    Harmonic {
        /// `a`, m.
        amplitude: f64,
        /// `ω`, rad/s.
        omega: f64,
        /// `φ`, rad.
        #[serde(default)]
        phase: f64,
    },
    /// The sea surface of a JONSWAP spectrum: a platform that follows the waves.
    Jonswap {
        /// `Hs`, m.
        hs: f64,
        /// `Tp`, s.
        tp: f64,
        /// `γ`.
        #[serde(default = "jonswap_gamma")]
        gamma: f64,
        /// Seed.
        #[serde(default)]
        seed: u64,
        /// Number of sinusoids.
        #[serde(default = "jonswap_components")]
        components: usize,
    },
}

impl HeaveSpec {
    /// The signal `y(t)`.
    pub fn waves(&self) -> Result<Waves, cable_runtime::ParamError> {
        match *self {
            HeaveSpec::Harmonic {
                amplitude,
                omega,
                phase,
            } => Ok(Waves::regular(amplitude, omega, phase)),
            HeaveSpec::Jonswap {
                hs,
                tp,
                gamma,
                seed,
                components,
            } => Waves::jonswap(&Jonswap {
                hs,
                tp,
                gamma,
                seed,
                components,
            }),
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

/// Drag: the paper's Eq. 10, or Morison drag on the velocity relative to the water.
/// Written as a `[drag]` table, or as just the law, `drag = "morison"`, with
/// the default coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct Drag {
    /// `"paper"`: `T_i = −γ_i (l_i²/4) θ̇_i |θ̇_i|`; `"morison"`: normal and
    /// tangential drag at each link centre, in the current.
    pub model: DragModel,
    /// `γ_i` (paper drag).
    #[serde(default = "paper_gamma")]
    pub gamma: f64,
    /// `C_dn`, normal drag coefficient (Morison).
    #[serde(default = "morison_normal")]
    pub normal: f64,
    /// `C_dt`, tangential (skin friction) coefficient (Morison).
    #[serde(default = "morison_tangential")]
    pub tangential: f64,
    /// Hydrodynamic diameter `d`, m (Morison); `2 × cable.radius` if not given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<f64>,
}

impl Serialize for Drag {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Drag::serialize(self, s)
    }
}

impl<'de> Deserialize<'de> for Drag {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{self, IntoDeserializer};
        struct Either;
        impl<'de> de::Visitor<'de> for Either {
            type Value = Drag;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a `[drag]` table or a drag law, \"paper\" or \"morison\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Drag, E> {
                let model = DragModel::deserialize(v.into_deserializer())?;
                Ok(Drag {
                    model,
                    ..Drag::default()
                })
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<Drag, A::Error> {
                Drag::deserialize(de::value::MapAccessDeserializer::new(map))
            }
        }
        d.deserialize_any(Either)
    }
}

fn paper_gamma() -> f64 {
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
        Drag {
            model: DragModel::Paper,
            gamma: paper_gamma(),
            normal: morison_normal(),
            tangential: morison_tangential(),
            diameter: None,
        }
    }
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
    },
    /// Held at the ground where the initial shape ends (MODEL.md's heavy-mass anchor).
    Fixed,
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
        if let (EndKind::Fixed, Some(_), _) | (EndKind::Fixed, _, Some(_)) =
            (&end.kind, end.added_mass, end.drag_area)
        {
            return Err("a fixed end is held still: it has no `added_mass` or `drag_area`".into());
        }
        match (end.kind, end.mass, end.density) {
            (EndKind::Free, Some(mass), density) => Ok(EndSpec::Free {
                mass,
                density: density.unwrap_or(STEEL_DENSITY),
                added_mass: end.added_mass.unwrap_or(0.0),
                drag_area: end.drag_area.unwrap_or(0.0),
            }),
            (EndKind::Free, None, _) => Err("missing field `mass`".into()),
            (EndKind::Fixed, None, None) => Ok(EndSpec::Fixed),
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
    /// Explicit `θ_i(0)`, rad, for `shape = "angles"`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub angles: Vec<f64>,
    /// `y(0)`, m (positive down).
    #[serde(default)]
    pub y: f64,
    /// `ẏ(0)`, m/s.
    #[serde(default)]
    pub y_rate: f64,
    /// `θ̇_i(0)` for every link, rad/s.
    #[serde(default)]
    pub angle_rate: f64,
    /// For `shape = "static"` with a fixed end: where the end is held, `[x, z]`
    /// in m (`z` up, origin at the platform's equilibrium hang-off point).
    /// Other shapes are anchored where they end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anchor: Option<[f64; 2]>,
}

impl Default for Initial {
    fn default() -> Self {
        Initial {
            shape: Shape::Horizontal,
            angles: Vec::new(),
            y: 0.0,
            y_rate: 0.0,
            angle_rate: 0.0,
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
    /// MODEL.md's L: `π/2` for `i ≤ n/2`, then `0`.
    L,
    /// `initial.angles`.
    Angles,
    /// The static equilibrium (`cable static`), with a fixed end held at
    /// `initial.anchor`; `y(0)` is solved for unless the platform is held.
    Static,
}

/// Duration, frames and integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time, s.
    pub duration: f64,
    /// Interval between frames, s.
    pub frame_dt: f64,
    /// `"dop853"` or `"dopri5"` (adaptive), or `"rk4"` (fixed step).
    pub integrator: IntegratorKind,
    /// Relative tolerance (adaptive).
    pub rtol: f64,
    /// Absolute tolerance (adaptive).
    pub atol: f64,
    /// Step (RK4), s.
    pub dt: f64,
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
}

/// What is wrong with a scenario, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// The file (or preset) it came from.
    pub file: String,
    /// 1-based line, where it can be told.
    pub line: Option<usize>,
    /// The dotted field, e.g. `cable.length`.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ScenarioError {}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The line where a dotted key is set; if the file does not set it, the line
/// of the nearest enclosing table it does set (e.g. `[simulation]`).
fn locate(text: &str, path: &[&str]) -> Option<usize> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut span = None;
    for key in path {
        let Some((_, value)) = table.iter().find(|(name, _)| name.get_ref() == key) else {
            break;
        };
        span = Some(value.span());
        match value.get_ref() {
            toml::de::DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    span.map(|s| line_of(text, s.start))
}

/// The dotted key a byte offset of `text` belongs to. In well-formed TOML
/// (serde errors), the innermost key or value whose span holds it; in
/// malformed TOML (syntax errors), read off the line: the key before its `=`
/// under the table header above it, or the header itself.
fn field_at(text: &str, offset: usize) -> Option<String> {
    match toml::de::DeTable::parse(text) {
        Ok(doc) => {
            let mut best = None;
            innermost(doc.get_ref(), offset, &mut Vec::new(), &mut best);
            best.map(|(_, path)| path.join("."))
        }
        Err(_) => field_on_line(text, offset),
    }
}

/// The shortest span holding `offset` among the keys and values of `table`,
/// as `(length, dotted path)`; on a tie the deeper path.
fn innermost(
    table: &toml::de::DeTable<'_>,
    offset: usize,
    path: &mut Vec<String>,
    best: &mut Option<(usize, Vec<String>)>,
) {
    fn consider(
        span: std::ops::Range<usize>,
        offset: usize,
        path: &[String],
        best: &mut Option<(usize, Vec<String>)>,
    ) {
        let better = best.as_ref().is_none_or(|(len, p)| {
            span.len() < *len || (span.len() == *len && path.len() > p.len())
        });
        if span.contains(&offset) && better {
            *best = Some((span.len(), path.to_vec()));
        }
    }
    fn value(
        v: &toml::Spanned<toml::de::DeValue<'_>>,
        offset: usize,
        path: &mut Vec<String>,
        best: &mut Option<(usize, Vec<String>)>,
    ) {
        consider(v.span(), offset, path, best);
        match v.get_ref() {
            toml::de::DeValue::Table(t) => innermost(t, offset, path, best),
            toml::de::DeValue::Array(items) => {
                for item in items.iter() {
                    value(item, offset, path, best);
                }
            }
            _ => {}
        }
    }
    for (key, v) in table.iter() {
        path.push(key.get_ref().to_string());
        consider(key.span(), offset, path, best);
        value(v, offset, path, best);
        path.pop();
    }
}

/// The dotted key on the line of `offset`, from the text alone.
fn field_on_line(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let header = |line: &str| {
        let line = line.trim_start();
        line.starts_with('[').then(|| {
            let name = line.trim_start_matches('[');
            let name = name.split([']', '#']).next().unwrap_or(name);
            name.trim().to_string()
        })
    };
    let line = &text[start..end];
    if let Some(name) = header(line) {
        return (!name.is_empty()).then_some(name);
    }
    let (key, _) = line.split_once('=')?;
    let key: String = key.split('.').map(str::trim).collect::<Vec<_>>().join(".");
    let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.';
    if key.is_empty() || !key.chars().all(bare) {
        return None;
    }
    match text[..start].lines().rev().find_map(header) {
        Some(table) if !table.is_empty() => Some(format!("{table}.{key}")),
        _ => Some(key),
    }
}

/// The first back-quoted word of a serde message such as "missing field `foo`".
fn quoted(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}

/// The dotted field a toml/serde error is about, and its line: the key at the
/// error's span; for a missing or unknown field reported at its table, the
/// table's path with the field's name appended, on the field's own line if
/// the file sets it.
fn serde_location(
    text: &str,
    span: Option<std::ops::Range<usize>>,
    message: &str,
) -> (Option<usize>, Option<String>) {
    let line = span.as_ref().map(|s| line_of(text, s.start));
    let at = span.and_then(|s| field_at(text, s.start));
    let named = ["missing field ", "unknown field "]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(quoted);
    match (at, named) {
        (Some(at), Some(name)) if at != name && !at.ends_with(&format!(".{name}")) => {
            let field = format!("{at}.{name}");
            let path: Vec<&str> = field.split('.').collect();
            (locate(text, &path).or(line), Some(field))
        }
        (at, named) => (line, at.or(named)),
    }
}

impl Scenario {
    /// Parses and validates TOML text; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| {
            let message = e.message().trim().to_string();
            let (line, field) = serde_location(text, e.span(), &message);
            ScenarioError {
                file: file.to_string(),
                line,
                field,
                message,
            }
        })?;
        scenario
            .validate()
            .map_err(|(path, message)| ScenarioError {
                file: file.to_string(),
                line: locate(text, &path.split('.').collect::<Vec<_>>()),
                field: Some(path),
                message,
            })?;
        Ok(scenario)
    }

    /// Reads and validates a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: file.clone(),
            line: None,
            field: None,
            message: format!("cannot read the file: {e}"),
        })?;
        Self::from_toml(&text, &file)
    }

    /// The scenario as TOML, as it will run.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Physical checks, returning the dotted field and what is wrong.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let err = |field: &str, msg: String| Err((field.to_string(), msg));
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                err(field, format!("must be positive and finite, got {v}"))
            }
        };
        let non_negative = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                err(field, format!("must be finite and not negative, got {v}"))
            }
        };
        let finite = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                err(field, format!("must be finite, got {v}"))
            }
        };
        if self.name.trim().is_empty()
            || self.name == "."
            || self.name == ".."
            || self
                .name
                .contains(|c: char| c == '/' || c == '\\' || c.is_control())
        {
            return err(
                "name",
                format!(
                    "`{}` cannot name an output directory: use letters, digits, `-` or `_`",
                    self.name
                ),
            );
        }
        positive("cable.length", self.cable.length)?;
        if self.cable.links == 0 {
            return err("cable.links", "must be at least 1, got 0".into());
        }
        if self.cable.links > 100_000 {
            return err(
                "cable.links",
                format!(
                    "{} is more links than this tool supports (100000)",
                    self.cable.links
                ),
            );
        }
        positive("cable.radius", self.cable.radius)?;
        positive("cable.density", self.cable.density)?;
        non_negative("water.density", self.water.density)?;
        positive("water.gravity", self.water.gravity)?;
        positive("platform.mass", self.platform.mass)?;
        non_negative("platform.stiffness", self.platform.stiffness)?;
        non_negative("platform.damping", self.platform.damping)?;
        non_negative(
            "cable.added_mass_coefficient",
            self.cable.added_mass_coefficient,
        )?;
        finite("water.current", self.water.current)?;
        finite("water.current_shear", self.water.current_shear)?;
        let jonswap = |at: &str, hs: f64, tp: f64, gamma: f64, components: usize| {
            positive(&format!("{at}.hs"), hs)?;
            positive(&format!("{at}.tp"), tp)?;
            if !(gamma.is_finite() && (1.0..=7.0).contains(&gamma)) {
                return err(
                    &format!("{at}.gamma"),
                    format!(
                        "must be between 1 and 7 (the range JONSWAP is fitted for), got {gamma}"
                    ),
                );
            }
            if components == 0 {
                return err(
                    &format!("{at}.components"),
                    "must be at least 1, got 0".into(),
                );
            }
            Ok(())
        };
        match self.platform.forcing {
            ForcingSpec::None => {}
            ForcingSpec::Harmonic {
                amplitude,
                omega,
                phase,
            } => {
                finite("platform.forcing.amplitude", amplitude)?;
                finite("platform.forcing.omega", omega)?;
                finite("platform.forcing.phase", phase)?;
            }
            ForcingSpec::Jonswap {
                hs,
                tp,
                gamma,
                components,
                gain,
                ..
            } => {
                jonswap("platform.forcing", hs, tp, gamma, components)?;
                if let Some(gain) = gain {
                    finite("platform.forcing.gain", gain)?;
                }
            }
        }
        match (self.platform.motion, self.platform.heave) {
            (PlatformMotion::Prescribed, None) => {
                return err(
                    "platform.heave",
                    "`motion = \"prescribed\"` needs `heave = { kind = \"harmonic\", amplitude, omega }` \
                     or `{ kind = \"jonswap\", hs, tp }`"
                        .into(),
                );
            }
            (PlatformMotion::Prescribed, Some(h)) => {
                match h {
                    HeaveSpec::Harmonic {
                        amplitude,
                        omega,
                        phase,
                    } => {
                        finite("platform.heave.amplitude", amplitude)?;
                        finite("platform.heave.omega", omega)?;
                        finite("platform.heave.phase", phase)?;
                    }
                    HeaveSpec::Jonswap {
                        hs,
                        tp,
                        gamma,
                        components,
                        ..
                    } => jonswap("platform.heave", hs, tp, gamma, components)?,
                }
                if self.initial.y != 0.0 || self.initial.y_rate != 0.0 {
                    return err(
                        "initial.y",
                        "a prescribed heave sets y(0) and ẏ(0) itself: leave `initial.y` and \
                         `initial.y_rate` out"
                            .into(),
                    );
                }
            }
            (_, Some(_)) => {
                return err(
                    "platform.heave",
                    "applies with `motion = \"prescribed\"` only".into(),
                );
            }
            (_, None) => {}
        }
        non_negative("joints.stiffness", self.joints.stiffness)?;
        non_negative("joints.damping", self.joints.damping)?;
        non_negative("joints.hang_off_stiffness", self.joints.hang_off_stiffness)?;
        non_negative("joints.hang_off_damping", self.joints.hang_off_damping)?;
        non_negative("drag.gamma", self.drag.gamma)?;
        non_negative("drag.normal", self.drag.normal)?;
        non_negative("drag.tangential", self.drag.tangential)?;
        if let Some(d) = self.drag.diameter {
            positive("drag.diameter", d)?;
        }
        if let EndSpec::Free {
            mass,
            density,
            added_mass,
            drag_area,
        } = self.end
        {
            non_negative("end.mass", mass)?;
            positive("end.density", density)?;
            non_negative("end.added_mass", added_mass)?;
            non_negative("end.drag_area", drag_area)?;
        }
        finite("initial.y", self.initial.y)?;
        finite("initial.y_rate", self.initial.y_rate)?;
        finite("initial.angle_rate", self.initial.angle_rate)?;
        match self.initial.shape {
            Shape::Angles if self.initial.angles.len() != self.cable.links => {
                return err(
                    "initial.angles",
                    format!(
                        "has {} angles, but the cable has {} links",
                        self.initial.angles.len(),
                        self.cable.links
                    ),
                );
            }
            _ if self.initial.angles.iter().any(|a| !a.is_finite()) => {
                return err("initial.angles", "every angle must be finite".into());
            }
            _ => {}
        }
        match (self.initial.anchor, self.end_kind(), self.initial.shape) {
            (Some(a), _, _) if !a.iter().all(|v| v.is_finite()) => {
                return err("initial.anchor", format!("must be finite, got {a:?}"));
            }
            (Some(_), End::Free, _) => {
                return err(
                    "initial.anchor",
                    "only a fixed end is held at an anchor".into(),
                );
            }
            (Some(_), End::Fixed, shape) if shape != Shape::Static => {
                return err(
                    "initial.anchor",
                    "applies with shape = \"static\" only; other shapes are anchored where they end"
                        .into(),
                );
            }
            (None, End::Fixed, Shape::Static) => {
                return err(
                    "initial.anchor",
                    "a fixed end starting from its static shape needs `anchor = [x, z]`, \
                     the point it is held at (m, z up)"
                        .into(),
                );
            }
            _ => {}
        }
        positive("simulation.duration", self.simulation.duration)?;
        positive("simulation.frame_dt", self.simulation.frame_dt)?;
        if self.simulation.frame_dt > self.simulation.duration {
            return err(
                "simulation.frame_dt",
                format!(
                    "{} is longer than the duration {}",
                    self.simulation.frame_dt, self.simulation.duration
                ),
            );
        }
        positive("simulation.rtol", self.simulation.rtol)?;
        positive("simulation.atol", self.simulation.atol)?;
        positive("simulation.dt", self.simulation.dt)?;
        Ok(())
    }

    /// The integrator the scenario asks for.
    pub fn integrator(&self) -> Integrator {
        let sim = &self.simulation;
        match sim.integrator {
            IntegratorKind::Dopri5 => Integrator::dopri5(sim.rtol, sim.atol),
            IntegratorKind::Dop853 => Integrator::dop853(sim.rtol, sim.atol),
            IntegratorKind::Rk4 => Integrator::rk4(sim.dt),
        }
    }

    /// The run's duration and frame interval.
    pub fn schedule(&self) -> Schedule {
        Schedule {
            duration: self.simulation.duration,
            frame_dt: self.simulation.frame_dt,
        }
    }

    /// The end kind.
    pub fn end_kind(&self) -> End {
        match self.end {
            EndSpec::Free { .. } => End::Free,
            EndSpec::Fixed => End::Fixed,
        }
    }

    /// The model parameters this scenario describes.
    pub fn params(&self) -> Result<CableParams, cable_runtime::ParamError> {
        let c = &self.cable;
        let terminal = match self.end {
            EndSpec::Free {
                mass,
                density,
                added_mass,
                drag_area,
            } => Terminal {
                added_mass,
                drag_area,
                ..Terminal::of_density(mass, density, self.water.density)
            },
            EndSpec::Fixed => Terminal {
                mass: ANCHOR_MASS,
                ..Terminal::default()
            },
        };
        let forcing = match self.platform.forcing {
            ForcingSpec::None => Forcing::None,
            ForcingSpec::Harmonic {
                amplitude,
                omega,
                phase,
            } => Forcing::Harmonic {
                amplitude,
                omega,
                phase,
            },
            ForcingSpec::Jonswap {
                hs,
                tp,
                gamma,
                seed,
                components,
                gain,
            } => Forcing::Waves(
                Waves::jonswap(&Jonswap {
                    hs,
                    tp,
                    gamma,
                    seed,
                    components,
                })?
                .scaled(gain.unwrap_or(self.platform.stiffness)),
            ),
        };
        let motion = match (self.platform.motion, &self.platform.heave) {
            (PlatformMotion::Heave, _) => Motion::Heave,
            (PlatformMotion::Fixed, _) => Motion::Fixed,
            (PlatformMotion::Prescribed, Some(h)) => Motion::Prescribed(h.waves()?),
            (PlatformMotion::Prescribed, None) => {
                return Err(cable_runtime::ParamError::Layout(
                    "a prescribed platform motion needs `platform.heave`".into(),
                ));
            }
        };
        let drag = match self.drag.model {
            DragModel::Paper => DragLaw::Paper,
            DragModel::Morison => DragLaw::Morison {
                normal: self.drag.normal,
                tangential: self.drag.tangential,
            },
        };
        CableBuilder::new(self.end_kind())
            .segment(Segment {
                length: c.length,
                links: c.links,
                radius: c.radius,
                density: c.density,
                joint_stiffness: self.joints.stiffness,
                joint_damping: self.joints.damping,
                drag: self.drag.gamma,
                added_mass_coefficient: self.cable.added_mass_coefficient,
            })
            .hang_off(self.joints.hang_off_stiffness, self.joints.hang_off_damping)
            .platform(Platform {
                mass: self.platform.mass,
                stiffness: self.platform.stiffness,
                damping: self.platform.damping,
                forcing,
                motion,
            })
            .terminal(terminal)
            .water_density(self.water.density)
            .drag(drag)
            .current(Current {
                surface: self.water.current,
                shear: self.water.current_shear,
            })
            .gravity(self.water.gravity)
            .build()
            .map(|mut p| {
                if let Some(d) = self.drag.diameter {
                    p.links.iter_mut().for_each(|l| l.diameter = d);
                }
                p
            })
    }

    /// `(q(0), q̇(0))`, or why the static initial shape has no equilibrium.
    pub fn initial_state(&self) -> Result<(Vec<f64>, Vec<f64>), StaticsError> {
        let n = self.cable.links;
        let q = match self.initial.shape {
            Shape::Static => self.equilibrium()?.q,
            _ => self.geometric_shape(),
        };
        let mut q = q;
        let mut qd = vec![self.initial.y_rate];
        qd.extend(std::iter::repeat_n(self.initial.angle_rate, n));
        // A prescribed heave starts where and as fast as its signal does.
        if let (PlatformMotion::Prescribed, Some(h)) = (self.platform.motion, &self.platform.heave)
        {
            let w = h.waves()?;
            q[0] = w.value(0.0);
            qd[0] = w.rate(0.0);
        }
        Ok((q, qd))
    }

    /// `q(0)` of the shapes given by geometry (all but `"static"`).
    fn geometric_shape(&self) -> Vec<f64> {
        let n = self.cable.links;
        let mut q = vec![self.initial.y];
        q.extend((1..=n).map(|i| match self.initial.shape {
            Shape::Horizontal => FRAC_PI_2,
            Shape::Vertical | Shape::Static => 0.0,
            Shape::L if i <= n / 2 => FRAC_PI_2,
            Shape::L => 0.0,
            Shape::Angles => self.initial.angles[i - 1],
        }));
        q
    }

    /// Where a fixed end is held, `[x, z]` (m, `z` up): `initial.anchor` for
    /// the static shape, else where the initial shape ends. `None` for a free end.
    pub fn anchor(&self) -> Option<[f64; 2]> {
        if self.end_kind() != End::Fixed {
            return None;
        }
        if self.initial.shape == Shape::Static {
            return self.initial.anchor;
        }
        let l = self.cable.length / self.cable.links as f64;
        let q = self.geometric_shape();
        let x = q[1..].iter().map(|t| l * t.sin()).sum();
        let d = q[0] + q[1..].iter().map(|t| l * t.cos()).sum::<f64>();
        Some([x, -d])
    }

    /// The static equilibrium of this scenario's cable (see [`cable_runtime::analysis::statics`]),
    /// with a fixed end held at [`Scenario::anchor`] and a held platform at `initial.y`.
    pub fn equilibrium(&self) -> Result<Equilibrium, StaticsError> {
        let params = self.params()?;
        cable_runtime::analysis::statics::solve(&params, self.initial.y, self.anchor())
    }

    /// A built-in scenario by name.
    pub fn preset(name: &str) -> Option<Self> {
        let text = preset_toml(name)?;
        Self::from_toml(text, name).ok()
    }
}

/// Names and one-line descriptions of the built-in scenarios.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "paper-free",
        "MODEL.md's free end: n = 60, 60 kg steel terminal mass, laid out horizontally, 30 s",
    ),
    (
        "paper-fixed",
        "MODEL.md's fixed end: n = 80, anchored where the initial L ends, 15 s",
    ),
    (
        "tether-current",
        "a 100 m ROV tether with a 200 kg vehicle in a 1 m/s current: Morison drag, added mass, 60 s",
    ),
];

/// A preset as a commented TOML file, ready to edit.
pub fn preset_toml(name: &str) -> Option<&'static str> {
    match name {
        "paper-free" => Some(include_str!("../presets/paper-free.toml")),
        "paper-fixed" => Some(include_str!("../presets/paper-fixed.toml")),
        "tether-current" => Some(include_str!("../presets/tether-current.toml")),
        _ => None,
    }
}
