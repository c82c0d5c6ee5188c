//! The solver stage of a step: compact body states, then sub-steps of
//! integrate velocities -> warm start -> solve (soft, biased) -> integrate positions -> relax
//! (rigid), then restitution and storing impulses for the next step.

use glam::DVec2;

use crate::body::BodyType;
use crate::contact_pairs::ContactRows;
use crate::contact_solver::{ContactBody, ContactConstraint};
use crate::joint::{BodyFrame, JointKind, JointRecord, NO_BODY, PointRow, ServoPair};
use crate::lanes::LaneSlot;
use crate::levels::Levels;
use crate::math::Rot;
use crate::softness::Softness;
use crate::world::World;

/// The hot per-body state the solver iterates over. Positions are deltas since the step began,
/// so constraints compare small numbers however far the world is from the origin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyState {
    /// Velocity of the centre of mass (m/s).
    pub v: DVec2,
    /// Angular velocity (rad/s).
    pub w: f64,
    /// Displacement of the centre of mass since the step began (m).
    pub dp: DVec2,
    /// Rotation since the step began.
    pub dq: Rot,
    /// Angle turned since the step began (rad): `dq` is the rotation by it.
    pub da: f64,
}

impl BodyState {
    const REST: BodyState = BodyState {
        v: DVec2::ZERO,
        w: 0.0,
        dp: DVec2::ZERO,
        dq: Rot::IDENTITY,
        da: 0.0,
    };
}

/// The states of two different bodies, borrowed together (`a != b`).
#[inline]
pub(crate) fn state_pair(
    states: &mut [BodyState],
    a: u32,
    b: u32,
) -> (&mut BodyState, &mut BodyState) {
    let (a, b) = (a as usize, b as usize);
    debug_assert_ne!(a, b, "a constraint joins two different bodies");
    if a < b {
        let (lo, hi) = states.split_at_mut(b);
        (&mut lo[a], &mut hi[0])
    } else {
        let (lo, hi) = states.split_at_mut(a);
        (&mut hi[0], &mut lo[b])
    }
}

/// Per-body numbers for velocity integration, computed once per step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyMotion {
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

/// Numbers shared by all constraints for one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepContext {
    /// Sub-step (s).
    pub h: f64,
    /// 1 / h (1/s).
    pub inv_h: f64,
    pub joint_softness: Softness,
    pub contact_softness: Softness,
    pub static_softness: Softness,
    /// Restitution applies to points approaching faster than this (m/s).
    pub restitution_threshold: f64,
    /// Largest speed at which overlap is pushed apart (m/s).
    pub max_push_speed: f64,
    pub warm_starting: bool,
}

/// One joint's place in the solve order: a plain revolute joint's index in the compact
/// point-row array, the slot of a joint solved from its record (servos, motors, limits and
/// drag joints: their rows need the joint's settings anyway), or two servoed joints solved
/// side by side (an index into the servo pairs).
#[derive(Clone, Copy, Debug, PartialEq)]
enum JointRow {
    Point(u32),
    Record(u32),
    ServoPair(u32),
}

/// What the joint schedule depends on, per row in joint order: the row, its two body slots and
/// whether a servo pair could take it. With the same keys and the same fixed bodies, last
/// step's schedule is this step's.
#[derive(Clone, Copy, Debug, PartialEq)]
struct RowKey {
    row: JointRow,
    bodies: [u32; 2],
    pairable: bool,
}

/// Last step's joint schedule, reused while the constraint graph is unchanged (a ragdoll's
/// joints stay the same step after step; sorting and packing them every step had cost a tenth
/// of a ragdoll's step).
#[derive(Debug, Default)]
struct JointPlan {
    /// The rows the schedule was made for, and the fixed bodies it assumed.
    keys: Vec<RowKey>,
    fixed: Vec<bool>,
    /// The scheduled order (`ServoPair(p)` for the p-th entry of `pairs`).
    order: Vec<JointRow>,
    /// Each servo pair's two joint slots.
    pairs: Vec<[u32; 2]>,
    /// By joint slot: its pair and lane.
    lanes: Vec<LaneSlot>,
}

impl JointPlan {
    /// No plan: the next schedule makes one.
    fn clear(&mut self) {
        self.keys.clear();
        self.fixed.clear();
        self.order.clear();
        self.pairs.clear();
        self.lanes.clear();
    }

