//! The engine against closed-form mechanics.

use glam::DVec2;
use physics2d::{BodyDef, Polygon, Segment, Shape, ShapeDef};

use crate::{ball, run, static_body, world, world_without_gravity};

const DT: f64 = 1.0 / 60.0;
const G: f64 = 9.8;

#[test]
fn free_fall_and_projectile_match_closed_form() {
    let mut w = world();
    let b = w
        .create_body(&BodyDef {
            position: DVec2::new(0.0, 100.0),
            linear_velocity: DVec2::new(3.0, 4.0),
            ..BodyDef::default()
        })
        .expect("body");
    w.create_shape(
        b,
        &ShapeDef::default(),
        Shape::Circle(physics2d::Circle {
            center: DVec2::ZERO,
            radius: 0.1,
        }),
    )
    .expect("shape");
    let t = 2.0;
    run(&mut w, DT, t, |_| {});
    let p = w.body_position(b).expect("p");
    let v = w.linear_velocity(b).expect("v");
    let exact = DVec2::new(3.0 * t, 100.0 + 4.0 * t - 0.5 * G * t * t);
    // Semi-implicit Euler over sub-steps h lags the parabola by exactly g h t / 2.
    let h = DT / 4.0;
    let lag = 0.5 * G * h * t;
    eprintln!(
        "projectile: position error {:?} m (integrator lag {lag:.4} m)",
        p - exact
    );
    assert!(
        (v - DVec2::new(3.0, 4.0 - G * t)).length() < 1e-9,
        "velocity {v}"
    );
    assert!((p.x - exact.x).abs() < 1e-9);
    assert!(
        (p.y - (exact.y - lag)).abs() < 1e-9,
        "y {} vs {}",
        p.y,
        exact.y - lag
    );
    let drop = 0.5 * G * t * t;
    assert!(
        (p.y - exact.y).abs() / drop < 0.005,
        "within 0.5% of the drop"
    );
}

/// Complete elliptic integral of the first kind by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (a2, b2) = (0.5 * (a + b), (a * b).sqrt());
        a = a2;
        b = b2;
    }
    std::f64::consts::PI / (2.0 * a)
}

struct Pendulum {
    world: physics2d::World,
    bob: physics2d::BodyId,
    mass: f64,
    inertia_pivot: f64,
    length: f64,
}

fn pendulum(amplitude: f64) -> Pendulum {
    let mut w = world();
    let pivot = static_body(&mut w);
    let length = 1.0;
    let dir = DVec2::new(amplitude.sin(), -amplitude.cos());
    let bob = ball(
        &mut w,
        length * dir,
        0.05,
        ShapeDef {
            density: 1000.0,
            ..ShapeDef::default()
        },
    );
    let def = w.revolute_def_at(pivot, bob, DVec2::ZERO).expect("def");
    w.create_revolute_joint(&def).expect("joint");
    let mass = w.body_mass(bob).expect("m");
    let inertia_pivot = w.body_inertia(bob).expect("i") + mass * length * length;
    Pendulum {
        world: w,
        bob,
        mass,
        inertia_pivot,
        length,
    }
}

/// The swing angle from the vertical (rad).
fn swing_angle(w: &physics2d::World, bob: physics2d::BodyId) -> f64 {
    let c = w.body_center(bob).expect("c");
    c.x.atan2(-c.y)
}

