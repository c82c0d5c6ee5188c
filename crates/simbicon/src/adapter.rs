//! The one place that knows physics2d: spawns a character into a world, fills the observation
//! from it, applies the controller's commands, and detects foot strikes and falls.

use glam::DVec2;
use physics2d::{
    BodyDef, BodyId, BodyMotion, BodyType, Filter, JointId, MassData, PhysicsError, Servo,
    ShapeDef, World,
};

use crate::character::{Character, Side};
use crate::controller::Controller;
use crate::gait::Gait;
use crate::signals::{ControlMode, JointCommand, Observation};

/// How to place a character.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpawnOptions {
    /// Where the model origin (between the feet, on the ground) goes (m).
    pub position: DVec2,
    /// Velocity given to every link (m/s).
    pub velocity: DVec2,
    /// Collision group: negative, so the character's links never collide with each other.
    pub group: i32,
}

impl Default for SpawnOptions {
    fn default() -> Self {
        SpawnOptions {
            position: DVec2::ZERO,
            velocity: DVec2::ZERO,
            group: -1,
        }
    }
}

/// A character in a physics2d world.
#[derive(Clone, Debug)]
pub struct Biped {
    character: Character,
    bodies: Vec<BodyId>,
    joints: Vec<JointId>,
    total_mass: f64,
}

impl Biped {
    /// Builds `character` in `world` in its model pose, with joint limits on and no servos.
    pub fn spawn(
        world: &mut World,
        character: &Character,
        options: &SpawnOptions,
    ) -> Result<Biped, PhysicsError> {
        let mut bodies = Vec::with_capacity(character.links.len());
        for link in &character.links {
            let body = world.create_body(&BodyDef {
                position: options.position + link.center,
                linear_velocity: options.velocity,
                ..BodyDef::default()
            })?;
            let def = ShapeDef {
                friction: link.friction,
                filter: Filter {
                    group: options.group,
                    ..Filter::default()
                },
                ..ShapeDef::default()
            };
            world.create_shape(body, &def, link.shape.to_physics(link.center)?)?;
            world.set_mass_data(
                body,
                MassData {
                    mass: link.mass,
                    center: DVec2::ZERO,
                    inertia: link.inertia,
                },
            )?;
            world.set_linear_velocity(body, options.velocity)?;
            bodies.push(body);
        }
        let mut joints = Vec::with_capacity(character.joints.len());
        for j in &character.joints {
            let mut def = world.revolute_def_at(
                bodies[j.parent],
                bodies[j.child],
                options.position + j.anchor,
            )?;
            if let Some((lo, hi)) = j.limits {
                def.enable_limit = true;
                def.lower_angle = lo;
                def.upper_angle = hi;
            }
            joints.push(world.create_revolute_joint(&def)?);
        }
        Ok(Biped {
            total_mass: character.total_mass(),
            character: character.clone(),
            bodies,
            joints,
        })
    }

    /// The character description.
    #[must_use]
    pub fn character(&self) -> &Character {
        &self.character
    }

    /// One body per link, in the character's link order.
    #[must_use]
    pub fn bodies(&self) -> &[BodyId] {
        &self.bodies
    }

    /// One joint per character joint.
    #[must_use]
    pub fn joints(&self) -> &[JointId] {
        &self.joints
    }

    /// The body of a link by name.
    #[must_use]
    pub fn body(&self, link: &str) -> Option<BodyId> {
        self.character.link_index(link).map(|i| self.bodies[i])
    }

    /// The body pushed by default.
    #[must_use]
    pub fn push_body(&self) -> BodyId {
        self.bodies[self.character.push_link]
    }

    /// Whole-body centre of mass (m) and its velocity (m/s).
    pub fn center_of_mass(&self, world: &World) -> Result<(DVec2, DVec2), PhysicsError> {
        self.read_links(world, |_, _| {})
    }

