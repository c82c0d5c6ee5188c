//! The simulation behind the viewer, with no UI in it: a world, a walker, the terrain and what
//! a person does to them (pushes, drags, thrown balls, new gaits and ground), advanced in fixed
//! steps. Every such [`Input`] goes through [`Sim::apply`], which logs it with its step, so the
//! session can be rewound ([`timeline`]) and saved and replayed ([`crate::session`]).

use std::collections::VecDeque;

use glam::DVec2;
use physics2d::{BodyDef, BodyId, Circle, DragJointDef, JointId, Polygon, Shape, World, samples};
use scenario::{Stage, StageDef, Terrain, build_ground, height_at, terrain_reach};
use simbicon::{Character, ControlMode, Event, Gait, Walker};

use crate::session::{Input, Thrown, Timed};
use crate::settings::Settings;
use timeline::Timeline;

pub mod timeline;

/// A push in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivePush {
    /// The body pushed.
    pub body: BodyId,
    /// Force (N).
    pub force: DVec2,
    /// Time left (s).
    pub remaining: f64,
}

/// One plotted moment.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct HistoryPoint {
    /// Steps since the session began.
    pub step: u64,
    /// Time (s).
    pub t: f64,
    /// Forward speed of the centre of mass (m/s).
    pub speed: f64,
    /// The commanded forward speed (m/s); NaN while the gait takes none.
    pub commanded: f64,
    /// The watched joint's angle (rad).
    pub angle: f64,
    /// The watched joint's servo target (rad), when it has one.
    pub target: f64,
    /// The watched joint's torque (N m).
    pub torque: f64,
}

/// The simulation. Cloning it copies the whole state (its timeline aside, see
/// [`Sim::timeline_span`]).
#[derive(Clone)]
pub struct Sim {
    /// What it was built from.
    pub settings: Settings,
    /// The physics world.
    pub world: World,
    /// The character and its controller.
    pub walker: Walker,
    /// The static ground body.
    pub ground: BodyId,
    /// The ground's outline (m), for drawing and spawning.
    pub outline: Vec<DVec2>,
    /// Where the terrain is laid from (m): the point the character stood on when it was
    /// chosen (the origin for the start's terrain), so features come up ahead of it.
    pub terrain_origin: DVec2,
    /// Pushes acting now.
    pub pushes: Vec<ActivePush>,
    /// The mouse drag, if any.
    pub drag: Option<JointId>,
    /// Thrown balls and boxes.
    pub projectiles: Vec<BodyId>,
    /// Foot strikes so far.
    pub steps: usize,
    /// Where the character started (m).
    pub start_x: f64,
    /// When it fell (s), if it did.
    pub fell_at: Option<f64>,
    /// Index of the joint whose angle, target and torque are plotted (change it with
    /// [`Sim::watch_joint`], which clears the history).
    pub watched_joint: usize,
    /// The last 10 s, one point per step.
    pub history: VecDeque<HistoryPoint>,
    /// Steps taken since the session began (rebuilds, stand-ups and resets included): the
    /// clock inputs are timed by.
    pub step_count: u64,
    /// Unspent real time (s) carried between frames.
    accumulator: f64,
    /// The mouse joint's target (m), while there is a drag.
    drag_target: DVec2,
    /// The inputs, the recorded future and the keyframes.
    timeline: Timeline,
}

/// How far the ground reaches each side of where it is laid (m): ten minutes of walking.
fn ground_reach() -> f64 {
    terrain_reach(600.0)
}

/// How many seconds the plots keep.
pub const HISTORY_SECONDS: f64 = 10.0;

fn load(settings: &Settings) -> Result<(Character, Gait), scenario::Error> {
    let base = std::path::Path::new(".");
    let character = Character::load(&settings.character, base)?.reshaped(
        settings.leg_scale,
        settings.torso_mass_scale,
        settings.body_scale,
    )?;
    let gait = Gait::load(&settings.gait, &character.name, base)?;
    Ok((character, gait))
}

/// An input that could not be applied while replaying, or that did nothing.
fn replay_error(t: &Timed, why: &str) -> scenario::Error {
    scenario::Error::Output(format!(
        "replay stopped at step {}: the {} input {why}",
        t.step,
        t.input.kind()
    ))
}