/// Mean period from upward zero crossings of the swing angle (s).
fn measure_period(p: &mut Pendulum, seconds: f64) -> f64 {
    let mut crossings = Vec::new();
    let mut prev = swing_angle(&p.world, p.bob);
    let (world, bob) = (&mut p.world, p.bob);
    run(world, DT, seconds, |w| {
        let a = swing_angle(w, bob);
        if prev < 0.0 && a >= 0.0 {
            let frac = -prev / (a - prev);
            crossings.push(w.time() - DT + frac * DT);
        }
        prev = a;
    });
    assert!(crossings.len() >= 3, "too few swings");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
fn pendulum_period_small_and_large_amplitude() {
    for amplitude in [0.1, 2.0] {
        let mut p = pendulum(amplitude);
        let t0 = 2.0 * std::f64::consts::PI * (p.inertia_pivot / (p.mass * G * p.length)).sqrt();
        let expected = t0 * 2.0 / std::f64::consts::PI * elliptic_k((0.5 * amplitude).sin());
        let measured = measure_period(&mut p, 20.0);
        let err = (measured - expected).abs() / expected;
        eprintln!(
            "pendulum amplitude {amplitude} rad: period {measured:.4} s, expected {expected:.4} s, error {:.3}%",
            100.0 * err
        );
        assert!(err < 0.01, "period error {err} over 1%");
    }
}

#[test]
fn undamped_pendulum_energy_drifts_under_one_percent_in_60_s() {
    let mut p = pendulum(1.0);
    let energy = |w: &physics2d::World, bob, mass: f64, inertia: f64| {
        let v = w.linear_velocity(bob).expect("v");
        let om = w.angular_velocity(bob).expect("w");
        let y = w.body_center(bob).expect("c").y;
        0.5 * mass * v.length_squared() + 0.5 * inertia * om * om + mass * G * (y + 1.0)
    };
    let inertia = p.world.body_inertia(p.bob).expect("i");
    let e0 = energy(&p.world, p.bob, p.mass, inertia);
    // Semi-implicit Euler keeps energy bounded but oscillating by O(h omega) within a swing; the
    // drift is the change of the mean over whole swings, first 4 s against last 4 s.
    let mut worst: f64 = 0.0;
    let (mut first, mut last, mut n_first, mut n_last) = (0.0, 0.0, 0, 0);
    let (bob, mass) = (p.bob, p.mass);
    run(&mut p.world, DT, 60.0, |w| {
        let e = energy(w, bob, mass, inertia);
        worst = worst.max((e - e0).abs() / e0);
        if w.time() <= 4.0 {
            first += e;
            n_first += 1;
        } else if w.time() > 56.0 {
            last += e;
            n_last += 1;
        }
    });
    let drift = (last / n_last as f64 - first / n_first as f64).abs() / e0;
    eprintln!(
        "pendulum energy: drift over 60 s {:.3}%, largest excursion within a swing {:.3}%",
        100.0 * drift,
        100.0 * worst
    );
    assert!(drift < 0.01, "energy drift {drift} over 1%");
    assert!(worst < 0.02, "energy excursion {worst} over 2%");
}

/// A box resting on a ramp that descends towards +x at `angle` (rad); returns its speed along
/// the ramp after `t1` and `t2` seconds and its displacement.
fn box_on_incline(angle: f64, friction: f64, t1: f64, t2: f64) -> (f64, f64, f64) {
    let mut w = world();
    let ground = static_body(&mut w);
    let dir = DVec2::new(angle.cos(), -angle.sin());
    let def = ShapeDef {
        friction,
        ..ShapeDef::default()
    };
    w.create_shape(
        ground,
        &def,
        Shape::Segment(Segment {
            point1: -20.0 * dir,
            point2: 20.0 * dir,
        }),
    )
    .expect("ramp");
    let normal = DVec2::new(angle.sin(), angle.cos());
    let b = w
        .create_body(&BodyDef {
            position: 0.25 * normal,
            angle: -angle,
            ..BodyDef::default()
        })
        .expect("box");
    w.create_shape(
        b,
        &def,
        Shape::Polygon(Polygon::make_box(0.25, 0.25).expect("box")),
    )
    .expect("shape");
    let start = w.body_position(b).expect("p");
    let mut v1 = 0.0;
    let mut v2 = 0.0;
    run(&mut w, DT, t2, |w| {
        let v = w.linear_velocity(b).expect("v").dot(dir);
        if (w.time() - t1).abs() < 0.5 * DT {
            v1 = v;
        }
        v2 = v;
    });
    let moved = (w.body_position(b).expect("p") - start).length();
    (v1, v2, moved)
}

#[test]
fn box_on_incline_sticks_below_friction_angle_and_slides_above() {
    // tan(0.2) = 0.203 < 0.3: sticks.
    let (_, v, moved) = box_on_incline(0.2, 0.3, 0.5, 2.0);
    eprintln!("incline 0.2 rad, mu 0.3: moved {moved:.5} m, speed {v:.5} m/s");
    assert!(moved < 0.001, "sticking box moved {moved} m");
    // tan(0.5) = 0.546 > 0.2: slides with a = g (sin - mu cos).
    let (angle, mu) = (0.5_f64, 0.2);
    let (v1, v2, _) = box_on_incline(angle, mu, 0.5, 1.5);
    let a = (v2 - v1) / 1.0;
    let expected = G * (angle.sin() - mu * angle.cos());
    let err = (a - expected).abs() / expected;
    eprintln!(
        "incline 0.5 rad, mu 0.2: acceleration {a:.4} m/s^2, expected {expected:.4}, error {:.2}%",
        100.0 * err
    );
    assert!(err < 0.02, "acceleration error {err} over 2%");
}

#[test]
fn restitution_bounce_heights() {
    for e in [0.3, 0.6, 0.9] {
        let mut w = world();
        let ground = static_body(&mut w);
        w.create_shape(
            ground,
            &ShapeDef {
                restitution: 0.0,
                ..ShapeDef::default()
            },
            Shape::Segment(Segment {
                point1: DVec2::new(-5.0, 0.0),
                point2: DVec2::new(5.0, 0.0),
            }),
        )
        .expect("ground");
        let r = 0.1;
        let drop = 2.0;
        let b = ball(
            &mut w,
            DVec2::new(0.0, r + drop),
            r,
            ShapeDef {
                restitution: e,
                ..ShapeDef::default()
            },
        );
        let mut bounced = false;
        let mut apex: f64 = 0.0;
        run(&mut w, 1.0 / 240.0, 1.6, |w| {
            let v = w.linear_velocity(b).expect("v").y;
            let y = w.body_position(b).expect("p").y - r;
            if v > 0.0 {
                bounced = true;
            }
            if bounced {
                apex = apex.max(y);
            }
        });
        let expected = e * e * drop;
        let err = (apex - expected).abs() / expected;
        eprintln!(
            "restitution {e}: bounce {apex:.4} m, expected {expected:.4} m, error {:.2}%",
            100.0 * err
        );
        assert!(err < 0.03, "bounce height error {err} over 3%");
    }
}

#[test]
fn momentum_is_conserved_in_a_two_body_collision() {
    let mut w = world_without_gravity();
    let def = ShapeDef {
        restitution: 0.8,
        friction: 0.5,
        ..ShapeDef::default()
    };
    let a = ball(&mut w, DVec2::new(-1.0, 0.0), 0.3, def);
    let b = ball(
        &mut w,
        DVec2::new(1.0, 0.25),
        0.5,
        ShapeDef {
            density: 3.0,
            ..def
        },
    );
    w.set_linear_velocity(a, DVec2::new(4.0, 0.0)).expect("v");
    w.set_linear_velocity(b, DVec2::new(-1.0, 0.0)).expect("v");
    w.set_angular_velocity(a, 2.0).expect("w");
    let momentum = |w: &physics2d::World| {
        let mut p = DVec2::ZERO;
        let mut l = 0.0;
        for id in [a, b] {
            let m = w.body_mass(id).expect("m");
            let v = w.linear_velocity(id).expect("v");
            let c = w.body_center(id).expect("c");
            p += m * v;
            l += m * (c.x * v.y - c.y * v.x)
                + w.body_inertia(id).expect("i") * w.angular_velocity(id).expect("w");
        }
        (p, l)
    };
    let (p0, l0) = momentum(&w);
    let mut touched = false;
    run(&mut w, DT, 2.0, |w| {
        touched |= w.contacts().next().is_some()
    });
    let (p1, l1) = momentum(&w);
    eprintln!(
        "collision: momentum change {:?} kg m/s, angular momentum change {:.2e}",
        p1 - p0,
        l1 - l0
    );
    assert!(touched, "the bodies collided");
    // The contact rows are f32 (physics2d's `lanes32`): each row's velocity changes are
    // rounded to f32 (about 1.2e-7 of them), so momentum is kept to f32's precision, not
    // f64's. Equal and opposite impulses keep it to a few of f32's roundings; any impulse
    // applied to one body only, or with the wrong mass, changes it by far more.
    assert!(
        (p1 - p0).length() < 1e-6 * p0.length().max(1.0),
        "momentum changed by {:?}",
        p1 - p0
    );
    // Angular momentum is kept only to O(v dt): contact anchors stay fixed to the bodies as
    // they were at the start of the step (as in Box2D), so lever arms lag within the step.
    assert!(
        (l1 - l0).abs() < 0.05 * l0.abs(),
        "angular momentum changed by {}",
        l1 - l0
    );
}
