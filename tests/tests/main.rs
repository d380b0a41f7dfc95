//! The integration tests, one test binary: each file beside this one is a
//! module of it, so that the stack is linked, and its generic code
//! monomorphised, once instead of once per file (the suite's build time).
//! Run one file's tests with `cargo test -p cable-tests --test main -- NAME::`.

mod codegen;
mod coupling;
mod layout;
mod modes;
mod modes3;
mod ocean;
mod oracle;
mod oracle3d;
mod reference;
mod reference3d;
mod seabed;
mod seabed_runs;
mod simulate;
mod space;
mod space_runs;
mod statics;
mod statics3;
mod statics_current;
mod stiff_contact;
mod tension;
mod unroll;
