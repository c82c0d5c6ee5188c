//! `biped2d`: the user's entry point.
//!
//! Until the viewer and the scenario runner exist, this prints usage and runs a short headless
//! demo: each built-in character walks 10 s with its walk gait, and the figures are printed.

use std::process::ExitCode;

use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Event, Gait, SpawnOptions, Walker};

const USAGE: &str = "biped2d: physics-based 2D biped walking

usage: biped2d            run a short headless walking demo (the viewer is not built yet)
       biped2d --help     this text

The viewer and the scenario runner are in progress; see README.md.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    if !args.is_empty() {
        eprintln!("biped2d: unknown arguments {args:?}\n\n{USAGE}");
        return ExitCode::from(2);
    }
    println!("{USAGE}\n");
    for name in ["biped7", "human16"] {
        match demo(name) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("biped2d: demo failed: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}

/// Walks `character` for 10 s at 240 Hz x 2 sub-steps and describes the result.
fn demo(character: &str) -> Result<String, simbicon::Error> {
    let mut world = World::new(WorldDef {
        substeps: 2,
        ..WorldDef::default()
    })?;
    samples::flat_ground(&mut world, 100.0, 1.0)?;
    let body = Character::builtin(character)?;
    let gait = Gait::builtin_for(character, "walk")?;
    let mut walker = Walker::spawn(
        &mut world,
        &body,
        gait,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )?;
    let start = std::time::Instant::now();
    let dt = 1.0 / 240.0;
    let mut strikes = 0;
    let mut fell = None;
    for _ in 0..2400 {
        for event in walker.step(&mut world, dt)? {
            match event {
                Event::FootStrike { .. } => strikes += 1,
                Event::Fell { time } => fell = Some(*time),
                Event::StateChanged { .. } => {}
            }
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let (com, _) = walker.biped().center_of_mass(&world)?;
    let outcome = match fell {
        Some(t) => format!("fell at {t:.2} s"),
        None => "no fall".to_string(),
    };
    Ok(format!(
        "{character:8} walk, 10 s: {:5.2} m at {:4.2} m/s, {strikes} foot strikes, {outcome}; {:.0}x real time",
        com.x,
        com.x / world.time(),
        world.time() / wall
    ))
}
