//! The SIMBICON controller core (Yin, Loken & van de Panne 2007). It knows no physics engine:
//! it reads an [`Observation`] and writes one [`JointCommand`] per joint (`signals`).
//!
//! The laws, per control step:
//! - every joint but the hips tracks its state's target relative to its parent link with a PD
//!   servo: `tau = kp (target - angle) - kd rate`;
//! - the swing hip tracks a *world* angle of the swing thigh with balance feedback
//!   `theta_d = theta_d0 + c_d d + c_v v`, where `d` is the horizontal distance from the stance
//!   ankle to the whole-body centre of mass and `v` its horizontal velocity; a gait that takes
//!   a desired speed `v_d` ([`crate::SpeedTracking`]) feeds back `v - (v_d - v_cruise)` instead,
//!   where `v_cruise` is the speed its table walks at by itself, and adds
//!   `k_ff (v_cruise - v_d)` and an integral of the speed error;
//! - the torso (the root link) tracks a world angle, and the stance hip carries that torque:
//!   `tau_stance_hip = -tau_torso - tau_swing_hip` (minus any other joint's torque on the root).
//!
//! In servo mode the same targets go to physics2d's implicit PD servo: relative targets as they
//! are; the swing hip's world target becomes a relative one with the parent's rate as target
//! rate (so the damping acts on the thigh's world rate); the stance hip servo is given the
//! target that puts the *torso* at its world angle, with the torso's gains, so the stance hip
//! applies the torso's PD torque, as the paper's law does; and the torques the swing hip (and
//! any other joint on the root) applied in the last step are fed forward to the stance hip as
//! an explicit torque, the `- tau_swing_hip` term of the law.

use crate::bound::{Bound, Rule, load_approach, load_slow, swing_hip_base};
use crate::character::{Character, Gains, Side};
use crate::gait::{EndCondition, Gait};
use crate::signals::{ControlMode, Feedback, JointCommand, Observation, ServoCommand};
use crate::stand::{Legs, StandPose};
use datafile::LoadError;

/// How far inside the feet (m) the centre of mass and the capture point must be for a stand
/// to start at a foot strike.
const STAND_INSET: f64 = 0.025;

/// The controller: a gait bound to a character, and the state machine's position.
#[derive(Clone, Debug)]
pub struct Controller {
    /// The running gait, bound.
    current: Bound,
    /// Joint parents and children, for the root-torque sum.
    root: usize,
    joint_parent: Vec<usize>,
    joint_child: Vec<usize>,
    state: usize,
    time_in_state: f64,
    mode: ControlMode,
    commands: Vec<JointCommand>,
    feedback: Feedback,
    /// The speed asked for (m/s); without one a gait runs at its cruise speed.
    command: Option<f64>,
    /// The desired speed the feedback uses, moving towards the command (m/s).
    tracked_speed: f64,
    /// Integral speed correction of the swing hip (rad).
    speed_offset: f64,
    /// The torso's lean from the speed error's integral under a command (rad, positive back;
    /// `SpeedTracking::torso_integral_gain`).
    torso_offset: f64,
    /// Whether speed tracking has started since the gait was set (it starts from the speed it
    /// finds, then ramps to the command).
    speed_started: bool,
    /// A gait waiting for the next foot strike, bound.
    pending: Option<Bound>,
    /// The `approach` gait of the pending or running standing gait, bound: it steps to a stop,
    /// and steps when a push is too strong to stand through.
    approach: Option<Bound>,
    /// The running gait's slow gait ([`crate::SlowGait`]), bound; while the slow gait runs it
    /// is the current one, and `home` holds the gait that handed over to it.
    slow: Option<Bound>,
    home: Option<Bound>,
    /// The character's legs as hip-knee-ankle chains, for double-support states.
    legs: Option<Legs>,
    /// [`STAND_INSET`] for the character's size (m).
    stand_inset: f64,
}

/// How far (m/s) above a slow gait's `below` the desired speed must be for it to hand back.
const HAND_BACK_MARGIN: f64 = 0.05;

