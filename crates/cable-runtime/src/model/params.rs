//! Physical parameters of a cable, link by link (docs/model.md, "The paper's parameters").

use std::f64::consts::PI;

pub use super::end::End;
pub use super::error::ParamError;
pub use super::error::{finite, non_negative, positive};
pub use super::path::{Hermite, Path, Track, TrackError};
use crate::physics::sea::Waves;
pub use crate::physics::seabed::Seabed;

/// One rigid link `i` and the joint at its upper end (joint 1 is the hang-off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// `l_i`, m.
    pub length: f64,
    /// Dry mass `m_i`, kg: carries inertia.
    pub mass: f64,
    /// Wet mass `w_i = m_i − ρ_w V_i`, kg: carries gravity with upthrust. Negative for buoyant links.
    pub wet_mass: f64,
    /// Joint stiffness `k_i`, N m/rad.
    pub stiffness: f64,
    /// Joint damping `c_i`, N m s/rad.
    pub damping: f64,
    /// Paper drag coefficient `γ_i` (Eq. 10), kg.
    pub drag: f64,
    /// Added mass `m^a_i = C_a ρ_w V_i`, kg: the water carried along by motion
    /// normal to the link. It adds inertia, not weight.
    pub added_mass: f64,
    /// Hydrodynamic diameter `d_i`, m (Morison drag).
    pub diameter: f64,
}

/// The heaving platform: `M ÿ + c_m ẏ + k_m y = T_0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    /// `M`, kg.
    pub mass: f64,
    /// `k_m`, N/m.
    pub stiffness: f64,
    /// `c_m`, N s/m.
    pub damping: f64,
    /// `T_0 = F_wave(t)`.
    pub forcing: Forcing,
    /// Whether the platform heaves or is held.
    pub motion: Motion,
}

/// How the platform moves.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Motion {
    /// It heaves on its mass-spring-damper (the paper's model).
    #[default]
    Heave,
    /// It is held at `y = y(0)`: `ÿ = 0`, a fixed support for the cable.
    Fixed,
    /// It follows a prescribed heave `y(t)` whatever the cable does: a moving
    /// support (a large ship in waves). `y(0)` and `ẏ(0)` must be the signal's.
    Prescribed(Waves),
    /// The hang-off follows a path in space, whatever the cable does: surge,
    /// sway and heave (3D models only).
    Path(Path),
}

impl Motion {
    /// Whether `ÿ` is given rather than solved for.
    pub fn is_kinematic(&self) -> bool {
        !matches!(self, Motion::Heave)
    }

    /// The prescribed `ÿ(t)` of a kinematic platform (0 when held).
    pub fn acceleration(&self, t: f64) -> f64 {
        match self {
            Motion::Prescribed(w) => w.acceleration(t),
            Motion::Path(p) => -p.acceleration(t)[2],
            _ => 0.0,
        }
    }
}

impl Platform {
    /// `ÿ` from the platform's equation, given the net external force on it
    /// (`T_0 − c_m ẏ − k_m y`) and the cable's articulated response at the
    /// hang-off, `f_D = a_dd ÿ + b_d` (zero when the platform is held).
    pub fn heave_acceleration(&self, t: f64, force: f64, b_d: f64, a_dd: f64) -> f64 {
        match &self.motion {
            Motion::Heave => (force - b_d) / (self.mass + a_dd),
            Motion::Fixed => 0.0,
            Motion::Prescribed(w) => w.acceleration(t),
            Motion::Path(p) => -p.acceleration(t)[2],
        }
    }
}

/// The external vertical force on the platform, `T_0(t)` (positive down, like `y`).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Forcing {
    /// No wave force (the paper's two runs).
    #[default]
    None,
    /// `F_0 sin(ω t + φ)`.
    Harmonic {
        /// `F_0`, N.
        amplitude: f64,
        /// `ω`, rad/s.
        omega: f64,
        /// `φ`, rad.
        phase: f64,
    },
    /// A sum of sinusoids in N, e.g. an irregular sea from [`Waves::jonswap`]
    /// scaled by the heave excitation per metre of wave elevation.
    Waves(Waves),
}

impl Forcing {
    /// `T_0(t)`, N.
    pub fn force(&self, t: f64) -> f64 {
        match self {
            Forcing::None => 0.0,
            Forcing::Harmonic {
                amplitude,
                omega,
                phase,
            } => amplitude * (omega * t + phase).sin(),
            Forcing::Waves(w) => w.value(t),
        }
    }
}

