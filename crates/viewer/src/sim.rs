//! The simulation behind the viewer, with no UI in it: a world, a walker, the terrain and what
//! a person does to them (pushes, drags, thrown balls), advanced in fixed steps.

use std::collections::VecDeque;

use glam::DVec2;
use physics2d::{BodyDef, BodyId, Circle, DragJointDef, JointId, Polygon, Shape, World, samples};
use scenario::{Scenario, Stage, StageDef, Terrain, build_ground, height_at, terrain_reach};
use simbicon::{Character, ControlMode, Event, Gait, Walker};

/// Everything that defines a run; changing any of it rebuilds the simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Built-in character name, or a file path.
    pub character: String,
    /// Built-in gait name, or a file path.
    pub gait: String,
    /// The ground.
    pub terrain: Terrain,
    /// Ground friction (dimensionless).
    pub friction: f64,
    /// Seed of the random terrain.
    pub seed: u64,
    /// Control and physics step (s).
    pub time_step: f64,
    /// Physics sub-steps per step.
    pub substeps: u32,
    /// Servo or torque control.
    pub control: ControlMode,
    /// Desired forward speed (m/s) for gaits that take one.
    pub desired_speed: f64,
    /// Leg length factor (0.5..=2; see `Character::scaled`).
    pub leg_scale: f64,
    /// Torso (root link) mass factor (0.5..=2).
    pub torso_mass_scale: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            character: "human16".into(),
            gait: "walk".into(),
            terrain: Terrain::Flat,
            friction: 1.0,
            seed: 0,
            time_step: scenario::DEFAULT_TIME_STEP,
            substeps: scenario::DEFAULT_SUBSTEPS,
            control: ControlMode::Servo,
            desired_speed: 0.0,
            leg_scale: 1.0,
            torso_mass_scale: 1.0,
        }
    }
}

impl Settings {
    /// The settings as a scenario file of `duration` seconds (TOML), to open later with
    /// `biped2d view` or run with `biped2d simulate`.
    #[must_use]
    pub fn to_scenario_toml(&self, duration: f64) -> String {
        let control = match self.control {
            ControlMode::Servo => "servo",
            ControlMode::Torque => "torque",
        };
        let mut s = format!(
            "# Saved by the biped2d viewer.\nduration = {duration:?}\ncharacter = {:?}\ngait = {:?}\ntime_step = {:?}\nsubsteps = {}\ncontrol = \"{control}\"\nseed = {}\n",
            self.character, self.gait, self.time_step, self.substeps, self.seed
        );
        let terrain = match self.terrain {
            Terrain::Flat => "kind = \"flat\"\n".to_string(),
            Terrain::Slope { start, angle_deg } => {
                format!("kind = \"slope\"\nstart = {start:?}\nangle_deg = {angle_deg:?}\n")
            }
            Terrain::Step { start, height } => {
                format!("kind = \"step\"\nstart = {start:?}\nheight = {height:?}\n")
            }
            Terrain::Stairs {
                start,
                rise,
                run,
                count,
            } => format!(
                "kind = \"stairs\"\nstart = {start:?}\nrise = {rise:?}\nrun = {run:?}\ncount = {count}\n"
            ),
            Terrain::Random {
                start,
                max_height,
                min_length,
                max_length,
            } => format!(
                "kind = \"random\"\nstart = {start:?}\nmax_height = {max_height:?}\nmin_length = {min_length:?}\nmax_length = {max_length:?}\n"
            ),
        };
        s.push_str(&format!(
            "\n[terrain]\n{terrain}friction = {:?}\n",
            self.friction
        ));
        s
    }

    /// The settings of a scenario file: its character and gait (built-in names, or files
    /// resolved against the scenario's folder), terrain and stepping (its schedule of pushes
    /// and balls is not replayed).
    pub fn from_scenario_file(path: &std::path::Path) -> Result<Settings, simbicon::LoadError> {
        let s = Scenario::from_file(path)?;
        Ok(Settings::from_scenario(&s, &s.character_name, &s.gait_name))
    }

    /// The settings of a loaded scenario, with the character and gait named as given.
    #[must_use]
    pub fn from_scenario(s: &Scenario, character: &str, gait: &str) -> Settings {
        Settings {
            character: character.to_string(),
            gait: gait.to_string(),
            terrain: s.terrain.clone(),
            friction: s.friction,
            seed: s.seed,
            time_step: s.time_step,
            substeps: s.substeps,
            control: s.control,
            desired_speed: 0.0,
            leg_scale: 1.0,
            torso_mass_scale: 1.0,
        }
    }
}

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

