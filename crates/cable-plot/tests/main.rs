//! The integration tests, one test binary: each file beside this one is a
//! module of it, so that the stack is linked, and its generic code
//! monomorphised, once instead of once per file (the suite's build time).
//! Run one file's tests with `cargo test -p cable-plot --test main -- NAME::`.

mod common;
mod hostile;
mod hostile3d;
mod render;
mod render3d;
mod seabed;
mod viewer;
