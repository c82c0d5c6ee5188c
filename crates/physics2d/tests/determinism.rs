//! Determinism: the same scene gives bit-identical states, in debug and release builds.
//!
//! CI runs this file in both profiles (`.ci/run`). If a change to the engine alters the
//! physics on purpose, the golden hash below changes: run
//! `cargo test -p physics2d --test determinism -- --nocapture`, check the scene still behaves, and
//! paste the printed hash into `GOLDEN_HASH`.

use glam::DVec2;
use physics2d::samples::{self, RagdollOptions};
use physics2d::{Circle, Shape, ShapeDef, World, WorldDef};

const GOLDEN_HASH: u64 = 0x51b4_13d9_dc8e_3a41;

/// The determinism scene: ground, a pyramid, three ragdolls and ten bouncing balls.
fn scene() -> World {
    let mut w = World::new(WorldDef::default()).expect("world");
    samples::flat_ground(&mut w, 30.0, 0.8).expect("ground");
    samples::pyramid(&mut w, DVec2::new(6.0, 0.0), 6, 0.25, 0.0).expect("pyramid");
    let spec = samples::human16();
    for i in 0..3 {
        samples::spawn_ragdoll(
            &mut w,
            &spec,
            &RagdollOptions {
                position: DVec2::new(-4.0 + 1.5 * i as f64, 0.5 * i as f64),
                group: -(i + 1),
                ..RagdollOptions::default()
            },
        )
        .expect("ragdoll");
    }
    for i in 0..10 {
        let b = w
            .create_body(&physics2d::BodyDef {
                position: DVec2::new(-6.0 + 1.3 * i as f64, 4.0 + 0.2 * i as f64),
                linear_velocity: DVec2::new(1.0, -2.0),
                ..physics2d::BodyDef::default()
            })
            .expect("ball");
        w.create_shape(
            b,
            &ShapeDef {
                restitution: 0.4,
                ..ShapeDef::default()
            },
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: 0.2,
            }),
        )
        .expect("shape");
    }
    w
}

fn run(w: &mut World, steps: usize) {
    for _ in 0..steps {
        w.step(1.0 / 60.0).expect("step");
    }
}

fn scene_hash() -> u64 {
    let mut w = scene();
    run(&mut w, 300);
    w.state_hash()
}

#[test]
fn same_scene_gives_identical_state() {
    assert_eq!(scene_hash(), scene_hash());
}

/// A clone taken in the middle of a run (contacts with their impulses and kept manifolds, the
/// solver's kept schedules, the broad phase's tree) steps on bit for bit like the world it was
/// taken from.
#[test]
fn a_clone_steps_on_exactly_like_its_original() {
    let mut w = scene();
    run(&mut w, 150);
    let mut copy = w.clone();
    run(&mut w, 150);
    run(&mut copy, 150);
    assert_eq!(copy.state_hash(), w.state_hash());
    assert_eq!(w.state_hash(), scene_hash());
}

#[test]
fn golden_hash_is_unchanged() {
    let hash = scene_hash();
    eprintln!("determinism scene hash: {hash:#018x}");
    assert_eq!(
        hash, GOLDEN_HASH,
        "the physics changed: if that is intended, set GOLDEN_HASH to {hash:#018x} (see this file's docs)"
    );
}

/// Joints of every kind interleaved: plain revolute joints (solved from compact rows), servoed
/// and limited ones (solved from their records) and a drag joint, in one world, so the solve
/// order across kinds is guarded too.
fn mixed_joints_hash() -> u64 {
    let mut scene = physics2d::samples::Scene::default();
    scene.ragdoll_row(2, 1.5);
    scene.ball_and_chain(DVec2::new(0.0, 8.0), 12);
    scene.joint_grid(DVec2::new(6.0, 3.0), 5);
    let mut w = World::new(WorldDef::default()).expect("world");
    let handles = scene.build(&mut w).expect("scene");
    let body = handles.bodies[5];
    w.create_drag_joint(&physics2d::DragJointDef {
        body,
        local_anchor: DVec2::ZERO,
        target: DVec2::new(1.0, 6.0),
        hertz: 5.0,
        damping_ratio: 0.7,
        max_force: 2000.0,
    })
    .expect("drag");
    for _ in 0..240 {
        w.step(1.0 / 60.0).expect("step");
    }
    w.state_hash()
}

const GOLDEN_MIXED_HASH: u64 = 0xcbbd_78b3_ba94_9280;

#[test]
fn golden_hash_of_mixed_joints_is_unchanged() {
    let hash = mixed_joints_hash();
    eprintln!("mixed joints scene hash: {hash:#018x}");
    assert_eq!(
        hash, GOLDEN_MIXED_HASH,
        "the physics changed: if that is intended, set GOLDEN_MIXED_HASH to {hash:#018x}"
    );
}
