//! The simulation's tests: inputs, terrain, rebuilds, and the timeline.

use super::*;
use crate::sim::timeline::{KEYFRAME_SECONDS, WINDOW_SECONDS};

#[test]
fn a_push_changes_the_velocity() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    for _ in 0..240 {
        sim.step().expect("step");
    }
    let v0 = sim.center_of_mass().1.x;
    let link = sim.walker.biped().character().push_link;
    sim.push(link, DVec2::new(300.0, 0.0), 0.2);
    for _ in 0..48 {
        sim.step().expect("step");
    }
    let v1 = sim.center_of_mass().1.x;
    assert!(v1 > v0 + 0.3, "velocity {v0} -> {v1}");
}

#[test]
fn dragging_moves_the_body_and_letting_go_ends_it() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let head = sim.walker.biped().body("head").expect("head");
    let p = sim.world.body_center(head).expect("c");
    assert!(sim.begin_drag(p));
    for i in 0..240 {
        sim.drag_to(p + DVec2::new(0.002 * f64::from(i), 0.0));
        sim.step().expect("step");
    }
    let moved = sim.world.body_center(head).expect("c").x - p.x;
    assert!(moved > 0.2, "head moved {moved} m");
    sim.end_drag();
    assert!(sim.drag.is_none());
    assert!(!sim.world.has_non_finite());
}

#[test]
fn terrain_changes_live() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    sim.set_terrain(
        Terrain::Slope {
            start: 1.0,
            angle_deg: 10.0,
        },
        0,
    )
    .expect("slope");
    assert!(height_at(&sim.outline, 5.0) > 0.5);
    sim.step().expect("step");
    let balls_before = sim.projectiles.len();
    sim.throw_ball(DVec2::new(2.0, 1.0), DVec2::new(-5.0, 0.0), 0.1, 2.0)
        .expect("ball");
    assert_eq!(sim.projectiles.len(), balls_before + 1);
}

#[test]
fn a_hard_throw_hits_the_character_instead_of_passing_through() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    sim.step().expect("step");
    let (com, _) = sim.center_of_mass();
    // 200 m/s: 0.8 m a step, more than a thigh or the pelvis is wide.
    sim.throw_ball(
        com + DVec2::new(3.0, 0.0),
        DVec2::new(-200.0, 0.0),
        0.05,
        0.5,
    )
    .expect("ball");
    let ball = *sim.projectiles.last().expect("thrown");
    assert_eq!(sim.world.is_bullet(ball), Ok(true));
    for _ in 0..24 {
        sim.step().expect("step");
    }
    let x = sim.world.body_position(ball).expect("ball").x;
    assert!(x > com.x - 0.2, "the ball went through the body to {x} m");
}

/// Walks `sim` until its centre of mass is past `x` (m); panics after `limit` seconds.
fn walk_past(sim: &mut Sim, x: f64, limit: f64) {
    while sim.center_of_mass().0.x < x {
        sim.step().expect("step");
        assert!(
            sim.world.time() < limit && sim.fell_at.is_none(),
            "walked to {x} m"
        );
    }
}

/// How far the lower ankle is above the ground under it (m).
fn ankle_clearance(sim: &Sim) -> f64 {
    let ankles = sim.walker.observation().ankles;
    ankles
        .iter()
        .map(|a| a.y - height_at(&sim.outline, a.x))
        .fold(f64::MAX, f64::min)
}