/// The body at node `P_n`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Terminal {
    /// Dry mass `m_c`, kg (0 for none).
    pub mass: f64,
    /// Wet mass `w_c`, kg.
    pub wet_mass: f64,
    /// Added mass `m^a_c = C_a ρ_w V_c`, kg, the same in every direction.
    pub added_mass: f64,
    /// Drag area `C_d A`, m² (Morison drag): `F = −½ ρ_w C_d A |v| v`.
    pub drag_area: f64,
}

/// The hydrodynamic model: water, drag law and current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydro {
    /// `ρ_w`, kg/m³.
    pub water_density: f64,
    /// Which drag law acts on the links.
    pub drag: DragLaw,
    /// The current, horizontal, in the cable's plane.
    pub current: Current,
}

impl Default for Hydro {
    /// Sea water, the paper's drag, still water.
    fn default() -> Self {
        Hydro {
            water_density: SEA_WATER_DENSITY,
            drag: DragLaw::Paper,
            current: Current::default(),
        }
    }
}

/// The drag law on the links.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum DragLaw {
    /// Eq. 10: `T_i = −γ_i (l_i²/4) θ̇_i |θ̇_i|`, still water, own rotation only.
    #[default]
    Paper,
    /// Morison drag at each link centre on the velocity relative to the water:
    /// normal `½ ρ_w C_dn d l |v_n| v_n`, tangential `½ ρ_w C_dt π d l |v_t| v_t`.
    Morison {
        /// `C_dn`.
        normal: f64,
        /// `C_dt`.
        tangential: f64,
    },
}

/// A horizontal current along the heading `(cos ψ, sin ψ, 0)` (`ψ = 0` is
/// `+x`), sheared linearly with depth: `U(D) = surface + shear · D` (`D`
/// positive down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Current {
    /// `U(0)`, m/s.
    pub surface: f64,
    /// `dU/dD`, 1/s.
    pub shear: f64,
    /// `ψ`, rad from `+x` towards `+y`; the planar model takes only 0.
    pub heading: f64,
}

impl Current {
    /// `U` at depth `d`, m/s.
    #[inline]
    pub fn at(&self, d: f64) -> f64 {
        self.surface + self.shear * d
    }
}

/// Everything a model needs at run time: per link, so non-uniform cables work.
#[derive(Debug, Clone, PartialEq)]
pub struct CableParams {
    /// How the far end is held.
    pub end: End,
    /// Links from the platform (`links[0]` is link 1) to the end.
    pub links: Vec<Link>,
    /// The heaving platform.
    pub platform: Platform,
    /// The body at the end node.
    pub terminal: Terminal,
    /// `g`, m/s².
    pub gravity: f64,
    /// Water, drag law and current.
    pub hydro: Hydro,
    /// The seabed, if the cable can reach one.
    pub seabed: Option<Seabed>,
}

/// The most links a cable may have, everywhere: scenarios, `DynamicCable`
/// and every command. Memory is O(n) in the model and its integration, but a
/// cable's joint springs make the equations stiffer with every link (the
/// explicit step shrinks like 1/n), so longer chains are not practical to
/// integrate; the dense analyses have their own, smaller memory cap.
pub const MAX_LINKS: usize = 5000;

/// The paper's cable length `L`, m.
pub const PAPER_LENGTH: f64 = 240.0;
/// The paper's cable radius `r`, m.
pub const PAPER_RADIUS: f64 = 0.01;
/// The paper's steel density `ρ_c`, kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;
/// Sea water density `ρ_w`, kg/m³ (fixed by docs/model.md; the paper does not give it).
pub const SEA_WATER_DENSITY: f64 = 1025.0;
/// Standard gravity used by the paper, m/s².
pub const GRAVITY: f64 = 9.81;
/// The terminal mass that holds the fixed end at the ground, kg.
pub const ANCHOR_MASS: f64 = 8e8;

impl CableParams {
    /// The paper's parameters (docs/model.md) for `n` equal links of a 240 m steel cable:
    /// a 60 kg steel terminal mass for the free end, the 8e8 kg neutrally buoyant
    /// anchor for the fixed end.
    pub fn paper(n: usize, end: End) -> Self {
        let terminal = match end {
            End::Free => Terminal::of_density(60.0, STEEL_DENSITY, SEA_WATER_DENSITY),
            End::Fixed => Terminal {
                mass: ANCHOR_MASS,
                ..Terminal::default()
            },
        };
        CableBuilder::new(end)
            .segment(Segment::paper(n))
            .terminal(terminal)
            .build()
            .expect("the paper's parameters are valid")
    }

    /// Number of links `n`.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// Total length, m.
    pub fn length(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }

