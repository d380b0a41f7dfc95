//! Run-time side of `cable`: parameters, the [`CableModel`] trait that generated
//! models implement, and [`DynamicCable`], the same physics for any `n`.
//!
//! The physics is MODEL.md's Eq. 9: `I(q) q̈ + C q̇ + K q + F(q, q̇) + G(q) = T`.

// Generated code names `::cable_runtime`, also when it is compiled in here.
extern crate self as cable_runtime;

pub mod coefficients;
pub mod dense;
mod dynamic;
pub mod generated;
pub mod hydro;
pub mod integrate;
mod model;
pub mod modes;
pub mod params;
pub mod scenario;
pub mod scratch;
pub mod sea;
pub mod simulate;
pub mod statics;
pub mod tension;
pub mod trig;

pub use coefficients::{Coefficients, FixedCoefficients};
pub use dynamic::DynamicCable;
pub use hydro::Hydrodynamics;
pub use model::{CableModel, CompiledCable, Energy, SolveError, node_positions};
pub use params::{
    CableBuilder, CableParams, Current, DragLaw, End, Forcing, Hydro, Link, Motion, ParamError,
    Platform, Segment, Terminal,
};
pub use sea::{Jonswap, Wave, Waves};
