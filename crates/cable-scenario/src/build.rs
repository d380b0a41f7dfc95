//! From a scenario to what the runtime runs: the model parameters, the
//! initial state, the integrator and the schedule.

use std::f64::consts::FRAC_PI_2;

use cable_runtime::ParamError;
use cable_runtime::analysis::statics::{Equilibrium, StaticsError};
use cable_runtime::integrate::Integrator;
use cable_runtime::model::params::{
    ANCHOR_MASS, CableBuilder, CableParams, Current, DragLaw, End, Forcing, Motion, Platform,
    Segment, Terminal,
};
use cable_runtime::physics::sea::Waves;
use cable_runtime::simulate::Schedule;

use crate::schema::{
    Drag, EndSpec, ForcingSpec, HarmonicSpec, HeaveSpec, IntegratorKind, PlatformMotion, Scenario,
    Shape, paper_gamma,
};

impl HarmonicSpec {
    /// The signal `a sin(ω t + φ)`.
    pub fn waves(&self) -> Waves {
        Waves::regular(self.amplitude, self.omega, self.phase)
    }
}

impl HeaveSpec {
    /// The signal `y(t)`.
    pub fn waves(&self) -> Result<Waves, ParamError> {
        match self {
            HeaveSpec::Harmonic(h) => Ok(h.waves()),
            HeaveSpec::Jonswap(j) => Waves::jonswap(&j.sea()),
        }
    }
}

impl Scenario {
    /// The integrator the scenario asks for.
    pub fn integrator(&self) -> Integrator {
        let sim = &self.simulation;
        match sim.integrator {
            IntegratorKind::Dopri5 => Integrator::dopri5(sim.rtol, sim.atol),
            IntegratorKind::Dop853 => Integrator::dop853(sim.rtol, sim.atol),
            IntegratorKind::Radau5 => Integrator::radau5(sim.rtol, sim.atol),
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
            EndSpec::Fixed { .. } => End::Fixed,
        }
    }

    fn terminal(&self) -> Terminal {
        match self.end {
            EndSpec::Free {
                mass,
                density,
                added_mass,
                drag_area,
                ..
            } => Terminal {
                added_mass,
                drag_area,
                ..Terminal::of_density(mass, density, self.water.density)
            },
            EndSpec::Fixed { .. } => Terminal {
                mass: ANCHOR_MASS,
                ..Terminal::default()
            },
        }
    }

    fn platform(&self) -> Result<Platform, ParamError> {
        let p = &self.platform;
        let forcing = match p.forcing {
            ForcingSpec::None {} => Forcing::None,
            ForcingSpec::Harmonic(h) => Forcing::Harmonic {
                amplitude: h.amplitude,
                omega: h.omega,
                phase: h.phase,
            },
            ForcingSpec::Jonswap(j) => {
                Forcing::Waves(Waves::jonswap(&j.sea())?.scaled(j.gain.unwrap_or(p.stiffness)))
            }
        };
        let motion = match (p.motion, &p.heave, self.path()?) {
            (PlatformMotion::Heave, _, _) => Motion::Heave,
            (PlatformMotion::Fixed, _, _) => Motion::Fixed,
            (PlatformMotion::Prescribed, _, Some(path)) => Motion::Path(path),
            (PlatformMotion::Prescribed, Some(h), None) => Motion::Prescribed(h.waves()?),
            (PlatformMotion::Prescribed, None, None) => {
                return Err(ParamError::Layout(
                    "a prescribed platform motion needs `platform.heave` (or in 3D \
                     `platform.surge`, `platform.sway` or `platform.track`)"
                        .into(),
                ));
            }
        };
        Ok(Platform {
            mass: p.mass,
            stiffness: p.stiffness,
            damping: p.damping,
            forcing,
            motion,
        })
    }

