//! What a cable model is: the [`CableModel`] trait that the generated models
//! and [`DynamicCable`] implement, the parameters it is built from, the
//! coefficients computed once from them, and the errors of building one.

mod cable;
pub mod coefficients;
mod dynamic;
pub mod params;

pub use cable::{CableModel, CompiledCable, Energy, SolveError, node_positions};
pub use coefficients::{Coefficients, FixedCoefficients};
pub use dynamic::DynamicCable;
pub use params::{
    CableBuilder, CableParams, Current, DragLaw, End, Forcing, Hydro, Link, Motion, ParamError,
    Platform, Segment, Terminal,
};
