//! Abuse: the world survives and recovers. Each test does something a user of the viewer can
//! do (or worse) to a walking human16 at the default step, then checks that nothing became NaN,
//! that the joints are back together one second later (`GAP_AFTER`), and that the world keeps
//! stepping.

use glam::DVec2;
use physics2d::{
    BodyDef, BodyId, Circle, DragJointDef, Polygon, Shape, ShapeDef, World, WorldDef, samples,
};
use simbicon::{Character, ControlMode, Gait, SpawnOptions, Walker};

const DT: f64 = scenario::DEFAULT_TIME_STEP;

/// Largest joint gap allowed one second after the abuse ends (m); a servo-held link in normal
/// walking stays below 0.005 m.
const GAP_AFTER: f64 = 0.02;

/// A world with flat ground, at the default sub-steps.
fn flat_world() -> World {
    let mut world = World::new(WorldDef {
        substeps: scenario::DEFAULT_SUBSTEPS,
        ..WorldDef::default()
    })
    .expect("world");
    samples::flat_ground(&mut world, 200.0, 1.0).expect("ground");
    world
}

fn spawn_human(world: &mut World) -> Walker {
    let human = Character::builtin("human16").expect("human16");
    let walk = Gait::builtin_for("human16", "walk").expect("walk");
    Walker::spawn(
        world,
        &human,
        walk,
        ControlMode::Servo,
        &SpawnOptions::default(),
    )
    .expect("spawn")
}

fn walking_human() -> (World, Walker) {
    let mut world = flat_world();
    let walker = spawn_human(&mut world);
    (world, walker)
}

fn run(world: &mut World, walker: &mut Walker, seconds: f64) {
    for _ in 0..(seconds / DT).round() as usize {
        walker.step(world, DT).expect("the world steps on");
        assert!(!world.has_non_finite(), "NaN at t = {}", world.time());
    }
}

/// One more second, then the joints must be together and every body finite and slower than
/// the engine's speed cap.
fn recovers(world: &mut World, walker: &mut Walker, what: &str) -> f64 {
    run(world, walker, 1.0);
    let gap = walker.max_joint_separation(world).expect("gap");
    assert!(
        gap <= GAP_AFTER,
        "{what}: joint gap {gap} m one second later"
    );
    let cap = world.def().max_linear_speed;
    for b in world.body_ids().collect::<Vec<_>>() {
        let v = world.linear_velocity(b).expect("body").length();
        assert!(v <= cap * (1.0 + 1e-12), "{what}: a body moves at {v} m/s");
    }
    gap
}

fn ball(world: &mut World, at: DVec2, velocity: DVec2, radius: f64, mass: f64) -> BodyId {
    samples::body_with_mass(
        world,
        &BodyDef {
            position: at,
            linear_velocity: velocity,
            ..BodyDef::default()
        },
        Shape::Circle(Circle {
            center: DVec2::ZERO,
            radius,
        }),
        mass,
    )
    .expect("ball")
}

#[test]
fn a_hand_dragged_at_100_m_per_s_and_let_go() {
    let (mut world, mut walker) = walking_human();
    run(&mut world, &mut walker, 2.0);
    let hand = walker.biped().body("left_hand").expect("hand");
    let start = world.body_position(hand).expect("hand");
    let drag = world
        .create_drag_joint(&DragJointDef {
            body: hand,
            local_anchor: DVec2::ZERO,
            target: start,
            hertz: 5.0,
            damping_ratio: 0.7,
            max_force: 1000.0 * 70.0,
        })
        .expect("drag");
    // The mouse flies up and back at 100 m/s for 0.3 s.
    let steps = (0.3 / DT).round() as usize;
    for i in 0..steps {
        let t = i as f64 * DT;
        let target = start + DVec2::new(-100.0 * t, 100.0 * t);
        world.set_drag_target(drag, target).expect("target");
        walker.step(&mut world, DT).expect("step");
        assert!(!world.has_non_finite());
    }
    world.destroy_joint(drag).expect("let go");
    recovers(&mut world, &mut walker, "hand drag");
}

