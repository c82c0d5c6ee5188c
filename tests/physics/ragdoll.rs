//! The 16-link human ragdoll held by PD servos: tracking, joint gap, and why the servo is solved
//! implicitly.

use glam::DVec2;
use physics2d::samples::{self, Ragdoll, RagdollOptions};
use physics2d::{BodyType, World, WorldDef};

use crate::run;

/// A ragdoll whose pelvis is fixed in the air, legs and arms hanging in the model pose.
fn pinned_ragdoll(servos: bool) -> (World, Ragdoll) {
    let mut w = World::new(WorldDef::default()).expect("world");
    samples::flat_ground(&mut w, 10.0, 0.8).expect("ground");
    let spec = samples::human16();
    let r = samples::spawn_ragdoll(
        &mut w,
        &spec,
        &RagdollOptions {
            position: DVec2::new(0.0, 0.3),
            servos,
            ..RagdollOptions::default()
        },
    )
    .expect("ragdoll");
    w.set_body_type(r.bodies[0], BodyType::Static)
        .expect("pin pelvis");
    (w, r)
}

fn kick(w: &mut World, r: &Ragdoll) {
    // Knock every limb: 2 rad/s on each link.
    for &b in &r.bodies[1..] {
        w.set_angular_velocity(b, 2.0).expect("kick");
    }
}

fn tracking_error(w: &World, r: &Ragdoll) -> f64 {
    r.joints
        .iter()
        .map(|&j| w.revolute_angle(j).expect("angle").abs())
        .fold(0.0, f64::max)
}

fn joint_gap(w: &World, r: &Ragdoll) -> f64 {
    r.joints
        .iter()
        .map(|&j| w.joint_separation(j).expect("gap"))
        .fold(0.0, f64::max)
}

#[test]
fn pinned_ragdoll_holds_its_pose_with_servos() {
    let (mut w, r) = pinned_ragdoll(true);
    kick(&mut w, &r);
    let mut late_error: f64 = 0.0;
    let mut gap: f64 = 0.0;
    run(&mut w, 1.0 / 60.0, 5.0, |w| {
        gap = gap.max(joint_gap(w, &r));
        if w.time() > 2.0 {
            late_error = late_error.max(tracking_error(w, &r));
        }
    });
    eprintln!(
        "pinned ragdoll, servos at 60 Hz x 4: tracking error after 2 s {late_error:.5} rad, largest joint gap {gap:.5} m"
    );
    assert!(late_error < 0.02, "tracking error {late_error} rad");
    assert!(gap < 0.02, "joint gap {gap} m");
}

#[test]
fn implicit_servo_is_stable_where_explicit_pd_blows_up() {
    let dt = 1.0 / 60.0;
    let spec = samples::human16();

    let (mut w, r) = pinned_ragdoll(true);
    kick(&mut w, &r);
    let mut implicit_late: f64 = 0.0;
    run(&mut w, dt, 5.0, |w| {
        if w.time() > 2.0 {
            implicit_late = implicit_late.max(tracking_error(w, &r));
        }
    });

    // The same gains as an explicit torque, computed once per step.
    let (mut w, r) = pinned_ragdoll(false);
    kick(&mut w, &r);
    let mut explicit_late: f64 = 0.0;
    for _ in 0..(5.0 / dt) as usize {
        for (j, js) in r.joints.iter().zip(&spec.joints) {
            let angle = w.revolute_angle(*j).expect("angle");
            let rate = w.revolute_speed(*j).expect("rate");
            let torque =
                (-js.stiffness * angle - js.damping * rate).clamp(-js.max_torque, js.max_torque);
            w.apply_joint_torque(*j, torque).expect("torque");
        }
        w.step(dt).expect("step");
        assert!(!w.has_non_finite(), "explicit PD produced NaN");
        if w.time() > 2.0 {
            explicit_late = explicit_late.max(tracking_error(&w, &r));
        }
    }
    eprintln!(
        "60 Hz x 4: implicit servo error after 2 s {implicit_late:.4} rad; explicit PD with the same gains {explicit_late:.4} rad"
    );
    assert!(
        implicit_late < 0.02,
        "implicit servo error {implicit_late} rad"
    );
    assert!(
        explicit_late > 0.5,
        "explicit PD should be unstable at this step, error only {explicit_late} rad"
    );
}