    /// The pair and lane of the joint in `slot`, if the plan pairs it.
    fn lane(&self, slot: u32) -> Option<(usize, usize)> {
        self.lanes.get(slot as usize)?.get()
    }

    /// Sorts the rows `keys` (in joint order) by level and pairs the pairable ones within each
    /// level.
    fn make(&mut self, keys: &[RowKey], fixed: &[bool], levels: &mut Levels) {
        self.clear();
        self.keys.extend_from_slice(keys);
        self.fixed.extend_from_slice(fixed);
        levels.sort(keys.iter().map(|k| k.bodies), fixed);
        for members in levels.each() {
            // A pairable joint of this level waiting for a partner.
            let mut waiting: Option<u32> = None;
            for &i in members {
                let key = keys[i as usize];
                match (key.row, key.pairable) {
                    (JointRow::Record(j), true) => match waiting.take() {
                        Some(first) => {
                            let p = self.pairs.len();
                            self.order.push(JointRow::ServoPair(p as u32));
                            self.pairs.push([first, j]);
                            let top = first.max(j) as usize;
                            if self.lanes.len() <= top {
                                self.lanes.resize(top + 1, LaneSlot::NONE);
                            }
                            self.lanes[first as usize] = LaneSlot::new(p, 0);
                            self.lanes[j as usize] = LaneSlot::new(p, 1);
                        }
                        None => waiting = Some(j),
                    },
                    (row, _) => self.order.push(row),
                }
            }
            self.order.extend(waiting.map(JointRow::Record));
        }
    }
}

/// The joints' rows for one step, in dependency-level order (see [`Levels`]).
#[derive(Debug, Default)]
pub(crate) struct JointRows {
    order: Vec<JointRow>,
    points: Vec<PointRow>,
    pub(crate) servo_pairs: Vec<ServoPair>,
    levels: Levels,
    keys: Vec<RowKey>,
    plan: JointPlan,
    /// How many steps reused the plan (for the test that checks the reuse).
    #[cfg(test)]
    pub(crate) reused: usize,
}

impl JointRows {
    /// Adds joint `slot`, just prepared, to the rows (in joint order) with its schedule key, and
    /// refills its lane of last step's servo pair if it had one: while the joint is at hand, so
    /// that a kept schedule needs no second pass over the joints.
    fn push_prepared(&mut self, slot: u32, joint: &JointRecord) {
        let bodies = [joint.body_a, joint.body_b];
        let JointKind::Revolute(r) = &joint.kind else {
            self.push_row(JointRow::Record(slot), bodies, false);
            return;
        };
        if joint.body_a == NO_BODY {
            self.push_row(JointRow::Record(slot), bodies, false);
        } else if r.is_plain() {
            let row = JointRow::Point(self.points.len() as u32);
            self.points
                .push(r.point_row(slot, joint.body_a, joint.body_b));
            self.push_row(row, bodies, false);
        } else if r.is_pairable() {
            self.push_row(JointRow::Record(slot), bodies, true);
            if let Some((p, k)) = self.plan.lane(slot)
                && let Some(pair) = self.servo_pairs.get_mut(p)
            {
                pair.set_lane(k, r);
            }
        } else {
            self.push_row(JointRow::Record(slot), bodies, false);
        }
    }

    fn push_row(&mut self, row: JointRow, bodies: [u32; 2], pairable: bool) {
        self.order.push(row);
        self.keys.push(RowKey {
            row,
            bodies,
            pairable,
        });
    }