impl Controller {
    /// Binds a gait to a character; fails if the gait names a joint the character lacks.
    pub fn new(
        character: &Character,
        gait: Gait,
        mode: ControlMode,
    ) -> Result<Controller, LoadError> {
        let b = Bound::new(character, gait)?;
        let approach = load_approach(character, &b.source)?;
        let slow = load_slow(character, &b.source)?;
        Ok(Controller {
            current: b,
            root: character.root,
            joint_parent: character.joints.iter().map(|j| j.parent).collect(),
            joint_child: character.joints.iter().map(|j| j.child).collect(),
            state: 0,
            time_in_state: 0.0,
            mode,
            commands: vec![JointCommand::Torque(0.0); character.joints.len()],
            feedback: Feedback::default(),
            command: None,
            tracked_speed: 0.0,
            speed_offset: 0.0,
            torso_offset: 0.0,
            speed_started: false,
            pending: None,
            approach,
            slow,
            home: None,
            legs: Legs::of(character),
            stand_inset: STAND_INSET * character.body_scale,
        })
    }

    /// Switches to another gait (bound to the same character), starting at its state whose
    /// stance leg is the current one, so the legs keep their roles. A gait that starts on a
    /// strike (`Gait::start_on_strike`, e.g. standing) waits for the next foot strike, when
    /// both feet are down; [`Controller::pending_gait`] tells it is waiting.
    ///
    /// A speed-taking gait takes over bumplessly: its desired speed starts at the speed it
    /// finds and its integral term at the value that keeps the swing hip's world target where
    /// the previous gait had it; both then move towards the command.
    ///
    /// A gait with an `approach` (standing) switches to that gait at once, with a desired speed
    /// of 0, and waits for a slow strike; asked for while already standing in it, it is only
    /// replaced (edited settings take effect at once).
    pub fn set_gait(&mut self, character: &Character, gait: Gait) -> Result<(), LoadError> {
        let b = Bound::new(character, gait)?;
        let approach = load_approach(character, &b.source)?;
        self.slow = load_slow(character, &b.source)?;
        self.home = None;
        let standing_in_it = self.current.source.name == b.source.name
            && self.current.states[self.state].double_support.is_some();
        if b.source.start_on_strike && !standing_in_it {
            self.pending = Some(b);
            self.approach = approach;
            if let Some(a) = self.approach.clone()
                && self.current.source.name != a.source.name
            {
                self.switch(a);
            }
            return Ok(());
        }
        self.pending = None;
        self.approach = approach;
        self.switch(b);
        Ok(())
    }

    /// The gait waiting for the next foot strike, if any.
    #[must_use]
    pub fn pending_gait(&self) -> Option<&Gait> {
        self.pending.as_ref().map(|b| &b.source)
    }

    /// Runs `to` from now on; returns the gait it replaces.
    fn switch(&mut self, to: Bound) -> Bound {
        let gait = &to.scaled;
        let stance = self.stance();
        let was_standing = self.current.states[self.state].double_support.is_some();
        // A speed-taking gait hands its desired speed on; from another the new one starts at the
        // speed it finds.
        let was_tracking = self.current.scaled.takes_speed && self.speed_started && !was_standing;
        // The swing hip's last world target before the limits clip it: carried over clipped,
        // a target held at a limit would wind the new gait's offset up to its own limit.
        let last_target = swing_hip_base(&self.current.states[self.state])
            .map_or(self.feedback.swing_hip_target, |b| {
                b + self.feedback.swing_hip_correction
            });
        // Gaits of the same shape (walk, in place, run: two states per stance) carry the phase
        // over: the same state, the time spent in it kept. Others start at the first state of
        // the current stance.
        let same_shape = gait.states.len() == self.current.scaled.states.len()
            && gait
                .states
                .get(self.state)
                .is_some_and(|s| s.stance == stance);
        if !same_shape {
            self.state = gait
                .states
                .iter()
                .position(|s| s.stance == stance)
                .unwrap_or(0);
            self.time_in_state = 0.0;
        }
        let previous = std::mem::replace(&mut self.current, to);
        self.speed_offset = 0.0;
        self.torso_offset = 0.0;
        self.speed_started = false;
        // From standing (a step to catch a push, or walking off) there is no swing hip target to
        // carry over: speed tracking starts from the speed it finds.
        if !was_standing && self.current.scaled.takes_speed && self.current.scaled.speed.ramp > 0.0
        {
            // Bumpless transfer: keep the swing hip's world target where it was.
            let fb = self.feedback;
            let st = &self.current.scaled.states[self.state];
            if let Some(base) = swing_hip_base(&self.current.states[self.state]) {
                // The offset that gives the swing hip target `base + c_d d + c_v (v - (v_t -
                // cruise)) + offset + k_ff (cruise - v_t)` its last value, at desired speed v_t.
                let sp = self.current.scaled.speed;
                let tracked = if was_tracking {
                    self.tracked_speed
                } else {
                    fb.velocity
                };
                self.speed_offset = (last_target
                    - base
                    - st.com_distance_gain * fb.distance
                    - st.com_velocity_gain * (fb.velocity - tracked + sp.cruise)
                    - sp.feedforward * (sp.cruise - tracked))
                    .clamp(-sp.integral_limit, sp.integral_limit);
                self.tracked_speed = tracked;
                self.speed_started = true;
            }
        }
        previous
    }

