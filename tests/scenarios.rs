//! Every shipped scenario runs and does what its header says; the `biped2d` command line
//! reports results and rejects bad files with exit code 2 and a message naming file and key.

use std::path::{Path, PathBuf};

use scenario::{Report, RunOptions, Scenario, run};

mod common;
use common::{biped2d, temp_file};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

fn report(file: &str) -> Report {
    let s = Scenario::from_file(&scenarios_dir().join(file)).expect("scenario loads");
    run(&s, RunOptions::default()).expect("runs")
}

/// Runs `file`, asserts that it did not fall and got further than `min_distance` (m).
fn walks(file: &str, min_distance: f64) {
    walked(file, min_distance);
}

/// [`walks`], returning the report for further checks.
fn walked(file: &str, min_distance: f64) -> Report {
    let r = report(file);
    eprintln!(
        "{file}: fell {:?}, {:.2} m at {:.3} m/s",
        r.fall_time, r.distance, r.mean_speed
    );
    assert!(!r.fell, "{file}: fell at {:?}", r.fall_time);
    assert!(r.distance > min_distance, "{file}: only {} m", r.distance);
    r
}

/// The documented outcome of every shipped scenario. A new scenario needs an entry here.
fn check(file: &str) {
    match file {
        // Both walks at least as economical as the authors' demo (mechanical cost of
        // transport 0.465).
        "walk_biped7.toml" | "walk_human16.toml" => {
            let min_distance = if file == "walk_biped7.toml" {
                25.0
            } else {
                20.0
            };
            let r = walked(file, min_distance);
            assert!((0.9..1.3).contains(&r.mean_speed), "speed {}", r.mean_speed);
            let cot = r.cost_of_transport.expect("it moved");
            assert!(cot <= 0.465, "{file}: cost of transport {cot}");
        }
        "torque_control.toml" => {
            let r = report(file);
            assert!(!r.fell);
            assert!((0.9..1.2).contains(&r.mean_speed), "speed {}", r.mean_speed);
            let step = r.mean_step_length.expect("steps");
            assert!((0.30..0.42).contains(&step), "step {step}");
            assert_eq!(r.samples.len(), 40, "one sample per 0.5 s");
        }
        // 20 m along the slope, which starts 2 m ahead.
        "slope_up.toml" => walks(file, 2.0 + 20.0 * 5f64.to_radians().cos()),
        "slope_down.toml" => walks(file, 2.0 + 20.0 * 10f64.to_radians().cos()),
        "step_down.toml" => walks(file, 10.0),
        "rough_ground.toml" => walks(file, 25.0),
        "push.toml" => walks(file, 12.0),
        "ball.toml" => walks(file, 10.0),
        // Past the 10 stairs (2 m + 3 m) and 3 m beyond, at the top or the bottom.
        "stairs_up.toml" | "stairs_down.toml" => {
            let r = walked(file, 8.0);
            let end = r.samples.last().expect("samples");
            let drop = if file == "stairs_up.toml" { 1.5 } else { -1.5 };
            let start = r.samples[0].com[1];
            assert!(
                (end.com[1] - start - drop).abs() < 0.1,
                "{file}: the centre of mass moved {} m up",
                end.com[1] - start
            );
        }
        "speed_command.toml" => {
            let r = report(file);
            assert!(!r.fell, "fell at {:?}", r.fall_time);
            assert!(r.warnings.is_empty(), "{:?}", r.warnings);
            let late: Vec<_> = r.samples.iter().filter(|s| s.t >= 15.0).collect();
            let (a, b) = (late[0], late[late.len() - 1]);
            let speed = (b.com[0] - a.com[0]) / (b.t - a.t);
            assert!(
                (speed - 0.5).abs() <= 0.1,
                "mean speed {speed} m/s over the last 5 s"
            );
        }
        "walk_speeds.toml" => {
            let r = report(file);
            assert!(!r.fell, "fell at {:?}", r.fall_time);
            assert!(r.warnings.is_empty(), "{:?}", r.warnings);
            for (end, command) in [
                (10.0, 1.03),
                (25.0, 0.5),
                (40.0, 1.5),
                (55.0, 0.0),
                (70.0, -0.5),
            ] {
                let last: Vec<_> = r
                    .samples
                    .iter()
                    .filter(|s| s.t >= end - 5.0 - 1e-9 && s.t <= end + 1e-9)
                    .collect();
                let (a, b) = (last[0], last[last.len() - 1]);
                let speed = (b.com[0] - a.com[0]) / (b.t - a.t);
                assert!(
                    (speed - command).abs() <= 0.1,
                    "{command} m/s: mean speed {speed} m/s over {} to {end} s",
                    end - 5.0
                );
            }
        }
        "stand.toml" => {
            let r = report(file);
            assert!(!r.fell, "fell at {:?}", r.fall_time);
            assert!(r.samples.iter().all(|s| s.gait == "stand"), "stepped");
            // From just before the nudge to the end (it first settles from its spawn pose).
            let before = r.samples.iter().find(|s| s.t >= 4.9).expect("sample");
            let end = r.samples.last().expect("samples");
            let moved = end.com[0] - before.com[0];
            assert!(moved.abs() < 0.02, "moved {moved} m");
        }
        "stop_and_go.toml" => {
            let r = report(file);
            assert!(!r.fell, "fell at {:?}", r.fall_time);
            let at = |t: f64| r.samples.iter().find(|s| s.t >= t - 1e-9).expect("sample");
            assert_eq!(at(10.0).gait, "stand", "standing by 10 s");
            let still = at(14.0).com[0] - at(10.0).com[0];
            assert!(still.abs() < 0.02, "moved {still} m while standing");
            assert_eq!(r.final_gait, "walk");
            let end = r.samples.last().expect("samples");
            let speed = (end.com[0] - at(18.0).com[0]) / (end.t - 18.0);
            assert!(speed > 0.8, "walked off at {speed} m/s");
        }
        "gait_changes.toml" => {
            let r = report(file);
            assert!(!r.fell, "fell at {:?}", r.fall_time);
            assert_eq!(r.final_gait, "run");
            assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
        }
        other => panic!("shipped scenario {other} has no documented outcome in tests/scenarios.rs"),
    }
}

