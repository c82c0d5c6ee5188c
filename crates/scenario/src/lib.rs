//! # scenario
//!
//! Scenario files for biped2d and the headless runner behind `biped2d simulate`, `pushmap` and
//! `sweep`. A scenario names a character, a gait, the terrain, and what happens when (pushes,
//! thrown balls, gait commands); [`run`] simulates it and returns a [`Report`].
//!
//! Units are SI (m, kg, s, N, rad; slope angles in degrees where the key says `_deg`).
//! The format is documented key by key in `scenarios/README.md` at the repository root.
//!
//! ```
//! let text = r#"
//! duration = 3.0
//! character = "biped7"
//! gait = "walk"
//! "#;
//! let s = scenario::Scenario::from_toml("demo.toml", text, std::path::Path::new("."))?;
//! let report = scenario::run(&s, scenario::RunOptions::default())?;
//! assert!(!report.fell && report.distance > 1.0);
//! # Ok::<(), scenario::Error>(())
//! ```

#![forbid(unsafe_code)]

mod error;
mod file;
mod pushmap;
mod run;
mod stage;
mod sweep;
mod terrain;

pub use error::Error;
pub use file::{Ball, Command, DEFAULT_SUBSTEPS, DEFAULT_TIME_STEP, Push, Scenario};
pub use pushmap::{
    Cell, DEMO_PUSHES, PushMap, PushMapJob, PushMapOptions, demo_pushes, push_map,
    push_map_assemble, push_map_jobs, push_map_run, push_map_with_progress,
};
pub use run::{Report, RunOptions, Sample, run, run_observed};
pub use stage::{Stage, StageDef};
pub use sweep::{
    Sweep, SweepPoint, set_key, sweep, sweep_point, sweep_scenario, sweep_values,
    sweep_with_progress,
};
pub use terrain::{Rng, Terrain, build_ground, height_at};

/// A progress report of many runs: called with (runs done, runs in all) after each, from any
/// of the threads that run them.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// How far the generated terrain reaches each side of the start (m) for a run of `duration` (s).
#[must_use]
pub fn terrain_reach(duration: f64) -> f64 {
    duration * 4.0 + 30.0
}
