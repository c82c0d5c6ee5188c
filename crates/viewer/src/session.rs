//! A session's inputs: what a person did to the simulation and at which step, and the file
//! that holds them, which `biped2d simulate` and the viewer replay bit for bit.
//!
//! Inputs are timed in steps, not seconds: the n-th input of step k is applied after k steps
//! (and after the inputs before it), before step k + 1. Replaying the same inputs at the same
//! steps from the same settings gives the same bits, because the simulation is deterministic.
//!
//! The file (TOML):
//!
//! ```toml
//! session = 1                     # the format's version
//! steps = 2400                    # steps the session ran
//! state_hash = "738deb0d498f80f3" # the world's state hash at the end, checked on replay
//! start_x = 0.0                   # m
//!
//! [settings]                      # what the session started from
//! character = "biped7"            # built-in name or path (a file is read again on replay)
//! gait = "walk"
//! time_step = 0.004166666666666667 # s
//! substeps = 2
//! control = "servo"
//! seed = 0
//! desired_speed = 0.5             # m/s; absent: each gait's cruise speed
//! leg_scale = 1.0
//! torso_mass_scale = 1.0
//!
//! [settings.terrain]              # laid out as a scenario file's [terrain]
//! friction = 1.0
//! kind = "flat"
//!
//! [[input]]
//! step = 300
//! kind = "push"
//! link = 0                        # the link's index in the character
//! force = [120.0, 0.0]            # N
//! duration = 0.2                  # s
//! ```
//!
//! The kinds and their keys: `push` (link, force, duration), `throw` (shape "ball" or "box",
//! size: radius or half-size m, mass kg, position m, velocity m/s), `drag_begin` and `drag_to`
//! (point, m), `drag_end`, `gait` (gait: a name or path), `gait_table` (gait_table: a gait
//! file's text), `speed` (speed, m/s), `control` (control), `stepping` (time_step s, substeps),
//! `terrain` (terrain: a `[terrain]` table without friction, seed), `settings` (a settings
//! table), `stand_up`, `reset`. Any other key, or one that does not belong to the kind, is an
//! error naming the file and the key.

use std::path::Path;

use datafile::{Checker, LoadError, read_text};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use simbicon::{ControlMode, Gait};

use crate::settings::{Settings, seed_value};
use scenario::Terrain;

/// The largest session file read (bytes): an hour of steady dragging fits.
pub const MAX_SESSION_BYTES: u64 = 64 << 20;

/// What is thrown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Thrown {
    /// A ball of this radius (m).
    Ball {
        /// Radius (m).
        radius: f64,
    },
    /// A square box of this half-size (m).
    Box {
        /// Half the side (m).
        half: f64,
    },
}

/// One thing a person does to the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// Pushes a link at its centre of mass.
    Push {
        /// The link's index in the character.
        link: usize,
        /// Force (N, world frame).
        force: DVec2,
        /// How long it acts (s).
        duration: f64,
    },
    /// Throws a body.
    Throw {
        /// Its shape.
        shape: Thrown,
        /// Where it starts (m).
        position: DVec2,
        /// Its velocity (m/s).
        velocity: DVec2,
        /// Its mass (kg).
        mass: f64,
    },
    /// Grabs the dynamic body under a point (m) with the mouse joint.
    DragBegin {
        /// The point (m).
        point: DVec2,
    },
    /// Moves the mouse joint's target (m).
    DragTo {
        /// The target (m).
        point: DVec2,
    },
    /// Lets go.
    DragEnd,
    /// Switches to a gait by name or path.
    Gait {
        /// A built-in name or a file's path.
        name: String,
    },
    /// Switches to a gait given whole (the gait editor's table).
    GaitTable {
        /// The gait.
        gait: Box<Gait>,
    },
    /// Sets the desired forward speed (m/s).
    Speed {
        /// Speed (m/s).
        speed: f64,
    },
    /// Servo or torque control.
    Control {
        /// The mode.
        mode: ControlMode,
    },
    /// The control step and the physics sub-steps.
    Stepping {
        /// Control and physics step (s).
        time_step: f64,
        /// Sub-steps per step.
        substeps: u32,
    },
    /// New ground, laid from where the character stands.
    Terrain {
        /// The ground.
        terrain: Terrain,
        /// Seed of random ground.
        seed: u64,
    },
    /// New settings: the simulation is rebuilt where the character stands.
    Settings {
        /// The settings.
        settings: Box<Settings>,
    },
    /// Puts the character back on its feet where it is.
    StandUp,
    /// Starts again from the beginning.
    Reset,
}