    /// The model parameters this scenario describes: in 3D with the
    /// current's heading (rad) and a prescribed platform's [`Scenario::path`];
    /// with `[seabed]`, its seabed (and `[end] contact_area` its `end_area`).
    pub fn params(&self) -> Result<CableParams, ParamError> {
        let c = &self.cable;
        let (gamma, drag, diameter) = match self.drag {
            Drag::Paper { gamma } => (gamma, DragLaw::Paper, None),
            // γ is the paper law's alone; the links keep the paper's value.
            Drag::Morison {
                normal,
                tangential,
                diameter,
            } => (
                paper_gamma(),
                DragLaw::Morison { normal, tangential },
                diameter,
            ),
        };
        let mut builder = CableBuilder::new(self.end_kind());
        if let Some(bed) = &self.seabed {
            builder = builder.seabed(bed.seabed(self.end.contact_area()));
        }
        builder
            .segment(Segment {
                length: c.length,
                links: c.links,
                radius: c.radius,
                density: c.density,
                joint_stiffness: self.joints.stiffness,
                joint_damping: self.joints.damping,
                drag: gamma,
                added_mass_coefficient: c.added_mass_coefficient,
            })
            .hang_off(self.joints.hang_off_stiffness, self.joints.hang_off_damping)
            .platform(self.platform()?)
            .terminal(self.terminal())
            .water_density(self.water.density)
            .drag(drag)
            .current(Current {
                surface: self.water.current,
                shear: self.water.current_shear,
                heading: self.water.current_heading.to_radians(),
            })
            .gravity(self.water.gravity)
            .build()
            .map(|mut p| {
                if let Some(d) = diameter {
                    p.links.iter_mut().for_each(|l| l.diameter = d);
                }
                p
            })
    }

    /// [`Scenario::params`] for the planar static solve, in the vertical plane
    /// of the static shape ([`Scenario::shape_heading`]): the current's
    /// heading turned to `+x` (the static shape lies in the current's plane,
    /// see [`Scenario::initial_state_3d`]), and a hang-off on a path in
    /// space held where it is, and a sloped seabed's gradient resolved in
    /// that plane (a gradient across it is an error: the equilibrium would
    /// leave the plane). The same as [`Scenario::params`] in 2D.
    pub fn planar_params(&self) -> Result<CableParams, ParamError> {
        let mut p = self.params()?;
        p.hydro.current.heading = 0.0;
        // An anchored line in a current across its plane: its planar shape
        // (`Scenario::equilibrium`) takes the current's part along the plane;
        // the shape in space is `Scenario::equilibrium_3d`'s.
        if let Some((h, psi)) = self.static_heading_conflict()
            && self.static_leaves_plane()
        {
            let along = (psi - h).to_radians().cos();
            p.hydro.current.surface *= along;
            p.hydro.current.shear *= along;
        }
        // The static frame has the hang-off at its start, and a prescribed
        // motion moves the solved shape there from the origin (see
        // `initial_state`, `anchor_3d`); the bed does not move, so in that
        // frame it lies at its depth below the start: `h − g·P_0 + P_0z`.
        if let (Some(bed), Some((p0, _))) = (&mut p.seabed, self.prescribed_start()?) {
            let [gx, gy] = bed.slope;
            bed.depth += p0[2] - (gx * p0[0] + gy * p0[1]);
        }
        if let Some(bed) = &mut p.seabed {
            let along = if self.static_leaves_plane() {
                self.slope_components(bed.slope).0
            } else {
                self.slope_along_static_plane(bed.slope)
                    .map_err(ParamError::Layout)?
            };
            bed.slope = [along, 0.0];
        }
        if let Motion::Path(_) = p.platform.motion {
            p.platform.motion = Motion::Fixed;
        }
        Ok(p)
    }

    /// A bed gradient's parts `(along, across)` the vertical plane of the
    /// static shape.
    pub(crate) fn slope_components(&self, [gx, gy]: [f64; 2]) -> (f64, f64) {
        let (s, c) = self.static_plane_heading().to_radians().sin_cos();
        (c * gx + s * gy, c * gy - s * gx)
    }

    /// The heading, degrees, of the vertical plane the static shape is
    /// solved in: an anchored line's own ([`Scenario::shape_heading`]), a
    /// free end's the current's where there is one (it hangs downstream).
    pub fn static_plane_heading(&self) -> f64 {
        if self.has_current() && self.end_kind() == End::Free {
            self.water.current_heading
        } else {
            self.shape_heading()
        }
    }

