//! Character and gait files: built-ins load, and bad files get errors naming file, key and
//! problem.

use simbicon::{Character, ControlMode, Controller, Gait};

const GOOD_LINK: &str = r#"
name = "two"
root = "body"
push_link = "body"
feet = ["left_foot", "right_foot"]

[[links]]
name = "body"
mass = 10.0
center = [0.0, 0.5]
shape = { type = "box", center = [0.0, 0.5], half_extents = [0.1, 0.2] }

[[links]]
name = "left_foot"
parent = "body"
mass = 1.0
center = [0.0, 0.05]
shape = { type = "box", center = [0.0, 0.05], half_extents = [0.1, 0.05] }
joint = { anchor = [0.0, 0.3], role = "ankle", side = "left", kp = 1.0, kd = 0.1, max_torque = 10.0 }

[[links]]
name = "right_foot"
parent = "body"
mass = 1.0
center = [0.0, 0.05]
shape = { type = "box", center = [0.0, 0.05], half_extents = [0.1, 0.05] }
joint = { anchor = [0.0, 0.3], role = "ankle", side = "right", kp = 1.0, kd = 0.1, max_torque = 10.0 }
"#;

fn err(text: &str) -> simbicon::LoadError {
    Character::from_toml("test.toml", text).expect_err("should be rejected")
}

#[test]
fn builtins_load() {
    for name in Character::builtin_names() {
        let c = Character::builtin(name).expect("builtin character");
        for gait in [
            "walk",
            "paper_walk",
            "run",
            "crouch_walk",
            "in_place",
            "backwards",
            "stand",
            "rough",
        ] {
            let g = Gait::builtin_for(name, gait).expect("builtin gait");
            Controller::new(&c, g, ControlMode::Servo).expect("binds");
        }
    }
    let human = Character::builtin("human16").expect("human16");
    assert_eq!(human.links.len(), 16);
    assert_eq!(human.joints.len(), 15);
    assert!((human.total_mass() - 70.0).abs() < 1e-6);
    let biped = Character::builtin("biped7").expect("biped7");
    assert!((biped.total_mass() - 90.0).abs() < 1e-9);
    assert_eq!(biped.links[biped.push_link].name, "torso");
    assert_eq!(human.links[human.push_link].name, "thorax");
}

#[test]
fn bad_character_files_name_the_key() {
    // The good file needs hips to be a character.
    let e = err(GOOD_LINK);
    assert!(e.to_string().contains("role \"hip\""), "{e}");

    let e = err(&GOOD_LINK.replace("mass = 10.0", "mass = -1.0"));
    assert_eq!(e.key, "links[0].mass", "{e}");
    assert!(e.message.contains("> 0"), "{e}");
    assert!(
        e.to_string().starts_with("test.toml: links[0].mass:"),
        "{e}"
    );

    let e = err(&GOOD_LINK.replace(
        "parent = \"body\"\nmass = 1.0",
        "parent = \"nobody\"\nmass = 1.0",
    ));
    assert_eq!(e.key, "links[1].parent", "{e}");
    assert!(e.message.contains("nobody"));

    let e = err(&GOOD_LINK.replace("mass = 10.0", "mass = \"heavy\""));
    assert_eq!(e.key, "links[0].mass", "{e}");
    assert!(e.message.contains("invalid type"), "{e}");

    let e = err(&GOOD_LINK.replace("mass = 10.0", "mass = 10.0\ncolour = \"red\""));
    assert_eq!(e.key, "links[0].colour", "{e}");

    let e = err(&GOOD_LINK.replace("mass = 10.0", "mass = nan"));
    assert!(e.message.contains("finite"), "{e}");

    let e = err(&GOOD_LINK.replace("feet = [\"left_foot\", \"right_foot\"]", "feet = []"));
    assert_eq!(e.key, "feet");

    let e = err(&GOOD_LINK.replace("half_extents = [0.1, 0.2]", "half_extents = [0.0, 0.2]"));
    assert_eq!(e.key, "links[0].shape.half_extents", "{e}");

    let e = err("name = \"x\"\n");
    assert!(e.message.contains("missing field"), "{e}");
}

#[test]
fn a_cycle_of_parents_is_rejected() {
    let text = GOOD_LINK
        .replace(
            "name = \"left_foot\"\nparent = \"body\"",
            "name = \"left_foot\"\nparent = \"right_foot\"",
        )
        .replace(
            "name = \"right_foot\"\nparent = \"body\"",
            "name = \"right_foot\"\nparent = \"left_foot\"",
        );
    let e = err(&text);
    assert!(e.message.contains("cycle"), "{e}");
}

