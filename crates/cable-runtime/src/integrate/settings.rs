//! Settings of the adaptive methods, and their checks.

use super::outcome::IntegrateError;

/// Settings of an adaptive method.
///
/// The error of a step is Hairer's RMS norm,
/// `sqrt(mean((err_i / (atol + rtol·max(|y_i|, |y_new_i|)))²))`, and a step is
/// accepted when it is at most 1. Both tolerances apply to every component, so
/// for a cable, where `y` is in metres and the angles in radians, `atol` is
/// both an absolute length and an absolute angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptive {
    /// Relative tolerance, `≥ 0`.
    pub rtol: f64,
    /// Absolute tolerance, `> 0` (it keeps the error weights finite where `y_i = 0`).
    pub atol: f64,
    /// Largest step, `> 0`; `f64::INFINITY` for no limit other than the span.
    pub h_max: f64,
    /// First step to try; `None` for Hairer's estimate from `f` at the start.
    pub h_init: Option<f64>,
    /// Limit on attempted steps (accepted and rejected) per call.
    pub max_steps: u64,
}

impl Adaptive {
    /// Tolerances with no step limit, Hairer's first step and at most a million steps.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Adaptive {
            rtol,
            atol,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 1_000_000,
        }
    }

    /// With a largest step.
    pub fn with_h_max(self, h_max: f64) -> Self {
        Adaptive { h_max, ..self }
    }

    /// With a given first step.
    pub fn with_h_init(self, h_init: f64) -> Self {
        Adaptive {
            h_init: Some(h_init),
            ..self
        }
    }

    /// With a limit on attempted steps.
    pub fn with_max_steps(self, max_steps: u64) -> Self {
        Adaptive { max_steps, ..self }
    }
}

impl Adaptive {
    pub(super) fn validate<E>(&self) -> Result<(), IntegrateError<E>> {
        finite("rtol", self.rtol, self.rtol.is_finite() && self.rtol >= 0.0)?;
        finite("atol", self.atol, self.atol.is_finite() && self.atol > 0.0)?;
        finite("h_max", self.h_max, self.h_max > 0.0)?;
        if let Some(h) = self.h_init {
            finite("h_init", h, h.is_finite() && h > 0.0)?;
        }
        Ok(())
    }
}

/// `Ok` when `ok`, else the setting `what` is invalid.
pub(super) fn finite<E>(what: &'static str, value: f64, ok: bool) -> Result<(), IntegrateError<E>> {
    if ok {
        Ok(())
    } else {
        Err(IntegrateError::Invalid { what, value })
    }
}