    /// Checks every value; the error names the field, the link and the value.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.links.is_empty() {
            return Err(ParamError::NoLinks);
        }
        if self.links.len() > MAX_LINKS {
            return Err(ParamError::TooManyLinks {
                links: self.links.len(),
                max: MAX_LINKS,
            });
        }
        for (i, l) in self.links.iter().enumerate() {
            let at = Some(i + 1);
            positive("length", at, l.length)?;
            positive("mass", at, l.mass)?;
            finite("wet_mass", at, l.wet_mass)?;
            non_negative("stiffness", at, l.stiffness)?;
            non_negative("damping", at, l.damping)?;
            non_negative("drag", at, l.drag)?;
            non_negative("added_mass", at, l.added_mass)?;
            non_negative("diameter", at, l.diameter)?;
        }
        positive("platform.mass", None, self.platform.mass)?;
        non_negative("platform.stiffness", None, self.platform.stiffness)?;
        non_negative("platform.damping", None, self.platform.damping)?;
        match &self.platform.forcing {
            Forcing::None => {}
            Forcing::Harmonic {
                amplitude,
                omega,
                phase,
            } => {
                finite("platform.forcing.amplitude", None, *amplitude)?;
                finite("platform.forcing.omega", None, *omega)?;
                finite("platform.forcing.phase", None, *phase)?;
            }
            Forcing::Waves(w) => w.validate("platform.forcing")?,
        }
        match &self.platform.motion {
            Motion::Prescribed(w) => w.validate("platform.heave")?,
            Motion::Path(p) => p.validate("platform")?,
            Motion::Heave | Motion::Fixed => {}
        }
        non_negative("terminal.mass", None, self.terminal.mass)?;
        finite("terminal.wet_mass", None, self.terminal.wet_mass)?;
        non_negative("terminal.added_mass", None, self.terminal.added_mass)?;
        non_negative("terminal.drag_area", None, self.terminal.drag_area)?;
        positive("gravity", None, self.gravity)?;
        let h = &self.hydro;
        non_negative("water_density", None, h.water_density)?;
        if let DragLaw::Morison { normal, tangential } = h.drag {
            non_negative("drag.normal", None, normal)?;
            non_negative("drag.tangential", None, tangential)?;
        }
        finite("current.surface", None, h.current.surface)?;
        finite("current.shear", None, h.current.shear)?;
        finite("current.heading", None, h.current.heading)?;
        if let Some(bed) = &self.seabed {
            bed.validate()?;
        }
        Ok(())
    }

    /// What in the parameters only the 3D model can take, if anything: a
    /// current off the `x` axis, or a hang-off moving in space (a path that
    /// stays on the vertical is a heave, which the planar model follows).
    pub fn needs_space(&self) -> Option<&'static str> {
        if self.hydro.current.heading != 0.0 {
            Some("a current heading")
        } else if matches!(&self.platform.motion, Motion::Path(p) if !p.is_vertical()) {
            Some("a hang-off moving in space")
        } else {
            None
        }
    }

    /// [`CableParams::validate`], and an error for what only the 3D model takes.
    pub fn validate_planar(&self) -> Result<(), ParamError> {
        self.validate()?;
        match self.needs_space() {
            Some(feature) => Err(ParamError::NeedsSpace { feature }),
            None => Ok(()),
        }
    }

    /// Whether any link or the terminal carries added mass.
    pub fn has_added_mass(&self) -> bool {
        self.terminal.added_mass != 0.0 || self.links.iter().any(|l| l.added_mass != 0.0)
    }

    /// Whether the parameters need more than the paper's literal model: added
    /// mass, Morison drag or a current. A model generated without `ocean`
    /// refuses them.
    pub fn needs_ocean(&self) -> Option<&'static str> {
        if self.has_added_mass() {
            Some("added mass")
        } else if matches!(self.hydro.drag, DragLaw::Morison { .. }) {
            Some("Morison drag")
        } else if self.hydro.current != Current::default() {
            Some("a current")
        } else {
            None
        }
    }
}

impl Terminal {
    /// A solid body of the given dry mass and density, in water of density `rho_w`.
    pub fn of_density(mass: f64, density: f64, rho_w: f64) -> Self {
        Terminal {
            mass,
            wet_mass: mass * (1.0 - rho_w / density),
            ..Terminal::default()
        }
    }
}

/// A stretch of uniform cable, split into `links` equal links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Length of the stretch, m.
    pub length: f64,
    /// Number of links it is split into.
    pub links: usize,
    /// Outer radius, m: sets volume, hence upthrust.
    pub radius: f64,
    /// Mass per unit length, kg/m, as a density of the full cross-section, kg/m³.
    pub density: f64,
    /// Joint stiffness `k_i` at the top of each link, N m/rad.
    pub joint_stiffness: f64,
    /// Joint damping `c_i`, N m s/rad.
    pub joint_damping: f64,
    /// Paper drag `γ_i`.
    pub drag: f64,
    /// Added-mass coefficient `C_a` (0 for none): `m^a_i = C_a ρ_w π r² l_i`.
    pub added_mass_coefficient: f64,
}

