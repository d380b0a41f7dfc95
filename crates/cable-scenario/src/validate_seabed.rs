//! The checks of `[seabed]` and `[end] contact_area` (docs/model3d.md,
//! "Seabed"): first each value on its own, with the other problems; then,
//! once the whole scenario is good, where the start lies against the bed: a
//! fixed end's anchor on or in it, and no node of the line more than
//! [`BURIED`] below it. Heights and depths are measured normal to the bed,
//! as the contact measures its penetration.

use cable_runtime::CableParams;
use cable_runtime::model::params::{End, Seabed};

use crate::limits::num;
use crate::schema::{IntegratorKind, Scenario, Shape};
use crate::validate::Checks;

/// How far above the bed a fixed end's anchor may start, m: it is held
/// where it starts, so it should sit on or in the bed.
pub(crate) const ANCHOR_ABOVE: f64 = 1e-6;

/// How far below the bed a node of the line may start, m (and a static
/// start's anchor).
pub(crate) const BURIED: f64 = 0.1;

/// The steepest bed, `|∇z|` of `seabed.slope`: 84.3° from the horizontal.
pub(crate) const MAX_SLOPE: f64 = 10.0;

/// A length as a message shows it: to six significant digits.
fn metres(v: f64) -> String {
    num(format!("{v:.5e}").parse().unwrap_or(v))
}

/// A point as a message shows it: `(x, z)` in 2D, `(x, y, z)` in 3D.
fn point(p: [f64; 3], dimensions: u8) -> String {
    let [x, y, z] = p.map(metres);
    if dimensions == 3 {
        format!("(x, y, z) = ({x}, {y}, {z}) m")
    } else {
        format!("(x, z) = ({x}, {z}) m")
    }
}

impl Scenario {
    /// `[seabed]`'s values and the keys that go with it, collected with the
    /// other problems.
    pub(crate) fn check_seabed(&self, c: &mut Checks) {
        let area = self.end.contact_area();
        let Some(bed) = &self.seabed else {
            if area.is_some() {
                c.fail(
                    "end.contact_area",
                    "applies with a `[seabed]` only: it is the end's contact area on the bed",
                );
            }
            return;
        };
        if let Some(a) = area {
            if a == 0.0 {
                c.fail(
                    "end.contact_area",
                    "must be positive: an end without contact area takes no load from the bed, \
                     and its node sinks through it under the end's weight; leave it out for the \
                     node's own (half its link's)",
                );
            } else {
                c.positive("end.contact_area", a);
            }
        }
        let depth = c.positive("seabed.depth", bed.depth);
        let [gx, gy] = bed.slope;
        let slope = gx.is_finite() && gy.is_finite();
        let mut slope_ok = slope;
        if !slope {
            c.fail(
                "seabed.slope",
                format!("must be finite, got [{}, {}]", num(gx), num(gy)),
            );
        } else if gx.hypot(gy) > MAX_SLOPE {
            c.fail(
                "seabed.slope",
                format!(
                    "[{}, {}] is steeper than a gradient of {} ({:.1}° from the horizontal): \
                     the bed is a plane given by its elevation z(x, y), which cannot describe \
                     a wall; real seabeds, escarpments included, are far gentler",
                    num(gx),
                    num(gy),
                    num(MAX_SLOPE),
                    MAX_SLOPE.atan().to_degrees()
                ),
            );
            slope_ok = false;
        } else if self.dimensions == 2 && gy != 0.0 {
            c.fail(
                "seabed.slope",
                format!(
                    "the planar model lies in the x–z plane, where only the bed's gradient \
                     along x (the first number) is seen, got ∂z/∂y = {}: make it [{}, 0], or \
                     set `dimensions = 3` for a bed sloping along y",
                    num(gy),
                    num(gx)
                ),
            );
        }
        if bed.stiffness == 0.0 {
            c.fail(
                "seabed.stiffness",
                "must be positive: a bed without stiffness holds nothing up, and the line \
                 sinks through it (leave out `[seabed]` for no bed), got 0",
            );
        } else {
            c.positive("seabed.stiffness", bed.stiffness);
        }
        c.non_negative("seabed.damping", bed.damping);
        c.non_negative("seabed.friction", bed.friction);
        if let Some(mu) = bed.friction_axial {
            c.non_negative("seabed.friction_axial", mu);
        }
        c.positive("seabed.friction_velocity", bed.friction_velocity);
        if self.initial.shape != Shape::Static {
            return;
        }
        if slope_ok
            && self.dimensions == 3
            && let Err(message) = self.slope_along_static_plane(bed.slope)
        {
            c.fail("initial.shape", message);
        }
        // The static shape's touchdown is solved for; where the anchor is
        // held is known without a solve. `initial.anchor` is measured from
        // the hang-off's start, where a prescribed motion moves the shape
        // (`Scenario::planar_params`): in 2D as in 3D, the bed is compared
        // with the anchor where the run holds it.
        let anchor = match self.dimensions {
            3 => self.anchor_3d(),
            _ => self.anchor().map(|[x, z]| match self.prescribed_start() {
                Ok(Some((p0, _))) => [x + p0[0], 0.0, z + p0[2]],
                _ => [x, 0.0, z],
            }),
        };
        if let (true, true, Some(a)) = (depth, slope_ok, anchor) {
            let bed = bed.seabed(None);
            self.check_anchor(c, &bed, a, "initial.anchor");
            let below = bed.penetration(a);
            if below > BURIED {
                c.fail(
                    "initial.anchor",
                    format!(
                        "the fixed end's anchor, at {}, is {} m below the seabed, more than \
                         the {} m a start's nodes may lie in it: the static shape would hold \
                         the line's end buried in the bed; put the anchor on the bed{}",
                        point(a, self.dimensions),
                        metres(below),
                        num(BURIED),
                        self.anchor_moved_note(&bed, a)
                    ),
                );
            }
        }
    }

