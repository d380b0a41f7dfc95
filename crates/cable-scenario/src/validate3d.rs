//! The checks of the 3D keys (docs/model3d.md): `dimensions`, the current's
//! heading, the initial directions, heading and swing, and the hang-off's
//! track. With `dimensions = 2` each 3D key is an error that names it and
//! says to set `dimensions = 3`. The prescribed signals themselves (`surge`,
//! `sway`, `heave`) are checked with the platform, in [`crate::validate`].

use cable_runtime::model::params::End;

use crate::build3d::{folds, unit_direction};
use crate::limits::num;
use crate::schema::{PlatformMotion, Scenario, Shape};
use crate::validate::Checks;

/// The most problems listed for one field's entries (the links of
/// `initial.directions`); the rest are counted.
const MAX_LISTED: usize = 5;

/// The message of a 3D key given to the planar model.
fn needs_3d(what: &str) -> String {
    format!("{what}: set `dimensions = 3` for the 3D model")
}

impl Checks {
    /// `problems` about `field`, the first [`MAX_LISTED`] of them and a count
    /// of the rest.
    fn listed(&mut self, field: &str, problems: Vec<String>) {
        let more = problems.len().saturating_sub(MAX_LISTED);
        for p in problems.into_iter().take(MAX_LISTED) {
            self.fail(field, p);
        }
        if more > 0 {
            self.fail(field, format!("and {more} more links like these"));
        }
    }
}

impl Scenario {
    /// The 3D keys, and `dimensions` itself.
    pub(crate) fn check_space(&self, c: &mut Checks) {
        if !matches!(self.dimensions, 2 | 3) {
            c.fail(
                "dimensions",
                format!(
                    "must be 2 (the planar model) or 3 (the cable in space), got {}",
                    self.dimensions
                ),
            );
        }
        let i = &self.initial;
        let current = c.finite("water.current_heading", self.water.current_heading);
        let heading = i.heading.is_none_or(|h| c.finite("initial.heading", h));
        let swing = c.finite("initial.swing_rate", i.swing_rate);
        self.check_directions(c);
        if self.dimensions == 3 {
            if current && heading {
                self.check_static_heading(c);
            }
            self.check_track(c);
            return;
        }
        if current && self.water.current_heading != 0.0 {
            c.fail(
                "water.current_heading",
                needs_3d("the planar model's current flows along +x, heading 0"),
            );
        }
        if heading && i.heading.is_some_and(|h| h != 0.0) {
            c.fail(
                "initial.heading",
                needs_3d("turns the shape out of the x–z plane"),
            );
        }
        if swing && i.swing_rate != 0.0 {
            c.fail(
                "initial.swing_rate",
                needs_3d("turns the links out of the x–z plane"),
            );
        }
        if i.shape == Shape::Directions {
            c.fail(
                "initial.shape",
                needs_3d("`\"directions\"` gives each link a direction in space"),
            );
        }
        let p = &self.platform;
        for (field, given, what) in [
            (
                "platform.surge",
                p.surge.is_some(),
                "moves the hang-off along x",
            ),
            (
                "platform.sway",
                p.sway.is_some(),
                "moves the hang-off along y",
            ),
            (
                "platform.track",
                p.track.is_some(),
                "moves the hang-off in space",
            ),
        ] {
            if given {
                c.fail(field, needs_3d(what));
            }
        }
    }

    /// `initial.directions`: with `shape = "directions"` only, one per link,
    /// each finite and not zero, none folded fully back on the link above;
    /// and neither `angle_rate` nor `heading` with them.
    fn check_directions(&self, c: &mut Checks) {
        let i = &self.initial;
        if i.shape != Shape::Directions {
            if !i.directions.is_empty() {
                c.fail(
                    "initial.directions",
                    "applies with shape = \"directions\" only; leave it out or set the shape",
                );
            }
            return;
        }
        if i.angle_rate != 0.0 {
            c.fail(
                "initial.angle_rate",
                "turns each link in its vertical plane, for the planar shapes only: with \
                 shape = \"directions\" leave it out (or 0); `swing_rate` turns the links \
                 about the vertical",
            );
        }
        if i.heading.is_some() {
            c.fail(
                "initial.heading",
                "turns the planar shapes only: `directions` are given in the world frame; \
                 leave it out",
            );
        }
        let n = self.cable.links;
        if i.directions.len() != n {
            c.fail(
                "initial.directions",
                format!(
                    "has {} directions, but the cable has {n} links: give one [x, y, z] per link",
                    i.directions.len()
                ),
            );
            return;
        }
        let mut units = Vec::with_capacity(n);
        let mut bad = Vec::new();
        for (k, d) in i.directions.iter().enumerate() {
            match unit_direction(d) {
                Ok(e) => units.push(e),
                Err(m) => bad.push(format!("link {}: {m}", k + 1)),
            }
        }
        if bad.is_empty() {
            bad = folds(&units)
                .into_iter()
                .map(|link| match link {
                    1 => "link 1: points straight up, folded back on the platform's downward \
                          axis (a bend of 180°), where the bending spring has no direction"
                        .to_string(),
                    _ => format!(
                        "link {link}: folded back on link {} (a bend of 180°), where the \
                         bending spring has no direction",
                        link - 1
                    ),
                })
                .collect();
        }
        c.listed("initial.directions", bad);
    }

    /// The static shape in a current: a free end hangs downstream, so a
    /// heading given must be the current's. An anchored line's plane is its
    /// own, and the current may cross it (solved in space).
    fn check_static_heading(&self, c: &mut Checks) {
        let Some((h, psi)) = self.static_heading_conflict() else {
            return;
        };
        let (h, psi) = (num(h), num(psi));
        let message = match self.end_kind() {
            // Solved in space (`Scenario::static_leaves_plane`).
            End::Fixed => return,
            End::Free => format!(
                "a free end's static shape in a current hangs downstream, in the plane of \
                 water.current_heading = {psi}°, not at {h}°; leave `initial.heading` out or \
                 make it {psi}"
            ),
        };
        c.fail("initial.heading", message);
    }

    /// `platform.track`: instead of signals, read, and covering the run.
    fn check_track(&self, c: &mut Checks) {
        let p = &self.platform;
        if p.track.is_none() || p.motion != PlatformMotion::Prescribed {
            return;
        }
        if p.surge.is_some() || p.sway.is_some() || p.heave.is_some() {
            c.fail(
                "platform.track",
                "the path is a track or signals, not both: with a track leave out `surge`, \
                 `sway` and `heave`",
            );
            return;
        }
        let track = match self.read_track() {
            Ok(Some(track)) => track,
            Ok(None) => return,
            Err(e) => return c.fail("platform.track", e),
        };
        let (first, last) = track.span();
        let duration = self.simulation.duration;
        if first > 0.0 || last < duration {
            let file = self
                .track_path()
                .map(|p| crate::track::shown(&p))
                .unwrap_or_default();
            c.fail(
                "platform.track",
                format!(
                    "{file}: covers t = {} to {} s, but the run needs t = 0 to {} s \
                     (simulation.duration)",
                    num(first),
                    num(last),
                    num(duration)
                ),
            );
        }
    }
}

#[cfg(test)]
#[path = "validate3d_tests.rs"]
mod tests;
