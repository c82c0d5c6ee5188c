//! Speed commands: the walks and the stepping-in-place gaits take a desired speed (scenario
//! `command.speed`, the viewer's slider) and track it. Figure: the mean speed over the last 5 s
//! of a 15 s segment is within 0.1 m/s of the command, at the default time step. human16's walk
//! hands commands below its own 1.09 m/s to its stepping gait (`slow_gait`) and takes them back.

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

/// Runs `character`'s `gait` with speed commands `(time, speed)` for `duration` s.
fn report(character: &str, gait: &str, commands: &[(f64, f64)], duration: f64) -> Report {
    let mut text = format!(
        "duration = {duration}\ncharacter = \"{character}\"\ngait = \"{gait}\"\nsample_interval = 0.1\n"
    );
    for (t, v) in commands {
        text.push_str(&format!("[[command]]\ntime = {t}\nspeed = {v}\n"));
    }
    let s = Scenario::from_toml("speed.toml", &text, Path::new(".")).expect("scenario");
    run(&s, RunOptions::default()).expect("runs")
}

/// Mean forward speed of the centre of mass between `t0` and `t1` (m/s).
fn mean_speed(r: &Report, t0: f64, t1: f64) -> f64 {
    let inside: Vec<_> = r
        .samples
        .iter()
        .filter(|s| s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9)
        .collect();
    let (a, b) = (inside[0], inside[inside.len() - 1]);
    (b.com[0] - a.com[0]) / (b.t - a.t)
}

fn tracks(character: &str, gait: &str, speeds: &[f64]) {
    for &v in speeds {
        let r = report(character, gait, &[(0.0, v)], 15.0);
        assert!(
            !r.fell,
            "{character} {gait} at {v} m/s fell at {:?} s",
            r.fall_time
        );
        let mean = mean_speed(&r, 10.0, 15.0);
        println!("{character} {gait}: command {v:5.2} m/s, last 5 s {mean:6.3} m/s");
        assert!(
            (mean - v).abs() <= 0.1,
            "{character} {gait}: command {v} m/s, mean {mean} m/s"
        );
    }
}

const SPEEDS: [f64; 5] = [-0.5, 0.0, 0.5, 1.0, 1.5];

#[test]
fn biped7_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("biped7", "in_place", &SPEEDS);
}

#[test]
fn human16_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("human16", "in_place", &SPEEDS);
}

#[test]
fn biped7_walk_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("biped7", "walk", &SPEEDS);
}

#[test]
fn human16_walk_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("human16", "walk", &SPEEDS);
}

/// Speeds the walks were not tuned on.
#[test]
fn the_walks_track_speeds_between_the_tuned_ones() {
    for character in ["biped7", "human16"] {
        tracks(character, "walk", &[-0.25, 0.25, 0.65, 0.75, 1.25]);
    }
}

/// human16's walk steps with its slow gait for slow commands, and walks again once asked for a
/// walking speed.
#[test]
fn human16_walk_hands_slow_commands_over_and_takes_them_back() {
    let r = report("human16", "walk", &[(5.0, 0.2), (25.0, 1.2)], 40.0);
    assert!(!r.fell, "fell at {:?} s", r.fall_time);
    let gait_at = |t: f64| {
        r.samples
            .iter()
            .find(|s| s.t >= t - 1e-9)
            .map(|s| s.gait.clone())
    };
    assert_eq!(gait_at(4.0).as_deref(), Some("walk"));
    assert_eq!(gait_at(20.0).as_deref(), Some("in_place"));
    assert_eq!(gait_at(39.0).as_deref(), Some("walk"));
    for (v, end) in [(0.2, 25.0), (1.2, 40.0)] {
        let mean = mean_speed(&r, end - 5.0, end);
        assert!((mean - v).abs() <= 0.1, "{v} m/s asked: {mean} m/s");
    }
}

