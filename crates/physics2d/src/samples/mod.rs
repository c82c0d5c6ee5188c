//! Scene builders shared by the tests, the benchmarks and the tools: ground, stacks, pyramids,
//! chains, a joint grid, Box2D's card house and arch, and a 16-link human ragdoll.
//!
//! They live outside the engine proper (they use only the public API), as Box2D's `shared/`
//! folder does, so every consumer builds exactly the same scene.

mod human;
mod scene;
mod scenes;

use glam::DVec2;

pub use human::{
    HUMAN_HEIGHT, HUMAN_MASS, JointSpec, LinkShape, LinkSpec, Ragdoll, RagdollOptions, RagdollSpec,
    human16, spawn_ragdoll,
};

pub use scene::{Scene, SceneBody, SceneHandles, SceneJoint, SceneShape};
pub use scenes::RagdollParts;

use crate::{
    BodyDef, BodyId, BodyType, Capsule, JointId, PhysicsError, RevoluteJointDef, Shape, ShapeDef,
    World,
};

/// A static body with a flat segment from `x = -half_width` to `+half_width` at `y = 0` (m).
pub fn flat_ground(
    world: &mut World,
    half_width: f64,
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let mut scene = Scene::default();
    scene.flat_ground(half_width, friction);
    first_body(scene.build(world)?)
}

/// A static box ground whose top face is at `y = 0`, centred on `x` (m).
pub fn box_ground(
    world: &mut World,
    center_x: f64,
    half_width: f64,
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let mut scene = Scene::default();
    scene.box_ground(center_x, half_width, friction);
    first_body(scene.build(world)?)
}

fn first_body(handles: SceneHandles) -> Result<BodyId, PhysicsError> {
    handles
        .bodies
        .first()
        .copied()
        .ok_or_else(|| PhysicsError::OutOfRange {
            what: "scene",
            reason: "no body was built".into(),
        })
}

/// A dynamic body placed and moving as `def` says, with one `shape` of total `mass` (kg):
/// thrown balls and boxes. A shape without area (a segment) gets density 1.
pub fn body_with_mass(
    world: &mut World,
    def: &BodyDef,
    shape: Shape,
    mass: f64,
) -> Result<BodyId, PhysicsError> {
    let unit = shape.mass_data(1.0).mass;
    let density = if unit > 0.0 { mass / unit } else { 1.0 };
    let body = world.create_body(&BodyDef {
        body_type: BodyType::Dynamic,
        ..*def
    })?;
    world.create_shape(
        body,
        &ShapeDef {
            density,
            ..ShapeDef::default()
        },
        shape,
    )?;
    Ok(body)
}

/// Solver2D's vertical stack: `count` boxes of half-size 0.5 m, friction 0.3, alternating
/// 0.01 m sideways offsets, bottom box resting on `y = 0` at `x` (m). Bottom first.
pub fn vertical_stack(
    world: &mut World,
    origin: DVec2,
    count: usize,
) -> Result<Vec<BodyId>, PhysicsError> {
    let mut scene = Scene::default();
    scene.vertical_stack(origin, count);
    Ok(scene.build(world)?.bodies)
}

/// A pyramid of boxes of half-size `half` (m) with `base` boxes in the bottom row, resting on
/// `y = origin.y`, centred on `origin.x`; `spacing` (m) between neighbours (0 for touching, or
/// negative to start them overlapped). Bottom row first.
pub fn pyramid(
    world: &mut World,
    origin: DVec2,
    base: usize,
    half: f64,
    spacing: f64,
) -> Result<Vec<BodyId>, PhysicsError> {
    let mut scene = Scene::default();
    scene.pyramid(origin, base, half, spacing);
    Ok(scene.build(world)?.bodies)
}

