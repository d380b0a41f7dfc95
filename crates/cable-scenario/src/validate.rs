//! Physical checks of a parsed scenario. Every problem is collected, each
//! with its dotted field: first each value on its own (ranges delegated to
//! the runtime's own checks), then keys that do not apply (shape-, law- and
//! kind-specific ones), then the run's size ([`crate::limits`]), and last,
//! once every input is good, the quantities derived from them (link mass,
//! length, wet mass, added mass, …) through the runtime's validation of the
//! parameters, each named by the input fields it comes from.

use cable_runtime::ParamError;
use cable_runtime::model::params::{self, End, MAX_LINKS};

use crate::limits::num;
use crate::schema::{
    Drag, EndSpec, ForcingSpec, HarmonicSpec, HeaveSpec, IntegratorKind, JonswapSpec,
    PlatformMotion, Scenario, Shape,
};
use crate::span::clip;

/// The largest `simulation.rtol` and `atol` of an adaptive method: an error
/// of 1 % of each step's state, the loosest an asymptotic error estimate
/// still controls.
pub const MAX_TOLERANCE: f64 = 1e-2;

/// The smallest positive `simulation.rtol`: 10 ε, below which no step can
/// be held to its relative error by rounding (Hairer's RADAU5 bound).
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// The longest scenario name, in characters.
pub const MAX_NAME_LEN: usize = 100;

/// One problem of a scenario: the dotted field and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// The dotted field, e.g. `cable.length`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// What the command line adds to a run, for the checks of its size.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunFlags {
    /// `tensions.csv` is asked for (`--tensions`), whatever `output.tensions` says.
    pub tensions: bool,
    /// No limit on the estimated output size (`--allow-large-output`).
    pub allow_large_output: bool,
}

/// The problems found so far.
#[derive(Debug, Default)]
pub(crate) struct Checks {
    pub(crate) problems: Vec<Problem>,
}

/// The runtime's message without its field: `must be positive and finite, got 0`.
fn runtime_message(e: &ParamError) -> String {
    let text = e.to_string();
    let rest = match e {
        ParamError::NotPositive { field, link, .. }
        | ParamError::Negative { field, link, .. }
        | ParamError::NotFinite { field, link, .. } => {
            let rest = text.strip_prefix(field).unwrap_or(&text);
            match link {
                Some(i) => rest
                    .trim_start()
                    .strip_prefix(&format!("of link {i}"))
                    .unwrap_or(rest),
                None => rest,
            }
        }
        ParamError::Layout(s) => s.split_once(' ').map_or(s.as_str(), |(_, rest)| rest),
        _ => &text,
    };
    let rest = rest.trim();
    // The value in exponent form where it would be a long run of digits.
    match e {
        ParamError::NotPositive { value, .. }
        | ParamError::Negative { value, .. }
        | ParamError::NotFinite { value, .. } => match rest.strip_suffix(&value.to_string()) {
            Some(head) => format!("{head}{}", num(*value)),
            None => rest.to_string(),
        },
        _ => rest.to_string(),
    }
}

/// The field a runtime error names: a value's name, or the first word of a
/// layout message such as `jonswap.gamma must be …`.
fn runtime_field(e: &ParamError) -> Option<&str> {
    match e {
        ParamError::NotPositive { field, .. }
        | ParamError::Negative { field, .. }
        | ParamError::NotFinite { field, .. } => Some(field),
        ParamError::Layout(s) => s.split_once(' ').map(|(f, _)| f),
        _ => None,
    }
}