/// Regression: human16 used to fall when asked for 0.5 m/s at some moments of its step (the
/// shipped speed_command scenario at t = 5 s). The command may come at any moment: to the
/// stepping gait at rest, and to the walk walking at its own pace.
#[test]
fn a_command_at_any_moment_of_the_step_is_followed() {
    for (character, gait, from) in [
        ("biped7", "in_place", Some(0.0)),
        ("human16", "in_place", Some(0.0)),
        ("biped7", "walk", None),
        ("human16", "walk", None),
    ] {
        for k in 0..10 {
            let t = 5.0 + 0.1 * f64::from(k);
            let commands: Vec<_> = from
                .map(|v| (0.0, v))
                .into_iter()
                .chain([(t, 0.5)])
                .collect();
            let r = report(character, gait, &commands, 20.0);
            assert!(
                !r.fell,
                "{character} {gait}: 0.5 m/s asked at {t} s: fell at {:?}",
                r.fall_time
            );
            let mean = mean_speed(&r, 15.0, 20.0);
            assert!(
                (mean - 0.5).abs() <= 0.1,
                "{character} {gait} at {t} s: {mean} m/s"
            );
        }
    }
}

#[test]
fn commands_can_change_at_any_time() {
    // 15 s segments, up and down again.
    let plan = [0.5, 1.0, 1.5, 1.0, 0.0, 0.5];
    for (character, gait) in [
        ("biped7", "in_place"),
        ("human16", "in_place"),
        ("biped7", "walk"),
        ("human16", "walk"),
    ] {
        let commands: Vec<(f64, f64)> = plan
            .iter()
            .enumerate()
            .map(|(i, &v)| (15.0 * i as f64, v))
            .collect();
        let r = report(character, gait, &commands, 15.0 * plan.len() as f64);
        for (i, &v) in plan.iter().enumerate() {
            let end = 15.0 * (i + 1) as f64;
            if r.fell {
                println!(
                    "{character} {gait}: segment {i} ({v} m/s) mean {:.3}",
                    mean_speed(&r, end - 5.0, end)
                );
            }
        }
        assert!(!r.fell, "{character} {gait} fell at {:?} s", r.fall_time);
        for (i, &v) in plan.iter().enumerate() {
            let end = 15.0 * (i + 1) as f64;
            let mean = mean_speed(&r, end - 5.0, end);
            println!("{character} {gait}: segment {i}, command {v} m/s, last 5 s {mean:.3} m/s");
            assert!(
                (mean - v).abs() <= 0.1,
                "{character} {gait} segment {i}: {mean} vs {v}"
            );
        }
    }
}

/// Asked for 1.0 m/s, biped7's walk walks it at no more than the authors' demo's mechanical cost
/// of transport (0.465; 0.423 over 60 s). (human16's walk hands 1.0 m/s to its stepping gait,
/// which costs 1.01: see its gait file.)
#[test]
fn biped7_walk_at_1_m_s_costs_no_more_than_the_demo() {
    let r = report("biped7", "walk", &[(0.0, 1.0)], 60.0);
    assert!(!r.fell, "fell at {:?}", r.fall_time);
    let mean = mean_speed(&r, 55.0, 60.0);
    let cot = r.cost_of_transport.expect("it walked");
    println!("biped7 walk at 1.0 m/s: {mean:.3} m/s, cost of transport {cot:.3}");
    assert_eq!(r.final_gait, "walk", "it walked with its walk");
    assert!((mean - 1.0).abs() <= 0.1, "{mean} m/s");
    assert!(cot <= 0.465, "cost of transport {cot}");
}