    /// Reads every link's motion, hands it to `each` with the link's index, and returns the
    /// whole-body centre of mass (m) and its velocity (m/s) from the same reads.
    fn read_links(
        &self,
        world: &World,
        mut each: impl FnMut(usize, &BodyMotion),
    ) -> Result<(DVec2, DVec2), PhysicsError> {
        let mut c = DVec2::ZERO;
        let mut v = DVec2::ZERO;
        for (i, (b, l)) in self.bodies.iter().zip(&self.character.links).enumerate() {
            let m = world.body_motion(*b)?;
            each(i, &m);
            c += l.mass * m.center;
            v += l.mass * m.linear_velocity;
        }
        Ok((c / self.total_mass, v / self.total_mass))
    }

    fn is_mine(&self, body: BodyId) -> bool {
        self.bodies.contains(&body)
    }

    /// Fills `obs` from the world. `applied` holds the explicit torque (N m) each joint was
    /// given for the last step, added to the servo's measured torque.
    pub fn observe(
        &self,
        world: &World,
        obs: &mut Observation,
        applied: &[f64],
    ) -> Result<(), PhysicsError> {
        self.observe_motion(world, obs, applied)?;
        obs.foot_contact = self.ground_contacts(world).feet;
        Ok(())
    }

    /// Everything of [`Biped::observe`] but the foot contacts.
    fn observe_motion(
        &self,
        world: &World,
        obs: &mut Observation,
        applied: &[f64],
    ) -> Result<(), PhysicsError> {
        let (com, com_velocity) = self.read_links(world, |i, m| {
            obs.link_angles[i] = m.angle;
            obs.link_rates[i] = m.angular_velocity;
        })?;
        for (i, j) in self.joints.iter().enumerate() {
            let state = world.revolute_state(*j)?;
            obs.joint_angles[i] = state.angle;
            obs.joint_rates[i] = state.speed;
            obs.joint_torques[i] = state.torques.servo + applied.get(i).copied().unwrap_or(0.0);
        }
        obs.com = com;
        obs.com_velocity = com_velocity;
        for side in [Side::Left, Side::Right] {
            let ankle = &self.character.joints[self.character.ankles[side.index()]];
            let foot = self.bodies[ankle.child];
            let local = ankle.anchor - self.character.links[ankle.child].center;
            obs.ankles[side.index()] = world.body_transform(foot)?.apply(local);
        }
        Ok(())
    }

    /// One pass over the world's contacts: which feet touch something that is not part of the
    /// character, and whether any other link touches a static body.
    #[must_use]
    pub fn ground_contacts(&self, world: &World) -> GroundContacts {
        let feet = [
            self.bodies[self.character.feet[0]],
            self.bodies[self.character.feet[1]],
        ];
        let mut out = GroundContacts::default();
        for c in world.contacts() {
            let (mine, other) = if self.is_mine(c.body_a) {
                (c.body_a, c.body_b)
            } else if self.is_mine(c.body_b) {
                (c.body_b, c.body_a)
            } else {
                continue;
            };
            if self.is_mine(other) {
                continue;
            }
            if let Some(s) = feet.iter().position(|f| *f == mine) {
                out.feet[s] = true;
            } else if world.body_type(other) == Ok(BodyType::Static) {
                out.link_on_ground = true;
            }
        }
        out
    }

    /// Whether each foot (left, right) touches something that is not part of the character.
    #[must_use]
    pub fn foot_contacts(&self, world: &World) -> [bool; 2] {
        self.ground_contacts(world).feet
    }

    fn tilted_over(&self, world: &World) -> bool {
        world
            .body_angle(self.bodies[self.character.root])
            .is_ok_and(|a| a.abs() > std::f64::consts::FRAC_PI_2)
    }

    /// Fallen: a link other than a foot touches a static body, or the root tilts past 90 degrees.
    #[must_use]
    pub fn fallen(&self, world: &World) -> bool {
        self.tilted_over(world) || self.ground_contacts(world).link_on_ground
    }

    /// Carries out one command per joint: torques for the next step, or servo settings. Writes
    /// the explicit torque given to each joint (N m) into `applied`.
    pub fn apply(
        &self,
        world: &mut World,
        commands: &[JointCommand],
        applied: &mut [f64],
    ) -> Result<(), PhysicsError> {
        for ((j, cmd), out) in self.joints.iter().zip(commands).zip(applied.iter_mut()) {
            match *cmd {
                JointCommand::Torque(t) => {
                    world.set_servo(*j, None)?;
                    world.apply_joint_torque(*j, t)?;
                    *out = t;
                }
                JointCommand::Servo(s) => {
                    world.set_servo(
                        *j,
                        Some(Servo {
                            target_angle: s.target,
                            target_rate: s.rate,
                            stiffness: s.stiffness,
                            damping: s.damping,
                            max_torque: s.max_torque,
                        }),
                    )?;
                    if s.feedforward != 0.0 {
                        world.apply_joint_torque(*j, s.feedforward)?;
                    }
                    *out = s.feedforward;
                }
            }
        }
        Ok(())
    }
}