    /// The gait being run (a slow gait while it has taken over, [`crate::SlowGait`]).
    #[must_use]
    pub fn gait(&self) -> &Gait {
        &self.current.source
    }

    /// Index of the current state.
    #[must_use]
    pub fn state(&self) -> usize {
        self.state
    }

    /// Time spent in the current state (s).
    #[must_use]
    pub fn time_in_state(&self) -> f64 {
        self.time_in_state
    }

    /// The standing leg.
    #[must_use]
    pub fn stance(&self) -> Side {
        self.current.scaled.states[self.state].stance
    }

    /// Servo or torque.
    #[must_use]
    pub fn mode(&self) -> ControlMode {
        self.mode
    }

    /// Changes how commands are carried out.
    pub fn set_mode(&mut self, mode: ControlMode) {
        self.mode = mode;
    }

    /// Sets the desired forward speed (m/s) for gaits that take one; returns whether the current
    /// gait does ([`Gait::takes_commands`]). The command stands across gait switches until it
    /// is replaced.
    pub fn set_desired_speed(&mut self, speed: f64) -> bool {
        self.command = Some(speed);
        let sp = self.current.scaled.speed;
        let desired = self.desired_speed();
        if sp.ramp == 0.0 && (sp.ramp_down == 0.0 || desired >= self.tracked_speed) {
            self.tracked_speed = desired;
        }
        self.current.scaled.takes_commands()
    }

    /// The speed a speed-taking gait tracks (m/s): its own ([`crate::SpeedTracking::fixed`]),
    /// else the command, else its cruise speed ([`crate::SpeedTracking::cruise`]).
    #[must_use]
    pub fn desired_speed(&self) -> f64 {
        let sp = &self.current.scaled.speed;
        sp.fixed.or(self.command).unwrap_or(sp.cruise)
    }

    /// The desired speed the feedback uses now (m/s): the command, reached at the gait's ramp.
    #[must_use]
    pub fn tracked_speed(&self) -> f64 {
        self.tracked_speed
    }

    /// The last step's balance feedback.
    #[must_use]
    pub fn feedback(&self) -> Feedback {
        self.feedback
    }

