//! Workspace-level tests of the physics2d engine: analytic checks against the laws of motion,
//! Solver2D's quality scenes, servo-held ragdolls, the API's guards and determinism.
//!
//! Every threshold is written in the test that checks it; `cargo test -- --nocapture` prints
//! the measured figures beside them.

mod analytic;
mod api;
mod ragdoll;
mod scenes;

use glam::DVec2;
use physics2d::{BodyDef, BodyId, BodyType, Circle, Shape, ShapeDef, World, WorldDef};

/// A world with default settings (60 Hz x 4 sub-steps is the step the tests use unless said).
pub(crate) fn world() -> World {
    World::new(WorldDef::default()).expect("default world")
}

/// A world without gravity.
pub(crate) fn world_without_gravity() -> World {
    World::new(WorldDef {
        gravity: DVec2::ZERO,
        ..WorldDef::default()
    })
    .expect("world")
}

/// A dynamic ball.
pub(crate) fn ball(world: &mut World, position: DVec2, radius: f64, def: ShapeDef) -> BodyId {
    let b = world
        .create_body(&BodyDef {
            position,
            ..BodyDef::default()
        })
        .expect("body");
    world
        .create_shape(
            b,
            &def,
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius,
            }),
        )
        .expect("shape");
    b
}

/// A static body at the origin.
pub(crate) fn static_body(world: &mut World) -> BodyId {
    world
        .create_body(&BodyDef {
            body_type: BodyType::Static,
            ..BodyDef::default()
        })
        .expect("static body")
}

/// Steps `seconds` of simulated time at `dt`, calling `each` after every step.
pub(crate) fn run(world: &mut World, dt: f64, seconds: f64, mut each: impl FnMut(&World)) {
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        world.step(dt).expect("step");
        assert!(
            !world.has_non_finite(),
            "NaN in the world at t = {}",
            world.time()
        );
        each(world);
    }
}