/// What the character touches, from [`Biped::ground_contacts`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GroundContacts {
    /// Each foot (left, right) touches something that is not part of the character.
    pub feet: [bool; 2],
    /// A link other than a foot touches a static body.
    pub link_on_ground: bool,
}

/// Something that happened in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    /// The gait's state machine moved from one state to another.
    StateChanged {
        /// When (s, world time).
        time: f64,
        /// Previous state index.
        from: usize,
        /// New state index.
        to: usize,
    },
    /// A foot touched down.
    FootStrike {
        /// When (s).
        time: f64,
        /// Which foot.
        side: Side,
        /// Where its ankle was (m).
        ankle: DVec2,
    },
    /// The character fell (reported once).
    Fell {
        /// When (s).
        time: f64,
    },
}

/// Servo targets from outside the controller, for learned controllers: none, offsets added to
/// the controller's targets (SIMBICON-assisted), or targets replacing them. One value per joint
/// in the character's order (rad); the gait's gains and torque limits stay. Servo control only.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum TargetOverride {
    /// The controller's targets as they are.
    #[default]
    None,
    /// Added to the controller's targets (rad).
    Offsets(Vec<f64>),
    /// Used instead of the controller's targets (rad).
    Targets(Vec<f64>),
}

/// A walking character: the biped in the world and the controller that drives it.
#[derive(Clone, Debug)]
pub struct Walker {
    biped: Biped,
    controller: Controller,
    observation: Observation,
    applied: Vec<f64>,
    /// Zero torque on every joint: what a fallen walker gets.
    limp: Vec<JointCommand>,
    /// Foot contacts after the last step, for strike events (starts true: no strike at spawn).
    contacts_before: [bool; 2],
    /// Foot contacts after the last step as the controller sees them (none before the first).
    observed_contacts: [bool; 2],
    fallen: bool,
    events: Vec<Event>,
    target_override: TargetOverride,
    /// The controller's commands with the override applied (kept, so a step allocates nothing).
    overridden: Vec<JointCommand>,
}

impl Walker {
    /// Spawns `character` and binds `gait` to it. The character starts with the gait's initial
    /// speed (m/s, along +x) unless `options.velocity` is non-zero.
    pub fn spawn(
        world: &mut World,
        character: &Character,
        gait: Gait,
        mode: ControlMode,
        options: &SpawnOptions,
    ) -> Result<Walker, crate::Error> {
        let mut options = *options;
        if options.velocity == DVec2::ZERO {
            options.velocity = DVec2::new(gait.initial_speed, 0.0);
        }
        let controller = Controller::new(character, gait, mode)?;
        let biped = Biped::spawn(world, character, &options)?;
        Ok(Walker {
            observation: Observation::for_character(character),
            applied: vec![0.0; character.joints.len()],
            limp: vec![JointCommand::Torque(0.0); character.joints.len()],
            biped,
            controller,
            contacts_before: [true, true],
            observed_contacts: [false, false],
            fallen: false,
            events: Vec::with_capacity(8),
            target_override: TargetOverride::None,
            overridden: Vec::with_capacity(character.joints.len()),
        })
    }

    /// The biped.
    #[must_use]
    pub fn biped(&self) -> &Biped {
        &self.biped
    }

    /// The controller.
    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The controller, to change gait or mode.
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// The observation of the last step.
    #[must_use]
    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// Whether each foot (left, right) touched something not of the character after the last
    /// step (neither before the first).
    #[must_use]
    pub fn foot_contacts(&self) -> [bool; 2] {
        self.observed_contacts
    }

    /// Whether the character has fallen.
    #[must_use]
    pub fn has_fallen(&self) -> bool {
        self.fallen
    }

