//! The public API: guards at the boundary, ids, queries, contact reports, the drag joint.

use glam::DVec2;
use physics2d::samples;
use physics2d::{
    Aabb, BodyDef, BodyType, Capsule, Circle, DragJointDef, Filter, PhysicsError, Polygon,
    RevoluteJointDef, Segment, Servo, Shape, ShapeDef, World, WorldDef,
};

use crate::{ball, run, static_body, world};

#[test]
fn non_finite_inputs_are_rejected_and_the_world_is_unchanged() {
    let mut w = world();
    let b = ball(&mut w, DVec2::new(0.0, 1.0), 0.1, ShapeDef::default());
    let before = w.state_hash();
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    assert!(matches!(
        w.apply_force(b, DVec2::new(nan, 0.0), DVec2::ZERO),
        Err(PhysicsError::NonFinite { .. })
    ));
    assert!(w.apply_force_to_center(b, DVec2::new(0.0, inf)).is_err());
    assert!(w.apply_torque(b, nan).is_err());
    assert!(
        w.apply_linear_impulse(b, DVec2::new(inf, 0.0), DVec2::ZERO)
            .is_err()
    );
    assert!(w.set_linear_velocity(b, DVec2::new(nan, nan)).is_err());
    assert!(w.set_angular_velocity(b, inf).is_err());
    assert!(w.set_transform(b, DVec2::new(0.0, nan), 0.0).is_err());
    assert!(
        w.create_body(&BodyDef {
            position: DVec2::new(inf, 0.0),
            ..BodyDef::default()
        })
        .is_err()
    );
    assert!(w.step(nan).is_err());
    assert!(w.step(0.0).is_err());
    assert!(w.step(-0.01).is_err());
    assert!(w.set_gravity(DVec2::new(0.0, nan)).is_err());
    assert!(
        World::new(WorldDef {
            substeps: 0,
            ..WorldDef::default()
        })
        .is_err()
    );
    assert_eq!(before, w.state_hash());
    run(&mut w, 1.0 / 60.0, 0.5, |_| {});
}

#[test]
fn degenerate_shapes_are_rejected() {
    let mut w = world();
    let b = w.create_body(&BodyDef::default()).expect("body");
    let d = ShapeDef::default();
    assert!(
        w.create_shape(
            b,
            &d,
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: 0.0
            })
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &d,
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: -1.0
            })
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &d,
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: f64::NAN
            })
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &d,
            Shape::Capsule(Capsule {
                center1: DVec2::ZERO,
                center2: DVec2::ZERO,
                radius: 0.1
            })
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &d,
            Shape::Segment(Segment {
                point1: DVec2::ZERO,
                point2: DVec2::ZERO
            })
        )
        .is_err()
    );
    assert!(Polygon::new(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)], 0.0).is_err());
    assert!(
        Polygon::new(
            &[DVec2::ZERO, DVec2::new(1.0, 1.0), DVec2::X, DVec2::Y],
            0.0
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &ShapeDef { density: -1.0, ..d },
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: 1.0
            })
        )
        .is_err()
    );
    assert!(
        w.create_shape(
            b,
            &ShapeDef {
                friction: f64::NAN,
                ..d
            },
            Shape::Circle(Circle {
                center: DVec2::ZERO,
                radius: 1.0
            })
        )
        .is_err()
    );
    assert!(w.create_polyline(b, &d, &[DVec2::ZERO]).is_err());
}

