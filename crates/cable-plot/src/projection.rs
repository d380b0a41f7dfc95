//! The views of a 3D run: orthographic projections of the world (x and y
//! horizontal, z up) onto a picture plane.
//!
//! A view has two unit vectors at right angles, `right` and `up`, and puts
//! the point `p` at `(right · p, up · p)` metres of the plane. Lengths along
//! the plane are kept, so every view is at equal scale. The side view
//! ([`Projection::SIDE`]: x right, z up, looking along +y) is the picture of
//! a planar run; the plan view ([`Projection::PLAN`]) looks down, x right
//! and y up; an oblique view ([`Projection::oblique`]) turns the side view
//! by an azimuth about z, then lifts the eye by an elevation.

use crate::View;

/// An orthographic view: `p` lands at `(right · p, up · p)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The world direction drawn to the right, a unit vector.
    pub right: [f64; 3],
    /// The world direction drawn up, a unit vector at right angles to `right`.
    pub up: [f64; 3],
}

/// Azimuth and elevation in degrees of the oblique view of `frames.png`
/// and `animation.gif`, and of `viewer.html` until it is turned.
pub const OBLIQUE_VIEW: (f64, f64) = (-35.0, 25.0);

impl Projection {
    /// From the side: x right, z up, y into the picture.
    pub const SIDE: Projection = Projection {
        right: [1.0, 0.0, 0.0],
        up: [0.0, 0.0, 1.0],
    };

    /// From above: x right, y up, z out of the picture.
    pub const PLAN: Projection = Projection {
        right: [1.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
    };

    /// The side view turned by `azimuth` degrees about z (anticlockwise
    /// seen from above: right is `(cos a, sin a, 0)`), the eye then lifted
    /// by `elevation` degrees above the horizontal (up is
    /// `(-sin a sin e, cos a sin e, cos e)`). `(0, 0)` is the side view,
    /// `(0, 90)` the plan view.
    pub fn oblique(azimuth: f64, elevation: f64) -> Projection {
        let (sa, ca) = azimuth.to_radians().sin_cos();
        let (se, ce) = elevation.to_radians().sin_cos();
        Projection {
            right: [ca, sa, 0.0],
            up: [-sa * se, ca * se, ce],
        }
    }

    /// [`Projection::oblique`] at [`OBLIQUE_VIEW`].
    pub fn oblique_view() -> Projection {
        Projection::oblique(OBLIQUE_VIEW.0, OBLIQUE_VIEW.1)
    }

    /// Where `p` lands on the picture plane, metres right and up.
    pub fn project(&self, p: [f64; 3]) -> (f64, f64) {
        (dot(self.right, p), dot(self.up, p))
    }

    /// The unit vector from the picture towards the eye (`right × up`): the
    /// larger `towards_viewer · p`, the nearer `p` is.
    pub fn towards_viewer(&self) -> [f64; 3] {
        let (r, u) = (self.right, self.up);
        [
            r[1] * u[2] - r[2] * u[1],
            r[2] * u[0] - r[0] * u[2],
            r[0] * u[1] - r[1] * u[0],
        ]
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// One view of a picture: how the world is projected, and where the
/// metres of its picture plane land in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pane {
    /// The view.
    pub projection: Projection,
    /// Metres of the picture plane to pixels.
    pub view: View,
}

impl Pane {
    /// The pixel (column, row) of the world point `p`.
    pub fn to_pixel(&self, p: [f64; 3]) -> (f64, f64) {
        let (u, v) = self.projection.project(p);
        self.view.to_pixel(u, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn the_side_and_plan_views_are_oblique_views_at_their_angles() {
        let side = Projection::oblique(0.0, 0.0);
        assert!(close(side.right, Projection::SIDE.right) && close(side.up, Projection::SIDE.up));
        let plan = Projection::oblique(0.0, 90.0);
        assert!(close(plan.right, Projection::PLAN.right) && close(plan.up, Projection::PLAN.up));
        // The side view shows a planar run's (x, z) as they are.
        assert_eq!(Projection::SIDE.project([3.0, 7.0, -2.0]), (3.0, -2.0));
        assert_eq!(Projection::PLAN.project([3.0, 7.0, -2.0]), (3.0, 7.0));
        // Looking along +y from the side, down from above.
        assert_eq!(Projection::SIDE.towards_viewer(), [0.0, -1.0, 0.0]);
        assert_eq!(Projection::PLAN.towards_viewer(), [0.0, 0.0, 1.0]);
    }

    #[test]
    fn every_view_is_orthonormal_and_keeps_lengths_along_its_plane() {
        for az in [-180.0, -35.0, 0.0, 17.0, 90.0, 135.0] {
            for el in [-90.0, -40.0, 0.0, 25.0, 60.0, 90.0] {
                let p = Projection::oblique(az, el);
                let w = p.towards_viewer();
                for (a, b, expected) in [
                    (p.right, p.right, 1.0),
                    (p.up, p.up, 1.0),
                    (w, w, 1.0),
                    (p.right, p.up, 0.0),
                    (p.right, w, 0.0),
                    (p.up, w, 0.0),
                ] {
                    assert!((dot(a, b) - expected).abs() < 1e-12, "{az} {el}");
                }
                // A segment of 2.5 m in the plane is 2.5 m long in the view,
                // whatever depth it is at.
                let s = [
                    2.0 * p.right[0] + 1.5 * p.up[0] + 9.0 * w[0],
                    2.0 * p.right[1] + 1.5 * p.up[1] + 9.0 * w[1],
                    2.0 * p.right[2] + 1.5 * p.up[2] + 9.0 * w[2],
                ];
                let (u, v) = p.project(s);
                assert!(((u * u + v * v).sqrt() - 2.5).abs() < 1e-12);
                // Vertical stays vertical: z only ever moves a point up.
                let (uz, vz) = p.project([0.0, 0.0, 1.0]);
                assert!(uz.abs() < 1e-15 && vz >= -1e-15, "{az} {el}");
            }
        }
    }

    #[test]
    fn the_oblique_view_looks_down_from_minus_x_minus_y() {
        let p = Projection::oblique_view();
        let (a, e) = (35f64.to_radians(), 25f64.to_radians());
        assert!(close(p.right, [a.cos(), -a.sin(), 0.0]));
        assert!(close(p.up, [a.sin() * e.sin(), a.cos() * e.sin(), e.cos()]));
        // The eye is above, on the side of -x and -y.
        let w = p.towards_viewer();
        assert!(w[0] < 0.0 && w[1] < 0.0 && w[2] > 0.0, "{w:?}");
        assert!((w[2] - e.sin()).abs() < 1e-12);
        // x runs to the right and away (up the picture), y to the left and away.
        let (ux, vx) = p.project([1.0, 0.0, 0.0]);
        let (uy, vy) = p.project([0.0, 1.0, 0.0]);
        assert!(ux > 0.8 && vx > 0.2 && uy < -0.5 && vy > 0.3);
    }

    #[test]
    fn a_pane_maps_world_points_through_its_view() {
        let pane = Pane {
            projection: Projection::PLAN,
            view: View {
                x_range: (0.0, 10.0),
                z_range: (0.0, 5.0),
                px: (100.0, 200.0),
                py: (300.0, 250.0),
            },
        };
        assert_eq!(pane.to_pixel([5.0, 5.0, 123.0]), (150.0, 250.0));
        assert_eq!(pane.to_pixel([0.0, 0.0, -7.0]), (100.0, 300.0));
    }
}
