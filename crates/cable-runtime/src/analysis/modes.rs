//! Natural frequencies and mode shapes: Eq. 9 linearised about a static
//! equilibrium.
//!
//! About an equilibrium `q*` at rest, `F` and the drag are of second order in
//! `q̇` and drop out, and small motions obey `I(q*) δq̈ + C δq̇ + K_lin δq = 0`
//! with `K_lin = K + ∂G/∂q` (diagonal for `G`). For an end held at an anchor
//! the motions are those with `J δq = 0` (the end node stays put) and
//! `K_lin` gains the constraint's curvature, `−Σ λ_k ∂²c_k/∂q²`; the
//! problem is projected on an orthonormal basis `Z` of those motions. The
//! terminal mass does not move then, so its (heavy) inertia plays no part.
//! A held platform removes `y`. On a seabed `K_lin` gains the bed's
//! stiffness, `−∂Q_bed/∂q`: the springs under the grounded nodes and the
//! geometric stiffness of its push (undamped modes: its damping and the
//! friction, which vanish at rest, are left out).
//!
//! The undamped modes solve the symmetric generalised eigenproblem
//! `K_lin v = ω² I v`: with `I = L Lᵀ` (Cholesky), `L⁻¹ K_lin L⁻ᵀ u = ω² u`
//! (symmetric), `v = L⁻ᵀ u`, so that `vᵀ I v = 1`.

use nalgebra::DMatrix;

use crate::analysis::linear::{DENSE_MEMORY_CAP, dense_bytes, linearisation};
use crate::analysis::statics::Equilibrium;
use crate::model::CableModel;
use crate::model::coefficients::Coefficients;
use crate::model::params::{CableParams, ParamError};
use crate::{DynamicCable, Terminal};

/// `|ω²|` within this fraction of the largest is the eigen solver's
/// rounding of a neutral mode, reported as `ω² = 0`.
pub const NEUTRAL: f64 = 1e-9;

/// One natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// `ω²`, rad²/s²; negative about an unstable equilibrium.
    pub omega2: f64,
    /// `δq = [δy, δθ_1..δθ_n]`, normalised to `δqᵀ I δq = 1` (kg m²); entries
    /// for held coordinates are 0. The sign makes the largest entry positive.
    pub shape: Vec<f64>,
    /// Index into `q` of the coordinate with the largest share (0 for `y`,
    /// `i` for `θ_i`).
    pub main_dof: usize,
    /// That coordinate's share of `Σ I_jj δq_j²`, between 0 and 1.
    pub share: f64,
}

impl Mode {
    /// `ω`, rad/s (NaN for an unstable mode).
    pub fn omega(&self) -> f64 {
        self.omega2.sqrt()
    }

    /// `2π/ω`, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega()
    }

    /// `ω/2π`, Hz.
    pub fn frequency(&self) -> f64 {
        self.omega() / std::f64::consts::TAU
    }

    /// The name of [`Mode::main_dof`]: `y` or `θ_i`.
    pub fn main_dof_name(&self) -> String {
        dof_name(self.main_dof)
    }

    /// Node displacements `δP_0..δP_n` in the user frame (`z` up), m, about
    /// the equilibrium `q` of `params`.
    pub fn node_shape(&self, params: &CableParams, q: &[f64]) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(params.n() + 1);
        let (mut dx, mut dd) = (0.0, self.shape[0]);
        out.push([dx, -dd]);
        for (i, link) in params.links.iter().enumerate() {
            let (s, c) = q[i + 1].sin_cos();
            dx += link.length * c * self.shape[i + 1];
            dd -= link.length * s * self.shape[i + 1];
            out.push([dx, -dd]);
        }
        out
    }
}

/// `y` for 0, `θ_i` for `i`.
pub fn dof_name(i: usize) -> String {
    if i == 0 {
        "y".to_string()
    } else {
        format!("θ_{i}")
    }
}

/// Why the modes could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModesError {
    /// The inertia matrix is not positive definite on the moving coordinates.
    #[error("the inertia matrix is not positive definite at the equilibrium")]
    Inertia,
    /// The parameters are invalid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The dense eigenproblem would take more memory than
    /// [`DENSE_MEMORY_CAP`]; nothing was allocated.
    #[error(
        "the modes' dense eigenproblem would need {needed} bytes, more than the cap of \
         {cap} bytes (DENSE_MEMORY_CAP)"
    )]
    TooLarge {
        /// Bytes it would need ([`dense_memory`]).
        needed: usize,
        /// [`DENSE_MEMORY_CAP`].
        cap: usize,
    },
}

/// Dense `f64` matrices of order `n + 1` alive at once at the peak of
/// [`natural_modes`], with a margin: the full inertia, the stiffness and the
/// basis of the allowed motions, both projections, the Cholesky factor, the
/// transformed problem and its copies, the eigenvectors and the eigensolver's
/// workspace; measured at 11.1 to 12.1 such matrices (100 to 400 links).
const PEAK_MATRICES: usize = 13;

/// The bytes [`natural_modes`] needs for its dense matrices with `links`
/// links, an upper bound; it refuses with [`ModesError::TooLarge`] above
/// [`DENSE_MEMORY_CAP`].
pub fn dense_memory(links: usize) -> usize {
    dense_bytes(links.saturating_add(1), PEAK_MATRICES)
}