#[test]
fn stale_ids_are_rejected() {
    let mut w = world();
    let a = ball(&mut w, DVec2::ZERO, 0.1, ShapeDef::default());
    let b = ball(&mut w, DVec2::X, 0.1, ShapeDef::default());
    let j = w
        .create_revolute_joint(&RevoluteJointDef::new(a, b))
        .expect("joint");
    w.destroy_body(a).expect("destroy");
    assert!(matches!(
        w.body_position(a),
        Err(PhysicsError::InvalidId { kind: "body" })
    ));
    assert!(!w.joint_exists(j), "joints go with their body");
    // The slot is reused with a new generation; the old id stays invalid.
    let c = ball(&mut w, DVec2::ZERO, 0.1, ShapeDef::default());
    assert_eq!(c.index(), a.index());
    assert!(w.body_position(a).is_err());
    assert!(w.body_position(c).is_ok());
    assert!(
        w.create_revolute_joint(&RevoluteJointDef::new(b, b))
            .is_err(),
        "a joint needs two bodies"
    );
}

#[test]
fn polyline_terrain_drops_collinear_points_and_holds_a_box() {
    let mut w = world();
    let ground = static_body(&mut w);
    let pts = [
        DVec2::new(-5.0, 0.0),
        DVec2::new(-1.0, 0.0),
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.5),
        DVec2::new(5.0, 0.5),
    ];
    let segments = w
        .create_polyline(ground, &ShapeDef::default(), &pts)
        .expect("polyline");
    assert_eq!(segments.len(), 3, "the flat stretch is one segment");
    let b = w
        .create_body(&BodyDef {
            position: DVec2::new(-2.0, 0.5),
            ..BodyDef::default()
        })
        .expect("box");
    w.create_shape(
        b,
        &ShapeDef::default(),
        Shape::Polygon(Polygon::make_box(0.2, 0.2).expect("box")),
    )
    .expect("shape");
    run(&mut w, 1.0 / 60.0, 2.0, |_| {});
    let y = w.body_position(b).expect("p").y;
    assert!((y - 0.2).abs() < 0.01, "box rests on the polyline: y = {y}");
}

#[test]
fn queries_find_shapes_by_point_box_and_ray() {
    let mut w = world();
    let ground = samples::flat_ground(&mut w, 10.0, 0.6).expect("ground");
    let b = ball(&mut w, DVec2::new(2.0, 3.0), 0.5, ShapeDef::default());
    let shape = w.body_shapes(b).expect("shapes")[0];
    assert_eq!(
        w.shapes_at_point(DVec2::new(2.2, 3.1)).expect("q"),
        vec![shape]
    );
    assert!(
        w.shapes_at_point(DVec2::new(2.6, 3.5))
            .expect("q")
            .is_empty()
    );
    let in_box = w
        .query_aabb(Aabb::new(DVec2::new(1.0, 2.0), DVec2::new(3.0, 4.0)))
        .expect("q");
    assert_eq!(in_box, vec![shape]);
    let hit = w
        .cast_ray(
            DVec2::new(2.0, 10.0),
            DVec2::new(0.0, -20.0),
            Filter::default(),
        )
        .expect("ray")
        .expect("hit");
    assert_eq!(hit.shape, shape);
    assert!((hit.point.y - 3.5).abs() < 1e-9 && (hit.normal - DVec2::Y).length() < 1e-9);
    let ground_shape = w.body_shapes(ground).expect("shapes")[0];
    let hit = w
        .cast_ray(
            DVec2::new(-3.0, 1.0),
            DVec2::new(0.0, -2.0),
            Filter::default(),
        )
        .expect("ray")
        .expect("hit");
    assert_eq!(hit.shape, ground_shape);
    assert!((hit.fraction - 0.5).abs() < 1e-9);
}

#[test]
fn contacts_report_touching_pairs_with_impulse() {
    let mut w = world();
    let ground = samples::flat_ground(&mut w, 10.0, 0.6).expect("ground");
    let b = ball(&mut w, DVec2::new(0.0, 0.5), 0.5, ShapeDef::default());
    let far = ball(&mut w, DVec2::new(5.0, 3.0), 0.5, ShapeDef::default());
    run(&mut w, 1.0 / 60.0, 0.3, |_| {});
    assert_eq!(
        w.body_contacts(far).count(),
        0,
        "a falling ball touches nothing"
    );
    run(&mut w, 1.0 / 60.0, 0.7, |_| {});
    let touching: Vec<_> = w.body_contacts(b).collect();
    assert_eq!(touching.len(), 1);
    let c = touching[0];
    assert!(c.body_a == ground || c.body_b == ground);
    // The impulse over a sub-step carries the ball's weight.
    let weight = w.body_mass(b).expect("m") * 9.8;
    let force = c.normal_impulse() * 240.0;
    assert!(
        (force - weight).abs() < 0.02 * weight,
        "contact force {force} N vs weight {weight} N"
    );
}