impl Checks {
    pub(crate) fn fail(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            field: field.into(),
            message: message.into(),
        });
    }

    fn runtime(&mut self, field: &str, check: Result<(), ParamError>) -> bool {
        match check {
            Ok(()) => true,
            Err(e) => {
                self.fail(field, runtime_message(&e));
                false
            }
        }
    }

    pub(crate) fn positive(&mut self, field: &str, v: f64) -> bool {
        self.runtime(field, params::positive("", None, v))
    }

    pub(crate) fn non_negative(&mut self, field: &str, v: f64) -> bool {
        self.runtime(field, params::non_negative("", None, v))
    }

    pub(crate) fn finite(&mut self, field: &str, v: f64) -> bool {
        self.runtime(field, params::finite("", None, v))
    }

    fn harmonic(&mut self, at: &str, h: &HarmonicSpec) {
        self.finite(&format!("{at}.amplitude"), h.amplitude);
        self.finite(&format!("{at}.omega"), h.omega);
        self.finite(&format!("{at}.phase"), h.phase);
    }

    /// The spectrum's ranges, as the runtime checks them (`jonswap.hs` of
    /// its errors becomes `{at}.hs`).
    fn jonswap(&mut self, at: &str, j: &JonswapSpec) {
        for e in j.sea().errors() {
            let key = runtime_field(&e)
                .and_then(|f| f.strip_prefix("jonswap."))
                .unwrap_or("kind");
            self.fail(format!("{at}.{key}"), runtime_message(&e));
        }
    }
}

impl Scenario {
    /// Every physical problem of the scenario, for a run with no flags.
    pub fn validate(&self) -> Result<(), Vec<Problem>> {
        self.validate_with(&RunFlags::default())
    }

    /// Every physical problem of the scenario, for a run with `flags`.
    pub fn validate_with(&self, flags: &RunFlags) -> Result<(), Vec<Problem>> {
        let mut c = Checks::default();
        self.check_name(&mut c);
        self.check_cable(&mut c);
        self.check_platform(&mut c);
        self.check_joints_and_drag(&mut c);
        self.check_end(&mut c);
        self.check_seabed(&mut c);
        self.check_initial(&mut c);
        self.check_space(&mut c);
        self.check_simulation(&mut c);
        if c.problems.is_empty() {
            self.check_size(&mut c, flags);
        }
        if c.problems.is_empty() {
            self.check_derived(&mut c);
        }
        if c.problems.is_empty() {
            Ok(())
        } else {
            Err(c.problems)
        }
    }

    fn check_name(&self, c: &mut Checks) {
        let name = &self.name;
        let count = name.chars().count();
        let allowed = |ch: char| ch.is_ascii_alphanumeric() || matches!(ch, '.' | '-' | '_');
        if !(1..=MAX_NAME_LEN).contains(&count)
            || !name.chars().all(allowed)
            || name == "."
            || name == ".."
        {
            c.fail(
                "name",
                format!(
                    "`{}` cannot name an output directory: use 1 to {MAX_NAME_LEN} letters, \
                     digits, `.`, `-` or `_`{}",
                    clip(name),
                    if name == "." || name == ".." {
                        ", other than `.` and `..`"
                    } else {
                        ""
                    }
                ),
            );
        }
    }

    fn check_cable(&self, c: &mut Checks) {
        let cable = &self.cable;
        c.positive("cable.length", cable.length);
        match cable.links {
            0 => c.fail("cable.links", "must be at least 1, got 0"),
            n if n > MAX_LINKS => c.fail(
                "cable.links",
                ParamError::TooManyLinks {
                    links: n,
                    max: MAX_LINKS,
                }
                .to_string(),
            ),
            _ => {}
        }
        c.positive("cable.radius", cable.radius);
        c.positive("cable.density", cable.density);
        c.non_negative("cable.added_mass_coefficient", cable.added_mass_coefficient);
        c.non_negative("water.density", self.water.density);
        c.positive("water.gravity", self.water.gravity);
        c.finite("water.current", self.water.current);
        c.finite("water.current_shear", self.water.current_shear);
    }

    fn check_platform(&self, c: &mut Checks) {
        let p = &self.platform;
        c.positive("platform.mass", p.mass);
        c.non_negative("platform.stiffness", p.stiffness);
        c.non_negative("platform.damping", p.damping);
        match &p.forcing {
            ForcingSpec::None {} => {}
            ForcingSpec::Harmonic(h) => c.harmonic("platform.forcing", h),
            ForcingSpec::Jonswap(j) => {
                c.jonswap("platform.forcing", j);
                if let Some(gain) = j.gain {
                    c.finite("platform.forcing.gain", gain);
                }
            }
        }
        self.check_prescribed(c);
    }

