//! A run of a model: the cable's equations plus the work dissipated, integrated
//! together so that the energy balance is kept to the integrator's tolerance.

use crate::integrate::{IntegrateError, Integrator, Stats, Stopped, System};
use crate::model::{CableModel, CableParams, Energy};

/// Power taken out of the cable by dampers and drag, less the work the wave
/// force does on the platform, W: `q̇ᵀ C q̇ − T·q̇`. In a current the drag can
/// put energy in, and so can a prescribed heave, whose support force is not
/// counted here.
///
/// `q̇ᵀ C q̇ = c_m ẏ² + Σ c_i (θ̇_i − θ̇_{i−1})²` is twice the Rayleigh function.
pub fn dissipated_power<M: CableModel + ?Sized>(model: &M, t: f64, q: &[f64], qd: &[f64]) -> f64 {
    dissipated_power_into(model, t, q, qd, &mut vec![0.0; 3 * qd.len()])
}

/// [`dissipated_power`] with the caller's buffer (`3 dof` long: the drag, the
/// angles' sines and cosines), so that the integrator's right-hand side
/// allocates nothing.
fn dissipated_power_into<M: CableModel + ?Sized>(
    model: &M,
    t: f64,
    q: &[f64],
    qd: &[f64],
    buf: &mut [f64],
) -> f64 {
    let (_, rest) = buf.split_at_mut(qd.len());
    let (s, c) = rest.split_at_mut(qd.len());
    let contact = crate::physics::contact::planar_power(model.params(), q, qd, s, c);
    dissipated_power_with(model, t, q, qd, contact, buf)
}

/// [`dissipated_power_into`] with the contact's power given (0 without a
/// seabed; `buf` holds the drag).
fn dissipated_power_with<M: CableModel + ?Sized>(
    model: &M,
    t: f64,
    q: &[f64],
    qd: &[f64],
    contact: f64,
    buf: &mut [f64],
) -> f64 {
    let p = model.params();
    let drag = &mut buf[..qd.len()];
    let mut power = p.platform.damping * qd[0] * qd[0] - p.platform.forcing.force(t) * qd[0];
    let mut above = 0.0;
    for (i, link) in p.links.iter().enumerate() {
        let w = qd[i + 1];
        let rel = w - above;
        power += link.damping * rel * rel;
        above = w;
    }
    model.drag(q, qd, drag);
    power += contact;
    power - drag.iter().zip(qd).map(|(f, v)| f * v).sum::<f64>()
}

/// `y = [q, q̇, W]`, with `W` the work dissipated since `t0`.
#[derive(Debug)]
pub struct Dissipating<'a, M: ?Sized> {
    model: &'a M,
    dof: usize,
    /// The drag and the angles' sines and cosines, for the dissipated power.
    drag: std::cell::RefCell<Vec<f64>>,
    /// With a seabed, the same cable without it: the smooth part of the
    /// equations, for an implicit method's Jacobian.
    smooth: Option<crate::DynamicCable>,
}

impl<'a, M: CableModel + ?Sized> Dissipating<'a, M> {
    /// Wraps a model.
    pub fn new(model: &'a M) -> Self {
        let p = model.params();
        let smooth = p.seabed.and_then(|_| {
            let bare = CableParams {
                seabed: None,
                ..p.clone()
            };
            crate::DynamicCable::new(&bare).ok()
        });
        Dissipating {
            model,
            dof: model.dof(),
            drag: std::cell::RefCell::new(vec![0.0; 3 * model.dof()]),
            smooth,
        }
    }
}

