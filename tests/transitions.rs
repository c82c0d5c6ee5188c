//! Gait transitions while moving: the switch may come at any moment of the step. Gaits of the
//! same shape carry the phase over (same state, time in it kept) and speed-taking gaits take
//! over bumplessly (`Controller::set_gait`); each pair is switched at 20 moments spread over a
//! stride and must not fall.

use std::path::Path;

use scenario::{RunOptions, Scenario, run};

/// Walks `from`, switches to `to` at `6.0 + 0.04 k` s for k = 0..20, runs to 14 s; returns the
/// switch times that fell.
fn falls(character: &str, from: &str, to: &str) -> Vec<f64> {
    (0..20)
        .filter_map(|k| {
            let t = 6.0 + 0.04 * f64::from(k);
            let text = format!(
                "duration = 14.0\ncharacter = \"{character}\"\ngait = \"{from}\"\n\
                 [[command]]\ntime = {t}\ngait = \"{to}\"\n"
            );
            let s = Scenario::from_toml("switch.toml", &text, Path::new(".")).expect("scenario");
            let r = run(&s, RunOptions::default()).expect("runs");
            r.fell.then_some(t)
        })
        .collect()
}

#[test]
fn walk_to_run_and_back_at_any_moment() {
    for character in ["biped7", "human16"] {
        let f = falls(character, "walk", "run");
        assert!(
            f.is_empty(),
            "{character} walk -> run fell when switched at {f:?} s"
        );
    }
    let f = falls("biped7", "run", "walk");
    assert!(
        f.is_empty(),
        "biped7 run -> walk fell when switched at {f:?} s"
    );
}

#[test]
fn walk_to_crouch_walk_at_any_moment() {
    for character in ["biped7", "human16"] {
        let f = falls(character, "walk", "crouch_walk");
        assert!(
            f.is_empty(),
            "{character} walk -> crouch walk fell at {f:?} s"
        );
    }
}

#[test]
fn walk_to_stepping_in_place_at_any_moment() {
    let f = falls("biped7", "walk", "in_place");
    assert!(f.is_empty(), "biped7 walk -> in place fell at {f:?} s");
}

mod standing {
    use physics2d::{World, WorldDef, samples};
    use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};

    const DT: f64 = scenario::DEFAULT_TIME_STEP;

    fn walker(gait: &str) -> (World, Walker) {
        let mut world = World::new(WorldDef {
            substeps: scenario::DEFAULT_SUBSTEPS,
            ..WorldDef::default()
        })
        .expect("world");
        samples::flat_ground(&mut world, 200.0, 1.0).expect("ground");
        let biped = Character::builtin("biped7").expect("biped7");
        let g = Gait::builtin_for("biped7", gait).expect("gait");
        let w = Walker::spawn(
            &mut world,
            &biped,
            g,
            ControlMode::Servo,
            &SpawnOptions::default(),
        )
        .expect("spawn");
        (world, w)
    }

    fn run(world: &mut World, w: &mut Walker, seconds: f64) {
        for _ in 0..(seconds / DT).round() as usize {
            w.step(world, DT).expect("step");
        }
    }

    #[test]
    fn a_stand_waits_for_a_slow_foot_strike_then_holds() {
        let (mut world, mut w) = walker("in_place");
        run(&mut world, &mut w, 6.0);
        w.set_gait(Gait::builtin_for("biped7", "stand").expect("stand"))
            .expect("binds");
        assert_eq!(
            w.controller().pending_gait().map(|g| g.name.as_str()),
            Some("stand")
        );
        run(&mut world, &mut w, 1.0);
        assert!(w.controller().pending_gait().is_none(), "stood within 1 s");
        assert_eq!(w.controller().gait().name, "stand");
        let x0 = w.biped().center_of_mass(&world).expect("com").0.x;
        run(&mut world, &mut w, 5.0);
        let x1 = w.biped().center_of_mass(&world).expect("com").0.x;
        assert!(!w.has_fallen());
        assert!(
            (x1 - x0).abs() < 0.05,
            "drifted {} m while standing",
            x1 - x0
        );
    }

    #[test]
    fn a_stand_asked_for_at_walking_speed_keeps_walking_until_slow() {
        let (mut world, mut w) = walker("walk");
        run(&mut world, &mut w, 4.0);
        w.set_gait(Gait::builtin_for("biped7", "stand").expect("stand"))
            .expect("binds");
        run(&mut world, &mut w, 3.0);
        assert_eq!(w.controller().gait().name, "walk");
        assert!(w.controller().pending_gait().is_some());
        assert!(!w.has_fallen());
    }
}
