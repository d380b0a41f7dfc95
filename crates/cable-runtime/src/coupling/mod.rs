//! The cable as a component of a vessel simulator (docs/coupling.md): the
//! vessel moves the hang-off point, the cable answers with the force it
//! exerts on the vessel.
//!
//! [`Coupled`] owns a cable ([`DynamicCable`] or [`DynamicCable3`]) and its
//! state. At every [`Coupled::step`] the hang-off follows the cubic Hermite
//! curve through its position and velocity at both ends of the step (the
//! start from the cable's state, the end from the caller), which is the
//! cable's prescribed motion ([`Path::Hermite`]) while the integrator crosses
//! the step. The paper's platform dynamics play no part.

mod error;
mod stiffness;

pub use error::CouplingError;
pub use stiffness::{static_fairlead_force, static_fairlead_force_3d};

use crate::integrate::{FnSystem, IntegrateError, Integrator};
use crate::model::params::{CableParams, End, Hermite, Motion, Path};
use crate::model::{CableModel, DynamicCable};
use crate::simulate::Dissipating;
use crate::space::{Dissipating3, DynamicCable3, SpatialCable};

/// The cable model a [`Coupled`] steps.
#[derive(Debug, Clone)]
enum Cable {
    /// `q = [y, θ_1..θ_n]`: the hang-off moves vertically only.
    Planar(DynamicCable),
    /// `q = [P_0, e_1..e_n]`.
    Spatial(DynamicCable3),
}

/// A cable stepped by a vessel simulator: hang-off kinematics in, the
/// cable's force on the vessel out.
///
/// Vectors are in the world frame, `z` up, origin at the hang-off's
/// equilibrium, SI units: `[x, y, z]` for the 3D model, `[x, z]` for the
/// planar one, whose hang-off moves only vertically (`x` and its rates must
/// be 0; use the 3D model for surge and sway).
#[derive(Debug, Clone)]
pub struct Coupled {
    cable: Cable,
    integrator: Integrator,
    /// The time the state is at, s.
    time: f64,
    /// `[q, q̇, W]` at `time`, `W` the work dissipated since the start.
    y: Vec<f64>,
    /// The hang-off acceleration at `time` (given to the last step).
    acc: [f64; 3],
    /// The force on the vessel at `time`.
    force: [f64; 3],
    /// The last step's start, to repeat it from.
    start: Option<Start>,
    /// Where a fixed end is held: its end node at construction, world frame.
    anchor: Option<[f64; 3]>,
}

impl Coupled {
    /// The planar cable of `params` at `(q0, q̇0)` (`n + 1` each, the
    /// planar layout) at `t = 0`. The platform's own motion in `params` is
    /// replaced by the stepper's.
    pub fn planar(
        params: &CableParams,
        integrator: Integrator,
        q0: &[f64],
        qd0: &[f64],
    ) -> Result<Self, CouplingError> {
        let d = params.n() + 1;
        check_state("q0", q0, d)?;
        check_state("qd0", qd0, d)?;
        let mut p = params.clone();
        p.platform.motion = hold([0.0, 0.0, -q0[0]], [0.0, 0.0, -qd0[0]]);
        let model = DynamicCable::new(&p)?;
        let mut y = [q0, qd0].concat();
        y.push(0.0);
        let anchor = (params.end == End::Fixed).then(|| {
            let mut nodes = vec![[0.0; 2]; d];
            model.node_positions(q0, &mut nodes);
            let [x, z] = nodes[d - 1];
            [x, 0.0, z]
        });
        Coupled::start(Cable::Planar(model), integrator, y, anchor)
    }

