//! An observer that keeps every frame.

use std::convert::Infallible;

/// An observer that keeps every frame, for tests and small runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    dim: usize,
    times: Vec<f64>,
    states: Vec<f64>,
}

impl Trajectory {
    /// Empty, for states of `dim` components.
    pub fn new(dim: usize) -> Self {
        Trajectory {
            dim,
            times: Vec::new(),
            states: Vec::new(),
        }
    }

    /// The observer to pass to [`Integrator::integrate`].
    pub fn record(&mut self) -> impl FnMut(f64, &[f64]) -> Result<(), Infallible> + '_ {
        |t, y| {
            self.times.push(t);
            self.states.extend_from_slice(y);
            Ok(())
        }
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether no frame was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Frame times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The state of frame `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// `(t, y)` of every frame.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.times
            .iter()
            .copied()
            .zip(self.states.chunks_exact(self.dim.max(1)))
    }
}
