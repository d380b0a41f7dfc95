//! Benchmarks of `cable` (run with `cargo bench -p cable-bench`): kept out of
//! the test build, since the generated models here take minutes to optimise.