/// Every natural mode about `eq`, an equilibrium of `params` from
/// [`crate::analysis::statics::solve`], in ascending order of `ω²`. O(n³).
pub fn natural_modes(params: &CableParams, eq: &Equilibrium) -> Result<Vec<Mode>, ModesError> {
    let needed = dense_memory(params.n());
    if needed > DENSE_MEMORY_CAP {
        return Err(ModesError::TooLarge {
            needed,
            cap: DENSE_MEMORY_CAP,
        });
    }
    let mut lin = linearisation(
        &Coefficients::new(params),
        1.0,
        &eq.q,
        eq.platform_free,
        eq.reaction,
    );
    lin.add_seabed(params, &eq.q);
    // A held end node does not move: its terminal mass carries no inertia here.
    let mut inertial = params.clone();
    if eq.reaction.is_some() {
        inertial.terminal = Terminal::default();
    }
    let model = DynamicCable::new(&inertial)?;
    let d = model.dof();
    let (full, m_r) = lin.reduced_mass(&model, &eq.q);
    let dofs = &lin.dofs;
    let k_r = lin.reduced_stiffness();
    modes_of(&full, d, dofs, m_r, &k_r, lin.basis.as_ref())
}

/// The undamped modes of `K v = ω² M v` on the allowed motions (`basis`, or
/// all of `dofs`), as [`Mode`]s over the `d` coordinates whose inertia's
/// diagonal is `full`'s. Shared by the in-plane and out-of-plane problems.
pub(crate) fn modes_of(
    full: &[f64],
    d: usize,
    dofs: &[usize],
    m_r: DMatrix<f64>,
    k_r: &DMatrix<f64>,
    basis: Option<&DMatrix<f64>>,
) -> Result<Vec<Mode>, ModesError> {
    let size = k_r.nrows();
    if size == 0 {
        return Ok(Vec::new());
    }
    let chol = m_r.clone().cholesky().ok_or(ModesError::Inertia)?;
    let l = chol.l();
    // A = L⁻¹ K L⁻ᵀ.
    let x = l.solve_lower_triangular(k_r).ok_or(ModesError::Inertia)?;
    let a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or(ModesError::Inertia)?;
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..size).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lt = l.transpose();
    // A neutral mode (a line laid on a frictionless flat bed, turned about
    // the vertical: ω² = −2e-12 rad²/s² against a largest of ~1e4) comes out
    // at the rounding of the largest, of either sign: it is 0, not a
    // buckling. The threshold is `out_of_plane_instability`'s.
    let largest = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut modes = Vec::with_capacity(size);
    for &i in &order {
        let u = eig.eigenvectors.column(i).into_owned();
        let mut v = lt.solve_upper_triangular(&u).ok_or(ModesError::Inertia)?;
        if let Some(z) = basis {
            v = z * v;
        }
        let mut shape = vec![0.0; d];
        for (k, &dof) in dofs.iter().enumerate() {
            shape[dof] = v[k];
        }
        let big = shape
            .iter()
            .copied()
            .fold(0.0f64, |m, s| if s.abs() > m.abs() { s } else { m });
        if big < 0.0 {
            shape.iter_mut().for_each(|s| *s = -*s);
        }
        let weights: Vec<f64> = (0..d)
            .map(|j| full[j * d + j] * shape[j] * shape[j])
            .collect();
        let total: f64 = weights.iter().sum();
        let (main_dof, &top) = weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one coordinate");
        let omega2 = eig.eigenvalues[i];
        modes.push(Mode {
            omega2: if omega2.abs() <= NEUTRAL * largest {
                0.0
            } else {
                omega2
            },
            shape,
            main_dof,
            share: if total > 0.0 { top / total } else { 0.0 },
        });
    }
    Ok(modes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::End;
    use crate::analysis::statics::solve;
    use crate::model::params::MAX_LINKS;

    #[test]
    fn the_memory_estimate_grows_as_the_square_of_the_links() {
        assert_eq!(dense_memory(99), 100 * 100 * 8 * PEAK_MATRICES);
        assert_eq!(dense_memory(usize::MAX), usize::MAX);
        assert!(dense_memory(80) < DENSE_MEMORY_CAP);
        assert!(dense_memory(MAX_LINKS) > DENSE_MEMORY_CAP);
    }

    #[test]
    fn modes_over_the_memory_cap_are_refused_before_they_start() {
        // An equilibrium of a small cable, asked for with the parameters of a
        // large one: refused on the size alone, before `eq` is read.
        let eq = solve(&CableParams::paper(4, End::Free), 0.0, None).unwrap();
        let big = CableParams::paper(MAX_LINKS, End::Free);
        let err = natural_modes(&big, &eq).unwrap_err();
        let needed = dense_memory(MAX_LINKS);
        assert_eq!(
            err,
            ModesError::TooLarge {
                needed,
                cap: DENSE_MEMORY_CAP
            }
        );
        let message = err.to_string();
        assert!(message.contains(&needed.to_string()), "{message}");
        assert!(message.contains(&DENSE_MEMORY_CAP.to_string()), "{message}");
    }

    #[test]
    fn every_mode_is_normalised_to_unit_inertia() {
        let params = CableParams::paper(6, End::Free);
        let eq = solve(&params, 0.0, None).unwrap();
        let modes = natural_modes(&params, &eq).unwrap();
        assert_eq!(modes.len(), 7);
        let model = DynamicCable::new(&params).unwrap();
        let mut mass = vec![0.0; 49];
        model.mass_matrix(&eq.q, &mut mass);
        for mode in &modes {
            let v = &mode.shape;
            let vmv: f64 = (0..7)
                .flat_map(|i| (0..7).map(move |j| (i, j)))
                .map(|(i, j)| v[i] * mass[i * 7 + j] * v[j])
                .sum();
            assert!((vmv - 1.0).abs() < 1e-9, "{vmv}");
        }
        assert!(modes.windows(2).all(|w| w[0].omega2 <= w[1].omega2));
    }
}