    /// Whether this scenario's static shape leaves its vertical plane, and
    /// is solved in space ([`cable_runtime::analysis::statics3`]): an
    /// anchored 3D line in a current that crosses its plane, or on a seabed
    /// that slopes across it.
    pub fn static_leaves_plane(&self) -> bool {
        if self.dimensions() != 3 || self.end_kind() != End::Fixed {
            return false;
        }
        self.static_heading_conflict().is_some() || self.bed_slopes_across()
    }

    /// Whether a 3D scenario's seabed slopes across the vertical plane of its
    /// static shape: its still-water equilibrium too leaves that plane.
    pub fn bed_slopes_across(&self) -> bool {
        self.dimensions() == 3
            && self.seabed.as_ref().is_some_and(|b| {
                let (along, across) = self.slope_components(b.slope);
                across.abs() > 1e-12 * (1.0 + along.abs())
            })
    }

    /// The bed's gradient along the vertical plane the static shape is
    /// solved in (the current's heading, else the shape's), or why the
    /// static solve cannot take it: a bed that rises across that plane would
    /// carry the equilibrium out of it. `cable check` asks this as `run`
    /// does, with no solve.
    pub(crate) fn slope_along_static_plane(&self, [gx, gy]: [f64; 2]) -> Result<f64, String> {
        let heading = self.static_plane_heading();
        let (s, c) = heading.to_radians().sin_cos();
        let (along, across) = (c * gx + s * gy, c * gy - s * gx);
        if self.static_leaves_plane() {
            return Ok(along);
        }
        if across.abs() > 1e-12 * (1.0 + along.abs()) {
            // A free end in still water lies downhill whatever its heading:
            // the plane may be turned to the bed's fall instead.
            let turn = if self.end_kind() == End::Free && !self.has_current() {
                let downhill = (-gy).atan2(-gx).to_degrees();
                format!(", or turn the shape downhill, `[initial] heading = {downhill}`")
            } else {
                String::new()
            };
            return Err(format!(
                "`seabed.slope` = [{gx}, {gy}] rises by {across} across the vertical plane of \
                 the static shape (heading {heading}°): the equilibrium would leave that \
                 plane, which the static solver does not handle yet; slope the bed along \
                 the plane, [{}, {}]{turn}",
                tidy(along * c, gx.hypot(gy)),
                tidy(along * s, gx.hypot(gy))
            ));
        }
        Ok(along)
    }

    /// `(q(0), q̇(0))` of the planar model, or why the static initial shape
    /// has no equilibrium (or why `"directions"` leaving the `x–z` plane have
    /// no planar state). The 3D model's is [`Scenario::initial_state_3d`].
    ///
    /// A fixed end starts at rest: the rates asked for (`initial.y_rate`,
    /// `initial.angle_rate`, a prescribed heave's `ẏ(0)`) are kept, and the
    /// links' rates corrected by the smallest change in `Σ θ̇_i²` that gives
    /// the anchor no velocity, as in 3D (docs/model.md, "The fixed end").
    pub fn initial_state(&self) -> Result<(Vec<f64>, Vec<f64>), StaticsError> {
        let (q, mut qd) = self.planar_start()?;
        if self.end_kind() == End::Fixed {
            self.hold_the_planar_anchor(&q, &mut qd);
        }
        Ok((q, qd))
    }

