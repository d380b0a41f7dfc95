//! What linearising the cable about the vessel needs: the fairlead's
//! quasi-static stiffness and the line's damping (docs/coupling.md).
//!
//! **Stiffness** `K = −∂F/∂P`, with `F` the static force the cable exerts on
//! the vessel when the hang-off is held at `P` (and a fixed end at its
//! anchor): MoorPy's coupled stiffness, positive for a line that pulls back.
//! It is found by central differences of re-solved statics
//! ([`crate::analysis::statics`], solved to a scaled residual of 1e-11) with
//! Richardson's fourth-order stencil,
//! `∂F/∂P_k ≈ [8 (F(+h) − F(−h)) − (F(+2h) − F(−2h))] / 12h`, `h` =
//! [`STIFFNESS_STEP`]: truncation `O(h⁴)`, and the solver's residual enters
//! as about `1e-11 F / h`.
//!
//! The static solve is planar: in 3D it runs in the vertical plane through
//! the hang-off and the anchor (for a free end, the current's plane, else
//! `x–z`), and the force is turned back into space. A sideways step of the
//! hang-off turns that plane, which is how the transverse stiffness
//! `H / ρ` of a line (`H` its horizontal pull, `ρ` the horizontal distance
//! to the anchor) comes out of the differences. A sloped seabed moves with
//! the hang-off into the plane's axes. An anchored line with a current
//! across its plane, or a bed sloping across it, leaves the plane: its force
//! is solved in space ([`crate::analysis::statics3`], from the planar
//! still-water shape), for each of the differences. Only the sideways steps
//! of a line in its plane see a bed sloping across their turned plane (by
//! the slope times `δ/ρ`), and leave that out: on a sloped bed the
//! transverse stiffness lacks the bed's sideways push.

use super::{Cable, Coupled, CouplingError};
use crate::analysis::{statics, statics3};
use crate::model::params::{CableParams, DragLaw, Motion};
use crate::space::DynamicCable3;

/// The step of the stiffness's differences, m.
pub const STIFFNESS_STEP: f64 = 1e-2;

/// The step of the damping's differences, m/s: below the seabed friction's
/// regularising speeds, so that the difference does not straddle a kink.
pub const DAMPING_STEP: f64 = 1e-5;

/// The static force, N, that the planar cable of `params` exerts on the
/// vessel with the hang-off held at `fairlead = [x, z]` and a fixed end at
/// `anchor = [x, z]` (world frame, `z` up).
pub fn static_fairlead_force(
    params: &CableParams,
    fairlead: [f64; 2],
    anchor: Option<[f64; 2]>,
) -> Result<[f64; 2], CouplingError> {
    let f = static_fairlead_force_3d(
        params,
        [fairlead[0], 0.0, fairlead[1]],
        anchor.map(|[x, z]| [x, 0.0, z]),
    )?;
    Ok([f[0], f[2]])
}

/// [`static_fairlead_force`] in space: `fairlead` and `anchor` are `[x, y,
/// z]`, and so is the force. The planar solve runs in the vertical plane
/// through both (see the module docs); an anchored line with a current or a
/// seabed slope across that plane is solved in space.
pub fn static_fairlead_force_3d(
    params: &CableParams,
    fairlead: [f64; 3],
    anchor: Option<[f64; 3]>,
) -> Result<[f64; 3], CouplingError> {
    static_force(params, fairlead, anchor, false)
}

/// [`static_fairlead_force_3d`]; with `turned`, a seabed slope across the
/// plane is left out rather than refused (a sideways step turns the plane
/// off the slope's direction by `δ/ρ`).
fn static_force(
    params: &CableParams,
    fairlead: [f64; 3],
    anchor: Option<[f64; 3]>,
    turned: bool,
) -> Result<[f64; 3], CouplingError> {
    let c = params.hydro.current;
    let flowing = matches!(params.hydro.drag, DragLaw::Morison { .. })
        && (c.surface != 0.0 || c.shear != 0.0);
    let flow = [c.heading.cos(), c.heading.sin()];
    let towards = anchor.map(|a| [a[0] - fairlead[0], a[1] - fairlead[1]]);
    let rho = towards.map_or(0.0, |[x, y]| x.hypot(y));
    // The plane's horizontal axis u.
    let u = match towards {
        Some([x, y]) if rho > 0.0 => [x / rho, y / rho],
        _ if flowing => flow,
        _ => [1.0, 0.0],
    };
    let across = [-u[1], u[0]];
    let current_off = flowing && (flow[0] * across[0] + flow[1] * across[1]).abs() > 1e-9;
    let slope_off = params.seabed.as_ref().is_some_and(|bed| {
        let s = bed.slope;
        let (along, off) = (
            s[0] * u[0] + s[1] * u[1],
            s[0] * across[0] + s[1] * across[1],
        );
        !turned && off.abs() > 1e-12 * (1.0 + along.abs())
    });
    if let (true, Some(a)) = (current_off || slope_off, anchor) {
        return in_space(params, fairlead, a, u);
    }
    let mut p = params.clone();
    p.platform.motion = Motion::Fixed;
    p.hydro.current.heading = 0.0;
    if flowing {
        let along = flow[0] * u[0] + flow[1] * u[1];
        let off = flow[0] * across[0] + flow[1] * across[1];
        if off.abs() > 1e-9 {
            return Err(CouplingError::Stiffness(format!(
                "the current (heading {:.6} rad) does not flow in the line's vertical plane \
                 (heading {:.6} rad), where the static solve is planar",
                c.heading,
                u[1].atan2(u[0])
            )));
        }
        if along < 0.0 {
            p.hydro.current.surface = -c.surface;
            p.hydro.current.shear = -c.shear;
        }
    }
    if let Some(bed) = &mut p.seabed {
        // The bed as seen from the hang-off, in the plane's axes; the planar
        // solve has no slope across its plane.
        let s = bed.slope;
        let (along, off) = (
            s[0] * u[0] + s[1] * u[1],
            s[0] * across[0] + s[1] * across[1],
        );
        if !turned && off.abs() > 1e-12 * (1.0 + along.abs()) {
            return Err(CouplingError::Stiffness(format!(
                "the seabed rises by {off} across the line's vertical plane (heading {:.6} rad), \
                 where the static solve is planar",
                u[1].atan2(u[0])
            )));
        }
        bed.depth -= s[0] * fairlead[0] + s[1] * fairlead[1];
        bed.slope = [along, 0.0];
    }
    let eq = statics::solve(&p, -fairlead[2], anchor.map(|a| [rho, a[2]]))?;
    let [fu, fz] = eq.tensions.hang_off();
    Ok([fu * u[0], fu * u[1], fz])
}