    /// Sorts the rows (built in joint order by [`JointRows::push_prepared`]) by level and pairs,
    /// within each level, the servoed joints [`ServoPair`] can solve (when `pairing`; otherwise
    /// leaves joint order); `fixed` as for [`Levels::sort`]. The sort and pairing are redone,
    /// and the pairs packed anew, only when the rows, their bodies, their pairability or the
    /// fixed bodies changed since the last step; otherwise `push_prepared` has refilled the
    /// pairs. Plain joints are not paired: for a grid's 20 000 the schedule and the jumps
    /// through memory it makes cost more than the second lane saves (measured: 13 % slower).
    fn schedule(&mut self, joints: &[JointRecord], fixed: &[bool], pairing: bool) {
        let JointRows {
            order,
            servo_pairs,
            levels,
            keys,
            plan,
            #[cfg(test)]
            reused,
            ..
        } = self;
        // Fewer than two joints a pair could take (chains, grids): joint order, as built.
        if !pairing || keys.iter().filter(|k| k.pairable).nth(1).is_none() {
            servo_pairs.clear();
            plan.clear();
            return;
        }
        if *keys == plan.keys && fixed == plan.fixed.as_slice() {
            #[cfg(test)]
            {
                *reused += 1;
            }
        } else {
            plan.make(keys, fixed, levels);
            Self::pack(joints, fixed, plan, servo_pairs);
        }
        order.clear();
        order.extend_from_slice(&plan.order);
    }

    /// Packs the plan's servo pairs from the prepared joints.
    fn pack(
        joints: &[JointRecord],
        fixed: &[bool],
        plan: &JointPlan,
        servo_pairs: &mut Vec<ServoPair>,
    ) {
        let bodies = |j: u32| {
            let r = &joints[j as usize];
            [r.body_a, r.body_b]
        };
        servo_pairs.clear();
        servo_pairs.extend(
            plan.pairs
                .iter()
                .map(|&[a, b]| ServoPair::empty([a, b], [bodies(a), bodies(b)], fixed)),
        );
        // Only pairable (revolute) joints have lanes.
        for (slot, lane) in plan.lanes.iter().enumerate() {
            if let (Some((p, k)), JointKind::Revolute(r)) = (lane.get(), &joints[slot].kind)
                && let Some(pair) = servo_pairs.get_mut(p)
            {
                pair.set_lane(k, r);
            }
        }
    }

    fn warm_start(&self, joints: &[JointRecord], states: &mut [BodyState]) {
        for row in &self.order {
            match *row {
                JointRow::Point(k) => self.points[k as usize].warm_start(states),
                JointRow::Record(j) => joints[j as usize].warm_start(states),
                JointRow::ServoPair(p) => self.servo_pairs[p as usize].warm_start(states),
            }
        }
    }

    fn solve(
        &mut self,
        joints: &mut [JointRecord],
        states: &mut [BodyState],
        ctx: &StepContext,
        use_bias: bool,
    ) {
        // All plain and unpaired (a chain): the compact array in order, without the dispatch.
        if self.servo_pairs.is_empty() && self.points.len() == self.order.len() {
            for p in &mut self.points {
                p.solve(states, ctx, use_bias);
            }
            return;
        }
        for row in &self.order {
            match *row {
                JointRow::Point(k) => self.points[k as usize].solve(states, ctx, use_bias),
                JointRow::Record(j) => joints[j as usize].solve(states, ctx, use_bias),
                JointRow::ServoPair(p) => {
                    self.servo_pairs[p as usize].solve(states, ctx, use_bias);
                }
            }
        }
    }

    /// Writes the point rows' and pairs' impulses back into their joints, for reports and warm
    /// starting.
    fn store(&self, joints: &mut [JointRecord]) {
        for p in &self.points {
            if let JointKind::Revolute(r) = &mut joints[p.joint as usize].kind {
                r.impulses.linear = p.linear;
            }
        }
        for pair in &self.servo_pairs {
            for (k, &j) in pair.joints.iter().enumerate() {
                if let JointKind::Revolute(r) = &mut joints[j as usize].kind {
                    pair.unpack(k, r);
                }
            }
        }
    }
}

/// Scratch arrays reused every step, so a warm world allocates nothing.
#[derive(Debug, Default)]
pub(crate) struct Solver {
    pub states: Vec<BodyState>,
    motions: Vec<BodyMotion>,
    constraints: Vec<ContactConstraint>,
    pub(crate) contact_rows: ContactRows,
    fixed: Vec<bool>,
    pub(crate) joint_rows: JointRows,
    /// Off: every constraint alone, in sequence (the reference the lanes must equal).
    #[cfg(test)]
    pub sequential: bool,
}

