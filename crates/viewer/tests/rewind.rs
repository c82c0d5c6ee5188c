//! Rewind and replay, driven through the viewer's UI with egui_kittest: scrub back 5 s and
//! play on (the recorded push happens again, the present comes back bit for bit) or continue
//! from there (it does not); save the session and replay it headless and in the viewer.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use viewer::{Recording, Settings, Sim, ViewerApp, egui};

const DT: f64 = 1.0 / 60.0;
/// Simulated seconds per real second, as the "speed x" slider sets it: fewer frames to draw.
const RATE: f64 = 4.0;

fn harness() -> Harness<'static, ViewerApp> {
    let sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let mut app = ViewerApp::new(sim);
    app.run.rate = RATE;
    Harness::builder()
        .with_size(egui::Vec2::new(1280.0, 800.0))
        .build_ui_state(|ui, app: &mut ViewerApp| app.ui(ui, DT), app)
}

/// Frames that simulate `seconds`.
fn frames(seconds: f64) -> usize {
    (seconds / (DT * RATE)).round() as usize
}

/// Steps in `seconds` at the default time step.
fn steps(seconds: f64) -> u64 {
    (seconds / scenario::DEFAULT_TIME_STEP).round() as u64
}

/// Walks 7 s, pushes forwards (the arrow key), walks about 3 s more and pauses; returns the
/// step and the state hash then.
fn walk_push_and_pause(h: &mut Harness<'static, ViewerApp>) -> (u64, u64) {
    h.run_steps(frames(7.0));
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(frames(3.0));
    h.get_by_label("Pause").click();
    h.run_steps(1);
    assert!(h.state().run.paused);
    let sim = &h.state().sim;
    (sim.step_count, sim.world.state_hash())
}

/// Moves the timeline slider back by `seconds` with the keyboard (0.25 s a key press).
fn scrub_back(h: &mut Harness<'static, ViewerApp>, seconds: f64) {
    h.query_all_by_label("timeline s")
        .next()
        .expect("the timeline slider")
        .focus();
    for _ in 0..(seconds / viewer::TIMELINE_STEP).round() as usize {
        h.key_press(egui::Key::ArrowLeft);
        h.run_steps(1);
    }
}

#[test]
fn scrub_back_5_s_then_play_on_or_continue_from_there() {
    let mut h = harness();
    let (now, present) = walk_push_and_pause(&mut h);
    let x_then = h.state().sim.center_of_mass().0.x;
    scrub_back(&mut h, 5.0);
    {
        let app = h.state();
        assert_eq!(app.sim.step_count, now - steps(5.0), "5 s back");
        assert!(app.run.paused, "scrubbing pauses");
        assert!(app.sim.replaying());
        assert!(app.sim.center_of_mass().0.x < x_then - 3.0);
    }
    // Played on, the recorded push happens again and the present comes back, bit for bit.
    h.get_by_label("Play").click();
    for _ in 0..frames(6.0) {
        if h.state().sim.step_count >= now {
            break;
        }
        h.run_steps(1);
    }
    assert_eq!(h.state().sim.step_count, now, "played back to the present");
    assert_eq!(h.state().sim.world.state_hash(), present);
    assert!(!h.state().sim.replaying());
    h.run_steps(1);
    assert!(
        h.query_by_label_contains("back at the present").is_some(),
        "the status bar says so"
    );
    // Back again, and continue from there: the push is forgotten.
    h.get_by_label("Pause").click();
    h.run_steps(1);
    let now = h.state().sim.step_count;
    assert!(now >= steps(10.0));
    scrub_back(&mut h, 5.0);
    assert_eq!(h.state().sim.step_count, now - steps(5.0));
    h.get_by_label("Continue from here").click();
    h.run_steps(1);
    assert!(!h.state().run.paused, "continuing plays");
    assert!(!h.state().sim.replaying());
    assert!(
        h.state().sim.recording().inputs.is_empty(),
        "the push at 7 s is no longer in the session"
    );
}

#[test]
fn a_saved_session_replays_headless_and_in_the_viewer_to_the_same_state() {
    let dir = std::env::temp_dir().join(format!("biped2d-rewind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("session.toml");
    let mut h = harness();
    let (now, hash) = walk_push_and_pause(&mut h);
    h.state_mut().files.path = file.display().to_string();
    h.get_by_label("Save session").click();
    h.run_steps(1);
    let recording = Recording::from_file(&file).expect("the saved session reads");
    assert_eq!(recording.steps, now);
    let headless = Sim::replay(&recording).expect("replays");
    assert_eq!(headless.world.state_hash(), hash, "headless, the same bits");
    // Opened in the viewer, it plays from the start and pauses at its end.
    h.get_by_label("Reset").click();
    h.run_steps(frames(1.0));
    h.get_by_label("Open session").click();
    h.run_steps(1);
    assert_eq!(h.state().sim.step_count, 0);
    h.get_by_label("Play").click();
    h.run_steps(1);
    assert!(!h.state().run.paused);
    for _ in 0..frames(12.0) {
        if h.state().run.paused {
            break;
        }
        h.run_steps(1);
        assert!(h.state().sim.step_count <= now, "it stops at the end");
    }
    assert_eq!(h.state().sim.step_count, now);
    assert_eq!(h.state().sim.world.state_hash(), hash);
    h.run_steps(1);
    assert!(
        h.query_by_label_contains("the same state as recorded")
            .is_some()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_panels_follow_the_ground_back_and_forth_in_time() {
    let mut h = harness();
    h.run_steps(frames(1.0));
    h.get_by_label("slope").click();
    h.run_steps(frames(2.0));
    h.get_by_label("Pause").click();
    h.run_steps(1);
    assert_eq!(h.state().terrain.kind, viewer::TerrainKind::Slope);
    scrub_back(&mut h, 2.5);
    assert_eq!(
        h.state().sim.settings.terrain,
        scenario::Terrain::Flat,
        "back before the slope"
    );
    assert_eq!(h.state().terrain.kind, viewer::TerrainKind::Flat);
    h.get_by_label("Play").click();
    h.run_steps(frames(3.0));
    assert!(!h.state().sim.replaying());
    assert_eq!(h.state().terrain.kind, viewer::TerrainKind::Slope);
}

#[test]
fn scrubbed_to_the_oldest_moment_the_timeline_stays_there() {
    let mut h = harness();
    h.run_steps(frames(3.1));
    h.get_by_label("Pause").click();
    h.run_steps(1);
    // Far past the oldest keyframe (the start): the slider stops at its end, and stays put.
    scrub_back(&mut h, 5.0);
    let at = h.state().sim.step_count;
    h.run_steps(5);
    assert_eq!(
        h.state().sim.step_count,
        at,
        "no change is read from a clamped value"
    );
    assert!(at <= steps(0.25), "at the start: step {at}");
}
