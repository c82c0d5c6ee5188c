//! Gaits as data: a finite state machine of key poses with balance-feedback gains.
//!
//! A gait file lists states. Each state says when it ends (after a time, when the swing foot
//! touches the ground, or whichever comes first), which leg stands, the target angles, and the
//! feedback gains of the swing hip. In a `symmetric` gait the listed states have the left leg
//! standing, and mirrored copies with the right leg standing follow them: the paper's states 2
//! and 3 mirror 0 and 1.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::character::Side;
use datafile::{Checker, LoadError, MAX_FILE_BYTES, parse_toml, read_text};

/// When a state ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EndCondition {
    /// After this long in the state (s).
    Time(f64),
    /// When the swing foot touches the ground.
    Contact,
    /// After this long (s) or at swing-foot contact, whichever comes first.
    TimeOrContact(f64),
    /// Never: the state holds until the gait is changed (standing).
    Never,
}

/// Gain override for one target.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainOverride {
    /// Proportional gain kp (N m/rad).
    pub kp: f64,
    /// Derivative gain kd (N m s/rad).
    pub kd: f64,
}

/// One state of the gait's state machine.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitState {
    /// The standing leg.
    pub stance: Side,
    /// When the state ends.
    pub end: EndCondition,
    /// Index of the state that follows.
    pub next: usize,
    /// Balance feedback c_d on the swing hip: rad per m of centre of mass ahead of the stance ankle.
    pub com_distance_gain: f64,
    /// Balance feedback c_v on the swing hip: rad per m/s of centre-of-mass velocity.
    pub com_velocity_gain: f64,
    /// Optional feedback on the stance ankle target: rad per m of centre-of-mass offset.
    pub ankle_com_distance_gain: f64,
    /// Optional feedback on the stance ankle target: rad per m/s of centre-of-mass velocity.
    pub ankle_com_velocity_gain: f64,
    /// Target angles (rad) by key: `torso` and `swing_hip` are world angles, every other key
    /// (`swing_knee`, `stance_ankle`, `lumbar`, `swing_shoulder`, ...) is relative to the parent
    /// link. Joints without a target hold angle 0.
    pub targets: BTreeMap<String, f64>,
    /// Gain overrides by the same keys.
    pub gains: BTreeMap<String, GainOverride>,
    /// Standing on both feet: the legs follow the double-support balance law instead of their
    /// targets (torso, spine and arm targets still apply).
    pub double_support: Option<DoubleSupport>,
}

/// The balance law of a double-support state (see the `stand` gait): the legs push the centre
/// of mass towards the middle of the feet like a spring and damper, and their pose puts it
/// there, both legs reaching the pelvis by inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoubleSupport {
    /// Horizontal force per kilogram per metre of the centre of mass away from the middle of the
    /// feet (N/(kg m) = 1/s^2).
    pub com_stiffness: f64,
    /// Horizontal force per kilogram per m/s of the centre of mass's velocity (N s/(kg m) = 1/s).
    pub com_damping: f64,
    /// Hip height as a fraction of the more stretched leg's full length (1 = knee straight).
    pub leg_extension: f64,
    /// How far the capture point may leave the feet before the character steps (m).
    pub step_margin: f64,
}

/// A checked gait.
#[derive(Clone, Debug, PartialEq)]
pub struct Gait {
    /// Name.
    pub name: String,
    /// Where it was read from (for error messages).
    pub source: String,
    /// The states; the machine starts in state 0.
    pub states: Vec<GaitState>,
    /// Forward speed given to the character when it starts with this gait (m/s).
    pub initial_speed: f64,
    /// Range of the swing hip's world target after feedback (rad).
    pub swing_hip_limits: (f64, f64),
    /// Whether the gait takes a desired speed: its velocity feedback then acts on
    /// `v - v_desired` instead of `v` (SIMBICON's speed control).
    pub takes_speed: bool,
    /// How a speed-taking gait tracks its command (ignored by other gaits).
    pub speed: SpeedTracking,
    /// Whether a switch to this gait waits for the next foot strike, when both feet are down
    /// (standing does).
    pub start_on_strike: bool,
    /// With `start_on_strike`: the strike must also find the centre of mass slower than this
    /// (m/s), so a stand is entered from stepping in place, not from a walk.
    pub start_below_speed: f64,
    /// The speed-taking gait (a built-in name or a path relative to this gait's file) that
    /// brings the character to rest before a `start_on_strike` gait starts, at speed 0, and
    /// that steps when a push is too strong to stand through.
    pub approach: Option<String>,
    /// The gait a speed-taking gait hands slow commands to (the walk's stepping gait for
    /// commands too slow for its stride), if any.
    pub slow: Option<SlowGait>,
}

