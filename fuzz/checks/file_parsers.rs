//! Any bytes as a scenario, character and gait file: loading never panics, an error names the
//! file, and an accepted character or gait is bound to a controller. Shared by the fuzz target
//! `file_parsers` and the replay test (`tests/reliability/fuzz_replay.rs`).

use std::path::Path;

use simbicon::{Character, ControlMode, Controller, Gait};

const FILE: &str = "fuzz.toml";

/// Checks one input; panics if the property fails.
pub fn check(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = scenario::Scenario::from_toml(FILE, text, Path::new(".")) {
        assert!(e.to_string().contains(FILE), "{e}");
    }
    match Character::from_toml(FILE, text) {
        Err(e) => assert!(e.to_string().contains(FILE), "{e}"),
        Ok(c) => {
            let gait = Gait::builtin_for("biped7", "walk").expect("walk");
            let _ = Controller::new(&c, gait, ControlMode::Servo);
        }
    }
    match Gait::from_toml(FILE, text) {
        Err(e) => assert!(e.to_string().contains(FILE), "{e}"),
        Ok(g) => {
            let biped = Character::builtin("biped7").expect("biped7");
            let _ = Controller::new(&biped, g, ControlMode::Servo);
        }
    }
}