impl Input {
    /// Its kind as the session file names it (`push`, `drag_to`, ...).
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Input::Push { .. } => "push",
            Input::Throw { .. } => "throw",
            Input::DragBegin { .. } => "drag_begin",
            Input::DragTo { .. } => "drag_to",
            Input::DragEnd => "drag_end",
            Input::Gait { .. } => "gait",
            Input::GaitTable { .. } => "gait_table",
            Input::Speed { .. } => "speed",
            Input::Control { .. } => "control",
            Input::Stepping { .. } => "stepping",
            Input::Terrain { .. } => "terrain",
            Input::Settings { .. } => "settings",
            Input::StandUp => "stand_up",
            Input::Reset => "reset",
        }
    }
}

/// An input and the step it was applied at (after that many steps).
#[derive(Clone, Debug, PartialEq)]
pub struct Timed {
    /// Steps taken when it was applied.
    pub step: u64,
    /// What was done.
    pub input: Input,
}

/// A whole session: where it started, every input, how long it ran and the state it ended in.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The settings it started from.
    pub settings: Settings,
    /// Where the character started (m, along x).
    pub start_x: f64,
    /// The inputs, in the order they were applied (steps never decrease).
    pub inputs: Vec<Timed>,
    /// Steps the session ran.
    pub steps: u64,
    /// The world's [`physics2d::World::state_hash`] at the end, when known.
    pub state_hash: Option<u64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSession {
    session: u32,
    steps: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    state_hash: Option<String>,
    #[serde(default)]
    start_x: f64,
    settings: RawSettings,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    input: Vec<RawInput>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSettings {
    character: String,
    gait: String,
    time_step: f64,
    substeps: u32,
    control: RawControl,
    seed: u64,
    /// Absent: no speed asked for, each gait at its cruise speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    desired_speed: Option<f64>,
    leg_scale: f64,
    torso_mass_scale: f64,
    /// Absent in sessions saved before the key existed: 1.
    #[serde(default = "one")]
    body_scale: f64,
    terrain: toml::Table,
}

fn one() -> f64 {
    1.0
}

#[derive(Serialize, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawControl {
    Servo,
    Torque,
}

#[derive(Serialize, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum RawKind {
    Push,
    Throw,
    DragBegin,
    DragTo,
    DragEnd,
    Gait,
    GaitTable,
    Speed,
    Control,
    Stepping,
    Terrain,
    Settings,
    StandUp,
    Reset,
}

#[derive(Serialize, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawShape {
    Ball,
    Box,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    step: u64,
    kind: RawKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    link: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    force: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    duration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    shape: Option<RawShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mass: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    point: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gait: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gait_table: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    speed: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    control: Option<RawControl>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    time_step: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    substeps: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    terrain: Option<toml::Table>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    settings: Option<RawSettings>,
}

impl RawInput {
    fn new(step: u64, kind: RawKind) -> RawInput {
        RawInput {
            step,
            kind,
            link: None,
            force: None,
            duration: None,
            shape: None,
            size: None,
            mass: None,
            position: None,
            velocity: None,
            point: None,
            gait: None,
            gait_table: None,
            speed: None,
            control: None,
            time_step: None,
            substeps: None,
            seed: None,
            terrain: None,
            settings: None,
        }
    }

