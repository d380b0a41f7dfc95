//! The seabed in the pictures: the plane `z = −depth + g_x x + g_y y` of a
//! run's `[seabed]`, where it lies in each picture, and the touchdown point.
//!
//! A node is *on the bed* when it lies in it, or less than
//! [`TOUCHDOWN_TOLERANCE`] above it, measured along the plane's normal (as
//! the runtime measures the penetration `δ`). The *touchdown* of a
//! configuration is the first node from the hang-off (node 0 left out) on
//! the bed. The tolerance takes in a node resting exactly on the plane
//! (`δ = 0`, as a start laid on the bed is), which a strict `δ > 0` would
//! miss; a resting line sinks by `w / (k_b d)`, 0.35 mm for the paper's
//! steel at the default stiffness, so any tolerance above 0 finds the same
//! node there.

/// How far above the bed, in metres along its normal, a node still counts as on it.
pub const TOUCHDOWN_TOLERANCE: f64 = 1e-3;

/// A plane seabed, as `run.json`'s `scenario.seabed` gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bed {
    /// `h`, m: the bed is `z = −depth` under the origin.
    pub depth: f64,
    /// `[∂z/∂x, ∂z/∂y]`, the gradient of its elevation.
    pub slope: [f64; 2],
}

impl Bed {
    /// The bed's elevation under `(x, y)`.
    pub fn elevation(&self, x: f64, y: f64) -> f64 {
        -self.depth + self.slope[0] * x + self.slope[1] * y
    }

    /// How far `p` lies below the plane, along its normal (negative above).
    pub fn penetration(&self, p: [f64; 3]) -> f64 {
        let [gx, gy] = self.slope;
        (self.elevation(p[0], p[1]) - p[2]) / (1.0 + gx * gx + gy * gy).sqrt()
    }

    /// Whether `p` is on the bed (see the module's doc).
    pub fn holds(&self, p: [f64; 3]) -> bool {
        self.penetration(p) > -TOUCHDOWN_TOLERANCE
    }

    /// The touchdown of the configuration whose node `k` is `point(k)`, of
    /// `nodes` nodes: the first node after the hang-off on the bed.
    pub fn touchdown(&self, nodes: usize, point: impl Fn(usize) -> [f64; 3]) -> Option<usize> {
        (1..nodes).find(|&k| self.holds(point(k)))
    }

    /// Whether the bed is near enough the cable to be drawn within the
    /// axes: its highest point under the cable's horizontal extent
    /// `x`, `y` no further below the cable's lowest point `z_low` than half
    /// the cable's largest span `span` (else the axes stay on the cable and
    /// the bed, far below, is left out of them).
    pub fn is_near(&self, x: (f64, f64), y: (f64, f64), z_low: f64, span: f64) -> bool {
        let top = [x.0, x.1]
            .into_iter()
            .flat_map(|a| [y.0, y.1].map(|b| self.elevation(a, b)))
            .fold(f64::NEG_INFINITY, f64::max);
        z_low - top <= 0.5 * span.max(1.0)
    }

    /// [`Bed::is_near`] a cable of `bounds` (`(min, max)` of x, y and z).
    pub fn is_near_bounds(&self, [x, y, z]: [(f64, f64); 3]) -> bool {
        let span = (x.1 - x.0).max(y.1 - y.0).max(z.1 - z.0);
        self.is_near(x, y, z.0, span)
    }

    /// `bounds` (`(min, max)` of x, y and z over the cable) with the lowest
    /// z taken down to the bed under the cable's horizontal extent, when the
    /// bed [is near](Bed::is_near).
    pub fn extend(&self, bounds: [(f64, f64); 3]) -> [(f64, f64); 3] {
        let [x, y, mut z] = bounds;
        if self.is_near_bounds(bounds) {
            for a in [x.0, x.1] {
                for b in [y.0, y.1] {
                    z.0 = z.0.min(self.elevation(a, b));
                }
            }
        }
        [x, y, z]
    }

    /// [`Bed::extend`] of a planar run's `(x_min, x_max, z_min, z_max)`.
    pub fn extend_planar(&self, b: (f64, f64, f64, f64)) -> (f64, f64, f64, f64) {
        let [x, _, z] = self.extend([(b.0, b.1), (0.0, 0.0), (b.2, b.3)]);
        (x.0, x.1, z.0, z.1)
    }

    /// The bed in a planar picture whose axes span `x` and `z`: the line
    /// `z = −depth + g_x x` across it (`None` if it misses the picture),
    /// and the ground below it, a polygon clipped to the picture.
    pub fn side(&self, x: (f64, f64), z: (f64, f64)) -> (Option<Segment>, Vec<(f64, f64)>) {
        let at = |x: f64| self.elevation(x, 0.0);
        // Down to the picture's bottom, or to the bed if it is lower still
        // (then clipped away).
        let bottom = z.0.min(at(x.0)).min(at(x.1));
        let ground = [(x.0, at(x.0)), (x.1, at(x.1)), (x.1, bottom), (x.0, bottom)];
        let ground = clip(&ground, x, z);
        (clip_segment([(x.0, at(x.0)), (x.1, at(x.1))], z), ground)
    }

    /// The bed seen from the side (looking along +y) over `y`: the planar
    /// bed along its top edge (the highest of its traces at `y.0` and
    /// `y.1`), and the elevation under the origin of the other edge, lower
    /// when the bed slopes across y.
    pub fn seen_from_side(&self, y: (f64, f64)) -> (Bed, f64) {
        let (a, b) = (self.slope[1] * y.0, self.slope[1] * y.1);
        let top = Bed {
            depth: self.depth - a.max(b),
            slope: [self.slope[0], 0.0],
        };
        (top, -self.depth + a.min(b))
    }

