//! The spring-free starts (module docs, steps 1 and 3): the flexible
//! equilibrium for a given pull `λ` on the end, the pull that lands the end
//! on the anchor, the hanging cable, and a free end's line laid on the bed.

use super::problem::Problem;
use super::types::{Failure, Options};

impl Problem<'_> {
    /// `v_k = λ + g α^w_k ê_D`, the direction of link `k` on the flexible tension branch.
    fn link_force(&self, lambda: [f64; 2], k: usize) -> [f64; 2] {
        [lambda[0], lambda[1] + self.coef.g * self.coef.alpha_wet[k]]
    }

    /// Minimises `Φ(λ) − λ·a` (module docs): returns `λ` and the iterations.
    pub(super) fn flexible(&self, a: [f64; 2], o: &Options) -> Result<([f64; 2], usize), Failure> {
        let k_m = self.coef.k_m;
        // A heaving platform without stiffness: λ_D = 0, y takes up the depth.
        let vertical_free = self.y_free && k_m == 0.0;
        let platform = self.y_free && k_m > 0.0;
        let length = self.p.length();
        let target = if self.y_free {
            a
        } else {
            [a[0], a[1] - self.y0]
        };
        // Φ, ∇Φ − a and the Hessian at λ.
        let eval = |lam: [f64; 2]| {
            let (mut phi, mut g, mut h) = (0.0, [0.0; 2], [0.0; 3]);
            for (k, &l) in self.coef.l.iter().enumerate() {
                let v = self.link_force(lam, k);
                let r = v[0].hypot(v[1]);
                phi += l * r;
                if r > 0.0 {
                    let e = [v[0] / r, v[1] / r];
                    g[0] += l * e[0];
                    g[1] += l * e[1];
                    h[0] += l * (1.0 - e[0] * e[0]) / r;
                    h[1] -= l * e[0] * e[1] / r;
                    h[2] += l * (1.0 - e[1] * e[1]) / r;
                }
            }
            if platform {
                phi += lam[1] * lam[1] / (2.0 * k_m);
                g[1] += lam[1] / k_m;
                h[2] += 1.0 / k_m;
            }
            phi -= lam[0] * target[0]
                + if vertical_free {
                    0.0
                } else {
                    lam[1] * target[1]
                };
            g[0] -= target[0];
            g[1] = if vertical_free { 0.0 } else { g[1] - target[1] };
            (phi, g, h)
        };
        // Start with a pull toward the anchor of the order of the cable's weight.
        let scale = self.force_scale;
        let dist = target[0].hypot(target[1]).max(f64::MIN_POSITIVE);
        let mut lam = [
            0.5 * scale * target[0] / dist,
            0.5 * scale * target[1] / dist,
        ];
        if vertical_free {
            lam[1] = 0.0;
        }
        let mut best = f64::INFINITY;
        for it in 0..o.max_iterations * 4 {
            let (phi, g, h) = eval(lam);
            let gnorm = g[0].hypot(g[1]) / length;
            best = best.min(gnorm);
            if gnorm <= o.tolerance * 1e-2 {
                return Ok((lam, it));
            }
            // Newton step, regularised where the Hessian is near singular.
            let trace = (h[0] + h[2]).max(f64::MIN_POSITIVE);
            let mut step = [0.0; 2];
            let mut shift = 0.0;
            for _ in 0..60 {
                let (a11, a12, a22) = (h[0] + shift, h[1], h[2] + shift);
                if vertical_free {
                    if a11 > 1e-14 * trace {
                        step = [-g[0] / a11, 0.0];
                        break;
                    }
                } else {
                    let det = a11 * a22 - a12 * a12;
                    if det > 1e-14 * trace * trace {
                        step = [
                            -(a22 * g[0] - a12 * g[1]) / det,
                            -(a11 * g[1] - a12 * g[0]) / det,
                        ];
                        break;
                    }
                }
                shift = if shift == 0.0 {
                    1e-8 * trace
                } else {
                    shift * 10.0
                };
            }
            let slope = step[0] * g[0] + step[1] * g[1];
            let mut alpha = 1.0;
            let mut moved = false;
            while alpha > 1e-12 {
                let trial = [lam[0] + alpha * step[0], lam[1] + alpha * step[1]];
                let (phi_t, _, _) = eval(trial);
                if phi_t <= phi + 1e-4 * alpha * slope || (phi_t - phi).abs() <= 1e-15 * phi.abs() {
                    lam = trial;
                    moved = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !(moved && lam[0].is_finite() && lam[1].is_finite()) {
                return Err(Failure::new(best, it + 1, "in the spring-free start"));
            }
        }
        Err(Failure::new(
            best,
            o.max_iterations * 4,
            "in the spring-free start",
        ))
    }

    /// A pull on the end that keeps every link of the spring-free line taut:
    /// toward the anchor, twice the cable's weight, never near the vertical
    /// (where the links would all line up).
    pub(super) fn taut_pull(&self, target: [f64; 2]) -> [f64; 2] {
        let rel = if self.y_free {
            target
        } else {
            [target[0], target[1] - self.y0]
        };
        let dist = rel[0].hypot(rel[1]).max(f64::MIN_POSITIVE);
        let mut dir = [rel[0] / dist, rel[1] / dist];
        if dir[0].abs() < 0.5 {
            let side = if dir[0] < 0.0 { -1.0 } else { 1.0 };
            let down = if dir[1] < 0.0 { -1.0 } else { 1.0 };
            dir = [0.5 * side, 0.75f64.sqrt() * down];
        }
        let pull = 2.0 * self.force_scale;
        let mut lambda = [pull * dir[0], pull * dir[1]];
        if self.y_free && self.coef.k_m == 0.0 {
            lambda[1] = 0.0;
        }
        lambda
    }

    /// The flexible equilibrium's `q` for the multiplier `λ`.
    pub(super) fn flexible_shape(&self, lambda: [f64; 2], a: [f64; 2]) -> Vec<f64> {
        let n = self.n();
        let mut q = vec![0.0; n + 1];
        let mut depth = 0.0;
        for k in 0..n {
            let v = self.link_force(lambda, k);
            q[k + 1] = v[0].atan2(v[1]);
            depth += self.coef.l[k] * q[k + 1].cos();
        }
        q[0] = match (self.y_free, self.coef.k_m > 0.0) {
            (false, _) => self.y0,
            (true, true) => lambda[1] / self.coef.k_m,
            (true, false) => a[1] - depth,
        };
        q
    }

    /// A free end whose hanging cable would reach the seabed: the cable
    /// hangs straight down to the bed, one link bends to land on it, and the
    /// rest lies along it downhill (toward `+x` on a flat bed: its mirror
    /// image is as good an answer), with a heaving platform raised by the
    /// weight the bed takes. Hanging straight through the bed instead, the
    /// bed's push would stand a column on its end: it balances, but buckles.
    /// `None` without a seabed, for an anchored end, with a link that floats,
    /// or for a cable that hangs clear of the bed.
    pub(super) fn grounded(&self) -> Option<Vec<f64>> {
        let bed = self.p.seabed.as_ref()?;
        if self.anchor.is_some() || self.coef.alpha_wet.iter().any(|&a| a <= 0.0) {
            return None;
        }
        let (n, l) = (self.n(), &self.coef.l);
        let slope = bed.slope[0];
        // Downhill: the bed's elevation −h + s x falls toward −sign(s) x; on
        // a flat bed, downstream in a current there.
        let c = &self.p.hydro.current;
        let at_bed = c.surface + c.shear * bed.depth;
        let dir = if slope > 0.0 || (slope == 0.0 && self.hydro.is_some() && at_bed < 0.0) {
            -1.0
        } else {
            1.0
        };
        let rise = slope * dir;
        let (r, phi) = ((1.0 + rise * rise).sqrt(), rise.atan());
        let along = std::f64::consts::FRAC_PI_2 + phi;
        let g = self.coef.g;
        let shape = |y: f64| -> Option<(Vec<f64>, f64)> {
            // The hang-off's height above the bed below it.
            let mut gap = bed.depth - y;
            let mut q = vec![y];
            let mut k = 0;
            while k < n && l[k] < gap {
                q.push(0.0);
                gap -= l[k];
                k += 1;
            }
            if k == n {
                return None;
            }
            // Link k lands where l (cos θ + s sin θ) = gap, s the rise downhill.
            let landing = phi + (gap.max(0.0) / (l[k] * r)).min(1.0).acos();
            q.push(dir * landing);
            q.extend((k + 1..n).map(|_| dir * along));
            let links = &self.p.links;
            let on_bed = 0.5 * links[k].wet_mass
                + links[k + 1..].iter().map(|link| link.wet_mass).sum::<f64>()
                + self.p.terminal.wet_mass;
            Some((q, g * on_bed))
        };
        let (mut q, mut weight) = shape(if self.y_free { 0.0 } else { self.y0 })?;
        if self.y_free && self.coef.k_m > 0.0 {
            // The platform's spring holds only what hangs: it rises by the
            // rest, which lands fewer links (three passes settle the count).
            for _ in 0..3 {
                (q, weight) = shape(-weight / self.coef.k_m)?;
            }
        }
        Some(q)
    }

    /// An anchored line that lies partly on the bed: the inextensible
    /// catenary with touchdown (docs/model.md, "Statics on the seabed"). The
    /// suspended part leaves the bed tangent to it at the touchdown and
    /// rises to the hang-off; the rest lies straight along the bed to the
    /// anchor, its nodes at the bed's static penetration under their weight;
    /// the anchor pulls along the bed with the touchdown's tension plus the
    /// grounded part's weight down the slope. Returns `q` and `λ`. The start
    /// for lines near slack, where raising a softened bed to its stiffness
    /// loses the stable branch: their grounded part, sunk into the soft bed,
    /// buckles under its push. `None` without a seabed or an anchor, for an
    /// anchor off the bed, a link that floats, a heaving platform without
    /// stiffness, or a line that lies clear of the bed.
    pub(super) fn laid_to_anchor(&self) -> Option<(Vec<f64>, [f64; 2])> {
        let bed = self.p.seabed.as_ref()?;
        let [xa, da] = self.anchor?;
        let links = &self.p.links;
        let shortest = self.coef.l.iter().copied().fold(f64::INFINITY, f64::min);
        let za = -da;
        if self.coef.alpha_wet.iter().any(|&a| a <= 0.0)
            || xa == 0.0
            || (bed.elevation(xa, 0.0) - za).abs() > 0.5 * shortest
            || (self.y_free && self.coef.k_m <= 0.0)
        {
            return None;
        }
        let length = self.p.length();
        let (w, whole) = self.wet_weights();
        // Along the bed from the anchor toward the hang-off, in (x, z).
        let dir = -xa.signum();
        let slope = bed.slope[0];
        let norm = (1.0 + slope * slope).sqrt();
        let u = [dir / norm, slope * dir / norm];
        // The bed's rise per horizontal metre toward the hang-off.
        let m = slope * dir;
        let root = (1.0 + m * m).sqrt();
        // The catenary from the touchdown `T = A + L_g u` with slope `m`
        // there and horizontal tension `H`, `σ` along it from `T`: `(ξ, ζ)`
        // toward the hang-off and up.
        let arc = |a: f64, sigma: f64| {
            let top = m + sigma / a;
            (
                a * (top.asinh() - m.asinh()),
                a * ((1.0 + top * top).sqrt() - root),
            )
        };
        // The misses in x and z at the hang-off `(0, z_f)`.
        let miss = |hh: f64, lg: f64, zf: f64| {
            let (xi, zeta) = arc(hh / w, length - lg);
            [xa + lg * u[0] + dir * xi, za + lg * u[1] + zeta - zf]
        };
        let solve = |zf: f64| -> Option<(f64, f64)> {
            // The flat bed's closed form as the start: `L_s = √(h² + 2hH/w)`.
            let (height, span) = (zf - za, xa.abs());
            if height <= 0.0 {
                return None;
            }
            let reach = |hh: f64| {
                let ls = (height * height + 2.0 * height * hh / w).sqrt();
                (length - ls) + (hh / w) * (w * ls / hh).asinh()
            };
            // Outside the flat bed's range (a sloped bed near slack), Newton's
            // method below starts from the nearer end.
            let (mut lo, mut hi) = (1e-9 * w * length, 1e9 * w * length);
            if reach(lo) > span {
                hi = lo;
            } else if reach(hi) < span {
                lo = hi;
            }
            for _ in 0..200 {
                let mid = (lo * hi).sqrt();
                if reach(mid) < span {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let hh = (lo * hi).sqrt();
            let ls = (height * height + 2.0 * height * hh / w).sqrt();
            // Newton's method on (ln H, L_g) for the slope, by differences.
            let (mut lh, mut lg) = (hh.ln(), length - ls);
            for _ in 0..100 {
                let r = miss(lh.exp(), lg, zf);
                if r[0].hypot(r[1]) <= 1e-12 * length {
                    return (lg > 0.0 && lg < length).then_some((lh.exp(), lg));
                }
                let (eh, el) = (1e-7, 1e-7 * length);
                let rh = miss((lh + eh).exp(), lg, zf);
                let rl = miss(lh.exp(), lg + el, zf);
                let j = [
                    [(rh[0] - r[0]) / eh, (rl[0] - r[0]) / el],
                    [(rh[1] - r[1]) / eh, (rl[1] - r[1]) / el],
                ];
                let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                if !(det.is_finite() && det != 0.0) {
                    return None;
                }
                let dh = (j[1][1] * r[0] - j[0][1] * r[1]) / det;
                let dl = (j[0][0] * r[1] - j[1][0] * r[0]) / det;
                // Damped: at most a tenth of the line, a factor e in H.
                let damp = (0.1 * length / dl.abs()).min(1.0 / dh.abs()).min(1.0);
                lh -= damp * dh;
                lg = (lg - damp * dl).clamp(0.0, length);
            }
            None
        };
        let mut y = if self.y_free { 0.0 } else { self.y0 };
        let mut found = solve(-y);
        if found.is_none() && self.y_free {
            y = self.slack_height()?; // slack here: first risen to the line hanging straight down
            found = solve(-y);
        }
        let (mut hh, mut lg) = found?;
        if self.y_free {
            // The platform's spring holds what hangs: the line's pull at the
            // top less its whole weight, which `y = 0` carries. Three passes
            // settle it; the shape is the one solved at the `y` it keeps.
            for _ in 0..3 {
                let top_pull = hh * m + w * (length - lg);
                y = (top_pull - whole) / self.coef.k_m;
                (hh, lg) = solve(-y)?;
            }
        }
        let (a, ls) = (hh / w, length - lg);
        let (tx, tz) = (xa + lg * u[0], za + lg * u[1]);
        let areas = crate::physics::contact::node_areas(self.p);
        // The nodes at their arc lengths from the hang-off, the grounded
        // ones sunk until the bed carries their weight. Where the catenary
        // bends within a link the chords fall short of it: Newton's method
        // takes up the difference.
        let mut prev = [0.0, -y];
        let mut along = 0.0;
        let mut q = vec![y];
        for (k, link) in links.iter().enumerate() {
            along += link.length;
            let node = if along <= ls {
                let (xi, zeta) = arc(a, ls - along);
                [tx + dir * xi, tz + zeta]
            } else {
                let back = along - ls;
                let share = 0.5 * (link.length + links.get(k + 1).map_or(0.0, |l| l.length));
                let sink = w * share / (bed.stiffness * areas[k]);
                [
                    tx - back * u[0] + sink * slope / norm,
                    tz - back * u[1] - sink / norm,
                ]
            };
            q.push((node[0] - prev[0]).atan2(prev[1] - node[1]));
            prev = node;
        }
        // Along a frictionless bed the tension grows with height as in the
        // water (`dT = w dz`). A grounded part running downhill to the anchor
        // near slack may push on it: the start's reaction is then a push,
        // which the solve revises (joint springs hold a short compressed
        // stretch on the bed, within its buckling load).
        let tension = hh * root + w * (za - tz);
        if !(tension.is_finite() && q.iter().all(|v| v.is_finite())) {
            return None;
        }
        Some((q, [-tension * u[0], tension * u[1]]))
    }

    /// The links' wet weight per metre `w` and the whole wet weight `W`
    /// (with the end body's), N/m and N.
    fn wet_weights(&self) -> (f64, f64) {
        let g = self.p.gravity;
        let wet: f64 = self.p.links.iter().map(|k| k.wet_mass).sum();
        (
            g * wet / self.p.length(),
            g * (wet + self.p.terminal.wet_mass),
        )
    }

    /// The platform's `y` where it holds the line hanging straight down to a
    /// flat bed, `w` per metre of height: its spring carries what hangs less
    /// the whole weight, which `y = 0` carries, `k_m y = w (h − y) − W`;
    /// `y(0)` for a platform held. `None` for a free platform without
    /// stiffness.
    pub(super) fn slack_height(&self) -> Option<f64> {
        let bed = self.p.seabed.as_ref()?;
        if !self.y_free {
            return Some(self.y0);
        }
        if self.coef.k_m <= 0.0 {
            return None;
        }
        let (w, whole) = self.wet_weights();
        let y = (w * bed.depth - whole) / (self.coef.k_m + w);
        y.is_finite().then_some(y)
    }

    /// The hanging cable: each link down, or up where what hangs below it floats.
    pub(super) fn hanging(&self) -> Vec<f64> {
        let mut q = vec![self.y0];
        if self.y_free {
            q[0] = 0.0;
        }
        q.extend(self.coef.alpha_wet.iter().map(
            |&a| {
                if a < 0.0 { std::f64::consts::PI } else { 0.0 }
            },
        ));
        q
    }
}
