//! A fixed walking workload for profilers: human16 walking with its default gait on flat
//! ground, controller and physics together, as `cargo bench -- walk_human16` times it.
//!
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect=profile_walk::measured
//! target/release/examples/profile_walk [hz] [substeps] [seconds]` (defaults 240 Hz x 2, 20 s,
//! after 2 s of settling that the toggle leaves out). Prints the state hash, and the wall time
//! per measured step on stderr.

use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};

/// The steps a profiler looks at.
#[inline(never)]
fn measured(
    world: &mut World,
    walker: &mut Walker,
    dt: f64,
    steps: usize,
) -> Result<usize, simbicon::Error> {
    let mut events = 0;
    for _ in 0..steps {
        events += walker.step(world, dt)?.len();
    }
    Ok(events)
}

fn main() -> Result<(), simbicon::Error> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let hz = args.first().copied().unwrap_or(240.0);
    let substeps = args.get(1).copied().unwrap_or(2.0) as u32;
    let seconds = args.get(2).copied().unwrap_or(20.0);
    let mut world = World::new(WorldDef {
        substeps,
        ..WorldDef::default()
    })?;
    samples::flat_ground(&mut world, 100_000.0, 1.0)?;
    let human = Character::builtin("human16")?;
    let walk = Gait::builtin_for("human16", "walk")?;
    let mut walker = Walker::spawn(
        &mut world,
        &human,
        walk,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )?;
    let dt = 1.0 / hz;
    for _ in 0..(2.0 * hz).round() as usize {
        walker.step(&mut world, dt)?;
    }
    let steps = (seconds * hz).round() as usize;
    let start = std::time::Instant::now();
    let events = measured(&mut world, &mut walker, dt, steps)?;
    let elapsed = start.elapsed().as_secs_f64();
    eprintln!(
        "{:.3} us per measured step, {:.0}x real time, {events} events, fell: {}",
        1e6 * elapsed / steps.max(1) as f64,
        seconds / elapsed,
        walker.has_fallen()
    );
    println!("{:016x}", world.state_hash());
    Ok(())
}
