//! The built-in scenarios, as commented TOML files in `presets/`.

use crate::schema::Scenario;

/// Names and one-line descriptions of the built-in scenarios.
pub const PRESETS: &[(&str, &str)] = &[
    (
        "paper-free",
        "docs/model.md's free end: n = 60, 60 kg steel terminal mass, laid out horizontally, 30 s",
    ),
    (
        "paper-fixed",
        "docs/model.md's fixed end: n = 80, anchored where the initial L ends, 15 s",
    ),
    (
        "tether-current",
        "a 100 m ROV tether with a 200 kg vehicle in a 1 m/s current: Morison drag, added mass, 60 s",
    ),
    (
        "tether-crossflow",
        "3D: tether-current's tether in a 1 m/s current along +y, the ship surging along x and heaving, 60 s",
    ),
    (
        "paper-free-3d",
        "3D: paper-free nudged out of its plane (swing_rate = 0.01 rad/s): is the planar motion stable?",
    ),
    (
        "mooring-seabed",
        "a 240 m steel mooring line from a heaving platform to an anchor on a seabed 100 m down, friction 0.5, JONSWAP sea, 60 s",
    ),
    (
        "mooring-seabed-3d",
        "3D: mooring-seabed with the platform swaying across the line's plane and heaving with the sea, 60 s",
    ),
];

/// A preset as a commented TOML file, ready to edit.
pub fn preset_toml(name: &str) -> Option<&'static str> {
    match name {
        "paper-free" => Some(include_str!("../presets/paper-free.toml")),
        "paper-fixed" => Some(include_str!("../presets/paper-fixed.toml")),
        "tether-current" => Some(include_str!("../presets/tether-current.toml")),
        "tether-crossflow" => Some(include_str!("../presets/tether-crossflow.toml")),
        "paper-free-3d" => Some(include_str!("../presets/paper-free-3d.toml")),
        "mooring-seabed" => Some(include_str!("../presets/mooring-seabed.toml")),
        "mooring-seabed-3d" => Some(include_str!("../presets/mooring-seabed-3d.toml")),
        _ => None,
    }
}

impl Scenario {
    /// A built-in scenario by name.
    pub fn preset(name: &str) -> Option<Self> {
        let text = preset_toml(name)?;
        Self::from_toml(text, name).ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_reads_and_reads_back_from_its_own_toml() {
        for (name, _) in PRESETS {
            let s = Scenario::preset(name).unwrap_or_else(|| panic!("{name}"));
            let again = Scenario::from_toml(&s.to_toml(), name).unwrap();
            assert_eq!(again, s, "{name}");
        }
    }
}
