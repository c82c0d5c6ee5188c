//! `cargo bench`: the physics step of physics2d beside rapier2d and Box2D v3 on equal work, and
//! human16 walking (controller and physics together).
//!
//! Every scene is one `physics2d::samples::Scene` built in every engine (`engines.rs` holds the
//! settings that make the work equal; BENCHMARKS.md writes them down). Each engine first runs
//! the scene for 2 s of simulated time while its quality figures are recorded (peak joint gap,
//! deepest penetration, mean servo tracking error), which are printed as a table; then
//! criterion times `step` over the next 0.5 s of the scene (`STRETCH_TIME`, `Stretch`), the same
//! stretch for every engine, each going back to its start (untimed) as often as criterion needs.
//! Filter as usual: `cargo bench -- pyramid`.

mod box2d;
mod engines;

use std::time::{Duration, Instant};

use box2d::Box2d;
use criterion::Criterion;
use engines::{Engine, Gauge, Ours, Quality, Rapier, Stepping, measure};
use glam::DVec2;
use physics2d::samples::Scene;
use physics2d::{World, WorldDef, samples};
use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};
use std::hint::black_box;

/// One benchmark scene.
struct Case {
    name: String,
    scene: Scene,
    stepping: Stepping,
}

fn case(name: &str, scene: Scene, hz: f64, substeps: u32) -> Case {
    let stepping = Stepping {
        dt: 1.0 / hz,
        substeps,
    };
    Case {
        name: format!("{name}/{hz}hz_x{substeps}"),
        scene,
        stepping,
    }
}

fn ragdolls(count: usize) -> Scene {
    let mut s = Scene::default();
    s.ragdoll_row(count, 1.5);
    s
}

/// `scene` mirrored left to right, so that it is built from right to left: its bodies'
/// positions, angles and velocities (its shapes must be symmetric, like boxes, and it must have
/// no joints).
fn mirrored(mut scene: Scene) -> Scene {
    assert!(scene.joints.is_empty(), "mirrored: joints are not mirrored");
    for b in &mut scene.bodies {
        b.position.x = -b.position.x;
        b.angle = -b.angle;
        b.velocity.x = -b.velocity.x;
    }
    scene
}

fn cases() -> Vec<Case> {
    let mut pile = Scene::default();
    pile.ragdoll_pile(20);
    let mut pyramid = Scene::default();
    pyramid.box_ground(0.0, 80.0, 0.6);
    pyramid.pyramid(DVec2::ZERO, 100, 0.5, 0.0);
    let mut grid = Scene::default();
    grid.joint_grid(DVec2::ZERO, 100);
    let mut chain = Scene::default();
    chain.ball_and_chain(DVec2::new(0.0, 50.0), 40);
    vec![
        case("ragdoll_1", ragdolls(1), 2000.0, 1),
        case("ragdoll_1", ragdolls(1), 480.0, 1),
        case("ragdoll_1", ragdolls(1), 60.0, 4),
        case("ragdoll_10", ragdolls(10), 2000.0, 1),
        case("ragdoll_10", ragdolls(10), 60.0, 4),
        case("ragdoll_100", ragdolls(100), 2000.0, 1),
        case("ragdoll_100", ragdolls(100), 60.0, 4),
        case("ragdoll_pile_20", pile, 60.0, 4),
        case("pyramid_100", pyramid.clone(), 60.0, 4),
        case("pyramid_100_mirrored", mirrored(pyramid), 60.0, 4),
        case("joint_grid_100", grid, 60.0, 4),
        case("ball_and_chain_40", chain, 60.0, 4),
    ]
}

/// Simulated time each engine runs, recording quality, before it is timed (s).
const QUALITY_TIME: f64 = 2.0;

/// The stretch of simulated time that is timed, from the end of the quality run (s). Both
/// engines are timed over the same stretch of their scene: criterion runs an engine for as
/// many steps as fit in its time budget, and the faster one would otherwise be timed further
/// into the scene (where the ragdolls have fallen, say, with four times the contacts).
const STRETCH_TIME: f64 = 0.5;