    /// [`Scenario::initial_state`] as the keys give it, before a fixed end's
    /// anchor is held.
    pub(crate) fn planar_start(&self) -> Result<(Vec<f64>, Vec<f64>), StaticsError> {
        let n = self.cable.links;
        if self.initial.shape == Shape::Directions && !self.planar_directions() {
            return Err(ParamError::Layout(
                "the initial directions leave the x–z plane, where the planar model cannot \
                 start; use the 3D model's initial state"
                    .into(),
            )
            .into());
        }
        let mut q = match self.initial.shape {
            Shape::Static => self.planar_equilibrium(&self.planar_params()?)?.q,
            _ => self.geometric_shape(),
        };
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

    /// Whether every initial direction lies in the `x–z` plane (`y = 0`).
    fn planar_directions(&self) -> bool {
        self.initial
            .directions
            .iter()
            .all(|d| d.get(1) == Some(&0.0))
    }

    /// `q(0)` of the shapes given by geometry (all but `"static"`);
    /// `"directions"` by their angles in the `x–z` plane.
    fn geometric_shape(&self) -> Vec<f64> {
        let n = self.cable.links;
        let units = match self.initial.shape {
            Shape::Directions => self.unit_directions().unwrap_or_default(),
            _ => Vec::new(),
        };
        let mut q = vec![self.initial.y];
        q.extend((1..=n).map(|i| match self.initial.shape {
            Shape::Horizontal => FRAC_PI_2,
            Shape::Vertical | Shape::Static => 0.0,
            Shape::L if i <= n / 2 => FRAC_PI_2,
            Shape::L => 0.0,
            Shape::Angles => self.initial.angles.get(i - 1).copied().unwrap_or(0.0),
            Shape::Directions => units.get(i - 1).map_or(0.0, |e| e[0].atan2(-e[2])),
        }));
        q
    }

    /// Where a fixed end is held, `[x, z]` (m, `z` up): `initial.anchor` for
    /// the static shape, else where the initial shape ends (of `"directions"`
    /// in the `x–z` plane: see [`Scenario::anchor_3d`] for space). `None`
    /// for a free end.
    pub fn anchor(&self) -> Option<[f64; 2]> {
        if self.end_kind() != End::Fixed {
            return None;
        }
        match self.initial.shape {
            Shape::Static => return self.initial.anchor,
            Shape::Directions => return self.anchor_3d().map(|[x, _, z]| [x, z]),
            _ => {}
        }
        let l = self.cable.length / self.cable.links as f64;
        let q = self.geometric_shape();
        let x = q[1..].iter().map(|t| l * t.sin()).sum();
        let d = q[0] + q[1..].iter().map(|t| l * t.cos()).sum::<f64>();
        Some([x, -d])
    }

    /// The static equilibrium of this scenario's cable (see [`cable_runtime::analysis::statics`]),
    /// with a fixed end held at [`Scenario::anchor`] and a held platform at `initial.y`;
    /// in 3D, in the static shape's vertical plane ([`Scenario::planar_params`]),
    /// where `stable` also asks the modes out of that plane
    /// ([`out_of_plane_instability`](cable_runtime::analysis::modes3::out_of_plane_instability)):
    /// a stretch pushed along the bed in compression balances in the plane
    /// but buckles sideways.
    pub fn equilibrium(&self) -> Result<Equilibrium, StaticsError> {
        let params = self.planar_params()?;
        let mut eq = self.planar_equilibrium(&params)?;
        self.check_out_of_plane(&params, &mut eq);
        Ok(eq)
    }

    /// In 3D, the planar equilibrium `eq` (of `params`, this scenario's
    /// [`Scenario::planar_params`]) checked out of its plane: the solve and
    /// its check are planar, and a stretch pushed along the bed in
    /// compression (which only the friction the solve leaves out could hold)
    /// balances in the plane but buckles sideways. Marks `eq` unstable and
    /// returns the lowest out-of-plane `ω²` where that is negative; `None` in
    /// 2D or where it is stable.
    pub fn check_out_of_plane(&self, params: &CableParams, eq: &mut Equilibrium) -> Option<f64> {
        let sideways = (self.dimensions() == 3)
            .then(|| cable_runtime::analysis::modes3::out_of_plane_instability(params, eq))
            .flatten();
        if sideways.is_some() {
            eq.stable = false;
        }
        sideways
    }

    /// [`Scenario::equilibrium`] without the check out of the plane: the
    /// start of a run from the static shape needs only the shape.
    fn planar_equilibrium(&self, params: &CableParams) -> Result<Equilibrium, StaticsError> {
        cable_runtime::analysis::statics::solve(params, self.initial.y, self.anchor())
    }
}

/// `v`, a component of a vector as long as `of`, as 0 where it is rounding
/// (`cos 90°` is 6e-17).
fn tidy(v: f64, of: f64) -> f64 {
    if v.abs() <= 1e-12 * of.abs() { 0.0 } else { v }
}

/// The field a static start's failure `e` is the fault of: `initial.anchor`
/// when the anchor itself is (out of reach, too near, missing), else
/// `initial.shape` (`shape = "static"`, whose equilibrium was not found).
pub fn static_start_field(e: &StaticsError) -> &'static str {
    if e.is_about_the_anchor() {
        "initial.anchor"
    } else {
        "initial.shape"
    }
}
