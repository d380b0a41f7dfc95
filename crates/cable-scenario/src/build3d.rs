//! The 3D model's start (docs/model3d.md): the hang-off's path, the initial
//! state in the runtime's layout `q = [P_0, e_1, …, e_n]`,
//! `q̇ = [Ṗ_0, ė_1, …, ė_n]` (see [`cable_runtime::space`]), and where a
//! fixed end is held.
//!
//! A planar shape (`horizontal`, `vertical`, `l`, `angles`, `static`) is the
//! planar state mapped by [`from_planar`] into the `x–z` plane and turned
//! about `z` by its heading; `"directions"` gives each `e_i` itself. Then
//! every link turns about the vertical at `initial.swing_rate`, and a
//! prescribed platform starts where and as fast as its motion does.

use cable_runtime::ParamError;
use cable_runtime::analysis::statics::StaticsError;
use cable_runtime::analysis::statics3::{self, Equilibrium3};
use cable_runtime::model::params::{End, Path};
use cable_runtime::physics::sea::Waves;
use cable_runtime::space::from_planar;

use crate::limits::num;
use crate::schema::{Drag, HeaveSpec, PlatformMotion, Scenario, Shape};

/// How near the seabed both nodes of a link must start for it to lie on the
/// bed, m (a start on the bed is on it to rounding, ~1e-14 m).
pub(crate) const ON_THE_BED: f64 = 1e-6;

/// A direction `[x, y, z]` as a unit vector, or why it has none. Scaled by
/// its largest component first, so that neither tiny nor huge components
/// underflow or overflow.
pub(crate) fn unit_direction(d: &[f64]) -> Result<[f64; 3], String> {
    let [x, y, z] = d[..] else {
        return Err(format!(
            "has {} numbers; a direction is three, [x, y, z]",
            d.len()
        ));
    };
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(format!(
            "must be finite, got [{}, {}, {}]",
            num(x),
            num(y),
            num(z)
        ));
    }
    let m = x.abs().max(y.abs()).max(z.abs());
    if m == 0.0 {
        return Err("is the zero vector, which has no direction".into());
    }
    let (x, y, z) = (x / m, y / m, z / m);
    let r = (x * x + y * y + z * z).sqrt();
    Ok([x / r, y / r, z / r])
}

/// The links (1-based) folded fully back on the one above (link 1 on the
/// platform's downward axis): a bend of exactly 180°, where the bending
/// spring's couple `−k β (e_{i−1} × e_i)/sin β` has no direction.
pub(crate) fn folds(units: &[[f64; 3]]) -> Vec<usize> {
    let mut up = [0.0, 0.0, -1.0];
    let mut out = Vec::new();
    for (k, e) in units.iter().enumerate() {
        let axis = [
            up[1] * e[2] - up[2] * e[1],
            up[2] * e[0] - up[0] * e[2],
            up[0] * e[1] - up[1] * e[0],
        ];
        let sine = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let cosine = up[0] * e[0] + up[1] * e[1] + up[2] * e[2];
        if sine == 0.0 && cosine < 0.0 {
            out.push(k + 1);
        }
        up = *e;
    }
    out
}

/// A point and its velocity, m and m/s.
type Motion3 = ([f64; 3], [f64; 3]);

/// Whether two headings, degrees, are the same direction.
pub(crate) fn same_heading(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(360.0);
    !(1e-9..=360.0 - 1e-9).contains(&d)
}

/// `v` turned about `z` by `psi`, rad, triple by triple.
fn turn(v: &mut [f64], psi: f64) {
    let (s, c) = psi.sin_cos();
    for p in v.chunks_exact_mut(3) {
        let (x, y) = (p[0], p[1]);
        p[0] = c * x - s * y;
        p[1] = s * x + c * y;
    }
}

impl Scenario {
    /// `2`, the planar model, or `3`, the cable in space.
    pub fn dimensions(&self) -> u8 {
        self.dimensions
    }

    /// Whether a steady current acts on the cable at rest: a current or a
    /// shear, with Morison drag (the paper's drag sees no current).
    pub fn has_current(&self) -> bool {
        matches!(self.drag, Drag::Morison { .. })
            && (self.water.current != 0.0 || self.water.current_shear != 0.0)
    }

    /// The heading, degrees, of the vertical plane a planar initial shape
    /// is turned into: `initial.heading`, 0 if not given; for
    /// `shape = "static"` in a current ([`Scenario::has_current`]) not
    /// given, the current's.
    pub fn shape_heading(&self) -> f64 {
        match (self.initial.heading, self.initial.shape) {
            (Some(h), _) => h,
            (None, Shape::Static) if self.has_current() => self.water.current_heading,
            (None, _) => 0.0,
        }
    }