/// An engine timed over one stretch of its scene, `steps` steps from where it stood when the
/// stretch was made, again and again: each time it reaches the stretch's end it goes back to
/// the start, untimed, and takes the first step untimed too (the step after a restore is the
/// one that grows scratch buffers the restore did not copy); so `steps - 1` steps of each pass
/// are timed. Criterion calls the routine many times (warm-up, then every sample); the
/// stretch carries on across the calls.
struct Stretch<'a, E: Engine> {
    engine: &'a mut E,
    start: E::State,
    steps: usize,
    /// Steps into the stretch; at its end when made, so the first pass starts with a restore.
    at: usize,
}

impl<'a, E: Engine> Stretch<'a, E> {
    fn new(engine: &'a mut E, steps: usize) -> Self {
        assert!(steps >= 2, "a stretch of {steps} steps");
        let start = engine.save();
        Stretch {
            engine,
            start,
            steps,
            at: steps,
        }
    }

    /// Steps `iters` timed steps along the stretch; their time.
    fn run(&mut self, iters: u64) -> Duration {
        let mut total = Duration::ZERO;
        let mut left = iters;
        while left > 0 {
            if self.at == self.steps {
                self.engine.restore(&self.start);
                self.engine.step();
                self.at = 1;
            }
            let n = ((self.steps - self.at) as u64).min(left);
            let clock = Instant::now();
            for _ in 0..n {
                self.engine.step();
            }
            total += clock.elapsed();
            self.at += n as usize;
            left -= n;
        }
        total
    }
}

/// Whether the command line's filter (criterion's positional argument, read here as a plain
/// substring) selects `name`, so filtered runs skip the other scenes' set-up too.
fn selected(name: &str) -> bool {
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    filters.is_empty() || filters.iter().any(|f| name.contains(f.as_str()))
}

fn fmt_quality(q: &Quality) -> String {
    format!(
        "gap {:8.5} m  pen {:7.4} m  track {:7.4} rad",
        q.joint_gap, q.penetration, q.tracking
    )
}

fn physics(c: &mut Criterion) {
    println!(
        "quality over the first {QUALITY_TIME} s of each scene (physics2d | rapier2d | Box2D):"
    );
    for case in cases().into_iter().filter(|c| selected(&c.name)) {
        let steps = (QUALITY_TIME / case.stepping.dt).round() as usize;
        let mut ours = Ours::new(&case.scene, case.stepping);
        let mut rapier = Rapier::new(&case.scene, case.stepping);
        let mut box2d = Box2d::new(&case.scene, case.stepping);
        let mut gauge = Gauge::new(&case.scene);
        let q_ours = measure(&mut ours, &mut gauge, steps);
        let q_rapier = measure(&mut rapier, &mut gauge, steps);
        let q_box2d = measure(&mut box2d, &mut gauge, steps);
        println!(
            "  {:<32} {} | {} | {}",
            case.name,
            fmt_quality(&q_ours),
            fmt_quality(&q_rapier),
            fmt_quality(&q_box2d)
        );
        let steps = (STRETCH_TIME / case.stepping.dt).round() as usize;
        let mut group = c.benchmark_group(&case.name);
        let mut stretch = Stretch::new(&mut ours, steps);
        group.bench_function("physics2d", |b| b.iter_custom(|n| stretch.run(n)));
        let mut stretch = Stretch::new(&mut rapier, steps);
        group.bench_function("rapier2d", |b| b.iter_custom(|n| stretch.run(n)));
        let mut stretch = Stretch::new(&mut box2d, steps);
        group.bench_function("box2d", |b| b.iter_custom(|n| stretch.run(n)));
        group.finish();
    }
}