    /// The prescribed motion's signals, each only with `motion = "prescribed"`
    /// (the 3D keys' own checks are in [`crate::validate3d`]).
    fn check_prescribed(&self, c: &mut Checks) {
        let p = &self.platform;
        let prescribed = p.motion == PlatformMotion::Prescribed;
        for (field, signal) in [
            ("platform.heave", &p.heave),
            ("platform.surge", &p.surge),
            ("platform.sway", &p.sway),
        ] {
            match signal {
                Some(_) if !prescribed => {
                    c.fail(field, "applies with `motion = \"prescribed\"` only");
                }
                Some(HeaveSpec::Harmonic(h)) => c.harmonic(field, h),
                Some(HeaveSpec::Jonswap(j)) => {
                    c.jonswap(field, j);
                    if j.gain.is_some() {
                        c.fail(
                            format!("{field}.gain"),
                            "applies to `platform.forcing` only: a prescribed motion is \
                             the sea surface itself, in m",
                        );
                    }
                }
                None => {}
            }
        }
        // The wave force moves a platform on its mass-spring-damper only:
        // a fixed or prescribed one would run as if it were not there,
        // while run.json recorded it.
        if p.motion != PlatformMotion::Heave && !matches!(p.forcing, ForcingSpec::None {}) {
            c.fail(
                "platform.forcing",
                "applies with `motion = \"heave\"` only (a fixed or prescribed platform does \
                 not answer the wave force): remove it, or set `forcing = { kind = \"none\" }`",
            );
        }
        if p.track.is_some() && !prescribed {
            c.fail(
                "platform.track",
                "applies with `motion = \"prescribed\"` only",
            );
        }
        if !prescribed {
            return;
        }
        let path = p.surge.is_some() || p.sway.is_some() || p.track.is_some();
        match (path, &p.heave) {
            (false, None) if self.dimensions == 3 => c.fail(
                "platform.motion",
                "`motion = \"prescribed\"` needs at least one of `surge`, `sway` and `heave` \
                 (each `{ kind = \"harmonic\", amplitude, omega }` or `{ kind = \"jonswap\", \
                 hs, tp }`), or `track = \"file.csv\"`",
            ),
            (false, None) => c.fail(
                "platform.heave",
                "`motion = \"prescribed\"` needs `heave = { kind = \"harmonic\", amplitude, omega }` \
                 or `{ kind = \"jonswap\", hs, tp }`",
            ),
            _ => {
                let what = if path {
                    "a prescribed path sets the hang-off's start P_0(0) and Ṗ_0(0) itself"
                } else {
                    "a prescribed heave sets y(0) and ẏ(0) itself"
                };
                for (field, v) in [
                    ("initial.y", self.initial.y),
                    ("initial.y_rate", self.initial.y_rate),
                ] {
                    if v != 0.0 {
                        c.fail(field, format!("{what}: leave `{field}` out"));
                    }
                }
            }
        }
    }

    fn check_joints_and_drag(&self, c: &mut Checks) {
        let j = &self.joints;
        c.non_negative("joints.stiffness", j.stiffness);
        c.non_negative("joints.damping", j.damping);
        c.non_negative("joints.hang_off_stiffness", j.hang_off_stiffness);
        c.non_negative("joints.hang_off_damping", j.hang_off_damping);
        match self.drag {
            Drag::Paper { gamma } => {
                c.non_negative("drag.gamma", gamma);
            }
            Drag::Morison {
                normal,
                tangential,
                diameter,
            } => {
                c.non_negative("drag.normal", normal);
                c.non_negative("drag.tangential", tangential);
                if let Some(d) = diameter {
                    c.positive("drag.diameter", d);
                }
            }
        }
    }

