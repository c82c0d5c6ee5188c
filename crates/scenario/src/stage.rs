//! The stage every run starts from: a world, its terrain, and a character standing on the
//! ground at a given place. The runner, the viewer and `biped2d render` all build it here.

use glam::DVec2;
use physics2d::{BodyId, World, WorldDef};
use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};

use crate::Error;
use crate::file::Scenario;
use crate::terrain::{Terrain, build_ground, height_at};

/// What a stage is made of.
#[derive(Clone, Debug)]
pub struct StageDef<'a> {
    /// The character.
    pub character: &'a Character,
    /// The gait it starts in.
    pub gait: Gait,
    /// Servo (implicit PD) or torque (explicit PD).
    pub control: ControlMode,
    /// Physics sub-steps per step.
    pub substeps: u32,
    /// The ground.
    pub terrain: &'a Terrain,
    /// Seed of random terrain.
    pub seed: u64,
    /// Ground friction (dimensionless).
    pub friction: f64,
    /// Where the character stands (m, along x); it is put on the ground there.
    pub x: f64,
    /// How far the terrain reaches each side of `x` (m).
    pub reach: f64,
    /// Where the terrain is laid from (m): its features begin `start` past `origin.x`, the flat
    /// ground before them at `origin.y` (zero for a scenario file's terrain).
    pub origin: DVec2,
    /// Forward speed of every link at the start (m/s); 0 stands still.
    pub speed: f64,
}

/// A world with its terrain and a character on it.
pub struct Stage {
    /// The physics world.
    pub world: World,
    /// The character and its controller.
    pub walker: Walker,
    /// The static ground body.
    pub ground: BodyId,
    /// The ground's outline (m), for drawing and placing things on it.
    pub outline: Vec<DVec2>,
}

impl Stage {
    /// Builds the stage `def` describes.
    pub fn build(def: StageDef<'_>) -> Result<Stage, Error> {
        let mut world = World::new(WorldDef {
            substeps: def.substeps,
            ..WorldDef::default()
        })?;
        let (x0, x1) = (def.x - def.reach, def.x + def.reach);
        let outline = def.terrain.outline_from(def.origin, x0, x1, def.seed);
        let ground = build_ground(&mut world, &outline, def.friction)?;
        let spawn = SpawnOptions {
            position: DVec2::new(def.x, height_at(&outline, def.x)),
            velocity: DVec2::new(def.speed, 0.0),
            ..SpawnOptions::default()
        };
        let walker = Walker::spawn(&mut world, def.character, def.gait, def.control, &spawn)?;
        if def.speed == 0.0 {
            // (`Walker::spawn` gives a zero velocity the gait's initial speed.)
            for b in walker.biped().bodies() {
                world.set_linear_velocity(*b, DVec2::ZERO)?;
            }
        }
        Ok(Stage {
            world,
            walker,
            ground,
            outline,
        })
    }
}

impl Scenario {
    /// The stage this scenario starts from, its terrain reaching [`terrain_reach`] each side.
    ///
    /// [`terrain_reach`]: crate::terrain_reach
    pub fn stage(&self) -> Result<Stage, Error> {
        Stage::build(StageDef {
            character: &self.character,
            gait: self.gait.clone(),
            control: self.control,
            substeps: self.substeps,
            terrain: &self.terrain,
            seed: self.seed,
            friction: self.friction,
            x: self.start_x,
            reach: crate::terrain_reach(self.duration),
            origin: DVec2::ZERO,
            speed: self.initial_speed,
        })
    }
}
