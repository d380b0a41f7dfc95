//! Run-time side of `cable`: the cable's equations of motion (docs/model.md,
//! Eq. 9: `I(q) q̈ + C q̇ + K q + F(q, q̇) + G(q) = T`), what is computed from
//! them, and their integration in time.
//!
//! - [`model`]: the [`CableModel`] trait that generated models implement, the
//!   [`CableParams`] they are built from, and [`DynamicCable`], the same
//!   physics for any `n`.
//! - [`physics`]: hydrodynamics, the sea, tensions, energy.
//! - [`analysis`]: dense terms, statics, modes.
//! - [`integrate`]: RK4, DOPRI5, DOP853 with dense output.
//! - [`simulate`]: a run of a model, with its energy balance, frame by frame.
//! - [`coupling`]: [`Coupled`], the cable stepped by a vessel simulator.
//! - [`space`]: the cable in three dimensions (docs/model3d.md).
//! - [`generated`]: the checked-in generated models.

// Generated code names `::cable_runtime`, also when it is compiled in here.
extern crate self as cable_runtime;

pub mod analysis;
pub mod coupling;
pub mod generated;
pub mod integrate;
mod kernel;
pub mod model;
pub mod physics;
pub mod simulate;
pub mod space;

pub use coupling::{Coupled, CouplingError};
pub use model::{
    CableBuilder, CableModel, CableParams, Coefficients, CompiledCable, Current, DragLaw,
    DynamicCable, End, Energy, FixedCoefficients, Forcing, Hydro, Link, Motion, ParamError,
    Platform, Segment, SolveError, Terminal, node_positions,
};
pub use physics::{Hydrodynamics, Jonswap, Wave, Waves};

/// A number as a message shows it: plain in the usual range, else in
/// exponent form (`1e300`, not 301 digits; `1e-300`, not 300 zeros).
pub fn shown(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) || !v.is_finite() {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// Everything the generated code names, and nothing else names from outside:
/// emitted models reach the runtime only through this module, so the runtime's
/// layout can change without regenerating them. Not a stable API.
#[doc(hidden)]
pub mod __private {
    pub use crate::kernel::{scratch, trig};
    pub use crate::model::coefficients::for_compiled;
    pub use crate::model::{
        CableModel, CableParams, CompiledCable, DynamicCable, End, FixedCoefficients, ParamError,
    };
    pub use crate::physics::Hydrodynamics;
    pub use crate::physics::contact::add_seabed_forces;

    /// What the generated 3D models call.
    pub mod space {
        pub use crate::space::dynamic::{
            PER_LINK, Sweeps, backward_link, forward_link, platform_acceleration, start,
        };
        pub use crate::space::{
            Coefficients3, SpatialCable, dissipated_power, for_compiled, power_apart_from_contact,
        };
    }
}