/// The simulation.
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
    /// Unspent real time (s) carried between frames.
    accumulator: f64,
}

/// How far the ground reaches each side of where it is laid (m): ten minutes of walking.
fn ground_reach() -> f64 {
    terrain_reach(600.0)
}

/// How many seconds the plots keep.
pub const HISTORY_SECONDS: f64 = 10.0;

fn load(settings: &Settings) -> Result<(Character, Gait), scenario::Error> {
    let base = std::path::Path::new(".");
    let mut character = Character::load(&settings.character, base)?;
    if settings.leg_scale != 1.0 || settings.torso_mass_scale != 1.0 {
        character = character.scaled(settings.leg_scale, settings.torso_mass_scale)?;
    }
    let gait = Gait::load(&settings.gait, &character.name, base)?;
    Ok((character, gait))
}

impl Sim {
    /// Builds a world from `settings` with the character standing at `x` (m), the terrain laid
    /// from the origin as a scenario file's is.
    pub fn new(settings: Settings, x: f64) -> Result<Sim, scenario::Error> {
        Sim::build(settings, x, DVec2::ZERO)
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
        walker
            .controller_mut()
            .set_desired_speed(settings.desired_speed);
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
        })
    }

    /// Starts again from the beginning with the same settings.
    pub fn reset(&mut self) -> Result<(), scenario::Error> {
        *self = Sim::new(self.settings.clone(), 0.0)?;
        Ok(())
    }

    /// Puts the character back on its feet where it is now, on the same ground, the world's
    /// clock back at zero.
    pub fn stand_up(&mut self) -> Result<(), scenario::Error> {
        let x = self.center_of_mass().0.x;
        let watched = self.watched_joint;
        *self = Sim::build(self.settings.clone(), x, self.terrain_origin)?;
        self.watched_joint = watched;
        Ok(())
    }

    /// Rebuilds with new settings, keeping the character's position. New terrain (or a new
    /// seed) is laid from where the character stands, as [`Sim::set_terrain`] lays it.
    pub fn apply_settings(&mut self, settings: Settings) -> Result<(), scenario::Error> {
        let x = self.center_of_mass().0.x;
        let origin =
            if settings.terrain == self.settings.terrain && settings.seed == self.settings.seed {
                self.terrain_origin
            } else {
                self.ground_under(x)
            };
        *self = Sim::build(settings, x, origin)?;
        Ok(())
    }

    /// The point of the ground at `x` (m).
    fn ground_under(&self, x: f64) -> DVec2 {
        DVec2::new(x, height_at(&self.outline, x))
    }

    /// Switches the gait without rebuilding (legs keep their roles).
    pub fn set_gait(&mut self, gait: &str) -> Result<(), scenario::Error> {
        let character = self.walker.biped().character().name.clone();
        let g = Gait::load(gait, &character, std::path::Path::new("."))?;
        self.walker.set_gait(g)?;
        self.settings.gait = gait.to_string();
        Ok(())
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
        self.settings.desired_speed = speed;
        self.walker.controller_mut().set_desired_speed(speed)
    }

    /// Replaces the ground, laid from where the character stands: its feature begins `start`
    /// ahead of the character, and the ground under the character stays at the height it was.
    pub fn set_terrain(&mut self, terrain: Terrain, seed: u64) -> Result<(), scenario::Error> {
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

    /// Pushes a link (index) with `force` (N) for `duration` (s).
    pub fn push(&mut self, link: usize, force: DVec2, duration: f64) {
        if let Some(&body) = self.walker.biped().bodies().get(link) {
            self.pushes.push(ActivePush {
                body,
                force,
                remaining: duration,
            });
        }
    }

    /// Throws a ball (radius m, mass kg) from `position` (m) at `velocity` (m/s).
    pub fn throw_ball(
        &mut self,
        position: DVec2,
        velocity: DVec2,
        radius: f64,
        mass: f64,
    ) -> Result<(), scenario::Error> {
        self.throw(
            position,
            velocity,
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius,
            }),
            mass,
        )
    }

    /// Throws a box of half-size `half` (m) and mass (kg).
    pub fn throw_box(
        &mut self,
        position: DVec2,
        velocity: DVec2,
        half: f64,
        mass: f64,
    ) -> Result<(), scenario::Error> {
        self.throw(
            position,
            velocity,
            Shape::Polygon(Polygon::make_box(half, half)?),
            mass,
        )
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
        self.end_drag();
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
        self.drag.is_some()
    }

    /// Moves the drag target (m).
    pub fn drag_to(&mut self, p: DVec2) {
        if let Some(j) = self.drag
            && self.world.set_drag_target(j, p).is_err()
        {
            self.drag = None;
        }
    }

    /// Lets go.
    pub fn end_drag(&mut self) {
        if let Some(j) = self.drag.take() {
            let _ = self.world.destroy_joint(j);
        }
    }

    /// Advances one fixed step.
    pub fn step(&mut self) -> Result<(), scenario::Error> {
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
        self.record();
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
    /// at most 0.25 s of simulated time per call. Returns the steps taken.
    pub fn advance(&mut self, real_dt: f64, rate: f64) -> Result<usize, scenario::Error> {
        self.accumulator = (self.accumulator + real_dt * rate).min(0.25);
        let mut n = 0;
        while self.accumulator >= self.settings.time_step {
            self.step()?;
            self.accumulator -= self.settings.time_step;
            n += 1;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_push_changes_the_velocity() {
        let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
        for _ in 0..240 {
            sim.step().expect("step");
        }
        let v0 = sim.center_of_mass().1.x;
        let link = sim.walker.biped().character().push_link;
        sim.push(link, DVec2::new(300.0, 0.0), 0.2);
        for _ in 0..48 {
            sim.step().expect("step");
        }
        let v1 = sim.center_of_mass().1.x;
        assert!(v1 > v0 + 0.3, "velocity {v0} -> {v1}");
    }

    #[test]
    fn dragging_moves_the_body_and_letting_go_ends_it() {
        let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
        let head = sim.walker.biped().body("head").expect("head");
        let p = sim.world.body_center(head).expect("c");
        assert!(sim.begin_drag(p));
        for i in 0..240 {
            sim.drag_to(p + DVec2::new(0.002 * f64::from(i), 0.0));
            sim.step().expect("step");
        }
        let moved = sim.world.body_center(head).expect("c").x - p.x;
        assert!(moved > 0.2, "head moved {moved} m");
        sim.end_drag();
        assert!(sim.drag.is_none());
        assert!(!sim.world.has_non_finite());
    }

    #[test]
    fn terrain_changes_live() {
        let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
        sim.set_terrain(
            Terrain::Slope {
                start: 1.0,
                angle_deg: 10.0,
            },
            0,
        )
        .expect("slope");
        assert!(height_at(&sim.outline, 5.0) > 0.5);
        sim.step().expect("step");
        let balls_before = sim.projectiles.len();
        sim.throw_ball(DVec2::new(2.0, 1.0), DVec2::new(-5.0, 0.0), 0.1, 2.0)
            .expect("ball");
        assert_eq!(sim.projectiles.len(), balls_before + 1);
    }

    /// Walks `sim` until its centre of mass is past `x` (m); panics after `limit` seconds.
    fn walk_past(sim: &mut Sim, x: f64, limit: f64) {
        while sim.center_of_mass().0.x < x {
            sim.step().expect("step");
            assert!(
                sim.world.time() < limit && sim.fell_at.is_none(),
                "walked to {x} m"
            );
        }
    }

    /// How far the lower ankle is above the ground under it (m).
    fn ankle_clearance(sim: &Sim) -> f64 {
        let ankles = sim.walker.observation().ankles;
        ankles
            .iter()
            .map(|a| a.y - height_at(&sim.outline, a.x))
            .fold(f64::MAX, f64::min)
    }

    #[test]
    fn a_terrain_change_after_30_m_lays_the_feature_ahead_of_the_character() {
        let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
        walk_past(&mut sim, 30.0, 60.0);
        // First a step up where it walks, then a slope from there: each laid from the ground
        // under the character.
        let x = sim.center_of_mass().0.x;
        sim.set_terrain(
            Terrain::Step {
                start: 1.5,
                height: 0.1,
            },
            0,
        )
        .expect("step");
        assert!(
            height_at(&sim.outline, x).abs() < 1e-12,
            "flat where it stands"
        );
        assert!(
            (height_at(&sim.outline, x + 1.6) - 0.1).abs() < 1e-12,
            "the step 1.5 m ahead"
        );
        assert!(height_at(&sim.outline, x + 1.4).abs() < 1e-12);
        walk_past(&mut sim, x + 4.0, 70.0);
        let x = sim.center_of_mass().0.x;
        let under = height_at(&sim.outline, x);
        assert!((under - 0.1).abs() < 1e-12, "on top of the step: {under} m");
        sim.set_terrain(
            Terrain::Slope {
                start: 1.0,
                angle_deg: -5.0,
            },
            0,
        )
        .expect("slope");
        assert!(
            (height_at(&sim.outline, x) - under).abs() < 1e-12,
            "the same height under it"
        );
        let drop = under - height_at(&sim.outline, x + 3.0);
        assert!(
            (drop - 2.0 * 5f64.to_radians().tan()).abs() < 1e-9,
            "down from 1 m ahead"
        );
        // Neither buried nor dropped: the feet stay on the ground as it walks on.
        for _ in 0..240 {
            sim.step().expect("step");
            let c = ankle_clearance(&sim);
            assert!(c > -0.02 && c < 0.5, "ankle clearance {c} m");
        }
        assert!(sim.fell_at.is_none());
        // Standing up keeps the ground where it was laid.
        let outline = sim.outline.clone();
        sim.stand_up().expect("stand up");
        let x = sim.center_of_mass().0.x;
        for d in -10..=10 {
            let at = x + f64::from(d);
            let (now, before) = (height_at(&sim.outline, at), height_at(&outline, at));
            assert!(
                (now - before).abs() < 1e-9,
                "at {at} m: {now} against {before}"
            );
        }
    }

    #[test]
    fn the_history_keeps_the_commanded_speed_and_restarts_for_another_joint() {
        let settings = Settings {
            gait: "in_place".to_string(),
            ..Settings::default()
        };
        let mut sim = Sim::new(settings, 0.0).expect("sim");
        assert!(sim.set_desired_speed(0.8), "in_place takes a speed");
        for _ in 0..60 {
            sim.step().expect("step");
        }
        assert!(sim.history.iter().all(|h| h.commanded == 0.8));
        let knee = sim.walker.biped().character().joints.len() - 2;
        sim.watch_joint(knee);
        assert!(sim.history.is_empty(), "no line joins two joints' values");
        sim.step().expect("step");
        assert_eq!(sim.history.len(), 1);
        // A gait that takes no speed plots no command.
        sim.set_gait("walk").expect("walk");
        sim.step().expect("step");
        assert!(sim.history.back().is_some_and(|h| h.commanded.is_nan()));
    }

    #[test]
    fn saved_settings_read_back_as_a_scenario() {
        let settings = Settings {
            terrain: Terrain::Stairs {
                start: 1.5,
                rise: 0.1,
                run: 0.3,
                count: 10,
            },
            gait: "in_place".into(),
            ..Settings::default()
        };
        let text = settings.to_scenario_toml(12.0);
        let s = Scenario::from_toml("saved.toml", &text, std::path::Path::new("."))
            .expect("a valid scenario");
        assert_eq!(s.terrain, settings.terrain);
        assert_eq!(s.gait.name, "in_place");
        assert_eq!(s.duration, 12.0);
        assert_eq!(s.substeps, settings.substeps);
    }

    #[test]
    fn body_proportions_rebuild_the_character() {
        let normal = Sim::new(Settings::default(), 0.0).expect("sim");
        let long = Sim::new(
            Settings {
                leg_scale: 1.2,
                torso_mass_scale: 1.3,
                ..Settings::default()
            },
            0.0,
        )
        .expect("sim");
        let pelvis = |s: &Sim| {
            s.world
                .body_center(s.walker.biped().body("pelvis").expect("pelvis"))
                .expect("c")
                .y
        };
        assert!(
            pelvis(&long) > pelvis(&normal) + 0.15,
            "{} vs {}",
            pelvis(&long),
            pelvis(&normal)
        );
        let mass = |s: &Sim| s.walker.biped().character().total_mass();
        assert!(mass(&long) > mass(&normal));
    }

    #[test]
    fn stand_up_after_a_fall() {
        let mut sim = Sim::new(Settings::default(), 0.0).expect("sim");
        let link = sim.walker.biped().character().push_link;
        sim.push(link, DVec2::new(3000.0, 0.0), 0.3);
        for _ in 0..720 {
            sim.step().expect("step");
        }
        assert!(sim.fell_at.is_some());
        let x = sim.center_of_mass().0.x;
        sim.stand_up().expect("stand up");
        assert!(sim.fell_at.is_none());
        assert!((sim.center_of_mass().0.x - x).abs() < 0.2);
    }
}
