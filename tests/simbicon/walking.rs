//! The behaviours SIMBICON must show (the simbicon issue's list, with its thresholds).

use simbicon::ControlMode;

use crate::{Ground, Push, Run, simulate};

/// biped7 walks `gait` for 60 s in the paper's setting: explicit PD torques, 0.5 ms steps.
fn paper_setting(gait: &'static str) -> crate::Outcome {
    let run = Run {
        mode: ControlMode::Torque,
        dt: 0.0005,
        substeps: 1,
        seconds: 60.0,
        ..Run::new("biped7", gait)
    };
    let o = simulate(&run);
    eprintln!("biped7 {gait}, explicit PD, dt 0.5 ms: {o:?}");
    assert_eq!(o.fell_at, None);
    o
}

#[test]
fn biped7_paper_walk_with_explicit_pd_at_half_a_millisecond() {
    let o = paper_setting("paper_walk");
    assert!(
        (0.8..=1.2).contains(&o.mean_speed),
        "mean speed {} m/s",
        o.mean_speed
    );
    assert!(
        (0.30..=0.42).contains(&o.mean_step_length),
        "mean step length {} m",
        o.mean_step_length
    );
}

/// The tuned walk keeps working in the paper's setting too.
#[test]
fn biped7_tuned_walk_with_explicit_pd_at_half_a_millisecond() {
    let o = paper_setting("walk");
    assert!(
        (0.8..=1.3).contains(&o.mean_speed),
        "mean speed {} m/s",
        o.mean_speed
    );
}

#[test]
fn biped7_walks_with_servos_at_large_time_steps() {
    for (dt, substeps) in [(1.0 / 240.0, 2), (1.0 / 120.0, 4), (1.0 / 60.0, 4)] {
        let run = Run {
            dt,
            substeps,
            seconds: 60.0,
            ..Run::new("biped7", "walk")
        };
        let o = simulate(&run);
        eprintln!("biped7 walk, servos, dt {dt:.5} s x {substeps}: {o:?}");
        assert_eq!(o.fell_at, None, "fell at dt {dt}");
        assert!(
            o.mean_speed > 0.5,
            "mean speed {} m/s at dt {dt}",
            o.mean_speed
        );
    }
}

#[test]
fn human16_walks_for_a_minute() {
    let run = Run {
        seconds: 60.0,
        ..Run::new("human16", "walk")
    };
    let o = simulate(&run);
    eprintln!("human16 walk: {o:?}");
    assert_eq!(o.fell_at, None);
    assert!(
        (0.6..=1.5).contains(&o.mean_speed),
        "mean speed {} m/s",
        o.mean_speed
    );
}

#[test]
fn both_characters_step_in_place_and_walk_backwards() {
    for character in ["biped7", "human16"] {
        let o = simulate(&Run::new(character, "in_place"));
        eprintln!("{character} in place: {o:?}");
        assert_eq!(o.fell_at, None, "{character} fell stepping in place");
        assert!(
            o.mean_speed.abs() < 0.1,
            "{character} in place drifts at {} m/s",
            o.mean_speed
        );
        assert!(
            o.strikes > 30,
            "{character} is stepping, not standing: {} strikes",
            o.strikes
        );

        let o = simulate(&Run::new(character, "backwards"));
        eprintln!("{character} backwards: {o:?}");
        assert_eq!(o.fell_at, None, "{character} fell walking backwards");
        assert!(
            o.mean_speed < -0.3,
            "{character} backwards at only {} m/s",
            o.mean_speed
        );
    }
}

#[test]
fn walkers_survive_250_n_pushes_forwards_and_backwards() {
    for character in ["biped7", "human16"] {
        // Six moments spread over a step (about 0.36 s), each direction.
        for i in 0..6 {
            for force in [250.0, -250.0] {
                let time = 10.0 + 0.06 * f64::from(i);
                let run = Run {
                    pushes: vec![Push {
                        time,
                        force,
                        duration: 0.2,
                    }],
                    ..Run::new(character, "walk")
                };
                let o = simulate(&run);
                assert_eq!(
                    o.fell_at, None,
                    "{character} fell after {force} N at {time} s"
                );
                assert!(o.mean_speed > 0.5, "{character} stopped after the push");
            }
        }
        eprintln!("{character}: survived 250 N x 0.2 s at 6 moments, both ways");
    }
}

#[test]
fn a_push_far_too_large_is_a_detected_fall_without_nan() {
    for character in ["biped7", "human16"] {
        let run = Run {
            pushes: vec![Push {
                time: 5.0,
                force: 3000.0,
                duration: 0.2,
            }],
            seconds: 10.0,
            ..Run::new(character, "walk")
        };
        let o = simulate(&run);
        eprintln!("{character} 3000 N push: {o:?}");
        let fell = o.fell_at.expect("a 3000 N push must topple the walker");
        assert!((5.0..7.0).contains(&fell), "fell at {fell} s");
        assert!(!o.non_finite, "NaN in the world");
    }
}

#[test]
fn walkers_climb_5_degrees_and_descend_10_degrees() {
    for character in ["biped7", "human16"] {
        for degrees in [5.0, -10.0_f64] {
            let run = Run {
                ground: Ground::Slope(degrees),
                seconds: 40.0,
                ..Run::new(character, "walk")
            };
            let o = simulate(&run);
            // The slope starts at x = 2 m; 20 m along it is 2 + 20 cos(angle) m of travel.
            let needed = 2.0 + 20.0 * degrees.to_radians().cos();
            eprintln!("{character} on {degrees} degrees: {o:?}");
            assert!(
                o.distance > needed,
                "{character} made {} m of {needed} on {degrees} degrees (fell at {:?})",
                o.distance,
                o.fell_at
            );
        }
    }
}

#[test]
fn a_2_kg_ball_at_8_m_per_s_does_not_topple_the_walker() {
    for character in ["biped7", "human16"] {
        let run = Run {
            ball: Some((5.0, 8.0)),
            ..Run::new(character, "walk")
        };
        let o = simulate(&run);
        eprintln!("{character} hit by a ball: {o:?}");
        assert_eq!(o.fell_at, None, "{character} fell");
    }
}

#[test]
fn walking_is_deterministic() {
    let hash = || {
        let mut world = physics2d::World::new(physics2d::WorldDef {
            substeps: crate::SUBSTEPS,
            ..physics2d::WorldDef::default()
        })
        .expect("world");
        physics2d::samples::flat_ground(&mut world, 50.0, 1.0).expect("ground");
        let human = simbicon::Character::builtin("human16").expect("human16");
        let walk = simbicon::Gait::builtin_for("human16", "walk").expect("walk");
        let mut walker = simbicon::Walker::spawn(
            &mut world,
            &human,
            walk,
            ControlMode::Servo,
            &simbicon::SpawnOptions::default(),
        )
        .expect("walker");
        for _ in 0..1200 {
            walker.step(&mut world, crate::DT).expect("step");
        }
        world.state_hash()
    };
    assert_eq!(hash(), hash());
}