    /// The 3D cable of `params` at `(q0, q̇0)` (`3 (n + 1)` each, see
    /// [`crate::space`]) at `t = 0`. The platform's own motion in `params`
    /// is replaced by the stepper's.
    pub fn spatial(
        params: &CableParams,
        integrator: Integrator,
        q0: &[f64],
        qd0: &[f64],
    ) -> Result<Self, CouplingError> {
        let d = 3 * (params.n() + 1);
        check_state("q0", q0, d)?;
        check_state("qd0", qd0, d)?;
        let mut p = params.clone();
        p.platform.motion = hold([q0[0], q0[1], q0[2]], [qd0[0], qd0[1], qd0[2]]);
        let model = DynamicCable3::new(&p)?;
        let mut y = [q0, qd0].concat();
        y.push(0.0);
        let anchor = (params.end == End::Fixed).then(|| {
            let mut nodes = vec![[0.0; 3]; params.n() + 1];
            model.node_positions(q0, &mut nodes);
            nodes[params.n()]
        });
        Coupled::start(Cable::Spatial(model), integrator, y, anchor)
    }

    fn start(
        cable: Cable,
        integrator: Integrator,
        y: Vec<f64>,
        anchor: Option<[f64; 3]>,
    ) -> Result<Self, CouplingError> {
        // An empty integration checks the integrator's settings.
        let probe = FnSystem::new(1, |_t, _y: &[f64], dy: &mut [f64]| dy[0] = 0.0);
        integrator
            .integrate(&probe, 0.0, &[0.0], 0.0, f64::INFINITY, |_, _| Ok(()))
            .map_err(integration)?;
        let mut c = Coupled {
            cable,
            integrator,
            time: 0.0,
            y,
            acc: [0.0; 3],
            force: [0.0; 3],
            start: None,
            anchor,
        };
        c.force = c.force_now()?;
        Ok(c)
    }

    /// 2 for the planar model, 3 for the 3D one: the length of every
    /// kinematic vector and force.
    pub fn dimensions(&self) -> usize {
        match self.cable {
            Cable::Planar(_) => 2,
            Cable::Spatial(_) => 3,
        }
    }

    /// The parameters of the cable (its platform motion is the stepper's).
    pub fn params(&self) -> &CableParams {
        match &self.cable {
            Cable::Planar(m) => m.params(),
            Cable::Spatial(m) => m.params(),
        }
    }

    /// The time the cable is at, s: the last step's `t + dt`.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// `q` at [`Coupled::time`], in the model's layout.
    pub fn q(&self) -> &[f64] {
        &self.y[..self.coordinates()]
    }

    /// `q̇` at [`Coupled::time`].
    pub fn qd(&self) -> &[f64] {
        let d = self.coordinates();
        &self.y[d..2 * d]
    }

    /// The work dissipated by dampers, drag and the seabed since the start, J.
    pub fn dissipated(&self) -> f64 {
        self.y[2 * self.coordinates()]
    }

    /// The force the cable exerts on the vessel at [`Coupled::time`], N (what
    /// the last step returned; at the start, with the hang-off not
    /// accelerating).
    pub fn force(&self) -> Vec<f64> {
        self.out(self.force)
    }

    /// The nodes `P_0..P_n` at [`Coupled::time`], `[x, y, z]` (planar: `y = 0`).
    pub fn nodes(&self) -> Vec<[f64; 3]> {
        match &self.cable {
            Cable::Planar(m) => {
                let mut nodes = vec![[0.0; 2]; m.dof()];
                m.node_positions(self.q(), &mut nodes);
                nodes.iter().map(|&[x, z]| [x, 0.0, z]).collect()
            }
            Cable::Spatial(m) => {
                let mut nodes = vec![[0.0; 3]; m.links() + 1];
                m.node_positions(self.q(), &mut nodes);
                nodes
            }
        }
    }

    fn coordinates(&self) -> usize {
        match &self.cable {
            Cable::Planar(m) => m.dof(),
            Cable::Spatial(m) => m.coordinates(),
        }
    }