impl<M: CableModel + ?Sized> System for Dissipating<'_, M> {
    fn dim(&self) -> usize {
        2 * self.dof + 1
    }

    fn second_order(&self) -> Option<(usize, usize)> {
        Some((self.dof, 1))
    }

    fn splits_stiff_forces(&self) -> bool {
        self.smooth.is_some()
    }

    fn rhs_smooth(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let Some(smooth) = &self.smooth else {
            return self.rhs(t, y, dy);
        };
        let d = self.dof;
        let (q, rest) = y.split_at(d);
        let qd = &rest[..d];
        dy[..d].copy_from_slice(qd);
        smooth.accelerations(t, q, qd, &mut dy[d..2 * d]);
        dy[2 * d] = dissipated_power_into(smooth, t, q, qd, &mut self.drag.borrow_mut());
    }

    fn mass_matrix(&self, y: &[f64], out: &mut [f64]) {
        self.model.mass_matrix(&y[..self.dof], out);
    }

    fn stiff_jacobian(&self, _t: f64, y: &[f64], dq: &mut [f64], dqd: &mut [f64]) {
        let p = self.model.params();
        if let Some(bed) = &p.seabed {
            let (q, rest) = y.split_at(self.dof);
            crate::physics::contact::PlanarChain::of(p).force_jacobian(
                bed,
                q,
                &rest[..self.dof],
                dq,
                dqd,
            );
        }
    }

    fn is_smooth(&self) -> bool {
        self.model.params().seabed.is_none()
    }

    fn kinks(&self) -> usize {
        self.switches()
    }

    fn kink_values(&self, y: &[f64], sigma: &mut [f64]) {
        let d = self.dof;
        crate::physics::contact::planar_pressures(
            self.model.params(),
            &y[..d],
            &y[d..2 * d],
            sigma,
        );
    }

    /// The nodes' penetrations into the seabed, if there is one.
    fn switches(&self) -> usize {
        let p = self.model.params();
        if p.seabed.is_some() { p.n() } else { 0 }
    }

    fn switch_values(&self, y: &[f64], g: &mut [f64]) {
        crate::physics::contact::planar_penetrations(self.model.params(), &y[..self.dof], g);
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.dof;
        let (q, rest) = y.split_at(d);
        let qd = &rest[..d];
        dy[..d].copy_from_slice(qd);
        let contact = self
            .model
            .accelerations_and_contact_power(t, q, qd, &mut dy[d..2 * d]);
        dy[2 * d] =
            dissipated_power_with(self.model, t, q, qd, contact, &mut self.drag.borrow_mut());
    }
}

/// One output frame, of a planar model (`D = 2`, nodes `[x, z]`) or a spatial
/// one (`D = 3`, nodes `[x, y, z]`).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a, const D: usize = 2> {
    /// Time, s.
    pub t: f64,
    /// `q`.
    pub q: &'a [f64],
    /// `q̇`.
    pub qd: &'a [f64],
    /// The nodes `P_0..P_n` in the user frame (see
    /// [`CableModel::node_positions`]).
    pub nodes: &'a [[f64; D]],
    /// Kinetic and potential energy.
    pub energy: Energy,
    /// Work dissipated since the start, J.
    pub dissipated: f64,
}

/// How long a run lasts and how often it reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// The end time, s (the run starts at 0).
    pub duration: f64,
    /// The interval between frames, s.
    pub frame_dt: f64,
}

/// Runs `model` from `(q0, qd0)` with `integrator` over `schedule`, calling
/// `observer` at every frame.
pub fn run<M, E, O>(
    model: &M,
    integrator: &Integrator,
    schedule: Schedule,
    q0: &[f64],
    qd0: &[f64],
    observer: O,
) -> Result<Stats, IntegrateError<E>>
where
    M: CableModel + ?Sized,
    O: FnMut(Frame<'_>) -> Result<(), E>,
{
    run_counted(model, integrator, schedule, q0, qd0, observer).map_err(|stopped| stopped.error)
}

/// [`run`], whose error also tells the integrator's work up to it.
pub fn run_counted<M, E, O>(
    model: &M,
    integrator: &Integrator,
    schedule: Schedule,
    q0: &[f64],
    qd0: &[f64],
    mut observer: O,
) -> Result<Stats, Stopped<E>>
where
    M: CableModel + ?Sized,
    O: FnMut(Frame<'_>) -> Result<(), E>,
{
    let d = q0.len();
    let mut y0 = q0.to_vec();
    y0.extend(qd0);
    y0.push(0.0);
    let system = Dissipating::new(model);
    let mut nodes = vec![[0.0; 2]; d];
    integrator.integrate_counted(
        &system,
        0.0,
        &y0,
        schedule.duration,
        schedule.frame_dt,
        |t, y: &[f64]| {
            let (q, qd) = (&y[..d], &y[d..2 * d]);
            let energy = model.energy_and_nodes(q, qd, &mut nodes);
            observer(Frame {
                t,
                q,
                qd,
                nodes: &nodes,
                energy,
                dissipated: y[2 * d],
            })
        },
    )
}