#[test]
fn a_terrain_change_after_30_m_lays_the_feature_ahead_of_the_character() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    walk_past(&mut sim, 30.0, 60.0);
    // First a step up where it walks, then a slope from there: each laid from the ground
    // under the character.
    let x = sim.center_of_mass().0.x;
    sim.set_terrain(
        Terrain::Step {
            start: 1.5,
            height: 0.1,
        },
        0,
    )
    .expect("step");
    assert!(
        height_at(&sim.outline, x).abs() < 1e-12,
        "flat where it stands"
    );
    assert!(
        (height_at(&sim.outline, x + 1.6) - 0.1).abs() < 1e-12,
        "the step 1.5 m ahead"
    );
    assert!(height_at(&sim.outline, x + 1.4).abs() < 1e-12);
    walk_past(&mut sim, x + 4.0, 70.0);
    let x = sim.center_of_mass().0.x;
    let under = height_at(&sim.outline, x);
    assert!((under - 0.1).abs() < 1e-12, "on top of the step: {under} m");
    sim.set_terrain(
        Terrain::Slope {
            start: 1.0,
            angle_deg: -5.0,
        },
        0,
    )
    .expect("slope");
    assert!(
        (height_at(&sim.outline, x) - under).abs() < 1e-12,
        "the same height under it"
    );
    let drop = under - height_at(&sim.outline, x + 3.0);
    assert!(
        (drop - 2.0 * 5f64.to_radians().tan()).abs() < 1e-9,
        "down from 1 m ahead"
    );
    // Neither buried nor dropped: the feet stay on the ground as it walks on.
    for _ in 0..240 {
        sim.step().expect("step");
        let c = ankle_clearance(&sim);
        assert!(c > -0.02 && c < 0.5, "ankle clearance {c} m");
    }
    assert!(sim.fell_at.is_none());
    // Standing up keeps the ground where it was laid.
    let outline = sim.outline.clone();
    sim.stand_up().expect("stand up");
    let x = sim.center_of_mass().0.x;
    for d in -10..=10 {
        let at = x + f64::from(d);
        let (now, before) = (height_at(&sim.outline, at), height_at(&outline, at));
        assert!(
            (now - before).abs() < 1e-9,
            "at {at} m: {now} against {before}"
        );
    }
}

#[test]
fn the_history_keeps_the_commanded_speed_and_restarts_for_another_joint() {
    let settings = Settings {
        gait: "in_place".to_string(),
        ..Settings::default()
    };
    let mut sim = Sim::new(settings, 0.0).expect("sim");
    assert!(sim.set_desired_speed(0.8), "in_place takes a speed");
    for _ in 0..60 {
        sim.step().expect("step");
    }
    assert!(sim.history.iter().all(|h| h.commanded == 0.8));
    let knee = sim.walker.biped().character().joints.len() - 2;
    sim.watch_joint(knee);
    assert!(sim.history.is_empty(), "no line joins two joints' values");
    sim.step().expect("step");
    assert_eq!(sim.history.len(), 1);
    // A gait that takes no speed plots no command.
    sim.set_gait("run").expect("run");
    sim.step().expect("step");
    assert!(sim.history.back().is_some_and(|h| h.commanded.is_nan()));
}

#[test]
fn saved_settings_read_back_as_a_scenario() {
    let settings = Settings {
        terrain: Terrain::Stairs {
            start: 1.5,
            rise: 0.1,
            run: 0.3,
            count: 10,
        },
        gait: "in_place".into(),
        leg_scale: 1.1,
        body_scale: 0.8,
        ..Settings::default()
    };
    let text = settings.to_scenario_toml(12.0).expect("writes");
    let s = scenario::Scenario::from_toml("saved.toml", &text, std::path::Path::new("."))
        .expect("a valid scenario");
    assert_eq!(s.terrain, settings.terrain);
    assert_eq!(s.gait.name, "in_place");
    assert_eq!(s.duration, 12.0);
    assert_eq!(s.substeps, settings.substeps);
    assert_eq!(s.reshaping, [1.1, 1.0, 0.8]);
    // And back: the same settings, the same body.
    let again = Settings::from_scenario(&s, &s.character_name, &s.gait_name);
    assert_eq!(
        (again.leg_scale, again.torso_mass_scale, again.body_scale),
        (1.1, 1.0, 0.8)
    );
    let sim = Sim::new(again, 0.0).expect("sim");
    assert_eq!(sim.walker.biped().character(), &s.character);
}

