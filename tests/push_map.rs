//! The walk takes, in every cell of the push map, 1.5 times the largest push the authors' demo
//! survives in any cell of that duration (biped7, 90 kg: 0.1 s: 847 N, 0.2 s: 443 N, 0.4 s:
//! 222 N; human16, 70 kg: the same impulse per kilogram): one force per cell, at the push map's
//! 6 moments of state 0, both ways, pushed at the torso's centre of mass as `biped2d pushmap`
//! does. The full maps are `target/release/biped2d pushmap scenarios/walk_biped7.toml` and
//! `... scenarios/walk_human16.toml`.

use std::path::Path;

use scenario::{RunOptions, Scenario, run};
use simbicon::EndCondition;

/// The cells (duration s, moment, N) in which `character`'s walk falls at 1.5 times the demo's
/// largest push, scaled by `mass / 90 kg`.
fn cells_that_fall(character: &str, mass: f64) -> Vec<(f64, i32, f64)> {
    let base = format!("duration = 17.0\ncharacter = \"{character}\"\ngait = \"walk\"\n");
    let probe = Scenario::from_toml("walk.toml", &base, Path::new(".")).expect("scenario");
    let EndCondition::Time(state_time) = probe.gait.states[0].end else {
        panic!("the walk's state 0 is timed");
    };
    let mut fell = Vec::new();
    for (duration, demo) in [(0.1, 847.0), (0.2, 443.0), (0.4, 222.0)] {
        let force = 1.5 * demo * mass / 90.0;
        for phase in 0..6 {
            let delay = state_time * f64::from(phase) / 6.0;
            for direction in [1.0, -1.0] {
                let text = format!(
                    "{base}[[push]]\ntime = 4.0\nstate = 0\ndelay = {delay}\n\
                     force = [{}, 0.0]\nduration = {duration}\n",
                    direction * force
                );
                let s = Scenario::from_toml("push.toml", &text, Path::new(".")).expect("scenario");
                let r = run(&s, RunOptions::default()).expect("runs");
                if r.fell {
                    fell.push((duration, phase, direction * force));
                }
            }
        }
    }
    fell
}

#[test]
fn biped7_walk_takes_one_and_a_half_times_the_demo_in_every_cell() {
    let fell = cells_that_fall("biped7", 90.0);
    assert!(fell.is_empty(), "fell (duration s, moment, N): {fell:?}");
}

#[test]
fn human16_walk_takes_one_and_a_half_times_the_demo_per_kilogram_in_every_cell() {
    let fell = cells_that_fall("human16", 70.0);
    assert!(fell.is_empty(), "fell (duration s, moment, N): {fell:?}");
}
