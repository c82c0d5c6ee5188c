//! Runs a scenario headless and reports what happened.

use std::collections::BTreeMap;

use glam::DVec2;
use physics2d::{BodyDef, Circle, Shape, World, samples};
use serde::Serialize;
use simbicon::{Event, Walker};

use crate::Error;
use crate::file::Scenario;
use crate::stage::Stage;

/// One sample of the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Whole-body centre of mass (m).
    pub com: [f64; 2],
    /// Its velocity (m/s).
    pub com_velocity: [f64; 2],
    /// The gait's name.
    pub gait: String,
    /// The gait's state index.
    pub state: usize,
    /// Whether the character has fallen by now.
    pub fallen: bool,
    /// Every joint's angle (rad, child minus parent), by the character's joint names.
    pub joints: BTreeMap<String, f64>,
    /// World angle of the character's push link, its torso (rad, counter-clockwise; 0
    /// upright, as the link is described; continuous, not wrapped: a tumble passes pi).
    pub torso_angle: f64,
}

/// What a run did. Serialises to the JSON that `biped2d simulate --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Whether the character fell.
    pub fell: bool,
    /// When it fell (s).
    pub fall_time: Option<f64>,
    /// Horizontal centre-of-mass travel until the end or the fall (m).
    pub distance: f64,
    /// `distance` over the same span (m/s).
    pub mean_speed: f64,
    /// Foot strikes.
    pub steps: usize,
    /// Mean horizontal distance between successive foot strikes (m).
    pub mean_step_length: Option<f64>,
    /// Mean time between successive foot strikes (s).
    pub mean_step_time: Option<f64>,
    /// Sum of |joint torque x joint rate| dt over the span, divided by m g distance.
    pub cost_of_transport: Option<f64>,
    /// Largest separation of any joint's two anchors seen (m).
    pub max_joint_error: f64,
    /// Share of the time until the end or the fall with neither foot on the ground (0..=1):
    /// a walk's is 0, a run's its flight phases.
    pub flight_fraction: f64,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall-clock time of the run (s); the only field that varies between identical runs.
    pub wall_time: f64,
    /// `sim_time / wall_time`.
    pub realtime_factor: f64,
    /// The gait running at the end.
    pub final_gait: String,
    /// Notes about the run (e.g. a speed command the gait does not take).
    pub warnings: Vec<String>,
    /// One entry per sample interval.
    pub samples: Vec<Sample>,
}

/// How to run.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RunOptions {
    /// End the run at the first fall (push maps and sweeps only need the verdict).
    pub stop_at_fall: bool,
    /// Leave the samples out of the report.
    pub no_samples: bool,
}

/// Runs `scenario` to its end (or the fall, with `stop_at_fall`).
pub fn run(scenario: &Scenario, options: RunOptions) -> Result<Report, Error> {
    run_observed(scenario, options, &mut |_, _| Ok(()))
}