    /// A fixed end's anchor at `a` no more than [`ANCHOR_ABOVE`] above the bed.
    fn check_anchor(&self, c: &mut Checks, bed: &Seabed, a: [f64; 3], field: &str) {
        let above = -bed.penetration(a);
        if above > ANCHOR_ABOVE {
            c.fail(
                field,
                format!(
                    "the fixed end's anchor, at {}, is {} m above the seabed: it is held where \
                     it starts, so it must start on or in the bed (within {} m); end the \
                     initial shape on the bed, or change `seabed.depth`{}",
                    point(a, self.dimensions),
                    metres(above),
                    num(ANCHOR_ABOVE),
                    self.anchor_moved_note(bed, a)
                ),
            );
        }
    }

    /// For a static start under a prescribed motion, which moves the static
    /// shape, anchor and all, to the hang-off's start `P_0(0)`: that it did,
    /// and the `initial.anchor` that puts the end, at `a`, on `bed`; empty
    /// otherwise.
    fn anchor_moved_note(&self, bed: &Seabed, a: [f64; 3]) -> String {
        let (Shape::Static, Some([x, z]), Ok(Some((p0, _)))) = (
            self.initial.shape,
            self.initial.anchor,
            self.prescribed_start(),
        ) else {
            return String::new();
        };
        if p0 == [0.0; 3] {
            return String::new();
        }
        format!(
            " (`initial.anchor` is measured from the hang-off's start, which the prescribed \
             motion puts at {}: `anchor = [{}, {}]` puts the end on the bed)",
            point(p0.map(|v| v + 0.0), self.dimensions),
            num(x),
            num(z + bed.elevation(a[0], a[1]) - a[2])
        )
    }

    /// The nodes `P_0..P_n` at `t = 0` in space (`y = 0` in 2D), or `None`
    /// if the initial state cannot be built (another check says why).
    fn start_nodes(&self, p: &CableParams) -> Option<Vec<[f64; 3]>> {
        let n = self.cable.links;
        if self.dimensions == 3 {
            let (q, _) = self.initial_state_3d().ok()?;
            let mut out = vec![[0.0; 3]; n + 1];
            cable_runtime::space::node_positions(p, &q, &mut out);
            return Some(out);
        }
        let (q, _) = self.initial_state().ok()?;
        let mut out = vec![[0.0; 2]; n + 1];
        cable_runtime::node_positions(p, &q, &mut out);
        Some(out.into_iter().map(|[x, z]| [x, 0.0, z]).collect())
    }