    fn check_end(&self, c: &mut Checks) {
        if let EndSpec::Free {
            mass,
            density,
            added_mass,
            drag_area,
            ..
        } = self.end
        {
            c.non_negative("end.mass", mass);
            c.positive("end.density", density);
            c.non_negative("end.added_mass", added_mass);
            c.non_negative("end.drag_area", drag_area);
        }
    }

    fn check_initial(&self, c: &mut Checks) {
        let i = &self.initial;
        c.finite("initial.y", i.y);
        c.finite("initial.y_rate", i.y_rate);
        c.finite("initial.angle_rate", i.angle_rate);
        if i.shape == Shape::Angles {
            if i.angles.len() != self.cable.links {
                c.fail(
                    "initial.angles",
                    format!(
                        "has {} angles, but the cable has {} links",
                        i.angles.len(),
                        self.cable.links
                    ),
                );
            } else if i.angles.iter().any(|a| !a.is_finite()) {
                c.fail("initial.angles", "every angle must be finite");
            }
        } else if !i.angles.is_empty() {
            c.fail(
                "initial.angles",
                "applies with shape = \"angles\" only; leave it out or set the shape",
            );
        }
        if i.shape == Shape::Static && self.platform.motion == PlatformMotion::Heave && i.y != 0.0 {
            c.fail(
                "initial.y",
                "a heaving platform's static equilibrium sets y(0): the cable's weight \
                 against platform.stiffness; leave `initial.y` out, or hold the platform \
                 (`motion = \"fixed\"`) at it",
            );
        }
        match (i.anchor, self.end_kind(), i.shape) {
            (Some(a), _, _) if !a.iter().all(|v| v.is_finite()) => {
                c.fail("initial.anchor", format!("must be finite, got {a:?}"));
            }
            (Some(_), End::Free, _) => {
                c.fail("initial.anchor", "only a fixed end is held at an anchor");
            }
            (Some(_), End::Fixed, shape) if shape != Shape::Static => c.fail(
                "initial.anchor",
                "applies with shape = \"static\" only; other shapes are anchored where they end",
            ),
            (None, End::Fixed, Shape::Static) => c.fail(
                "initial.anchor",
                "a fixed end starting from its static shape needs `anchor = [x, z]`, \
                 the point it is held at (m, z up)",
            ),
            _ => {}
        }
    }

    fn check_simulation(&self, c: &mut Checks) {
        let s = &self.simulation;
        let duration = c.positive("simulation.duration", s.duration);
        if c.positive("simulation.frame_dt", s.frame_dt) && duration && s.frame_dt > s.duration {
            c.fail(
                "simulation.frame_dt",
                format!(
                    "{} is longer than the duration {}",
                    num(s.frame_dt),
                    num(s.duration)
                ),
            );
        }
        if s.integrator == IntegratorKind::Rk4 {
            c.positive("simulation.rtol", s.rtol);
            c.positive("simulation.atol", s.atol);
        } else {
            self.check_tolerances(c);
        }
        c.positive("simulation.dt", s.dt);
    }

