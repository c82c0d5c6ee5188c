//! A warm world allocates nothing per step. This is its own test binary because it installs a
//! counting global allocator, which must not see other tests' allocations; for the same reason
//! its scenes run one after the other in one test (tests run on threads side by side).

use std::alloc::System;

use glam::DVec2;
use physics2d::samples::{self, RagdollOptions};
use physics2d::{World, WorldDef};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Warms `w` up for 600 steps (until every contact the scene will make has been made), then
/// checks that 120 more steps allocate nothing.
fn warm_steps_do_not_allocate(w: &mut World, scene: &str) {
    for _ in 0..600 {
        w.step(1.0 / 60.0).expect("step");
    }
    let region = Region::new(GLOBAL);
    for _ in 0..120 {
        w.step(1.0 / 60.0).expect("step");
    }
    let stats = region.change();
    assert_eq!(
        stats.allocations + stats.reallocations,
        0,
        "a warm step of {scene} allocated: {stats:?}"
    );
}

#[test]
fn warm_steps_do_not_allocate_in_any_scene() {
    // Ground, a pyramid and two ragdolls that fall over.
    let mut w = World::new(WorldDef::default()).expect("world");
    samples::flat_ground(&mut w, 20.0, 0.8).expect("ground");
    samples::pyramid(&mut w, DVec2::new(5.0, 0.0), 5, 0.25, 0.0).expect("pyramid");
    let spec = samples::human16();
    for i in 0..2 {
        samples::spawn_ragdoll(
            &mut w,
            &spec,
            &RagdollOptions {
                position: DVec2::new(-3.0 + 2.0 * i as f64, 0.2),
                group: -(i + 1),
                ..RagdollOptions::default()
            },
        )
        .expect("ragdoll");
    }
    warm_steps_do_not_allocate(&mut w, "ragdolls and a pyramid");
    // A 1000 kg box on a 1 kg box: the shock pass runs every step.
    let mut scene = samples::Scene::default();
    scene.heavy_on_light(1000.0);
    let mut w = World::new(WorldDef::default()).expect("world");
    scene.build(&mut w).expect("scene");
    warm_steps_do_not_allocate(&mut w, "a heavy box on a light one");
}
