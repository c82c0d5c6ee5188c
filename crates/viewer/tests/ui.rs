//! The real viewer UI driven headless with egui_kittest: buttons, keys, the canvas.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use viewer::{Settings, Sim, TerrainKind, ViewerApp};

const DT: f64 = 1.0 / 60.0;

fn harness() -> Harness<'static, ViewerApp> {
    harness_of_height(800.0)
}

/// A window `height` points high: a tall one shows the whole panel, whose lower sections are
/// otherwise scrolled out of sight (where a click would miss them).
fn harness_of_height(height: f32) -> Harness<'static, ViewerApp> {
    let sim = Sim::new(Settings::default(), 0.0).expect("sim");
    Harness::builder()
        .with_size(egui::Vec2::new(1280.0, height))
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui, DT),
            ViewerApp::new(sim),
        )
}

use viewer::egui;

#[test]
fn pause_button_pauses_and_plays() {
    let mut h = harness();
    h.run_steps(2);
    assert!(!h.state().run.paused);
    let t0 = h.state().sim.world.time();
    h.get_by_label("Pause").click();
    h.run_steps(3);
    assert!(h.state().run.paused);
    let t1 = h.state().sim.world.time();
    h.run_steps(5);
    assert_eq!(h.state().sim.world.time(), t1, "paused: time stands still");
    assert!(t1 > t0);
    h.get_by_label("Play").click();
    h.run_steps(3);
    assert!(h.state().sim.world.time() > t1);
}

#[test]
fn push_button_speeds_the_character_up() {
    let mut h = harness();
    h.run_steps(120);
    let v0 = h.state().sim.center_of_mass().1.x;
    h.get_by_label("Push forward").click();
    h.run_steps(15);
    let v1 = h.state().sim.center_of_mass().1.x;
    assert!(v1 > v0 + 0.3, "speed {v0} -> {v1} m/s");
}

#[test]
fn arrow_key_pushes_and_space_pauses() {
    let mut h = harness();
    h.run_steps(120);
    let v0 = h.state().sim.center_of_mass().1.x;
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(15);
    assert!(h.state().sim.center_of_mass().1.x < v0 - 0.3);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().run.paused);
}

#[test]
fn choosing_a_slope_changes_the_terrain() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("slope").click();
    h.run_steps(2);
    assert_eq!(h.state().terrain.kind, TerrainKind::Slope);
    // Raise the slider with the keyboard: focus it, then arrow keys.
    h.query_all_by_label("slope deg")
        .next()
        .expect("the slope slider")
        .focus();
    for _ in 0..10 {
        h.key_press(egui::Key::ArrowRight);
        h.run_steps(1);
    }
    let app = h.state();
    assert!(
        app.terrain.slope_deg > 0.0,
        "slope {}",
        app.terrain.slope_deg
    );
    let ahead = scenario::height_at(&app.sim.outline, app.sim.center_of_mass().0.x + 10.0);
    assert!(ahead > 0.05, "the ground ahead rises: {ahead} m");
}

#[test]
fn switching_gait_from_the_menu() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Gait").click();
    h.run_steps(2);
    h.get_by_label("in_place").click();
    h.run_steps(2);
    assert_eq!(h.state().sim.settings.gait, "in_place");
    assert_eq!(h.state().sim.walker.controller().gait().name, "in_place");
}

#[test]
fn standing_from_a_walk_steps_to_a_stop_then_stands() {
    let mut h = harness();
    h.run_steps(2);
    for _ in 0..(4.0 / h.state().sim.settings.time_step) as usize {
        h.state_mut().sim.step().expect("step");
    }
    h.get_by_label("Gait").click();
    h.run_steps(2);
    h.get_by_label("stand").click();
    h.run_steps(2);
    assert_eq!(h.state().sim.walker.controller().gait().name, "in_place");
    assert!(
        h.query_by_label_contains("stepping to a stop").is_some(),
        "the status says the stand waits"
    );
    for _ in 0..(4.0 / h.state().sim.settings.time_step) as usize {
        h.state_mut().sim.step().expect("step");
    }
    h.run_steps(2);
    assert_eq!(h.state().sim.walker.controller().gait().name, "stand");
    assert!(h.query_by_label_contains("stepping to a stop").is_none());
    assert!(!h.state().sim.walker.has_fallen());
}

