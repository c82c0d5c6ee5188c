//! The engines behind one small interface, built from the same `samples::Scene`, with the
//! settings that make their work equal (see BENCHMARKS.md, "Equal work"), and the quality
//! figures measured on both: joint gaps and servo errors from each engine's own poses,
//! penetration by one [`Gauge`] that measures both engines' poses with the same geometry.

use glam::DVec2;
use physics2d::samples::{Scene, SceneShape};
use physics2d::{BodyId, BodyType, JointId, World, WorldDef};
use rapier2d::prelude as r;

/// Step settings shared by both engines.
#[derive(Clone, Copy, Debug)]
pub struct Stepping {
    /// Step (s).
    pub dt: f64,
    /// Sub-steps per step (rapier: solver iterations, each one sub-step).
    pub substeps: u32,
}

impl Stepping {
    /// Contact stiffness (Hz) physics2d uses at this step (`WorldDef::contact_hertz_at`: 60 Hz
    /// capped at 1/8 of the sub-step rate; static contacts twice as stiff), damping ratio 10.
    pub fn contact_hertz(self) -> f64 {
        self.def().contact_hertz_at(self.dt)
    }

    /// Joint stiffness (Hz) physics2d uses at this step (`WorldDef::joint_hertz_at`: 60 Hz
    /// capped at 1/4 of the sub-step rate), damping ratio 2.
    pub fn joint_hertz(self) -> f64 {
        self.def().joint_hertz_at(self.dt)
    }

    fn def(self) -> WorldDef {
        WorldDef {
            substeps: self.substeps,
            ..WorldDef::default()
        }
    }
}

/// What a scene's quality figures look at.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quality {
    /// Largest distance between a joint's two anchors (m).
    pub joint_gap: f64,
    /// Deepest contact penetration (m).
    pub penetration: f64,
    /// Mean |angle - target| over servoed joints and steps (rad).
    pub tracking: f64,
}

impl Quality {
    fn merge(&mut self, other: Quality) {
        self.joint_gap = self.joint_gap.max(other.joint_gap);
        self.penetration = self.penetration.max(other.penetration);
    }
}

/// One engine holding one scene.
pub trait Engine {
    /// A copy of the simulation's whole state (bodies, contacts, warm-start data), not of the
    /// engine's scratch space.
    type State;
    /// Advances one step.
    fn step(&mut self);
    /// The state now, to come back to with [`Engine::restore`].
    fn save(&self) -> Self::State;
    /// Puts the simulation back in a saved state.
    fn restore(&mut self, state: &Self::State);
    /// Joint gap (m) and the sum of |servo angle error| (rad) now, with the number of servoed
    /// joints.
    fn sample(&mut self) -> (f64, f64, usize);
    /// Every body's origin (m) and angle (rad), in the scene's order.
    fn poses(&mut self) -> Vec<(DVec2, f64)>;
}

/// Measures the deepest overlap of a scene's shapes at given poses, with physics2d's contact
/// geometry, whichever engine the poses come from. Each engine's own contact data would not
/// compare: physics2d's manifolds are computed before its last solve, and rapier's (parry's)
/// manifolds between resting boxes keep points whose `dist` no longer follows the boxes (in
/// its pyramid they reported no box-box overlap at all, where this gauge finds up to 2.5 cm).
pub struct Gauge {
    world: World,
    bodies: Vec<BodyId>,
}

impl Gauge {
    /// A still copy of `scene` (no gravity) to place poses into. It runs the narrow phase on
    /// every pair at every measurement (no kept manifolds), so what it finds is the geometry of
    /// the poses it is given.
    pub fn new(scene: &Scene) -> Gauge {
        let mut world = World::new(WorldDef {
            gravity: DVec2::ZERO,
            contact_reuse_distance: 0.0,
            moving_contact_reuse_distance: 0.0,
            ..WorldDef::default()
        })
        .expect("world");
        let bodies = scene.build(&mut world).expect("scene").bodies;
        Gauge { world, bodies }
    }

    /// Deepest overlap (m, >= 0) between the scene's shapes at `poses` (origin in m, angle in
    /// rad, one per body in the scene's order). Joined bodies and filtered pairs do not count.
    pub fn penetration(&mut self, poses: &[(DVec2, f64)]) -> f64 {
        for (&id, &(position, angle)) in self.bodies.iter().zip(poses) {
            if self.world.body_type(id).expect("body") == BodyType::Static {
                continue;
            }
            self.world.set_transform(id, position, angle).expect("pose");
            self.world
                .set_linear_velocity(id, DVec2::ZERO)
                .expect("body");
            self.world.set_angular_velocity(id, 0.0).expect("body");
        }
        // A step finds the contacts at these poses before it moves anything (by at most
        // nanometres here), and the manifolds keep what it found.
        self.world.step(1e-9).expect("step");
        self.world.max_penetration()
    }
}

