//! Box2D v3 (3.2, through the `boxdd` crate; its C built as Box2D's own release build, `-O3
//! -DNDEBUG`, with its 8-wide AVX2 solver on x86-64) set to do the work physics2d does: the same
//! soft contact and joint rows, push-out cap and friction, sleeping off, one thread.
//!
//! A servo becomes the revolute joint's spring: Box2D's spring is a soft constraint of
//! stiffness `m w^2` and damping `2 m zeta w` on the joint's axial mass `m = 1 / (1/I_a + 1/I_b)`,
//! so `w = sqrt(kp / m)` and `zeta = kd / (2 m w)` make it physics2d's implicit PD row (kp, kd) at
//! every sub-step. Box2D's spring has no torque limit; the servos here never reach theirs.

use boxdd as b;
use glam::DVec2;
use physics2d::BodyType;
use physics2d::samples::{Scene, SceneShape};

use crate::engines::{Engine, Stepping};

/// Box2D v3 holding one scene.
pub struct Box2d {
    world: b::World,
    stepping: Stepping,
    bodies: Vec<b::BodyId>,
    joints: Vec<b::JointId>,
    servos: Vec<b::JointId>,
}

fn v(p: DVec2) -> b::Vec2 {
    b::Vec2::new(p.x as f32, p.y as f32)
}

fn shape(world: &mut b::World, body: b::BodyId, def: &b::ShapeDef, s: SceneShape) -> b::Result<()> {
    let mut body = world.body(body)?;
    match s {
        SceneShape::Circle { center, radius } => {
            body.create_circle(def, &b::Circle::new(v(center), radius as f32)?)?;
        }
        SceneShape::Capsule { a, b: end, radius } => {
            body.create_capsule(def, &b::Capsule::new(v(a), v(end), radius as f32)?)?;
        }
        SceneShape::Box { center, half } => {
            let frame = b::Transform::from_pos_angle(v(center), 0.0)?;
            let polygon = b::Polygon::offset_box_polygon(half.x as f32, half.y as f32, frame)?;
            body.create_polygon(def, &polygon)?;
        }
        SceneShape::Segment { a, b: end } => {
            body.create_segment(def, &b::Segment::new(v(a), v(end))?)?;
        }
        SceneShape::Quad { corners } => {
            body.create_polygon(def, &b::Polygon::from_points(corners.map(v), 0.0)?)?;
        }
    }
    Ok(())
}

impl Box2d {
    /// Builds `scene` in a Box2D world set to do the work physics2d does at `stepping`.
    pub fn new(scene: &Scene, stepping: Stepping) -> Box2d {
        Box2d::build(scene, stepping).expect("Box2D scene")
    }

