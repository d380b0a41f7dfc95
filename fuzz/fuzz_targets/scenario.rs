//! Arbitrary bytes as a scenario file: parsing, validation and, for a valid
//! scenario, its parameters and initial state never panic, and a valid
//! scenario always builds its parameters (validation checks everything the
//! runtime does) and reads back from its own TOML.

#![no_main]

use cable_scenario::{Scenario, Shape};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = match Scenario::from_toml(text, "fuzz.toml") {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let params = scenario
        .params()
        .unwrap_or_else(|e| panic!("a valid scenario has no parameters: {e}"));
    assert_eq!(params.n(), scenario.cable.links);
    // The static shape is a Newton solve of O(n³); keep the cases quick.
    if scenario.initial.shape != Shape::Static || scenario.cable.links <= 200 {
        let _ = scenario.initial_state();
        let _ = scenario.initial_state_3d();
        let _ = scenario.anchor_3d();
    }
    let again = Scenario::from_toml(&scenario.to_toml(), "again.toml")
        .unwrap_or_else(|e| panic!("a valid scenario does not read back: {e}"));
    assert_eq!(again, scenario);
});