impl Sim {
    /// Builds a world from `settings` with the character standing at `x` (m), the terrain laid
    /// from the origin as a scenario file's is. A new session begins.
    pub fn new(settings: Settings, x: f64) -> Result<Sim, scenario::Error> {
        let mut sim = Sim::build(settings.clone(), x, DVec2::ZERO)?;
        sim.timeline = Timeline::new(settings, x);
        sim.take_keyframe();
        Ok(sim)
    }

    /// Builds a world from `settings` with the character standing at `x` (m) and the terrain
    /// laid from `origin` (m).
    fn build(settings: Settings, x: f64, origin: DVec2) -> Result<Sim, scenario::Error> {
        let (character, gait) = load(&settings)?;
        let speed = gait.initial_speed;
        let Stage {
            world,
            mut walker,
            ground,
            outline,
        } = Stage::build(StageDef {
            character: &character,
            gait,
            control: settings.control,
            substeps: settings.substeps,
            terrain: &settings.terrain,
            seed: settings.seed,
            friction: settings.friction,
            x,
            reach: ground_reach(),
            origin,
            speed,
        })?;
        if let Some(speed) = settings.desired_speed {
            walker.controller_mut().set_desired_speed(speed);
        }
        let watched_joint = character.hips[0];
        Ok(Sim {
            settings,
            world,
            walker,
            ground,
            outline,
            terrain_origin: origin,
            pushes: Vec::new(),
            drag: None,
            projectiles: Vec::new(),
            steps: 0,
            start_x: x,
            fell_at: None,
            watched_joint,
            history: VecDeque::new(),
            accumulator: 0.0,
            drag_target: DVec2::ZERO,
            step_count: 0,
            timeline: Timeline::default(),
        })
    }

    /// Replaces the scene with a new build, keeping the session (its clock, inputs and
    /// keyframes) and the plotted joint when the character keeps its joints.
    fn rebuild(
        &mut self,
        settings: Settings,
        x: f64,
        origin: DVec2,
    ) -> Result<(), scenario::Error> {
        let mut next = Sim::build(settings, x, origin)?;
        next.timeline = std::mem::take(&mut self.timeline);
        next.step_count = self.step_count;
        next.accumulator = self.accumulator;
        if self.walker.biped().character().joints.len()
            == next.walker.biped().character().joints.len()
        {
            next.watched_joint = self.watched_joint;
        }
        *self = next;
        Ok(())
    }

    /// Applies what a person did, now: logs it with the step, and forgets any recorded future
    /// (the one after a rewind, or a session being replayed), which will not happen now.
    /// Returns whether it did anything (an input that does nothing, such as letting go with no
    /// drag, is not logged).
    pub fn apply(&mut self, input: Input) -> Result<bool, scenario::Error> {
        self.timeline.diverge(self.step_count);
        self.perform(input)
    }

