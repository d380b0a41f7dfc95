//! A scenario as a [`Coupled`] stepper: its cable, initial state and
//! integrator, with the hang-off left to the caller (docs/coupling.md).

use cable_runtime::coupling::{Coupled, CouplingError};

use crate::Scenario;

impl Scenario {
    /// The stepper for this scenario's cable: [`Scenario::params`], the
    /// initial state of [`Scenario::initial_state`] (or
    /// [`Scenario::initial_state_3d`] with `dimensions = 3`) at `t = 0`, and
    /// [`Scenario::integrator`]. The platform table's motion is not used
    /// after `t = 0`: the hang-off follows the kinematics given to
    /// [`Coupled::step`]. The run's duration and frames play no part.
    pub fn coupled(&self) -> Result<Coupled, CouplingError> {
        let params = self.params()?;
        let integrator = self.integrator();
        if self.dimensions() == 3 {
            let (q, qd) = self
                .initial_state_3d()
                .map_err(CouplingError::InitialShape)?;
            Coupled::spatial(&params, integrator, &q, &qd)
        } else {
            let (q, qd) = self.initial_state().map_err(CouplingError::InitialShape)?;
            Coupled::planar(&params, integrator, &q, &qd)
        }
    }
}