/// Like [`run`], calling `observe(world, walker)` after every step (for drawing).
pub fn run_observed(
    scenario: &Scenario,
    options: RunOptions,
    observe: &mut dyn FnMut(&World, &Walker) -> Result<(), Error>,
) -> Result<Report, Error> {
    let start_wall = std::time::Instant::now();
    let s = scenario;
    let Stage {
        mut world,
        mut walker,
        ..
    } = s.stage()?;
    let total_mass = s.character.total_mass();
    let gravity = world.gravity().length();
    let (start_com, _) = walker.biped().center_of_mass(&world)?;

    // Push schedule: (start time or None while waiting for the state, armed).
    let mut push_start: Vec<Option<f64>> = s
        .pushes
        .iter()
        .map(|p| {
            if p.state.is_none() {
                Some(p.time + p.delay)
            } else {
                None
            }
        })
        .collect();
    let mut balls_done = vec![false; s.balls.len()];
    let mut next_command = 0;
    let mut warnings = Vec::new();
    let mut strikes: Vec<(f64, f64)> = Vec::new();
    let mut fall_time = None;
    let mut energy = 0.0;
    let mut flight_time = 0.0;
    let mut max_joint_error: f64 = 0.0;
    let mut samples = Vec::new();
    let mut next_sample = 0.0;
    let mut end_com = start_com;
    let steps = (s.duration / s.time_step).round() as usize;
    let mut gait_name = s.gait.name.clone();
    for _ in 0..steps {
        let t = world.time();
        // Samples at 0, dt, 2 dt, ...
        if !options.no_samples && t + 1e-9 >= next_sample {
            let (com, vel) = walker.biped().center_of_mass(&world)?;
            let biped = walker.biped();
            let mut joints = BTreeMap::new();
            for (joint, &id) in biped.character().joints.iter().zip(biped.joints()) {
                joints.insert(joint.name.clone(), world.revolute_angle(id)?);
            }
            samples.push(Sample {
                t,
                com: [com.x, com.y],
                com_velocity: [vel.x, vel.y],
                gait: walker.controller().gait().name.clone(),
                state: walker.controller().state(),
                fallen: fall_time.is_some(),
                joints,
                torso_angle: world.body_angle(biped.push_body())?,
            });
            next_sample += s.sample_interval;
        }
        while next_command < s.commands.len() && s.commands[next_command].time <= t + 1e-9 {
            let cmd = &s.commands[next_command];
            if let Some(g) = &cmd.gait {
                gait_name = g.name.clone();
                walker.set_gait(g.clone())?;
            }
            if let Some(speed) = cmd.speed
                && !walker.controller_mut().set_desired_speed(speed)
            {
                warnings.push(format!(
                    "t = {:.3} s: gait {:?} takes no speed command; speed {speed} m/s ignored",
                    cmd.time, gait_name
                ));
            }
            next_command += 1;
        }
        for (p, start) in s.pushes.iter().zip(&push_start) {
            if let Some(start) = *start
                && t + 1e-9 >= start
                && t < start + p.duration - 1e-9
            {
                let body = walker.biped().bodies()[p.link];
                let xf = world.body_transform(body)?;
                let center = world.body_center(body)?;
                let point = center + xf.q.rotate(p.point);
                world.apply_force(body, p.force, point)?;
            }
        }
        for (b, done) in s.balls.iter().zip(balls_done.iter_mut()) {
            if !*done && t + 1e-9 >= b.time {
                *done = true;
                let (com, _) = walker.biped().center_of_mass(&world)?;
                samples::body_with_mass(
                    &mut world,
                    &BodyDef {
                        position: com + b.offset,
                        linear_velocity: b.velocity,
                        ..BodyDef::default()
                    },
                    Shape::Circle(Circle {
                        center: DVec2::ZERO,
                        radius: b.radius,
                    }),
                    b.mass,
                )?;
            }
        }
        let events = walker.step(&mut world, s.time_step)?;
        for e in events {
            match *e {
                Event::FootStrike { time, ankle, .. } => strikes.push((time, ankle.x)),
                Event::Fell { time } => {
                    if fall_time.is_none() {
                        fall_time = Some(time);
                    }
                }
                Event::StateChanged { time, to, .. } => {
                    for (p, start) in s.pushes.iter().zip(push_start.iter_mut()) {
                        if start.is_none() && p.state == Some(to) && time + 1e-9 >= p.time {
                            *start = Some(time + p.delay);
                        }
                    }
                }
            }
        }
        observe(&world, &walker)?;
        max_joint_error = max_joint_error.max(walker.max_joint_separation(&world)?);
        if fall_time.is_none() {
            if walker.foot_contacts() == [false, false] {
                flight_time += s.time_step;
            }
            energy += walker.mechanical_power(&world)? * s.time_step;
            end_com = walker.biped().center_of_mass(&world)?.0;
        }
        if fall_time.is_some() && options.stop_at_fall {
            break;
        }
    }
    let sim_time = world.time();
    let span = fall_time.unwrap_or(sim_time);
    let distance = end_com.x - start_com.x;
    let strikes_in_span: Vec<_> = strikes
        .iter()
        .filter(|(t, _)| *t <= span + 1e-9)
        .copied()
        .collect();
    let n = strikes_in_span.len();
    let (mean_step_length, mean_step_time) = if n >= 2 {
        let first = strikes_in_span[0];
        let last = strikes_in_span[n - 1];
        (
            Some((last.1 - first.1) / (n - 1) as f64),
            Some((last.0 - first.0) / (n - 1) as f64),
        )
    } else {
        (None, None)
    };
    let wall_time = start_wall.elapsed().as_secs_f64();
    Ok(Report {
        fell: fall_time.is_some(),
        fall_time,
        distance,
        mean_speed: if span > 0.0 { distance / span } else { 0.0 },
        steps: n,
        mean_step_length,
        mean_step_time,
        cost_of_transport: (distance.abs() > 0.1)
            .then(|| energy / (total_mass * gravity * distance.abs())),
        max_joint_error,
        flight_fraction: if span > 0.0 { flight_time / span } else { 0.0 },
        sim_time,
        wall_time,
        realtime_factor: if wall_time > 0.0 {
            sim_time / wall_time
        } else {
            f64::INFINITY
        },
        final_gait: walker.controller().gait().name.clone(),
        warnings,
        samples,
    })
}
