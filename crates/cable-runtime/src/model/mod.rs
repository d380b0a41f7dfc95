//! What a cable model is: the [`CableModel`] trait that the generated models
//! and [`DynamicCable`] implement, the parameters it is built from, the
//! coefficients computed once from them, and the errors of building one.

mod cable;
pub mod coefficients;
mod dynamic;
mod end;
mod error;
pub mod params;
mod path;

pub use crate::analysis::dense::SolveError;
pub use crate::physics::energy::Energy;
pub use cable::{CableModel, CompiledCable, node_positions};
pub use coefficients::{Coefficients, FixedCoefficients};
pub use dynamic::DynamicCable;
pub use params::{
    CableBuilder, CableParams, Current, DragLaw, End, Forcing, Hydro, Link, Motion, ParamError,
    Path, Platform, Segment, Terminal,
};