    /// Advances the cable from `t` to `t + dt` and returns the force it
    /// exerts on the vessel at `t + dt`, N.
    ///
    /// - `t`, s: the start of the step. It must be [`Coupled::time`] (the
    ///   end of the last step) to advance, or the last step's `t` to repeat
    ///   that step from its saved start (a correction step: a new guess of
    ///   the kinematics at its end). Either to rounding ([`same_time`]: a
    ///   few ulps), so that a caller's clock `k · dt` is accepted; the step
    ///   then runs from the `t` given, to `t + dt`, and the cable takes the
    ///   caller's clock.
    /// - `dt`, s: the step's length, `> 0`.
    /// - `pos`, `vel`, `acc`: the hang-off's position (m), velocity (m/s) and
    ///   acceleration (m/s²) at `t + dt`. The hang-off's position and
    ///   velocity at `t` are the cable's own (the previous step's end); in
    ///   between it moves on the cubic through both. `acc` enters only the
    ///   returned force: the joint force at the hang-off depends on the
    ///   hang-off's acceleration.
    ///
    /// An error leaves the cable as it was.
    pub fn step(
        &mut self,
        t: f64,
        dt: f64,
        pos: &[f64],
        vel: &[f64],
        acc: &[f64],
    ) -> Result<Vec<f64>, CouplingError> {
        if !t.is_finite() {
            return Err(CouplingError::BadTime(t));
        }
        // The integrators give up on a step below 16 ulps of the time: a
        // `dt` they cannot resolve is the caller's argument, not a failed step.
        if !(dt.is_finite() && dt > shortest_step(t)) || t + dt <= t {
            return Err(CouplingError::BadStep { dt, t });
        }
        let pos = self.kinematics("pos", pos)?;
        let vel = self.kinematics("vel", vel)?;
        let acc = self.kinematics("acc", acc)?;
        // An exact match first (a repeat whose start is a few ulps from the
        // cable's time stays a repeat), then one to rounding.
        let repeat = self.start.as_ref().filter(|s| s.t == t);
        let advance = repeat.is_none() && same_time(t, self.time);
        let (y0, acc0, force0) = if t == self.time || advance {
            (self.y.clone(), self.acc, self.force)
        } else {
            match repeat.or(self.start.as_ref().filter(|s| same_time(t, s.t))) {
                Some(s) => (s.y.clone(), s.acc, s.force),
                None => {
                    return Err(CouplingError::Time {
                        t,
                        now: self.time,
                        repeatable: self.start.as_ref().map(|s| s.t),
                    });
                }
            }
        };
        let (p0, v0) = self.hang_off(&y0);
        let t1 = t + dt;
        let mut cable = self.cable.clone();
        set_path(
            &mut cable,
            Path::Hermite(Hermite::new(t, t1, p0, v0, pos, vel)),
        )?;
        let mut y = y0.clone();
        let out = &mut y;
        let deliver = |tf: f64, yf: &[f64]| {
            if tf == t1 {
                out.copy_from_slice(yf);
            }
            Ok::<(), std::convert::Infallible>(())
        };
        let result = match &cable {
            Cable::Planar(m) => {
                self.integrator
                    .integrate(&Dissipating::new(m), t, &y0, t1, f64::INFINITY, deliver)
            }
            Cable::Spatial(m) => {
                let system = Dissipating3::for_integrator(m, &self.integrator);
                self.integrator
                    .integrate(&system, t, &y0, t1, f64::INFINITY, deliver)
            }
        };
        result.map_err(integration)?;
        // The hang-off is where the vessel says, not where the integrator put
        // it (the same to rounding: the cubic's acceleration is linear).
        let d = self.coordinates();
        match cable {
            Cable::Planar(_) => {
                y[0] = -pos[2];
                y[d] = -vel[2];
            }
            Cable::Spatial(_) => {
                y[..3].copy_from_slice(&pos);
                y[d..d + 3].copy_from_slice(&vel);
            }
        }
        set_path(
            &mut cable,
            Path::Hermite(Hermite::accelerating(t1, pos, vel, acc)),
        )?;
        let mut next = Coupled {
            cable,
            integrator: self.integrator,
            time: t1,
            y,
            acc,
            force: [0.0; 3],
            start: None,
            anchor: self.anchor,
        };
        next.force = next.force_now()?;
        next.start = Some(Start {
            t,
            y: y0,
            acc: acc0,
            force: force0,
        });
        *self = next;
        Ok(self.force())
    }

