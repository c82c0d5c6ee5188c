//! Determinism of whole runs: the same scenario gives a bit-identical report (JSON, all but the
//! wall time and the real-time factor) every time, in debug and release builds.
//!
//! CI runs this file in both profiles (`.ci/run`). If a change alters the simulation on purpose
//! the golden hash below changes: run `cargo test -p scenario --test determinism --
//! --nocapture`, check the run still behaves (the printed report), and paste the printed hash
//! into `GOLDEN_REPORT_HASH`. The engine has no save/restore of the world state, so there is
//! no restore to check.

use std::path::Path;

use scenario::{RunOptions, Scenario, run};

const GOLDEN_REPORT_HASH: u64 = 0x0604_fcf6_31ae_75cb;

/// human16 walking onto seeded rough ground, pushed and hit by a ball (no gait switch: some
/// switch moments still make it fall, which is not what this test is about):
/// every source of input a scenario has.
const SCENARIO: &str = r#"
duration = 6.0
character = "human16"
gait = "walk"
seed = 11

[terrain]
kind = "random"
start = 2.0
max_height = 0.03
min_length = 0.4
max_length = 1.0

[[push]]
time = 2.0
force = [150.0, 0.0]
duration = 0.2

[[ball]]
time = 3.0
radius = 0.1
mass = 1.0
offset = [1.5, 0.4]
velocity = [-6.0, 0.0]
"#;

fn report_json() -> String {
    let s = Scenario::from_toml("determinism.toml", SCENARIO, Path::new(".")).expect("loads");
    let mut r = run(&s, RunOptions::default()).expect("runs");
    r.wall_time = 0.0;
    r.realtime_factor = 0.0;
    serde_json::to_string(&r).expect("json")
}

/// FNV-1a, 64 bit.
fn hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[test]
fn the_same_scenario_gives_the_same_report_bit_for_bit() {
    assert_eq!(report_json(), report_json());
}

#[test]
fn the_report_hash_is_golden() {
    let json = report_json();
    let h = hash(&json);
    eprintln!("{json}");
    eprintln!("report hash: {h:#018x}");
    assert_eq!(
        h, GOLDEN_REPORT_HASH,
        "the simulation changed: if that is intended, set GOLDEN_REPORT_HASH to {h:#018x} (see this file's docs)"
    );
}
