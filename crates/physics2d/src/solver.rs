//! The solver stage of a step: compact body states, then sub-steps of
//! integrate velocities -> warm start -> solve (soft, biased) -> integrate positions -> relax
//! (rigid), then restitution and storing impulses for the next step.

use glam::DVec2;

use crate::body::BodyType;
use crate::contact::rows::ContactRows;
use crate::contact::shock::ShockRows;
use crate::joint::JointRows;
use crate::softness::Softness;
use crate::step::{BodyState, StepContext};
use crate::world::World;

/// Per-body numbers for velocity integration, computed once per step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Integration {
    /// Velocity change per sub-step from gravity and applied force (m/s).
    dv: DVec2,
    /// Angular velocity change per sub-step from applied torque (rad/s).
    dw: f64,
    /// Velocity factors 1 / (1 + h damping).
    linear_factor: f64,
    angular_factor: f64,
    /// 0: static or dead (never moves), 1: kinematic (moves, no forces), 2: dynamic.
    kind: u8,
}

impl Integration {
    /// One sub-step's velocity change of a dynamic body's state `s`, its speeds capped at
    /// `max_linear_speed` (m/s) and `max_angular_speed` (rad/s); other bodies' states stay.
    #[inline(always)]
    fn integrate(&self, s: &mut BodyState, max_linear_speed: f64, max_angular_speed: f64) {
        if self.kind != 2 {
            return;
        }
        let mut v = self.linear_factor * (s.v + self.dv);
        let mut w = self.angular_factor * (s.w + self.dw);
        let speed2 = v.length_squared();
        if speed2 > max_linear_speed * max_linear_speed {
            v = capped(v, speed2, max_linear_speed);
        }
        if w.abs() > max_angular_speed {
            w = w.signum() * max_angular_speed;
        }
        s.v = v;
        s.w = w;
    }
}

/// The velocity factor `1 / (1 + h damping)` of a sub-step `h` (s) for `damping` (1/s): exactly
/// 1 without damping, the common case, without the division.
#[inline]
fn damping_factor(h: f64, damping: f64) -> f64 {
    if damping == 0.0 {
        1.0
    } else {
        1.0 / (1.0 + h * damping)
    }
}

/// `v` (m/s), of squared length `speed2`, scaled down to length `max` (m/s). Out of line and
/// cold: inline, the compiler computed the square root and the division for every body every
/// sub-step and then kept `v` (the walking character's step took 3 % longer).
#[cold]
#[inline(never)]
fn capped(v: DVec2, speed2: f64, max: f64) -> DVec2 {
    v * (max / speed2.sqrt())
}

/// Scratch arrays reused every step, so a warm world allocates nothing.
#[derive(Clone, Debug, Default)]
pub(crate) struct Solver {
    pub states: Vec<BodyState>,
    motions: Vec<Integration>,
    pub(crate) contact_rows: ContactRows,
    pub(crate) shock: ShockRows,
    fixed: Vec<bool>,
    pub(crate) joint_rows: JointRows,
    /// Off: every constraint alone, in sequence (joints in colour order, contacts in contact
    /// order: the reference the lanes must equal).
    #[cfg(test)]
    pub sequential: bool,
    /// How many manifolds the collide stage reused rather than recomputed, so far.
    #[cfg(test)]
    pub reused_manifolds: usize,
}

impl Solver {
    /// Whether the constraints are scheduled by level and batched: always, but for the tests'
    /// reference that solves every constraint alone, in sequence.
    pub(crate) fn batching(&self) -> bool {
        #[cfg(test)]
        {
            !self.sequential
        }
        #[cfg(not(test))]
        {
            true
        }
    }
}