#[test]
fn body_proportions_rebuild_the_character() {
    let normal = Sim::new(Settings::default(), 0.0).expect("sim");
    let long = Sim::new(
        Settings {
            leg_scale: 1.2,
            torso_mass_scale: 1.3,
            ..Settings::default()
        },
        0.0,
    )
    .expect("sim");
    let pelvis = |s: &Sim| {
        s.world
            .body_center(s.walker.biped().body("pelvis").expect("pelvis"))
            .expect("c")
            .y
    };
    assert!(
        pelvis(&long) > pelvis(&normal) + 0.15,
        "{} vs {}",
        pelvis(&long),
        pelvis(&normal)
    );
    let mass = |s: &Sim| s.walker.biped().character().total_mass();
    assert!(mass(&long) > mass(&normal));
    // A smaller body: 0.8 times as tall, 0.512 times as heavy, and it walks.
    let mut small = Sim::new(
        Settings {
            body_scale: 0.8,
            ..Settings::default()
        },
        0.0,
    )
    .expect("sim");
    assert!((mass(&small) - 0.512 * mass(&normal)).abs() < 1e-9);
    assert!((pelvis(&small) - 0.8 * pelvis(&normal)).abs() < 0.02);
    while small.world.time() < 10.0 {
        small.step().expect("step");
    }
    assert!(small.fell_at.is_none() && small.center_of_mass().0.x > 6.0);
}

#[test]
fn stand_up_after_a_fall() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let link = sim.walker.biped().character().push_link;
    sim.push(link, DVec2::new(3000.0, 0.0), 0.3);
    for _ in 0..720 {
        sim.step().expect("step");
    }
    assert!(sim.fell_at.is_some());
    let x = sim.center_of_mass().0.x;
    sim.stand_up().expect("stand up");
    assert!(sim.fell_at.is_none());
    assert!((sim.center_of_mass().0.x - x).abs() < 0.2);
}

/// Steps `sim` `n` times.
fn run(sim: &mut Sim, n: usize) {
    for _ in 0..n {
        sim.step().expect("step");
    }
}

/// Steps in `seconds` at the default time step.
fn steps(seconds: f64) -> u64 {
    (seconds / scenario::DEFAULT_TIME_STEP).round() as u64
}

#[test]
fn scrubbing_back_5_s_and_forth_again_comes_back_to_the_same_bits() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let link = sim.walker.biped().character().push_link;
    run(&mut sim, steps(8.0) as usize);
    sim.push(link, DVec2::new(250.0, 0.0), 0.2);
    run(&mut sim, steps(3.0) as usize);
    let head = sim.step_count;
    let (hash, x) = (sim.world.state_hash(), sim.center_of_mass().0.x);
    // Back 5 s, to a moment between keyframes and before the push.
    sim.seek(head - steps(5.0)).expect("seek back");
    assert_eq!(sim.step_count, head - steps(5.0));
    assert!(
        sim.center_of_mass().0.x < x - 3.0,
        "back where it was 5 s ago"
    );
    assert!(sim.replaying(), "the recorded push is still to come");
    assert_eq!(sim.timeline_span().1, head);
    // Forward to the present: the same state, the push replayed at its step.
    sim.seek(head).expect("seek forward");
    assert_eq!(sim.world.state_hash(), hash);
    let finished = sim.take_finished().expect("back at the present");
    assert!(finished.matches() && !finished.end.pause);
    assert!(!sim.replaying());
    // The log holds the push once.
    assert_eq!(sim.recording().inputs.len(), 1);
}

#[test]
fn continuing_from_a_rewind_drops_the_recorded_future() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let link = sim.walker.biped().character().push_link;
    run(&mut sim, steps(6.0) as usize);
    sim.push(link, DVec2::new(250.0, 0.0), 0.2);
    run(&mut sim, steps(6.0) as usize);
    let head = sim.step_count;
    let hash = sim.world.state_hash();
    sim.seek(head - steps(8.0)).expect("seek");
    sim.continue_from_here();
    assert!(!sim.replaying());
    assert!(sim.recording().inputs.is_empty(), "the push is forgotten");
    run(&mut sim, steps(8.0) as usize);
    assert_eq!(sim.step_count, head);
    assert_ne!(sim.world.state_hash(), hash, "no push this time");
    // A person acting after a rewind drops the future too.
    sim.seek(head - steps(2.0)).expect("seek");
    assert!(sim.replaying());
    sim.throw_ball(DVec2::new(2.0, 1.0), DVec2::new(-5.0, 0.0), 0.1, 1.0)
        .expect("throw");
    assert!(!sim.replaying());
    assert_eq!(sim.timeline_span().1, sim.step_count);
}

