//! The parameter-derived coefficients of Eq. 9, computed once per model.
//!
//! Both the generated models and [`crate::DynamicCable`] read these, so each
//! named sum of docs/model.md (`μ_k`, `α_k`, `α^w_k`) is written exactly once.

use crate::model::params::CableParams;

/// Named sums and products of docs/model.md, 0-based: index `i` is link `i + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients {
    /// `n`.
    pub n: usize,
    /// `μ_k = m_c + Σ_{j>k} m_j`.
    pub mu: Vec<f64>,
    /// `α_k = m_k/2 + μ_k`.
    pub alpha: Vec<f64>,
    /// `α^w_k`, with wet masses.
    pub alpha_wet: Vec<f64>,
    /// `I_00 = M + m_c + Σ m_k`.
    pub i00: f64,
    /// `α_i l_i` (in `I_0i` and `F_0`).
    pub alpha_l: Vec<f64>,
    /// `(m_i/3 + μ_i) l_i²` (`I_ii`).
    pub diag: Vec<f64>,
    /// `α^w_i g l_i` (`G_i`).
    pub gravity_l: Vec<f64>,
    /// `γ_i l_i²/4` (paper drag, Eq. 10).
    pub drag: Vec<f64>,
    /// `l_i`.
    pub l: Vec<f64>,
    /// `m_i`.
    pub m: Vec<f64>,
    /// `k_i`.
    pub spring: Vec<f64>,
    /// `c_i`.
    pub damper: Vec<f64>,
    /// `m_i l_i / 2`: first moment of link `i` about its upper node (recursion).
    pub m_l_half: Vec<f64>,
    /// `(m_i + m^a_i) l_i / 2`: the same for motion normal to the link, which
    /// carries the added mass too.
    pub inertia_l_half: Vec<f64>,
    /// `(m_i + m^a_i) l_i² / 3`: inertia of link `i` about its upper node,
    /// added mass included (recursion).
    pub m_l2_third: Vec<f64>,
    /// Added mass `m^a_i`.
    pub added: Vec<f64>,
    /// `A_k = Σ_{i>k} m^a_i` for `k = 0..n` (`n + 1` entries).
    pub added_below: Vec<f64>,
    /// `M`.
    pub platform_mass: f64,
    /// `k_m`.
    pub k_m: f64,
    /// `c_m`.
    pub c_m: f64,
    /// `m_c + m^a_c`: the terminal body's inertia, added mass included
    /// (isotropic, so it acts as more mass everywhere but in gravity).
    pub m_c: f64,
    /// `g`.
    pub g: f64,
}

impl Coefficients {
    /// Evaluates every coefficient from validated parameters.
    pub fn new(p: &CableParams) -> Self {
        let n = p.n();
        let m: Vec<f64> = p.links.iter().map(|l| l.mass).collect();
        let w: Vec<f64> = p.links.iter().map(|l| l.wet_mass).collect();
        let l: Vec<f64> = p.links.iter().map(|l| l.length).collect();
        let mut mu = vec![0.0; n];
        let mut mu_wet = vec![0.0; n];
        let m_c = p.terminal.mass + p.terminal.added_mass;
        let (mut below, mut below_wet) = (m_c, p.terminal.wet_mass);
        for k in (0..n).rev() {
            mu[k] = below;
            mu_wet[k] = below_wet;
            below += m[k];
            below_wet += w[k];
        }
        let alpha: Vec<f64> = (0..n).map(|k| m[k] / 2.0 + mu[k]).collect();
        let alpha_wet: Vec<f64> = (0..n).map(|k| w[k] / 2.0 + mu_wet[k]).collect();
        let added: Vec<f64> = p.links.iter().map(|l| l.added_mass).collect();
        let mut added_below = vec![0.0; n + 1];
        for k in (0..n).rev() {
            added_below[k] = added_below[k + 1] + added[k];
        }
        Coefficients {
            n,
            i00: p.platform.mass + below,
            alpha_l: (0..n).map(|i| alpha[i] * l[i]).collect(),
            diag: (0..n).map(|i| (m[i] / 3.0 + mu[i]) * l[i] * l[i]).collect(),
            gravity_l: (0..n).map(|i| alpha_wet[i] * p.gravity * l[i]).collect(),
            drag: p
                .links
                .iter()
                .map(|k| k.drag * k.length * k.length / 4.0)
                .collect(),
            spring: p.links.iter().map(|l| l.stiffness).collect(),
            damper: p.links.iter().map(|l| l.damping).collect(),
            m_l_half: (0..n).map(|i| m[i] * l[i] / 2.0).collect(),
            inertia_l_half: (0..n).map(|i| (m[i] + added[i]) * l[i] / 2.0).collect(),
            m_l2_third: (0..n)
                .map(|i| (m[i] + added[i]) * l[i] * l[i] / 3.0)
                .collect(),
            added,
            added_below,
            platform_mass: p.platform.mass,
            k_m: p.platform.stiffness,
            c_m: p.platform.damping,
            m_c,
            g: p.gravity,
            mu,
            alpha,
            alpha_wet,
            l,
            m,
        }
    }

