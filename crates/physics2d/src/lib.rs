//! # physics2d
//!
//! A 2D rigid-body engine written for articulated characters: sequential impulses in the
//! Box2D v3 "soft step" style (sub-steps, soft constraints, warm starting, relax pass), with
//! revolute joints that carry limits, motors and implicit PD servos, contacts with friction and
//! restitution, a mouse-drag joint, and circles, capsules, convex polygons and static segments
//! and polylines for terrain.
//!
//! ## Conventions
//! SI units everywhere: metres, kilograms, seconds, radians, newtons, newton-metres. Angles are
//! counter-clockwise positive, +y is up. Numbers are `f64`; vectors are [`glam::DVec2`].
//!
//! ## A first world
//! ```
//! use physics2d::glam::DVec2;
//! use physics2d::{BodyDef, BodyType, Circle, Segment, Shape, ShapeDef, World, WorldDef};
//!
//! let mut world = World::new(WorldDef::default())?;
//! let ground = world.create_body(&BodyDef { body_type: BodyType::Static, ..BodyDef::default() })?;
//! world.create_shape(ground, &ShapeDef::default(), Shape::Segment(Segment {
//!     point1: DVec2::new(-10.0, 0.0),
//!     point2: DVec2::new(10.0, 0.0),
//! }))?;
//! let ball = world.create_body(&BodyDef { position: DVec2::new(0.0, 2.0), ..BodyDef::default() })?;
//! world.create_shape(ball, &ShapeDef::default(), Shape::Circle(Circle { center: DVec2::ZERO, radius: 0.25 }))?;
//! for _ in 0..240 {
//!     world.step(1.0 / 60.0)?;
//! }
//! let y = world.body_position(ball)?.y;
//! assert!((y - 0.25).abs() < 0.01, "the ball rests on the ground: y = {y}");
//! # Ok::<(), physics2d::PhysicsError>(())
//! ```
//!
//! ## The step
//! [`World::step`] lists its stages in order; `ARCHITECTURE.md` at the repository root explains
//! them, and the soft-constraint maths is in the `softness` module docs (`docs/softness.md`).
//!
//! ## FAQ
//! - *Why is nothing moving?* Bodies are dynamic by default but a world needs `step` calls;
//!   static bodies never move, kinematic ones only with the velocity you give them.
//! - *Why do two linked bodies not collide?* Bodies joined by a joint do not collide unless the
//!   joint's `collide_connected` is set; use a negative filter `group` to keep a whole character
//!   from colliding with itself.
//! - *How stiff may a servo be?* As stiff as you like: the servo is solved implicitly and is
//!   stable at any time step; its torque is capped by `max_torque`.
//! - *Errors?* Every call that takes numbers rejects NaN and infinities with
//!   [`PhysicsError`]; stale ids are rejected too. The world never holds a NaN.

#![forbid(unsafe_code)]

mod body;
mod collide;
mod collision;
mod constants;
mod contact;
mod error;
mod id;
mod joint;
mod lanes;
mod lanes32;
mod levels;
mod math;
mod query;
mod shape;
mod softness;
mod solver;
mod step;
mod world;

pub mod samples;

/// The vector math physics2d is written in: `physics2d::glam::DVec2` is the type every
/// position, velocity and force takes, whatever version of `glam` the caller adds.
pub use glam;

pub use body::{BodyDef, BodyMotion, BodyType};
pub use collision::Aabb;
pub use contact::{ContactInfo, ContactPoint};
pub use error::PhysicsError;
pub use id::{BodyId, JointId, ShapeId};
pub use joint::{DragJointDef, JointTorques, RevoluteJointDef, RevoluteState, Servo};
pub use math::{Rot, Transform};
pub use query::RayHit;
pub use shape::{
    Capsule, Circle, Filter, MAX_POLYGON_VERTICES, MIN_EDGE_LENGTH, MassData, Polygon, Segment,
    Shape, ShapeDef,
};
pub use world::{World, WorldDef};
