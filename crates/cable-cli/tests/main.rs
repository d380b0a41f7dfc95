//! The integration tests, one test binary: each file beside this one is a
//! module of it, so that the stack is linked, and its generic code
//! monomorphised, once instead of once per file (the suite's build time).
//! Run one file's tests with `cargo test -p cable-cli --test main -- NAME::`.

mod accel;
mod bench;
mod common;
mod output;
mod plot;
mod properties;
mod run;
mod scenario;
mod simulate;
mod statics;
mod sweep;