#[test]
fn every_shipped_scenario_does_what_it_says() {
    let mut files: Vec<String> = std::fs::read_dir(scenarios_dir())
        .expect("scenarios/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    for f in &files {
        check(f);
    }
}

#[test]
fn same_scenario_same_report() {
    let s = Scenario::from_file(&scenarios_dir().join("push.toml")).expect("loads");
    let mut a = run(&s, RunOptions::default()).expect("runs");
    let mut b = run(&s, RunOptions::default()).expect("runs");
    a.wall_time = 0.0;
    b.wall_time = 0.0;
    a.realtime_factor = 0.0;
    b.realtime_factor = 0.0;
    assert_eq!(
        serde_json::to_string(&a).expect("json"),
        serde_json::to_string(&b).expect("json")
    );
}

#[test]
fn simulate_prints_json_with_every_field() {
    let file = scenarios_dir().join("ball.toml");
    let (code, out, err) = biped2d(&["simulate", file.to_str().expect("path"), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    for key in [
        "fell",
        "fall_time",
        "distance",
        "mean_speed",
        "steps",
        "mean_step_length",
        "mean_step_time",
        "cost_of_transport",
        "max_joint_error",
        "sim_time",
        "wall_time",
        "realtime_factor",
        "final_gait",
        "samples",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let sample = &v["samples"][3];
    for key in ["t", "com", "com_velocity", "gait", "state", "fallen"] {
        assert!(sample.get(key).is_some(), "sample misses {key}");
    }
    assert_eq!(v["samples"].as_array().map(Vec::len), Some(150));
    let (code, out, _) = biped2d(&["simulate", file.to_str().expect("path")]);
    assert_eq!(code, 0);
    assert!(out.contains("did not fall"), "{out}");
}

#[test]
fn bad_scenarios_exit_2_naming_file_and_key() {
    let cases = [
        (
            "wrong_type.toml",
            "duration = \"long\"\ncharacter = \"biped7\"\ngait = \"walk\"\n",
            "duration",
        ),
        (
            "unknown_key.toml",
            "duration = 1.0\ncharacter = \"biped7\"\ngait = \"walk\"\nspeeed = 1.0\n",
            "speeed",
        ),
        (
            "negative.toml",
            "duration = -5.0\ncharacter = \"biped7\"\ngait = \"walk\"\n",
            "duration",
        ),
        (
            "missing_key.toml",
            "character = \"biped7\"\ngait = \"walk\"\n",
            "duration",
        ),
        (
            "unknown_body.toml",
            "duration = 1.0\ncharacter = \"biped7\"\ngait = \"walk\"\n[[push]]\ntime = 0.5\nforce = [1.0, 0.0]\nduration = 0.1\nbody = \"tail\"\n",
            "push[0].body",
        ),
        (
            "bad_character.toml",
            "duration = 1.0\ncharacter = \"nobody.toml\"\ngait = \"walk\"\n",
            "character",
        ),
        (
            "terrain_key.toml",
            "duration = 1.0\ncharacter = \"biped7\"\ngait = \"walk\"\n[terrain]\nkind = \"flat\"\nangle_deg = 3.0\n",
            "terrain.angle_deg",
        ),
    ];
    for (name, text, key) in cases {
        let p = temp_file(name, text);
        let (code, _, err) = biped2d(&["simulate", p.to_str().expect("path")]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name), "{name}: message names the file: {err}");
        assert!(err.contains(key), "{name}: message names {key}: {err}");
    }
    let (code, _, err) = biped2d(&["simulate", "/no/such/scenario.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("/no/such/scenario.toml") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn sweep_and_pushmap_commands_report() {
    let p = temp_file(
        "sweep.toml",
        "duration = 8.0\ncharacter = \"biped7\"\ngait = \"walk\"\n[terrain]\nkind = \"slope\"\nstart = 2.0\nangle_deg = 0.0\n",
    );
    let json = p.with_file_name("sweep.json");
    let (code, out, err) = biped2d(&[
        "sweep",
        p.to_str().expect("path"),
        "--param",
        "terrain.angle_deg",
        "--from",
        "-4",
        "--to",
        "4",
        "--step",
        "4",
        "--out",
        json.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("terrain.angle_deg"), "{out}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json written")).expect("json");
    assert_eq!(v["points"].as_array().map(Vec::len), Some(3));
    assert_eq!(v["points"][2]["value"].as_f64(), Some(4.0));
    assert!(!err.contains("sweep ["), "piped, no progress bar: {err:?}");
    // The library reports each run to a progress callback.
    let reports = std::sync::Mutex::new(Vec::new());
    let record = |done: usize, total: usize| reports.lock().expect("lock").push((done, total));
    scenario::sweep_with_progress(&p, "terrain.angle_deg", (-4.0, 4.0, 4.0), &record)
        .expect("sweep");
    let mut reports = reports.into_inner().expect("reports");
    reports.sort_unstable();
    assert_eq!(reports, [(1, 3), (2, 3), (3, 3)]);

    let (code, _, err) = biped2d(&[
        "sweep",
        p.to_str().expect("path"),
        "--param",
        "terrain.count",
        "--from",
        "1",
        "--to",
        "2",
        "--step",
        "1",
    ]);
    assert_eq!(code, 2, "a stairs key on a slope is an error: {err}");

    let map = p.with_file_name("map.json");
    let (code, out, err) = biped2d(&[
        "pushmap",
        p.to_str().expect("path"),
        "--durations",
        "0.2",
        "--phases",
        "2",
        "--max-force",
        "300",
        "--force-step",
        "100",
        "--out",
        map.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("forwards") && out.contains("backwards"),
        "{out}"
    );
    assert!(
        !err.contains("push map ["),
        "piped, no progress bar: {err:?}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).expect("json written")).expect("json");
    let cells = v["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 4);
    // biped7's walk takes 300 N for 0.2 s at either moment, forwards and backwards.
    for c in cells {
        assert_eq!(c["largest_survived"].as_f64(), Some(300.0), "{c}");
    }
}

/// `pushmap --point` pushes where the authors' demo was measured, the top of the torso: there
/// a push turns the torso more, so the walk survives less than at the centre of mass; the table
/// and the JSON show the demo's figures and the point beside ours.
#[test]
fn a_push_map_at_the_top_of_the_torso_shows_the_demo_beside_it() {
    let scenario = scenarios_dir().join("walk_biped7.toml");
    let map = |point: &str, name: &str| {
        let out = std::env::temp_dir().join(format!("{name}-{}.json", std::process::id()));
        let (code, table, err) = biped2d(&[
            "pushmap",
            scenario.to_str().expect("path"),
            "--durations",
            "0.1",
            "--phases",
            "1",
            "--max-force",
            "2000",
            "--force-step",
            "250",
            "--point",
            point,
            "--out",
            out.to_str().expect("path"),
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).expect("json")).expect("json");
        let _ = std::fs::remove_file(&out);
        (table, v)
    };
    let (table, top) = map("0,0.24", "top");
    let (_, center) = map("0,0", "center");
    assert!(
        table.contains("(0, 0.24) m in the torso's frame"),
        "{table}"
    );
    assert!(table.contains("demo 500-850"), "{table}");
    assert_eq!(top["point"][1].as_f64(), Some(0.24));
    assert_eq!(top["link"], "torso");
    let largest = |v: &serde_json::Value| -> Vec<f64> {
        let cells = v["cells"].as_array().expect("cells");
        cells
            .iter()
            .map(|c| c["largest_survived"].as_f64().expect("force"))
            .collect()
    };
    let (at_top, at_center) = (largest(&top), largest(&center));
    assert_eq!(at_top.len(), 2);
    assert!(
        at_top.iter().zip(&at_center).all(|(t, c)| t <= c)
            && at_top.iter().zip(&at_center).any(|(t, c)| t < c),
        "at the top {at_top:?}, at the centre {at_center:?}"
    );
    let (code, _, err) = biped2d(&["pushmap", scenario.to_str().expect("path"), "--point", "1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--point"), "{err}");
}

#[test]
fn render_writes_a_filmstrip_and_an_animation() {
    let p = temp_file(
        "render.toml",
        "duration = 2.0\ncharacter = \"biped7\"\ngait = \"walk\"\n",
    );
    let png = p.with_file_name("run.png");
    let (code, out, err) = biped2d(&[
        "render",
        p.to_str().expect("path"),
        "--out",
        png.to_str().expect("path"),
        "--every",
        "0.5",
        "--width",
        "800",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("5 poses"), "{out}");
    let bytes = std::fs::read(&png).expect("png written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
    assert_eq!(width, 800);
    let gif = p.with_file_name("run.gif");
    let (code, out, err) = biped2d(&[
        "render",
        p.to_str().expect("path"),
        "--out",
        gif.to_str().expect("path"),
        "--width",
        "320",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("41 frames"), "{out}");
    let bytes = std::fs::read(&gif).expect("gif written");
    assert_eq!(&bytes[..6], b"GIF89a");
    let (code, _, err) = biped2d(&["render", p.to_str().expect("path"), "--out", "/tmp/run.bmp"]);
    assert_eq!(code, 2, "{err}");
}