    /// The whole state, to restore with [`Coupled::set_state`]: `[t,
    /// P̈_0 (3), q, q̇, W, F (3)]`, [`Coupled::state_len`] numbers. The
    /// hang-off acceleration and force at `t` are those of the last step,
    /// as `[x, y, z]` also for a planar cable (`y = 0`).
    pub fn state(&self) -> Vec<f64> {
        let mut s = Vec::with_capacity(self.state_len());
        s.push(self.time);
        s.extend(self.acc);
        s.extend(&self.y);
        s.extend(self.force);
        s
    }

    /// The length of [`Coupled::state`]: `2 · coordinates + 8`.
    pub fn state_len(&self) -> usize {
        self.y.len() + 7
    }

    /// Restores a state from [`Coupled::state`] exactly. The step before it
    /// cannot be repeated afterwards.
    pub fn set_state(&mut self, state: &[f64]) -> Result<(), CouplingError> {
        if state.len() != self.state_len() {
            return Err(CouplingError::StateLength {
                expected: self.state_len(),
                found: state.len(),
            });
        }
        if let Some(index) = state.iter().position(|v| !v.is_finite()) {
            return Err(CouplingError::StateNotFinite {
                index,
                value: state[index],
            });
        }
        let n = self.y.len();
        if let Cable::Spatial(_) = self.cable {
            // y = [P_0, e_1..e_n, ...]: state[4 + 3 i..] is e_i's. A saved
            // state holds unit directions to the integrator's tolerance (the
            // model normalises them as it reads them); 1e-3 off is no
            // saved state, and a zero one no direction at all.
            let links = (self.coordinates() - 3) / 3;
            for link in 1..=links {
                let index = 4 + 3 * link;
                let e = &state[index..index + 3];
                let norm = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
                if (norm - 1.0).abs() > 1e-3 {
                    return Err(CouplingError::StateDirection { link, index, norm });
                }
            }
        }
        let acc = [state[1], state[2], state[3]];
        let force = [state[4 + n], state[5 + n], state[6 + n]];
        let y = state[4..4 + n].to_vec();
        let (p, v) = self.hang_off(&y);
        let mut cable = self.cable.clone();
        set_path(
            &mut cable,
            Path::Hermite(Hermite::accelerating(state[0], p, v, acc)),
        )?;
        self.cable = cable;
        self.time = state[0];
        self.y = y;
        self.acc = acc;
        self.force = force;
        self.start = None;
        Ok(())
    }

    /// The hang-off's position and velocity in a state `y`, world frame.
    fn hang_off(&self, y: &[f64]) -> ([f64; 3], [f64; 3]) {
        let d = self.coordinates();
        match self.cable {
            Cable::Planar(_) => ([0.0, 0.0, -y[0]], [0.0, 0.0, -y[d]]),
            Cable::Spatial(_) => ([y[0], y[1], y[2]], [y[d], y[d + 1], y[d + 2]]),
        }
    }