    /// The adaptive methods' tolerances: each at most [`MAX_TOLERANCE`], the
    /// relative one 0 (explicit methods only: pure absolute control) or at
    /// least [`MIN_RTOL`], the absolute one positive.
    fn check_tolerances(&self, c: &mut Checks) {
        let s = &self.simulation;
        let why = "the error estimate that sizes the steps holds only for errors small \
                   against the state (metres, radians, unit directions, all of order 1); \
                   beyond it the steps are not controlled (rtol = 0.1 drifted paper-free's \
                   energy by 4 %)";
        if c.non_negative("simulation.rtol", s.rtol) {
            if s.rtol > MAX_TOLERANCE {
                c.fail(
                    "simulation.rtol",
                    format!(
                        "must be at most {}, got {}: {why}",
                        num(MAX_TOLERANCE),
                        num(s.rtol)
                    ),
                );
            } else if s.integrator == IntegratorKind::Radau5 && s.rtol < MIN_RTOL {
                c.fail(
                    "simulation.rtol",
                    format!(
                        "must be at least {} for radau5, got {}: its Newton iteration stops at \
                         a fraction of rtol (Hairer's RADAU5 refuses rtol ≤ 10 ε); for pure \
                         absolute error control (rtol = 0) use dopri5 or dop853",
                        num(MIN_RTOL),
                        num(s.rtol)
                    ),
                );
            } else if s.rtol > 0.0 && s.rtol < MIN_RTOL {
                c.fail(
                    "simulation.rtol",
                    format!(
                        "must be 0 (absolute error control alone, by atol) or at least {}, \
                         got {}: no step can be held to a relative error below rounding",
                        num(MIN_RTOL),
                        num(s.rtol)
                    ),
                );
            }
        }
        if c.positive("simulation.atol", s.atol) && s.atol > MAX_TOLERANCE {
            c.fail(
                "simulation.atol",
                format!(
                    "must be at most {}, got {}: {why}",
                    num(MAX_TOLERANCE),
                    num(s.atol)
                ),
            );
        }
    }

    /// The derived quantities, through the runtime's own validation of the
    /// parameters (which stops at its first problem); then where the start
    /// lies against the seabed ([`crate::validate_seabed`]).
    fn check_derived(&self, c: &mut Checks) {
        let e = match self.params() {
            Ok(p) => {
                self.check_link_terms(c, &p);
                self.check_anchor_at_rest(c);
                return self.check_seabed_start(c, &p);
            }
            Err(e) => e,
        };
        let field = runtime_field(&e).unwrap_or("");
        if field.starts_with("seabed.") || field == "end.contact_area" {
            return c.fail(field, runtime_message(&e));
        }
        let (field, what) = match field {
            "length" | "segment.length" => (
                "cable.length",
                "the link length (cable.length / cable.links)",
            ),
            "mass" => (
                "cable.radius",
                "the link mass (cable.density · π cable.radius² · cable.length / cable.links)",
            ),
            "wet_mass" => (
                "cable.density",
                "the link wet mass ((cable.density − water.density) · π cable.radius² · \
                 cable.length / cable.links)",
            ),
            "added_mass" => (
                "cable.added_mass_coefficient",
                "the link added mass (cable.added_mass_coefficient · water.density · \
                 π cable.radius² · cable.length / cable.links)",
            ),
            "diameter" => ("cable.radius", "the drag diameter (2 · cable.radius)"),
            "drag" => ("drag.gamma", "the link drag (drag.gamma)"),
            "terminal.wet_mass" => (
                "end.density",
                "the end's wet mass (end.mass · (1 − water.density / end.density))",
            ),
            "platform.forcing" => (
                "platform.forcing",
                "the wave force (the sea's elevation times its gain)",
            ),
            "platform.heave" => ("platform.heave", "the prescribed heave"),
            "platform.surge" => ("platform.surge", "the prescribed surge"),
            "platform.sway" => ("platform.sway", "the prescribed sway"),
            "platform.track" => ("platform.track", "the track"),
            "current.heading" => ("water.current_heading", "the current's heading"),
            "segment.radius" => ("cable.radius", "the radius"),
            "segment.density" => ("cable.density", "the density"),
            "water_density" => ("water.density", "the water density"),
            "gravity" => ("water.gravity", "gravity"),
            _ => return c.fail("cable", e.to_string()),
        };
        c.fail(field, format!("{what} {}", runtime_message(&e)));
    }
}