    /// Does `input` and logs it if it did something.
    fn perform(&mut self, input: Input) -> Result<bool, scenario::Error> {
        let done = match &input {
            Input::Push {
                link,
                force,
                duration,
            } => match self.walker.biped().bodies().get(*link) {
                Some(&body) => {
                    self.pushes.push(ActivePush {
                        body,
                        force: *force,
                        remaining: *duration,
                    });
                    true
                }
                None => false,
            },
            Input::Throw {
                shape,
                position,
                velocity,
                mass,
            } => {
                let shape = match *shape {
                    Thrown::Ball { radius } => Shape::Circle(Circle {
                        center: DVec2::ZERO,
                        radius,
                    }),
                    Thrown::Box { half } => Shape::Polygon(Polygon::make_box(half, half)?),
                };
                self.throw(*position, *velocity, shape, *mass)?;
                true
            }
            Input::DragBegin { point } => self.grab(*point),
            Input::DragTo { point } => match self.drag {
                Some(j) if *point != self.drag_target => {
                    if self.world.set_drag_target(j, *point).is_err() {
                        self.release();
                    }
                    self.drag_target = *point;
                    true
                }
                _ => false,
            },
            Input::DragEnd => self.release(),
            Input::Gait { name } => {
                let character = self.walker.biped().character().name.clone();
                let g = Gait::load(name, &character, std::path::Path::new("."))?;
                self.walker.set_gait(g)?;
                self.settings.gait = name.clone();
                true
            }
            Input::GaitTable { gait } => {
                self.walker.set_gait((**gait).clone())?;
                true
            }
            Input::Speed { speed } => {
                self.settings.desired_speed = Some(*speed);
                self.walker.controller_mut().set_desired_speed(*speed);
                true
            }
            Input::Control { mode } => {
                self.walker.controller_mut().set_mode(*mode);
                self.settings.control = *mode;
                true
            }
            Input::Stepping {
                time_step,
                substeps,
            } => {
                self.world.set_substeps(*substeps)?;
                self.settings.time_step = *time_step;
                self.settings.substeps = *substeps;
                true
            }
            Input::Terrain { terrain, seed } => {
                self.lay_terrain(terrain.clone(), *seed)?;
                true
            }
            Input::Settings { settings } => {
                let x = self.center_of_mass().0.x;
                let same_ground = settings.terrain == self.settings.terrain
                    && settings.seed == self.settings.seed;
                let origin = if same_ground {
                    self.terrain_origin
                } else {
                    self.ground_under(x)
                };
                self.rebuild((**settings).clone(), x, origin)?;
                true
            }
            Input::StandUp => {
                let x = self.center_of_mass().0.x;
                self.rebuild(self.settings.clone(), x, self.terrain_origin)?;
                true
            }
            Input::Reset => {
                self.rebuild(self.settings.clone(), 0.0, DVec2::ZERO)?;
                true
            }
        };
        if done {
            self.timeline.log.push(Timed {
                step: self.step_count,
                input,
            });
        }
        Ok(done)
    }

    /// Starts again from the beginning with the same settings (the session goes on: a rewind
    /// can go back past it).
    pub fn reset(&mut self) -> Result<(), scenario::Error> {
        self.apply(Input::Reset).map(|_| ())
    }

    /// Puts the character back on its feet where it is now, on the same ground, the world's
    /// clock back at zero.
    pub fn stand_up(&mut self) -> Result<(), scenario::Error> {
        self.apply(Input::StandUp).map(|_| ())
    }

    /// Rebuilds with new settings, keeping the character's position. New terrain (or a new
    /// seed) is laid from where the character stands, as [`Sim::set_terrain`] lays it.
    pub fn apply_settings(&mut self, settings: Settings) -> Result<(), scenario::Error> {
        self.apply(Input::Settings {
            settings: Box::new(settings),
        })
        .map(|_| ())
    }

    /// The point of the ground at `x` (m).
    fn ground_under(&self, x: f64) -> DVec2 {
        DVec2::new(x, height_at(&self.outline, x))
    }

    /// Switches the gait (a built-in name or a file's path) without rebuilding (legs keep
    /// their roles).
    pub fn set_gait(&mut self, gait: &str) -> Result<(), scenario::Error> {
        self.apply(Input::Gait {
            name: gait.to_string(),
        })
        .map(|_| ())
    }

    /// Switches to a gait given whole (an edited table); the settings keep naming the gait it
    /// came from.
    pub fn set_gait_table(&mut self, gait: Gait) -> Result<(), scenario::Error> {
        self.apply(Input::GaitTable {
            gait: Box::new(gait),
        })
        .map(|_| ())
    }

    /// Plots joint `joint` from now on; the history starts again, so that no line joins two
    /// joints' values.
    pub fn watch_joint(&mut self, joint: usize) {
        if joint != self.watched_joint {
            self.watched_joint = joint;
            self.history.clear();
        }
    }

    /// Sets the desired speed (m/s); returns whether the gait takes one.
    pub fn set_desired_speed(&mut self, speed: f64) -> bool {
        // A finite speed cannot fail.
        let _ = self.apply(Input::Speed { speed });
        self.walker.controller().gait().takes_commands()
    }

    /// Servo (implicit PD) or torque (explicit PD) control from now on.
    pub fn set_control(&mut self, mode: ControlMode) {
        let _ = self.apply(Input::Control { mode });
    }

    /// The control and physics step (s) and the sub-steps per step from now on.
    pub fn set_stepping(&mut self, time_step: f64, substeps: u32) -> Result<(), scenario::Error> {
        self.apply(Input::Stepping {
            time_step,
            substeps,
        })
        .map(|_| ())
    }

