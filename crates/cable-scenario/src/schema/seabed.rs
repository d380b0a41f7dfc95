//! `[seabed]`: a plane bed under the cable (docs/model3d.md, "Seabed"), with
//! the runtime's penalty contact and regularised Coulomb friction. Every key
//! but `depth` has the runtime's default ([`Seabed::default`]), and a key at
//! its default is left out when the scenario is written back.

use serde::{Deserialize, Deserializer, Serialize};

use cable_runtime::model::params::Seabed;

/// The seabed, as read from `[seabed]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeabedSpec {
    /// `h`, m: how far the bed lies below the hang-off's equilibrium point
    /// (the origin, `y = 0`), measured vertically there. Required.
    pub depth: f64,
    /// `[g_x, g_y]`: the gradient of the bed's elevation, `∂z/∂x` and
    /// `∂z/∂y` (a plane through `(0, 0, −depth)`; `[0, 0]`, the default, is
    /// flat). In 2D only `g_x` may be non-zero. At most 10 in magnitude
    /// (84°): a plane given by its elevation cannot be a wall.
    #[serde(
        default,
        skip_serializing_if = "is_flat",
        deserialize_with = "gradient"
    )]
    pub slope: [f64; 2],
    /// `k_b`, Pa/m (MoorDyn's `kBot`): the normal pressure per metre of
    /// penetration, on each node's contact area.
    #[serde(default = "stiffness", skip_serializing_if = "is_stiffness")]
    pub stiffness: f64,
    /// `c_b`, Pa s/m (MoorDyn's `cBot`): the normal pressure per m/s of
    /// penetration rate (the bed never pulls).
    #[serde(default = "damping", skip_serializing_if = "is_damping")]
    pub damping: f64,
    /// `μ`: the Coulomb friction coefficient across the line (and along it
    /// unless `friction_axial` is given); 0, the default, for none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub friction: f64,
    /// `μ_axial`: the friction coefficient along the line; `friction` if not
    /// given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_axial: Option<f64>,
    /// `v_ε`, m/s: the sliding speed below which friction grows linearly
    /// with the speed instead of being `μ N` (the regularisation).
    #[serde(
        default = "friction_velocity",
        skip_serializing_if = "is_friction_velocity"
    )]
    pub friction_velocity: f64,
}

impl SeabedSpec {
    /// The runtime's seabed, with the end body's contact area
    /// (`[end] contact_area`, `None` for a node's own).
    pub fn seabed(&self, end_area: Option<f64>) -> Seabed {
        Seabed {
            depth: self.depth,
            slope: self.slope,
            stiffness: self.stiffness,
            damping: self.damping,
            friction: self.friction,
            friction_axial: self.friction_axial.unwrap_or(self.friction),
            friction_velocity: self.friction_velocity,
            end_area,
        }
    }
}

/// `[g_x, g_y]`: an array of exactly two numbers (serde's `[f64; 2]` would
/// drop any more).
fn gradient<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v[..] {
        [gx, gy] => Ok([gx, gy]),
        _ => Err(serde::de::Error::invalid_length(
            v.len(),
            &"exactly two numbers, [∂z/∂x, ∂z/∂y]",
        )),
    }
}

fn is_flat(s: &[f64; 2]) -> bool {
    *s == [0.0, 0.0]
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn stiffness() -> f64 {
    Seabed::default().stiffness
}

fn is_stiffness(v: &f64) -> bool {
    *v == stiffness()
}

fn damping() -> f64 {
    Seabed::default().damping
}

fn is_damping(v: &f64) -> bool {
    *v == damping()
}

fn friction_velocity() -> f64 {
    Seabed::default().friction_velocity
}

fn is_friction_velocity(v: &f64) -> bool {
    *v == friction_velocity()
}
