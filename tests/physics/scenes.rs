//! Solver2D's quality scenes (../shared/reference/solver.md), with the bounds they must keep.

use glam::DVec2;
use physics2d::samples::{self, RagdollOptions};
use physics2d::{BodyId, Segment, Shape, ShapeDef, World};

use crate::{ball, run, static_body, world};

const DT: f64 = 1.0 / 60.0;

/// Stacks and pyramids run at 60 Hz x 8 sub-steps, where contacts get their full 60 Hz
/// stiffness (see `WorldDef::contact_hertz`).
fn stacking_world() -> World {
    World::new(physics2d::WorldDef {
        substeps: 8,
        ..physics2d::WorldDef::default()
    })
    .expect("world")
}

fn positions(w: &World, bodies: &[BodyId]) -> Vec<DVec2> {
    bodies
        .iter()
        .map(|&b| w.body_position(b).expect("p"))
        .collect()
}

fn largest_drift(w: &World, bodies: &[BodyId], start: &[DVec2]) -> f64 {
    positions(w, bodies)
        .iter()
        .zip(start)
        .map(|(p, s)| (*p - *s).length())
        .fold(0.0, f64::max)
}

/// How `bodies` move in `w`: the largest movement in a first second of settling, then, over
/// `seconds` more, the largest excursion from where they settled and where they end (m).
struct Settling {
    settle: f64,
    excursion: f64,
    drift: f64,
}

fn settle_then_watch(w: &mut World, bodies: &[BodyId], seconds: f64) -> Settling {
    let start = positions(w, bodies);
    run(w, DT, 1.0, |_| {});
    let settled = positions(w, bodies);
    let settle = largest_drift(w, bodies, &start);
    let mut excursion: f64 = 0.0;
    run(w, DT, seconds, |w| {
        excursion = excursion.max(largest_drift(w, bodies, &settled))
    });
    Settling {
        settle,
        excursion,
        drift: largest_drift(w, bodies, &settled),
    }
}

/// Builds the 15-box stack at `origin` in `w`, lets it settle for 1 s (it must sink less than
/// `sink` m into its compliant contacts), then runs `seconds` more, in which no box may end
/// 1 cm from where it settled nor sway 2 cm away (the tall stack rocks slightly on its
/// contacts without creeping).
fn stack_stands(mut w: World, origin: DVec2, seconds: f64, sink: f64) {
    let ground = samples::box_ground(&mut w, origin.x, 20.0, 0.6).expect("ground");
    w.set_transform(ground, DVec2::new(origin.x, origin.y - 1.0), 0.0)
        .expect("move");
    let boxes = samples::vertical_stack(&mut w, origin, 15).expect("stack");
    let Settling {
        settle,
        excursion: sway,
        drift,
    } = settle_then_watch(&mut w, &boxes, seconds);
    eprintln!(
        "vertical stack at {origin}, {} sub-steps: settles {settle:.4} m (contact compression), drifts {drift:.4} m in {seconds} s, sways up to {sway:.4} m",
        w.def().substeps
    );
    assert!(settle < sink, "the stack sank {settle} m while settling");
    assert!(drift < 0.01, "drift {drift} m over 1 cm");
    assert!(sway < 0.02, "sway {sway} m over 2 cm");
}

#[test]
fn vertical_stack_of_15_stands_for_10_s() {
    stack_stands(stacking_world(), DVec2::ZERO, 10.0, 0.04);
}

#[test]
fn far_from_origin_stack_stands() {
    stack_stands(stacking_world(), DVec2::new(1.0e5, -8.0e4), 10.0, 0.04);
}