/// [`static_force`] of an anchored line whose equilibrium leaves the
/// vertical plane through the hang-off and the anchor (horizontal axis `u`):
/// [`statics3::from_plane`], from the plane's still-water solve with the
/// bed's slope along it.
fn in_space(
    params: &CableParams,
    fairlead: [f64; 3],
    anchor: [f64; 3],
    u: [f64; 2],
) -> Result<[f64; 3], CouplingError> {
    let rho = (anchor[0] - fairlead[0]).hypot(anchor[1] - fairlead[1]);
    let mut target = params.clone();
    target.platform.motion = Motion::Fixed;
    let mut plane = target.clone();
    plane.hydro.current.heading = 0.0;
    if let Some(bed) = &mut plane.seabed {
        // The bed as seen from the hang-off, its slope along the plane only.
        let along = bed.slope[0] * u[0] + bed.slope[1] * u[1];
        let slope = [along * u[0], along * u[1]];
        bed.depth -= slope[0] * fairlead[0] + slope[1] * fairlead[1];
        bed.slope = [along, 0.0];
    }
    let eq = statics3::from_plane(
        &plane,
        -fairlead[2],
        &target,
        u,
        Some(fairlead),
        ([rho, anchor[2]], anchor),
    )?;
    Ok(eq.hang_off_force())
}

impl Coupled {
    /// The fairlead's quasi-static stiffness `K = −∂F/∂P` at the hang-off's
    /// present position, N/m, `dimensions × dimensions`, row-major: `K[i][j]`
    /// is how much force component `i` drops per metre of hang-off motion
    /// along `j` (see the module docs for the method).
    pub fn stiffness(&self) -> Result<Vec<f64>, CouplingError> {
        let d = self.dimensions();
        let p = self.hang_off(&self.y).0;
        let axes: Vec<usize> = if d == 2 { vec![0, 2] } else { vec![0, 1, 2] };
        let params = self.params();
        // The present position's own plane must be one the solve can take.
        static_fairlead_force_3d(params, p, self.anchor)?;
        let force = |k: usize, h: f64| {
            let mut at = p;
            at[k] += h;
            static_force(params, at, self.anchor, true)
        };
        let mut out = vec![0.0; d * d];
        let h = STIFFNESS_STEP;
        for (j, &k) in axes.iter().enumerate() {
            let (p1, m1, p2, m2) = (
                force(k, h)?,
                force(k, -h)?,
                force(k, 2.0 * h)?,
                force(k, -2.0 * h)?,
            );
            for (i, &c) in axes.iter().enumerate() {
                let df = (8.0 * (p1[c] - m1[c]) - (p2[c] - m2[c])) / (12.0 * h);
                out[i * d + j] = -df;
            }
        }
        Ok(out)
    }

    /// The line's damping at the hang-off `B = −∂F/∂Ṗ`, N s/m,
    /// `dimensions × dimensions`, row-major: how the force on the vessel
    /// changes with the hang-off's velocity at this instant, the links'
    /// directions and rates and the hang-off's acceleration held (the
    /// Jacobian a linearised coupling needs). The drag on the translated line
    /// and the seabed's damping change; of that, only what the joints
    /// transmit reaches the vessel at once, since the links' accelerations
    /// answer too. Joint dampers do not see a translation, and the paper's
    /// drag law (on rotation rates) gives 0. By central differences of
    /// [`DAMPING_STEP`].
    pub fn damping(&self) -> Result<Vec<f64>, CouplingError> {
        let d = self.dimensions();
        // The planar model's hang-off has no horizontal velocity to vary: its
        // state as the 3D model's, which gives the same motion in the plane.
        let (model, q, qd) = match &self.cable {
            Cable::Planar(m) => {
                let (q, qd) = crate::space::from_planar(self.q(), self.qd());
                (
                    DynamicCable3::new(crate::model::CableModel::params(m))?,
                    q,
                    qd,
                )
            }
            Cable::Spatial(m) => (m.clone(), self.q().to_vec(), self.qd().to_vec()),
        };
        let axes: Vec<usize> = if d == 2 { vec![0, 2] } else { vec![0, 1, 2] };
        let force = |k: usize, dv: f64| {
            let mut v = qd.clone();
            v[k] += dv;
            crate::space::tension::of_state(&model, self.time, &q, &v).hang_off()
        };
        let mut out = vec![0.0; d * d];
        for (j, &k) in axes.iter().enumerate() {
            let (plus, minus) = (force(k, DAMPING_STEP), force(k, -DAMPING_STEP));
            for (i, &c) in axes.iter().enumerate() {
                out[i * d + j] = -(plus[c] - minus[c]) / (2.0 * DAMPING_STEP);
            }
        }
        Ok(out)
    }
}
