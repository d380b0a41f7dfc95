//! The size of a run, bounded up front: steps, frames and the bytes of CSV
//! it writes, so that no scenario runs without end or fills the disk.

use cable_runtime::model::params::End;

use crate::schema::{IntegratorKind, PlatformMotion, Scenario};
use crate::validate::{Checks, RunFlags};

/// The most fixed steps an RK4 run may take (`duration / dt`).
pub const MAX_RK4_STEPS: f64 = 1e9;

/// The most frames a run may write (`duration / frame_dt`).
pub const MAX_FRAMES: f64 = 1e7;

/// The largest estimated size of a run's CSV files, bytes (2 GB), unless
/// `[output] max_bytes` sets another or `--allow-large-output` lifts it.
pub const MAX_OUTPUT_BYTES: u64 = 2_000_000_000;

/// Bytes per value in the estimate of the CSV size (a value in shortest
/// round-trip form and its comma).
pub const BYTES_PER_VALUE: f64 = 22.0;

/// A number as a message shows it.
pub(crate) use cable_runtime::shown as num;

impl Scenario {
    /// Frames the run writes: at `t = 0` and every `frame_dt` up to `duration`.
    pub fn frame_count(&self) -> f64 {
        (self.simulation.duration / self.simulation.frame_dt).floor() + 1.0
    }

    /// Steps of a fixed-step integrator; `None` for an adaptive one.
    pub fn fixed_steps(&self) -> Option<f64> {
        match self.simulation.integrator {
            IntegratorKind::Rk4 => Some((self.simulation.duration / self.simulation.dt).ceil()),
            IntegratorKind::Dop853 | IntegratorKind::Dopri5 | IntegratorKind::Radau5 => None,
        }
    }

    /// Values per frame in `frames.csv` and `series.csv` (and `tensions.csv`
    /// with `tensions`); in 3D, three coordinates a node and the 3D series.
    pub fn values_per_frame(&self, tensions: bool) -> f64 {
        let n = self.cable.links as f64;
        if self.dimensions == 3 {
            let moving = self.platform.motion == PlatformMotion::Prescribed
                && (self.platform.surge.is_some()
                    || self.platform.sway.is_some()
                    || self.platform.track.is_some());
            let series = crate::output::series_columns_3d(self.end_kind(), moving).len() as f64;
            let tensions = if tensions { n + 2.0 } else { 0.0 };
            return 1.0 + 3.0 * (n + 1.0) + series + tensions;
        }
        let frames = 1.0 + 2.0 * (n + 1.0);
        let series = if self.end_kind() == End::Fixed {
            10.0
        } else {
            9.0
        };
        let tensions = if tensions { n + 2.0 } else { 0.0 };
        frames + series + tensions
    }

    /// The estimated size of the CSV files a run writes, bytes.
    pub fn output_bytes(&self, tensions: bool) -> f64 {
        self.frame_count() * self.values_per_frame(tensions) * BYTES_PER_VALUE
    }

    /// Steps, frames and output size within their limits.
    pub(crate) fn check_size(&self, c: &mut Checks, flags: &RunFlags) {
        let s = &self.simulation;
        if let Some(steps) = self.fixed_steps().filter(|&n| n > MAX_RK4_STEPS) {
            c.fail(
                "simulation.dt",
                format!(
                    "{} s in RK4 steps of {} s is {steps:.3e} steps, more than the \
                     {MAX_RK4_STEPS:.0e} a run may take",
                    num(s.duration),
                    num(s.dt)
                ),
            );
        }
        let frames = self.frame_count();
        if frames > MAX_FRAMES {
            c.fail(
                "simulation.frame_dt",
                format!(
                    "{} s in frames of {} s is {frames:.3e} frames, more than the \
                     {MAX_FRAMES:.0e} a run may write",
                    num(s.duration),
                    num(s.frame_dt)
                ),
            );
            return;
        }
        let tensions = flags.tensions || self.output.tensions;
        let bytes = self.output_bytes(tensions);
        let max = self.output.max_bytes.unwrap_or(MAX_OUTPUT_BYTES);
        if !flags.allow_large_output && bytes > max as f64 {
            c.fail(
                "simulation.frame_dt",
                format!(
                    "{frames} frames of {} values would write about {bytes:.3e} bytes of CSV, \
                     more than the {max} allowed: set `[output] max_bytes` or run with \
                     --allow-large-output",
                    self.values_per_frame(tensions)
                ),
            );
        }
    }
}