    /// The corners of the patch of bed under the rectangle `x` by `y`, in
    /// order round it.
    pub fn patch(&self, x: (f64, f64), y: (f64, f64)) -> [[f64; 3]; 4] {
        [(x.0, y.0), (x.1, y.0), (x.1, y.1), (x.0, y.1)].map(|(a, b)| [a, b, self.elevation(a, b)])
    }
}

/// A line between two points `(x, z)` of a picture.
pub type Segment = [(f64, f64); 2];

/// The part of `segment` (a line across the picture, from its left edge to
/// its right) between `z.0` and `z.1`.
fn clip_segment([a, b]: Segment, z: (f64, f64)) -> Option<Segment> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let dz = b.1 - a.1;
    for (edge, sign) in [(z.0, 1.0), (z.1, -1.0)] {
        // Inside: sign · (z − edge) ≥ 0.
        let start = sign * (a.1 - edge);
        let rate = sign * dz;
        if rate == 0.0 {
            if start < 0.0 {
                return None;
            }
        } else {
            let t = -start / rate;
            if rate > 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * dz);
    (t0 <= t1).then(|| [at(t0), at(t1)])
}

/// `polygon` clipped to the rectangle `x` by `z` (Sutherland–Hodgman).
pub fn clip(polygon: &[(f64, f64)], x: (f64, f64), z: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = polygon.to_vec();
    let edges: [(usize, f64, f64); 4] =
        [(0, x.0, 1.0), (0, x.1, -1.0), (1, z.0, 1.0), (1, z.1, -1.0)];
    for (axis, edge, sign) in edges {
        let inside = |p: (f64, f64)| sign * ([p.0, p.1][axis] - edge) >= 0.0;
        let input = std::mem::take(&mut out);
        for (i, &p) in input.iter().enumerate() {
            let q = input[(i + 1) % input.len()];
            if inside(p) {
                out.push(p);
            }
            if inside(p) != inside(q) {
                let (pa, qa) = ([p.0, p.1][axis], [q.0, q.1][axis]);
                let t = (edge - pa) / (qa - pa);
                out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLAT: Bed = Bed {
        depth: 100.0,
        slope: [0.0, 0.0],
    };

    #[test]
    fn the_touchdown_is_the_first_node_on_the_bed_within_a_millimetre() {
        // A line down to the bed and along it: nodes 3.. rest on it (node 3
        // exactly, node 4 sunk 0.35 mm), node 2 is 1.5 mm above.
        let z = [0.0, -60.0, -99.9985, -100.0, -100.00035, -100.0];
        let p = |k: usize| [10.0 * k as f64, 0.0, z[k]];
        assert_eq!(FLAT.touchdown(z.len(), p), Some(3));
        // A node just within the tolerance counts; the hang-off never does.
        let z2 = [-100.0, -50.0, -100.0 + 0.999e-3, -100.0];
        assert_eq!(FLAT.touchdown(4, |k| [k as f64, 0.0, z2[k]]), Some(2));
        // Clear of the bed: none.
        assert_eq!(
            FLAT.touchdown(3, |k| [k as f64, 0.0, -10.0 * k as f64]),
            None
        );
        // On a slope the distance is along the normal: 1 mm up the vertical
        // of a 45° bed is 0.707 mm from it, on it.
        let slope = Bed {
            depth: 50.0,
            slope: [1.0, 0.0],
        };
        assert!(slope.holds([20.0, 3.0, -30.0 + 1.0e-3]));
        assert!(!slope.holds([20.0, 3.0, -30.0 + 1.5e-3]));
    }

    #[test]
    fn the_axes_reach_down_to_a_bed_near_the_cable_only() {
        // A cable from 0 to -90 m over 200 m: a bed 10 m under it is drawn.
        let b = FLAT.extend_planar((0.0, 200.0, -90.0, 0.0));
        assert_eq!(b, (0.0, 200.0, -100.0, 0.0));
        // A sloped bed: the lowest of its ends under the cable.
        let sloped = Bed {
            depth: 100.0,
            slope: [0.05, 0.0],
        };
        assert_eq!(sloped.extend_planar((0.0, 200.0, -90.0, 0.0)).2, -100.0);
        // A 20 m tether over a 1000 m deep bed: left out.
        let deep = Bed {
            depth: 1000.0,
            slope: [0.0, 0.0],
        };
        assert_eq!(
            deep.extend_planar((0.0, 5.0, -20.0, 0.0)),
            (0.0, 5.0, -20.0, 0.0)
        );
    }

    #[test]
    fn the_ground_is_clipped_to_the_picture() {
        // A flat bed across a picture from z = -120 to 20: a rectangle.
        let (line, ground) = FLAT.side((0.0, 200.0), (-120.0, 20.0));
        assert_eq!(line, Some([(0.0, -100.0), (200.0, -100.0)]));
        assert_eq!(
            ground,
            [
                (0.0, -100.0),
                (200.0, -100.0),
                (200.0, -120.0),
                (0.0, -120.0)
            ]
        );
        // Below the picture: nothing.
        let (line, ground) = FLAT.side((0.0, 200.0), (-50.0, 20.0));
        assert_eq!(line, None);
        assert!(ground.is_empty());
        // A slope leaving through the top: cut where it crosses z = 0.
        let steep = Bed {
            depth: 100.0,
            slope: [1.0, 0.0],
        };
        let (line, ground) = steep.side((0.0, 200.0), (-120.0, 0.0));
        assert_eq!(line, Some([(0.0, -100.0), (100.0, 0.0)]));
        assert!(ground.contains(&(200.0, 0.0)) && ground.contains(&(0.0, -120.0)));
        assert!(
            ground
                .iter()
                .all(|&(x, z)| (0.0..=200.0).contains(&x) && z <= 0.0)
        );
    }
}
