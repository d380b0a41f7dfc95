//! Scenario files: a cable, its surroundings, an initial shape and a run, in SI
//! units with docs/model.md's names. Unknown keys are errors; every error names the
//! file, the line and the field, and a file's problems are reported together.
//!
//! - [`schema`]: the TOML schema, one serde type per table;
//! - [`span`]: TOML byte offsets to lines and dotted fields;
//! - [`validate`]: the physical checks, which collect every [`Problem`];
//! - [`limits`]: the bounds on a run's steps, frames and output size;
//! - [`error`]: reading a file into a [`Scenario`] or a [`ScenarioError`];
//! - [`build`]: the runtime's parameters, initial state, integrator and schedule;
//!   the 3D model's initial state and anchor in `build3d`, the 3D keys' checks
//!   in `validate3d`, the seabed's in `validate_seabed`; the coupling
//!   stepper of a scenario in `coupled` ([`Scenario::coupled`]);
//! - [`track`]: the CSV file of a hang-off's path in space;
//! - [`presets`]: the built-in scenarios;
//! - [`output`]: the output files' names, columns and number format, shared by
//!   the writers (the CLI) and the readers (the pictures).

pub mod build;
mod build3d;
mod coupled;
pub mod error;
pub mod limits;
pub mod output;
pub mod presets;
pub mod schema;
pub mod span;
pub mod track;
pub mod validate;
mod validate3d;
mod validate_seabed;

pub use error::{Diagnostic, Overrides, ScenarioError};
pub use limits::{BYTES_PER_VALUE, MAX_FRAMES, MAX_OUTPUT_BYTES, MAX_RK4_STEPS};
pub use presets::{PRESETS, preset_toml};
pub use schema::{
    CableSpec, Drag, DragModel, EndSpec, ForcingSpec, HarmonicSpec, HeaveSpec, Initial,
    IntegratorKind, Joints, JonswapSpec, Output, PlatformMotion, PlatformSpec, Scenario,
    SeabedSpec, Shape, Simulation, Water,
};
pub use validate::{MAX_NAME_LEN, Problem, RunFlags};

/// The most links a scenario may have: the runtime's one limit.
pub use cable_runtime::model::params::MAX_LINKS;