#[test]
fn a_ball_of_1000_times_a_hand_lands_on_the_character() {
    let (mut world, mut walker) = walking_human();
    run(&mut world, &mut walker, 2.0);
    let (com, _) = walker.biped().center_of_mass(&world).expect("com");
    let hand_mass = world
        .body_mass(walker.biped().body("left_hand").expect("hand"))
        .expect("mass");
    ball(
        &mut world,
        com + DVec2::new(0.0, 2.5),
        DVec2::ZERO,
        0.3,
        1000.0 * hand_mass,
    );
    run(&mut world, &mut walker, 2.0);
    recovers(&mut world, &mut walker, "1000:1 ball");
}

/// A walking human16 spawned with a 40 kg crate (0.4 m square) centred at `(x, 0.95)` m, its
/// pelvis height; returns the crate after `seconds`.
fn spawn_overlapping_a_crate(x: f64, seconds: f64) -> (World, Walker, BodyId) {
    let mut world = flat_world();
    let crate_body = samples::body_with_mass(
        &mut world,
        &BodyDef {
            position: DVec2::new(x, 0.95),
            ..BodyDef::default()
        },
        Shape::Polygon(Polygon::make_box(0.2, 0.2).expect("box")),
        40.0,
    )
    .expect("crate");
    let mut walker = spawn_human(&mut world);
    run(&mut world, &mut walker, seconds);
    (world, walker, crate_body)
}

#[test]
fn spawning_the_character_overlapping_a_box() {
    // The crate overlaps the back (x = -0.25) or the front (x = 0.3) by about 8 cm.
    for x in [-0.25, 0.3] {
        let (mut world, mut walker, crate_body) = spawn_overlapping_a_crate(x, 1.0);
        // Overlap is resolved at the push-out speed cap (3 m/s), not by an explosion.
        let v = world.linear_velocity(crate_body).expect("crate").length();
        assert!(v < 3.0, "x = {x}: the crate flies off at {v} m/s");
        recovers(&mut world, &mut walker, "overlapping spawn");
        assert!(world.max_penetration() < 0.01);
    }
}

/// A crate spawned right through the middle of the character (it overlaps pelvis, thighs,
/// forearms and hands at once) is pushed out from both sides: it stays wedged, carried along
/// 6 cm deep, with the joints around it stretched about 0.1 m. This is the stated bound for
/// that case (Box2D behaves the same: soft contacts and soft joints balance); nothing blows up
/// and the world steps on.
#[test]
fn a_box_spawned_through_the_character_stays_wedged_within_bounds() {
    let (mut world, mut walker, _) = spawn_overlapping_a_crate(0.1, 3.0);
    let gap = walker.max_joint_separation(&world).expect("gap");
    assert!(gap < 0.12, "joint gap {gap} m");
    assert!(
        world.max_penetration() < 0.08,
        "{}",
        world.max_penetration()
    );
    run(&mut world, &mut walker, 2.0);
}

#[test]
fn a_10000_newton_push() {
    let (mut world, mut walker) = walking_human();
    run(&mut world, &mut walker, 2.0);
    let torso = walker.biped().push_body();
    for _ in 0..(0.2 / DT).round() as usize {
        world
            .apply_force_to_center(torso, DVec2::new(10_000.0, 0.0))
            .expect("force");
        walker.step(&mut world, DT).expect("step");
        assert!(!world.has_non_finite());
    }
    // 2000 N s launches the 70 kg human at about 28 m/s: it flies and tumbles for some seconds,
    // each impact opening its joints for a moment. Once it lies still they must be together.
    let mut seconds = 0.0;
    while walker_speed(&world, &walker) > 0.2 {
        run(&mut world, &mut walker, 0.5);
        seconds += 0.5;
        assert!(seconds < 15.0, "still moving 15 s after the push");
    }
    recovers(&mut world, &mut walker, "10 kN push");
}