#[test]
fn keyframes_cover_the_last_30_s_and_no_more() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    run(&mut sim, steps(100.0) as usize);
    let (first, head) = sim.timeline_span();
    let reach = (head - first) as f64 * scenario::DEFAULT_TIME_STEP;
    assert!(
        (WINDOW_SECONDS..WINDOW_SECONDS + KEYFRAME_SECONDS).contains(&reach),
        "{reach} s"
    );
    let kept = sim.timeline.keyframes.len();
    assert_eq!(kept, (WINDOW_SECONDS / KEYFRAME_SECONDS) as usize + 1);
    // The oldest moment can be reached, and seeking before it stops there.
    sim.seek(0).expect("seek");
    assert_eq!(sim.step_count, first);
}

#[test]
fn a_session_of_every_kind_of_input_replays_to_the_same_bits() {
    let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let head = sim.walker.biped().body("head").expect("head");
    run(&mut sim, 240);
    let p = sim.world.body_center(head).expect("c");
    assert!(sim.begin_drag(p));
    for i in 1..=60 {
        sim.drag_to(p + DVec2::new(0.004 * f64::from(i), 0.0));
        sim.drag_to(p + DVec2::new(0.004 * f64::from(i), 0.0));
        sim.step().expect("step");
    }
    sim.end_drag();
    sim.set_gait("in_place").expect("gait");
    sim.set_desired_speed(0.6);
    run(&mut sim, 120);
    let mut edited = sim.walker.controller().gait().clone();
    edited.states[0].com_velocity_gain += 0.05;
    sim.set_gait_table(edited).expect("edited gait");
    sim.set_terrain(
        Terrain::Step {
            start: 1.0,
            height: 0.05,
        },
        3,
    )
    .expect("terrain");
    sim.throw_box(DVec2::new(3.0, 1.0), DVec2::new(-6.0, 0.0), 0.1, 1.0)
        .expect("box");
    sim.set_stepping(1.0 / 300.0, 3).expect("stepping");
    run(&mut sim, 200);
    sim.set_control(ControlMode::Servo);
    sim.stand_up().expect("stand up");
    let settings = Settings {
        leg_scale: 1.1,
        ..sim.settings.clone()
    };
    sim.apply_settings(settings).expect("settings");
    run(&mut sim, 100);
    sim.reset().expect("reset");
    run(&mut sim, 50);
    let recording = sim.recording();
    assert_eq!(
        recording
            .inputs
            .iter()
            .filter(|t| matches!(t.input, Input::DragTo { .. }))
            .count(),
        60,
        "a drag to where it already is is not logged"
    );
    let text = recording.to_toml().expect("writes");
    let read = crate::Recording::from_toml("session.toml", &text).expect("reads");
    // The same inputs (the edited gait's source now names the session file) write the same.
    assert_eq!(read.inputs.len(), recording.inputs.len());
    assert_eq!(read.to_toml().expect("writes"), text);
    let again = Sim::replay(&read).expect("replays");
    assert_eq!(again.world.state_hash(), sim.world.state_hash());
    assert_eq!(again.settings, sim.settings);
    assert_eq!(again.step_count, sim.step_count);
}

#[test]
fn a_replay_whose_input_does_nothing_stops_with_an_error() {
    let sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let mut recording = sim.recording();
    recording.steps = 10;
    recording.inputs.push(Timed {
        step: 5,
        input: Input::Push {
            link: 99,
            force: DVec2::X,
            duration: 0.1,
        },
    });
    let e = Sim::replay(&recording).err().expect("an error");
    assert!(e.to_string().contains("step 5"), "{e}");
    assert!(e.to_string().contains("did nothing"), "{e}");
}