#[test]
fn filters_and_joints_keep_shapes_apart() {
    let mut w = world();
    samples::flat_ground(&mut w, 10.0, 0.6).expect("ground");
    let group = ShapeDef {
        filter: Filter {
            group: -3,
            ..Filter::default()
        },
        ..ShapeDef::default()
    };
    let a = ball(&mut w, DVec2::new(0.0, 0.5), 0.5, group);
    let b = ball(&mut w, DVec2::new(0.3, 0.5), 0.5, group);
    run(&mut w, 1.0 / 60.0, 0.5, |_| {});
    assert_eq!(
        w.body_contacts(a)
            .filter(|c| c.body_a == b || c.body_b == b)
            .count(),
        0
    );
    let c = ball(&mut w, DVec2::new(3.0, 0.5), 0.5, ShapeDef::default());
    let d = ball(&mut w, DVec2::new(3.3, 0.5), 0.5, ShapeDef::default());
    let def = w.revolute_def_at(c, d, DVec2::new(3.15, 0.5)).expect("def");
    w.create_revolute_joint(&def).expect("joint");
    run(&mut w, 1.0 / 60.0, 0.5, |_| {});
    assert_eq!(
        w.body_contacts(c)
            .filter(|x| x.body_a == d || x.body_b == d)
            .count(),
        0
    );
}

#[test]
fn drag_joint_pulls_a_body_to_the_target_and_servo_reports_torque() {
    let mut w = world();
    let b = ball(&mut w, DVec2::ZERO, 0.2, ShapeDef::default());
    let weight = w.body_mass(b).expect("m") * 9.8;
    let drag = w
        .create_drag_joint(&DragJointDef {
            body: b,
            local_anchor: DVec2::ZERO,
            target: DVec2::new(1.0, 1.0),
            hertz: 5.0,
            damping_ratio: 0.7,
            max_force: 50.0 * weight,
        })
        .expect("drag");
    run(&mut w, 1.0 / 60.0, 3.0, |_| {});
    assert!(
        w.joint_separation(drag).expect("gap") < 0.05,
        "body reached the target"
    );
    assert!(w.set_drag_target(drag, DVec2::new(f64::NAN, 0.0)).is_err());
    assert!(
        w.set_servo(drag, None).is_err(),
        "a drag joint has no servo"
    );

    // A servo holding a horizontal arm against gravity reports the holding torque.
    let mut w = world();
    let (arm, j) = servoed_arm(&mut w, 0.0, 5000.0, 100.0);
    run(&mut w, 1.0 / 60.0, 2.0, |_| {});
    let expected = w.body_mass(arm).expect("m") * 9.8 * 0.5;
    let torque = w.joint_torques(j).expect("torques").servo;
    assert!(
        (torque - expected).abs() < 0.02 * expected,
        "servo torque {torque} N m vs {expected}"
    );
    assert!(w.set_body_type(arm, BodyType::Kinematic).is_ok());
}

