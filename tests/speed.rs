//! Speed commands: the stepping-in-place gaits take a desired speed (scenario `command.speed`,
//! the viewer's slider) and track it. Figure: the mean speed over the last 5 s of a 15 s segment
//! is within 0.1 m/s of the command, at the default time step.

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

/// Runs `character` stepping in place with speed commands `(time, speed)` for `duration` s.
fn report(character: &str, commands: &[(f64, f64)], duration: f64) -> Report {
    let mut text = format!(
        "duration = {duration}\ncharacter = \"{character}\"\ngait = \"in_place\"\nsample_interval = 0.1\n"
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

fn tracks(character: &str, speeds: &[f64]) {
    for &v in speeds {
        let r = report(character, &[(0.0, v)], 15.0);
        assert!(
            !r.fell,
            "{character} at {v} m/s fell at {:?} s",
            r.fall_time
        );
        let mean = mean_speed(&r, 10.0, 15.0);
        println!("{character}: command {v:5.2} m/s, last 5 s {mean:6.3} m/s");
        assert!(
            (mean - v).abs() <= 0.1,
            "{character}: command {v} m/s, mean {mean} m/s"
        );
    }
}

#[test]
fn biped7_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("biped7", &[-0.5, 0.0, 0.5, 1.0, 1.5]);
}

#[test]
fn human16_tracks_speeds_from_minus_half_to_one_and_a_half() {
    tracks("human16", &[-0.5, 0.0, 0.5, 1.0, 1.5]);
}

/// Regression: human16 used to fall when asked for 0.5 m/s at some moments of its step (the
/// shipped speed_command scenario at t = 5 s). The command may come at any moment.
#[test]
fn a_command_at_any_moment_of_the_step_is_followed() {
    for character in ["biped7", "human16"] {
        for k in 0..10 {
            let t = 5.0 + 0.1 * f64::from(k);
            let r = report(character, &[(0.0, 0.0), (t, 0.5)], 20.0);
            assert!(
                !r.fell,
                "{character}: 0.5 m/s asked at {t} s: fell at {:?}",
                r.fall_time
            );
            let mean = mean_speed(&r, 15.0, 20.0);
            assert!(
                (mean - 0.5).abs() <= 0.1,
                "{character} at {t} s: {mean} m/s"
            );
        }
    }
}

#[test]
fn commands_can_change_at_any_time() {
    // 15 s segments, up and down again.
    let plan = [0.5, 1.0, 1.5, 1.0, 0.0, 0.5];
    for character in ["biped7", "human16"] {
        let commands: Vec<(f64, f64)> = plan
            .iter()
            .enumerate()
            .map(|(i, &v)| (15.0 * i as f64, v))
            .collect();
        let r = report(character, &commands, 15.0 * plan.len() as f64);
        for (i, &v) in plan.iter().enumerate() {
            let end = 15.0 * (i + 1) as f64;
            if r.fell {
                println!(
                    "{character}: segment {i} ({v} m/s) mean {:.3}",
                    mean_speed(&r, end - 5.0, end)
                );
            }
        }
        assert!(!r.fell, "{character} fell at {:?} s", r.fall_time);
        for (i, &v) in plan.iter().enumerate() {
            let end = 15.0 * (i + 1) as f64;
            let mean = mean_speed(&r, end - 5.0, end);
            println!("{character}: segment {i}, command {v} m/s, last 5 s {mean:.3} m/s");
            assert!(
                (mean - v).abs() <= 0.1,
                "{character} segment {i}: {mean} vs {v}"
            );
        }
    }
}