#[test]
fn dragging_the_head_on_the_canvas_moves_it() {
    let mut h = harness();
    h.run_steps(30);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let head = h.state().sim.walker.biped().body("head").expect("head");
    let start = h.state().sim.world.body_center(head).expect("head");
    let pos = h.state().screen_position(start).expect("on screen");
    h.get_by_label("Play").click();
    h.run_steps(1);
    h.drag_at(pos);
    for i in 1..=30 {
        h.hover_at(pos + egui::Vec2::new(4.0 * i as f32, -2.0 * i as f32));
        h.run_steps(1);
    }
    assert!(h.state().sim.drag.is_some(), "a drag joint holds the head");
    let moved = h.state().sim.world.body_center(head).expect("head") - start;
    h.drop_at(pos + egui::Vec2::new(120.0, -60.0));
    h.run_steps(2);
    assert!(h.state().sim.drag.is_none(), "let go");
    assert!(moved.x > 0.1, "head moved {moved:?}");
}

/// A quick flick from a foot grabs the foot: the drag takes the body under the press, not the
/// one under the pointer once the drag is recognised.
#[test]
fn a_quick_flick_from_a_foot_drags_the_foot() {
    let mut h = harness();
    h.run_steps(30);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let biped = h.state().sim.walker.biped();
    let foot = biped.body("right_foot").expect("foot");
    let at = h.state().sim.world.body_center(foot).expect("foot");
    let pos = h.state().screen_position(at).expect("on screen");
    // Far enough in one frame that the pointer has left the foot when egui sees the drag.
    let flick = pos + egui::Vec2::new(0.0, -60.0);
    let under_flick = h
        .state()
        .sim
        .body_at(h.state().sim.world.body_center(foot).expect("foot") + glam::DVec2::new(0.0, 0.0));
    assert_eq!(under_flick, Some(foot), "the press point is on the foot");
    h.drag_at(pos);
    h.hover_at(flick);
    h.run_steps(1);
    h.hover_at(flick + egui::Vec2::new(0.0, -20.0));
    h.run_steps(1);
    let drag = h.state().sim.drag.expect("a drag");
    let (_, grabbed) = h.state().sim.world.joint_bodies(drag).expect("drag joint");
    let name = |b| {
        let biped = h.state().sim.walker.biped();
        let i = biped.bodies().iter().position(|x| *x == b);
        i.map(|i| biped.character().links[i].name.clone())
    };
    assert_eq!(grabbed, foot, "grabbed {:?}", name(grabbed));
    h.drop_at(flick);
    h.run_steps(2);
    assert!(h.state().sim.drag.is_none());
}