    /// `(initial.heading, water.current_heading)` when the static shape is
    /// asked for in a plane the current does not flow in: the static solve
    /// is planar, with the current in its plane.
    pub(crate) fn static_heading_conflict(&self) -> Option<(f64, f64)> {
        let h = self.initial.heading?;
        let psi = self.water.current_heading;
        (self.initial.shape == Shape::Static && self.has_current() && !same_heading(h, psi))
            .then_some((h, psi))
    }

    /// The hang-off's path in space, for a prescribed platform with `surge`,
    /// `sway` or `track` (a missing signal is zero). `None` otherwise: a
    /// prescribed heave alone is the planar model's [`Motion::Prescribed`]
    /// in 3D too, so that a planar scenario runs unchanged.
    ///
    /// [`Motion::Prescribed`]: cable_runtime::model::params::Motion::Prescribed
    pub fn path(&self) -> Result<Option<Path>, ParamError> {
        let p = &self.platform;
        if p.motion != PlatformMotion::Prescribed {
            return Ok(None);
        }
        if p.track.is_some() {
            return match self.read_track() {
                Ok(track) => Ok(track.map(Path::Track)),
                Err(e) => Err(ParamError::Layout(format!("platform.track {e}"))),
            };
        }
        if p.surge.is_none() && p.sway.is_none() {
            return Ok(None);
        }
        let signal = |s: &Option<HeaveSpec>| match s {
            Some(s) => s.waves(),
            None => Ok(Waves::new(Vec::new())),
        };
        Ok(Some(Path::Signals {
            surge: signal(&p.surge)?,
            sway: signal(&p.sway)?,
            heave: signal(&p.heave)?,
        }))
    }

    /// `(P_0(0), Ṗ_0(0))` of a prescribed platform (its path, or its heave
    /// alone); `None` for a heaving or held one.
    pub fn prescribed_start(&self) -> Result<Option<Motion3>, ParamError> {
        if let Some(path) = self.path()? {
            return Ok(Some((path.position(0.0), path.velocity(0.0))));
        }
        match (self.platform.motion, &self.platform.heave) {
            (PlatformMotion::Prescribed, Some(h)) => {
                let w = h.waves()?;
                Ok(Some(([0.0, 0.0, -w.value(0.0)], [0.0, 0.0, -w.rate(0.0)])))
            }
            _ => Ok(None),
        }
    }

    /// `initial.directions` as unit vectors (`None` if any has no direction).
    pub(crate) fn unit_directions(&self) -> Option<Vec<[f64; 3]>> {
        let d = &self.initial.directions;
        (d.len() == self.cable.links)
            .then(|| d.iter().map(|d| unit_direction(d).ok()).collect())
            .flatten()
    }

    /// `(q(0), q̇(0))` in the 3D model's layout (see the module docs), or why
    /// the static shape has none: no equilibrium, or a fixed end whose
    /// static shape would have to leave the current's plane.
    pub fn initial_state_3d(&self) -> Result<(Vec<f64>, Vec<f64>), StaticsError> {
        let (q, mut qd) = self.start_3d()?;
        if self.end_kind() == End::Fixed {
            self.hold_the_anchor(&q, &mut qd);
        }
        Ok((q, qd))
    }

    /// [`Scenario::initial_state_3d`] as the keys give it, before a fixed
    /// end's anchor is held.
    pub(crate) fn start_3d(&self) -> Result<(Vec<f64>, Vec<f64>), StaticsError> {
        let n = self.cable.links;
        let (mut q, mut qd) = match self.initial.shape {
            Shape::Directions => {
                let units = self.unit_directions().ok_or_else(|| {
                    ParamError::Layout(format!(
                        "initial.directions needs one direction [x, y, z] for each of the {n} \
                         links, none of them zero"
                    ))
                })?;
                let mut q = vec![0.0; 3 * (n + 1)];
                let mut qd = vec![0.0; 3 * (n + 1)];
                q[2] = -self.initial.y;
                qd[2] = -self.initial.y_rate;
                for (i, e) in units.iter().enumerate() {
                    q[3 * (i + 1)..3 * (i + 2)].copy_from_slice(e);
                }
                (q, qd)
            }
            Shape::Static if self.static_leaves_plane() => {
                let q = self.equilibrium_3d()?.q;
                (q, vec![0.0; 3 * (n + 1)])
            }
            _ => {
                let mut heading = self.shape_heading();
                if let Some((_, psi)) = self.static_heading_conflict() {
                    // A free end hangs downstream (an anchored line is in
                    // space, above).
                    heading = psi;
                }
                let (q, qd) = self.planar_start()?;
                let (mut q, mut qd) = from_planar(&q, &qd);
                turn(&mut q, heading.to_radians());
                turn(&mut qd, heading.to_radians());
                (q, qd)
            }
        };
        let w = self.initial.swing_rate;
        if w != 0.0 {
            for i in 1..=n {
                let (ex, ey) = (q[3 * i], q[3 * i + 1]);
                qd[3 * i] -= w * ey;
                qd[3 * i + 1] += w * ex;
            }
        }
        if let Some((p, v)) = self.prescribed_start()? {
            q[..3].copy_from_slice(&p);
            qd[..3].copy_from_slice(&v);
        }
        Ok((q, qd))
    }

