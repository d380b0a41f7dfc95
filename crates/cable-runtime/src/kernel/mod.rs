//! Numerical kernels shared by the generated models and `DynamicCable`:
//! sines and cosines of every angle at once, and the per-thread scratch of the
//! O(n) recursion. Reached from outside only through `__private`.

pub mod atan;
pub mod scratch;
pub mod trig;