/// How far the dynamic bodies of `scene` move while `engine` runs it for `seconds` at
/// `stepping`: the largest movement of a body from its start, and from where it stood after
/// the first second (m).
fn movement(
    engine: &mut impl Engine,
    scene: &Scene,
    stepping: Stepping,
    seconds: f64,
) -> (f64, f64) {
    let dynamic: Vec<usize> = (0..scene.bodies.len())
        .filter(|&i| scene.bodies[i].body_type == physics2d::BodyType::Dynamic)
        .collect();
    let largest = |from: &[(DVec2, f64)], now: &[(DVec2, f64)]| {
        dynamic
            .iter()
            .map(|&i| (now[i].0 - from[i].0).length())
            .fold(0.0, f64::max)
    };
    let start = engine.poses();
    let mut settled = start.clone();
    let (mut from_start, mut after_settling) = (0.0f64, 0.0f64);
    let second = (1.0 / stepping.dt).round() as usize;
    for step in 1..=(seconds / stepping.dt).round() as usize {
        engine.step();
        let now = engine.poses();
        from_start = from_start.max(largest(&start, &now));
        if step == second {
            settled = now;
        } else if step > second {
            after_settling = after_settling.max(largest(&settled, &now));
        }
    }
    (from_start, after_settling)
}

/// The deepest overlap (m) the gauge finds while `engine` runs its scene for `seconds` at
/// `stepping`.
fn deepest_overlap(
    engine: &mut impl Engine,
    scene: &Scene,
    stepping: Stepping,
    seconds: f64,
) -> f64 {
    let mut gauge = Gauge::new(scene);
    let mut deepest: f64 = 0.0;
    for _ in 0..(seconds / stepping.dt).round() as usize {
        engine.step();
        deepest = deepest.max(gauge.penetration(&engine.poses()));
    }
    deepest
}

/// Box2D's mass-ratio samples and a 1000:1 box on a box at the default step, 60 Hz x 4, in
/// each engine: the deepest overlap.
fn mass_ratio_scenes(stepping: Stepping) {
    let mut heavy = Scene::default();
    heavy.heavy_on_light(1000.0);
    let mut hmr1 = Scene::default();
    hmr1.high_mass_ratio_1();
    let mut hmr2 = Scene::default();
    hmr2.high_mass_ratio_2();
    println!("mass ratios at 60 Hz x 4, deepest overlap (physics2d | rapier2d | Box2D):");
    for (name, scene, seconds) in [
        ("1000:1 box on box", heavy, 10.0),
        ("high_mass_ratio_1", hmr1, 10.0),
        ("high_mass_ratio_2", hmr2, 6.0),
    ] {
        let ours = deepest_overlap(&mut Ours::new(&scene, stepping), &scene, stepping, seconds);
        let rapier = deepest_overlap(
            &mut Rapier::new(&scene, stepping),
            &scene,
            stepping,
            seconds,
        );
        let box2d = deepest_overlap(&mut Box2d::new(&scene, stepping), &scene, stepping, seconds);
        println!("  {name:<18} {seconds:2} s: {ours:7.4} m | {rapier:7.4} m | {box2d:7.4} m");
    }
}

/// Box2D's stacking samples (`samples::Scene::vertical_stack`, `card_house`, `arch`) at the
/// default step, 60 Hz x 4, in each engine: how far their bodies move; then the mass-ratio
/// scenes.
fn hard_scenes() {
    let mut stack = Scene::default();
    stack.box_ground(0.0, 20.0, 0.6);
    stack.vertical_stack(DVec2::ZERO, 15);
    let mut cards = Scene::default();
    cards.card_house();
    let mut arch = Scene::default();
    arch.arch();
    let stepping = Stepping {
        dt: 1.0 / 60.0,
        substeps: 4,
    };
    println!(
        "hard scenes at 60 Hz x 4, largest movement of a body from its start / after the first second (physics2d | rapier2d | Box2D):"
    );
    for (name, scene, seconds) in [
        ("vertical_stack_15", stack, 20.0),
        ("card_house", cards, 10.0),
        ("arch", arch, 10.0),
    ] {
        let ours = movement(&mut Ours::new(&scene, stepping), &scene, stepping, seconds);
        let rapier = movement(
            &mut Rapier::new(&scene, stepping),
            &scene,
            stepping,
            seconds,
        );
        let box2d = movement(&mut Box2d::new(&scene, stepping), &scene, stepping, seconds);
        let cell = |(a, b): (f64, f64)| format!("{a:7.4} / {b:7.4} m");
        println!(
            "  {name:<18} {seconds:2} s: {} | {} | {}",
            cell(ours),
            cell(rapier),
            cell(box2d)
        );
    }
    mass_ratio_scenes(stepping);
}