    /// The static equilibrium of an anchored 3D line that leaves its
    /// vertical plane ([`Scenario::static_leaves_plane`]), solved in space
    /// ([`statics3::from_plane`]) from the planar one in still water, which
    /// that solve takes into the current and the slope across the plane.
    /// (From still water: the planar solve's continuation in the current
    /// creeps near slack, a line 150 m out in 1 m/s at 45° taking 132 k
    /// iterations for no answer, where the one in space, on a softened bed,
    /// goes.) The anchor is [`Scenario::anchor_3d`]'s, the platform held at
    /// its start or, heaving, solved for.
    pub fn equilibrium_3d(&self) -> Result<Equilibrium3, StaticsError> {
        let [x, z] = self.anchor().ok_or(StaticsError::NoAnchor)?;
        let anchor = self.anchor_3d().ok_or(StaticsError::NoAnchor)?;
        let (sn, cs) = self.static_plane_heading().to_radians().sin_cos();
        let hang_off = self.prescribed_start()?.map(|(p, _)| p);
        statics3::from_plane(
            &self.planar_params()?,
            self.initial.y,
            &self.params()?,
            [cs, sn],
            hang_off,
            ([x, z], anchor),
        )
    }

    /// The planar [`Scenario::hold_the_anchor`]: the state mapped into the
    /// `x–z` plane, held there, and each link's correction read back as
    /// `δθ̇_i = δė_i · (cos θ_i, 0, sin θ_i)` (the anchor's velocity lies in
    /// the plane, so the correction does too). A link left alone keeps its
    /// rate to the bit.
    pub(crate) fn hold_the_planar_anchor(&self, q: &[f64], qd: &mut [f64]) {
        let (q3, before) = from_planar(q, qd);
        let mut after = before.clone();
        self.hold_the_anchor(&q3, &mut after);
        for i in 1..q.len() {
            let (s, c) = q[i].sin_cos();
            let d = |k: usize| after[3 * i + k] - before[3 * i + k];
            qd[i] += d(0) * c + d(2) * s;
        }
    }

    /// The velocity a start `(q, q̇)` in the 3D layout gives the end node,
    /// `Ṗ_0 + Σ l ė_i`, and the scale it is measured against,
    /// `|Ṗ_0| + Σ l |ė_i|`.
    pub(crate) fn end_velocity(&self, q: &[f64], qd: &[f64]) -> ([f64; 3], f64) {
        let n = (q.len() / 3) - 1;
        let l = self.cable.length / n as f64;
        let norm = |v: &[f64]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let mut v = [qd[0], qd[1], qd[2]];
        let mut scale = norm(&qd[..3]);
        for i in 1..=n {
            for k in 0..3 {
                v[k] += l * qd[3 * i + k];
            }
            scale += l * norm(&qd[3 * i..3 * i + 3]);
        }
        (v, scale)
    }