    /// Advances the state machine by `dt` (s) and computes this step's joint commands. Returns
    /// `Some((from, to))` when the state changed.
    pub fn update(&mut self, obs: &Observation, dt: f64) -> Option<(usize, usize)> {
        self.time_in_state += dt;
        // Stepping to a stop before a stand: the approach gait runs at speed 0.
        let stopping = self.stopping();
        let desired_speed = if stopping { 0.0 } else { self.desired_speed() };
        if self.current.scaled.takes_speed {
            let mut sp = self.current.scaled.speed;
            if stopping {
                sp.ramp = sp.stop_ramp;
                sp.ramp_down = sp.stop_ramp;
            }
            if !self.speed_started && sp.ramp > 0.0 {
                self.tracked_speed = obs.com_velocity.x;
            }
            self.speed_started = true;
            let step = |ramp: f64| if ramp > 0.0 { ramp * dt } else { f64::INFINITY };
            self.tracked_speed +=
                (desired_speed - self.tracked_speed).clamp(-step(sp.ramp_down), step(sp.ramp));
            // Integrate only once the ramp has arrived (conditional integration: no wind-up
            // while the speed lags a moving target).
            if self.tracked_speed == desired_speed {
                let error = obs.com_velocity.x - self.tracked_speed;
                // Only errors inside the band are integrated: a push's large error is the
                // balance feedback's to correct, and would wind the integral up against it.
                if error.abs() < sp.integral_band {
                    self.speed_offset = (self.speed_offset + sp.integral_gain * error * dt)
                        .clamp(-sp.integral_limit, sp.integral_limit);
                }
                // The torso's integral takes larger errors clipped to the band instead: a lean
                // wound up at one command and left standing outside the band kept biped7's walk
                // at 0.26 m/s asked for 0 after 1.5.
                if self.command.is_some() && sp.torso_integral_gain > 0.0 {
                    let band = sp.integral_band;
                    let (forwards, back) = sp.torso_lean_limits;
                    self.torso_offset = (self.torso_offset
                        + sp.torso_integral_gain * error.clamp(-band, band) * dt)
                        .clamp(forwards, back);
                }
            }
        }
        self.hand_over();
        let st = &self.current.scaled.states[self.state];
        let swing = st.stance.other();
        let contact = obs.foot_contact[swing.index()];
        let quicken = if self.current.scaled.takes_speed {
            let sp = self.current.scaled.speed;
            (1.0 + sp.cadence * (self.tracked_speed.max(0.0) - sp.cruise)).max(0.5)
        } else {
            1.0
        };
        let done = match st.end {
            EndCondition::Time(d) => self.time_in_state >= d / quicken,
            EndCondition::Contact => contact,
            EndCondition::TimeOrContact(d) => contact || self.time_in_state >= d,
            EndCondition::Never => false,
        };
        let next = st.next;
        let mut change = None;
        // Standing: this step's pose, computed once for the stepping test and the commands.
        let mut stand_pose = None;
        if let Some(law) = self.current.states[self.state].double_support
            && let Some(legs) = &self.legs
        {
            let from = self.state;
            let pose = legs.stand(
                obs,
                self.root,
                self.current.states[self.state].torso_target,
                &law,
            );
            // The front foot is the stance foot, so that walking off swings the rear one.
            let front = if obs.ankles[0].x >= obs.ankles[1].x {
                Side::Left
            } else {
                Side::Right
            };
            if pose.must_step
                && let Some(a) = self.approach.clone()
            {
                // Too strong a push to stand through: step with the front foot (forwards or
                // back behind the other), and stand again once slow.
                self.set_double_support_stance(front.other());
                self.pending = Some(self.current.clone());
                self.switch(a);
                self.compute(obs, None);
                return Some((from, self.state));
            }
            self.set_double_support_stance(front);
            if self.state != from {
                change = Some((from, self.state));
            }
            stand_pose = Some(pose);
        }
        // A waiting gait takes over when the swing foot strikes.
        let slow_enough = self.pending.as_ref().is_some_and(|b| {
            obs.com_velocity.x.abs() < b.scaled.start_below_speed
                && (!b.scaled.states.iter().any(|s| s.double_support.is_some())
                    || self
                        .legs
                        .as_ref()
                        .is_some_and(|l| l.can_stand(obs, self.stand_inset)))
        });
        if contact
            && slow_enough
            && let Some(b) = self.pending.take()
        {
            let from = self.state;
            // The striking foot becomes the stance foot of the new gait.
            let new_stance = swing;
            stand_pose = None;
            self.switch(b);
            if let Some(i) = self
                .current
                .scaled
                .states
                .iter()
                .position(|s| s.stance == new_stance)
            {
                self.state = i;
            }
            change = Some((from, self.state));
        } else if done {
            let from = self.state;
            self.state = next;
            self.time_in_state = 0.0;
            change = Some((from, self.state));
        }
        self.compute(obs, stand_pose);
        change
    }

