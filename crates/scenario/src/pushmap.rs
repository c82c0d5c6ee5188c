//! Push maps: the largest horizontal push a walker survives, per push duration, moment in the
//! step and direction.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;
use simbicon::EndCondition;

use crate::file::{Push, Scenario};
use crate::run::{RunOptions, run};
use crate::{Error, Progress};

/// How to sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PushMapOptions {
    /// Push durations (s).
    pub durations: Vec<f64>,
    /// Moments per state: pushes start at `k / phases` of state 0's duration after it begins.
    pub phases: usize,
    /// Force step of the sweep (N).
    pub force_step: f64,
    /// Largest force tried (N).
    pub max_force: f64,
    /// Seconds after the push's end the walker must stay up.
    pub survive: f64,
    /// Earliest push time (s): the first entry into state 0 after it.
    pub time: f64,
    /// Where the push acts: a point in the pushed link's frame, from its centre of mass (m).
    /// The authors' demo was measured at the top of the torso, 0.24 m above biped7's torso
    /// centre (0.127 m above human16's thorax centre).
    pub point: glam::DVec2,
}

/// The horizontal pushes the authors' SIMBICON demo survived while walking, pushed at the top of
/// the torso: (push duration s, smallest and largest force N over the moments of the step and
/// both directions), measured by running it on its own biped (biped7's body).
pub const DEMO_PUSHES: [(f64, f64, f64); 3] = [
    (0.1, 500.0, 850.0),
    (0.2, 280.0, 440.0),
    (0.4, 210.0, 210.0),
];

/// The demo's pushes for a push of `duration` (s) on a body of `mass` (kg), scaled by mass from
/// the demo's biped (the same impulse per kilogram): (smallest, largest) force (N).
#[must_use]
pub fn demo_pushes(duration: f64, mass: f64) -> Option<(f64, f64)> {
    let demo_mass = simbicon::Character::builtin("biped7").ok()?.total_mass();
    DEMO_PUSHES
        .iter()
        .find(|(d, _, _)| (d - duration).abs() < 1e-9)
        .map(|&(_, lo, hi)| (lo * mass / demo_mass, hi * mass / demo_mass))
}

impl Default for PushMapOptions {
    fn default() -> Self {
        PushMapOptions {
            durations: vec![0.1, 0.2, 0.4],
            phases: 6,
            force_step: 25.0,
            max_force: 2000.0,
            survive: 10.0,
            time: 4.0,
            point: glam::DVec2::ZERO,
        }
    }
}

/// One cell of the map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// Push duration (s).
    pub duration: f64,
    /// Phase index (0-based).
    pub phase: usize,
    /// Delay after state 0 begins (s).
    pub delay: f64,
    /// +1 forwards, -1 backwards.
    pub direction: i32,
    /// Largest force survived in the sweep (N); 0 if none.
    pub largest_survived: f64,
    /// Smallest force that toppled the walker (N), if any.
    pub first_fall: Option<f64>,
}

/// A push map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PushMap {
    /// Character name.
    pub character: String,
    /// Gait name.
    pub gait: String,
    /// Total mass (kg), to compare characters by impulse per kilogram.
    pub mass: f64,
    /// The pushed link's name.
    pub link: String,
    /// Where it was pushed: a point in its frame, from its centre of mass (m).
    pub point: [f64; 2],
    /// The cells, durations outermost, then phases, then directions.
    pub cells: Vec<Cell>,
    /// Simulations run.
    pub runs: usize,
    /// Wall time (s).
    pub wall_time: f64,
}

/// Sweeps every cell's force from `force_step` to `max_force` (survival is not monotone, so
/// every force is tried), in parallel over all cores.
pub fn push_map(base: &Scenario, options: &PushMapOptions) -> Result<PushMap, Error> {
    push_map_with_progress(base, options, &|_, _| {})
}

/// One run of a push map: a push of `force` (N) for `duration` (s) at moment `phase` of state 0,
/// forwards (`direction` 1) or backwards (-1). The runs of a map are independent; run them
/// anywhere (threads, other processes, other machines) with [`push_map_run`] and put the
/// answers back in order with [`push_map_assemble`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PushMapJob {
    /// Push duration (s).
    pub duration: f64,
    /// Moment index in state 0.
    pub phase: usize,
    /// +1 forwards, -1 backwards.
    pub direction: i32,
    /// Force (N).
    pub force: f64,
}

fn state_time(base: &Scenario) -> f64 {
    match base.gait.states[0].end {
        EndCondition::Time(d) | EndCondition::TimeOrContact(d) => d,
        EndCondition::Contact | EndCondition::Never => 0.3,
    }
}

fn forces(options: &PushMapOptions) -> Vec<f64> {
    (1..)
        .map(|k| k as f64 * options.force_step)
        .take_while(|f| *f <= options.max_force + 1e-9)
        .collect()
}

/// Every run of the map, durations outermost, then phases, directions and forces.
#[must_use]
pub fn push_map_jobs(options: &PushMapOptions) -> Vec<PushMapJob> {
    let forces = forces(options);
    let mut jobs = Vec::new();
    for &duration in &options.durations {
        for phase in 0..options.phases {
            for direction in [1, -1] {
                for &force in &forces {
                    jobs.push(PushMapJob {
                        duration,
                        phase,
                        direction,
                        force,
                    });
                }
            }
        }
    }
    jobs
}

