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

/// Asserts that no switch `from` -> `to` of [`falls`] fell, for each character.
fn never_falls(characters: &[&str], from: &str, to: &str) {
    for character in characters {
        let f = falls(character, from, to);
        assert!(
            f.is_empty(),
            "{character} {from} -> {to} fell when switched at {f:?} s"
        );
    }
}

#[test]
fn walk_to_run_and_back_at_any_moment() {
    never_falls(&["biped7", "human16"], "walk", "run");
    never_falls(&["biped7", "human16"], "run", "walk");
}

#[test]
fn walk_to_crouch_walk_and_back_at_any_moment() {
    never_falls(&["biped7", "human16"], "walk", "crouch_walk");
    never_falls(&["biped7", "human16"], "crouch_walk", "walk");
}

/// Onto rough ground and off it again.
#[test]
fn walk_to_rough_and_back_at_any_moment() {
    never_falls(&["biped7", "human16"], "walk", "rough");
    never_falls(&["biped7", "human16"], "rough", "walk");
}

#[test]
fn walk_to_stepping_in_place_at_any_moment() {
    never_falls(&["biped7", "human16"], "walk", "in_place");
}

/// Walk -> stand -> walk: the stand is asked for at `6.0 + 0.04 k` s (k = 0..20), walking again at
/// 16 s. Every trial must stop (reach the standing gait), stand still (no step, and the centre of
/// mass moves less than 2 cm from 2 s after the stand began until 16 s), walk off again (faster than
/// 0.8 m/s from 20 s on) and never fall, and the stand must be reached within 3 s of the
/// command (the target).
fn walk_stand_walk(character: &str) {
    let mut failures = Vec::new();
    let mut slowest: f64 = 0.0;
    for k in 0..20 {
        let t = 6.0 + 0.04 * f64::from(k);
        let text = format!(
            "duration = 24.0\ncharacter = \"{character}\"\ngait = \"walk\"\nsample_interval = 0.01\n\
             [[command]]\ntime = {t}\ngait = \"stand\"\n[[command]]\ntime = 16.0\ngait = \"walk\"\n"
        );
        let s = Scenario::from_toml("wsw.toml", &text, Path::new(".")).expect("scenario");
        let r = run(&s, RunOptions::default()).expect("runs");
        let Some(stood) = r.samples.iter().find(|q| q.gait == "stand").map(|q| q.t) else {
            failures.push(format!("{t:.2}: never stood"));
            continue;
        };
        slowest = slowest.max(stood - t);
        let x = |a: f64| {
            r.samples
                .iter()
                .find(|q| q.t >= a)
                .map_or(f64::NAN, |q| q.com[0])
        };
        // Settled over the middle of the feet 2 s after the stand began, and no step since.
        let still = (x(16.0) - x(stood + 2.0)).abs();
        let stepped = r
            .samples
            .iter()
            .any(|q| q.t > stood && q.t < 16.0 && q.gait != "stand");
        let last = r.samples.last().expect("samples");
        let walking = (last.com[0] - x(20.0)) / (last.t - 20.0);
        if r.fell {
            failures.push(format!("{t:.2}: fell at {:?} s", r.fall_time));
        } else if stepped {
            failures.push(format!("{t:.2}: stepped while standing"));
        } else if still.is_nan() || still >= 0.02 {
            failures.push(format!("{t:.2}: moved {still:.3} m while standing"));
        } else if walking.is_nan() || walking <= 0.8 {
            failures.push(format!("{t:.2}: walked off at only {walking:.2} m/s"));
        }
    }
    assert!(
        failures.is_empty(),
        "{character} walk -> stand -> walk: {failures:?}"
    );
    assert!(slowest < 3.0, "{character} took {slowest:.2} s to stop");
}

#[test]
fn walk_stand_walk_at_any_moment_biped7() {
    walk_stand_walk("biped7");
}

#[test]
fn walk_stand_walk_at_any_moment_human16() {
    walk_stand_walk("human16");
}

