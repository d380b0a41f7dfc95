//! The models compiled into `cable`: the checked-in generated models of the
//! paper's runs, and a few common sizes generated here with `dense = false`
//! (only their O(n) parts unrolled, so each costs rustc about a second), all
//! listed once in cable-codegen's registry (`compiled.rs` is written from it
//! by `cargo xtask gen --all`). Any other size runs on `DynamicCable`.
//! Parameters that need more than the paper's literal model (added mass,
//! Morison drag, a current) run on the `ocean = true` models or on
//! `DynamicCable`; a seabed on the `seabed = true` model (the
//! `mooring-seabed` preset's 60 links, fixed end) or on `DynamicCable`.
//!
//! cable-cli re-exports this crate as `cable_cli::models`; it is a crate of
//! its own so that the models are compiled once, not again in cable-cli's
//! unit-test build.

#[cfg(feature = "compiled-models")]
#[rustfmt::skip]
mod compiled;

#[cfg(feature = "compiled-models")]
pub use compiled::{COMPILED, COMPILED_3D, compiled, compiled_3d};

/// Built without the `compiled-models` feature: no generated model.
#[cfg(not(feature = "compiled-models"))]
pub const COMPILED: &str = "none (built without the `compiled-models` feature)";
/// Built without the `compiled-models` feature: no generated 3D model.
#[cfg(not(feature = "compiled-models"))]
pub const COMPILED_3D: &str = COMPILED;

/// Built without the `compiled-models` feature: always `None`.
#[cfg(not(feature = "compiled-models"))]
pub fn compiled(_: &CableParams) -> Option<Chosen> {
    None
}

/// Built without the `compiled-models` feature: always `None`.
#[cfg(not(feature = "compiled-models"))]
pub fn compiled_3d(_: &CableParams) -> Option<Chosen3> {
    None
}

use cable_runtime::space::{DynamicCable3, SpatialCable};
use cable_runtime::{CableModel, CableParams, DynamicCable, ParamError};

/// Which model ran: `kind` is `generated` or `dynamic`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// `generated` or `dynamic`.
    pub kind: &'static str,
    /// The type's name.
    pub name: &'static str,
}

/// A model ready to run, and which one it is.
pub type Chosen = Result<(Box<dyn CableModel>, ModelInfo), ParamError>;

#[cfg_attr(not(feature = "compiled-models"), allow(dead_code))]
pub(crate) fn generated<M: CableModel + 'static>(p: &CableParams, name: &'static str) -> Chosen {
    Ok((
        Box::new(M::new(p)?),
        ModelInfo {
            kind: "generated",
            name,
        },
    ))
}

/// A 3D model ready to run, and which one it is.
pub type Chosen3 = Result<(Box<dyn SpatialCable>, ModelInfo), ParamError>;

#[cfg_attr(not(feature = "compiled-models"), allow(dead_code))]
pub(crate) fn spatial<M: SpatialCable + 'static>(
    model: Result<M, ParamError>,
    name: &'static str,
) -> Chosen3 {
    Ok((
        Box::new(model?),
        ModelInfo {
            kind: "generated",
            name,
        },
    ))
}

/// The compiled-in 3D model where there is one, else `DynamicCable3`.
pub fn best_3d(p: &CableParams) -> Chosen3 {
    compiled_3d(p).unwrap_or_else(|| {
        Ok((
            Box::new(DynamicCable3::new(p)?),
            ModelInfo {
                kind: "dynamic",
                name: "DynamicCable3",
            },
        ))
    })
}

/// The compiled-in model where there is one, else `DynamicCable`.
pub fn best(p: &CableParams) -> Chosen {
    compiled(p).unwrap_or_else(|| {
        Ok((
            Box::new(DynamicCable::new(p)?),
            ModelInfo {
                kind: "dynamic",
                name: "DynamicCable",
            },
        ))
    })
}
