//! Shared helpers for the integration tests: reference data and random states.

use std::path::PathBuf;

/// A state with its exact accelerations, from `data/reference/acc_*.csv`.
#[derive(Debug, Clone)]
pub struct RefState {
    /// `[y, θ_1..θ_n]`.
    pub q: Vec<f64>,
    /// `[ẏ, θ̇_1..θ̇_n]`.
    pub qd: Vec<f64>,
    /// `[ÿ, θ̈_1..θ̈_n]`.
    pub qdd: Vec<f64>,
}

/// Path of a file in `tests/data/`.
pub fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(path)
}

/// Reads `acc_<end>_n<n>.csv`.
pub fn reference_states(end: &str, n: usize) -> Vec<RefState> {
    let path = data(&format!("reference/acc_{end}_n{n}.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let names = |p: &str, y: &str| {
        std::iter::once(y.to_string())
            .chain((1..=n).map(|i| format!("{p}{i}")))
            .collect::<Vec<_>>()
    };
    let (qn, qdn, qddn) = (names("th", "y"), names("thd", "yd"), names("thdd", "ydd"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let get = |cols: &[String]| {
                cols.iter()
                    .map(|c| f[col(c)].parse::<f64>().expect("number"))
                    .collect()
            };
            RefState {
                q: get(&qn),
                qd: get(&qdn),
                qdd: get(&qddn),
            }
        })
        .collect()
}

pub mod oracle;
pub mod oracle3d;

use cable_runtime::{
    CableBuilder, CableModel, CableParams, Current, DragLaw, End, Forcing, Hydro, Link, Motion,
    Platform, Segment, Terminal,
};

/// The paper's steel in `n` equal links of `length` m in all, free end, no
/// terminal mass: the line the seabed tests lay on the bed.
pub fn steel_line(n: usize, length: f64) -> CableParams {
    let mut p = CableParams::paper(n, End::Free);
    let l = length / n as f64;
    for k in &mut p.links {
        let scale = l / k.length;
        k.length = l;
        k.mass *= scale;
        k.wet_mass *= scale;
    }
    p.terminal = Terminal::default();
    p
}

/// A small deterministic generator (SplitMix64): reproducible states without a dependency.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// The reference files' distribution: θ in [−π, π], rates and ẏ in [−1, 1], y in [−2, 2].
    pub fn state(&mut self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let pi = std::f64::consts::PI;
        let mut q = vec![self.range(-2.0, 2.0)];
        q.extend((0..n).map(|_| self.range(-pi, pi)));
        let qd = (0..=n).map(|_| self.range(-1.0, 1.0)).collect();
        (q, qd)
    }
}

/// A cable of `n` links with random, unequal lengths, masses, wet masses, joints
/// and drag, so that no misprint can hide behind equal links.
pub fn random_params(n: usize, end: End, rng: &mut Rng) -> CableParams {
    let links = (0..n)
        .map(|_| {
            let mass = rng.range(1.0, 40.0);
            Link {
                length: rng.range(0.5, 8.0),
                mass,
                wet_mass: mass * rng.range(-0.5, 0.95),
                stiffness: rng.range(0.0, 200.0),
                damping: rng.range(0.0, 5.0),
                drag: rng.range(0.0, 300.0),
                added_mass: 0.0,
                diameter: 0.02,
            }
        })
        .collect();
    let terminal = match end {
        End::Free => {
            let mass = rng.range(0.0, 100.0);
            Terminal {
                mass,
                wet_mass: mass * rng.range(-0.2, 0.9),
                ..Terminal::default()
            }
        }
        End::Fixed => Terminal {
            mass: cable_runtime::model::params::ANCHOR_MASS,
            ..Terminal::default()
        },
    };
    CableParams {
        end,
        links,
        platform: Platform {
            mass: rng.range(1000.0, 8000.0),
            stiffness: rng.range(100.0, 2000.0),
            damping: rng.range(0.0, 500.0),
            forcing: Forcing::None,
            motion: Motion::Heave,
        },
        terminal,
        gravity: 9.81,
        hydro: Hydro::default(),
        seabed: None,
    }
}