mod standing {
    use physics2d::{World, WorldDef, samples};
    use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};

    const DT: f64 = scenario::DEFAULT_TIME_STEP;

    fn walker(character: &str, gait: &str) -> (World, Walker) {
        let mut world = World::new(WorldDef {
            substeps: scenario::DEFAULT_SUBSTEPS,
            ..WorldDef::default()
        })
        .expect("world");
        samples::flat_ground(&mut world, 200.0, 1.0).expect("ground");
        let c = Character::builtin(character).expect("character");
        let g = Gait::builtin_for(character, gait).expect("gait");
        let w = Walker::spawn(
            &mut world,
            &c,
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

    fn stand(character: &str) -> Gait {
        Gait::builtin_for(character, "stand").expect("stand")
    }

    #[test]
    fn a_stand_from_stepping_in_place_settles_over_the_middle_of_the_feet() {
        for character in ["biped7", "human16"] {
            let (mut world, mut w) = walker(character, "in_place");
            run(&mut world, &mut w, 6.0);
            w.set_gait(stand(character)).expect("binds");
            assert_eq!(
                w.controller().pending_gait().map(|g| g.name.as_str()),
                Some("stand")
            );
            run(&mut world, &mut w, 1.5);
            assert!(
                w.controller().pending_gait().is_none(),
                "{character} stood within 1.5 s"
            );
            assert_eq!(w.controller().gait().name, "stand");
            run(&mut world, &mut w, 1.0);
            let (c0, _) = w.biped().center_of_mass(&world).expect("com");
            run(&mut world, &mut w, 4.0);
            let (c1, v1) = w.biped().center_of_mass(&world).expect("com");
            assert!(!w.has_fallen());
            assert!(
                (c1.x - c0.x).abs() < 0.01 && v1.x.abs() < 0.01,
                "{character} moved {} m while standing, now at {} m/s",
                c1.x - c0.x,
                v1.x
            );
            let offset = w.controller().feedback().distance;
            assert!(
                offset.abs() < 0.01,
                "{character}'s centre of mass is {offset} m from the middle of its feet"
            );
        }
    }

    #[test]
    fn asking_for_the_stand_while_standing_keeps_standing() {
        let (mut world, mut w) = walker("biped7", "stand");
        run(&mut world, &mut w, 2.0);
        w.set_gait(stand("biped7")).expect("binds");
        assert_eq!(w.controller().gait().name, "stand");
        assert!(w.controller().pending_gait().is_none());
        run(&mut world, &mut w, 2.0);
        assert_eq!(w.controller().gait().name, "stand");
        assert!(!w.has_fallen());
    }

    #[test]
    fn a_stand_asked_for_while_walking_steps_to_a_stop_first() {
        let (mut world, mut w) = walker("biped7", "walk");
        run(&mut world, &mut w, 4.0);
        w.set_gait(stand("biped7")).expect("binds");
        // Stepping in place at a desired speed of 0, the stand waiting.
        assert_eq!(w.controller().gait().name, "in_place");
        assert!(w.controller().pending_gait().is_some());
        let mut t = 0.0;
        while w.controller().gait().name != "stand" && t < 6.0 {
            run(&mut world, &mut w, 0.05);
            t += 0.05;
        }
        assert_eq!(w.controller().gait().name, "stand", "stopped within 6 s");
        assert!(!w.has_fallen());
        let (_, v) = w.biped().center_of_mass(&world).expect("com");
        assert!(v.x.abs() < 0.15, "stood at {} m/s", v.x);
    }

    /// Stands `character` from rest for 3 s, pushes its torso with `force` (N) for 0.2 s, runs
    /// 8 s more; returns the gaits seen after the push, the centre of mass's x before the push
    /// and at the end (m), and whether it fell.
    fn pushed_while_standing(character: &str, force: f64) -> (Vec<String>, f64, f64, bool) {
        let (mut world, mut w) = walker(character, "stand");
        run(&mut world, &mut w, 3.0);
        let before = w.biped().center_of_mass(&world).expect("com").0.x;
        let body = w.biped().push_body();
        let mut gaits: Vec<String> = Vec::new();
        for k in 0..(8.2 / DT).round() as usize {
            if (k as f64) * DT < 0.2 {
                world
                    .apply_force_to_center(body, glam::DVec2::new(force, 0.0))
                    .expect("push");
            }
            w.step(&mut world, DT).expect("step");
            let g = &w.controller().gait().name;
            if gaits.last() != Some(g) {
                gaits.push(g.clone());
            }
        }
        let after = w.biped().center_of_mass(&world).expect("com").0.x;
        (gaits, before, after, w.has_fallen())
    }

    #[test]
    fn a_small_push_is_stood_through_without_a_step() {
        for character in ["biped7", "human16"] {
            for force in [100.0, -100.0] {
                let (gaits, before, after, fell) = pushed_while_standing(character, force);
                assert!(!fell, "{character} fell from {force} N");
                assert_eq!(gaits, ["stand"], "{character} stepped at {force} N");
                assert!(
                    (after - before).abs() < 0.01,
                    "{character} ended {} m from where it stood",
                    after - before
                );
            }
        }
    }

    #[test]
    fn a_push_too_strong_to_stand_through_makes_a_step_then_a_stand() {
        // Cases the stepping catches (the note on issue 7 has the whole table: forward pushes
        // of biped7 are not caught yet).
        for (character, force) in [("biped7", -200.0), ("human16", 300.0)] {
            let (gaits, before, after, fell) = pushed_while_standing(character, force);
            assert!(!fell, "{character} fell from {force} N");
            assert_eq!(gaits, ["stand", "in_place", "stand"], "{character}");
            assert!(
                (after - before) * force > 0.0,
                "{character} stepped the wrong way"
            );
        }
    }
}