/// Steps `engine` for `steps` and returns the worst gap and penetration and the mean servo
/// error seen.
pub fn measure(engine: &mut impl Engine, gauge: &mut Gauge, steps: usize) -> Quality {
    let mut q = Quality::default();
    let mut error_sum = 0.0;
    let mut samples = 0usize;
    for _ in 0..steps {
        engine.step();
        let (gap, error, servos) = engine.sample();
        q.merge(Quality {
            joint_gap: gap,
            penetration: gauge.penetration(&engine.poses()),
            tracking: 0.0,
        });
        error_sum += error;
        samples += servos;
    }
    q.tracking = if samples > 0 {
        error_sum / samples as f64
    } else {
        0.0
    };
    q
}

/// physics2d with its defaults at `stepping`.
pub struct Ours {
    world: World,
    dt: f64,
    bodies: Vec<BodyId>,
    joints: Vec<JointId>,
    servos: Vec<JointId>,
}

impl Ours {
    /// Builds `scene` in a physics2d world stepping as `stepping` says.
    pub fn new(scene: &Scene, stepping: Stepping) -> Ours {
        let mut world = World::new(WorldDef {
            substeps: stepping.substeps,
            ..WorldDef::default()
        })
        .expect("world");
        let built = scene.build(&mut world).expect("scene");
        let servos = scene
            .joints
            .iter()
            .zip(&built.joints)
            .filter(|(j, _)| j.servo.is_some())
            .map(|(_, &id)| id)
            .collect();
        Ours {
            world,
            dt: stepping.dt,
            bodies: built.bodies,
            joints: built.joints,
            servos,
        }
    }
}

impl Engine for Ours {
    type State = World;

    fn step(&mut self) {
        self.world.step(self.dt).expect("step");
    }

    fn save(&self) -> World {
        self.world.clone()
    }

    fn restore(&mut self, state: &World) {
        self.world.clone_from(state);
    }

    fn sample(&mut self) -> (f64, f64, usize) {
        let gap = self
            .joints
            .iter()
            .map(|&j| self.world.joint_separation(j).expect("joint"))
            .fold(0.0, f64::max);
        let error: f64 = self
            .servos
            .iter()
            .map(|&j| self.world.revolute_angle(j).expect("joint").abs())
            .sum();
        (gap, error, self.servos.len())
    }

    fn poses(&mut self) -> Vec<(DVec2, f64)> {
        self.bodies
            .iter()
            .map(|&b| {
                let t = self.world.body_transform(b).expect("body");
                (t.p, t.q.angle())
            })
            .collect()
    }
}

/// rapier2d (f32, one thread, no sleeping) set to do the same work.
pub struct Rapier {
    world: r::PhysicsWorld,
    bodies: Vec<r::RigidBodyHandle>,
    joints: Vec<r::ImpulseJointHandle>,
    servos: Vec<r::ImpulseJointHandle>,
}

fn v(p: DVec2) -> r::Vector {
    r::Vector::new(p.x as f32, p.y as f32)
}

/// physics2d's filter as rapier groups: a negative group becomes one membership bit the
/// members do not collide with; otherwise categories and mask map one to one (low 32 bits).
fn groups(filter: &physics2d::Filter) -> r::InteractionGroups {
    let (memberships, mask) = if filter.group < 0 {
        let bit = 1u32 << (filter.group.unsigned_abs() % 31 + 1);
        (bit, !bit)
    } else {
        (filter.category_bits as u32, filter.mask_bits as u32)
    };
    r::InteractionGroups::new(
        r::Group::from_bits_retain(memberships),
        r::Group::from_bits_retain(mask),
        r::InteractionTestMode::And,
    )
}

