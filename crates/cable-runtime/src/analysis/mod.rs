//! What is computed from a model rather than integrated: the dense terms and
//! their O(n³) solve, the static equilibrium, and the natural modes about it.

pub mod dense;
mod linear;
pub mod modes;
pub mod statics;