impl World {
    /// The numbers shared by the constraints of a step of `dt` (s).
    pub(crate) fn step_context(&self, dt: f64) -> StepContext {
        let def = &self.def;
        let h = dt / f64::from(def.substeps.max(1));
        let inv_h = 1.0 / h;
        let contact_hertz = def.contact_hertz_at(dt);
        StepContext {
            h,
            inv_h,
            inv_dt: 1.0 / dt,
            joint_softness: Softness::new(def.joint_hertz_at(dt), def.joint_damping_ratio, h),
            contact_softness: Softness::new(contact_hertz, def.contact_damping_ratio, h),
            static_softness: Softness::new(2.0 * contact_hertz, def.contact_damping_ratio, h),
            restitution_threshold: def.restitution_threshold,
            max_push_speed: def.max_contact_push_speed,
            warm_starting: def.enable_warm_starting,
        }
    }

    /// The solver stage of a step with `ctx` (from [`World::step_context`]); the collide stage
    /// has prepared the contact constraints.
    pub(crate) fn solve(&mut self, ctx: &StepContext) {
        let World {
            def,
            bodies,
            joints,
            contacts,
            solver,
            ..
        } = self;
        let ctx = *ctx;
        let substeps = def.substeps.max(1);
        let (h, inv_h) = (ctx.h, ctx.inv_h);
        let max_linear_speed = def.max_linear_speed;
        let max_angular_speed = 0.25 * std::f64::consts::PI * inv_h;

        // Body states and integration constants.
        solver.states.clear();
        solver.motions.clear();
        for b in bodies.iter() {
            let moving = b.alive && b.body_type != BodyType::Static;
            let mut state = if moving {
                BodyState {
                    v: b.linear_velocity,
                    w: b.angular_velocity,
                    ..BodyState::REST
                }
            } else {
                BodyState::REST
            };
            let dynamic = b.alive && b.is_dynamic();
            let motion = Integration {
                dv: if dynamic {
                    h * (b.inv_mass * b.force + b.gravity_scale * def.gravity)
                } else {
                    DVec2::ZERO
                },
                dw: if dynamic {
                    h * b.inv_inertia * b.torque
                } else {
                    0.0
                },
                linear_factor: damping_factor(h, b.linear_damping),
                angular_factor: damping_factor(h, b.angular_damping),
                kind: if !moving {
                    0
                } else if dynamic {
                    2
                } else {
                    1
                },
            };
            // The first sub-step's velocity integration, while the body is at hand.
            motion.integrate(&mut state, max_linear_speed, max_angular_speed);
            solver.states.push(state);
            solver.motions.push(motion);
        }

        let batching = solver.batching();

        // Prepare joints (see `JointRows::prepare`).
        let refresh = solver.joint_rows.prepare(joints, bodies, &ctx, batching);

        // (The contacts were prepared with their manifolds, in the collide stage.)

        // Joints (in colour order) and contacts in level order, batched for the lanes' rows (the
        // same results as in sequence).
        solver.fixed.clear();
        solver
            .fixed
            .extend(solver.motions.iter().map(|m| m.kind == 0));
        if !refresh {
            solver
                .joint_rows
                .schedule(joints, bodies, &solver.fixed, &ctx);
        }
        solver.contact_rows.schedule(&solver.fixed);
        let rows = &solver.contact_rows;
        let might = def.enable_shock_propagation && rows.might_shock();
        solver
            .shock
            .prepare(might, rows.keys(), rows.slots(), contacts, bodies, &ctx);

        let Solver {
            states,
            motions,
            contact_rows,
            shock,
            joint_rows,
            fixed,
            ..
        } = solver;
        // A drag joint's missing body A is never read; the joint solves on B alone.
        for substep in 0..substeps {
            // Integrate velocities (the first sub-step's came with the states).
            if substep > 0 {
                for (s, m) in states.iter_mut().zip(motions.iter()) {
                    m.integrate(s, max_linear_speed, max_angular_speed);
                }
            }
            // Warm start.
            joint_rows.warm_start(joints, states);
            contact_rows.warm_start(states);
            // Solve with bias.
            joint_rows.solve(joints, states, &ctx, true);
            contact_rows.solve(states, &ctx, true);
            shock.solve(states, &ctx);
            // Integrate positions (of the bodies that move: `fixed`, a byte a body, is a
            // sixth of the integration constants to read).
            for (s, &fixed) in states.iter_mut().zip(fixed.iter()) {
                if fixed {
                    continue;
                }
                s.dp += h * s.v;
                s.dq = s.dq.integrate(h * s.w);
                s.da += h * s.w;
            }
            // Relax without bias.
            joint_rows.solve(joints, states, &ctx, false);
            contact_rows.solve(states, &ctx, false);
        }
        contact_rows.finish(states, &ctx, contacts);
        joint_rows.finish(joints, refresh);
        self.last_inv_h = inv_h;
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use crate::samples::{Scene, SceneBody, SceneHandles, SceneShape};
    use crate::{BodyType, World, WorldDef};

    /// A world of `substeps` sub-steps with `scene` built in it, solving batched or (`sequential`)
    /// every constraint alone in sequence.
    fn world_with(scene: &Scene, substeps: u32, sequential: bool) -> (World, SceneHandles) {
        let mut world = World::new(WorldDef {
            substeps,
            ..WorldDef::default()
        })
        .expect("world");
        let built = scene.build(&mut world).expect("scene");
        world.solver.sequential = sequential;
        (world, built)
    }

    /// Steps `scene` with the batched lanes and strictly in sequence; returns both state hashes
    /// and the most batches (one-point contacts, two-point contacts, servoed joints, plain joints)
    /// seen in a step.
    fn both_ways(scene: &Scene, hz: f64, substeps: u32, steps: usize) -> (u64, u64, [usize; 4]) {
        let mut hashes = [0; 2];
        let mut most = [0; 4];
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let mut world = World::new(WorldDef {
                substeps,
                ..WorldDef::default()
            })
            .expect("world");
            scene.build(&mut world).expect("scene");
            world.solver.sequential = sequential;
            for _ in 0..steps {
                world.step(1.0 / hz).expect("step");
                let (ones, twos) = world.solver.contact_rows.batch_counts();
                let servos = world.solver.joint_rows.servo_batches.len();
                let plain = world.solver.joint_rows.point_batches.len();
                for (m, n) in most.iter_mut().zip([ones, twos, servos, plain]) {
                    *m = (*m).max(n);
                }
            }
            hashes[k] = world.state_hash();
        }
        (hashes[0], hashes[1], most)
    }