    /// A fixed end's anchor at rest whatever rates the start is given (the
    /// hang-off's `Ṗ_0`, `initial.y_rate`, `angle_rate`, `swing_rate`): the
    /// links' rates corrected by the smallest change (in `Σ |δė_i|²`) that
    /// gives the end node no velocity: `δė_i = l_i (1 − e_i e_iᵀ) w` with
    /// `Σ l_i² (1 − e_i e_iᵀ) w = −Ṗ_0 − Σ l_i ė_i` of the rates already
    /// given. Without it the 8e8 kg anchor would keep that velocity. A line
    /// straight along one direction cannot take motion along itself: then
    /// nothing is changed, and `cable check` refuses the start
    /// (`Scenario::check_anchor_at_rest`). A start at rest is left as it is.
    ///
    /// With a seabed, the links lying on it (both nodes within
    /// [`ON_THE_BED`] of it) take no share, if the others can hold the
    /// anchor alone: shared over all links, the grounded part would pivot
    /// about the anchor and its nodes start into the bed at up to the
    /// hang-off's speed (0.92 m/s in `mooring-seabed-3d`), where the
    /// contact's damping `c_b δ̇` switches on at once, a jump of the
    /// right-hand side that an implicit method can only step across with
    /// steps of 1e-14 s.
    pub(crate) fn hold_the_anchor(&self, q: &[f64], qd: &mut [f64]) {
        if qd.iter().all(|&v| v == 0.0) {
            return;
        }
        let n = (q.len() / 3) - 1;
        let l = self.cable.length / n as f64;
        let bed = self.seabed.as_ref().map(|b| b.seabed(None));
        let mut node = [q[0], q[1], q[2]];
        let on_bed = |p: [f64; 3]| bed.is_some_and(|b| b.penetration(p) >= -ON_THE_BED);
        let mut grounded = vec![false; n + 1];
        for i in 1..=n {
            let up = on_bed(node);
            for r in 0..3 {
                node[r] += l * q[3 * i + r];
            }
            grounded[i] = up && on_bed(node);
        }
        if !Self::hold_with(q, qd, l, &grounded) {
            Self::hold_with(q, qd, l, &vec![false; n + 1]);
        }
    }

    /// [`Scenario::hold_the_anchor`] with the links not `kept` only; whether
    /// they could (else nothing is changed).
    fn hold_with(q: &[f64], qd: &mut [f64], l: f64, kept: &[bool]) -> bool {
        let n = (q.len() / 3) - 1;
        let mut a = [[0.0; 3]; 3];
        let mut v = [qd[0], qd[1], qd[2]];
        for i in 1..=n {
            let e = [q[3 * i], q[3 * i + 1], q[3 * i + 2]];
            for r in 0..3 {
                v[r] += l * qd[3 * i + r];
                if kept[i] {
                    continue;
                }
                for c in 0..3 {
                    a[r][c] += l * l * (f64::from(u8::from(r == c)) - e[r] * e[c]);
                }
            }
        }
        let det3 = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let det = det3(&a);
        let scale = a[0][0] + a[1][1] + a[2][2];
        if det.abs() <= 1e-9 * scale * scale * scale {
            return false;
        }
        // w = A⁻¹ (−v) by Cramer's rule.
        let solve = |k: usize| {
            let mut m = a;
            for r in 0..3 {
                m[r][k] = -v[r];
            }
            det3(&m) / det
        };
        let w = [solve(0), solve(1), solve(2)];
        for i in (1..=n).filter(|&i| !kept[i]) {
            let e = [q[3 * i], q[3 * i + 1], q[3 * i + 2]];
            let ew = e[0] * w[0] + e[1] * w[1] + e[2] * w[2];
            for r in 0..3 {
                qd[3 * i + r] += l * (w[r] - ew * e[r]);
            }
        }
        true
    }

    /// Where a fixed end is held, `[x, y, z]` (m, world frame, `z` up): the
    /// end of the initial shape. For `shape = "static"`, `initial.anchor` in
    /// the plane of [`Scenario::shape_heading`], moved with the hang-off
    /// where a prescribed motion starts away from `y = initial.y`. `None`
    /// for a free end, or when the initial state cannot be built.
    pub fn anchor_3d(&self) -> Option<[f64; 3]> {
        if self.end_kind() != End::Fixed {
            return None;
        }
        if self.initial.shape == Shape::Static {
            let [x, z] = self.initial.anchor?;
            let mut a = [x, 0.0, z];
            turn(&mut a, self.shape_heading().to_radians());
            if let Some((p, _)) = self.prescribed_start().ok()? {
                a = [a[0] + p[0], a[1] + p[1], a[2] + p[2] + self.initial.y];
            }
            return Some(a);
        }
        let (q, _) = self.initial_state_3d().ok()?;
        let l = self.cable.length / self.cable.links as f64;
        let mut end = [q[0], q[1], q[2]];
        for e in q[3..].chunks_exact(3) {
            for k in 0..3 {
                end[k] += l * e[k];
            }
        }
        Some(end)
    }
}

#[cfg(test)]
#[path = "build3d_tests.rs"]
mod tests;