    /// The keys given besides `step` and `kind`.
    fn given(&self) -> [(&'static str, bool); 18] {
        [
            ("link", self.link.is_some()),
            ("force", self.force.is_some()),
            ("duration", self.duration.is_some()),
            ("shape", self.shape.is_some()),
            ("size", self.size.is_some()),
            ("mass", self.mass.is_some()),
            ("position", self.position.is_some()),
            ("velocity", self.velocity.is_some()),
            ("point", self.point.is_some()),
            ("gait", self.gait.is_some()),
            ("gait_table", self.gait_table.is_some()),
            ("speed", self.speed.is_some()),
            ("control", self.control.is_some()),
            ("time_step", self.time_step.is_some()),
            ("substeps", self.substeps.is_some()),
            ("seed", self.seed.is_some()),
            ("terrain", self.terrain.is_some()),
            ("settings", self.settings.is_some()),
        ]
    }
}

fn pair(p: DVec2) -> [f64; 2] {
    [p.x, p.y]
}

fn raw_control(mode: ControlMode) -> RawControl {
    match mode {
        ControlMode::Servo => RawControl::Servo,
        ControlMode::Torque => RawControl::Torque,
    }
}

fn raw_settings(s: &Settings) -> Result<RawSettings, String> {
    seed_value(s.seed)?;
    Ok(RawSettings {
        character: s.character.clone(),
        gait: s.gait.clone(),
        time_step: s.time_step,
        substeps: s.substeps,
        control: raw_control(s.control),
        seed: s.seed,
        desired_speed: s.desired_speed,
        leg_scale: s.leg_scale,
        torso_mass_scale: s.torso_mass_scale,
        body_scale: s.body_scale,
        terrain: s.terrain.to_table(s.friction),
    })
}

fn raw_input(t: &Timed) -> Result<RawInput, String> {
    use RawKind as K;
    let kind = match &t.input {
        Input::Push { .. } => K::Push,
        Input::Throw { .. } => K::Throw,
        Input::DragBegin { .. } => K::DragBegin,
        Input::DragTo { .. } => K::DragTo,
        Input::DragEnd => K::DragEnd,
        Input::Gait { .. } => K::Gait,
        Input::GaitTable { .. } => K::GaitTable,
        Input::Speed { .. } => K::Speed,
        Input::Control { .. } => K::Control,
        Input::Stepping { .. } => K::Stepping,
        Input::Terrain { .. } => K::Terrain,
        Input::Settings { .. } => K::Settings,
        Input::StandUp => K::StandUp,
        Input::Reset => K::Reset,
    };
    let mut r = RawInput::new(t.step, kind);
    match &t.input {
        Input::Push {
            link,
            force,
            duration,
        } => {
            r.link = Some(*link);
            r.force = Some(pair(*force));
            r.duration = Some(*duration);
        }
        Input::Throw {
            shape,
            position,
            velocity,
            mass,
        } => {
            let (s, size) = match *shape {
                Thrown::Ball { radius } => (RawShape::Ball, radius),
                Thrown::Box { half } => (RawShape::Box, half),
            };
            r.shape = Some(s);
            r.size = Some(size);
            r.mass = Some(*mass);
            r.position = Some(pair(*position));
            r.velocity = Some(pair(*velocity));
        }
        Input::DragBegin { point } | Input::DragTo { point } => r.point = Some(pair(*point)),
        Input::Gait { name } => r.gait = Some(name.clone()),
        Input::GaitTable { gait } => r.gait_table = Some(gait.to_toml()),
        Input::Speed { speed } => r.speed = Some(*speed),
        Input::Control { mode } => r.control = Some(raw_control(*mode)),
        Input::Stepping {
            time_step,
            substeps,
        } => {
            r.time_step = Some(*time_step);
            r.substeps = Some(*substeps);
        }
        Input::Terrain { terrain, seed } => {
            seed_value(*seed)?;
            // The friction belongs to the settings; the table's own is not read back.
            let mut table = terrain.to_table(1.0);
            table.remove("friction");
            r.terrain = Some(table);
            r.seed = Some(*seed);
        }
        Input::Settings { settings } => r.settings = Some(raw_settings(settings)?),
        Input::DragEnd | Input::StandUp | Input::Reset => {}
    }
    Ok(r)
}

/// Checks raw settings; `key` names them in errors.
fn settings(c: &Checker, key: &str, raw: RawSettings) -> Result<Settings, LoadError> {
    let k = |name: &str| format!("{key}.{name}");
    let time_step = c.positive(&k("time_step"), raw.time_step, "s")?;
    if time_step > 0.05 {
        return Err(c.error(k("time_step"), format!("{time_step} s is more than 0.05 s")));
    }
    if !(1..=64).contains(&raw.substeps) {
        return Err(c.error(
            k("substeps"),
            format!("must be 1 to 64, got {}", raw.substeps),
        ));
    }
    let scale = |name: &str, v: f64| -> Result<f64, LoadError> {
        let v = c.finite(&k(name), v)?;
        if (0.5..=2.0).contains(&v) {
            Ok(v)
        } else {
            Err(c.error(k(name), format!("must be 0.5 to 2, got {v}")))
        }
    };
    let (terrain, friction) = Terrain::from_table(c.file, &k("terrain"), raw.terrain)?;
    Ok(Settings {
        character: raw.character,
        gait: raw.gait,
        terrain,
        friction,
        seed: raw.seed,
        time_step,
        substeps: raw.substeps,
        control: control(raw.control),
        desired_speed: raw
            .desired_speed
            .map(|v| c.finite(&k("desired_speed"), v))
            .transpose()?,
        leg_scale: scale("leg_scale", raw.leg_scale)?,
        torso_mass_scale: scale("torso_mass_scale", raw.torso_mass_scale)?,
        body_scale: scale("body_scale", raw.body_scale)?,
    })
}

fn control(raw: RawControl) -> ControlMode {
    match raw {
        RawControl::Servo => ControlMode::Servo,
        RawControl::Torque => ControlMode::Torque,
    }
}

/// Checks one raw input; `key` names it in errors.
fn input(c: &Checker, key: &str, r: RawInput) -> Result<Input, LoadError> {
    use RawKind as K;
    let k = |name: &str| format!("{key}.{name}");
    let allowed: &[&str] = match r.kind {
        K::Push => &["link", "force", "duration"],
        K::Throw => &["shape", "size", "mass", "position", "velocity"],
        K::DragBegin | K::DragTo => &["point"],
        K::Gait => &["gait"],
        K::GaitTable => &["gait_table"],
        K::Speed => &["speed"],
        K::Control => &["control"],
        K::Stepping => &["time_step", "substeps"],
        K::Terrain => &["terrain", "seed"],
        K::Settings => &["settings"],
        K::DragEnd | K::StandUp | K::Reset => &[],
    };
    for (name, given) in r.given() {
        if given && !allowed.contains(&name) {
            return Err(c.error(k(name), "does not apply to this kind of input"));
        }
        if !given && allowed.contains(&name) {
            return Err(c.error(k(name), "is required for this kind of input"));
        }
    }
    let missing = |name: &str| c.error(k(name), "is required for this kind of input");
    let point =
        |name: &str, v: Option<[f64; 2]>| c.point(&k(name), v.ok_or_else(|| missing(name))?);
    Ok(match r.kind {
        K::Push => Input::Push {
            link: r.link.ok_or_else(|| missing("link"))?,
            force: point("force", r.force)?,
            duration: c.positive(&k("duration"), r.duration.unwrap_or(f64::NAN), "s")?,
        },
        K::Throw => {
            let size = c.positive(&k("size"), r.size.unwrap_or(f64::NAN), "m")?;
            if size > 5.0 {
                return Err(c.error(k("size"), format!("{size} m is more than 5 m")));
            }
            Input::Throw {
                shape: match r.shape.ok_or_else(|| missing("shape"))? {
                    RawShape::Ball => Thrown::Ball { radius: size },
                    RawShape::Box => Thrown::Box { half: size },
                },
                position: point("position", r.position)?,
                velocity: point("velocity", r.velocity)?,
                mass: c.positive(&k("mass"), r.mass.unwrap_or(f64::NAN), "kg")?,
            }
        }
        K::DragBegin => Input::DragBegin {
            point: point("point", r.point)?,
        },
        K::DragTo => Input::DragTo {
            point: point("point", r.point)?,
        },
        K::DragEnd => Input::DragEnd,
        K::Gait => Input::Gait {
            name: r.gait.ok_or_else(|| missing("gait"))?,
        },
        K::GaitTable => {
            let text = r.gait_table.ok_or_else(|| missing("gait_table"))?;
            let source = format!("{}: {}", c.file, k("gait_table"));
            let gait = Gait::from_toml(&source, &text)
                .map_err(|e| c.error(k("gait_table"), format!("{}: {}", e.key, e.message)))?;
            Input::GaitTable {
                gait: Box::new(gait),
            }
        }
        K::Speed => Input::Speed {
            speed: c.finite(&k("speed"), r.speed.unwrap_or(f64::NAN))?,
        },
        K::Control => Input::Control {
            mode: control(r.control.ok_or_else(|| missing("control"))?),
        },
        K::Stepping => {
            let time_step = c.positive(&k("time_step"), r.time_step.unwrap_or(f64::NAN), "s")?;
            let substeps = r.substeps.ok_or_else(|| missing("substeps"))?;
            if time_step > 0.05 || !(1..=64).contains(&substeps) {
                return Err(c.error(
                    key,
                    format!(
                        "time_step {time_step} s (at most 0.05) and substeps {substeps} (1 to 64)"
                    ),
                ));
            }
            Input::Stepping {
                time_step,
                substeps,
            }
        }
        K::Terrain => {
            let table = r.terrain.ok_or_else(|| missing("terrain"))?;
            if table.contains_key("friction") {
                return Err(c.error(
                    k("terrain.friction"),
                    "the friction is a setting, not part of a terrain input",
                ));
            }
            Input::Terrain {
                terrain: Terrain::from_table(c.file, &k("terrain"), table)?.0,
                seed: r.seed.ok_or_else(|| missing("seed"))?,
            }
        }
        K::Settings => Input::Settings {
            settings: Box::new(settings(
                c,
                &k("settings"),
                r.settings.ok_or_else(|| missing("settings"))?,
            )?),
        },
        K::StandUp => Input::StandUp,
        K::Reset => Input::Reset,
    })
}

impl Recording {
    /// The session as TOML, in the layout this module's documentation gives.
    pub fn to_toml(&self) -> Result<String, String> {
        let raw = RawSession {
            session: 1,
            steps: self.steps,
            state_hash: self.state_hash.map(|h| format!("{h:016x}")),
            start_x: self.start_x,
            settings: raw_settings(&self.settings)?,
            input: self
                .inputs
                .iter()
                .map(raw_input)
                .collect::<Result<_, _>>()?,
        };
        let text = toml::to_string(&raw).map_err(|e| e.to_string())?;
        Ok(format!(
            "# A session recorded by the biped2d viewer: replay it with `biped2d simulate FILE`\n# or `biped2d view FILE`.\n{text}"
        ))
    }

