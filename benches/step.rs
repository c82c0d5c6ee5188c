//! Criterion benchmarks of `World::step` on the shared scenes of `physics2d::samples`.
//!
//! Each scene is built once, warmed up for 1 s of simulated time, then `step` is timed; the
//! world keeps evolving while it is measured (ragdolls that topple come to rest on the ground).
//! Run with `cargo bench`; BENCHMARKS.md holds the figures of the last recorded run.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::DVec2;
use physics2d::samples;
use physics2d::{World, WorldDef};

fn world(substeps: u32) -> World {
    World::new(WorldDef {
        substeps,
        ..WorldDef::default()
    })
    .expect("world")
}

fn warm(world: &mut World, dt: f64) {
    for _ in 0..(1.0 / dt).round() as usize {
        world.step(dt).expect("step");
    }
}

fn ragdolls(c: &mut Criterion) {
    let mut group = c.benchmark_group("ragdoll_hold_pose");
    for (count, hz, substeps) in [
        (1, 2000.0, 1),
        (1, 480.0, 1),
        (1, 60.0, 4),
        (10, 60.0, 4),
        (100, 60.0, 4),
    ] {
        let dt = 1.0 / hz;
        let mut w = world(substeps);
        samples::ragdoll_row(&mut w, count, 1.5).expect("scene");
        warm(&mut w, dt);
        let id = BenchmarkId::from_parameter(format!("{count}x_{hz}hz_{substeps}sub"));
        group.bench_function(id, |b| b.iter(|| w.step(dt).expect("step")));
    }
    group.finish();
}

fn pyramid(c: &mut Criterion) {
    let mut w = world(4);
    samples::box_ground(&mut w, 0.0, 40.0, 0.6).expect("ground");
    samples::pyramid(&mut w, DVec2::ZERO, 20, 0.5, 0.0).expect("pyramid");
    warm(&mut w, 1.0 / 60.0);
    c.bench_function("pyramid_20_60hz_4sub", |b| {
        b.iter(|| w.step(1.0 / 60.0).expect("step"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = ragdolls, pyramid
}
criterion_main!(benches);