#[test]
fn ghost_limbs_gif_export_and_files() {
    let mut h = harness_of_height(1100.0);
    h.run_steps(120);
    // The ghost pose has one item per shape of every link but the root.
    let ghosts = h.state().ghost_items();
    let links = h.state().sim.walker.biped().character().links.len();
    assert_eq!(ghosts.len(), links - 1);
    h.get_by_label("Joint targets (ghost limbs)").click();
    h.get_by_label("Contact points").click();
    h.run_steps(2);
    assert!(h.state().overlays.show_targets);
    // The canvas's colour key names what is shown.
    let key: Vec<&str> = h
        .state()
        .overlays
        .key_entries()
        .iter()
        .map(|e| e.1)
        .collect();
    assert!(key.iter().any(|t| t.contains("servo targets")), "{key:?}");
    assert!(key.iter().any(|t| t.contains("contact")), "{key:?}");

    let dir = std::env::temp_dir().join(format!("viewer-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let gif = dir.join("last.gif");
    let frames = h.state_mut().save_gif(&gif).expect("gif");
    assert!(frames >= 30, "{frames} frames kept");
    assert_eq!(&std::fs::read(&gif).expect("gif")[..6], b"GIF89a");

    // Save the running gait through the panel, then load a bad path: the error shows, the
    // scene stays.
    let saved = dir.join("saved_gait.toml");
    h.state_mut().files.path = saved.display().to_string();
    h.get_by_label("Save gait").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(&saved).expect("saved");
    simbicon::Gait::from_toml("saved", &text).expect("the saved gait parses");
    let before = h.state().sim.settings.gait.clone();
    h.state_mut().files.path = dir.join("missing.toml").display().to_string();
    h.get_by_label("Load gait").click();
    h.run_steps(2);
    assert!(
        h.state()
            .log
            .error
            .as_deref()
            .is_some_and(|e| e.contains("missing.toml")),
        "{:?}",
        h.state().log.error
    );
    assert_eq!(h.state().sim.settings.gait, before);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn editing_the_gait_table_changes_the_walker() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Edit the gait table").click();
    h.run_steps(2);
    let edited = h
        .state_mut()
        .gait_editor
        .edited
        .as_mut()
        .expect("editor open");
    edited.states[0].com_velocity_gain = 0.77;
    h.get_by_label("Apply to the walker").click();
    h.run_steps(2);
    assert_eq!(
        h.state().sim.walker.controller().gait().states[0].com_velocity_gain,
        0.77
    );
}

/// The gait editor's Revert brings back the built-in gait after edits were applied, choosing
/// the gait from the menu reloads it too, and an applied edit saved from the panel is a gait
/// file that a scenario (`biped2d simulate`) runs with.
#[test]
fn edited_gaits_revert_reload_and_save_as_files_the_runner_takes() {
    let builtin = simbicon::Gait::builtin_for("human16", "walk").expect("walk");
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Edit the gait table").click();
    h.run_steps(2);
    let edit = |h: &mut Harness<'static, ViewerApp>| {
        let edited = h
            .state_mut()
            .gait_editor
            .edited
            .as_mut()
            .expect("editor open");
        edited.states[0].com_velocity_gain = 0.77;
        h.get_by_label("Apply to the walker").click();
        h.run_steps(2);
        assert_eq!(
            h.state().sim.walker.controller().gait().states[0].com_velocity_gain,
            0.77
        );
    };
    edit(&mut h);
    h.get_by_label("Revert").click();
    h.run_steps(2);
    assert_eq!(
        *h.state().sim.walker.controller().gait(),
        builtin,
        "the walker's gait"
    );
    assert_eq!(
        h.state().gait_editor.edited.as_ref(),
        Some(&builtin),
        "the table"
    );

    edit(&mut h);
    h.get_by_label("Gait").click();
    h.run_steps(2);
    h.get_by_label("walk").click();
    h.run_steps(2);
    assert_eq!(
        *h.state().sim.walker.controller().gait(),
        builtin,
        "chosen again: reloaded"
    );
    assert_eq!(h.state().gait_editor.edited.as_ref(), Some(&builtin));

    edit(&mut h);
    let dir = std::env::temp_dir().join(format!("viewer-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("edited.toml");
    h.state_mut().files.path = file.display().to_string();
    h.run_steps(1);
    // (The open editor makes the panel long: scroll it until the button is clear of the
    // status bar, as a user would, and let the scrolling settle.)
    for _ in 0..20 {
        let button = h.get_by_label("Save gait").rect();
        if button.max.y < 800.0 - viewer::STATUS_BAR_HEIGHT {
            break;
        }
        h.get_by_label("Save gait").scroll_down();
        h.run_steps(2);
    }
    h.run_steps(30);
    h.get_by_label("Save gait").click();
    h.run_steps(2);
    assert_eq!(h.state().log.error, None);
    let text = format!(
        "duration = 3.0\ncharacter = \"human16\"\ngait = {:?}\n",
        file.display().to_string()
    );
    let s = scenario::Scenario::from_toml("edited_run.toml", &text, &dir).expect("scenario");
    assert_eq!(s.gait.states[0].com_velocity_gain, 0.77, "the saved edit");
    let report = scenario::run(&s, scenario::RunOptions::default()).expect("run");
    assert!(
        !report.fell && report.distance > 1.0,
        "walks: {} m",
        report.distance
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Opening bad files from the panel: each shows an error naming the file and the key, and the
/// running scene (character, gait, terrain) stays and keeps stepping.
#[test]
fn bad_files_show_an_error_and_keep_the_scene() {
    let mut h = harness();
    h.run_steps(10);
    let dir = std::env::temp_dir().join(format!("viewer-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let biped = include_str!("../../simbicon/data/characters/biped7.toml");
    std::fs::write(
        dir.join("bad_character.toml"),
        biped.replacen("mass = ", "mass = nan #", 1),
    )
    .expect("write");
    std::fs::write(
        dir.join("bad_scenario.toml"),
        "duration = 5.0\ncharacter = \"biped7\"\ngait = \"walk\"\ntime_step = -1.0\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("scenario_bad_character.toml"),
        "duration = 5.0\ncharacter = \"bad_character.toml\"\ngait = \"walk\"\n",
    )
    .expect("write");
    let before = h.state().sim.settings.clone();
    for (file, button, key) in [
        ("bad_scenario.toml", "Open scenario", "time_step"),
        (
            "scenario_bad_character.toml",
            "Open scenario",
            "links[0].mass",
        ),
        ("bad_character.toml", "Load character", "links[0].mass"),
        ("nothing_here.toml", "Load character", "cannot read"),
    ] {
        h.state_mut().log.error = None;
        h.state_mut().files.path = dir.join(file).display().to_string();
        h.run_steps(1);
        h.get_by_label(button).click();
        h.run_steps(2);
        let error = h.state().log.error.clone().unwrap_or_default();
        assert!(
            error.contains(file) && error.contains(key),
            "{file}: the error names the file and {key}: {error:?}"
        );
        assert_eq!(h.state().sim.settings, before, "{file}: the scene stays");
        let t = h.state().sim.world.time();
        h.run_steps(5);
        assert!(
            h.state().sim.world.time() > t,
            "{file}: the scene still steps"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: "Open scenario" used to load the scenario file itself as the character when the
/// scenario named a character file, instead of that file (resolved beside the scenario).
#[test]
fn opening_a_scenario_with_its_own_character_file_uses_that_file() {
    let mut h = harness();
    h.run_steps(2);
    let dir = std::env::temp_dir().join(format!("viewer-custom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let biped = include_str!("../../simbicon/data/characters/biped7.toml");
    std::fs::write(
        dir.join("my_biped.toml"),
        biped.replacen("\"biped7\"", "\"mine\"", 1),
    )
    .expect("write");
    std::fs::write(
        dir.join("custom.toml"),
        "duration = 5.0\ncharacter = \"my_biped.toml\"\ngait = \"walk\"\n",
    )
    .expect("write");
    h.state_mut().log.error = None;
    h.state_mut().files.path = dir.join("custom.toml").display().to_string();
    h.run_steps(1);
    h.get_by_label("Open scenario").click();
    h.run_steps(2);
    assert_eq!(h.state().log.error, None);
    assert_eq!(h.state().sim.walker.biped().character().name, "mine");
    let _ = std::fs::remove_dir_all(&dir);
}

/// After 30 m of walking, the panel's stairs come up ahead of the character, not buried under
/// it; opening a scenario afterwards sets every control from the file, its terrain laid from
/// where the character stands too.
#[test]
fn terrain_and_scenarios_are_laid_ahead_of_a_character_that_has_walked_30_m() {
    let mut h = harness();
    h.run_steps(2);
    while h.state().sim.center_of_mass().0.x < 30.0 {
        h.state_mut().sim.step().expect("step");
        assert!(h.state().sim.world.time() < 60.0, "walks 30 m");
    }
    h.get_by_label("stairs").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.terrain.kind, TerrainKind::Stairs);
    let x = app.sim.center_of_mass().0.x;
    let ground = |dx: f64| scenario::height_at(&app.sim.outline, x + dx);
    assert!(ground(0.0).abs() < 1e-9, "flat under it: {} m", ground(0.0));
    assert!(ground(3.0) > 0.1, "stairs ahead: {} m", ground(3.0));

    let dir = std::env::temp_dir().join(format!("viewer-open-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("slope.toml");
    std::fs::write(
        &file,
        "duration = 5.0\ncharacter = \"biped7\"\ngait = \"rough\"\nseed = 3\n\
         [terrain]\nkind = \"slope\"\nstart = 2.0\nangle_deg = 7.0\n",
    )
    .expect("write");
    h.state_mut().files.path = file.display().to_string();
    h.run_steps(1);
    h.get_by_label("Open scenario").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.log.error, None);
    assert_eq!(app.sim.settings.character, "biped7");
    assert_eq!(app.sim.settings.gait, "rough");
    assert_eq!(
        app.terrain.kind,
        TerrainKind::Slope,
        "the terrain buttons follow"
    );
    assert_eq!(app.terrain.slope_deg, 7.0);
    let character = app.sim.walker.biped().character();
    assert_eq!(
        app.push.link, character.push_link,
        "the pushed body is biped7's"
    );
    let x = app.sim.center_of_mass().0.x;
    assert!(x > 29.0, "the character stays where it was: {x} m");
    let here = scenario::height_at(&app.sim.outline, x);
    let ahead = scenario::height_at(&app.sim.outline, x + 4.0);
    assert!(
        here.abs() < 0.05,
        "not buried: the ground under it is at {here} m"
    );
    assert!(ahead > here + 0.05, "the slope 2 m ahead rises: {ahead} m");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Messages and errors show in the status bar, where they move no widget: every panel button
/// stays where it was while a message comes and goes, and an error shows and is dismissed.
#[test]
fn a_toast_leaves_every_widget_where_it_was() {
    let mut h = harness();
    h.run_steps(5);
    let labels = [
        "Pause",
        "Reset",
        "Push back",
        "slope",
        "Open scenario",
        "Save gait",
    ];
    let rects = |h: &Harness<'static, ViewerApp>| -> Vec<egui::Rect> {
        labels.iter().map(|l| h.get_by_label(l).rect()).collect()
    };
    let before = rects(&h);
    h.state_mut()
        .log
        .say("saved the scenario to walk.toml".to_string());
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("saved the scenario").is_some(),
        "the toast shows"
    );
    assert_eq!(rects(&h), before, "no widget moved for the message");
    h.state_mut().log.message_age = viewer::TOAST_SECONDS - 0.05;
    h.run_steps(6);
    assert!(
        h.query_by_label_contains("saved the scenario").is_none(),
        "and goes"
    );
    h.state_mut().log.error = Some("walk.toml: links[2].mass: must be > 0 kg".to_string());
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("links[2].mass").is_some(),
        "the error shows"
    );
    assert_eq!(rects(&h), before, "no widget moved for the error");
    h.get_by_label("Dismiss").click();
    h.run_steps(2);
    assert_eq!(h.state().log.error, None);
    assert_eq!(rects(&h), before);
}

/// At 1024 x 640 the status bar is on screen with the figures and, after a fall, its "Stand
/// up" button; the panel keeps its width when the gait editor opens.
#[test]
fn the_layout_holds_at_1024_by_640() {
    let sim = Sim::new(Settings::default(), 0.0).expect("sim");
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1024.0, 640.0))
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.ui(ui, DT),
            ViewerApp::new(sim),
        );
    h.run_steps(30);
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1024.0, 640.0));
    let figures = h.get_by_label_contains("steps").rect();
    assert!(screen.contains_rect(figures), "the figures at {figures:?}");
    let status = h.get_by_label_contains("real time").rect();
    assert!(
        status.max.y <= 640.0 && status.min.y >= 640.0 - 30.0,
        "at the bottom: {status:?}"
    );
    // A fall: the message and its button in the bar.
    h.state_mut().sim.fell_at = Some(0.4);
    h.run_steps(2);
    let fell = h.get_by_label_contains("fell at").rect();
    assert!(screen.contains_rect(fell), "the fall message at {fell:?}");
    let buttons: Vec<egui::Rect> = h.query_all_by_label("Stand up").map(|n| n.rect()).collect();
    assert!(
        buttons
            .iter()
            .any(|b| screen.contains_rect(*b) && b.min.y > 600.0),
        "Stand up in the status bar: {buttons:?}"
    );
    // The gait editor's table does not widen the panel: the canvas stays where it was.
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let point = h.state().sim.center_of_mass().0;
    let at = h.state().screen_position(point).expect("on screen");
    h.get_by_label("Edit the gait table").click();
    h.run_steps(3);
    assert_eq!(
        h.state().screen_position(point),
        Some(at),
        "the canvas did not move"
    );
    assert!(h.get_by_label("Open scenario").rect().max.x <= viewer::PANEL_WIDTH);
}