/// human16 walking with its default gait in servo mode on flat ground, `substeps` per `dt`.
fn walker(dt: f64, substeps: u32) -> (World, Walker) {
    let mut world = World::new(WorldDef {
        substeps,
        ..WorldDef::default()
    })
    .expect("world");
    // Long enough for criterion's hundreds of thousands of steps (km of walking).
    samples::flat_ground(&mut world, 100_000.0, 1.0).expect("ground");
    let human = Character::builtin("human16").expect("character");
    let walk = Gait::builtin_for("human16", "walk").expect("gait");
    let mut walker = Walker::spawn(
        &mut world,
        &human,
        walk,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )
    .expect("spawn");
    // Settle into the gait before timing.
    for _ in 0..(2.0 / dt).round() as usize {
        walker.step(&mut world, dt).expect("step");
    }
    (world, walker)
}

/// Steps the walker `steps` times.
#[inline(never)]
fn walk(world: &mut World, w: &mut Walker, dt: f64, steps: usize) {
    for _ in 0..steps {
        black_box(w.step(world, dt).expect("step").len());
    }
}

/// Simulated time per real-time-factor window (s), and the number of windows.
const WINDOW: f64 = 20.0;
const WINDOWS: usize = 5;

fn walking(c: &mut Criterion) {
    let settings = [
        (
            "default_240hz_x2",
            scenario::DEFAULT_TIME_STEP,
            scenario::DEFAULT_SUBSTEPS,
        ),
        ("seed_2000hz_x1", 0.0005, 1),
    ];
    for (name, dt, substeps) in settings {
        if !selected(&format!("walk_human16/{name}")) {
            continue;
        }
        // Real-time factor over five windows of 20 simulated seconds each, timed as wholes
        // (one window is 20 ms of wall time here, and single windows move by 10 % with the
        // machine; criterion's median per step follows).
        let (mut world, mut w) = walker(dt, substeps);
        let steps = (WINDOW / dt).round() as usize;
        let mut factors: Vec<f64> = (0..WINDOWS)
            .map(|_| {
                let start = Instant::now();
                walk(&mut world, &mut w, dt, steps);
                WINDOW / start.elapsed().as_secs_f64()
            })
            .collect();
        let windows: Vec<String> = factors.iter().map(|f| format!("{f:.0}x")).collect();
        factors.sort_by(f64::total_cmp);
        println!(
            "walking human16 {name}: {:.0}x real time, median of {WINDOWS} windows of {WINDOW} s ({}; fell: {})",
            factors[WINDOWS / 2],
            windows.join(", "),
            w.has_fallen()
        );
        let (mut world, mut w) = walker(dt, substeps);
        c.bench_function(&format!("walk_human16/{name}"), |b| {
            b.iter(|| black_box(w.step(&mut world, dt).expect("step").len()))
        });
        println!(
            "walking human16 {name}: after criterion's {:.0} s of walking, fell: {}",
            world.time(),
            w.has_fallen()
        );
    }
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    if selected("hard_scenes") {
        hard_scenes();
    }
    physics(&mut c);
    walking(&mut c);
    c.final_summary();
}
