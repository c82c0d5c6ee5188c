//! What a report says about the body: joint angles and the torso's angle per sample, the share
//! of the time in flight.

use std::path::Path;

use scenario::{Report, RunOptions, Scenario, run};

/// An 8 s run of `character` with `gait`, and the scenario's joint names.
fn report(character: &str, gait: &str, extra: &str) -> (Report, Vec<String>) {
    let text = format!("duration = 8.0\ncharacter = \"{character}\"\ngait = \"{gait}\"\n{extra}");
    let s = Scenario::from_toml("report.toml", &text, Path::new(".")).expect("scenario");
    let names = s.character.joints.iter().map(|j| j.name.clone()).collect();
    (run(&s, RunOptions::default()).expect("run"), names)
}

#[test]
fn samples_name_every_joint_and_hold_the_torso_near_upright_while_walking() {
    for character in ["biped7", "human16"] {
        let (r, names) = report(character, "walk", "");
        assert!(!r.fell, "{character} fell");
        for s in &r.samples {
            let mut keys: Vec<&String> = s.joints.keys().collect();
            let mut expected: Vec<&String> = names.iter().collect();
            keys.sort();
            expected.sort();
            assert_eq!(keys, expected, "{character} at {} s", s.t);
            assert!(
                s.torso_angle.abs() < 0.35,
                "{character}: torso at {} rad",
                s.torso_angle
            );
        }
        // A walk bends its knees (knee angles are negative: flexion) at some point of the step.
        let deepest = r
            .samples
            .iter()
            .map(|s| s.joints["left_knee"])
            .fold(f64::INFINITY, f64::min);
        assert!(
            deepest < -0.3,
            "{character}'s knee bends to {deepest} rad at most"
        );
        // A walk always has a foot on the ground.
        assert!(
            r.flight_fraction < 0.005,
            "{character} walk: flight {}",
            r.flight_fraction
        );
    }
}

#[test]
fn a_run_spends_time_in_flight_and_a_fall_turns_the_torso_over() {
    let (run, _) = report("biped7", "run", "");
    assert!(!run.fell);
    assert!(
        run.flight_fraction > 0.05 && run.flight_fraction < 0.5,
        "biped7 run: flight {}",
        run.flight_fraction
    );
    let (pushed, _) = report(
        "biped7",
        "walk",
        "[[push]]\ntime = 2.0\nforce = [2000.0, 0.0]\nduration = 0.4\n",
    );
    let fall = pushed
        .fall_time
        .expect("a 2000 N push for 0.4 s fells biped7");
    let after = pushed.samples.iter().filter(|s| s.t > fall + 0.5);
    assert!(
        after.clone().count() > 0 && after.clone().all(|s| s.torso_angle.abs() > 1.0),
        "the torso is not over after the fall"
    );
}
