//! Soak: the viewer's simulation (what a person at the window drives) walking human16 while
//! random pushes, thrown balls and boxes and mouse drags keep coming; after a fall the
//! character is stood up again, as the "Stand up" button does. Nothing may become NaN, joint
//! gaps stay within `MAX_GAP`, the heap stops growing after the first minute (the log of inputs
//! aside), and the whole session, saved and read back, replays to the same state.
//!
//! Ten simulated minutes by default (about a second of wall time, so CI runs the full soak); an
//! hour with a trace of the heap every 30 s:
//! `SOAK_SECONDS=3600 SOAK_TRACE=1 cargo test --release -p viewer --test soak -- --nocapture`.

use std::alloc::System;

use glam::DVec2;
use scenario::Rng;
use stats_alloc::{INSTRUMENTED_SYSTEM, StatsAlloc};
use viewer::{Settings, Sim};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Largest joint gap allowed at any moment (m), pushes, impacts and drags included.
const MAX_GAP: f64 = 0.1;
/// Heap growth allowed between the end of the first minute and the end (bytes).
const MAX_GROWTH: isize = 256 * 1024;

/// Bytes allocated and not yet freed (stats_alloc counts a growing reallocation as allocated
/// bytes and a shrinking one as freed bytes).
fn live_bytes() -> isize {
    let s = GLOBAL.stats();
    s.bytes_allocated as isize - s.bytes_deallocated as isize
}

#[test]
fn soak_walking_under_random_abuse() {
    let seconds: f64 = std::env::var("SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(600.0);
    let mut sim = Sim::new(
        Settings {
            character: "human16".into(),
            ..Settings::default()
        },
        0.0,
    )
    .expect("sim");
    let dt = sim.settings.time_step;
    let steps_per_second = (1.0 / dt).round() as usize;
    let mut rng = Rng::new(2026);
    let (mut falls, mut pushes, mut balls, mut drags) = (0, 0, 0, 0);
    let mut worst_gap: f64 = 0.0;
    let mut baseline = None;
    let mut drag_left = 0usize;
    let mut fallen_for = 0usize;
    for second in 0..seconds as usize {
        if second == 60 {
            baseline = Some(live_bytes() - log_bytes(&sim));
        }
        if std::env::var("SOAK_TRACE").is_ok() && second % 30 == 0 {
            eprintln!(
                "t = {second} s: {} B live, {} bodies",
                live_bytes(),
                sim.world.body_ids().count()
            );
        }
        let (com, _) = sim.center_of_mass();
        if rng.next_f64() < 0.4 {
            let links = sim.walker.biped().character().links.len();
            let link = (rng.next_f64() * links as f64) as usize % links;
            let force = DVec2::new(rng.range(-500.0, 500.0), rng.range(-200.0, 200.0));
            sim.push(link, force, rng.range(0.1, 0.3));
            pushes += 1;
        }
        if rng.next_f64() < 0.4 {
            let from = com + DVec2::new(rng.range(-4.0, 4.0), rng.range(0.5, 3.0));
            let velocity = (com - from).normalize_or_zero() * rng.range(2.0, 15.0);
            if rng.next_f64() < 0.5 {
                sim.throw_ball(from, velocity, rng.range(0.05, 0.2), rng.range(0.2, 5.0))
            } else {
                sim.throw_box(from, velocity, rng.range(0.05, 0.2), rng.range(0.2, 5.0))
            }
            .expect("throw");
            balls += 1;
        }
        if drag_left == 0 && rng.next_f64() < 0.15 {
            let bodies = sim.walker.biped().bodies().to_vec();
            let body = bodies[(rng.next_f64() * bodies.len() as f64) as usize % bodies.len()];
            let at = sim.world.body_center(body).expect("body");
            if sim.begin_drag(at) {
                drag_left = steps_per_second / 2;
                drags += 1;
            }
        }
        for _ in 0..steps_per_second {
            if drag_left > 0 {
                drag_left -= 1;
                let (com, _) = sim.center_of_mass();
                sim.drag_to(com + DVec2::new(rng.range(-1.0, 1.0), rng.range(0.0, 1.5)));
                if drag_left == 0 {
                    sim.end_drag();
                }
            }
            sim.step().expect("the world steps on");
            assert!(!sim.world.has_non_finite(), "NaN at {} s", sim.world.time());
            let gap = sim.walker.max_joint_separation(&sim.world).expect("gap");
            worst_gap = worst_gap.max(gap);
            assert!(
                gap <= MAX_GAP,
                "joint gap {gap} m at {} s",
                sim.world.time()
            );
        }
        if sim.walker.has_fallen() {
            fallen_for += 1;
            if fallen_for >= 2 {
                sim.end_drag();
                drag_left = 0;
                sim.stand_up().expect("stand up");
                falls += 1;
                fallen_for = 0;
            }
        }
    }
    let growth = baseline.map_or(0, |b| live_bytes() - log_bytes(&sim) - b);
    let (inputs, _) = sim.logged_inputs();
    println!(
        "soak {seconds} s: {falls} falls, {pushes} pushes, {balls} throws, {drags} drags, \
         worst joint gap {worst_gap:.4} m, heap growth after the first minute {growth} B \
         besides the log of {inputs} inputs"
    );
    assert!(growth <= MAX_GROWTH, "the heap grew by {growth} bytes");
    // The whole session, saved and read back, replays to the same bits.
    let recording = sim.recording();
    let text = recording.to_toml().expect("the session writes");
    let read = viewer::Recording::from_toml("soak.toml", &text).expect("and reads back");
    assert_eq!(read, recording);
    let mut again = Sim::replay(&read).expect("the session replays");
    assert_eq!(again.step_count, sim.step_count);
    assert_eq!(again.world.state_hash(), sim.world.state_hash());
    assert!(again.take_finished().is_some_and(|f| f.matches()));
}

/// Heap bytes the session's input log holds: the one part of the simulation meant to grow.
fn log_bytes(sim: &Sim) -> isize {
    sim.logged_inputs().1 as isize
}
