//! Builds a world with flat ground, spawns human16 with its walk, steps 10 s at 240 Hz and
//! prints the centre of mass once a second.
//!
//! Run with `cargo run --release -p simbicon --example walk`.

use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Event, Gait, SpawnOptions, Walker};

fn main() -> Result<(), simbicon::Error> {
    let mut world = World::new(WorldDef {
        substeps: 2,
        ..WorldDef::default()
    })?;
    samples::flat_ground(&mut world, 100.0, 1.0)?;
    let human = Character::builtin("human16")?;
    let walk = Gait::builtin_for("human16", "walk")?;
    let mut walker = Walker::spawn(
        &mut world,
        &human,
        walk,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )?;
    let dt = 1.0 / 240.0;
    let mut strikes = 0;
    for step in 1..=2400 {
        for event in walker.step(&mut world, dt)? {
            match event {
                Event::FootStrike { .. } => strikes += 1,
                Event::Fell { time } => println!("fell at {time:.2} s"),
                Event::StateChanged { .. } => {}
            }
        }
        if step % 240 == 0 {
            let (com, velocity) = walker.biped().center_of_mass(&world)?;
            println!(
                "t = {:4.1} s  centre of mass ({:6.2}, {:4.2}) m  speed {:4.2} m/s  state {}  steps {strikes}",
                world.time(),
                com.x,
                com.y,
                velocity.x,
                walker.controller().state()
            );
        }
    }
    Ok(())
}