/// Box2D v3.2's Vertical Stack holds at its default step, 60 Hz x 4 sub-steps; so does ours
/// (a default world: 30 Hz contacts, which compress by 7.2 cm under 15 boxes, as Box2D's do).
/// Kept manifolds keep their anchors between moving bodies for this: with anchors that
/// followed the bodies, the top leaned 0.56 m in these 20 s.
#[test]
fn vertical_stack_of_15_stands_for_20_s_at_the_default_step() {
    for origin in [DVec2::ZERO, DVec2::new(1.0e5, -8.0e4)] {
        stack_stands(world(), origin, 20.0, 0.08);
    }
}

/// Box2D's Arch at the default step: its stones slide 0.31 m in the first second as they close
/// the joints (Box2D's slide as far), then it stands: no body moves 1 cm in the 9 s after.
#[test]
fn the_arch_stands_once_its_joints_have_closed() {
    let mut scene = samples::Scene::default();
    let stones = scene.arch();
    let mut w = world();
    let built = scene.build(&mut w).expect("arch");
    let bodies: Vec<BodyId> = stones.iter().map(|&i| built.bodies[i]).collect();
    let Settling {
        settle,
        excursion: creep,
        ..
    } = settle_then_watch(&mut w, &bodies, 9.0);
    eprintln!("arch: moves {settle:.4} m in the first second, then at most {creep:.4} m in 9 s");
    assert!(
        creep < 0.01,
        "a stone moved {creep} m after the first second"
    );
}