    #[test]
    fn batched_lanes_equal_the_sequential_solve_bit_for_bit() {
        // Boxes on boxes (two-point contacts in batches), ragdolls (servoed joints in batches,
        // their feet's contacts), a pile where everything touches everything, and a grid of
        // plain joints (in point batches) with a thrown ball hitting it.
        let mut stack = Scene::default();
        stack.box_ground(0.0, 20.0, 0.6);
        stack.pyramid(DVec2::ZERO, 12, 0.5, 0.0);
        let mut ragdolls = Scene::default();
        ragdolls.ragdoll_row(3, 1.5);
        let mut pile = Scene::default();
        pile.ragdoll_pile(4);
        let mut grid = Scene::default();
        grid.joint_grid(DVec2::ZERO, 12);
        grid.add_body(SceneBody {
            velocity: DVec2::new(12.0, 0.0),
            ..SceneBody::new(
                BodyType::Dynamic,
                DVec2::new(-3.0, -5.0),
                SceneShape::Circle {
                    center: DVec2::ZERO,
                    radius: 0.6,
                },
            )
        });
        // (The pile's ragdolls are limp: no servos to batch; the ragdolls' and the pile's joints
        // all have limits: none is plain.)
        let mut formed = [0; 4];
        for (name, scene, hz, substeps, servos, plain) in [
            ("pyramid", &stack, 60.0, 4, false, false),
            ("ragdolls", &ragdolls, 480.0, 2, true, false),
            ("pile", &pile, 60.0, 4, false, false),
            ("grid", &grid, 60.0, 4, false, true),
        ] {
            let (batched, sequential, most) = both_ways(scene, hz, substeps, 240);
            assert_eq!(
                batched, sequential,
                "{name}: lanes differ from the sequence"
            );
            assert_eq!(most[2] > 0, servos, "{name}: servo batches {}", most[2]);
            assert_eq!(most[3] > 0, plain, "{name}: point batches {}", most[3]);
            for (f, m) in formed.iter_mut().zip(most) {
                *f += m;
            }
        }
        // Every kind of batch was exercised.
        assert!(formed.iter().all(|&f| f > 0), "batches formed: {formed:?}");
    }

