//! Property tests of the file parsers: random edits of valid files never panic; a rejected file
//! names itself in the error; an accepted character spawns and steps without NaN.

use std::path::Path;

use physics2d::{World, WorldDef, samples};
use proptest::prelude::*;
use simbicon::{Character, ControlMode, Controller, Gait, SpawnOptions, Walker};

const CHARACTER: &str = include_str!("../../crates/simbicon/data/characters/biped7.toml");
const GAIT: &str = include_str!("../../crates/simbicon/data/gaits/walk.toml");
const SCENARIO: &str = include_str!("../../scenarios/push.toml");
const FILE: &str = "fuzzed.toml";

/// One edit: at a fraction of the text, delete, insert or replace with one of the characters
/// that matter to TOML and numbers.
fn edits() -> impl Strategy<Value = Vec<(f64, u8, char)>> {
    let chars = prop_oneof![
        Just('='),
        Just('"'),
        Just('['),
        Just(']'),
        Just('{'),
        Just('}'),
        Just(','),
        Just('.'),
        Just('-'),
        Just('e'),
        Just('0'),
        Just('9'),
        Just('\n'),
        Just('#'),
        Just(' '),
        Just('x'),
        Just('\u{e9}'),
    ];
    prop::collection::vec((0.0..1.0f64, 0u8..3, chars), 1..6)
}

fn apply(text: &str, edits: &[(f64, u8, char)]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for &(at, op, c) in edits {
        let i = ((at * chars.len() as f64) as usize).min(chars.len().saturating_sub(1));
        match op {
            0 => {
                chars.remove(i);
            }
            1 => chars.insert(i, c),
            _ => chars[i] = c,
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn edited_characters_load_or_name_the_file(e in edits()) {
        let text = apply(CHARACTER, &e);
        match Character::from_toml(FILE, &text) {
            Err(err) => prop_assert!(err.to_string().contains(FILE), "{}", err),
            Ok(character) => {
                // Whatever is accepted can be simulated.
                let mut world = World::new(WorldDef::default()).expect("world");
                samples::flat_ground(&mut world, 20.0, 1.0).expect("ground");
                let gait = Gait::builtin_for("biped7", "walk").expect("walk");
                if let Ok(mut walker) = Walker::spawn(
                    &mut world, &character, gait, ControlMode::Servo, &SpawnOptions::default(),
                ) {
                    for _ in 0..30 {
                        walker.step(&mut world, 1.0 / 240.0).expect("steps");
                    }
                    prop_assert!(!world.has_non_finite());
                }
            }
        }
    }

    #[test]
    fn edited_gaits_load_or_name_the_file(e in edits()) {
        let text = apply(GAIT, &e);
        let biped = Character::builtin("biped7").expect("biped7");
        let result = Gait::from_toml(FILE, &text)
            .and_then(|g| Controller::new(&biped, g, ControlMode::Servo));
        if let Err(err) = result {
            prop_assert!(err.to_string().contains(FILE), "{}", err);
        }
    }

    #[test]
    fn edited_scenarios_load_or_name_the_file(e in edits()) {
        let text = apply(SCENARIO, &e);
        if let Err(err) = scenario::Scenario::from_toml(FILE, &text, Path::new(".")) {
            prop_assert!(err.to_string().contains(FILE), "{}", err);
        }
    }
}