    fn build(scene: &Scene, stepping: Stepping) -> b::Result<Box2d> {
        let ours = physics2d::WorldDef::default();
        let foundation = b::Foundation::initialize_default()?;
        // Box2D caps contacts at a quarter of the sub-step rate, physics2d at an eighth: given
        // physics2d's capped figure, both use it (static contacts twice as stiff in both).
        let def = b::WorldBuilder::from(foundation.world_def())
            .gravity(v(ours.gravity))
            .contact_hertz(stepping.contact_hertz() as f32)
            .contact_damping_ratio(ours.contact_damping_ratio as f32)
            .contact_speed(ours.max_contact_push_speed as f32)
            .enable_sleep(false)
            .build()?;
        let mut world = foundation.create_world(def)?;
        let tuning = b::ConstraintTuning::new(
            stepping.joint_hertz() as f32,
            ours.joint_damping_ratio as f32,
        )?;

        let mut bodies = Vec::with_capacity(scene.bodies.len());
        for body in &scene.bodies {
            let kind = match body.body_type {
                BodyType::Static => b::BodyType::Static,
                BodyType::Kinematic => b::BodyType::Kinematic,
                BodyType::Dynamic => b::BodyType::Dynamic,
            };
            let id = world.create_body(
                b::BodyBuilder::from(foundation.body_def())
                    .body_type(kind)
                    .position(b::Position::new(
                        body.position.x as f32,
                        body.position.y as f32,
                    ))
                    .linear_velocity(v(body.velocity))
                    .angle(body.angle as f32)
                    .enable_sleep(false)
                    .build()?,
            )?;
            let filter = b::Filter {
                category_bits: body.filter.category_bits,
                mask_bits: body.filter.mask_bits,
                group_index: body.filter.group,
            };
            let def = b::ShapeDef::builder()
                .density(body.density as f32)
                .material(b::SurfaceMaterial::new().with_friction(body.friction as f32)?)
                .filter(filter)
                .build()?;
            shape(&mut world, id, &def, body.shape)?;
            if let Some(m) = body.mass {
                let data = b::MassData::new(m.mass as f32, v(m.center), m.inertia as f32)?;
                world.body(id)?.set_mass_data(data)?;
            }
            bodies.push(id);
        }

        let mut joints = Vec::with_capacity(scene.joints.len());
        let mut servos = Vec::new();
        for j in &scene.joints {
            let (a, c) = (bodies[j.body_a], bodies[j.body_b]);
            let anchor = b::Position::new(j.anchor.x as f32, j.anchor.y as f32);
            let base = world
                .joint_base_from_world_points(a, c, anchor, anchor)?
                .with_constraint_tuning(tuning);
            let mut def = b::RevoluteJointDef::new(base);
            if let Some((lower, upper)) = j.limits {
                // Box2D takes limits within +-0.99 pi: the shoulders' 180 degrees become 178.2
                // (a ragdoll's arm does not get there in these scenes).
                let most = 0.99 * std::f64::consts::PI;
                def = def
                    .enable_limit(true)
                    .lower_angle(lower.max(-most) as f32)
                    .upper_angle(upper.min(most) as f32);
            }
            if let Some(s) = j.servo {
                let inverse = inverse_inertia(&mut world, a)? + inverse_inertia(&mut world, c)?;
                if inverse > 0.0 {
                    let axial_mass = 1.0 / inverse;
                    let omega = (s.stiffness / axial_mass).sqrt();
                    def = def
                        .enable_spring(true)
                        .target_angle(s.target_angle as f32)
                        .hertz((omega / std::f64::consts::TAU) as f32)
                        .damping_ratio((s.damping / (2.0 * axial_mass * omega)) as f32);
                }
            }
            let id = world.create_revolute_joint(&def)?;
            if j.servo.is_some() {
                servos.push(id);
            }
            joints.push(id);
        }
        Ok(Box2d {
            world,
            stepping,
            bodies,
            joints,
            servos,
        })
    }
}

/// 1 / rotational inertia about the centre of mass (1/(kg m^2)); 0 for a static body.
fn inverse_inertia(world: &mut b::World, id: b::BodyId) -> b::Result<f64> {
    let inertia = f64::from(world.body(id)?.rotational_inertia()?);
    Ok(if inertia > 0.0 { 1.0 / inertia } else { 0.0 })
}

impl Engine for Box2d {
    type State = b::Snapshot;

    fn step(&mut self) {
        let done = self
            .world
            .step(self.stepping.dt as f32, self.stepping.substeps as i32)
            .expect("Box2D step");
        drop(done); // its events are not read
    }

    fn save(&self) -> b::Snapshot {
        self.world.snapshot().expect("Box2D snapshot")
    }

    fn restore(&mut self, state: &b::Snapshot) {
        self.world.restore(state).expect("Box2D restore");
    }

    fn sample(&mut self) -> (f64, f64, usize) {
        let mut gap = 0.0f64;
        for &j in &self.joints {
            let separation = self.world.joint(j).and_then(|j| j.linear_separation());
            gap = gap.max(f64::from(separation.expect("joint")));
        }
        let mut error = 0.0;
        for &j in &self.servos {
            let angle = self
                .world
                .joint(j)
                .and_then(|j| j.into_revolute())
                .and_then(|r| r.angle());
            error += f64::from(angle.expect("revolute joint").abs());
        }
        (gap, error, self.servos.len())
    }

    fn poses(&mut self) -> Vec<(DVec2, f64)> {
        self.bodies
            .iter()
            .map(|&id| {
                let t = self
                    .world
                    .body(id)
                    .and_then(|b| b.transform())
                    .expect("body");
                let p = t.position();
                (
                    DVec2::new(f64::from(p.x), f64::from(p.y)),
                    f64::from(t.rotation().angle()),
                )
            })
            .collect()
    }
}