#[test]
fn bad_gait_files_name_the_key() {
    let gait = |t: &str| Gait::from_toml("g.toml", t);
    let good = "name = \"g\"\nsymmetric = true\n[[states]]\nend = \"time\"\nduration = 0.3\ntargets = { swing_hip = 0.4 }\n";
    assert!(gait(good).is_ok());
    let e =
        gait(&good.replace("duration = 0.3", "duration = -0.3")).expect_err("negative duration");
    assert_eq!(e.key, "states[0].duration", "{e}");
    let e = gait(&good.replace("end = \"time\"", "end = \"sometimes\"")).expect_err("bad end");
    assert_eq!(e.key, "states[0].end", "{e}");
    let e = gait(&good.replace("swing_hip = 0.4", "stance_hip = 0.4")).expect_err("stance hip");
    assert_eq!(e.key, "states[0].targets.stance_hip", "{e}");
    let e = gait(&good.replace("duration = 0.3\n", "")).expect_err("missing duration");
    assert_eq!(e.key, "states[0].duration", "{e}");
    for (line, key) in [
        ("speed_integral_band = 0.0", "speed_integral_band"),
        ("speed_integral_band = -0.2", "speed_integral_band"),
        ("speed_cruise = nan", "speed_cruise"),
        ("speed_feedforward = inf", "speed_feedforward"),
        ("speed_ramp_down = -0.5", "speed_ramp_down"),
        (
            "speed_torso_integral_gain = -0.6",
            "speed_torso_integral_gain",
        ),
        (
            "speed_torso_lean_limits = [0.1, 0.2]",
            "speed_torso_lean_limits",
        ),
    ] {
        let e = gait(&good.replace("symmetric = true", &format!("symmetric = true\n{line}")))
            .expect_err(line);
        assert_eq!(e.key, key, "{e}");
    }
    // A target the character has no joint for is caught when binding.
    let g = gait(&good.replace("swing_hip = 0.4", "swing_tail = 0.4")).expect("parses");
    let biped = Character::builtin("biped7").expect("biped7");
    let e = Controller::new(&biped, g, ControlMode::Servo).expect_err("no tail");
    assert_eq!(e.key, "states[0].targets.swing_tail", "{e}");
}