impl Segment {
    /// The paper's 240 m steel cable in `n` links.
    pub fn paper(n: usize) -> Self {
        Segment {
            length: PAPER_LENGTH,
            links: n,
            radius: PAPER_RADIUS,
            density: STEEL_DENSITY,
            joint_stiffness: 104.7,
            joint_damping: 2.8,
            drag: 200.0,
            added_mass_coefficient: 0.0,
        }
    }
}

/// Builds [`CableParams`] from physical properties, uniform or segment by segment
/// (risers with buoyancy sections, tethers with clump weights).
#[derive(Debug, Clone)]
pub struct CableBuilder {
    end: End,
    segments: Vec<Segment>,
    platform: Platform,
    hang_off: Option<(f64, f64)>,
    terminal: Terminal,
    hydro: Hydro,
    gravity: f64,
    seabed: Option<Seabed>,
}

impl CableBuilder {
    /// The paper's platform, sea water and gravity, no segments, no terminal mass.
    pub fn new(end: End) -> Self {
        CableBuilder {
            end,
            segments: Vec::new(),
            platform: Platform {
                mass: 6000.0,
                stiffness: 1200.0,
                damping: 237.6,
                forcing: Forcing::None,
                motion: Motion::Heave,
            },
            hang_off: None,
            terminal: Terminal::default(),
            hydro: Hydro::default(),
            gravity: GRAVITY,
            seabed: None,
        }
    }

    /// A seabed under the cable.
    pub fn seabed(mut self, seabed: Seabed) -> Self {
        self.seabed = Some(seabed);
        self
    }

    /// Appends a stretch of cable below the ones already added.
    pub fn segment(mut self, segment: Segment) -> Self {
        self.segments.push(segment);
        self
    }

    /// The platform's mass, stiffness and damping.
    pub fn platform(mut self, platform: Platform) -> Self {
        self.platform = platform;
        self
    }

    /// Stiffness and damping of the hang-off joint (joint 1), if they differ from
    /// the first segment's joints; `(0, 0)` pins the hang-off.
    pub fn hang_off(mut self, stiffness: f64, damping: f64) -> Self {
        self.hang_off = Some((stiffness, damping));
        self
    }

    /// The body at the end node.
    pub fn terminal(mut self, terminal: Terminal) -> Self {
        self.terminal = terminal;
        self
    }

    /// `ρ_w`, kg/m³.
    pub fn water_density(mut self, rho_w: f64) -> Self {
        self.hydro.water_density = rho_w;
        self
    }

    /// The drag law on the links.
    pub fn drag(mut self, drag: DragLaw) -> Self {
        self.hydro.drag = drag;
        self
    }

    /// The current.
    pub fn current(mut self, current: Current) -> Self {
        self.hydro.current = current;
        self
    }

    /// `g`, m/s².
    pub fn gravity(mut self, g: f64) -> Self {
        self.gravity = g;
        self
    }

    /// Splits the segments into links and validates the result.
    pub fn build(self) -> Result<CableParams, ParamError> {
        let rho_w = self.hydro.water_density;
        non_negative("water_density", None, rho_w)?;
        let mut links = Vec::new();
        for (s, seg) in self.segments.iter().enumerate() {
            if seg.links == 0 {
                return Err(ParamError::Layout(format!(
                    "segment {} has 0 links; every segment needs at least one",
                    s + 1
                )));
            }
            positive("segment.length", None, seg.length)?;
            positive("segment.radius", None, seg.radius)?;
            positive("segment.density", None, seg.density)?;
            non_negative(
                "segment.added_mass_coefficient",
                None,
                seg.added_mass_coefficient,
            )?;
            let l = seg.length / seg.links as f64;
            let area = PI * seg.radius * seg.radius;
            for _ in 0..seg.links {
                links.push(Link {
                    length: l,
                    mass: seg.density * area * l,
                    wet_mass: (seg.density - rho_w) * area * l,
                    stiffness: seg.joint_stiffness,
                    damping: seg.joint_damping,
                    drag: seg.drag,
                    added_mass: seg.added_mass_coefficient * rho_w * area * l,
                    diameter: 2.0 * seg.radius,
                });
            }
        }
        if let (Some((k, c)), Some(first)) = (self.hang_off, links.first_mut()) {
            first.stiffness = k;
            first.damping = c;
        }
        let params = CableParams {
            end: self.end,
            links,
            platform: self.platform,
            terminal: self.terminal,
            gravity: self.gravity,
            hydro: self.hydro,
            seabed: self.seabed,
        };
        params.validate()?;
        Ok(params)
    }
}
