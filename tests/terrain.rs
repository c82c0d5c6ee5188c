//! Terrain met unannounced: the `rough` gait of both characters on slopes, single steps, stairs
//! and random ground, each feature starting 2 m ahead of a character that knows nothing of it.
//! The figures are the issue's: slopes of 10 degrees up and 15 down for 20 m, a step of 0.10 m
//! up and one of 0.40 m down, 10 stairs up and down (0.10 and 0.15 m rise, 0.30 m run), and
//! random ground (`max_height` 0.06 m) for 40 s on 8 seeds. And the walk of both characters
//! down 10 degrees, the slope met at six places.

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

const CHARACTERS: [&str; 2] = ["biped7", "human16"];

/// Runs `character` with the rough gait for `duration` s over `terrain` (the body of a
/// `[terrain]` table; empty: flat ground) starting at `start` m.
fn rough(character: &str, terrain: &str, start: f64, seed: u64, duration: f64) -> Report {
    let mut text = format!(
        "duration = {duration}\ncharacter = \"{character}\"\ngait = \"rough\"\nseed = {seed}\n"
    );
    if !terrain.is_empty() {
        text.push_str(&format!("[terrain]\nstart = {start}\n{terrain}\n"));
    }
    let s = Scenario::from_toml("terrain.toml", &text, Path::new(".")).expect("scenario");
    run(&s, RunOptions::default()).expect("runs")
}

/// Asserts that every character crosses `terrain` without falling in `duration` s and gets
/// further than `past` m.
fn crosses(terrain: &str, start: f64, duration: f64, past: f64) {
    for character in CHARACTERS {
        let r = rough(character, terrain, start, 0, duration);
        eprintln!(
            "{character} {terrain:?} from {start} m: fell {:?}, {:.2} m at {:.2} m/s",
            r.fall_time, r.distance, r.mean_speed
        );
        assert!(
            !r.fell,
            "{character} on {terrain:?} from {start} m fell at {:?} s",
            r.fall_time
        );
        assert!(
            r.distance > past,
            "{character} on {terrain:?}: only {:.2} m",
            r.distance
        );
    }
}

#[test]
fn climbs_a_10_degree_slope_for_20_m() {
    crosses(
        "kind = \"slope\"\nangle_deg = 10.0",
        2.0,
        40.0,
        2.0 + 20.0 * 10f64.to_radians().cos(),
    );
}

#[test]
fn descends_a_15_degree_slope_for_20_m() {
    crosses(
        "kind = \"slope\"\nangle_deg = -15.0",
        2.0,
        30.0,
        2.0 + 20.0 * 15f64.to_radians().cos(),
    );
}

#[test]
fn steps_up_0_10_m_and_down_0_40_m() {
    crosses("kind = \"step\"\nheight = 0.10", 2.0, 15.0, 7.0);
    crosses("kind = \"step\"\nheight = -0.40", 2.0, 15.0, 7.0);
}

/// Ten stairs, met at three moments of the step (the stairs start at 2.0, 2.1 and 2.2 m), and
/// walked on for 5 m at the top or bottom.
#[test]
fn climbs_and_descends_ten_stairs() {
    for rise in [0.10, 0.15, -0.10, -0.15] {
        for start in [2.0, 2.1, 2.2] {
            let terrain = format!("kind = \"stairs\"\nrise = {rise}\nrun = 0.30\ncount = 10");
            crosses(&terrain, start, 25.0, start + 3.0 + 5.0);
        }
    }
}

#[test]
fn walks_40_s_on_random_ground_for_8_seeds() {
    for character in CHARACTERS {
        let fell: Vec<_> = (1..=8)
            .filter(|&seed| {
                let r = rough(
                    character,
                    "kind = \"random\"\nmax_height = 0.06\nmin_length = 0.5\nmax_length = 1.0",
                    2.0,
                    seed,
                    40.0,
                );
                r.fell
            })
            .collect();
        assert!(fell.is_empty(), "{character} fell on seeds {fell:?}");
    }
}

/// The rough gait walks flat ground too, at a walking pace.
#[test]
fn walks_flat_ground_at_a_walking_pace() {
    for character in CHARACTERS {
        let r = rough(character, "", 0.0, 0, 30.0);
        assert!(!r.fell, "{character} fell at {:?}", r.fall_time);
        assert!(
            (0.5..1.3).contains(&r.mean_speed),
            "{character}: {} m/s",
            r.mean_speed
        );
    }
}

/// The walk (not the rough gait) down 10 degrees, the slope met at six places 0.07 m apart, so
/// at six moments of the step: the walk must not survive it by the luck of one start (the
/// earlier human16 table descended from 4 of 12 such starts).
#[test]
fn the_walk_descends_10_degrees_wherever_the_slope_begins() {
    for character in CHARACTERS {
        for k in 0..6 {
            let start = 2.0 + 0.0731 * f64::from(k);
            let text = format!(
                "duration = 40.0\ncharacter = \"{character}\"\ngait = \"walk\"\n\
                 [terrain]\nkind = \"slope\"\nstart = {start}\nangle_deg = -10.0\n"
            );
            let s = Scenario::from_toml("walk_down.toml", &text, Path::new(".")).expect("scenario");
            let r = run(&s, RunOptions::default()).expect("runs");
            let past = start + 20.0 * 10f64.to_radians().cos();
            eprintln!(
                "{character} walking down from {start:.4} m: fell {:?}, {:.2} m",
                r.fall_time, r.distance
            );
            assert!(
                !r.fell && r.distance > past,
                "{character}'s walk down 10 degrees from {start:.4} m: fell at {:?} s, {:.2} m",
                r.fall_time,
                r.distance
            );
        }
    }
}