    /// Sets the servo targets' override from the next step on; see [`TargetOverride`]. Refuses
    /// a length other than the joints', a non-finite value, and torque control.
    pub fn set_target_override(&mut self, o: TargetOverride) -> Result<(), crate::Error> {
        let joints = self.biped.character().joints.len();
        if let TargetOverride::Offsets(v) | TargetOverride::Targets(v) = &o {
            if v.len() != joints {
                return Err(crate::Error::Argument(format!(
                    "a target override needs {joints} values (one per joint), got {}",
                    v.len()
                )));
            }
            if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
                return Err(crate::Error::Argument(format!(
                    "target override values must be finite (rad), got {bad}"
                )));
            }
            if self.controller.mode() != ControlMode::Servo {
                return Err(crate::Error::Argument(
                    "target overrides need servo control".to_string(),
                ));
            }
        }
        self.target_override = o;
        Ok(())
    }

    /// The servo targets' override.
    #[must_use]
    pub fn target_override(&self) -> &TargetOverride {
        &self.target_override
    }

    /// Switches gait (keeping the stance leg); see [`Controller::set_gait`].
    pub fn set_gait(&mut self, gait: Gait) -> Result<(), crate::LoadError> {
        self.controller.set_gait(self.biped.character(), gait)
    }

    /// Mechanical power of the joints in the last step: the sum over joints of |torque x joint
    /// rate| (W), torque being the servo's plus the explicit torque applied.
    pub fn mechanical_power(&self, world: &World) -> Result<f64, PhysicsError> {
        let mut power = 0.0;
        for (j, applied) in self.biped.joints().iter().zip(&self.applied) {
            let torque = world.joint_torques(*j)?.servo + applied;
            power += (torque * world.revolute_speed(*j)?).abs();
        }
        Ok(power)
    }

    /// Largest distance between the two anchors of any of the character's joints (m).
    pub fn max_joint_separation(&self, world: &World) -> Result<f64, PhysicsError> {
        let mut worst: f64 = 0.0;
        for j in self.biped.joints() {
            worst = worst.max(world.joint_separation(*j)?);
        }
        Ok(worst)
    }

    /// Observes, controls, steps the world by `dt` (s) and reports what happened. Once fallen the
    /// character goes limp (zero joint torques, limits still on) instead of thrashing on the
    /// ground.
    pub fn step(&mut self, world: &mut World, dt: f64) -> Result<&[Event], PhysicsError> {
        self.events.clear();
        // The world has not changed since the contacts were read after the last step.
        self.biped
            .observe_motion(world, &mut self.observation, &self.applied)?;
        self.observation.foot_contact = self.observed_contacts;
        if let Some((from, to)) = self.controller.update(&self.observation, dt) {
            self.events.push(Event::StateChanged {
                time: world.time(),
                from,
                to,
            });
        }
        let commands = match &self.target_override {
            _ if self.fallen => &self.limp,
            TargetOverride::None => self.controller.commands(),
            TargetOverride::Offsets(values) | TargetOverride::Targets(values) => {
                let add = matches!(self.target_override, TargetOverride::Offsets(_));
                self.overridden.clear();
                self.overridden
                    .extend_from_slice(self.controller.commands());
                for (c, v) in self.overridden.iter_mut().zip(values) {
                    if let JointCommand::Servo(s) = c {
                        s.target = if add { s.target + v } else { *v };
                    }
                }
                &self.overridden
            }
        };
        self.biped.apply(world, commands, &mut self.applied)?;
        world.step(dt)?;
        let ground = self.biped.ground_contacts(world);
        let contacts = ground.feet;
        for side in [Side::Left, Side::Right] {
            let i = side.index();
            if contacts[i] && !self.contacts_before[i] {
                let ankle = self.observation.ankles[i];
                self.events.push(Event::FootStrike {
                    time: world.time(),
                    side,
                    ankle,
                });
            }
        }
        self.contacts_before = contacts;
        self.observed_contacts = contacts;
        if !self.fallen && (ground.link_on_ground || self.biped.tilted_over(world)) {
            self.fallen = true;
            self.events.push(Event::Fell { time: world.time() });
        }
        Ok(&self.events)
    }
}