    #[test]
    fn a_servoed_joint_alone_in_its_colour_is_solved_from_its_record_as_in_the_sequence() {
        // Ten ragdolls' 150 servoed joints leave a joint alone in one of their colours: it is
        // solved from its record, whose numbers must be this step's (the joints in batches are
        // prepared straight into their lanes), both the step the plan is made and the steps
        // that keep it.
        let mut ragdolls = Scene::default();
        ragdolls.ragdoll_row(10, 1.5);
        let mut world = World::new(WorldDef::default()).expect("world");
        ragdolls.build(&mut world).expect("scene");
        world.step(1.0 / 60.0).expect("step");
        let alone = world.solver.joint_rows.solved_from_records();
        assert!(
            alone > 0,
            "no servoed joint alone: the case is not exercised"
        );
        for (hz, substeps) in [(60.0, 4), (2000.0, 1)] {
            let (batched, sequential, most) = both_ways(&ragdolls, hz, substeps, 120);
            assert!(most[2] > 0, "servo batches formed");
            assert_eq!(
                batched, sequential,
                "{hz} Hz x {substeps}: lanes and records differ from the sequence"
            );
        }
    }

    #[test]
    fn bouncing_and_resting_contacts_in_batches_equal_the_sequence_bit_for_bit() {
        // Boxes and balls dropped onto the ground side by side, every other one bouncy: lanes
        // that bounce (their impulses go back to the constraints for restitution) and lanes
        // that do not (stored straight into the contacts).
        let mut scene = Scene::default();
        scene.box_ground(0.0, 20.0, 0.6);
        for i in 0..16 {
            let x = -9.0 + 1.2 * i as f64;
            let shape = if i % 4 < 2 {
                SceneShape::Box {
                    center: DVec2::ZERO,
                    half: DVec2::splat(0.4),
                }
            } else {
                SceneShape::Circle {
                    center: DVec2::ZERO,
                    radius: 0.4,
                }
            };
            scene.add_body(SceneBody::new(
                BodyType::Dynamic,
                DVec2::new(x, 1.5 + 0.05 * i as f64),
                shape,
            ));
        }
        let mut hashes = [0; 2];
        let mut lanes = (0, 0);
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let mut world = World::new(WorldDef::default()).expect("world");
            scene.build(&mut world).expect("scene");
            world.solver.sequential = sequential;
            // The ground is shape 0; every other falling shape bounces.
            for shape in world.shapes.iter_mut().skip(1).step_by(2) {
                shape.restitution = 0.8;
            }
            let mut top = 0.0_f64;
            for step in 0..240 {
                world.step(1.0 / 60.0).expect("step");
                let (bouncing, resting) = world.solver.contact_rows.bouncing_lanes();
                lanes = (lanes.0.max(bouncing), lanes.1.max(resting));
                if step > 60 {
                    top = top.max(world.bodies.iter().map(|b| b.center.y).fold(0.0, f64::max));
                }
            }
            // The bouncy ones are still bouncing after the first second (they land at 0.5 s).
            assert!(top > 0.6, "highest centre after the first second: {top} m");
            hashes[k] = world.state_hash();
        }
        assert!(
            lanes.0 > 0 && lanes.1 > 0,
            "lanes bouncing and not: {lanes:?}"
        );
        assert_eq!(
            hashes[0], hashes[1],
            "the batched solve differs from the sequence"
        );
    }

    #[test]
    fn the_joint_schedule_is_kept_while_the_joints_stay_and_redone_when_they_change() {
        let mut scene = Scene::default();
        let parts = scene.ragdoll_row(3, 1.5);
        let steps = 240;
        let mut hashes = [0; 2];
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let (mut world, built) = world_with(&scene, 2, sequential);
            let ragdoll = parts[1].resolve(&built);
            for step in 0..steps {
                // Three changes to what the schedule depends on: a joint that can no longer be
                // batched, a body that becomes static, a joint that goes.
                match step {
                    60 => world.set_servo(ragdoll.joints[3], None).expect("servo"),
                    120 => world
                        .set_body_type(ragdoll.bodies[5], BodyType::Static)
                        .expect("static"),
                    180 => world.destroy_joint(ragdoll.joints[7]).expect("destroy"),
                    _ => {}
                }
                world.step(1.0 / 480.0).expect("step");
                assert!(!world.has_non_finite(), "step {step}");
            }
            hashes[k] = world.state_hash();
            if !sequential {
                // Made in the first step and after each change; kept in every other step.
                assert_eq!(world.solver.joint_rows.reused, steps - 4);
            }
        }
        assert_eq!(
            hashes[0], hashes[1],
            "reused schedules differ from the sequence"
        );
    }

    #[test]
    fn every_change_to_a_joint_or_a_body_s_mass_reaches_the_kept_rows() {
        // Between steps that only refresh the kept rows' geometry, the setters change what the
        // rows hold: servo targets and gains (which a refresh takes into the lanes), limits, a
        // body's mass and centre, a shape added to a body, the time step, the sub-steps, a
        // motor turned on (the joint then solved from its record) and off, a servo removed and
        // put back, a joint created. The step after each but the servos' new settings prepares
        // every joint from its record; the results are the sequence's bit for bit, and so are
        // the joints' torques and forces read after every step (from the rows that hold them).
        use crate::{Circle, MassData, Servo, Shape, ShapeDef};
        let mut scene = Scene::default();
        let parts = scene.ragdoll_row(3, 1.5);
        let steps = 200;
        let changes = 10;
        let mut hashes = [0; 2];
        let mut readings: [Vec<_>; 2] = Default::default();
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let (mut world, built) = world_with(&scene, 2, sequential);
            let ragdoll = parts[1].resolve(&built);
            let neighbour = parts[2].resolve(&built);
            let mut dt = 1.0 / 480.0;
            for step in 0..steps {
                match step {
                    20 => {
                        for &j in &ragdoll.joints {
                            let s = world.servo(j).expect("joint").expect("servo");
                            let servo = Servo {
                                target_angle: s.target_angle + 0.3,
                                stiffness: 2.0 * s.stiffness,
                                damping: 0.5 * s.damping,
                                ..s
                            };
                            world.set_servo(j, Some(servo)).expect("servo");
                        }
                    }
                    40 => {
                        for &j in &ragdoll.joints {
                            world.set_limits(j, true, -0.2, 0.1).expect("limits");
                        }
                    }
                    60 => {
                        let data = MassData {
                            mass: 3.0,
                            center: DVec2::new(0.02, -0.01),
                            inertia: 0.05,
                        };
                        world.set_mass_data(ragdoll.bodies[4], data).expect("mass");
                    }
                    80 => {
                        let def = ShapeDef {
                            density: 4000.0,
                            ..ShapeDef::default()
                        };
                        let circle = Shape::Circle(Circle {
                            center: DVec2::new(0.05, 0.0),
                            radius: 0.05,
                        });
                        world
                            .create_shape(ragdoll.bodies[6], &def, circle)
                            .expect("shape");
                    }
                    100 => dt = 1.0 / 400.0,
                    120 => world.set_substeps(3).expect("substeps"),
                    140 => world
                        .set_motor(ragdoll.joints[2], true, 1.0, 5.0)
                        .expect("motor"),
                    160 => world
                        .set_motor(ragdoll.joints[2], false, 0.0, 0.0)
                        .expect("motor"),
                    170 => world.set_servo(ragdoll.joints[5], None).expect("servo"),
                    175 => {
                        let servo = Servo {
                            stiffness: 300.0,
                            damping: 30.0,
                            max_torque: 200.0,
                            ..Servo::default()
                        };
                        world
                            .set_servo(ragdoll.joints[5], Some(servo))
                            .expect("servo");
                    }
                    180 => {
                        // The two ragdolls' roots held together at the point between them.
                        let (a, b) = (ragdoll.bodies[0], neighbour.bodies[0]);
                        let between = 0.5
                            * (world.body_center(a).expect("a") + world.body_center(b).expect("b"));
                        let def = world.revolute_def_at(a, b, between).expect("def");
                        world.create_revolute_joint(&def).expect("joint");
                    }
                    _ => {}
                }
                world.step(dt).expect("step");
                assert!(!world.has_non_finite(), "step {step}");
                for &j in ragdoll.joints.iter().chain(&neighbour.joints) {
                    let torques = world.joint_torques(j).expect("torques");
                    let force = world.joint_force(j).expect("force");
                    readings[k].push((torques, force));
                }
            }
            hashes[k] = world.state_hash();
            if !sequential {
                // Every step refreshed the kept rows but the first and those after a change.
                assert_eq!(world.solver.joint_rows.refreshed, steps - 1 - changes);
            }
        }
        assert_eq!(hashes[0], hashes[1], "kept rows differ from the sequence");
        assert!(
            readings[0] == readings[1],
            "torques or forces differ from the sequence"
        );
    }

    #[test]
    fn a_grid_keeps_its_point_batches_until_a_joint_goes() {
        let mut scene = Scene::default();
        scene.joint_grid(DVec2::ZERO, 8);
        let steps = 120;
        let mut hashes = [0; 2];
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let mut world = World::new(WorldDef::default()).expect("world");
            let built = scene.build(&mut world).expect("scene");
            world.solver.sequential = sequential;
            for step in 0..steps {
                if step == 60 {
                    world.destroy_joint(built.joints[30]).expect("destroy");
                }
                world.step(1.0 / 60.0).expect("step");
            }
            hashes[k] = world.state_hash();
            if !sequential {
                let rows = &world.solver.joint_rows;
                // Made in the first step and after the joint went; kept in every other step.
                assert_eq!(rows.reused, steps - 2);
                let batched: usize = rows.point_batches.iter().map(|p| p.joints().len()).sum();
                assert!(batched > 80, "{batched} joints in batches");
            }
        }
        assert_eq!(
            hashes[0], hashes[1],
            "point batches differ from the sequence"
        );
    }

    #[test]
    fn the_contact_schedule_is_kept_while_contacts_rest_and_redone_when_they_change() {
        let mut scene = Scene::default();
        scene.box_ground(0.0, 10.0, 0.6);
        let boxes = scene.pyramid(DVec2::ZERO, 8, 0.5, 0.0);
        let steps = 600;
        let mut hashes = [0; 2];
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let mut world = World::new(WorldDef::default()).expect("world");
            let built = scene.build(&mut world).expect("scene");
            world.solver.sequential = sequential;
            let mut reused_before = 0;
            for step in 0..steps {
                if step == 300 {
                    // A box taken out of the resting pyramid: contacts go, others move.
                    reused_before = world.solver.contact_rows.reused;
                    world
                        .destroy_body(built.bodies[boxes[20]])
                        .expect("destroy");
                }
                world.step(1.0 / 60.0).expect("step");
            }
            hashes[k] = world.state_hash();
            if !sequential {
                let reused = world.solver.contact_rows.reused;
                // Most steps of a pyramid at rest keep the schedule, before and after the
                // change; the change and the settling after it make new ones.
                assert!(reused_before > 200, "reused {reused_before} of 300 steps");
                assert!(
                    reused - reused_before > 150,
                    "reused {reused} of {steps} steps"
                );
                assert!(reused < steps - 1, "never made anew: {reused}");
                // Plans left part-way: the constraints kept only in lanes were written out for
                // the new plan (and the hashes below check them).
                let written = world.solver.contact_rows.written_out;
                assert!(written > 0, "no constraint written out from its lane");
            }
        }
        assert_eq!(
            hashes[0], hashes[1],
            "reused schedules differ from the sequence"
        );
    }
}
