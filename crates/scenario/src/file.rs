//! The scenario file format (TOML) and its checks.
//!
//! Every key of the format is listed in `scenarios/README.md`; unknown keys are errors.

use std::path::{Path, PathBuf};

use datafile::{Checker, LoadError, MAX_FILE_BYTES, read_text};
use glam::DVec2;
use serde::Deserialize;
use simbicon::{Character, ControlMode, Gait};

use crate::terrain::Terrain;

/// The default control and physics step (s).
pub const DEFAULT_TIME_STEP: f64 = 1.0 / 240.0;
/// The default number of physics sub-steps per step.
pub const DEFAULT_SUBSTEPS: u32 = 2;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    duration: f64,
    character: String,
    leg_scale: Option<f64>,
    torso_mass_scale: Option<f64>,
    body_scale: Option<f64>,
    gait: String,
    time_step: Option<f64>,
    substeps: Option<i64>,
    control: Option<RawControl>,
    initial_speed: Option<f64>,
    start_x: Option<f64>,
    seed: Option<i64>,
    sample_interval: Option<f64>,
    terrain: Option<RawTerrain>,
    #[serde(default)]
    push: Vec<RawPush>,
    #[serde(default)]
    ball: Vec<RawBall>,
    #[serde(default)]
    command: Vec<RawCommand>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawControl {
    Servo,
    Torque,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawKind {
    Flat,
    Slope,
    Step,
    Stairs,
    Random,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTerrain {
    kind: RawKind,
    start: Option<f64>,
    angle_deg: Option<f64>,
    height: Option<f64>,
    rise: Option<f64>,
    run: Option<f64>,
    count: Option<i64>,
    max_height: Option<f64>,
    min_length: Option<f64>,
    max_length: Option<f64>,
    friction: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPush {
    time: f64,
    state: Option<i64>,
    delay: Option<f64>,
    force: [f64; 2],
    duration: f64,
    body: Option<String>,
    point: Option<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBall {
    time: f64,
    radius: f64,
    mass: f64,
    offset: [f64; 2],
    velocity: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCommand {
    time: f64,
    gait: Option<String>,
    speed: Option<f64>,
}

/// A push on one body.
#[derive(Clone, Debug, PartialEq)]
pub struct Push {
    /// Earliest start (s).
    pub time: f64,
    /// If set, the push waits until the gait next enters this state (index) after `time`.
    pub state: Option<usize>,
    /// Delay after that state entry (s).
    pub delay: f64,
    /// Force (N, world frame).
    pub force: DVec2,
    /// How long it acts (s).
    pub duration: f64,
    /// Index of the link pushed.
    pub link: usize,
    /// Point of application in the link's frame, relative to its centre of mass (m).
    pub point: DVec2,
}

/// A ball thrown at the character.
#[derive(Clone, Debug, PartialEq)]
pub struct Ball {
    /// When it is launched (s).
    pub time: f64,
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Launch position relative to the character's centre of mass (m).
    pub offset: DVec2,
    /// Launch velocity (m/s).
    pub velocity: DVec2,
}

/// A change of gait or speed at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Command {
    /// When (s).
    pub time: f64,
    /// The gait to switch to.
    pub gait: Option<Gait>,
    /// Desired forward speed (m/s), for gaits that take one.
    pub speed: Option<f64>,
}

/// A checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Where it was read from.
    pub source: String,
    /// Simulated time (s).
    pub duration: f64,
    /// The character.
    pub character: Character,
    /// The character as the file names it: a built-in name, or its file's path resolved
    /// against the scenario's folder.
    pub character_name: String,
    /// How the named character was reshaped for `character`: `leg_scale`, `torso_mass_scale`
    /// and `body_scale` ([`Character::reshaped`]; 1 each when the file says nothing).
    pub reshaping: [f64; 3],
    /// The starting gait.
    pub gait: Gait,
    /// The gait as the file names it, the same way.
    pub gait_name: String,
    /// Control and physics step (s).
    pub time_step: f64,
    /// Physics sub-steps per step.
    pub substeps: u32,
    /// Servo (implicit PD) or torque (explicit PD).
    pub control: ControlMode,
    /// Forward speed given to every link at t = 0 (m/s).
    pub initial_speed: f64,
    /// Where the character starts (m).
    pub start_x: f64,
    /// Seed for anything random.
    pub seed: u64,
    /// Time between samples in the report (s).
    pub sample_interval: f64,
    /// The ground.
    pub terrain: Terrain,
    /// Ground friction (dimensionless).
    pub friction: f64,
    /// Pushes.
    pub pushes: Vec<Push>,
    /// Balls.
    pub balls: Vec<Ball>,
    /// Commands, in time order.
    pub commands: Vec<Command>,
}

impl Scenario {
    /// Reads and checks a scenario file; characters and gaits named by path are found relative
    /// to the file's folder.
    pub fn from_file(path: &Path) -> Result<Scenario, LoadError> {
        let text = read_text(path, MAX_FILE_BYTES)?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Scenario::from_toml(&path.display().to_string(), &text, &base)
    }

    /// Parses and checks scenario text; `file` names it in errors, `base` resolves paths.
    pub fn from_toml(file: &str, text: &str, base: &Path) -> Result<Scenario, LoadError> {
        let value: toml::Table = datafile::parse_toml(file, text)?;
        Scenario::from_table(file, value, base)
    }

    /// Checks a parsed TOML table (used by sweeps, which edit one key before checking).
    pub fn from_table(file: &str, table: toml::Table, base: &Path) -> Result<Scenario, LoadError> {
        let raw: RawScenario = serde_path_to_error::deserialize(toml::Value::Table(table))
            .map_err(|e| {
                let path = e.path().to_string();
                let key = if path.is_empty() || path == "." {
                    "(file)".to_string()
                } else {
                    path
                };
                LoadError::new(file, key, e.inner().to_string())
            })?;
        build(file, raw, base)
    }
}

fn build(file: &str, raw: RawScenario, base: &Path) -> Result<Scenario, LoadError> {
    let c = Checker { file };
    let wrap = |key: &str, e: LoadError| {
        LoadError::new(file, key, format!("{}: {}: {}", e.file, e.key, e.message))
    };
    let duration = c.positive("duration", raw.duration, "s")?;
    if duration > 24.0 * 3600.0 {
        return Err(c.error(
            "duration",
            format!("{duration} s is more than a day of simulation"),
        ));
    }
    let character = Character::load(&raw.character, base).map_err(|e| wrap("character", e))?;
    // `reshaped` checks each factor (0.5 to 2) and names it: the key of this file.
    let [leg_scale, torso_mass_scale, body_scale] =
        [raw.leg_scale, raw.torso_mass_scale, raw.body_scale].map(|v| v.unwrap_or(1.0));
    let character = character
        .reshaped(leg_scale, torso_mass_scale, body_scale)
        .map_err(|e| c.error(&e.key, e.message))?;
    let gait = Gait::load(&raw.gait, &character.name, base).map_err(|e| wrap("gait", e))?;
    simbicon::Controller::new(&character, gait.clone(), ControlMode::Servo)
        .map_err(|e| wrap("gait", e))?;
    let time_step = c.positive("time_step", raw.time_step.unwrap_or(DEFAULT_TIME_STEP), "s")?;
    if time_step > 0.05 {
        return Err(c.error(
            "time_step",
            format!("{time_step} s is too coarse to control a character (at most 0.05 s)"),
        ));
    }
    let substeps = match raw.substeps {
        None => DEFAULT_SUBSTEPS,
        Some(n) if (1..=64).contains(&n) => n as u32,
        Some(n) => return Err(c.error("substeps", format!("must be 1 to 64, got {n}"))),
    };
    let control = match raw.control {
        None | Some(RawControl::Servo) => ControlMode::Servo,
        Some(RawControl::Torque) => ControlMode::Torque,
    };
    let initial_speed = c.finite(
        "initial_speed",
        raw.initial_speed.unwrap_or(gait.initial_speed),
    )?;
    let start_x = c.finite("start_x", raw.start_x.unwrap_or(0.0))?;
    let seed = match raw.seed {
        None => 0,
        Some(s) if s >= 0 => s as u64,
        Some(s) => return Err(c.error("seed", format!("must be >= 0, got {s}"))),
    };
    let sample_interval = c.positive("sample_interval", raw.sample_interval.unwrap_or(0.1), "s")?;
    let (terrain, friction) = match raw.terrain.as_ref() {
        None => (Terrain::Flat, 1.0),
        Some(t) => build_terrain(&c, "terrain", t)?,
    };
    let mut pushes = Vec::with_capacity(raw.push.len());
    for (i, p) in raw.push.iter().enumerate() {
        let key = |k: &str| format!("push[{i}].{k}");
        let link = match &p.body {
            None => character.push_link,
            Some(name) => character.link_index(name).ok_or_else(|| {
                c.error(
                    key("body"),
                    format!("character {:?} has no link {name:?}", character.name),
                )
            })?,
        };
        let state = match p.state {
            None => None,
            Some(s) if s >= 0 && (s as usize) < gait.states.len() => Some(s as usize),
            Some(s) => {
                return Err(c.error(
                    key("state"),
                    format!(
                        "gait {:?} has states 0 to {}, got {s}",
                        gait.name,
                        gait.states.len() - 1
                    ),
                ));
            }
        };
        pushes.push(Push {
            time: c.non_negative(&key("time"), p.time, "s")?,
            state,
            delay: c.non_negative(&key("delay"), p.delay.unwrap_or(0.0), "s")?,
            force: c.point(&key("force"), p.force)?,
            duration: c.positive(&key("duration"), p.duration, "s")?,
            link,
            point: c.point(&key("point"), p.point.unwrap_or([0.0, 0.0]))?,
        });
    }
    let mut balls = Vec::with_capacity(raw.ball.len());
    for (i, b) in raw.ball.iter().enumerate() {
        let key = |k: &str| format!("ball[{i}].{k}");
        let radius = c.positive(&key("radius"), b.radius, "m")?;
        if radius > 5.0 {
            return Err(c.error(
                key("radius"),
                format!("{radius} m is not a ball to throw (at most 5 m)"),
            ));
        }
        balls.push(Ball {
            time: c.non_negative(&key("time"), b.time, "s")?,
            radius,
            mass: c.positive(&key("mass"), b.mass, "kg")?,
            offset: c.point(&key("offset"), b.offset)?,
            velocity: c.point(&key("velocity"), b.velocity)?,
        });
    }
    let mut commands = Vec::with_capacity(raw.command.len());
    for (i, cmd) in raw.command.iter().enumerate() {
        let key = |k: &str| format!("command[{i}].{k}");
        let gait = match &cmd.gait {
            None => None,
            Some(g) => {
                let gait =
                    Gait::load(g, &character.name, base).map_err(|e| wrap(&key("gait"), e))?;
                simbicon::Controller::new(&character, gait.clone(), ControlMode::Servo)
                    .map_err(|e| wrap(&key("gait"), e))?;
                Some(gait)
            }
        };
        let speed = match cmd.speed {
            None => None,
            Some(s) => Some(c.finite(&key("speed"), s)?),
        };
        if gait.is_none() && speed.is_none() {
            return Err(c.error(
                format!("command[{i}]"),
                "a command needs a gait, a speed, or both",
            ));
        }
        commands.push(Command {
            time: c.non_negative(&key("time"), cmd.time, "s")?,
            gait,
            speed,
        });
    }
    commands.sort_by(|a, b| a.time.total_cmp(&b.time));
    // Names as written; a file's path made to work from anywhere.
    let named = |n: &str| {
        if n.ends_with(".toml") {
            base.join(n).display().to_string()
        } else {
            n.to_string()
        }
    };
    Ok(Scenario {
        source: file.to_string(),
        duration,
        character,
        character_name: named(&raw.character),
        reshaping: [leg_scale, torso_mass_scale, body_scale],
        gait,
        gait_name: named(&raw.gait),
        time_step,
        substeps,
        control,
        initial_speed,
        start_x,
        seed,
        sample_interval,
        terrain,
        friction,
        pushes,
        balls,
        commands,
    })
}

fn build_terrain(c: &Checker, prefix: &str, t: &RawTerrain) -> Result<(Terrain, f64), LoadError> {
    let key = |name: &str| format!("{prefix}.{name}");
    let need = |name: &str, v: Option<f64>| -> Result<f64, LoadError> {
        let v = v.ok_or_else(|| c.error(key(name), "is required for this terrain kind"))?;
        c.finite(&key(name), v)
    };
    let friction = c.non_negative(&key("friction"), t.friction.unwrap_or(1.0), "")?;
    // Keys that do not belong to the kind are errors, not silently ignored.
    let given: [(&str, bool); 9] = [
        ("start", t.start.is_some()),
        ("angle_deg", t.angle_deg.is_some()),
        ("height", t.height.is_some()),
        ("rise", t.rise.is_some()),
        ("run", t.run.is_some()),
        ("count", t.count.is_some()),
        ("max_height", t.max_height.is_some()),
        ("min_length", t.min_length.is_some()),
        ("max_length", t.max_length.is_some()),
    ];
    let allowed: &[&str] = match t.kind {
        RawKind::Flat => &[],
        RawKind::Slope => &["start", "angle_deg"],
        RawKind::Step => &["start", "height"],
        RawKind::Stairs => &["start", "rise", "run", "count"],
        RawKind::Random => &["start", "max_height", "min_length", "max_length"],
    };
    if let Some((k, _)) = given.iter().find(|(k, g)| *g && !allowed.contains(k)) {
        return Err(c.error(key(k), "does not apply to this terrain kind"));
    }
    let start = || need("start", t.start);
    let terrain = match t.kind {
        RawKind::Flat => Terrain::Flat,
        RawKind::Slope => {
            let angle_deg = need("angle_deg", t.angle_deg)?;
            if angle_deg.abs() >= 45.0 {
                return Err(c.error(
                    key("angle_deg"),
                    format!("{angle_deg} degrees: slopes must be under 45 degrees"),
                ));
            }
            Terrain::Slope {
                start: start()?,
                angle_deg,
            }
        }
        RawKind::Step => Terrain::Step {
            start: start()?,
            height: need("height", t.height)?,
        },
        RawKind::Stairs => {
            let count = match t.count {
                Some(n) if (1..=1000).contains(&n) => n as usize,
                Some(n) => {
                    return Err(c.error(key("count"), format!("must be 1 to 1000, got {n}")));
                }
                None => return Err(c.error(key("count"), "is required for stairs")),
            };
            Terrain::Stairs {
                start: start()?,
                rise: need("rise", t.rise)?,
                run: c.positive(&key("run"), need("run", t.run)?, "m")?,
                count,
            }
        }
        RawKind::Random => {
            let min_length =
                c.positive(&key("min_length"), need("min_length", t.min_length)?, "m")?;
            let max_length =
                c.positive(&key("max_length"), need("max_length", t.max_length)?, "m")?;
            if max_length < min_length {
                return Err(c.error(
                    key("max_length"),
                    format!("{max_length} m is shorter than min_length {min_length} m"),
                ));
            }
            Terrain::Random {
                start: start()?,
                max_height: c.non_negative(
                    &key("max_height"),
                    need("max_height", t.max_height)?,
                    "m",
                )?,
                min_length,
                max_length,
            }
        }
    };
    Ok((terrain, friction))
}

impl Terrain {
    /// Checks a terrain table laid out as a scenario file's `[terrain]` (kind, the kind's keys,
    /// friction); `key` names the table in errors, e.g. `settings.terrain`. Returns the terrain
    /// and the ground friction (dimensionless).
    pub fn from_table(
        file: &str,
        key: &str,
        table: toml::Table,
    ) -> Result<(Terrain, f64), LoadError> {
        let raw: RawTerrain =
            serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
                let path = e.path().to_string();
                let at = if path.is_empty() || path == "." {
                    key.to_string()
                } else {
                    format!("{key}.{path}")
                };
                LoadError::new(file, at, e.inner().to_string())
            })?;
        build_terrain(&Checker { file }, key, &raw)
    }

    /// The terrain and the ground friction as a table in the layout [`Terrain::from_table`]
    /// reads (and a scenario file's `[terrain]` holds).
    #[must_use]
    pub fn to_table(&self, friction: f64) -> toml::Table {
        let mut t = toml::Table::new();
        let mut put = |k: &str, v: toml::Value| {
            t.insert(k.to_string(), v);
        };
        let kind = match *self {
            Terrain::Flat => "flat",
            Terrain::Slope { start, angle_deg } => {
                put("start", start.into());
                put("angle_deg", angle_deg.into());
                "slope"
            }
            Terrain::Step { start, height } => {
                put("start", start.into());
                put("height", height.into());
                "step"
            }
            Terrain::Stairs {
                start,
                rise,
                run,
                count,
            } => {
                put("start", start.into());
                put("rise", rise.into());
                put("run", run.into());
                put("count", (count as i64).into());
                "stairs"
            }
            Terrain::Random {
                start,
                max_height,
                min_length,
                max_length,
            } => {
                put("start", start.into());
                put("max_height", max_height.into());
                put("min_length", min_length.into());
                put("max_length", max_length.into());
                "random"
            }
        };
        put("kind", kind.into());
        put("friction", friction.into());
        t
    }
}
