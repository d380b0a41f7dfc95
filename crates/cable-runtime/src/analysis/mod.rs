//! What is computed from a model rather than integrated: the dense terms and
//! their O(n³) solve, the static equilibrium, and the natural modes about it.
//!
//! The static solve and the modes are dense, O(n²) in memory: each refuses
//! with an error, before allocating, a size whose matrices would need more
//! than [`DENSE_MEMORY_CAP`] bytes.

pub mod dense;
mod linear;
pub mod modes;
pub mod modes3;
pub mod statics;
pub mod statics3;

pub use linear::DENSE_MEMORY_CAP;