    /// A gait asked for less than its slow gait's `below` hands over to that gait once its
    /// desired speed has ramped below it; the slow gait hands back once its own desired speed
    /// has ramped up to [`HAND_BACK_MARGIN`] above it.
    fn hand_over(&mut self) {
        if self.pending.is_some() || !self.speed_started {
            return;
        }
        // The gaits move between the slots, so a hand-over in the step loop allocates nothing.
        let hand_back = self
            .home
            .as_ref()
            .and_then(|h| h.scaled.slow.as_ref())
            .is_some_and(|s| self.tracked_speed >= s.below + HAND_BACK_MARGIN);
        if hand_back {
            if let Some(home) = self.home.take() {
                self.slow = Some(self.switch(home));
            }
        } else if self.home.is_none()
            && self
                .current
                .scaled
                .slow
                .as_ref()
                .is_some_and(|s| self.tracked_speed.max(self.desired_speed()) < s.below)
            && let Some(slow) = self.slow.take()
        {
            self.home = Some(self.switch(slow));
        }
    }

    /// Whether the approach gait is stepping to a stop for a pending stand.
    fn stopping(&self) -> bool {
        self.pending.is_some() && self.approach.is_some()
    }

    /// In a double-support state: moves to its twin with `stance` standing, if there is one.
    fn set_double_support_stance(&mut self, stance: Side) {
        if self.current.scaled.states[self.state].stance == stance {
            return;
        }
        if let Some(i) = self
            .current
            .scaled
            .states
            .iter()
            .position(|s| s.stance == stance && s.double_support.is_some())
        {
            self.state = i;
        }
    }

    /// The commands of the last [`Controller::update`], one per joint.
    #[must_use]
    pub fn commands(&self) -> &[JointCommand] {
        &self.commands
    }