/// Without a command a speed-taking gait aims at its cruise speed; a command stands across gait
/// switches, also through a gait that does not take it.
#[test]
fn a_command_stands_across_gait_switches() {
    use simbicon::{Character, ControlMode, Controller, Gait};
    let biped = Character::builtin("biped7").expect("biped7");
    let gait = |name: &str| Gait::builtin_for("biped7", name).expect("builtin");
    let mut c = Controller::new(&biped, gait("walk"), ControlMode::Servo).expect("binds");
    assert_eq!(c.desired_speed(), c.gait().speed.cruise);
    assert!(c.gait().speed.cruise > 1.0, "the walk cruises near 1 m/s");
    c.set_gait(&biped, gait("in_place")).expect("in place");
    assert_eq!(c.desired_speed(), 0.0, "stepping in place cruises at 0");
    assert!(c.set_desired_speed(0.5));
    c.set_gait(&biped, gait("run")).expect("run");
    assert!(!c.set_desired_speed(0.7), "the run takes no speed");
    c.set_gait(&biped, gait("walk")).expect("walk");
    assert_eq!(c.desired_speed(), 0.7);
}

/// biped7's walk follows 0.5 and 1.0 m/s within 0.15 m/s over random ground of +-0.06 m (8
/// seeds), 5 degrees up and 10 degrees down, and 1.5 m/s 5 degrees up: downhill the torso
/// leans back against the speed error (without, it ran at 1.4-1.6 m/s asked for 0.5 or 1.0).
/// (1.5 m/s: on random ground 7 of 8 seeds, 10 degrees down from 2 of 3 starts.)
#[test]
fn biped7_walk_follows_commands_on_uneven_ground() {
    follows_on_uneven_ground("biped7", &[0.5, 1.0], &[0.5, 1.0, 1.5], &[0.5, 1.0]);
}

/// human16's walk follows 1.0 and 1.5 m/s within 0.15 m/s over random ground of +-0.06 m (8
/// seeds), and 0.5 and 1.0 m/s 5 degrees up. (Asked for 0.5 m/s, its stepping gait stops at
/// a bump of seed 5; 1.5 m/s up 5 degrees makes 1.12 m/s; 10 degrees down it runs away.)
#[test]
fn human16_walk_follows_commands_on_uneven_ground() {
    follows_on_uneven_ground("human16", &[1.0, 1.5], &[0.5, 1.0], &[]);
}

/// `character`'s walk asked for each of `random` over random ground of +-0.06 m (seeds 1-8),
/// each of `uphill` 5 degrees up and each of `downhill` 10 degrees down: the last 5 s of 15 s
/// within 0.15 m/s.
fn follows_on_uneven_ground(character: &str, random: &[f64], uphill: &[f64], downhill: &[f64]) {
    let ground = |seed: u64| {
        format!(
            "seed = {seed}\n[terrain]\nkind = \"random\"\nstart = 2.0\nmax_height = 0.06\n\
             min_length = 0.5\nmax_length = 1.0\n"
        )
    };
    let mut cases: Vec<(String, f64)> = Vec::new();
    for &v in random {
        cases.extend((1..=8).map(|seed| (ground(seed), v)));
    }
    let slope = |deg: f64| format!("[terrain]\nkind = \"slope\"\nstart = 2.0\nangle_deg = {deg}\n");
    cases.extend(uphill.iter().map(|&v| (slope(5.0), v)));
    cases.extend(downhill.iter().map(|&v| (slope(-10.0), v)));
    for (terrain, v) in cases {
        // `seed` and `[terrain]` first: the command's table would take the seed.
        let text = format!(
            "duration = 15.0\ncharacter = \"{character}\"\ngait = \"walk\"\n\
             sample_interval = 0.1\n{terrain}[[command]]\ntime = 0.0\nspeed = {v}\n"
        );
        let s = Scenario::from_toml("ground.toml", &text, Path::new(".")).expect("scenario");
        let r = run(&s, RunOptions::default()).expect("runs");
        assert!(
            !r.fell,
            "{character}: {v} m/s over {terrain}: fell at {:?}",
            r.fall_time
        );
        let mean = mean_speed(&r, 10.0, 15.0);
        assert!(
            (mean - v).abs() <= 0.15,
            "{character}: {v} m/s over {terrain}: {mean} m/s"
        );
    }
}