#[test]
fn one_call_reads_give_what_the_single_getters_give() {
    // A servoed pendulum swinging past its pivot: everything moving, the servo working.
    let mut w = world();
    let (arm, j) = servoed_arm(&mut w, 2.0, 50.0, 1.0);
    run(&mut w, 1.0 / 60.0, 0.7, |_| {});
    let m = w.body_motion(arm).expect("motion");
    assert_eq!(m.center, w.body_center(arm).expect("center"));
    assert_eq!(m.angle, w.body_angle(arm).expect("angle"));
    assert_eq!(m.linear_velocity, w.linear_velocity(arm).expect("v"));
    assert_eq!(m.angular_velocity, w.angular_velocity(arm).expect("w"));
    assert!(m.angular_velocity != 0.0 && m.linear_velocity != DVec2::ZERO);
    let s = w.revolute_state(j).expect("state");
    assert_eq!(s.angle, w.revolute_angle(j).expect("angle"));
    assert_eq!(s.speed, w.revolute_speed(j).expect("speed"));
    assert_eq!(s.torques, w.joint_torques(j).expect("torques"));
    // The single getters read the joint's state too: against the bodies' own figures.
    let (pivot, _) = w.joint_bodies(j).expect("bodies");
    let angle = |b| w.body_angle(b).expect("angle");
    let rate = |b| w.angular_velocity(b).expect("rate");
    assert_eq!(s.angle, angle(arm) - angle(pivot));
    assert_eq!(s.speed, rate(arm) - rate(pivot));
    assert!(s.torques.servo != 0.0);
    // Stale ids and the wrong kind of joint are errors, as for the single getters.
    let drag = w
        .create_drag_joint(&DragJointDef {
            body: arm,
            local_anchor: DVec2::ZERO,
            target: DVec2::ZERO,
            hertz: 5.0,
            damping_ratio: 0.7,
            max_force: 10.0,
        })
        .expect("drag");
    assert!(matches!(
        w.revolute_state(drag),
        Err(PhysicsError::WrongKind(_))
    ));
    w.destroy_body(arm).expect("destroy");
    assert!(matches!(
        w.body_motion(arm),
        Err(PhysicsError::InvalidId { kind: "body" })
    ));
    assert!(w.revolute_state(j).is_err());
}

/// A 1 m arm (a 0.1 m thick box) pinned at its left end to a static body at the origin,
/// horizontal, turning at `angular_velocity` (rad/s), held by a servo of gains `stiffness`
/// (N m/rad) and `damping` (N m s/rad) towards its start angle.
fn servoed_arm(
    w: &mut World,
    angular_velocity: f64,
    stiffness: f64,
    damping: f64,
) -> (physics2d::BodyId, physics2d::JointId) {
    let pivot = static_body(w);
    let arm = w
        .create_body(&BodyDef {
            position: DVec2::new(0.5, 0.0),
            angular_velocity,
            ..BodyDef::default()
        })
        .expect("arm");
    w.create_shape(
        arm,
        &ShapeDef::default(),
        Shape::Polygon(Polygon::make_box(0.5, 0.05).expect("box")),
    )
    .expect("shape");
    let mut def = w.revolute_def_at(pivot, arm, DVec2::ZERO).expect("def");
    def.servo = Some(Servo {
        stiffness,
        damping,
        max_torque: 1000.0,
        ..Servo::default()
    });
    (arm, w.create_revolute_joint(&def).expect("joint"))
}

#[test]
fn the_stiffness_a_step_uses_is_the_documented_table() {
    // crates/physics2d/docs/softness.md: (step, sub-steps) -> (contacts, joints) in Hz.
    for (dt, substeps, contacts, joints) in [
        (1.0 / 60.0, 4, 30.0, 60.0),
        (1.0 / 240.0, 2, 60.0, 60.0),
        (0.0005, 1, 60.0, 60.0),
        (1.0 / 30.0, 1, 3.75, 7.5),
    ] {
        let def = WorldDef {
            substeps,
            ..WorldDef::default()
        };
        let (c, j) = (def.contact_hertz_at(dt), def.joint_hertz_at(dt));
        assert!(
            (c - contacts).abs() < 1e-9 && (j - joints).abs() < 1e-9,
            "{dt} s x {substeps}: contacts {c} Hz, joints {j} Hz"
        );
    }
}