/// [`random_params`] with ocean physics on top: random added mass on every
/// link (up to twice its own mass) and on a free terminal body, diameters,
/// Morison drag coefficients, a terminal drag area and a sheared current.
pub fn random_ocean_params(n: usize, end: End, rng: &mut Rng) -> CableParams {
    let mut p = random_params(n, end, rng);
    for link in &mut p.links {
        link.added_mass = link.mass * rng.range(0.0, 2.0);
        link.diameter = rng.range(0.005, 0.3);
    }
    if end == End::Free {
        p.terminal.added_mass = p.terminal.mass * rng.range(0.0, 1.0);
        p.terminal.drag_area = rng.range(0.0, 1.0);
    }
    p.hydro = Hydro {
        water_density: rng.range(1000.0, 1030.0),
        drag: DragLaw::Morison {
            normal: rng.range(0.5, 2.0),
            tangential: rng.range(0.0, 0.05),
        },
        current: Current {
            surface: rng.range(-2.0, 2.0),
            shear: rng.range(-0.01, 0.01),
            ..Current::default()
        },
    };
    p
}

/// Largest absolute difference relative to the largest `|want|` (or 1 if all zero).
pub fn rel_diff(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if scale == 0.0 { diff } else { diff / scale }
}

/// The (X, D) components of a user-frame force (`z` up → `D` down).
pub fn xd([x, z]: [f64; 2]) -> [f64; 2] {
    [x, -z]
}

/// The platform's own equation: `M ÿ + c_m ẏ + k_m y − T_0 = −(f_1,D + g W)`,
/// the cable's pull less its constant static part (`y` is measured from
/// equilibrium), with the joint forces `t` of the tension recursion. Returns
/// the residual relative to the largest term.
pub fn platform_residual(
    p: &CableParams,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    t: &cable_runtime::physics::tension::Tensions,
) -> f64 {
    let pl = &p.platform;
    let wet: f64 = p.links.iter().map(|l| l.wet_mass).sum::<f64>() + p.terminal.wet_mass;
    let pull = xd(t.joints[0])[1] + p.gravity * wet;
    let terms = [
        pl.mass * qdd[0],
        pl.damping * qd[0],
        pl.stiffness * q[0],
        pull,
    ];
    let scale = terms.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (terms[0] + terms[1] + terms[2] + pull).abs() / scale
}

/// One 10 m link (radius 25 mm, 2 500 kg/m³, no joint spring) in a uniform
/// current `u`, Morison drag `C_dn = 1.2` and `C_dt = c_dt`, added-mass
/// coefficient `c_a`, below the paper's platform moving as `motion`; and the
/// angle where it comes to rest, where the normal drag's moment balances the
/// wet weight's, `½ρC_dn d l (U cos θ)²·l/2 = α^w g l sin θ` (tangential drag
/// acts through the pivot), by bisection, downstream.
pub fn one_link_in_current(u: f64, c_dt: f64, c_a: f64, motion: Motion) -> (CableParams, f64) {
    let (l, r, rho_c, c_dn) = (10.0, 0.025, 2500.0, 1.2);
    let p = CableBuilder::new(End::Free)
        .segment(Segment {
            length: l,
            links: 1,
            radius: r,
            density: rho_c,
            joint_stiffness: 0.0,
            joint_damping: 400.0,
            drag: 0.0,
            added_mass_coefficient: c_a,
        })
        .platform(Platform {
            mass: 6000.0,
            stiffness: 1200.0,
            damping: 237.6,
            forcing: Forcing::None,
            motion,
        })
        .terminal(Terminal::default())
        .drag(DragLaw::Morison {
            normal: c_dn,
            tangential: c_dt,
        })
        .current(Current {
            surface: u,
            shear: 0.0,
            ..Current::default()
        })
        .build()
        .unwrap();
    let (d, alpha_w) = (2.0 * r, p.links[0].wet_mass / 2.0);
    let rho_w = p.hydro.water_density;
    let moment = |t: f64| {
        0.5 * rho_w * c_dn * d * l * (u * t.cos()).powi(2) * l / 2.0
            - alpha_w * p.gravity * l * t.sin()
    };
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if moment(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let want = 0.5 * (lo + hi) * u.signum();
    (p, want)
}

/// Subtracts the joints' couples `K q + C q̇` from `couple`.
pub fn subtract_joint_couples<M: CableModel + ?Sized>(
    model: &M,
    q: &[f64],
    qd: &[f64],
    couple: &mut [f64],
) {
    let d = model.dof();
    let mut mat = vec![0.0; d * d];
    model.stiffness(&mut mat);
    for i in 0..d {
        couple[i] -= (0..d).map(|j| mat[i * d + j] * q[j]).sum::<f64>();
    }
    model.damping(&mut mat);
    for i in 0..d {
        couple[i] -= (0..d).map(|j| mat[i * d + j] * qd[j]).sum::<f64>();
    }
}