    /// A kinematic vector of the caller's, checked, as `[x, y, z]`.
    fn kinematics(&self, what: &'static str, v: &[f64]) -> Result<[f64; 3], CouplingError> {
        let dims = self.dimensions();
        if v.len() != dims {
            return Err(CouplingError::Length {
                what,
                expected: dims,
                found: v.len(),
            });
        }
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(CouplingError::NotFinite {
                what,
                index,
                value: v[index],
            });
        }
        if dims == 2 {
            if v[0] != 0.0 {
                return Err(CouplingError::Surge { what, value: v[0] });
            }
            Ok([0.0, 0.0, v[1]])
        } else {
            Ok([v[0], v[1], v[2]])
        }
    }

    /// `[x, y, z]` as the caller's vector.
    fn out(&self, v: [f64; 3]) -> Vec<f64> {
        match self.cable {
            Cable::Planar(_) => vec![v[0], v[2]],
            Cable::Spatial(_) => v.to_vec(),
        }
    }

    /// The force on the vessel at `time`: minus the hang-off joint's force
    /// on the cable, with the hang-off accelerating as the model's path says.
    fn force_now(&self) -> Result<[f64; 3], CouplingError> {
        let d = self.coordinates();
        let (q, qd) = (&self.y[..d], &self.y[d..2 * d]);
        let f = match &self.cable {
            Cable::Planar(m) => {
                let [x, z] = crate::physics::tension::of_state(m, self.time, q, qd).hang_off();
                [x, 0.0, z]
            }
            Cable::Spatial(m) => crate::space::tension::of_state(m, self.time, q, qd).hang_off(),
        };
        if let Some(index) = f.iter().position(|v| !v.is_finite()) {
            return Err(CouplingError::Integrate(format!(
                "the force on the vessel is not finite at t = {} (component {index})",
                self.time
            )));
        }
        Ok(f)
    }
}

/// Where a step started: its time, `y`, and the hang-off acceleration and
/// force there.
#[derive(Debug, Clone)]
struct Start {
    t: f64,
    y: Vec<f64>,
    acc: [f64; 3],
    force: [f64; 3],
}

/// Held at `p` moving with `v`, not accelerating: the motion before the
/// first step.
fn hold(p: [f64; 3], v: [f64; 3]) -> Motion {
    Motion::Path(Path::Hermite(Hermite::accelerating(0.0, p, v, [0.0; 3])))
}

fn set_path(cable: &mut Cable, path: Path) -> Result<(), CouplingError> {
    let motion = Motion::Path(path);
    match cable {
        Cable::Planar(m) => m.set_motion(motion)?,
        Cable::Spatial(m) => m.set_motion(motion)?,
    }
    Ok(())
}

fn check_state(what: &'static str, v: &[f64], expected: usize) -> Result<(), CouplingError> {
    if v.len() != expected {
        return Err(CouplingError::Length {
            what,
            expected,
            found: v.len(),
        });
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(CouplingError::NotFinite {
            what,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

/// How far, in units of `f64::EPSILON · max(|a|, |b|)` (a few ulps), a
/// step's `t` may be from the time it is matched with and still be taken
/// for it: a caller's clock `k · dt` and the cable's `t + dt + dt + …`
/// round differently (`6 · 0.05 = 0.30000000000000004`, `0.25 + 0.05 =
/// 0.3`).
pub const TIME_ULPS: f64 = 4.0;

/// The shortest step, in ulps of the time, that [`Coupled::step`] takes: the
/// integrators stop at a step below 16 ulps of the time, and the margin
/// keeps their last, shortened, step above that.
pub const STEP_ULPS: f64 = 64.0;

/// The shortest `dt` [`Coupled::step`] takes from `t`: [`STEP_ULPS`] ulps of
/// `t`, and of 1 s while `|t| < 1 s`. Near `t = 0` ulps of `t` vanish, and
/// a `dt` of 1e-300 s passed, to overflow the hang-off's cubic (its
/// coefficients divide by `dt³`) into a failed integration.
pub fn shortest_step(t: f64) -> f64 {
    STEP_ULPS * f64::EPSILON * t.abs().max(1.0)
}

/// Whether `a` and `b` are the same time to rounding: within
/// [`TIME_ULPS`] `· f64::EPSILON · max(|a|, |b|)` of each other.
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_ULPS * f64::EPSILON * a.abs().max(b.abs())
}

fn integration(e: IntegrateError) -> CouplingError {
    CouplingError::Integrate(e.to_string())
}

#[cfg(test)]
mod tests;