#[test]
fn missing_and_non_utf8_files_are_errors() {
    let dir = std::env::temp_dir().join(format!("simbicon-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let e = Character::from_file(&dir.join("nope.toml")).expect_err("missing");
    assert!(e.message.contains("cannot read"), "{e}");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, [0x6e, 0x61, 0xff, 0xfe]).expect("write");
    let e = Gait::from_file(&bad).expect_err("not utf-8");
    assert!(e.message.contains("UTF-8"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_saved_gait_reads_back_the_same() {
    for name in ["walk", "stand", "run"] {
        let g = Gait::builtin_for("human16", name).expect("builtin");
        let again = Gait::from_toml("saved.toml", &g.to_toml()).expect("saved gait parses");
        assert_eq!(again.states, g.states, "{name}");
        assert_eq!(again.initial_speed, g.initial_speed);
        assert_eq!(again.swing_hip_limits, g.swing_hip_limits);
        assert_eq!(again.approach, g.approach);
        assert_eq!(again.speed, g.speed);
        assert_eq!(again.slow, g.slow);
    }
    for (character, name) in [
        ("human16", "in_place"),
        ("biped7", "walk"),
        ("biped7", "backwards"),
    ] {
        let g = Gait::builtin_for(character, name).expect("builtin");
        let again = Gait::from_toml("saved.toml", &g.to_toml()).expect("parses");
        assert_eq!(again.speed, g.speed, "{character} {name}");
        assert_eq!(again.takes_speed, g.takes_speed);
    }
}

/// A gait file's text with top-level `keys` added after its `symmetric = true`.
fn with_keys(text: &str, keys: &str) -> String {
    text.replacen("symmetric = true", &format!("symmetric = true\n{keys}"), 1)
}

#[test]
fn a_slow_gait_is_checked_by_key() {
    let walk = include_str!("../../crates/simbicon/data/gaits/walk.toml");
    let paper = include_str!("../../crates/simbicon/data/gaits/paper_walk.toml");
    for (text, key) in [
        // Without takes_speed, without its speed, a speed without the gait.
        (
            with_keys(paper, "slow_gait = \"in_place\"\nslow_below = 0.7"),
            "slow_gait",
        ),
        (with_keys(walk, "slow_gait = \"in_place\""), "slow_gait"),
        (with_keys(walk, "slow_below = 0.7"), "slow_below"),
        (
            with_keys(walk, "slow_gait = \"in_place\"\nslow_below = nan"),
            "slow_below",
        ),
    ] {
        let e = Gait::from_toml("w.toml", &text).expect_err(key);
        assert_eq!((e.file.as_str(), e.key.as_str()), ("w.toml", key), "{e}");
    }
    // The slow gait must take a speed.
    let biped = Character::builtin("biped7").expect("biped7");
    let g = Gait::from_toml(
        "w.toml",
        &with_keys(walk, "slow_gait = \"run\"\nslow_below = 0.7"),
    )
    .expect("parses");
    let e = Controller::new(&biped, g, ControlMode::Servo).expect_err("run takes no speed");
    assert_eq!(e.key, "slow_gait", "{e}");
    assert!(e.message.contains("takes no speed"), "{e}");
}

#[test]
fn a_gait_with_its_own_speed_takes_no_command() {
    let biped = Character::builtin("biped7").expect("biped7");
    let backwards = Gait::builtin_for("biped7", "backwards").expect("backwards");
    assert_eq!(backwards.speed.fixed, Some(-0.4));
    assert!(backwards.takes_speed && !backwards.takes_commands());
    let mut c = Controller::new(&biped, backwards, ControlMode::Servo).expect("controller");
    assert!(!c.set_desired_speed(1.0), "the command is not taken");
    assert_eq!(c.desired_speed(), -0.4);
    // Its own speed needs speed tracking.
    let text = with_keys(
        include_str!("../../crates/simbicon/data/gaits/paper_walk.toml"),
        "speed_fixed = -0.4",
    );
    let e = Gait::from_toml("x.toml", &text).expect_err("no takes_speed");
    assert_eq!(
        (e.file.as_str(), e.key.as_str()),
        ("x.toml", "speed_fixed"),
        "{e}"
    );
}

#[test]
fn scaled_characters_keep_their_joints_together() {
    let human = Character::builtin("human16").expect("human16");
    let long = human.scaled(1.2, 1.5).expect("scaled");
    let hip = |c: &Character| c.joints[c.hips[0]].anchor.y;
    assert!((hip(&long) - 1.2 * hip(&human)).abs() < 1e-12);
    assert!((long.links[long.root].mass - 1.5 * human.links[human.root].mass).abs() < 1e-12);
    // The head rose with the hips.
    let head = |c: &Character| c.links[c.link_index("head").expect("head")].center.y;
    assert!((head(&long) - head(&human) - 0.2 * hip(&human)).abs() < 1e-12);
    assert!(human.scaled(3.0, 1.0).is_err());
    // It still walks.
    let mut world = physics2d::World::new(physics2d::WorldDef {
        substeps: crate::SUBSTEPS,
        ..physics2d::WorldDef::default()
    })
    .expect("world");
    physics2d::samples::flat_ground(&mut world, 50.0, 1.0).expect("ground");
    let walk = Gait::builtin_for("human16", "walk").expect("walk");
    let mut walker = simbicon::Walker::spawn(
        &mut world,
        &long,
        walk,
        ControlMode::Servo,
        &simbicon::SpawnOptions::default(),
    )
    .expect("walker");
    for _ in 0..(10.0 / crate::DT).round() as usize {
        walker.step(&mut world, crate::DT).expect("step");
    }
    assert!(!walker.has_fallen(), "the long-legged human fell");
}

/// The built-in stand with `from` replaced by `to`.
fn stand_with(from: &str, to: &str) -> String {
    let text = include_str!("../../crates/simbicon/data/gaits/stand.toml");
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn bad_standing_settings_are_rejected_by_key() {
    for (from, to, key) in [
        (
            "leg_extension = 0.99",
            "leg_extension = 1.2",
            "states[0].double_support.leg_extension",
        ),
        (
            "leg_extension = 0.99",
            "leg_extension = 0.0",
            "states[0].double_support.leg_extension",
        ),
        (
            "com_stiffness = 20.0",
            "com_stiffness = -1.0",
            "states[0].double_support.com_stiffness",
        ),
        (
            "com_damping = 8.0",
            "com_damping = nan",
            "states[0].double_support.com_damping",
        ),
        (
            "step_margin = 0.05",
            "step_margin = -0.05",
            "states[0].double_support.step_margin",
        ),
    ] {
        let e = Gait::from_toml("stand.toml", &stand_with(from, to)).expect_err(to);
        assert_eq!(e.file, "stand.toml");
        assert_eq!(e.key, key, "{e}");
    }
    // The approach must exist, bind to the character and take a speed.
    let biped = Character::builtin("biped7").expect("biped7");
    for (approach, says) in [
        ("run", "takes no speed"),
        ("no_such_gait.toml", "cannot read"),
    ] {
        let g = Gait::from_toml(
            "stand.toml",
            &stand_with(
                "approach = \"in_place\"",
                &format!("approach = \"{approach}\""),
            ),
        )
        .expect("parses");
        let e = Controller::new(&biped, g, ControlMode::Servo).expect_err(approach);
        assert!(e.message.contains(says), "{e}");
    }
    // A character without knees cannot stand on hip-knee-ankle legs.
    let mut text = String::from(
        "name = \"stilts\"\nroot = \"body\"\npush_link = \"body\"\nfeet = [\"left_foot\", \"right_foot\"]\n\
         [[links]]\nname = \"body\"\nmass = 10.0\ncenter = [0.0, 1.0]\n\
         shape = { type = \"box\", center = [0.0, 1.0], half_extents = [0.1, 0.2] }\n",
    );
    for side in ["left", "right"] {
        text.push_str(&format!(
            "[[links]]\nname = \"{side}_leg\"\nparent = \"body\"\nmass = 2.0\ncenter = [0.0, 0.45]\n\
             shape = {{ type = \"capsule\", point1 = [0.0, 0.75], point2 = [0.0, 0.15], radius = 0.04 }}\n\
             joint = {{ anchor = [0.0, 0.8], role = \"hip\", side = \"{side}\", kp = 100.0, kd = 10.0, max_torque = 100.0 }}\n\
             [[links]]\nname = \"{side}_foot\"\nparent = \"{side}_leg\"\nmass = 1.0\ncenter = [0.04, 0.02]\n\
             shape = {{ type = \"box\", center = [0.04, 0.02], half_extents = [0.08, 0.02] }}\n\
             joint = {{ anchor = [0.0, 0.04], role = \"ankle\", side = \"{side}\", kp = 100.0, kd = 10.0, max_torque = 100.0 }}\n"
        ));
    }
    let stilts = Character::from_toml("stilts.toml", &text).expect("stilts");
    let e = Controller::new(
        &stilts,
        Gait::builtin_for("stilts", "stand").expect("stand"),
        ControlMode::Servo,
    )
    .expect_err("no knees");
    assert_eq!(e.key, "states[0].double_support", "{e}");
    assert!(e.message.contains("hip-knee-ankle"), "{e}");
}

#[test]
fn a_scaled_body_is_dynamically_similar_and_its_gaits_scale_with_it() {
    let human = Character::builtin("human16").expect("human16");
    let s = 0.7;
    let small = human.scaled_body(s).expect("scaled");
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(small.body_scale == s && close(small.strength, s.powi(4)));
    assert!(close(small.total_mass(), s.powi(3) * human.total_mass()));
    for (a, b) in small.links.iter().zip(&human.links) {
        assert!(close(a.inertia, s.powi(5) * b.inertia), "{}", a.name);
        assert!(close(a.center.y, s * b.center.y), "{}", a.name);
    }
    for (a, b) in small.joints.iter().zip(&human.joints) {
        assert!(close(a.gains.stiffness, s.powi(4) * b.gains.stiffness));
        assert!(close(
            a.gains.damping,
            s.powi(4) * s.sqrt() * b.gains.damping
        ));
    }
    for bad in [0.4, 2.5, f64::NAN] {
        let err = human.scaled_body(bad).expect_err("out of range");
        assert_eq!(err.key, "body_scale");
    }
    // The gait for it: times and speeds by sqrt(s), feedback per metre by 1/s.
    let walk = Gait::builtin_for("human16", "walk").expect("walk");
    assert_eq!(walk.scaled(1.0, 1.0), walk);
    let g = walk.scaled(s, s.powi(4));
    assert!(close(g.initial_speed, s.sqrt() * walk.initial_speed));
    for (a, b) in g.states.iter().zip(&walk.states) {
        if let (simbicon::EndCondition::Time(x), simbicon::EndCondition::Time(y))
        | (
            simbicon::EndCondition::TimeOrContact(x),
            simbicon::EndCondition::TimeOrContact(y),
        ) = (a.end, b.end)
        {
            assert!(close(x, s.sqrt() * y));
        }
        assert!(close(a.com_distance_gain, b.com_distance_gain / s));
        assert!(close(a.com_velocity_gain, b.com_velocity_gain / s.sqrt()));
        assert_eq!(a.targets, b.targets);
    }
}