    /// This step's commands; `stand_pose` is the standing pose if [`Controller::update`] has
    /// already computed it for the current state.
    fn compute(&mut self, obs: &Observation, stand_pose: Option<StandPose>) {
        let st = &self.current.scaled.states[self.state];
        let bound = &self.current.states[self.state];
        let stance = bound.stance.index();
        let d = obs.com.x - obs.ankles[stance].x;
        let v = obs.com_velocity.x;
        let sp = self.current.scaled.speed;
        let takes_speed = self.current.scaled.takes_speed;
        // Gaits that take a speed feed back the speed error (relative to their cruise speed)
        // instead of the speed, and add the feedforward and the integral.
        let (v_error, speed_offset) = if takes_speed {
            (
                v - (self.tracked_speed - sp.cruise),
                self.speed_offset + sp.feedforward * (sp.cruise - self.tracked_speed),
            )
        } else {
            (v, 0.0)
        };
        let correction = st.com_distance_gain * d + st.com_velocity_gain * v_error + speed_offset;
        let ankle_correction = st.ankle_com_distance_gain * d + st.ankle_com_velocity_gain * v;
        let (lo, hi) = self.current.scaled.swing_hip_limits;
        let root = self.root;
        // The torso leans with the desired speed as it ramps up, but not while slowing down
        // (a speed above a lower command, or stepping to a stop): a lean forwards there would
        // push the wrong way, and a gait switch from a walk would pitch the torso at once.
        let stopping = self.stopping();
        let lean_speed = self.tracked_speed.min(self.desired_speed().max(sp.cruise)) - sp.cruise;
        let torso_target = if takes_speed && !stopping {
            bound.torso_target + sp.torso_lean(-sp.lean * lean_speed, self.torso_offset)
        } else {
            bound.torso_target
        };
        let torso_error = torso_target - obs.link_angles[root];
        let tau_torso = bound.torso_gains.stiffness * torso_error
            - bound.torso_gains.damping * obs.link_rates[root];
        let stand = match (bound.double_support, &self.legs) {
            (Some(law), Some(legs)) => Some((
                legs,
                stand_pose.unwrap_or_else(|| legs.stand(obs, root, torso_target, &law)),
            )),
            _ => None,
        };
        let mut swing_target = 0.0;
        let mut stance_hip = None;
        let mut root_torque_sum = 0.0;
        let mut measured_root_torque = 0.0;
        for (j, rule) in bound.rules.iter().enumerate() {
            let child = self.joint_child[j];
            let parent = self.joint_parent[j];
            if let Some((legs, pose)) = &stand
                && let Some((target, feedforward)) = legs.target(pose, j)
            {
                let gains = rule.gains();
                let feedforward = feedforward.clamp(-gains.max_torque, gains.max_torque);
                if parent == root {
                    // Both hips hold the torso at its world angle, sharing the torso's gains, as
                    // the stance hip does when walking.
                    let torso = Gains {
                        stiffness: 0.5 * bound.torso_gains.stiffness,
                        damping: 0.5 * bound.torso_gains.damping,
                        max_torque: gains.max_torque,
                    };
                    self.commands[j] = match self.mode {
                        ControlMode::Torque => {
                            JointCommand::Torque(-pd(torso, torso_error, obs.link_rates[root]))
                        }
                        ControlMode::Servo => JointCommand::Servo(ServoCommand {
                            target: obs.link_angles[child] - torso_target,
                            rate: obs.link_rates[child],
                            ..servo(torso, 0.0, 0.0)
                        }),
                    };
                    continue;
                }
                self.commands[j] = match self.mode {
                    ControlMode::Torque => JointCommand::Torque(
                        (pd(gains, target - obs.joint_angles[j], obs.joint_rates[j]) + feedforward)
                            .clamp(-gains.max_torque, gains.max_torque),
                    ),
                    ControlMode::Servo => JointCommand::Servo(ServoCommand {
                        feedforward,
                        ..servo(gains, target, 0.0)
                    }),
                };
                continue;
            }
            let cmd = match *rule {
                Rule::Relative {
                    target,
                    gains,
                    ankle_feedback,
                } => {
                    let target = if ankle_feedback {
                        target + ankle_correction
                    } else {
                        target
                    };
                    match self.mode {
                        ControlMode::Torque => JointCommand::Torque(pd(
                            gains,
                            target - obs.joint_angles[j],
                            obs.joint_rates[j],
                        )),
                        ControlMode::Servo => JointCommand::Servo(servo(gains, target, 0.0)),
                    }
                }
                Rule::SwingHip { base, gains } => {
                    let world_target = (base + correction).clamp(lo, hi);
                    swing_target = world_target;
                    match self.mode {
                        ControlMode::Torque => JointCommand::Torque(pd(
                            gains,
                            world_target - obs.link_angles[child],
                            obs.link_rates[child],
                        )),
                        ControlMode::Servo => JointCommand::Servo(servo(
                            gains,
                            world_target - obs.link_angles[parent],
                            -obs.link_rates[parent],
                        )),
                    }
                }
                Rule::StanceHip { gains } => {
                    stance_hip = Some((j, gains));
                    JointCommand::Torque(0.0)
                }
            };
            if parent == root && !matches!(rule, Rule::StanceHip { .. }) {
                measured_root_torque += obs.joint_torques[j];
                if let JointCommand::Torque(t) = cmd {
                    root_torque_sum += t;
                }
            }
            self.commands[j] = cmd;
        }
        if let Some((j, gains)) = stance_hip {
            let thigh = self.joint_child[j];
            self.commands[j] = match self.mode {
                ControlMode::Torque => {
                    let t = -tau_torso - root_torque_sum;
                    JointCommand::Torque(t.clamp(-gains.max_torque, gains.max_torque))
                }
                ControlMode::Servo => JointCommand::Servo(ServoCommand {
                    target: obs.link_angles[thigh] - torso_target,
                    rate: obs.link_rates[thigh],
                    stiffness: bound.torso_gains.stiffness,
                    damping: bound.torso_gains.damping,
                    max_torque: gains.max_torque,
                    feedforward: (-measured_root_torque).clamp(-gains.max_torque, gains.max_torque),
                }),
            };
        }
        let d = stand.map_or(d, |(_, pose)| pose.offset);
        self.feedback = Feedback {
            distance: d,
            velocity: v,
            swing_hip_correction: correction,
            swing_hip_target: swing_target,
        };
    }
}

fn pd(g: Gains, error: f64, rate: f64) -> f64 {
    (g.stiffness * error - g.damping * rate).clamp(-g.max_torque, g.max_torque)
}

fn servo(g: Gains, target: f64, rate: f64) -> ServoCommand {
    ServoCommand {
        target,
        rate,
        stiffness: g.stiffness,
        damping: g.damping,
        max_torque: g.max_torque,
        feedforward: 0.0,
    }
}
