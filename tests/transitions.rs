//! Gait transitions while moving: the switch may come at any moment of the step. Gaits of the
//! same shape carry the phase over (same state, time in it kept) and speed-taking gaits take
//! over bumplessly (`Controller::set_gait`); each pair is switched at 20 moments spread over a
//! stride and must not fall.

use std::path::Path;

use scenario::{RunOptions, Scenario, run};

/// Walks `from`, switches to `to` at `6.0 + 0.04 k` s for k = 0..20, runs to 14 s; returns the
/// switch times that fell.
fn falls(character: &str, from: &str, to: &str) -> Vec<f64> {
    (0..20)
        .filter_map(|k| {
            let t = 6.0 + 0.04 * f64::from(k);
            let text = format!(
                "duration = 14.0\ncharacter = \"{character}\"\ngait = \"{from}\"\n\
                 [[command]]\ntime = {t}\ngait = \"{to}\"\n"
            );
            let s = Scenario::from_toml("switch.toml", &text, Path::new(".")).expect("scenario");
            let r = run(&s, RunOptions::default()).expect("runs");
            r.fell.then_some(t)
        })
        .collect()
}

#[test]
fn walk_to_run_and_back_at_any_moment() {
    for character in ["biped7", "human16"] {
        let f = falls(character, "walk", "run");
        assert!(
            f.is_empty(),
            "{character} walk -> run fell when switched at {f:?} s"
        );
    }
    let f = falls("biped7", "run", "walk");
    assert!(
        f.is_empty(),
        "biped7 run -> walk fell when switched at {f:?} s"
    );
}

#[test]
fn walk_to_crouch_walk_at_any_moment() {
    for character in ["biped7", "human16"] {
        let f = falls(character, "walk", "crouch_walk");
        assert!(
            f.is_empty(),
            "{character} walk -> crouch walk fell at {f:?} s"
        );
    }
}

#[test]
fn walk_to_stepping_in_place_at_any_moment() {
    let f = falls("biped7", "walk", "in_place");
    assert!(f.is_empty(), "biped7 walk -> in place fell at {f:?} s");
}
