//! # simbicon
//!
//! The SIMBICON walking controller of Yin, Loken and van de Panne, "SIMBICON: Simple Biped
//! Locomotion Control", SIGGRAPH 2007, for characters simulated by [`physics2d`].
//!
//! - [`Character`]: links, joints, feet and gains, from TOML files (built-ins: `biped7`, the
//!   paper's 7-link biped, and `human16`, a 16-link human from anthropometric data).
//! - [`Gait`]: a state machine of key poses with balance feedback, from TOML files (built-ins:
//!   `walk`, `run`, `crouch_walk`, `in_place`, `backwards`, with versions tuned for human16).
//! - [`Controller`]: the control laws. It knows no physics engine: it reads an
//!   [`Observation`] and writes [`JointCommand`]s.
//! - [`Biped`] and [`Walker`]: the adapter to physics2d: spawn, observe, apply, foot strikes,
//!   falls.
//!
//! ## Conventions
//! SI units (m, kg, s, rad, N, N m). Angles are counter-clockwise positive, +y is up and the
//! character faces +x, so hip flexion (thigh forward) is positive and knee flexion negative.
//!
//! ## Example
//! ```
//! use glam::DVec2;
//! use physics2d::{samples, World, WorldDef};
//! use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};
//!
//! let mut world = World::new(WorldDef { substeps: 2, ..WorldDef::default() })?;
//! samples::flat_ground(&mut world, 50.0, 1.0)?;
//! let human = Character::builtin("human16")?;
//! let walk = Gait::builtin_for("human16", "walk")?;
//! let mut walker = Walker::spawn(&mut world, &human, walk, ControlMode::Servo, &SpawnOptions::default())?;
//! for _ in 0..240 {
//!     walker.step(&mut world, 1.0 / 240.0)?;
//! }
//! let (com, _velocity) = walker.biped().center_of_mass(&world)?;
//! assert!(com.x > 0.0 && !walker.has_fallen());
//! # Ok::<(), simbicon::Error>(())
//! ```

#![forbid(unsafe_code)]

mod adapter;
mod bound;
mod character;
mod controller;
mod gait;
mod signals;
mod stand;

pub use adapter::{Biped, Event, GroundContacts, SpawnOptions, TargetOverride, Walker};
pub use character::{Character, Gains, Joint, Link, LinkShape, Side};
pub use controller::Controller;
pub use datafile::LoadError;
pub use gait::{
    DoubleSupport, EndCondition, GainOverride, Gait, GaitState, SlowGait, SpeedTracking,
};
pub use signals::{ControlMode, Feedback, JointCommand, Observation, ServoCommand};

/// Any error of this crate: a bad file, or the physics engine refusing a call.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A character or gait file was malformed.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The physics engine rejected a call.
    #[error(transparent)]
    Physics(#[from] physics2d::PhysicsError),
    /// An argument out of its range: what it was and why it cannot be used.
    #[error("{0}")]
    Argument(String),
}
