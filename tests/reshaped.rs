//! Reshaped bodies from scenario keys (`leg_scale`, `torso_mass_scale`, `body_scale`): the
//! default walk drives them without per-shape files. The full grids are documented commands
//! (`biped2d sweep` over each key, scenarios/README.md); CI runs these cells.

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

mod common;
use common::{biped2d, temp_file};

fn walk(character: &str, keys: &str) -> Report {
    let text = format!("duration = 30.0\ncharacter = \"{character}\"\ngait = \"walk\"\n{keys}\n");
    let s = Scenario::from_toml("reshaped.toml", &text, Path::new(".")).expect("scenario");
    run(
        &s,
        RunOptions {
            no_samples: true,
            ..RunOptions::default()
        },
    )
    .expect("run")
}

#[test]
fn bodies_from_0_6_to_1_3_times_the_size_walk_30_s_on_the_same_gait() {
    for character in ["biped7", "human16"] {
        for s in [0.6f64, 0.8, 1.3] {
            let r = walk(character, &format!("body_scale = {s}"));
            eprintln!(
                "{character} x {s}: {:.2} m/s, fell {:?}",
                r.mean_speed, r.fall_time
            );
            assert!(
                !r.fell,
                "{character} at body_scale {s} fell at {:?} s",
                r.fall_time
            );
            // Similar bodies walk at speeds in proportion to sqrt(s): about 0.8-1.2 m/s here.
            assert!(
                r.mean_speed > 0.7 * s.sqrt() && r.mean_speed < 1.3 * s.sqrt(),
                "{character} at body_scale {s}: {} m/s",
                r.mean_speed
            );
        }
    }
}

#[test]
fn other_legs_and_heavier_or_lighter_torsos_walk_30_s() {
    // Corners of the region of leg_scale x torso_mass_scale that walks at 0.5 m/s or more
    // today (human16 slows down on legs longer than 1.2 times; both fall on legs of 0.7).
    for (character, cells) in [
        ("biped7", [(1.0, 0.5), (1.5, 1.0), (1.0, 2.0), (1.5, 2.0)]),
        ("human16", [(0.8, 0.5), (1.2, 0.5), (0.8, 2.0), (1.1, 2.0)]),
    ] {
        for (leg, torso) in cells {
            let r = walk(
                character,
                &format!("leg_scale = {leg}\ntorso_mass_scale = {torso}"),
            );
            assert!(
                !r.fell && r.distance > 15.0,
                "{character} legs x {leg}, torso x {torso}: fell {:?}, {:.1} m",
                r.fall_time,
                r.distance
            );
        }
    }
}

/// human16's walk asked for 1.0 m/s follows it within 0.15 m/s (the last 5 s of 30) on bodies
/// at the grid's edges: its stepping gait takes the command (the walk's own table, trimmed by
/// its torso, walks 0.01-0.76 m/s with legs 1.2-1.5 times as long and falls on legs of 0.7).
#[test]
fn human16_follows_1_m_s_on_reshaped_bodies() {
    let cells = [
        "leg_scale = 0.7",
        "leg_scale = 1.5\ntorso_mass_scale = 0.5",
        "leg_scale = 1.5\ntorso_mass_scale = 2.0",
        "leg_scale = 0.8\ntorso_mass_scale = 2.0",
        "body_scale = 0.6",
        "body_scale = 1.3",
    ];
    for keys in cells {
        let text = format!(
            "duration = 30.0\ncharacter = \"human16\"\ngait = \"walk\"\n{keys}\n\
             [[command]]\ntime = 0.0\nspeed = 1.0\n"
        );
        let s = Scenario::from_toml("reshaped.toml", &text, Path::new(".")).expect("scenario");
        let r = run(&s, RunOptions::default()).expect("run");
        assert!(!r.fell, "{keys:?}: fell at {:?} s", r.fall_time);
        let last: Vec<_> = r.samples.iter().filter(|s| s.t >= 25.0 - 1e-9).collect();
        let (a, b) = (last[0], last[last.len() - 1]);
        let speed = (b.com[0] - a.com[0]) / (b.t - a.t);
        eprintln!("human16 {keys:?} at 1.0 m/s: {speed:.3} m/s");
        assert!((speed - 1.0).abs() <= 0.15, "{keys:?}: {speed} m/s");
    }
}

#[test]
fn a_reshaping_key_out_of_range_names_the_file_and_the_key() {
    for (key, value) in [
        ("body_scale", "3.0"),
        ("leg_scale", "0.2"),
        ("torso_mass_scale", "nan"),
    ] {
        let text =
            format!("duration = 1.0\ncharacter = \"biped7\"\ngait = \"walk\"\n{key} = {value}\n");
        let path = temp_file(&format!("bad_{key}.toml"), &text);
        let (code, _, err) = biped2d(&["simulate", path.to_str().expect("path")]);
        assert_eq!(code, 2, "{key} = {value}: {err}");
        assert!(
            err.contains(&format!("bad_{key}.toml")) && err.contains(key),
            "{err}"
        );
    }
}
