//! The models compiled into `cable`: the checked-in generated models of the
//! paper's runs, and a few common sizes generated here with `dense = false`
//! (only their O(n) parts unrolled, so each costs rustc about a second).
//! Any other size runs on `DynamicCable`. Parameters that need more than the
//! paper's literal model (added mass, Morison drag, a current) run on the
//! `ocean = true` models or on `DynamicCable`.

use cable_macros::cable_model;
use cable_runtime::generated::{Cable60, Cable80};
use cable_runtime::{CableModel, CableParams, DynamicCable, End, ParamError};

cable_model!(n = 10, dense = false, name = Free10);
cable_model!(n = 20, dense = false, name = Free20);
cable_model!(n = 40, dense = false, name = Free40);
cable_model!(n = 80, dense = false, name = Free80);
cable_model!(n = 100, dense = false, name = Free100);
cable_model!(n = 160, dense = false, name = Free160);
cable_model!(n = 320, dense = false, name = Free320);
cable_model!(n = 20, end = fixed, dense = false, name = Fixed20);
cable_model!(n = 40, end = fixed, dense = false, name = Fixed40);
cable_model!(n = 60, end = fixed, dense = false, name = Fixed60);
cable_model!(n = 100, end = fixed, dense = false, name = Fixed100);
cable_model!(n = 160, end = fixed, dense = false, name = Fixed160);
cable_model!(n = 320, end = fixed, dense = false, name = Fixed320);
cable_model!(n = 50, dense = false, ocean = true, name = OceanFree50);
cable_model!(n = 100, dense = false, ocean = true, name = OceanFree100);

/// The sizes with a compiled-in model, for messages.
pub const COMPILED: &str = "free: 10, 20, 40, 60, 80, 100, 160, 320; fixed: 20, 40, 60, 80, 100, 160, 320; \
     ocean physics, free: 50, 100";

/// Which model ran: `kind` is `generated` or `dynamic`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// `generated` or `dynamic`.
    pub kind: &'static str,
    /// The type's name.
    pub name: &'static str,
}

/// A model ready to run, and which one it is.
pub type Chosen = Result<(Box<dyn CableModel>, ModelInfo), ParamError>;

fn generated<M: CableModel + 'static>(p: &CableParams, name: &'static str) -> Chosen {
    Ok((
        Box::new(M::new(p)?),
        ModelInfo {
            kind: "generated",
            name,
        },
    ))
}

/// The compiled-in generated model for these parameters, if there is one.
pub fn compiled(p: &CableParams) -> Option<Chosen> {
    if p.needs_ocean().is_some() {
        return Some(match (p.n(), p.end) {
            (50, End::Free) => generated::<OceanFree50>(p, "OceanFree50"),
            (100, End::Free) => generated::<OceanFree100>(p, "OceanFree100"),
            _ => return None,
        });
    }
    Some(match (p.n(), p.end) {
        (10, End::Free) => generated::<Free10>(p, "Free10"),
        (20, End::Free) => generated::<Free20>(p, "Free20"),
        (40, End::Free) => generated::<Free40>(p, "Free40"),
        (60, End::Free) => generated::<Cable60>(p, "Cable60"),
        (80, End::Free) => generated::<Free80>(p, "Free80"),
        (100, End::Free) => generated::<Free100>(p, "Free100"),
        (160, End::Free) => generated::<Free160>(p, "Free160"),
        (320, End::Free) => generated::<Free320>(p, "Free320"),
        (20, End::Fixed) => generated::<Fixed20>(p, "Fixed20"),
        (40, End::Fixed) => generated::<Fixed40>(p, "Fixed40"),
        (60, End::Fixed) => generated::<Fixed60>(p, "Fixed60"),
        (80, End::Fixed) => generated::<Cable80>(p, "Cable80"),
        (100, End::Fixed) => generated::<Fixed100>(p, "Fixed100"),
        (160, End::Fixed) => generated::<Fixed160>(p, "Fixed160"),
        (320, End::Fixed) => generated::<Fixed320>(p, "Fixed320"),
        _ => return None,
    })
}

/// The compiled-in model where there is one, else `DynamicCable`.
pub fn best(p: &CableParams) -> Chosen {
    compiled(p).unwrap_or_else(|| {
        Ok((
            Box::new(DynamicCable::new(p)?),
            ModelInfo {
                kind: "dynamic",
                name: "DynamicCable",
            },
        ))
    })
}