/// Fastest link of the walker (m/s).
fn walker_speed(world: &World, walker: &Walker) -> f64 {
    walker
        .biped()
        .bodies()
        .iter()
        .map(|&b| world.linear_velocity(b).expect("body").length())
        .fold(0.0, f64::max)
}

#[test]
fn a_200_m_per_s_bullet_hits_the_character_and_cannot_go_through_the_ground() {
    let (mut world, mut walker) = walking_human();
    run(&mut world, &mut walker, 2.0);
    let (com, _) = walker.biped().center_of_mass(&world).expect("com");
    let at_torso = ball(
        &mut world,
        com + DVec2::new(3.0, 0.3),
        DVec2::new(-200.0, 0.0),
        0.02,
        0.05,
    );
    let at_ground = ball(
        &mut world,
        com + DVec2::new(2.0, 3.0),
        DVec2::new(0.0, -200.0),
        0.02,
        0.05,
    );
    run(&mut world, &mut walker, 0.5);
    let y = world.body_position(at_ground).expect("bullet").y;
    assert!(
        y > -0.01,
        "the downward bullet went through the ground: y = {y} m"
    );
    assert!(world.body_position(at_torso).expect("bullet").is_finite());
    recovers(&mut world, &mut walker, "200 m/s bullet");
}

/// 300 balls and boxes thrown at once, left lying for 3 s, then taken away: one second later
/// the joints are together. (While the walker still walks among them, stepping on a 5 kg ball
/// 3 cm across stretches a joint by up to 3 cm for a moment, with or without shock propagation;
/// measured with them lying there, this test passed only when the walker had fallen and lay
/// still.)
#[test]
fn three_hundred_bodies_thrown_at_once() {
    let (mut world, mut walker) = walking_human();
    run(&mut world, &mut walker, 2.0);
    let (com, _) = walker.biped().center_of_mass(&world).expect("com");
    let mut rng = scenario::Rng::new(7);
    let mut thrown = Vec::with_capacity(300);
    for i in 0..300 {
        let at = com + DVec2::new(rng.range(-3.0, 3.0), rng.range(0.5, 6.0));
        let v = DVec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
        if i % 2 == 0 {
            thrown.push(ball(
                &mut world,
                at,
                v,
                rng.range(0.03, 0.15),
                rng.range(0.1, 5.0),
            ));
        } else {
            let b = world
                .create_body(&BodyDef {
                    position: at,
                    linear_velocity: v,
                    angular_velocity: rng.range(-30.0, 30.0),
                    ..BodyDef::default()
                })
                .expect("box");
            thrown.push(b);
            let half = rng.range(0.03, 0.12);
            world
                .create_shape(
                    b,
                    &ShapeDef::default(),
                    Shape::Polygon(Polygon::make_box(half, half).expect("box")),
                )
                .expect("shape");
        }
    }
    run(&mut world, &mut walker, 3.0);
    for b in thrown {
        world.destroy_body(b).expect("thrown body");
    }
    recovers(&mut world, &mut walker, "300 bodies");
}

#[test]
fn speeds_are_capped_as_box2d_does() {
    let mut world = World::new(WorldDef::default()).expect("world");
    let b = ball(&mut world, DVec2::ZERO, DVec2::ZERO, 0.1, 1.0);
    world
        .set_linear_velocity(b, DVec2::new(1e5, -1e5))
        .expect("velocity");
    world.set_angular_velocity(b, 1e6).expect("spin");
    let dt = 1.0 / 60.0;
    world.step(dt).expect("step");
    let v = world.linear_velocity(b).expect("v").length();
    assert!(v <= world.def().max_linear_speed * (1.0 + 1e-12), "{v}");
    // At most a quarter turn per sub-step.
    let w = world.angular_velocity(b).expect("w").abs();
    let h = dt / f64::from(world.def().substeps);
    assert!(w * h <= 0.25 * std::f64::consts::PI + 1e-12, "{w} rad/s");
}
