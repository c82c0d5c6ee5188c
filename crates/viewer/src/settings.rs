//! What a simulation is built from: the character, the gait, the ground and the stepping.

use scenario::{Scenario, Terrain};
use simbicon::ControlMode;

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
    /// Desired forward speed (m/s) for gaits that take one; `None` runs each gait at its
    /// cruise speed ([`simbicon::SpeedTracking::cruise`]) until a speed is asked for.
    pub desired_speed: Option<f64>,
    /// Leg length factor (0.5..=2; see `Character::scaled`).
    pub leg_scale: f64,
    /// Torso (root link) mass factor (0.5..=2).
    pub torso_mass_scale: f64,
    /// Size factor of the whole body (0.5..=2; see `Character::scaled_body`).
    pub body_scale: f64,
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
            desired_speed: None,
            leg_scale: 1.0,
            torso_mass_scale: 1.0,
            body_scale: 1.0,
        }
    }
}

impl Settings {
    /// The settings as a scenario file of `duration` seconds (TOML), to open later with
    /// `biped2d view` or run with `biped2d simulate`.
    pub fn to_scenario_toml(&self, duration: f64) -> Result<String, String> {
        let mut t = toml::Table::new();
        t.insert("duration".into(), duration.into());
        t.insert("character".into(), self.character.clone().into());
        t.insert("gait".into(), self.gait.clone().into());
        for (key, v) in [
            ("leg_scale", self.leg_scale),
            ("torso_mass_scale", self.torso_mass_scale),
            ("body_scale", self.body_scale),
        ] {
            if v != 1.0 {
                t.insert(key.into(), v.into());
            }
        }
        t.insert("time_step".into(), self.time_step.into());
        t.insert("substeps".into(), i64::from(self.substeps).into());
        t.insert("control".into(), control_name(self.control).into());
        t.insert("seed".into(), seed_value(self.seed)?.into());
        t.insert(
            "terrain".into(),
            self.terrain.to_table(self.friction).into(),
        );
        let text = toml::to_string(&t).map_err(|e| e.to_string())?;
        Ok(format!("# Saved by the biped2d viewer.\n{text}"))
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
            desired_speed: None,
            leg_scale: s.reshaping[0],
            torso_mass_scale: s.reshaping[1],
            body_scale: s.reshaping[2],
        }
    }
}

/// A control mode as the files name it.
#[must_use]
fn control_name(mode: ControlMode) -> &'static str {
    match mode {
        ControlMode::Servo => "servo",
        ControlMode::Torque => "torque",
    }
}

/// A seed as a TOML integer (signed 64-bit: files take seeds below 2^63).
pub(crate) fn seed_value(seed: u64) -> Result<i64, String> {
    i64::try_from(seed).map_err(|_| format!("seed {seed} is not below 2^63, as files need"))
}
