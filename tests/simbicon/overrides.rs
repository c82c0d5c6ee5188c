//! Servo targets from outside the controller (`TargetOverride`): zero offsets change nothing,
//! offsets and targets reach the engine's servos exactly, bad values are refused.

use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Gait, JointCommand, SpawnOptions, TargetOverride, Walker};

use crate::{DT, SUBSTEPS};

fn walker(mode: ControlMode) -> (World, Walker) {
    let mut world = World::new(WorldDef {
        substeps: SUBSTEPS,
        ..WorldDef::default()
    })
    .expect("world");
    samples::flat_ground(&mut world, 200.0, 1.0).expect("ground");
    let character = Character::builtin("human16").expect("human16");
    let gait = Gait::builtin_for("human16", "walk").expect("walk");
    let w =
        Walker::spawn(&mut world, &character, gait, mode, &SpawnOptions::default()).expect("spawn");
    (world, w)
}

fn run(world: &mut World, w: &mut Walker, steps: usize) {
    for _ in 0..steps {
        w.step(world, DT).expect("step");
    }
}

/// The servo targets the engine holds now (rad), joint by joint.
fn servo_targets(world: &World, w: &Walker) -> Vec<f64> {
    w.biped()
        .joints()
        .iter()
        .map(|j| {
            world
                .servo(*j)
                .expect("joint")
                .map_or(f64::NAN, |s| s.target_angle)
        })
        .collect()
}

/// The controller's own servo targets of its last commands (rad).
fn controller_targets(w: &Walker) -> Vec<f64> {
    w.controller()
        .commands()
        .iter()
        .map(|c| match c {
            JointCommand::Servo(s) => s.target,
            JointCommand::Torque(_) => f64::NAN,
        })
        .collect()
}

#[test]
fn zero_offsets_change_nothing_and_offsets_and_targets_reach_the_servos() {
    let (mut plain_world, mut plain) = walker(ControlMode::Servo);
    let (mut world, mut w) = walker(ControlMode::Servo);
    let n = w.biped().joints().len();
    w.set_target_override(TargetOverride::Offsets(vec![0.0; n]))
        .expect("zero offsets");
    run(&mut plain_world, &mut plain, 480);
    run(&mut world, &mut w, 480);
    assert_eq!(world.state_hash(), plain_world.state_hash(), "bit for bit");

    let offsets: Vec<f64> = (0..n).map(|i| 0.01 * i as f64 - 0.05).collect();
    w.set_target_override(TargetOverride::Offsets(offsets.clone()))
        .expect("offsets");
    run(&mut world, &mut w, 1);
    let (held, own) = (servo_targets(&world, &w), controller_targets(&w));
    for i in 0..n {
        assert!((held[i] - (own[i] + offsets[i])).abs() < 1e-12, "joint {i}");
    }
    let pose: Vec<f64> = (0..n).map(|i| -0.02 * i as f64).collect();
    w.set_target_override(TargetOverride::Targets(pose.clone()))
        .expect("targets");
    run(&mut world, &mut w, 1);
    assert_eq!(servo_targets(&world, &w), pose);
    run(&mut world, &mut w, 60);
    assert_ne!(world.state_hash(), plain_world.state_hash());
    w.set_target_override(TargetOverride::None).expect("none");
    run(&mut world, &mut w, 1);
    assert_eq!(servo_targets(&world, &w), controller_targets(&w));
}

#[test]
fn bad_overrides_are_refused() {
    let (_, mut w) = walker(ControlMode::Servo);
    let n = w.biped().joints().len();
    let e = w
        .set_target_override(TargetOverride::Offsets(vec![0.0; n - 1]))
        .expect_err("one short");
    assert!(e.to_string().contains(&format!("{n} values")), "{e}");
    let mut nan = vec![0.0; n];
    nan[3] = f64::NAN;
    assert!(w.set_target_override(TargetOverride::Targets(nan)).is_err());
    let (_, mut torque) = walker(ControlMode::Torque);
    let e = torque
        .set_target_override(TargetOverride::Offsets(vec![0.0; n]))
        .expect_err("torque control");
    assert!(e.to_string().contains("servo control"), "{e}");
    assert_eq!(w.target_override(), &TargetOverride::None);
}