    /// Replaces the ground, laid from where the character stands: its feature begins `start`
    /// ahead of the character, and the ground under the character stays at the height it was.
    pub fn set_terrain(&mut self, terrain: Terrain, seed: u64) -> Result<(), scenario::Error> {
        self.apply(Input::Terrain { terrain, seed }).map(|_| ())
    }

    fn lay_terrain(&mut self, terrain: Terrain, seed: u64) -> Result<(), scenario::Error> {
        let x = self.center_of_mass().0.x;
        let origin = self.ground_under(x);
        let reach = ground_reach();
        let outline = terrain.outline_from(origin, x - reach, x + reach, seed);
        self.world.destroy_body(self.ground)?;
        self.ground = build_ground(&mut self.world, &outline, self.settings.friction)?;
        self.outline = outline;
        self.terrain_origin = origin;
        self.settings.terrain = terrain;
        self.settings.seed = seed;
        Ok(())
    }

    /// Whole-body centre of mass (m) and velocity (m/s).
    #[must_use]
    pub fn center_of_mass(&self) -> (DVec2, DVec2) {
        self.walker
            .biped()
            .center_of_mass(&self.world)
            .unwrap_or_default()
    }

    /// Pushes a link (index) at its centre of mass with `force` (N) for `duration` (s); a
    /// link the character does not have is not pushed.
    pub fn push(&mut self, link: usize, force: DVec2, duration: f64) {
        // A push of an existing link cannot fail.
        let _ = self.apply(Input::Push {
            link,
            force,
            duration,
        });
    }

    /// Throws a ball (radius m, mass kg) from `position` (m) at `velocity` (m/s).
    pub fn throw_ball(
        &mut self,
        position: DVec2,
        velocity: DVec2,
        radius: f64,
        mass: f64,
    ) -> Result<(), scenario::Error> {
        self.apply(Input::Throw {
            shape: Thrown::Ball { radius },
            position,
            velocity,
            mass,
        })
        .map(|_| ())
    }

    /// Throws a box of half-size `half` (m) and mass (kg).
    pub fn throw_box(
        &mut self,
        position: DVec2,
        velocity: DVec2,
        half: f64,
        mass: f64,
    ) -> Result<(), scenario::Error> {
        self.apply(Input::Throw {
            shape: Thrown::Box { half },
            position,
            velocity,
            mass,
        })
        .map(|_| ())
    }

    fn throw(
        &mut self,
        position: DVec2,
        velocity: DVec2,
        shape: Shape,
        mass: f64,
    ) -> Result<(), scenario::Error> {
        let body = samples::body_with_mass(
            &mut self.world,
            &BodyDef {
                position,
                linear_velocity: velocity,
                // A hard throw moves a ball more than its size in a step: swept against the
                // character's links as well as the ground, it cannot pass through a shin.
                is_bullet: true,
                ..BodyDef::default()
            },
            shape,
            mass,
        )?;
        self.projectiles.push(body);
        // Keep the world small: the oldest projectiles go first.
        while self.projectiles.len() > 60 {
            let old = self.projectiles.remove(0);
            self.world.destroy_body(old)?;
        }
        Ok(())
    }

    /// The dynamic body under a world point (m), if any.
    #[must_use]
    pub fn body_at(&self, p: DVec2) -> Option<BodyId> {
        let shapes = self.world.shapes_at_point(p).ok()?;
        shapes
            .into_iter()
            .filter_map(|s| self.world.shape_body(s).ok())
            .find(|b| self.world.body_type(*b) == Ok(physics2d::BodyType::Dynamic))
    }

    /// Starts dragging the body under `p` (m); returns whether there was one.
    pub fn begin_drag(&mut self, p: DVec2) -> bool {
        // Only a non-finite point fails, and finds no body.
        self.apply(Input::DragBegin { point: p }).unwrap_or(false)
    }

    /// Moves the drag target (m).
    pub fn drag_to(&mut self, p: DVec2) {
        if self.drag.is_some() {
            let _ = self.apply(Input::DragTo { point: p });
        }
    }

    /// Lets go.
    pub fn end_drag(&mut self) {
        if self.drag.is_some() {
            let _ = self.apply(Input::DragEnd);
        }
    }

