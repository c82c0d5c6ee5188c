//! A fixed workload for profilers:
//! `valgrind --tool=callgrind target/release/examples/profile SCENE [hz] [substeps] [steps]
//! [warmup]` with SCENE one of `ragdoll` (1 ragdoll, the default), `ragdolls` (100; `ragdolls:N`
//! for N side by side, to see how the cost grows with the count), `pyramid`
//! (base 100), `grid` (100 x 100), `pile` (20 ragdolls in a box), `chain` (ball and chain, 40
//! links): the scenes of `cargo bench`; defaults 2000 Hz x 1 for ragdolls, 60 Hz x 4 otherwise.
//! Instruction counts are repeatable on a noisy machine, unlike wall time.
//!
//! `warmup` steps (default 0) run first: `--collect-atstart=no --toggle-collect=profile::measured`
//! counts only the `steps` after them, the settled scene that `cargo bench` times. Prints the
//! state hash, and the wall time per measured step on stderr.

use glam::DVec2;
use physics2d::samples::Scene;
use physics2d::{World, WorldDef};

/// The steps a profiler looks at (`--toggle-collect=profile::measured` leaves the warm-up out).
#[inline(never)]
fn measured(world: &mut World, dt: f64, steps: usize) -> Result<(), physics2d::PhysicsError> {
    for _ in 0..steps {
        world.step(dt)?;
    }
    Ok(())
}

fn main() -> Result<(), physics2d::PhysicsError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_name = args.first().map_or("ragdoll", String::as_str);
    let (scene_name, count) = match scene_name.split_once(':') {
        Some((name, count)) => match count.parse::<usize>() {
            Ok(count) if count > 0 && name == "ragdolls" => (name, count),
            _ => {
                eprintln!("profile: `{scene_name}`: only `ragdolls:N` takes a count, N 1 or more");
                std::process::exit(2);
            }
        },
        None => (scene_name, 100),
    };
    let mut scene = Scene::default();
    let (hz, substeps, steps) = match scene_name {
        "ragdolls" => {
            scene.ragdoll_row(count, 1.5);
            (2000.0, 1.0, 200.0)
        }
        "pyramid" => {
            scene.box_ground(0.0, 80.0, 0.6);
            scene.pyramid(DVec2::ZERO, 100, 0.5, 0.0);
            (60.0, 4.0, 30.0)
        }
        "grid" => {
            scene.joint_grid(DVec2::ZERO, 100);
            (60.0, 4.0, 30.0)
        }
        "pile" => {
            scene.ragdoll_pile(20);
            (60.0, 4.0, 600.0)
        }
        "chain" => {
            scene.ball_and_chain(DVec2::new(0.0, 50.0), 40);
            (60.0, 4.0, 6000.0)
        }
        _ => {
            scene.ragdoll_row(1, 1.5);
            (2000.0, 1.0, 20000.0)
        }
    };
    let number = |i: usize, default: f64| {
        args.get(i)
            .and_then(|a| a.parse::<f64>().ok())
            .unwrap_or(default)
    };
    let (hz, substeps, steps) = (number(1, hz), number(2, substeps), number(3, steps));
    let mut world = World::new(WorldDef {
        substeps: substeps as u32,
        ..WorldDef::default()
    })?;
    scene.build(&mut world)?;
    let dt = 1.0 / hz;
    let warmup = number(4, 0.0);
    for _ in 0..warmup as usize {
        world.step(dt)?;
    }
    let start = std::time::Instant::now();
    measured(&mut world, dt, steps as usize)?;
    let elapsed = start.elapsed().as_secs_f64();
    eprintln!("{:.3} us per measured step", 1e6 * elapsed / steps.max(1.0));
    println!("{:016x}", world.state_hash());
    Ok(())
}
