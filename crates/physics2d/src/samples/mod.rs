//! Scene builders shared by the tests, the benchmarks and the tools: ground, stacks, pyramids,
//! chains, a joint grid and a 16-link human ragdoll.
//!
//! They live outside the engine proper (they use only the public API), as Box2D's `shared/`
//! folder does, so every consumer builds exactly the same scene.

mod human;

use glam::DVec2;

pub use human::{
    HUMAN_HEIGHT, HUMAN_MASS, JointSpec, LinkShape, LinkSpec, Ragdoll, RagdollOptions, RagdollSpec,
    human16, spawn_ragdoll,
};

use crate::{
    BodyDef, BodyId, BodyType, Capsule, Circle, JointId, PhysicsError, Polygon, RevoluteJointDef,
    Segment, Shape, ShapeDef, World,
};

/// A static body with a flat segment from `x = -half_width` to `+half_width` at `y = 0` (m).
pub fn flat_ground(
    world: &mut World,
    half_width: f64,
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let ground = world.create_body(&BodyDef {
        body_type: BodyType::Static,
        ..BodyDef::default()
    })?;
    world.create_shape(
        ground,
        &ShapeDef {
            friction,
            ..ShapeDef::default()
        },
        Shape::Segment(Segment {
            point1: DVec2::new(-half_width, 0.0),
            point2: DVec2::new(half_width, 0.0),
        }),
    )?;
    Ok(ground)
}

/// A static box ground whose top face is at `y = 0`, centred on `x` (m).
pub fn box_ground(
    world: &mut World,
    center_x: f64,
    half_width: f64,
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let ground = world.create_body(&BodyDef {
        body_type: BodyType::Static,
        position: DVec2::new(center_x, -1.0),
        ..BodyDef::default()
    })?;
    world.create_shape(
        ground,
        &ShapeDef {
            friction,
            ..ShapeDef::default()
        },
        Shape::Polygon(Polygon::make_box(half_width, 1.0)?),
    )?;
    Ok(ground)
}

fn dynamic_box(
    world: &mut World,
    position: DVec2,
    half: f64,
    density: f64,
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let b = world.create_body(&BodyDef {
        position,
        ..BodyDef::default()
    })?;
    world.create_shape(
        b,
        &ShapeDef {
            friction,
            density,
            ..ShapeDef::default()
        },
        Shape::Polygon(Polygon::make_box(half, half)?),
    )?;
    Ok(b)
}

/// Solver2D's vertical stack: `count` boxes of half-size 0.5 m, friction 0.3, alternating
/// 0.01 m sideways offsets, bottom box resting on `y = 0` at `x` (m). Bottom first.
pub fn vertical_stack(
    world: &mut World,
    origin: DVec2,
    count: usize,
) -> Result<Vec<BodyId>, PhysicsError> {
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let offset = if i % 2 == 0 { -0.01 } else { 0.01 };
        let p = origin + DVec2::new(offset, 0.5 + i as f64);
        out.push(dynamic_box(world, p, 0.5, 1.0, 0.3)?);
    }
    Ok(out)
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
    let mut out = Vec::with_capacity(base * (base + 1) / 2);
    let pitch = 2.0 * half + spacing;
    for row in 0..base {
        let n = base - row;
        let x0 = origin.x - 0.5 * (n as f64 - 1.0) * pitch;
        let y = origin.y + half + row as f64 * pitch;
        for i in 0..n {
            out.push(dynamic_box(
                world,
                DVec2::new(x0 + i as f64 * pitch, y),
                half,
                1.0,
                0.6,
            )?);
        }
    }
    Ok(out)
}

/// Solver2D's high mass ratio: two small boxes (half-size 0.5 m) 4 m apart under a 10 x 10 m
/// box of the same density (400:1). Returns (small boxes, big box).
pub fn high_mass_ratio(world: &mut World) -> Result<(Vec<BodyId>, BodyId), PhysicsError> {
    let a = dynamic_box(world, DVec2::new(-2.0, 0.5), 0.5, 1.0, 0.6)?;
    let b = dynamic_box(world, DVec2::new(2.0, 0.5), 0.5, 1.0, 0.6)?;
    let big = dynamic_box(world, DVec2::new(0.0, 6.0), 5.0, 1.0, 0.6)?;
    Ok((vec![a, b], big))
}