impl Scenario {
    /// The terms of the equations the runtime does not bound: the paper
    /// drag's `γ l²/4` and a link's moment `m l²` (its own inertia).
    fn check_link_terms(&self, c: &mut Checks, p: &cable_runtime::CableParams) {
        let Some(link) = p.links.first() else {
            return;
        };
        let l2 = link.length * link.length;
        if matches!(self.drag, Drag::Paper { .. }) && !(link.drag * l2 / 4.0).is_finite() {
            c.fail(
                "drag.gamma",
                format!(
                    "the link drag (drag.gamma · (cable.length / cable.links)² / 4) must be \
                     finite, got {}",
                    num(link.drag * l2 / 4.0)
                ),
            );
        }
        if !(link.mass * l2).is_finite() {
            c.fail(
                "cable.length",
                format!(
                    "the link's moment of inertia (its mass times (cable.length / \
                     cable.links)²) must be finite, got {}",
                    num(link.mass * l2)
                ),
            );
        }
    }
}

/// How fast, relative to the start's own speeds (`|Ṗ_0| + Σ l |ė_i|` as the
/// keys give them), a fixed end's anchor may start, and how little of the
/// links' motion holding it may leave: the rounding of the correction.
const ANCHOR_AT_REST: f64 = 1e-9;

impl Scenario {
    /// A fixed end's anchor starts at rest: the start's rates are corrected
    /// to hold it (`hold_the_anchor`). Refused, naming the field that moves
    /// the anchor and the speed it would give it: a start the correction
    /// cannot hold (a line running straight along one direction, moved
    /// along it or turned whole), and one it holds only by stopping every
    /// link, so that the rates asked for would be silently void (the L of
    /// `paper-fixed` with `angle_rate`: each straight half turning as one).
    /// Only a start with rates is built.
    fn check_anchor_at_rest(&self, c: &mut Checks) {
        let i = &self.initial;
        let prescribed = self.platform.motion == PlatformMotion::Prescribed;
        if self.end_kind() != End::Fixed
            || (i.y_rate == 0.0 && i.angle_rate == 0.0 && i.swing_rate == 0.0 && !prescribed)
        {
            return;
        }
        let start = match self.dimensions {
            3 => self.start_3d(),
            _ => self
                .planar_start()
                .map(|(q, qd)| cable_runtime::space::from_planar(&q, &qd)),
        };
        let Ok((q, asked)) = start else {
            return;
        };
        let mut held = asked.clone();
        self.hold_the_anchor(&q, &mut held);
        let (v, scale) = self.end_velocity(&q, &asked);
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let (after, _) = self.end_velocity(&q, &held);
        let moving = (after[0].powi(2) + after[1].powi(2) + after[2].powi(2)).sqrt();
        let links = |qd: &[f64]| self.end_velocity(&q, &[&[0.0; 3], &qd[3..]].concat()).1;
        let why = if moving > ANCHOR_AT_REST * scale {
            "the initial shape runs straight from the hang-off to the anchor, so no rates of \
             its links hold the anchor still against this start"
        } else if held[..3] == [0.0; 3] && links(&held) <= ANCHOR_AT_REST * links(&asked) {
            "the links' rates that hold it still cancel every rate asked for, and the line \
             would start at rest: on this shape each straight run of links turns as one, \
             about the hang-off, and carries the anchor with it"
        } else {
            return;
        };
        let p = &self.platform;
        let field = [
            ("initial.y_rate", i.y_rate != 0.0),
            ("initial.angle_rate", i.angle_rate != 0.0),
            ("initial.swing_rate", i.swing_rate != 0.0),
            ("platform.track", prescribed && p.track.is_some()),
            ("platform.heave", prescribed && p.heave.is_some()),
            ("platform.surge", prescribed && p.surge.is_some()),
            ("platform.sway", prescribed && p.sway.is_some()),
        ]
        .into_iter()
        .find_map(|(f, moves)| moves.then_some(f))
        .unwrap_or("initial");
        c.fail(
            field,
            format!(
                "the fixed end's anchor would start moving at {} m/s: a fixed end starts at \
                 rest (docs/model.md, \"The fixed end\"), but {why}; start the line at rest, \
                 or from a shape its anchor can be held in",
                num(format!("{speed:.5e}").parse().unwrap_or(speed))
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_free() -> Scenario {
        Scenario::preset("paper-free").unwrap()
    }

    #[test]
    fn every_problem_is_reported() {
        let mut s = paper_free();
        s.cable.length = -1.0;
        s.cable.radius = f64::NAN;
        s.simulation.dt = 0.0;
        let fields: Vec<String> = s
            .validate()
            .unwrap_err()
            .into_iter()
            .map(|p| p.field)
            .collect();
        assert_eq!(
            fields,
            ["cable.length", "cable.radius", "simulation.dt"],
            "{fields:?}"
        );
    }

    /// Every unknown key is listed with its own line and field, in tables
    /// and inline tables alike (serde stops at the first).
    #[test]
    fn every_unknown_key_is_reported() {
        let text = crate::preset_toml("paper-free")
            .unwrap()
            .replace("radius = 0.01", "raduis = 0.01")
            .replace("gamma = 200.0", "gamma = 200.0\ngama = 1.0")
            .replace(
                "forcing = { kind = \"none\" }",
                "forcing = { kind = \"none\", amplitud = 1.0 }",
            )
            .replace("rtol = 1e-7", "rtool = 1e-7");
        let line = |key: &str| {
            text.lines()
                .position(|l| l.contains(&format!("{key} = ")))
                .unwrap()
                + 1
        };
        let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
        let got: Vec<_> = e
            .diagnostics()
            .iter()
            .map(|d| (d.line, d.field.clone().unwrap_or_default()))
            .collect();
        assert_eq!(
            got,
            [
                (Some(line("raduis")), "cable.raduis".to_string()),
                (Some(line("amplitud")), "platform.forcing.amplitud".into()),
                (Some(line("gama")), "drag.gama".into()),
                (Some(line("rtool")), "simulation.rtool".into()),
            ],
            "{e}"
        );
        assert!(
            e.diagnostics()
                .iter()
                .all(|d| d.message.starts_with("unknown field"))
        );
        // A missing key after them is left for once they are fixed.
        let text = text.replace("links = 60", "");
        let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
        assert_eq!(e.diagnostics().len(), 1, "{e}");
    }

    #[test]
    fn a_vanishing_radius_is_named_with_the_link_mass() {
        let mut s = paper_free();
        s.cable.radius = 5e-324;
        let problems = s.validate().unwrap_err();
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].field, "cable.radius");
        assert!(
            problems[0].message.starts_with("the link mass"),
            "{problems:?}"
        );
    }

    #[test]
    fn a_cable_too_long_for_its_links_is_named_by_its_length() {
        let mut s = paper_free();
        s.cable.length = 1e200;
        let problems = s.validate().unwrap_err();
        assert_eq!(problems[0].field, "drag.gamma", "{problems:?}");
        assert_eq!(problems[1].field, "cable.length", "{problems:?}");
    }

    /// The adaptive tolerances must be able to control the steps: 1e300
    /// ran to exit 0 and garbage, 0.1 drifted the energy by 4 %. rtol = 0
    /// is absolute control for the explicit methods, not for radau5 (whose
    /// Newton tolerance is a fraction of rtol). RK4 does not read them.
    #[test]
    fn tolerances_are_refused_where_they_control_nothing() {
        let problems = |rtol: f64, atol: f64, integrator| {
            let mut s = paper_free();
            s.simulation.rtol = rtol;
            s.simulation.atol = atol;
            s.simulation.integrator = integrator;
            s.validate().err().unwrap_or_default()
        };
        let fields = |p: Vec<Problem>| p.into_iter().map(|p| p.field).collect::<Vec<_>>();
        for kind in [
            IntegratorKind::Dopri5,
            IntegratorKind::Dop853,
            IntegratorKind::Radau5,
        ] {
            assert_eq!(
                fields(problems(1e300, 1e300, kind)),
                ["simulation.rtol", "simulation.atol"]
            );
            let p = problems(0.1, 1e-7, kind);
            assert!(
                p[0].message.starts_with("must be at most 0.01, got 0.1"),
                "{p:?}"
            );
            assert_eq!(problems(1e-2, 1e-2, kind), []);
            assert_eq!(problems(1e-6, 1e-9, kind), []);
            assert_eq!(fields(problems(1e-7, 0.0, kind)), ["simulation.atol"]);
            assert_eq!(fields(problems(1e-300, 1e-7, kind)), ["simulation.rtol"]);
        }
        assert_eq!(problems(0.0, 1e-7, IntegratorKind::Dopri5), []);
        assert_eq!(problems(0.0, 1e-7, IntegratorKind::Dop853), []);
        let p = problems(0.0, 1e-7, IntegratorKind::Radau5);
        assert_eq!(p.len(), 1, "{p:?}");
        assert!(p[0].message.contains("for radau5"), "{p:?}");
        assert_eq!(problems(1e300, 1e300, IntegratorKind::Rk4), []);
    }

    /// A heaving platform's static start solves y(0): `initial.y` was
    /// ignored there while run.json recorded it. A held platform keeps it.
    #[test]
    fn a_static_start_on_a_heaving_platform_refuses_initial_y() {
        let mut s = paper_free();
        s.initial.shape = Shape::Static;
        assert_eq!(s.validate(), Ok(()));
        s.initial.y = 5.0;
        let problems = s.validate().unwrap_err();
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].field, "initial.y");
        assert!(problems[0].message.contains("sets y(0)"), "{problems:?}");
        s.platform.motion = PlatformMotion::Fixed;
        assert_eq!(s.validate(), Ok(()));
        assert_eq!(s.initial_state().unwrap().0[0], 5.0);
    }

    /// With a prescribed motion each start value given is named by its own
    /// field (`y_rate` was reported as `initial.y`).
    #[test]
    fn a_prescribed_start_names_each_value_it_overrides() {
        let mut s = paper_free();
        s.platform.motion = PlatformMotion::Prescribed;
        s.platform.heave = Some(HeaveSpec::Harmonic(HarmonicSpec {
            amplitude: 1.0,
            omega: 0.5,
            phase: 0.0,
        }));
        s.initial.y_rate = 3.0;
        let fields = |s: &Scenario| -> Vec<String> {
            s.validate()
                .unwrap_err()
                .into_iter()
                .map(|p| p.field)
                .collect()
        };
        assert_eq!(fields(&s), ["initial.y_rate"]);
        s.initial.y = 1.0;
        assert_eq!(fields(&s), ["initial.y", "initial.y_rate"]);
        s.dimensions = 3;
        s.platform.surge = s.platform.heave;
        s.initial.y = 0.0;
        let problems = s.validate().unwrap_err();
        assert_eq!(problems[0].field, "initial.y_rate", "{problems:?}");
        assert!(
            problems[0].message.contains("prescribed path"),
            "{problems:?}"
        );
    }

    #[test]
    fn jonswap_ranges_are_the_runtime_s_and_name_the_scenario_field() {
        let mut s = paper_free();
        let mut j = JonswapSpec {
            hs: 0.0,
            tp: 8.0,
            gamma: 9.0,
            seed: 0,
            components: 0,
            gain: None,
        };
        s.platform.forcing = ForcingSpec::Jonswap(j);
        let fields: Vec<String> = s
            .validate()
            .unwrap_err()
            .into_iter()
            .map(|p| p.field)
            .collect();
        assert_eq!(
            fields,
            [
                "platform.forcing.hs",
                "platform.forcing.gamma",
                "platform.forcing.components"
            ]
        );
        j = JonswapSpec {
            hs: 1.0,
            gamma: 3.3,
            components: 10,
            gain: Some(1.0),
            ..j
        };
        s.platform.forcing = ForcingSpec::None {};
        s.platform.motion = PlatformMotion::Prescribed;
        s.platform.heave = Some(HeaveSpec::Jonswap(j));
        let problems = s.validate().unwrap_err();
        assert_eq!(problems[0].field, "platform.heave.gain", "{problems:?}");
    }
}