    /// `α_max(i,j) l_i l_j` (`I_ij` and `F_i`), 0-based, from `α` and `l`: no
    /// `n × n` table is kept (8 n² bytes, 200 MB at 5000 links). The product
    /// is formed as it always was, `(α_max(i,j) l_i) l_j`.
    #[inline]
    pub fn alpha_ll(&self, i: usize, j: usize) -> f64 {
        self.alpha[i.max(j)] * self.l[i] * self.l[j]
    }
}

/// The same coefficients in fixed-size arrays, for a model generated for `N`
/// links: constant indices into arrays need no bounds checks at run time.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedCoefficients<const N: usize> {
    /// `I_00`.
    pub i00: f64,
    /// `α_i`.
    pub alpha: [f64; N],
    /// `α_i l_i`.
    pub alpha_l: [f64; N],
    /// `(m_i/3 + μ_i) l_i²`.
    pub diag: [f64; N],
    /// `α_max(i,j) l_i l_j` ([`Coefficients::alpha_ll`]), boxed: at large `N`
    /// it would not fit a thread's stack. A generated model reads its entries
    /// at constant indices; `N` is one of the few sizes compiled in, so the
    /// table stays small (51 kB at 80 links).
    pub alpha_ll: Box<[[f64; N]; N]>,
    /// `α^w_i g l_i`.
    pub gravity_l: [f64; N],
    /// `γ_i l_i²/4`.
    pub drag: [f64; N],
    /// `l_i`.
    pub l: [f64; N],
    /// `k_i`.
    pub spring: [f64; N],
    /// `c_i`.
    pub damper: [f64; N],
    /// `m_i l_i / 2`.
    pub m_l_half: [f64; N],
    /// `(m_i + m^a_i) l_i / 2`.
    pub inertia_l_half: [f64; N],
    /// `(m_i + m^a_i) l_i² / 3`.
    pub m_l2_third: [f64; N],
    /// `m^a_i`.
    pub added: [f64; N],
    /// `B_k = Σ_{i≥k} m^a_i` (index `k − 1`).
    pub added_from: [f64; N],
    /// `(A_k/2 + m^a_k/3) l_k²`, `A_k = Σ_{i>k} m^a_i`: constant part of `I_kk`'s added mass.
    pub added_diag: [f64; N],
    /// `I_00 + B_1/2`: constant part of `I_00` with added mass.
    pub added_i00: f64,
    /// `m_i`.
    pub m: [f64; N],
    /// `M`.
    pub platform_mass: f64,
    /// `k_m`.
    pub k_m: f64,
    /// `c_m`.
    pub c_m: f64,
    /// `m_c + m^a_c`.
    pub m_c: f64,
}

fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    let mut a = [0.0; N];
    a.copy_from_slice(v);
    a
}

impl<const N: usize> FixedCoefficients<N> {
    /// Copies `c` into arrays; `c.n` must be `N`.
    pub fn new(c: &Coefficients) -> Self {
        assert_eq!(c.n, N, "coefficients for {} links, model for {N}", c.n);
        let rows: Vec<[f64; N]> = (0..N)
            .map(|i| std::array::from_fn(|j| c.alpha_ll(i, j)))
            .collect();
        let alpha_ll: Box<[[f64; N]; N]> = rows
            .into_boxed_slice()
            .try_into()
            .expect("N rows of N coefficients");
        FixedCoefficients {
            i00: c.i00,
            alpha: array(&c.alpha),
            alpha_l: array(&c.alpha_l),
            diag: array(&c.diag),
            alpha_ll,
            gravity_l: array(&c.gravity_l),
            drag: array(&c.drag),
            l: array(&c.l),
            spring: array(&c.spring),
            damper: array(&c.damper),
            m_l_half: array(&c.m_l_half),
            inertia_l_half: array(&c.inertia_l_half),
            m_l2_third: array(&c.m_l2_third),
            added: array(&c.added),
            added_from: array(&c.added_below[..N]),
            added_diag: std::array::from_fn(|k| {
                (c.added_below[k + 1] / 2.0 + c.added[k] / 3.0) * c.l[k] * c.l[k]
            }),
            added_i00: c.i00 + c.added_below[0] / 2.0,
            m: array(&c.m),
            platform_mass: c.platform_mass,
            k_m: c.k_m,
            c_m: c.c_m,
            m_c: c.m_c,
        }
    }
}

/// What a generated model's `new` calls: validates `params`, checks they are for
/// `N` links, the model's end kind, for a model generated without `ocean` the
/// paper's literal physics and without `seabed` no seabed; then lays the
/// coefficients out in arrays.
pub fn for_compiled<const N: usize>(
    params: &CableParams,
    end: crate::End,
    ocean: bool,
    seabed: bool,
) -> Result<FixedCoefficients<N>, crate::ParamError> {
    params.validate_planar()?;
    if !seabed && params.seabed.is_some() {
        return Err(crate::ParamError::SeabedUnsupported);
    }
    if let (false, Some(feature)) = (ocean, params.needs_ocean()) {
        return Err(crate::ParamError::Unsupported { feature });
    }
    if params.n() != N {
        return Err(crate::ParamError::LinkCount {
            expected: N,
            found: params.n(),
        });
    }
    if params.end != end {
        return Err(crate::ParamError::EndMismatch {
            expected: end,
            found: params.end,
        });
    }
    Ok(FixedCoefficients::new(&Coefficients::new(params)))
}