    /// Where the start lies against the bed, for the geometric shapes (the
    /// static one is refused with a seabed, [`Scenario::check_seabed`]): a
    /// fixed end's anchor, the last node, on or in it (field `initial`), and
    /// the first node of the line, if any, more than [`BURIED`] below it
    /// (field `initial.shape`, or `initial.directions`). The anchor itself
    /// may lie deeper: it is held there.
    pub(crate) fn check_seabed_start(&self, c: &mut Checks, p: &CableParams) {
        let Some(bed) = &p.seabed else {
            return;
        };
        if self.simulation.integrator == IntegratorKind::Rk4 {
            rk4_on_the_bed(c, p, bed, self.simulation.dt);
        }
        if self.initial.shape == Shape::Static {
            return;
        }
        let Some(nodes) = self.start_nodes(p) else {
            return;
        };
        let n = self.cable.links;
        let fixed = self.end_kind() == End::Fixed;
        if fixed {
            self.check_anchor(c, bed, nodes[n], "initial");
        }
        let line = if fixed { &nodes[..n] } else { &nodes[..] };
        let Some((j, depth)) = line
            .iter()
            .map(|&node| bed.penetration(node))
            .enumerate()
            .find(|&(_, d)| d > BURIED)
        else {
            return;
        };
        let field = match self.initial.shape {
            Shape::Directions => "initial.directions",
            _ => "initial.shape",
        };
        let which = match j {
            0 => "node 0, the hang-off,".to_string(),
            j if j == n => format!("node {n}, the end,"),
            j => format!("node {j}"),
        };
        c.fail(
            field,
            format!(
                "starts below the seabed: {which} (nodes 0 to {n} from the hang-off) is at {}, \
                 {} m below the bed, more than the {} m allowed (the first such node); start \
                 the line on or above the bed (`seabed.depth` is measured down from the \
                 hang-off's equilibrium)",
                point(nodes[j], self.dimensions),
                metres(depth),
                num(BURIED)
            ),
        );
    }
}

#[cfg(test)]
#[path = "validate_seabed_tests.rs"]
mod tests;

/// RK4's step on a grounded node's contact, the bed's spring `k_b a` and
/// damper `c_b a` on the node's own mass (half of each link beside it, with
/// its added mass, and a free end's body): beyond `2.78/|λ|` (the method's
/// reach along the negative axis; `2.8/|λ|` for a complex pair) a node that
/// touches down grows without bound, and the run "completed" with 1e8 J of
/// kinetic energy (`mooring-seabed` at `dt = 2e-3`). The chain's rigid
/// links make the effective mass smaller still, so the bound is an upper
/// one: a `dt` above it is certain to fail.
fn rk4_on_the_bed(c: &mut Checks, p: &CableParams, bed: &Seabed, dt: f64) {
    // A dt that is not positive is `check_simulation`'s to report.
    if dt.is_nan() || dt <= 0.0 {
        return;
    }
    let areas = cable_runtime::space::coefficients_node_areas(p);
    let links = &p.links;
    let n = links.len();
    let inertia = |k: usize| links.get(k).map_or(0.0, |l| l.mass + l.added_mass);
    let mut worst: Option<(f64, usize, f64)> = None;
    for j in 1..=n {
        let mut m = 0.5 * (inertia(j - 1) + inertia(j));
        if j == n {
            m += p.terminal.mass;
        }
        let a = areas[j - 1];
        let (damp, spring) = (bed.damping * a / m, bed.stiffness * a / m);
        let disc = damp * damp - 4.0 * spring;
        let (rate, reach) = if disc >= 0.0 {
            (0.5 * (damp + disc.sqrt()), 2.78)
        } else {
            (spring.sqrt(), 2.8)
        };
        let limit = reach / rate;
        if limit.is_finite() && worst.is_none_or(|(w, _, _)| limit < w) {
            worst = Some((limit, j, rate));
        }
    }
    if let Some((limit, j, rate)) = worst
        && dt > limit
    {
        c.fail(
            "simulation.dt",
            format!(
                "{} s is beyond RK4's stable step on the seabed's contact, at most {limit:.3e} \
                 s: node {j}'s bed spring and damper (seabed.stiffness, seabed.damping on its \
                 contact area) give rates up to {rate:.0} /s; take dt well below that, or an \
                 adaptive integrator (radau5 takes the contact's stiffness without the small \
                 steps)",
                num(dt),
            ),
        );
    }
}
