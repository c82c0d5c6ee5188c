//! Any bytes as a scenario, character and gait file: loading never panics, and an error names
//! the file. Run: `cargo fuzz run file_parsers fuzz/corpus/file_parsers` (see fuzz/README.md).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use simbicon::{Character, ControlMode, Controller, Gait};

const FILE: &str = "fuzz.toml";

fuzz_target!(|data: &[u8]| {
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
});