/// Solver2D's high mass ratio: two small boxes (half-size 0.5 m) 4 m apart under a 10 x 10 m
/// box of the same density (400:1). Returns (small boxes, big box).
pub fn high_mass_ratio(world: &mut World) -> Result<(Vec<BodyId>, BodyId), PhysicsError> {
    let mut scene = Scene::default();
    scene.dynamic_box(DVec2::new(-2.0, 0.5), 0.5, 1.0, 0.6);
    scene.dynamic_box(DVec2::new(2.0, 0.5), 0.5, 1.0, 0.6);
    scene.dynamic_box(DVec2::new(0.0, 6.0), 5.0, 1.0, 0.6);
    let b = scene.build(world)?.bodies;
    Ok((vec![b[0], b[1]], b[2]))
}

/// A chain of `count` capsules (1 m long between cap centres, radius 0.125 m, density 20)
/// hanging from a static pivot at `anchor` (m) towards +x, ending in a ball of radius 4 m and
/// density 80: about 670:1. Returns (links, joints, ball).
pub fn ball_and_chain(
    world: &mut World,
    anchor: DVec2,
    count: usize,
) -> Result<(Vec<BodyId>, Vec<JointId>, BodyId), PhysicsError> {
    let mut scene = Scene::default();
    let (links, _, ball) = scene.ball_and_chain(anchor, count);
    let built = scene.build(world)?;
    Ok((
        links.iter().map(|&i| built.bodies[i]).collect(),
        built.joints,
        built.bodies[ball],
    ))
}

/// A chain of `count` capsules (length 1 m, radius 0.1 m) whose joints start `gap` (m) apart,
/// pinned at `anchor`: the stretched-chain recovery test. Returns the joints.
pub fn stretched_chain(
    world: &mut World,
    anchor: DVec2,
    count: usize,
    gap: f64,
) -> Result<Vec<JointId>, PhysicsError> {
    let pin = world.create_body(&BodyDef {
        body_type: BodyType::Static,
        position: anchor,
        ..BodyDef::default()
    })?;
    let pitch = 1.0 + gap;
    let mut joints = Vec::with_capacity(count);
    let mut prev = (pin, DVec2::ZERO);
    for i in 0..count {
        let center = anchor + DVec2::new(0.5 + gap + i as f64 * pitch, 0.0);
        let b = world.create_body(&BodyDef {
            position: center,
            ..BodyDef::default()
        })?;
        world.create_shape(
            b,
            &ShapeDef {
                filter: crate::Filter {
                    group: -8,
                    ..crate::Filter::default()
                },
                ..ShapeDef::default()
            },
            Shape::Capsule(Capsule {
                center1: DVec2::new(-0.5, 0.0),
                center2: DVec2::new(0.5, 0.0),
                radius: 0.1,
            }),
        )?;
        let def = RevoluteJointDef {
            local_anchor_a: prev.1,
            local_anchor_b: DVec2::new(-0.5, 0.0),
            ..RevoluteJointDef::new(prev.0, b)
        };
        joints.push(world.create_revolute_joint(&def)?);
        prev = (b, DVec2::new(0.5, 0.0));
    }
    Ok(joints)
}

/// Box2D's joint grid: `n x n` circles (radius 0.4 m) 1 m apart, each joined to its right and
/// lower neighbour; the top row is static. Returns (bodies row-major from the top, joints).
pub fn joint_grid(
    world: &mut World,
    origin: DVec2,
    n: usize,
) -> Result<(Vec<BodyId>, Vec<JointId>), PhysicsError> {
    let mut scene = Scene::default();
    scene.joint_grid(origin, n);
    let built = scene.build(world)?;
    Ok((built.bodies, built.joints))
}

/// `count` human ragdolls standing side by side `spacing` (m) apart on flat ground, each holding
/// its pose with servos. Returns the world's ragdolls.
pub fn ragdoll_row(
    world: &mut World,
    count: usize,
    spacing: f64,
) -> Result<Vec<Ragdoll>, PhysicsError> {
    let mut scene = Scene::default();
    let parts = scene.ragdoll_row(count, spacing);
    let built = scene.build(world)?;
    Ok(parts.iter().map(|p| p.resolve(&built)).collect())
}