/// Box2D's Card House is built as its sample builds it: 15 pairs of cards at +-25 degrees and
/// 10 flat cards, 2 mm thick.
#[test]
fn the_card_house_is_built_as_box2d_builds_it() {
    let mut scene = samples::Scene::default();
    let cards = scene.card_house();
    let mut w = world();
    let built = scene.build(&mut w).expect("card house");
    assert_eq!(cards.len(), 40);
    let lean = 25f64.to_radians();
    let angle = |i: usize| w.body_angle(built.bodies[i]).expect("card");
    let leaning = cards
        .iter()
        .filter(|&&i| (angle(i).abs() - lean).abs() < 1e-12);
    let flat = cards
        .iter()
        .filter(|&&i| (angle(i) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!((leaning.count(), flat.count()), (30, 10));
}

/// The Card House holds at the default step, as in Box2D (BENCHMARKS.md: Box2D's cards settle
/// 0.032 m, then stand still): the cards settle into their contacts in the first second, then
/// none moves 1 mm in 9 s. It holds because kept manifolds between moving bodies keep their
/// normal and anchors for up to Box2D's 0.05 m (`moving_contact_reuse_distance`); collided
/// again at every millimetre, the top storey's pair opens and the house falls (1.8 m).
#[test]
fn the_card_house_holds_ten_seconds() {
    let mut scene = samples::Scene::default();
    let cards = scene.card_house();
    let mut w = world();
    let built = scene.build(&mut w).expect("card house");
    let bodies: Vec<BodyId> = cards.iter().map(|&i| built.bodies[i]).collect();
    let Settling {
        settle, excursion, ..
    } = settle_then_watch(&mut w, &bodies, 9.0);
    eprintln!("card house: settles {settle:.4} m, then moves at most {excursion:.5} m in 9 s");
    assert!(settle < 0.05, "a card moved {settle} m in the first second");
    assert!(
        excursion < 0.001,
        "a card moved {excursion} m after the first second"
    );
}

#[test]
fn pyramid_of_base_20_stands() {
    let mut w = stacking_world();
    samples::box_ground(&mut w, 0.0, 40.0, 0.6).expect("ground");
    let boxes = samples::pyramid(&mut w, DVec2::ZERO, 20, 0.5, 0.0).expect("pyramid");
    let Settling {
        settle,
        excursion: creep,
        ..
    } = settle_then_watch(&mut w, &boxes, 10.0);
    eprintln!(
        "pyramid 20: settles {settle:.4} m, then moves at most {creep:.4} m in 10 s, penetration {:.4} m",
        w.max_penetration()
    );
    assert!(settle < 0.04, "the pyramid sank {settle} m while settling");
    assert!(creep < 0.01, "a box moved {creep} m: the pyramid creeps");
}

/// The deepest overlap (m) of a base-50 pyramid settling for 3 s at 60 Hz x 4 (the benchmark's
/// step), built left to right, or mirrored (built right to left).
fn pyramid_depth(mirrored: bool) -> f64 {
    let mut scene = samples::Scene::default();
    scene.box_ground(0.0, 40.0, 0.6);
    scene.pyramid(DVec2::ZERO, 50, 0.5, 0.0);
    if mirrored {
        for b in &mut scene.bodies {
            b.position.x = -b.position.x;
        }
    }
    let mut w = world();
    scene.build(&mut w).expect("pyramid");
    let mut deepest: f64 = 0.0;
    run(&mut w, DT, 3.0, |w| {
        deepest = deepest.max(w.max_penetration())
    });
    deepest
}

/// A pyramid settles as deep whichever way it was built. (With a two-point manifold's points
/// solved one after the other, it settled 15 % deeper built left to right: the points' order
/// leaned every box the same way.)
#[test]
fn a_pyramid_settles_the_same_built_either_way() {
    let (forward, mirrored) = (pyramid_depth(false), pyramid_depth(true));
    eprintln!("base-50 pyramid: deepest overlap {forward:.5} m, mirrored {mirrored:.5} m");
    assert!(
        (forward - mirrored).abs() < 0.01 * forward.max(mirrored),
        "{forward} m deep, mirrored {mirrored} m"
    );
}

#[test]
fn heavy_box_does_not_crush_small_ones() {
    let mut w = world();
    samples::box_ground(&mut w, 0.0, 20.0, 0.6).expect("ground");
    let (small, big) = samples::high_mass_ratio(&mut w).expect("scene");
    let mut worst: f64 = 0.0;
    run(&mut w, DT, 6.0, |w| worst = worst.max(w.max_penetration()));
    let big_bottom = w.body_position(big).expect("p").y - 5.0;
    let small_tops: Vec<f64> = small
        .iter()
        .map(|&b| w.body_position(b).expect("p").y + 0.5)
        .collect();
    eprintln!(
        "400:1: big box bottom at {big_bottom:.4} m, small tops {small_tops:?}, worst penetration {worst:.4} m"
    );
    for top in small_tops {
        assert!(
            (top - 1.0).abs() < 0.02,
            "small box squashed into the ground: top at {top}"
        );
        assert!(big_bottom > top - 0.02, "big box sank into a small one");
    }
    assert!(worst < 0.05, "penetration {worst} m");
}

/// A 1000 kg box resting on a 1 kg box, 10 s at the default step: the heavy box sinks less
/// than 5 cm into the light one, which stays on the ground and in place (Box2D's sinks 0.47 m
/// into it, ours without shock propagation 0.92 m: right through).
#[test]
fn a_1000_kg_box_rests_on_a_1_kg_box() {
    let (sink, pressed, moved) = heavy_on_light(true);
    eprintln!(
        "1000:1: the heavy box sank {sink:.4} m into the light one, the light one {pressed:.4} m into the ground and moved {moved:.4} m"
    );
    assert!(
        sink < 0.05,
        "the heavy box sank {sink} m into the light one"
    );
    assert!(
        pressed < 0.01,
        "the light box was pressed {pressed} m into the ground"
    );
    assert!(moved < 0.01, "the light box moved {moved} m");
}

/// `WorldDef::enable_shock_propagation` off: the heavy box sinks through, as in Box2D.
#[test]
fn without_shock_propagation_the_1000_kg_box_sinks_through() {
    let (sink, ..) = heavy_on_light(false);
    assert!(sink > 0.5, "sank only {sink} m");
}

/// A 1000 kg box on a 1 kg box for 10 s at the default step, with shock propagation `on` or
/// off: how far (m) the heavy box sank into the light one and the light one into the ground at
/// worst, and how far the light one moved.
fn heavy_on_light(on: bool) -> (f64, f64, f64) {
    let mut scene = samples::Scene::default();
    let (light, heavy) = scene.heavy_on_light(1000.0);
    let mut w = World::new(physics2d::WorldDef {
        enable_shock_propagation: on,
        ..physics2d::WorldDef::default()
    })
    .expect("world");
    let built = scene.build(&mut w).expect("scene");
    let (light, heavy) = (built.bodies[light], built.bodies[heavy]);
    let (mut sink, mut pressed): (f64, f64) = (0.0, 0.0);
    run(&mut w, DT, 10.0, |w| {
        let (l, h) = (
            w.body_position(light).expect("p"),
            w.body_position(heavy).expect("p"),
        );
        sink = sink.max(1.0 - (h.y - l.y));
        pressed = pressed.max(0.5 - l.y);
    });
    let moved = (w.body_position(light).expect("p") - DVec2::new(0.0, 0.5)).length();
    (sink, pressed, moved)
}

/// Box2D's High Mass Ratio 2: a 400 kg box dropped 15 m onto two 1 kg boxes overlaps them by
/// less than 10 cm on impact (Box2D 0.79 m, ours without shock propagation 0.94 m), and rests on
/// them 1 m above the ground.
#[test]
fn high_mass_ratio_2_lands_on_its_small_boxes() {
    let mut scene = samples::Scene::default();
    let (small, big) = scene.high_mass_ratio_2();
    let mut w = world();
    let built = scene.build(&mut w).expect("scene");
    let mut worst: f64 = 0.0;
    run(&mut w, DT, 6.0, |w| worst = worst.max(w.max_penetration()));
    let bottom = w.body_position(built.bodies[big]).expect("p").y - 10.0;
    let tops = small.map(|i| w.body_position(built.bodies[i]).expect("p").y + 0.5);
    eprintln!(
        "high mass ratio 2: deepest overlap {worst:.4} m, big box bottom at {bottom:.4} m, small tops {tops:?}"
    );
    assert!(worst < 0.1, "overlapped {worst} m");
    for top in tops {
        assert!(
            (top - 1.0).abs() < 0.01,
            "a small box was pressed down to {top} m"
        );
        assert!(
            (bottom - top).abs() < 0.01,
            "the big box rests at {bottom} m on a top at {top} m"
        );
    }
}

/// Held out (the shock pass was made on the two scenes above): Box2D's High Mass Ratio 1,
/// three pyramids capped by boxes 100, 200 and 300 times as heavy dropped 2 m: no overlap
/// reaches 10 cm (0.155 m without shock propagation) and the heavy boxes end where they landed,
/// on top (within 5 cm of 19 m; 18.8-18.9 m without).
#[test]
fn pyramids_capped_by_heavy_boxes_hold_them() {
    let mut scene = samples::Scene::default();
    let heavy = scene.high_mass_ratio_1();
    let mut w = world();
    let built = scene.build(&mut w).expect("scene");
    let mut worst: f64 = 0.0;
    run(&mut w, DT, 10.0, |w| worst = worst.max(w.max_penetration()));
    let heights = heavy.map(|i| w.body_position(built.bodies[i]).expect("p").y);
    eprintln!("high mass ratio 1: deepest overlap {worst:.4} m, heavy boxes at {heights:?} m");
    assert!(worst < 0.1, "overlapped {worst} m");
    for y in heights {
        assert!(
            (y - 19.0).abs() < 0.05,
            "a heavy box ended at {y} m, not on its pyramid"
        );
    }
}

#[test]
fn overlapped_pyramid_recovers_without_exploding() {
    let mut w = world();
    samples::box_ground(&mut w, 0.0, 20.0, 0.6).expect("ground");
    // 25% overlapped: neighbours 0.75 box-widths apart.
    let boxes = samples::pyramid(&mut w, DVec2::ZERO, 5, 0.5, -0.25).expect("pyramid");
    let start = positions(&w, &boxes);
    let mut fastest: f64 = 0.0;
    run(&mut w, DT, 4.0, |w| {
        for &b in &boxes {
            fastest = fastest.max(w.linear_velocity(b).expect("v").length());
        }
    });
    let penetration = w.max_penetration();
    let spread = largest_drift(&w, &boxes, &start);
    let resting = boxes
        .iter()
        .map(|&b| w.linear_velocity(b).expect("v").length())
        .fold(0.0, f64::max);
    eprintln!(
        "overlap recovery: fastest box {fastest:.3} m/s, furthest moved {spread:.3} m, penetration after 4 s {penetration:.4} m, fastest at 4 s {resting:.4} m/s"
    );
    // Push-out is capped at 3 m/s per contact; a box squeezed by several may briefly go faster.
    assert!(fastest < 8.0, "boxes flew apart at {fastest} m/s");
    assert!(spread < 2.0, "a box was thrown {spread} m");
    assert!(penetration < 0.02, "still overlapped by {penetration} m");
    assert!(resting < 0.05, "still moving at {resting} m/s after 4 s");
}

#[test]
fn ball_and_chain_keeps_joint_gap_bounded() {
    let mut w = world();
    let (_, joints, _) = samples::ball_and_chain(&mut w, DVec2::new(0.0, 50.0), 40).expect("scene");
    let mut worst: f64 = 0.0;
    run(&mut w, DT, 10.0, |w| {
        for &j in &joints {
            worst = worst.max(w.joint_separation(j).expect("gap"));
        }
    });
    eprintln!("ball and chain (670:1): largest joint gap over 10 s {worst:.4} m");
    assert!(worst < 0.5, "joint gap {worst} m over 0.5 m");
}

#[test]
fn stretched_chain_recovers() {
    let mut w = world();
    let joints = samples::stretched_chain(&mut w, DVec2::new(0.0, 30.0), 20, 1.0).expect("scene");
    let gap_at_start = w.joint_separation(joints[5]).expect("gap");
    let mut worst_late: f64 = 0.0;
    run(&mut w, DT, 6.0, |w| {
        if w.time() > 3.0 {
            for &j in &joints {
                worst_late = worst_late.max(w.joint_separation(j).expect("gap"));
            }
        }
    });
    eprintln!(
        "stretched chain: gaps start at {gap_at_start:.3} m, largest after 3 s {worst_late:.4} m"
    );
    assert!((gap_at_start - 1.0).abs() < 1e-9);
    // The swinging 20 m chain keeps a dynamic gap of a few centimetres at its whipping end.
    assert!(worst_late < 0.1, "joint gap {worst_late} m after 3 s");
}

#[test]
fn dropped_ragdoll_settles() {
    let mut w = world();
    samples::flat_ground(&mut w, 20.0, 0.8).expect("ground");
    let spec = samples::human16();
    let ragdoll = samples::spawn_ragdoll(
        &mut w,
        &spec,
        &RagdollOptions {
            position: DVec2::new(0.0, 2.0),
            servos: false,
            ..RagdollOptions::default()
        },
    )
    .expect("ragdoll");
    w.set_angular_velocity(ragdoll.bodies[0], 1.0)
        .expect("spin");
    let kinetic = |w: &World| {
        ragdoll
            .bodies
            .iter()
            .map(|&b| {
                let v = w.linear_velocity(b).expect("v");
                let om = w.angular_velocity(b).expect("w");
                0.5 * w.body_mass(b).expect("m") * v.length_squared()
                    + 0.5 * w.body_inertia(b).expect("i") * om * om
            })
            .sum::<f64>()
    };
    let mut late_peak: f64 = 0.0;
    let mut gap: f64 = 0.0;
    run(&mut w, DT, 8.0, |w| {
        if w.time() > 6.0 {
            late_peak = late_peak.max(kinetic(w));
        }
        for &j in &ragdoll.joints {
            gap = gap.max(w.joint_separation(j).expect("gap"));
        }
    });
    let lowest = ragdoll
        .bodies
        .iter()
        .map(|&b| w.body_center(b).expect("c").y)
        .fold(f64::MAX, f64::min);
    eprintln!(
        "dropped ragdoll: kinetic energy peak in 6-8 s {late_peak:.5} J, largest joint gap {gap:.4} m, lowest centre {lowest:.3} m"
    );
    assert!(late_peak < 0.01, "still jittering with {late_peak} J");
    // Largest gap is at the impact of the 2 m drop, on the light hands and feet.
    assert!(gap < 0.1, "joint gap {gap} m");
    assert!(lowest > 0.0, "a link fell through the ground");
}

#[test]
fn fast_ball_does_not_tunnel() {
    for speed in [30.0, 200.0] {
        let mut w = world();
        let ground = static_body(&mut w);
        w.create_shape(
            ground,
            &ShapeDef::default(),
            Shape::Segment(Segment {
                point1: DVec2::new(-10.0, 0.0),
                point2: DVec2::new(10.0, 0.0),
            }),
        )
        .expect("ground");
        let b = ball(&mut w, DVec2::new(0.0, 3.0), 0.1, ShapeDef::default());
        w.set_linear_velocity(b, DVec2::new(0.3, -speed))
            .expect("v");
        let mut lowest = f64::MAX;
        run(&mut w, DT, 1.0, |w| {
            lowest = lowest.min(w.body_position(b).expect("p").y)
        });
        eprintln!("ball at {speed} m/s: lowest centre {lowest:.4} m (radius 0.1)");
        assert!(
            lowest > 0.05,
            "ball passed through the ground at {speed} m/s"
        );
    }
}

/// A 0.05 m ball shot at 300 m/s at a free 0.1 m plank 3 m away (no gravity, 60 Hz x 4):
/// how far ahead of the plank's centre the ball's got over 1 s (m), and the plank's speed at
/// the end (m/s).
fn shot_at_a_plank(bullet: bool) -> (f64, f64) {
    let mut w = crate::world_without_gravity();
    let plank = thin_box(&mut w, DVec2::ZERO, DVec2::new(0.05, 1.0));
    let b = w
        .create_body(&physics2d::BodyDef {
            position: DVec2::new(-3.0, 0.0),
            linear_velocity: DVec2::new(300.0, 0.0),
            is_bullet: bullet,
            ..physics2d::BodyDef::default()
        })
        .expect("ball");
    let round = Shape::Circle(physics2d::Circle {
        center: DVec2::ZERO,
        radius: 0.05,
    });
    w.create_shape(b, &ShapeDef::default(), round)
        .expect("shape");
    assert_eq!(w.is_bullet(b), Ok(bullet));
    let mut furthest = f64::MIN;
    run(&mut w, DT, 1.0, |w| {
        let ahead = w.body_position(b).expect("ball").x - w.body_position(plank).expect("p").x;
        furthest = furthest.max(ahead);
    });
    let plank_speed = w.body_motion(plank).expect("plank").linear_velocity.x;
    (furthest, plank_speed)
}

#[test]
fn a_bullet_does_not_pass_through_a_thin_dynamic_body() {
    // Without the flag the ball is swept against static shapes only: it passes (5 m a step).
    let (through, still) = shot_at_a_plank(false);
    assert!(
        through > 1.0 && still == 0.0,
        "ball {through} m ahead, plank {still} m/s"
    );
    // A bullet is swept against the plank too: it stays behind the plank's near face (0.05 m
    // before its centre, the ball's radius before that) and pushes it on: its momentum,
    // 2.4 N s, would move both together at 11.3 m/s.
    let (furthest, plank_speed) = shot_at_a_plank(true);
    eprintln!(
        "bullet: at most {furthest:.3} m ahead of the plank, which moves at {plank_speed:.2} m/s"
    );
    assert!(
        furthest < -0.09,
        "the bullet got {furthest} m ahead of the plank's centre"
    );
    assert!(plank_speed > 5.0, "the plank moves at {plank_speed} m/s");
}

#[test]
fn revolute_limits_hold_under_load() {
    let mut w = world();
    let pivot = static_body(&mut w);
    let arm = w
        .create_body(&physics2d::BodyDef {
            position: DVec2::new(1.0, 0.0),
            ..physics2d::BodyDef::default()
        })
        .expect("arm");
    w.create_shape(
        arm,
        &ShapeDef {
            density: 50.0,
            ..ShapeDef::default()
        },
        Shape::Capsule(physics2d::Capsule {
            center1: DVec2::new(-1.0, 0.0),
            center2: DVec2::new(1.0, 0.0),
            radius: 0.1,
        }),
    )
    .expect("shape");
    let mut def = w.revolute_def_at(pivot, arm, DVec2::ZERO).expect("def");
    def.enable_limit = true;
    def.lower_angle = -0.5;
    def.upper_angle = 0.5;
    let joint = w.create_revolute_joint(&def).expect("joint");
    let mut worst: f64 = 0.0;
    let steps = (5.0 / DT) as usize;
    for i in 0..steps {
        // Gravity pulls the arm below the lower limit; a motor-like torque then drives it into
        // the upper one.
        if i > steps / 2 {
            w.apply_joint_torque(joint, 2000.0).expect("torque");
        }
        w.step(DT).expect("step");
        let a = w.revolute_angle(joint).expect("angle");
        worst = worst.max(-0.5 - a).max(a - 0.5);
    }
    eprintln!("revolute limits: largest violation {worst:.5} rad");
    assert!(worst < 0.01, "limit violated by {worst} rad");
}

/// A dynamic box `half` (m) on a side at `position` (m), density 1 kg/m^2, friction 0.6.
fn thin_box(w: &mut World, position: DVec2, half: DVec2) -> BodyId {
    let b = w
        .create_body(&physics2d::BodyDef {
            position,
            ..physics2d::BodyDef::default()
        })
        .expect("body");
    let shape = physics2d::Polygon::make_box(half.x, half.y).expect("thin box");
    w.create_shape(b, &ShapeDef::default(), Shape::Polygon(shape))
        .expect("shape");
    b
}

#[test]
fn planks_a_fifth_of_a_millimetre_thick_are_made_and_hold_a_box() {
    // The limit is an edge of physics2d::MIN_EDGE_LENGTH (0.1 mm); below it, a clear error.
    let err = physics2d::Polygon::make_box(0.00004, 0.2).expect_err("0.08 mm card");
    assert!(err.to_string().contains("closer than"), "{err}");
    for thickness in [0.0002, 0.002] {
        let mut w = world();
        samples::box_ground(&mut w, 0.0, 5.0, 0.6).expect("ground");
        let half = 0.5 * thickness;
        let plank = thin_box(&mut w, DVec2::new(0.0, half), DVec2::new(1.0, half));
        let load = thin_box(&mut w, DVec2::new(0.0, 2.0 * half + 0.1), DVec2::splat(0.1));
        let mut lowest = f64::INFINITY;
        run(&mut w, DT, 3.0, |w| {
            lowest = lowest.min(w.body_position(load).expect("load").y);
        });
        let plank_y = w.body_position(plank).expect("plank").y;
        // The plank stays on the ground and the box on the plank: neither passes through.
        assert!(
            (plank_y - half).abs() < 0.01,
            "{thickness} m plank at {plank_y} m"
        );
        assert!(
            lowest > 2.0 * half + 0.1 - 0.01,
            "{thickness} m plank: the box sank to {lowest} m"
        );
    }
}