impl World {
    pub(crate) fn solve(&mut self, dt: f64) {
        let World {
            def,
            bodies,
            joints,
            contacts,
            solver,
            ..
        } = self;
        let substeps = def.substeps.max(1);
        let h = dt / f64::from(substeps);
        let inv_h = 1.0 / h;
        let contact_hertz = def.contact_hertz.min(0.125 * inv_h);
        let ctx = StepContext {
            h,
            inv_h,
            joint_softness: Softness::new(
                def.joint_hertz.min(0.25 * inv_h),
                def.joint_damping_ratio,
                h,
            ),
            contact_softness: Softness::new(contact_hertz, def.contact_damping_ratio, h),
            static_softness: Softness::new(2.0 * contact_hertz, def.contact_damping_ratio, h),
            restitution_threshold: def.restitution_threshold,
            max_push_speed: def.max_contact_push_speed,
            warm_starting: def.enable_warm_starting,
        };
        let max_linear_speed = def.max_linear_speed;
        let max_angular_speed = 0.25 * std::f64::consts::PI * inv_h;

        // Body states and integration constants.
        solver.states.clear();
        solver.motions.clear();
        for b in bodies.iter() {
            let moving = b.alive && b.body_type != BodyType::Static;
            solver.states.push(if moving {
                BodyState {
                    v: b.linear_velocity,
                    w: b.angular_velocity,
                    ..BodyState::REST
                }
            } else {
                BodyState::REST
            });
            let dynamic = b.alive && b.is_dynamic();
            solver.motions.push(BodyMotion {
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
                linear_factor: 1.0 / (1.0 + h * b.linear_damping),
                angular_factor: 1.0 / (1.0 + h * b.angular_damping),
                kind: if !moving {
                    0
                } else if dynamic {
                    2
                } else {
                    1
                },
            });
        }

        // Prepare joints: compact rows, in joint order.
        let rows = &mut solver.joint_rows;
        rows.order.clear();
        rows.points.clear();
        rows.keys.clear();
        let frame = |i: u32| {
            let b = &bodies[i as usize];
            BodyFrame {
                center: b.center,
                local_center: b.local_center,
                rot: b.rot,
                angle: b.angle,
                inv_mass: b.inv_mass,
                inv_inertia: b.inv_inertia,
            }
        };
        for (i, j) in joints.iter_mut().enumerate() {
            if !j.alive {
                continue;
            }
            let a = (j.body_a != NO_BODY).then(|| frame(j.body_a));
            j.prepare(a.as_ref(), &frame(j.body_b), &ctx);
            rows.push_prepared(i as u32, j);
        }

        // Prepare contacts.
        solver.constraints.clear();
        let contact_body = |i: u32| {
            let b = &bodies[i as usize];
            ContactBody {
                center: b.center,
                v: b.linear_velocity,
                w: b.angular_velocity,
                inv_mass: b.inv_mass,
                inv_inertia: b.inv_inertia,
                is_static: b.body_type == BodyType::Static,
            }
        };
        for (i, c) in contacts.iter().enumerate() {
            if c.manifold.count == 0 {
                continue;
            }
            let (a, b) = (contact_body(c.body_a), contact_body(c.body_b));
            solver
                .constraints
                .push(ContactConstraint::prepare(i as u32, c, &a, &b, &ctx));
            solver.contact_rows.push_prepared(&solver.constraints);
        }

        // Joints and contacts in level order, paired for the two-lane rows (the same results
        // as in sequence).
        solver.fixed.clear();
        solver
            .fixed
            .extend(solver.motions.iter().map(|m| m.kind == 0));
        #[cfg(test)]
        let pairing = !solver.sequential;
        #[cfg(not(test))]
        let pairing = true;
        solver.joint_rows.schedule(joints, &solver.fixed, pairing);
        solver
            .contact_rows
            .schedule(&solver.constraints, &solver.fixed, pairing);

        let Solver {
            states,
            motions,
            constraints,
            contact_rows,
            joint_rows,
            ..
        } = solver;
        // A drag joint's missing body A is never read; the joint solves on B alone.
        for _ in 0..substeps {
            // Integrate velocities.
            for (s, m) in states.iter_mut().zip(motions.iter()) {
                if m.kind != 2 {
                    continue;
                }
                let mut v = m.linear_factor * (s.v + m.dv);
                let mut w = m.angular_factor * (s.w + m.dw);
                let speed2 = v.length_squared();
                if speed2 > max_linear_speed * max_linear_speed {
                    v *= max_linear_speed / speed2.sqrt();
                }
                if w.abs() > max_angular_speed {
                    w = w.signum() * max_angular_speed;
                }
                s.v = v;
                s.w = w;
            }
            // Warm start.
            joint_rows.warm_start(joints, states);
            contact_rows.warm_start(constraints, states);
            // Solve with bias.
            joint_rows.solve(joints, states, &ctx, true);
            contact_rows.solve(constraints, states, &ctx, true);
            // Integrate positions.
            for (s, m) in states.iter_mut().zip(motions.iter()) {
                if m.kind == 0 {
                    continue;
                }
                s.dp += h * s.v;
                s.dq = s.dq.integrate(h * s.w);
                s.da += h * s.w;
            }
            // Relax without bias.
            joint_rows.solve(joints, states, &ctx, false);
            contact_rows.solve(constraints, states, &ctx, false);
        }
        contact_rows.unpack(constraints);
        for c in constraints.iter_mut() {
            c.apply_restitution(states, &ctx);
        }
        for c in constraints.iter() {
            c.store(contacts);
        }
        joint_rows.store(joints);
        self.last_inv_h = inv_h;
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use crate::samples::Scene;
    use crate::{BodyType, World, WorldDef};

    /// Steps `scene` with the paired lanes and strictly in sequence; returns both state hashes
    /// and the most pairs (one-point contacts, two-point contacts, joints) seen in a step.
    fn both_ways(scene: &Scene, hz: f64, substeps: u32, steps: usize) -> (u64, u64, [usize; 3]) {
        let mut hashes = [0; 2];
        let mut most = [0; 3];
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
                let (ones, twos) = world.solver.contact_rows.pair_counts();
                let joints = world.solver.joint_rows.servo_pairs.len();
                for (m, n) in most.iter_mut().zip([ones, twos, joints]) {
                    *m = (*m).max(n);
                }
            }
            hashes[k] = world.state_hash();
        }
        (hashes[0], hashes[1], most)
    }

    #[test]
    fn paired_lanes_equal_the_sequential_solve_bit_for_bit() {
        // Boxes on boxes (two-point contacts in pairs), ragdolls (servoed joints in pairs,
        // their feet's contacts), and a pile where everything touches everything.
        let mut stack = Scene::default();
        stack.box_ground(0.0, 20.0, 0.6);
        stack.pyramid(DVec2::ZERO, 12, 0.5, 0.0);
        let mut ragdolls = Scene::default();
        ragdolls.ragdoll_row(3, 1.5);
        let mut pile = Scene::default();
        pile.ragdoll_pile(4);
        // (The pile's ragdolls are limp: no servos to pair.)
        let mut formed = [0; 3];
        for (name, scene, hz, substeps, servos) in [
            ("pyramid", &stack, 60.0, 4, false),
            ("ragdolls", &ragdolls, 480.0, 2, true),
            ("pile", &pile, 60.0, 4, false),
        ] {
            let (paired, sequential, most) = both_ways(scene, hz, substeps, 240);
            assert_eq!(paired, sequential, "{name}: lanes differ from the sequence");
            assert_eq!(most[2] > 0, servos, "{name}: joint pairs {}", most[2]);
            for (f, m) in formed.iter_mut().zip(most) {
                *f += m;
            }
        }
        // Every kind of pair was exercised.
        assert!(formed.iter().all(|&f| f > 0), "pairs formed: {formed:?}");
    }

    #[test]
    fn the_joint_schedule_is_kept_while_the_joints_stay_and_redone_when_they_change() {
        let mut scene = Scene::default();
        let parts = scene.ragdoll_row(3, 1.5);
        let steps = 240;
        let mut hashes = [0; 2];
        for (k, sequential) in [false, true].into_iter().enumerate() {
            let mut world = World::new(WorldDef {
                substeps: 2,
                ..WorldDef::default()
            })
            .expect("world");
            let built = scene.build(&mut world).expect("scene");
            let ragdoll = parts[1].resolve(&built);
            world.solver.sequential = sequential;
            for step in 0..steps {
                // Three changes to what the schedule depends on: a joint that can no longer be
                // paired, a body that becomes static, a joint that goes.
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
            }
        }
        assert_eq!(
            hashes[0], hashes[1],
            "reused schedules differ from the sequence"
        );
    }
}