/// Keys `slow_gait` and `slow_below`: while the desired speed is below `below`, the gait hands
/// over to `gait`, which takes speed commands too; once that gait's desired speed is back above
/// `below` by 0.05 m/s it takes over again ([`crate::Controller`] switches bumplessly both
/// ways), so to a user it is one gait that takes every speed.
#[derive(Clone, Debug, PartialEq)]
pub struct SlowGait {
    /// A built-in name or a path relative to this gait's file.
    pub gait: String,
    /// The desired speed below which the slow gait runs (m/s).
    pub below: f64,
}

/// Speed tracking for gaits that take a desired speed, beyond SIMBICON's proportional
/// `c_v (v - v_desired)`: the command is approached at a limited rate, an integral of the speed
/// error shifts the swing hip (removing the proportional term's steady offset), and the torso
/// leans with the desired speed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpeedTracking {
    /// Largest rate of change of the desired speed (m/s^2); 0 takes commands at once.
    pub ramp: f64,
    /// Largest rate at which the desired speed falls (m/s^2; 0: at once), where slowing down
    /// must be gentler than speeding up (a walk handing a lower command to its slow gait).
    /// Default `ramp`.
    pub ramp_down: f64,
    /// The rate (m/s^2) at which the desired speed falls to 0 when this gait steps to a stop
    /// before a stand (as some standing gait's `approach`); the torso does not lean then.
    pub stop_ramp: f64,
    /// Swing hip shift per metre of accumulated speed error, `integral (v - v_desired) dt`
    /// (rad/m).
    pub integral_gain: f64,
    /// Largest magnitude of that shift (rad).
    pub integral_limit: f64,
    /// Only speed errors smaller than this are integrated (m/s; infinite: all): the larger
    /// errors of a push are left to the balance feedback.
    pub integral_band: f64,
    /// Torso lean back per metre of accumulated speed error under a command (rad/m): for a
    /// table whose speed answers its torso more than its swing hip. Integrated as the swing
    /// hip's integral, but with errors outside the band clipped to it rather than dropped, and
    /// only while a command stands, so that without one the table walks as tuned.
    pub torso_integral_gain: f64,
    /// Bounds of that lean, and of the whole lean under a command (with `lean`'s) while the
    /// gain is not 0: `(forwards, back)` (rad, the first not above 0, the second not below);
    /// a torso pitched further forwards fell walking downhill.
    pub torso_lean_limits: (f64, f64),
    /// Torso lean per m/s of desired speed (rad s/m); positive leans forward (clockwise for a
    /// character facing +x). Only while speeding up: slowing down, the lean follows the lower
    /// command.
    pub lean: f64,
    /// Quicker steps with speed: timed states last `duration / (1 + cadence (v - cruise))` for
    /// a desired forward speed v (backwards counts as 0), at most twice as long (s/m; 0 keeps
    /// the durations).
    pub cadence: f64,
    /// The speed the gait's table walks at by itself (m/s): its velocity feedback acts on
    /// `v - (v_desired - cruise)`, so at a command of `cruise` it is the table's own feedback,
    /// and without a command the desired speed is `cruise`. 0 for stepping in place.
    pub cruise: f64,
    /// Swing hip shift per m/s of desired speed below `cruise` (rad s/m): where the table's own
    /// `c_v` is too weak to set the speed, this places the foot for the command at once and
    /// leaves the integral only a trim.
    pub feedforward: f64,
    /// A style gait's own desired speed (m/s), e.g. -0.4 for walking backwards: it tracks this
    /// speed and takes no command ([`Gait::takes_commands`]). `None`: commands are taken.
    pub fixed: Option<f64>,
}

