//! Workspace-level tests of the SIMBICON controller on physics2d: walking, stepping in place,
//! walking backwards, pushes, slopes, a thrown ball, and file errors.
//!
//! Each test states the figure it checks; `cargo test --test simbicon -- --nocapture` prints
//! the measured values.

mod files;
mod human16;
mod overrides;
mod walking;

use glam::DVec2;
use physics2d::{BodyDef, BodyType, Circle, Shape, ShapeDef, World, WorldDef, samples};
use simbicon::{Character, ControlMode, Event, Gait, SpawnOptions, Walker};

/// The control step of these tests (s): the scenario runner's and the viewer's default, so
/// that the walking figures hold at the step users run.
pub(crate) const DT: f64 = scenario::DEFAULT_TIME_STEP;
/// Physics sub-steps per control step, the default's as well.
pub(crate) const SUBSTEPS: u32 = scenario::DEFAULT_SUBSTEPS;

/// Ground under the walker.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Ground {
    Flat,
    /// Flat until x = 2 m, then a slope of this many degrees (positive climbs) for 60 m.
    Slope(f64),
}

/// A horizontal push on the character's push link.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Push {
    pub(crate) time: f64,
    pub(crate) force: f64,
    pub(crate) duration: f64,
}

/// Everything a walking run needs.
#[derive(Clone, Debug)]
pub(crate) struct Run {
    pub(crate) character: &'static str,
    pub(crate) gait: &'static str,
    pub(crate) mode: ControlMode,
    pub(crate) dt: f64,
    pub(crate) substeps: u32,
    pub(crate) seconds: f64,
    pub(crate) ground: Ground,
    pub(crate) pushes: Vec<Push>,
    /// A 2 kg ball of radius 0.1 m thrown at the push link at this time (s) and speed (m/s).
    pub(crate) ball: Option<(f64, f64)>,
}

impl Run {
    pub fn new(character: &'static str, gait: &'static str) -> Run {
        Run {
            character,
            gait,
            mode: ControlMode::Servo,
            dt: DT,
            substeps: SUBSTEPS,
            seconds: 20.0,
            ground: Ground::Flat,
            pushes: Vec::new(),
            ball: None,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug)]
pub(crate) struct Outcome {
    pub(crate) fell_at: Option<f64>,
    /// Horizontal centre-of-mass travel (m).
    pub(crate) distance: f64,
    /// Over the whole run (m/s).
    pub(crate) mean_speed: f64,
    pub(crate) strikes: usize,
    /// Mean distance between successive foot strikes, ignoring the first two (m).
    pub(crate) mean_step_length: f64,
    pub(crate) non_finite: bool,
}

pub(crate) fn simulate(run: &Run) -> Outcome {
    let mut world = World::new(WorldDef {
        substeps: run.substeps,
        ..WorldDef::default()
    })
    .expect("world");
    match run.ground {
        Ground::Flat => {
            samples::flat_ground(&mut world, 200.0, 1.0).expect("ground");
        }
        Ground::Slope(degrees) => {
            let ground = world
                .create_body(&BodyDef {
                    body_type: BodyType::Static,
                    ..BodyDef::default()
                })
                .expect("ground");
            let a = degrees.to_radians();
            let points = [
                DVec2::new(-10.0, 0.0),
                DVec2::new(2.0, 0.0),
                DVec2::new(2.0 + 60.0 * a.cos(), 60.0 * a.sin()),
            ];
            world
                .create_polyline(
                    ground,
                    &ShapeDef {
                        friction: 1.0,
                        ..ShapeDef::default()
                    },
                    &points,
                )
                .expect("slope");
        }
    }
    let character = Character::builtin(run.character).expect("character");
    let gait = Gait::builtin_for(run.character, run.gait).expect("gait");
    let mut walker = Walker::spawn(
        &mut world,
        &character,
        gait,
        run.mode,
        &SpawnOptions::default(),
    )
    .expect("walker");
    let start = walker.biped().center_of_mass(&world).expect("com").0;
    let push_body = walker.biped().push_body();
    let mut strikes = Vec::new();
    let mut fell_at = None;
    let mut non_finite = false;
    let steps = (run.seconds / run.dt).round() as usize;
    let mut ball_thrown = false;
    for _ in 0..steps {
        let t = world.time();
        for p in &run.pushes {
            if t >= p.time && t < p.time + p.duration {
                world
                    .apply_force_to_center(push_body, DVec2::new(p.force, 0.0))
                    .expect("push");
            }
        }
        if let Some((when, speed)) = run.ball
            && !ball_thrown
            && t >= when
        {
            ball_thrown = true;
            let target = world.body_center(push_body).expect("torso");
            samples::body_with_mass(
                &mut world,
                &BodyDef {
                    position: target + DVec2::new(1.5, 0.15),
                    linear_velocity: DVec2::new(-speed, 0.0),
                    ..BodyDef::default()
                },
                Shape::Circle(Circle {
                    center: DVec2::ZERO,
                    radius: 0.1,
                }),
                2.0,
            )
            .expect("ball");
        }
        let events = walker.step(&mut world, run.dt).expect("step");
        for e in events {
            match *e {
                Event::FootStrike { ankle, .. } => strikes.push(ankle.x),
                Event::Fell { time } => fell_at = Some(time),
                Event::StateChanged { .. } => {}
            }
        }
        non_finite |= world.has_non_finite();
        if fell_at.is_some() {
            break;
        }
    }
    let end = walker.biped().center_of_mass(&world).expect("com").0;
    let distance = end.x - start.x;
    let n = strikes.len();
    let mean_step_length = if n > 3 {
        (strikes[n - 1] - strikes[2]) / (n - 3) as f64
    } else {
        0.0
    };
    Outcome {
        fell_at,
        distance,
        mean_speed: distance / world.time(),
        strikes: n,
        mean_step_length,
        non_finite,
    }
}