/// A chain of `count` capsules (1 m long between cap centres, radius 0.125 m, density 20)
/// hanging from a static pivot at `anchor` (m) towards +x, ending in a ball of radius 4 m and
/// density 80: about 670:1. Returns (links, joints, ball).
pub fn ball_and_chain(
    world: &mut World,
    anchor: DVec2,
    count: usize,
) -> Result<(Vec<BodyId>, Vec<JointId>, BodyId), PhysicsError> {
    let pin = world.create_body(&BodyDef {
        body_type: BodyType::Static,
        position: anchor,
        ..BodyDef::default()
    })?;
    let def = ShapeDef {
        density: 20.0,
        filter: crate::Filter {
            group: -7,
            ..crate::Filter::default()
        },
        ..ShapeDef::default()
    };
    let mut links = Vec::with_capacity(count);
    let mut joints = Vec::with_capacity(count + 1);
    let mut prev = pin;
    for i in 0..count {
        let b = world.create_body(&BodyDef {
            position: anchor + DVec2::new(0.5 + i as f64, 0.0),
            ..BodyDef::default()
        })?;
        world.create_shape(
            b,
            &def,
            Shape::Capsule(Capsule {
                center1: DVec2::new(-0.5, 0.0),
                center2: DVec2::new(0.5, 0.0),
                radius: 0.125,
            }),
        )?;
        let jd = world.revolute_def_at(prev, b, anchor + DVec2::new(i as f64, 0.0))?;
        joints.push(world.create_revolute_joint(&jd)?);
        links.push(b);
        prev = b;
    }
    let ball_radius = 4.0;
    let ball = world.create_body(&BodyDef {
        position: anchor + DVec2::new(count as f64 + ball_radius, 0.0),
        ..BodyDef::default()
    })?;
    world.create_shape(
        ball,
        &ShapeDef {
            density: 80.0,
            ..def
        },
        Shape::Circle(Circle {
            center: DVec2::ZERO,
            radius: ball_radius,
        }),
    )?;
    let jd = world.revolute_def_at(prev, ball, anchor + DVec2::new(count as f64, 0.0))?;
    joints.push(world.create_revolute_joint(&jd)?);
    Ok((links, joints, ball))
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
    let mut bodies = Vec::with_capacity(n * n);
    let def = ShapeDef {
        filter: crate::Filter {
            category_bits: 2,
            mask_bits: !2,
            group: 0,
        },
        ..ShapeDef::default()
    };
    for row in 0..n {
        for col in 0..n {
            let b = world.create_body(&BodyDef {
                body_type: if row == 0 {
                    BodyType::Static
                } else {
                    BodyType::Dynamic
                },
                position: origin + DVec2::new(col as f64, -(row as f64)),
                ..BodyDef::default()
            })?;
            world.create_shape(
                b,
                &def,
                Shape::Circle(Circle {
                    center: DVec2::ZERO,
                    radius: 0.4,
                }),
            )?;
            bodies.push(b);
        }
    }
    let mut joints = Vec::with_capacity(2 * n * n);
    for row in 0..n {
        for col in 0..n {
            let here = bodies[row * n + col];
            let p = origin + DVec2::new(col as f64, -(row as f64));
            if col + 1 < n && row > 0 {
                let right = bodies[row * n + col + 1];
                let jd = world.revolute_def_at(here, right, p + DVec2::new(0.5, 0.0))?;
                joints.push(world.create_revolute_joint(&jd)?);
            }
            if row + 1 < n {
                let below = bodies[(row + 1) * n + col];
                let jd = world.revolute_def_at(here, below, p + DVec2::new(0.0, -0.5))?;
                joints.push(world.create_revolute_joint(&jd)?);
            }
        }
    }
    Ok((bodies, joints))
}

/// `count` human ragdolls standing side by side `spacing` (m) apart on flat ground, each holding
/// its pose with servos. Returns the world's ragdolls.
pub fn ragdoll_row(
    world: &mut World,
    count: usize,
    spacing: f64,
) -> Result<Vec<Ragdoll>, PhysicsError> {
    let spec = human16();
    let half = 0.5 * spacing * count as f64 + 5.0;
    flat_ground(world, half, 0.8)?;
    (0..count)
        .map(|i| {
            let x = (i as f64 - 0.5 * (count as f64 - 1.0)) * spacing;
            spawn_ragdoll(
                world,
                &spec,
                &RagdollOptions {
                    position: DVec2::new(x, 0.0),
                    group: -(i as i32) - 1,
                    ..RagdollOptions::default()
                },
            )
        })
        .collect()
}