impl SpeedTracking {
    /// The torso's lean from the table's target under a command (rad, positive back): the
    /// feedforward `lean` (from [`SpeedTracking::lean`]) and the integral's `offset`, held
    /// within [`SpeedTracking::torso_lean_limits`] where the gait has a torso integral.
    #[must_use]
    pub fn torso_lean(&self, lean: f64, offset: f64) -> f64 {
        if self.torso_integral_gain > 0.0 {
            let (forwards, back) = self.torso_lean_limits;
            (lean + offset).clamp(forwards, back)
        } else {
            lean
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGait {
    name: String,
    #[serde(default)]
    symmetric: bool,
    #[serde(default)]
    initial_speed: Option<f64>,
    #[serde(default)]
    swing_hip_limits: Option<[f64; 2]>,
    #[serde(default)]
    takes_speed: bool,
    #[serde(default)]
    speed_ramp: Option<f64>,
    #[serde(default)]
    speed_stop_ramp: Option<f64>,
    #[serde(default)]
    speed_ramp_down: Option<f64>,
    #[serde(default)]
    speed_integral_gain: Option<f64>,
    #[serde(default)]
    speed_integral_limit: Option<f64>,
    #[serde(default)]
    speed_integral_band: Option<f64>,
    #[serde(default)]
    speed_torso_integral_gain: Option<f64>,
    #[serde(default)]
    speed_torso_lean_limits: Option<[f64; 2]>,
    #[serde(default)]
    speed_lean: Option<f64>,
    #[serde(default)]
    speed_cadence: Option<f64>,
    #[serde(default)]
    speed_cruise: Option<f64>,
    #[serde(default)]
    speed_feedforward: Option<f64>,
    #[serde(default)]
    speed_fixed: Option<f64>,
    #[serde(default)]
    start_on_strike: bool,
    #[serde(default)]
    start_below_speed: Option<f64>,
    #[serde(default)]
    approach: Option<String>,
    #[serde(default)]
    slow_gait: Option<String>,
    #[serde(default)]
    slow_below: Option<f64>,
    states: Vec<RawState>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawState {
    end: RawEnd,
    #[serde(default)]
    duration: Option<f64>,
    #[serde(default)]
    stance: Option<Side>,
    #[serde(default)]
    next: Option<usize>,
    #[serde(default)]
    com_distance_gain: f64,
    #[serde(default)]
    com_velocity_gain: f64,
    #[serde(default)]
    ankle_com_distance_gain: f64,
    #[serde(default)]
    ankle_com_velocity_gain: f64,
    #[serde(default)]
    targets: BTreeMap<String, f64>,
    #[serde(default)]
    gains: BTreeMap<String, GainOverride>,
    #[serde(default)]
    double_support: Option<DoubleSupport>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawEnd {
    Time,
    Contact,
    TimeOrContact,
    Never,
}

const BUILTIN: &[(&str, &str)] = &[
    ("walk", include_str!("../data/gaits/walk.toml")),
    ("paper_walk", include_str!("../data/gaits/paper_walk.toml")),
    ("run", include_str!("../data/gaits/run.toml")),
    (
        "crouch_walk",
        include_str!("../data/gaits/crouch_walk.toml"),
    ),
    (
        "paper_crouch_walk",
        include_str!("../data/gaits/paper_crouch_walk.toml"),
    ),
    ("in_place", include_str!("../data/gaits/in_place.toml")),
    ("backwards", include_str!("../data/gaits/backwards.toml")),
    ("stand", include_str!("../data/gaits/stand.toml")),
    ("rough", include_str!("../data/gaits/rough.toml")),
    (
        "human16_walk",
        include_str!("../data/gaits/human16_walk.toml"),
    ),
    (
        "human16_in_place",
        include_str!("../data/gaits/human16_in_place.toml"),
    ),
    (
        "human16_run",
        include_str!("../data/gaits/human16_run.toml"),
    ),
    (
        "human16_backwards",
        include_str!("../data/gaits/human16_backwards.toml"),
    ),
    (
        "human16_rough",
        include_str!("../data/gaits/human16_rough.toml"),
    ),
    (
        "human16_crouch_walk",
        include_str!("../data/gaits/human16_crouch_walk.toml"),
    ),
];

impl Gait {
    /// Whether a speed command changes what the gait does: it takes a speed
    /// ([`Gait::takes_speed`]) and tracks no speed of its own ([`SpeedTracking::fixed`]).
    #[must_use]
    pub fn takes_commands(&self) -> bool {
        self.takes_speed && self.speed.fixed.is_none()
    }

    /// The gait for a body `s` times as large as the one it was made for whose joints need
    /// `torque` times the torques ([`crate::Character::body_scale`], [`crate::Character::strength`]).
    /// For a dynamically similar body ([`crate::Character::scaled_body`]: `torque = s^4`) under
    /// the same gravity, lengths go as `s`, times and speeds as `sqrt(s)`: durations and speeds
    /// scale so, feedback gains per metre by `1/s` and per m/s by `1/sqrt(s)`, gain overrides
    /// kp by `torque` and kd by `torque sqrt(s)`; angles stay. The controller calls it for the
    /// character it binds to; `(1, 1)` gives the gait unchanged.
    #[must_use]
    pub fn scaled(&self, s: f64, torque: f64) -> Gait {
        if s == 1.0 && torque == 1.0 {
            return self.clone();
        }
        let time = s.sqrt();
        let mut g = self.clone();
        for st in &mut g.states {
            st.end = match st.end {
                EndCondition::Time(d) => EndCondition::Time(d * time),
                EndCondition::TimeOrContact(d) => EndCondition::TimeOrContact(d * time),
                other => other,
            };
            st.com_distance_gain /= s;
            st.com_velocity_gain /= time;
            st.ankle_com_distance_gain /= s;
            st.ankle_com_velocity_gain /= time;
            for o in st.gains.values_mut() {
                o.kp *= torque;
                o.kd *= torque * time;
            }
            if let Some(ds) = &mut st.double_support {
                ds.com_stiffness /= s;
                ds.com_damping /= time;
                ds.step_margin *= s;
            }
        }
        g.initial_speed *= time;
        g.start_below_speed *= time;
        g.speed.integral_gain /= s;
        g.speed.torso_integral_gain /= s;
        g.speed.integral_band *= time;
        g.speed.lean /= time;
        g.speed.cadence /= time;
        g.speed.cruise *= time;
        g.speed.feedforward /= time;
        g.speed.fixed = g.speed.fixed.map(|v| v * time);
        if let Some(slow) = &mut g.slow {
            slow.below *= time;
        }
        g
    }

    /// Names of the built-in gaits, as files (`walk`, `human16_walk`, ...).
    #[must_use]
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A built-in gait for a character: `CHARACTER_NAME` if there is a version tuned for it,
    /// else the plain `NAME` (the paper's table, tuned for biped7).
    pub fn builtin_for(character: &str, name: &str) -> Result<Gait, LoadError> {
        let tuned = format!("{character}_{name}");
        let key = if BUILTIN.iter().any(|(n, _)| *n == tuned) {
            tuned
        } else {
            name.to_string()
        };
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == key).ok_or_else(|| {
            LoadError::new(
                &format!("builtin:{name}"),
                "(file)",
                format!(
                    "no built-in gait named {name:?}; built-ins: {:?}",
                    Gait::builtin_names()
                ),
            )
        })?;
        Gait::from_toml(&format!("builtin:{key}"), text)
    }

    /// A built-in name (resolved for `character`), or else a file path (relative to `base`).
    pub fn load(name_or_path: &str, character: &str, base: &Path) -> Result<Gait, LoadError> {
        let tuned = format!("{character}_{name_or_path}");
        if BUILTIN
            .iter()
            .any(|(n, _)| *n == name_or_path || *n == tuned)
        {
            return Gait::builtin_for(character, name_or_path);
        }
        Gait::from_file(&base.join(name_or_path))
    }

    /// Reads a gait file.
    pub fn from_file(path: &Path) -> Result<Gait, LoadError> {
        let text = read_text(path, MAX_FILE_BYTES)?;
        Gait::from_toml(&path.display().to_string(), &text)
    }

    /// Parses and checks a gait from TOML text; `file` names it in errors.
    pub fn from_toml(file: &str, text: &str) -> Result<Gait, LoadError> {
        let raw: RawGait = parse_toml(file, text)?;
        build(file, raw)
    }

    /// Writes the gait back as TOML (all states, mirrored ones included), for saving edits.
    #[must_use]
    pub fn to_toml(&self) -> String {
        let mut s = format!(
            "name = {:?}\ninitial_speed = {}\nswing_hip_limits = [{}, {}]\ntakes_speed = {}\n\
             speed_ramp = {}\nspeed_ramp_down = {}\nspeed_stop_ramp = {}\nspeed_integral_gain = {}\nspeed_integral_limit = {}\nspeed_torso_integral_gain = {}\nspeed_torso_lean_limits = [{}, {}]\nspeed_lean = {}\nspeed_cadence = {}\nspeed_cruise = {}\nspeed_feedforward = {}\nstart_on_strike = {}\n{}",
            self.name,
            self.initial_speed,
            self.swing_hip_limits.0,
            self.swing_hip_limits.1,
            self.takes_speed,
            self.speed.ramp,
            self.speed.ramp_down,
            self.speed.stop_ramp,
            self.speed.integral_gain,
            self.speed.integral_limit,
            self.speed.torso_integral_gain,
            self.speed.torso_lean_limits.0,
            self.speed.torso_lean_limits.1,
            self.speed.lean,
            self.speed.cadence,
            self.speed.cruise,
            self.speed.feedforward,
            self.start_on_strike,
            if self.start_below_speed.is_finite() {
                format!("start_below_speed = {}\n", self.start_below_speed)
            } else {
                String::new()
            },
        );
        if self.speed.integral_band.is_finite() {
            s.push_str(&format!(
                "speed_integral_band = {}\n",
                self.speed.integral_band
            ));
        }
        if let Some(v) = self.speed.fixed {
            s.push_str(&format!("speed_fixed = {v}\n"));
        }
        if let Some(a) = &self.approach {
            s.push_str(&format!("approach = {a:?}\n"));
        }
        if let Some(slow) = &self.slow {
            s.push_str(&format!(
                "slow_gait = {:?}\nslow_below = {}\n",
                slow.gait, slow.below
            ));
        }
        for st in &self.states {
            s.push_str("\n[[states]]\n");
            match st.end {
                EndCondition::Time(d) => s.push_str(&format!("end = \"time\"\nduration = {d}\n")),
                EndCondition::Contact => s.push_str("end = \"contact\"\n"),
                EndCondition::TimeOrContact(d) => {
                    s.push_str(&format!("end = \"time_or_contact\"\nduration = {d}\n"))
                }
                EndCondition::Never => s.push_str("end = \"never\"\n"),
            }
            let side = if st.stance == Side::Left {
                "left"
            } else {
                "right"
            };
            s.push_str(&format!(
                "stance = \"{side}\"\nnext = {}\ncom_distance_gain = {}\ncom_velocity_gain = {}\nankle_com_distance_gain = {}\nankle_com_velocity_gain = {}\n",
                st.next, st.com_distance_gain, st.com_velocity_gain, st.ankle_com_distance_gain, st.ankle_com_velocity_gain
            ));
            if let Some(ds) = &st.double_support {
                s.push_str(&format!(
                    "double_support = {{ com_stiffness = {}, com_damping = {}, leg_extension = {}, step_margin = {} }}\n",
                    ds.com_stiffness, ds.com_damping, ds.leg_extension, ds.step_margin
                ));
            }
            s.push_str("[states.targets]\n");
            for (k, v) in &st.targets {
                s.push_str(&format!("{k} = {v}\n"));
            }
            if !st.gains.is_empty() {
                s.push_str("[states.gains]\n");
                for (k, g) in &st.gains {
                    s.push_str(&format!("{k} = {{ kp = {}, kd = {} }}\n", g.kp, g.kd));
                }
            }
        }
        s
    }
}

fn build(file: &str, raw: RawGait) -> Result<Gait, LoadError> {
    let c = Checker { file };
    if raw.states.is_empty() {
        return Err(c.error("states", "a gait needs at least one state"));
    }
    let n = raw.states.len();
    let total = if raw.symmetric { 2 * n } else { n };
    let mut states = Vec::with_capacity(total);
    for (i, s) in raw.states.iter().enumerate() {
        let key = |k: &str| format!("states[{i}].{k}");
        let duration = |c: &Checker| -> Result<f64, LoadError> {
            let d = s
                .duration
                .ok_or_else(|| c.error(key("duration"), "is required for this end condition"))?;
            c.positive(&key("duration"), d, "s")
        };
        let end = match s.end {
            RawEnd::Time => EndCondition::Time(duration(&c)?),
            RawEnd::Contact => {
                if s.duration.is_some() {
                    return Err(c.error(
                        key("duration"),
                        "a contact state has no duration; use end = \"time_or_contact\"",
                    ));
                }
                EndCondition::Contact
            }
            RawEnd::TimeOrContact => EndCondition::TimeOrContact(duration(&c)?),
            RawEnd::Never => {
                if s.duration.is_some() {
                    return Err(c.error(key("duration"), "a state that never ends has no duration"));
                }
                EndCondition::Never
            }
        };
        let stance = if raw.symmetric {
            if s.stance.is_some() {
                return Err(c.error(
                    key("stance"),
                    "states of a symmetric gait are left-stance by definition",
                ));
            }
            Side::Left
        } else {
            s.stance
                .ok_or_else(|| c.error(key("stance"), "is required unless the gait is symmetric"))?
        };
        let next = if raw.symmetric {
            if s.next.is_some() {
                return Err(c.error(key("next"), "a symmetric gait runs its states in order"));
            }
            i + 1
        } else {
            let next = s.next.unwrap_or((i + 1) % n);
            if next >= n {
                return Err(c.error(
                    key("next"),
                    format!("state {next} does not exist (the gait has {n})"),
                ));
            }
            next
        };
        for (k, v) in [
            ("com_distance_gain", s.com_distance_gain),
            ("com_velocity_gain", s.com_velocity_gain),
            ("ankle_com_distance_gain", s.ankle_com_distance_gain),
            ("ankle_com_velocity_gain", s.ankle_com_velocity_gain),
        ] {
            c.finite(&key(k), v)?;
        }
        for (k, v) in &s.targets {
            c.finite(&format!("states[{i}].targets.{k}"), *v)?;
            if k == "stance_hip" {
                return Err(c.error(
                    format!("states[{i}].targets.stance_hip"),
                    "the stance hip carries the torso: set `torso` instead",
                ));
            }
        }
        for (k, g) in &s.gains {
            c.non_negative(&format!("states[{i}].gains.{k}.kp"), g.kp, "N m/rad")?;
            c.non_negative(&format!("states[{i}].gains.{k}.kd"), g.kd, "N m s/rad")?;
        }
        if let Some(ds) = &s.double_support {
            let k = |f: &str| format!("states[{i}].double_support.{f}");
            c.non_negative(&k("com_stiffness"), ds.com_stiffness, "1/s^2")?;
            c.non_negative(&k("com_damping"), ds.com_damping, "1/s")?;
            c.positive(&k("leg_extension"), ds.leg_extension, "(fraction)")?;
            if ds.leg_extension > 1.0 {
                return Err(c.error(
                    k("leg_extension"),
                    "a leg cannot stretch past its length (at most 1)",
                ));
            }
            c.non_negative(&k("step_margin"), ds.step_margin, "m")?;
        }
        states.push(GaitState {
            stance,
            end,
            next,
            com_distance_gain: s.com_distance_gain,
            com_velocity_gain: s.com_velocity_gain,
            ankle_com_distance_gain: s.ankle_com_distance_gain,
            ankle_com_velocity_gain: s.ankle_com_velocity_gain,
            targets: s.targets.clone(),
            gains: s.gains.clone(),
            double_support: s.double_support,
        });
    }
    if raw.symmetric {
        for i in 0..n {
            let s = &states[i];
            // Targets are named by role (swing/stance), so the mirror keeps them as they are.
            let mirrored = GaitState {
                stance: Side::Right,
                next: (n + i + 1) % total,
                ..s.clone()
            };
            states.push(mirrored);
        }
    }
    let initial_speed = c.finite("initial_speed", raw.initial_speed.unwrap_or(0.3))?;
    let limits = raw.swing_hip_limits.unwrap_or([-0.4, 1.6]);
    c.finite("swing_hip_limits", limits[0])?;
    c.finite("swing_hip_limits", limits[1])?;
    if limits[0] > limits[1] {
        return Err(c.error(
            "swing_hip_limits",
            format!("lower {} > upper {}", limits[0], limits[1]),
        ));
    }
    Ok(Gait {
        name: raw.name,
        source: file.to_string(),
        states,
        initial_speed,
        swing_hip_limits: (limits[0], limits[1]),
        takes_speed: raw.takes_speed,
        speed: SpeedTracking {
            ramp: c.non_negative("speed_ramp", raw.speed_ramp.unwrap_or(0.0), "m/s^2")?,
            ramp_down: c.non_negative(
                "speed_ramp_down",
                raw.speed_ramp_down.or(raw.speed_ramp).unwrap_or(0.0),
                "m/s^2",
            )?,
            stop_ramp: c.non_negative(
                "speed_stop_ramp",
                raw.speed_stop_ramp.or(raw.speed_ramp).unwrap_or(0.0),
                "m/s^2",
            )?,
            integral_gain: c.non_negative(
                "speed_integral_gain",
                raw.speed_integral_gain.unwrap_or(0.0),
                "rad/m",
            )?,
            integral_limit: c.non_negative(
                "speed_integral_limit",
                raw.speed_integral_limit.unwrap_or(0.0),
                "rad",
            )?,
            integral_band: match raw.speed_integral_band {
                Some(v) => c.positive("speed_integral_band", v, "m/s")?,
                None => f64::INFINITY,
            },
            torso_integral_gain: c.non_negative(
                "speed_torso_integral_gain",
                raw.speed_torso_integral_gain.unwrap_or(0.0),
                "rad/m",
            )?,
            torso_lean_limits: {
                let [forwards, back] = raw.speed_torso_lean_limits.unwrap_or([0.0, 0.0]);
                let key = "speed_torso_lean_limits";
                if !(c.finite(key, forwards)? <= 0.0 && c.finite(key, back)? >= 0.0) {
                    return Err(c.error(
                        key,
                        format!("[{forwards}, {back}] rad: forwards must be <= 0, back >= 0"),
                    ));
                }
                (forwards, back)
            },
            lean: c.finite("speed_lean", raw.speed_lean.unwrap_or(0.0))?,
            cadence: c.non_negative("speed_cadence", raw.speed_cadence.unwrap_or(0.0), "s/m")?,
            cruise: c.finite("speed_cruise", raw.speed_cruise.unwrap_or(0.0))?,
            feedforward: c.finite("speed_feedforward", raw.speed_feedforward.unwrap_or(0.0))?,
            fixed: match raw.speed_fixed {
                Some(v) if !raw.takes_speed => {
                    return Err(c.error(
                        "speed_fixed",
                        format!("{v} m/s needs takes_speed = true (the speed is tracked)"),
                    ));
                }
                Some(v) => Some(c.finite("speed_fixed", v)?),
                None => None,
            },
        },
        start_on_strike: raw.start_on_strike,
        start_below_speed: match raw.start_below_speed {
            Some(v) => c.positive("start_below_speed", v, "m/s")?,
            None => f64::INFINITY,
        },
        approach: raw.approach,
        slow: match (raw.slow_gait, raw.slow_below) {
            (Some(gait), _) if !raw.takes_speed => {
                return Err(c.error(
                    "slow_gait",
                    format!("{gait:?} needs takes_speed = true (it hands over by speed)"),
                ));
            }
            (Some(gait), Some(below)) => Some(SlowGait {
                gait,
                below: c.finite("slow_below", below)?,
            }),
            (Some(_), None) => {
                return Err(c.error("slow_gait", "needs slow_below (m/s)"));
            }
            (None, Some(_)) => {
                return Err(c.error("slow_below", "needs slow_gait"));
            }
            (None, None) => None,
        },
    })
}