    /// Lets go of any drag and grabs the body under `p` (m); returns whether there was one.
    fn grab(&mut self, p: DVec2) -> bool {
        self.release();
        let Some(body) = self.body_at(p) else {
            return false;
        };
        let Ok(xf) = self.world.body_transform(body) else {
            return false;
        };
        let mass = if self.walker.biped().bodies().contains(&body) {
            self.walker.biped().character().total_mass()
        } else {
            self.world.body_mass(body).unwrap_or(1.0)
        };
        let def = DragJointDef {
            body,
            local_anchor: xf.inv_apply(p),
            target: p,
            hertz: 5.0,
            damping_ratio: 0.7,
            max_force: 1.5 * mass * 9.8,
        };
        self.drag = self.world.create_drag_joint(&def).ok();
        self.drag_target = p;
        self.drag.is_some()
    }

    /// Ends the drag; returns whether there was one.
    fn release(&mut self) -> bool {
        match self.drag.take() {
            Some(j) => {
                let _ = self.world.destroy_joint(j);
                true
            }
            None => false,
        }
    }

    /// Advances one fixed step, applying first the recorded inputs due now.
    pub fn step(&mut self) -> Result<(), scenario::Error> {
        self.apply_due()?;
        let dt = self.settings.time_step;
        for p in &mut self.pushes {
            self.world.apply_force_to_center(p.body, p.force)?;
            p.remaining -= dt;
        }
        self.pushes.retain(|p| p.remaining > 1e-9);
        let events = self.walker.step(&mut self.world, dt)?;
        for e in events {
            match e {
                Event::FootStrike { .. } => self.steps += 1,
                Event::Fell { time } => self.fell_at = Some(*time),
                Event::StateChanged { .. } => {}
            }
        }
        self.step_count += 1;
        self.record();
        self.after_step()
    }

    /// Applies the recorded inputs of this step; a replay that fails stops.
    fn apply_due(&mut self) -> Result<(), scenario::Error> {
        while self
            .timeline
            .future
            .front()
            .is_some_and(|t| t.step <= self.step_count)
        {
            let Some(t) = self.timeline.future.pop_front() else {
                break;
            };
            let shown = t.clone();
            let outcome = if t.step < self.step_count {
                Err(replay_error(&shown, "is due at an earlier step"))
            } else {
                match self.perform(t.input) {
                    Ok(true) => Ok(()),
                    Ok(false) => Err(replay_error(&shown, "did nothing")),
                    Err(e) => Err(replay_error(&shown, &format!("failed: {e}"))),
                }
            };
            if let Err(e) = outcome {
                self.timeline.diverge(self.step_count);
                return Err(e);
            }
        }
        Ok(())
    }

    fn record(&mut self) {
        let (_, v) = self.center_of_mass();
        let joint = self.walker.biped().joints()[self.watched_joint];
        let angle = self.world.revolute_angle(joint).unwrap_or(0.0);
        let target = self
            .world
            .servo(joint)
            .ok()
            .flatten()
            .map_or(f64::NAN, |s| s.target_angle);
        let torque = self
            .walker
            .observation()
            .joint_torques
            .get(self.watched_joint)
            .copied()
            .unwrap_or(0.0);
        let c = self.walker.controller();
        let commanded = if c.gait().takes_speed {
            c.desired_speed()
        } else {
            f64::NAN
        };
        self.history.push_back(HistoryPoint {
            step: self.step_count,
            t: self.world.time(),
            speed: v.x,
            commanded,
            angle,
            target,
            torque,
        });
        while self
            .history
            .front()
            .is_some_and(|h| h.t < self.world.time() - HISTORY_SECONDS)
        {
            self.history.pop_front();
        }
    }

    /// Advances by `real_dt` (s) of wall time scaled by `rate` (1 = real time), in fixed steps,
    /// at most 0.25 s of simulated time per call, stopping at the end of a session being
    /// replayed. Returns the steps taken.
    pub fn advance(&mut self, real_dt: f64, rate: f64) -> Result<usize, scenario::Error> {
        self.accumulator = (self.accumulator + real_dt * rate).min(0.25);
        let mut n = 0;
        while self.accumulator >= self.settings.time_step {
            self.step()?;
            self.accumulator -= self.settings.time_step;
            n += 1;
            if self.timeline.finished.is_some_and(|f| f.end.pause) {
                // A session's end: the run stops there (the viewer pauses).
                self.accumulator = 0.0;
                break;
            }
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests;
