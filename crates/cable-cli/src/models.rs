//! The models compiled into `cable` and the choice of a model for a
//! scenario's parameters: the crate cable-models (see there), with or without
//! its generated models as the `compiled-models` feature says.

pub use cable_models::{
    COMPILED, COMPILED_3D, Chosen, Chosen3, ModelInfo, best, best_3d, compiled, compiled_3d,
};
