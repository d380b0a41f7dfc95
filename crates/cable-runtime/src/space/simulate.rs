//! A run of a spatial model: `[q, q̇, W]` integrated together, as the planar
//! [`crate::simulate`] does, with frames of 3D nodes.

use super::SpatialCable;
use crate::integrate::{IntegrateError, Integrator, Stats, Stopped, System};
use crate::simulate::{Frame, Schedule};

/// `y = [q, q̇, W]`, with `W` the work dissipated since the start.
///
/// Two flows of the same equations, which differ only off the state space
/// (`|e_i| = 1`, `e_i·ė_i = 0`), where the model does not look: the
/// equations normalise each `e_i` and project each `ė_i` first.
/// - [`Dissipating3::new`], for the explicit methods: `q` moves with each
///   `ė_i` projected normal to `e_i`, so `|e_i|` is an invariant of the flow
///   even when the rates have drifted off the tangent planes.
/// - [`Dissipating3::mechanical`], for Radau5: `q` moves with `q̇` itself, so
///   the `q` rows of the Jacobian are exactly `[0, I]` and Newton factors
///   `dof × dof` matrices ([`System::second_order`]). The projection's rows
///   are not: `I − e_i e_iᵀ` in the `ė_i` columns, so a Newton matrix built
///   as if they were is another system's. Without the projection the
///   invariants are not exact but do not grow: `c_i = |e_i|² − 1` and
///   `r_i = e_i·ė_i` obey `c' = 2r`, `r' ≈ r² − |u_i|² c/2` (`u_i` the
///   projected rate), an undamped oscillation at the link's own rate,
///   driven only by the integrator's error.
#[derive(Debug)]
pub struct Dissipating3<'a, M: ?Sized> {
    model: &'a M,
    len: usize,
    /// `q' = q̇` exactly (else each `ė_i` projected normal to `e_i`).
    mechanical: bool,
}

impl<'a, M: SpatialCable + ?Sized> Dissipating3<'a, M> {
    /// Wraps a model, `q` moving with the projected rates.
    pub fn new(model: &'a M) -> Self {
        Dissipating3 {
            model,
            len: model.coordinates(),
            mechanical: false,
        }
    }

    /// Wraps a model, `q` moving with `q̇` itself: a mechanical system for an
    /// implicit method's Newton iterations.
    pub fn mechanical(model: &'a M) -> Self {
        Dissipating3 {
            mechanical: true,
            ..Self::new(model)
        }
    }

    /// The flow `integrator` is given: [`Dissipating3::mechanical`] for
    /// Radau5, else [`Dissipating3::new`].
    pub fn for_integrator(model: &'a M, integrator: &Integrator) -> Self {
        match integrator {
            Integrator::Radau5(_) => Self::mechanical(model),
            _ => Self::new(model),
        }
    }
}

impl<M: SpatialCable + ?Sized> System for Dissipating3<'_, M> {
    fn dim(&self) -> usize {
        2 * self.len + 1
    }

    /// Mechanical only when `q` moves with `q̇` itself: the projection's
    /// Jacobian is not the identity.
    fn second_order(&self) -> Option<(usize, usize)> {
        self.mechanical.then_some((self.len, 1))
    }

    fn is_smooth(&self) -> bool {
        self.model.params().seabed.is_none()
    }

    /// The nodes' penetrations into the seabed, if there is one.
    fn switches(&self) -> usize {
        let p = self.model.params();
        if p.seabed.is_some() { p.n() } else { 0 }
    }

    fn switch_values(&self, y: &[f64], g: &mut [f64]) {
        let p = self.model.params();
        super::energy::node_contact(p, &y[..self.len], None, g, &mut []);
    }

    fn kinks(&self) -> usize {
        self.switches()
    }

    fn kink_values(&self, y: &[f64], sigma: &mut [f64]) {
        let d = self.len;
        let p = self.model.params();
        super::energy::node_contact(p, &y[..d], Some(&y[d..2 * d]), &mut [], sigma);
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.len;
        let (q, rest) = y.split_at(d);
        let qd = &rest[..d];
        if self.mechanical {
            dy[..d].copy_from_slice(qd);
        } else {
            // q moves with the rates the equations see: each ė_i projected
            // normal to e_i, so that |e_i| is an invariant of the flow even
            // when the state's rates have drifted off the tangent plane.
            dy[..3].copy_from_slice(&qd[..3]);
            for (out, (e, u)) in dy[3..d]
                .chunks_exact_mut(3)
                .zip(q[3..].chunks_exact(3).zip(qd[3..].chunks_exact(3)))
            {
                let along = (u[0] * e[0] + u[1] * e[1] + u[2] * e[2])
                    / (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
                for k in 0..3 {
                    out[k] = u[k] - along * e[k];
                }
            }
        }
        dy[2 * d] = self
            .model
            .accelerations_and_dissipated_power(t, q, qd, &mut dy[d..2 * d]);
    }
}

/// Runs `model` from `(q0, q̇0)` over `schedule`, calling `observer` at every frame.
pub fn run<M, E, O>(
    model: &M,
    integrator: &Integrator,
    schedule: Schedule,
    q0: &[f64],
    qd0: &[f64],
    observer: O,
) -> Result<Stats, IntegrateError<E>>
where
    M: SpatialCable + ?Sized,
    O: FnMut(Frame<'_, 3>) -> Result<(), E>,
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
    M: SpatialCable + ?Sized,
    O: FnMut(Frame<'_, 3>) -> Result<(), E>,
{
    let d = q0.len();
    assert_eq!(d, model.coordinates(), "q has 3 (n + 1) entries");
    let mut y0 = q0.to_vec();
    y0.extend(qd0);
    y0.push(0.0);
    let system = Dissipating3::for_integrator(model, integrator);
    let mut nodes = vec![[0.0; 3]; model.links() + 1];
    integrator.integrate_counted(
        &system,
        0.0,
        &y0,
        schedule.duration,
        schedule.frame_dt,
        |t, y: &[f64]| {
            let (q, qd) = (&y[..d], &y[d..2 * d]);
            model.node_positions(q, &mut nodes);
            let energy = model.energy(q, qd);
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