    /// Whether TOML text is a session (it has a top-level `session` key) rather than a
    /// scenario; text that does not parse is neither.
    #[must_use]
    pub fn is_session(text: &str) -> bool {
        text.parse::<toml::Table>()
            .is_ok_and(|t| t.contains_key("session"))
    }

    /// Reads and checks a session file.
    pub fn from_file(path: &Path) -> Result<Recording, LoadError> {
        let text = read_text(path, MAX_SESSION_BYTES)?;
        Recording::from_toml(&path.display().to_string(), &text)
    }

    /// Parses and checks session text; `file` names it in errors.
    pub fn from_toml(file: &str, text: &str) -> Result<Recording, LoadError> {
        let raw: RawSession = datafile::parse_toml(file, text)?;
        let c = Checker { file };
        if raw.session != 1 {
            return Err(c.error(
                "session",
                format!("format {} is not known (this build reads 1)", raw.session),
            ));
        }
        let state_hash = match &raw.state_hash {
            None => None,
            Some(h) => Some(u64::from_str_radix(h, 16).map_err(|_| {
                c.error(
                    "state_hash",
                    format!("{h:?} is not a 64-bit hexadecimal number"),
                )
            })?),
        };
        let mut inputs = Vec::with_capacity(raw.input.len());
        let mut last = 0;
        for (i, r) in raw.input.into_iter().enumerate() {
            let key = format!("input[{i}]");
            if r.step < last || r.step > raw.steps {
                return Err(c.error(
                    format!("{key}.step"),
                    format!(
                        "{} is not between the step before ({last}) and the session's {} steps",
                        r.step, raw.steps
                    ),
                ));
            }
            last = r.step;
            let step = r.step;
            inputs.push(Timed {
                step,
                input: input(&c, &key, r)?,
            });
        }
        Ok(Recording {
            settings: settings(&c, "settings", raw.settings)?,
            start_x: c.finite("start_x", raw.start_x)?,
            inputs,
            steps: raw.steps,
            state_hash,
        })
    }
}
