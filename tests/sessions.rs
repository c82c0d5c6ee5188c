//! Sessions recorded in the viewer's simulation, saved, and replayed headless by
//! `biped2d simulate`: the same state, bit for bit; a changed file is caught; a malformed one
//! is refused naming the file and the key.

use glam::DVec2;
use scenario::Terrain;
use viewer::{Settings, Sim};

mod common;
use common::{biped2d, temp_file};

/// Ten seconds of biped7 walking with a push, a drag, a ball, new ground and a gait change.
fn session() -> Sim {
    let settings = Settings {
        character: "biped7".into(),
        ..Settings::default()
    };
    let mut sim = Sim::new(settings, 0.0).expect("sim");
    let torso = sim.walker.biped().character().push_link;
    for i in 0..2400 {
        match i {
            300 => sim.push(torso, DVec2::new(120.0, 0.0), 0.2),
            600 => {
                let head = sim.walker.biped().bodies()[torso];
                let p = sim.world.body_center(head).expect("torso");
                assert!(sim.begin_drag(p));
            }
            601..=700 => {
                let (com, _) = sim.center_of_mass();
                sim.drag_to(com + DVec2::new(0.3, 0.5));
            }
            701 => sim.end_drag(),
            900 => sim
                .throw_ball(
                    sim.center_of_mass().0 + DVec2::new(2.0, 0.4),
                    DVec2::new(-6.0, 0.0),
                    0.1,
                    1.0,
                )
                .expect("ball"),
            1200 => sim
                .set_terrain(
                    Terrain::Slope {
                        start: 1.0,
                        angle_deg: -4.0,
                    },
                    0,
                )
                .expect("slope"),
            1800 => sim.set_gait("run").expect("run"),
            _ => {}
        }
        sim.step().expect("step");
    }
    sim
}

#[test]
fn simulate_replays_a_recorded_session_to_the_same_state() {
    let sim = session();
    let text = sim.recording().to_toml().expect("writes");
    let file = temp_file("session.toml", &text);
    let (code, out, err) = biped2d(&["simulate", file.to_str().expect("path"), "--json"]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).expect("json");
    let hash = format!("{:016x}", sim.world.state_hash());
    assert_eq!(report["state_hash"], hash.as_str(), "{out}");
    assert_eq!(report["recorded_state_hash"], hash.as_str());
    assert_eq!(report["same_state"], true);
    assert_eq!(report["steps"], 2400);
    assert_eq!(report["inputs"], sim.recording().inputs.len());
    // The summary says so too.
    let (code, out, _) = biped2d(&["simulate", file.to_str().expect("path")]);
    assert_eq!(code, 0);
    assert!(out.contains("the same as recorded"), "{out}");
}

#[test]
fn a_changed_session_ends_elsewhere_and_says_so() {
    let text = session().recording().to_toml().expect("writes");
    let changed = text.replacen("force = [120.0, 0.0]", "force = [121.0, 0.0]", 1);
    assert_ne!(changed, text);
    let file = temp_file("changed.toml", &changed);
    let (code, out, err) = biped2d(&["simulate", file.to_str().expect("path"), "--json"]);
    assert_eq!(code, 1, "{out}");
    assert!(err.contains("another state than recorded"), "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(report["same_state"], false);
}

#[test]
fn malformed_sessions_exit_2_naming_the_file_and_the_key() {
    let good = Sim::new(Settings::default(), 0.0)
        .expect("sim")
        .recording()
        .to_toml()
        .expect("writes");
    let cases: [(&str, String, &str); 7] = [
        (
            "kind.toml",
            format!("{good}\n[[input]]\nstep = 0\nkind = \"teleport\"\n"),
            "input[0].kind",
        ),
        (
            "missing.toml",
            format!("{good}\n[[input]]\nstep = 0\nkind = \"push\"\nlink = 1\nduration = 0.1\n"),
            "input[0].force",
        ),
        (
            "extra.toml",
            format!("{good}\n[[input]]\nstep = 0\nkind = \"drag_end\"\nspeed = 1.0\n"),
            "input[0].speed",
        ),
        (
            "late.toml",
            format!("{good}\n[[input]]\nstep = 5\nkind = \"reset\"\n"),
            "input[0].step",
        ),
        (
            "nan.toml",
            format!("{good}\n[[input]]\nstep = 0\nkind = \"speed\"\nspeed = nan\n"),
            "input[0].speed",
        ),
        (
            "hash.toml",
            good.replacen("state_hash = \"", "state_hash = \"zz", 1),
            "state_hash",
        ),
        (
            "terrain.toml",
            good.replacen("kind = \"flat\"", "kind = \"flat\"\nangle_deg = 3.0", 1),
            "settings.terrain.angle_deg",
        ),
    ];
    for (name, text, key) in cases {
        let file = temp_file(name, &text);
        let (code, _, err) = biped2d(&["simulate", file.to_str().expect("path")]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name), "{name}: the file is named: {err}");
        assert!(err.contains(key), "{name}: the key {key} is named: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
