//! The forces and energies of the model beyond its inertia: hydrodynamics
//! (drag, added mass, current), the sea that drives the platform, the
//! tensions recovered from a motion, and the energy of a state.

pub mod contact;
pub mod energy;
pub mod hydro;
pub mod sea;
pub mod seabed;
pub mod tension;

pub use hydro::Hydrodynamics;
pub use sea::{Jonswap, Wave, Waves};