/// Runs one job; returns whether the walker survived it.
pub fn push_map_run(
    base: &Scenario,
    options: &PushMapOptions,
    job: &PushMapJob,
) -> Result<bool, Error> {
    let mut s = base.clone();
    s.pushes = vec![Push {
        time: options.time,
        state: Some(0),
        delay: state_time(base) * job.phase as f64 / options.phases as f64,
        force: glam::DVec2::new(f64::from(job.direction) * job.force, 0.0),
        duration: job.duration,
        link: s.character.push_link,
        point: options.point,
    }];
    s.balls.clear();
    // State 0 recurs every stride (about a second); leave room to reach it.
    s.duration = options.time + 1.5 + job.duration + options.survive;
    let report = run(
        &s,
        RunOptions {
            stop_at_fall: true,
            no_samples: true,
        },
    )?;
    Ok(!report.fell)
}

/// The map from the answers of [`push_map_jobs`]' runs, in their order; `wall_time` (s) is
/// what the runs took.
pub fn push_map_assemble(
    base: &Scenario,
    options: &PushMapOptions,
    survived: &[bool],
    wall_time: f64,
) -> Result<PushMap, Error> {
    let forces = forces(options);
    let expected = options.durations.len() * options.phases * 2 * forces.len();
    if survived.len() != expected {
        return Err(Error::Output(format!(
            "a push map of these options has {expected} runs, got {} answers",
            survived.len()
        )));
    }
    let mut cells = Vec::new();
    let mut answers = survived.iter();
    for &duration in &options.durations {
        for phase in 0..options.phases {
            for direction in [1, -1] {
                let mut largest = 0.0;
                let mut first_fall = None;
                for (&force, &up) in forces.iter().zip(answers.by_ref()) {
                    if up {
                        largest = force;
                    } else if first_fall.is_none() {
                        first_fall = Some(force);
                    }
                }
                cells.push(Cell {
                    duration,
                    phase,
                    delay: state_time(base) * phase as f64 / options.phases as f64,
                    direction,
                    largest_survived: largest,
                    first_fall,
                });
            }
        }
    }
    Ok(PushMap {
        character: base.character.name.clone(),
        gait: base.gait.name.clone(),
        mass: base.character.total_mass(),
        link: base.character.links[base.character.push_link].name.clone(),
        point: [options.point.x, options.point.y],
        cells,
        runs: expected,
        wall_time,
    })
}

/// [`push_map`], calling `progress(done, total)` after each of its runs (from any thread).
pub fn push_map_with_progress(
    base: &Scenario,
    options: &PushMapOptions,
    progress: Progress<'_>,
) -> Result<PushMap, Error> {
    let start = std::time::Instant::now();
    let jobs = push_map_jobs(options);
    let done = AtomicUsize::new(0);
    let total = jobs.len();
    let survived = jobs
        .par_iter()
        .map(|job| {
            let up = push_map_run(base, options, job)?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(up)
        })
        .collect::<Result<Vec<bool>, Error>>()?;
    push_map_assemble(base, options, &survived, start.elapsed().as_secs_f64())
}

impl PushMap {
    /// A readable table: one row per duration and direction, one column per phase (N).
    #[must_use]
    pub fn table(&self) -> String {
        let mut durations: Vec<f64> = self.cells.iter().map(|c| c.duration).collect();
        durations.dedup();
        let phases = self
            .cells
            .iter()
            .map(|c| c.phase)
            .max()
            .map_or(0, |p| p + 1);
        let mut out = format!(
            "push map: {} {}, pushed at ({}, {}) m in the {}'s frame: largest horizontal push \
             survived (N) by moment in state 0\n",
            self.character, self.gait, self.point[0], self.point[1], self.link
        );
        out.push_str("duration  direction ");
        for p in 0..phases {
            let delay = self
                .cells
                .iter()
                .find(|c| c.phase == p)
                .map_or(0.0, |c| c.delay);
            out.push_str(&format!(" {:>7}", format!("+{delay:.2}s")));
        }
        out.push('\n');
        for d in durations {
            for dir in [1, -1] {
                out.push_str(&format!(
                    "{d:>6.2} s  {:<9} ",
                    if dir > 0 { "forwards" } else { "backwards" }
                ));
                for p in 0..phases {
                    let f = self
                        .cells
                        .iter()
                        .find(|c| c.duration == d && c.phase == p && c.direction == dir)
                        .map_or(0.0, |c| c.largest_survived);
                    out.push_str(&format!(" {f:>7.0}"));
                }
                if let Some((lo, hi)) = demo_pushes(d, self.mass) {
                    out.push_str(&format!("   demo {lo:.0}-{hi:.0}"));
                }
                out.push('\n');
            }
        }
        out.push_str(&format!(
            "demo: the authors' SIMBICON demo at the top of the torso, scaled to {:.1} kg\n",
            self.mass
        ));
        out.push_str(&format!("{} runs in {:.1} s\n", self.runs, self.wall_time));
        out
    }
}