impl Rapier {
    /// Builds `scene` in a rapier2d world set to do the work physics2d does at `stepping`.
    pub fn new(scene: &Scene, stepping: Stepping) -> Rapier {
        let mut world = r::PhysicsWorld::new();
        world.gravity = v(WorldDef::default().gravity);
        let p = &mut world.integration_parameters;
        p.dt = stepping.dt as f32;
        p.num_solver_iterations = stepping.substeps as usize;
        p.num_internal_pgs_iterations = 1;
        p.num_internal_stabilization_iterations = 1;
        p.warmstart_joints = true;
        let contact = stepping.contact_hertz() as f32;
        let zeta = WorldDef::default().contact_damping_ratio as f32;
        p.contact_softness = r::SpringCoefficients::new(contact, zeta);
        p.static_contact_softness = r::SpringCoefficients::new(2.0 * contact, zeta);
        p.normalized_max_corrective_velocity = WorldDef::default().max_contact_push_speed as f32;
        let joint_softness = r::SpringCoefficients::new(
            stepping.joint_hertz() as f32,
            WorldDef::default().joint_damping_ratio as f32,
        );

        let mut handles = Vec::with_capacity(scene.bodies.len());
        for b in &scene.bodies {
            let builder = match b.body_type {
                BodyType::Static => r::RigidBodyBuilder::fixed(),
                BodyType::Kinematic => r::RigidBodyBuilder::kinematic_velocity_based(),
                BodyType::Dynamic => r::RigidBodyBuilder::dynamic(),
            };
            let mut builder = builder
                .translation(v(b.position))
                .rotation(b.angle as f32)
                .linvel(v(b.velocity))
                .can_sleep(false);
            let mut density = b.density as f32;
            if let Some(m) = b.mass {
                builder = builder.additional_mass_properties(r::MassProperties::new(
                    v(m.center),
                    m.mass as f32,
                    m.inertia as f32,
                ));
                density = 0.0;
            }
            let handle = world.bodies.insert(builder);
            let collider = match b.shape {
                SceneShape::Circle { center, radius } => {
                    r::ColliderBuilder::ball(radius as f32).translation(v(center))
                }
                SceneShape::Capsule { a, b, radius } => {
                    r::ColliderBuilder::capsule_from_endpoints(v(a), v(b), radius as f32)
                }
                SceneShape::Box { center, half } => {
                    r::ColliderBuilder::cuboid(half.x as f32, half.y as f32).translation(v(center))
                }
                SceneShape::Segment { a, b } => r::ColliderBuilder::segment(v(a), v(b)),
                SceneShape::Quad { corners } => {
                    r::ColliderBuilder::convex_hull(&corners.map(v)).expect("convex quad")
                }
            }
            .density(density)
            .friction(b.friction as f32)
            .collision_groups(groups(&b.filter));
            world
                .colliders
                .insert_with_parent(collider, handle, &mut world.bodies);
            handles.push(handle);
        }
        let mut joints = Vec::with_capacity(scene.joints.len());
        let mut servos = Vec::new();
        for j in &scene.joints {
            let (a, b) = (&scene.bodies[j.body_a], &scene.bodies[j.body_b]);
            let mut builder = r::RevoluteJointBuilder::new()
                .local_anchor1(v(j.anchor - a.position))
                .local_anchor2(v(j.anchor - b.position))
                .softness(joint_softness);
            if let Some((lower, upper)) = j.limits {
                builder = builder.limits([lower as f32, upper as f32]);
            }
            if let Some(s) = j.servo {
                builder = builder
                    .motor_model(r::MotorModel::ForceBased)
                    .motor_position(s.target_angle as f32, s.stiffness as f32, s.damping as f32)
                    .motor_max_force(s.max_torque as f32);
            }
            let handle = world.impulse_joints.insert(
                handles[j.body_a],
                handles[j.body_b],
                builder.build(),
                true,
            );
            if j.servo.is_some() {
                servos.push(handle);
            }
            joints.push(handle);
        }
        Rapier {
            world,
            bodies: handles,
            joints,
            servos,
        }
    }

    fn anchors(&self, j: r::ImpulseJointHandle) -> (r::Vector, r::Vector, f32) {
        let joint = self.world.impulse_joints.get(j).expect("joint");
        let b1 = &self.world.bodies[joint.body1()];
        let b2 = &self.world.bodies[joint.body2()];
        let p1 = b1.position().transform_point(joint.data.local_anchor1());
        let p2 = b2.position().transform_point(joint.data.local_anchor2());
        let mut angle = b2.rotation().angle() - b1.rotation().angle();
        angle =
            (angle + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
        (p1, p2, angle)
    }
}

/// What a rapier2d world simulates, without its pipelines (scratch space only, rapier says).
pub struct RapierState {
    islands: r::IslandManager,
    broad_phase: r::BroadPhaseBvh,
    narrow_phase: r::NarrowPhase,
    bodies: r::RigidBodySet,
    colliders: r::ColliderSet,
    impulse_joints: r::ImpulseJointSet,
    multibody_joints: r::MultibodyJointSet,
    ccd_solver: r::CCDSolver,
}

impl Engine for Rapier {
    type State = RapierState;

    fn step(&mut self) {
        self.world.step();
    }

    fn save(&self) -> RapierState {
        let w = &self.world;
        RapierState {
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            ccd_solver: w.ccd_solver.clone(),
        }
    }

    fn restore(&mut self, state: &RapierState) {
        let w = &mut self.world;
        w.islands.clone_from(&state.islands);
        w.broad_phase.clone_from(&state.broad_phase);
        w.narrow_phase.clone_from(&state.narrow_phase);
        w.bodies.clone_from(&state.bodies);
        w.colliders.clone_from(&state.colliders);
        w.impulse_joints.clone_from(&state.impulse_joints);
        w.multibody_joints.clone_from(&state.multibody_joints);
        w.ccd_solver.clone_from(&state.ccd_solver);
    }

    fn sample(&mut self) -> (f64, f64, usize) {
        let gap = self
            .joints
            .iter()
            .map(|&j| {
                let (p1, p2, _) = self.anchors(j);
                f64::from((p1 - p2).length())
            })
            .fold(0.0, f64::max);
        let error: f64 = self
            .servos
            .iter()
            .map(|&j| f64::from(self.anchors(j).2.abs()))
            .sum();
        (gap, error, self.servos.len())
    }

    fn poses(&mut self) -> Vec<(DVec2, f64)> {
        self.bodies
            .iter()
            .map(|&h| {
                let b = &self.world.bodies[h];
                let p = b.translation();
                (
                    DVec2::new(f64::from(p.x), f64::from(p.y)),
                    f64::from(b.rotation().angle()),
                )
            })
            .collect()
    }
}
