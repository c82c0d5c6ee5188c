//! The world: all bodies, shapes, joints and contacts, and the step.

use glam::DVec2;

use crate::body::{Body, BodyType};
use crate::collision::Aabb;
use crate::collision::broad_phase::BroadPhase;
use crate::collision::toi::{Sweep, time_of_impact};
use crate::contact::{Contact, ContactPair};
use crate::error::{PhysicsError, check_finite};
use crate::joint::JointRecord;
use crate::math::Rot;
use crate::shape::store::ShapeRecord;
use crate::solver::Solver;

/// Everything needed to create a world. `Default` gives Box2D v3's constants but for the
/// contact stiffness (60 Hz where Box2D has 30) and `contact_reuse_distance` (against static
/// bodies; between moving ones Box2D's).
///
/// Stiffness, sub-steps and the time step combine in one way, for contacts and joints alike:
/// a step of `dt` runs `substeps` sub-steps of `h = dt / substeps`, and a row's stiffness is
/// its field capped by the sub-step rate `1 / h`: [`WorldDef::contact_hertz_at`] and
/// [`WorldDef::joint_hertz_at`] give what a step uses (the crate's `docs/softness.md` has a
/// table). The default world stepped at 60 Hz x 4 sub-steps gives contacts 30 Hz (static
/// ones 60) and joints 60 Hz; the walker's 240 Hz x 2 and anything faster give both 60 Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldDef {
    /// Gravity (m/s^2).
    pub gravity: DVec2,
    /// Sub-steps per step (>= 1).
    pub substeps: u32,
    /// Largest contact stiffness (Hz): a step uses at most 1/8 of its sub-step rate
    /// ([`WorldDef::contact_hertz_at`]: 30 Hz at 60 Hz x 4 sub-steps, 60 Hz from 480 sub-steps
    /// per second up). Contacts with static bodies are twice as stiff. The default, 60 Hz, is
    /// twice Box2D's, for the walker's feet; stepped at 60 Hz x 4 the default world has Box2D's
    /// 30 Hz. The cap keeps a base-20 pyramid from jittering at 60 Hz on sub-steps of 1/240 s.
    pub contact_hertz: f64,
    /// Contact damping ratio (dimensionless).
    pub contact_damping_ratio: f64,
    /// Largest joint stiffness for position correction (Hz): a step uses at most 1/4 of its
    /// sub-step rate ([`WorldDef::joint_hertz_at`]).
    pub joint_hertz: f64,
    /// Joint damping ratio (dimensionless).
    pub joint_damping_ratio: f64,
    /// Largest speed at which overlapping shapes are pushed apart (m/s).
    pub max_contact_push_speed: f64,
    /// Restitution applies only above this approach speed (m/s).
    pub restitution_threshold: f64,
    /// Speed cap for every body (m/s).
    pub max_linear_speed: f64,
    /// Reuse last step's impulses as the first guess (keep on outside experiments).
    pub enable_warm_starting: bool,
    /// Sweep fast dynamic bodies against static shapes so they cannot tunnel.
    pub enable_continuous: bool,
    /// Shock propagation: a body without joints resting on a dynamic body at least ten times
    /// lighter (and all under it, down to the ground) is solved once more each sub-step with
    /// what is under it taken as immovable, so that it cannot sink through (see
    /// `contact::shock`). Off, a 1000 kg box sinks through a 1 kg box, as in Box2D.
    pub enable_shock_propagation: bool,
    /// Manifold reuse against a static body (m, >= 0): a contact's manifold is kept, its
    /// separations following the bodies, until some point of one shape has moved by this much
    /// relative to the other since the narrow phase last ran on the pair (see
    /// `collision::reuse`; Jolt's body pair cache). 0 runs the narrow phase on every such pair
    /// every step. The default, 0.001 m, is a fifth of the linear slop: a foot rolling on the
    /// ground is collided again long before a corner could come through it.
    pub contact_reuse_distance: f64,
    /// Manifold reuse between two moving bodies (m, >= 0): as `contact_reuse_distance`, and the
    /// kept manifold keeps its normal and the points the solver pushes at, as Box2D v3.2's
    /// recycled contacts do; a manifold without points is kept for at most the speculative
    /// distance (0.02 m). The default is Box2D's, 0.05 m: Box2D's card house stands with it
    /// and falls at 0.001 m (BENCHMARKS.md).
    pub moving_contact_reuse_distance: f64,
}

impl WorldDef {
    /// The contact stiffness (Hz) a step of `dt` (s) gives contacts between dynamic bodies:
    /// `contact_hertz`, at most 1/8 of the sub-step rate `substeps / dt` (contacts with a
    /// static body get twice this).
    #[must_use]
    pub fn contact_hertz_at(&self, dt: f64) -> f64 {
        self.contact_hertz
            .min(0.125 * crate::softness::inverse_substep(dt, self.substeps))
    }

    /// The joint stiffness (Hz) a step of `dt` (s) gives joints' position correction:
    /// `joint_hertz`, at most 1/4 of the sub-step rate `substeps / dt`.
    #[must_use]
    pub fn joint_hertz_at(&self, dt: f64) -> f64 {
        self.joint_hertz
            .min(0.25 * crate::softness::inverse_substep(dt, self.substeps))
    }
}

impl Default for WorldDef {
    fn default() -> Self {
        WorldDef {
            gravity: DVec2::new(0.0, -9.8),
            substeps: 4,
            contact_hertz: 60.0,
            contact_damping_ratio: 10.0,
            joint_hertz: 60.0,
            joint_damping_ratio: 2.0,
            max_contact_push_speed: 3.0,
            restitution_threshold: 1.0,
            max_linear_speed: 400.0,
            enable_warm_starting: true,
            enable_continuous: true,
            enable_shock_propagation: true,
            contact_reuse_distance: 0.2 * crate::constants::LINEAR_SLOP,
            moving_contact_reuse_distance: 10.0 * crate::constants::LINEAR_SLOP,
        }
    }
}

/// A 2D physics world.
///
/// A clone is a snapshot of the whole simulation, its contacts' warm-start impulses and kept
/// manifolds and the solver's kept schedules included: stepped alike, it gives the same bits as
/// the world it was taken from.
#[derive(Clone, Debug)]
pub struct World {
    pub(crate) def: WorldDef,
    pub(crate) bodies: Vec<Body>,
    pub(crate) free_bodies: Vec<u32>,
    pub(crate) shapes: Vec<ShapeRecord>,
    pub(crate) free_shapes: Vec<u32>,
    pub(crate) joints: Vec<JointRecord>,
    pub(crate) free_joints: Vec<u32>,
    pub(crate) broad_phase: BroadPhase,
    /// Contact records in slots; a slot a contact left is reused by a later one, so the pair
    /// update moves slot numbers, not records.
    pub(crate) contacts: Vec<Contact>,
    /// Each slot's shapes and whether its boxes were apart (`ContactPair`), read first.
    pub(crate) contact_pairs: Vec<ContactPair>,
    /// The live contacts' slots, sorted by pair key: the order every pass over the contacts
    /// takes.
    pub(crate) contact_order: Vec<u32>,
    /// Slots of `contacts` that hold no live contact.
    pub(crate) free_contacts: Vec<u32>,
    /// The pair update's new `contact_order`, while it is built.
    pub(crate) order_scratch: Vec<u32>,
    pub(crate) pair_buffer: Vec<u64>,
    pub(crate) solver: Solver,
    pub(crate) query_buffer: Vec<u32>,
    /// Slots of the bodies that moved far enough in the last step to be swept.
    fast_bodies: Vec<u32>,
    /// 1 / sub-step of the last step (1/s), to turn impulses into forces.
    pub(crate) last_inv_h: f64,
    pub(crate) time: f64,
}

impl World {
    /// Creates an empty world. Rejects non-finite gravity, zero sub-steps and negative
    /// stiffness or damping.
    pub fn new(def: WorldDef) -> Result<World, PhysicsError> {
        crate::error::check_vec("gravity", def.gravity)?;
        if def.substeps == 0 {
            return Err(PhysicsError::OutOfRange {
                what: "substeps",
                reason: "must be at least 1".into(),
            });
        }
        for (what, v) in [
            ("contact hertz", def.contact_hertz),
            ("contact damping ratio", def.contact_damping_ratio),
            ("joint hertz", def.joint_hertz),
            ("joint damping ratio", def.joint_damping_ratio),
            ("max contact push speed", def.max_contact_push_speed),
            ("restitution threshold", def.restitution_threshold),
            ("max linear speed", def.max_linear_speed),
            ("contact reuse distance", def.contact_reuse_distance),
            (
                "moving contact reuse distance",
                def.moving_contact_reuse_distance,
            ),
        ] {
            crate::error::check_non_negative(what, v)?;
        }
        Ok(World {
            def,
            bodies: Vec::new(),
            free_bodies: Vec::new(),
            shapes: Vec::new(),
            free_shapes: Vec::new(),
            joints: Vec::new(),
            free_joints: Vec::new(),
            broad_phase: BroadPhase::default(),
            contacts: Vec::new(),
            contact_pairs: Vec::new(),
            contact_order: Vec::new(),
            free_contacts: Vec::new(),
            order_scratch: Vec::new(),
            pair_buffer: Vec::new(),
            solver: Solver::default(),
            query_buffer: Vec::new(),
            fast_bodies: Vec::new(),
            last_inv_h: 0.0,
            time: 0.0,
        })
    }

    /// The definition the world was made with (as changed since).
    #[must_use]
    pub fn def(&self) -> &WorldDef {
        &self.def
    }

    /// Gravity (m/s^2).
    #[must_use]
    pub fn gravity(&self) -> DVec2 {
        self.def.gravity
    }

    /// Changes gravity (m/s^2).
    pub fn set_gravity(&mut self, gravity: DVec2) -> Result<(), PhysicsError> {
        crate::error::check_vec("gravity", gravity)?;
        self.def.gravity = gravity;
        Ok(())
    }

    /// Changes the number of sub-steps per step (>= 1).
    pub fn set_substeps(&mut self, substeps: u32) -> Result<(), PhysicsError> {
        if substeps == 0 {
            return Err(PhysicsError::OutOfRange {
                what: "substeps",
                reason: "must be at least 1".into(),
            });
        }
        self.def.substeps = substeps;
        Ok(())
    }

    /// Simulated time so far (s).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances the world by `dt` (s, finite and > 0), in `substeps` sub-steps. Forces and
    /// torques applied before the call act during it and are then cleared.
    ///
    /// The stages, in order:
    /// 1. collide: broad phase, persistent contacts, manifolds (once per step);
    /// 2. solve: prepare joints and contacts, then per sub-step integrate velocities, warm
    ///    start, solve with soft bias, integrate positions, relax; then restitution and store
    ///    impulses;
    /// 3. finalize: write positions and velocities back to the bodies, clear forces;
    /// 4. continuous: sweep fast bodies against static shapes, and fast bullets against
    ///    dynamic bodies too.
    pub fn step(&mut self, dt: f64) -> Result<(), PhysicsError> {
        check_finite("time step", dt)?;
        if dt <= 0.0 {
            return Err(PhysicsError::OutOfRange {
                what: "time step",
                reason: format!("must be > 0 s, got {dt}"),
            });
        }
        let ctx = self.step_context(dt);
        self.update_contacts(&ctx);
        self.solve(&ctx);
        self.finalize_bodies(dt);
        if self.def.enable_continuous {
            self.solve_continuous();
        }
        self.time += dt;
        Ok(())
    }

    /// Moves the bodies by the solve's displacements, and lists the fast ones for the sweeps.
    fn finalize_bodies(&mut self, dt: f64) {
        self.fast_bodies.clear();
        let continuous = self.def.enable_continuous;
        for (index, (b, s)) in self.bodies.iter_mut().zip(&self.solver.states).enumerate() {
            if !b.alive || b.body_type == BodyType::Static {
                continue;
            }
            b.linear_velocity = s.v;
            b.angular_velocity = s.w;
            if continuous && b.is_dynamic() {
                let max_motion =
                    b.linear_velocity.length() * dt + b.angular_velocity.abs() * dt * b.max_extent;
                // (The shape list, in the record's fourth line, only for a body this fast.)
                if max_motion > 0.5 * b.min_extent && !b.shapes.is_empty() {
                    // The start pose, for the sweep (the solve moved only the states).
                    b.center0 = b.center;
                    b.rot0 = b.rot;
                    self.fast_bodies.push(index as u32);
                }
            }
            b.center += s.dp;
            b.angle += s.da;
            // The sub-steps' rotation is exactly the rotation by `da` (see `Rot::integrate`):
            // compose instead of calling sin_cos, renormalised against rounding drift.
            b.rot = b.rot.then(s.dq).renormalized();
            b.origin = b.center - b.rot.rotate(b.local_center);
            b.force = DVec2::ZERO;
            b.torque = 0.0;
        }
    }

    /// Moves the fast dynamic bodies (listed by [`World::finalize_bodies`]) back to their first
    /// time of impact with static shapes; then, as Box2D does, the fast bullets back to theirs
    /// with static shapes and with the other dynamic bodies at their poses after the step.
    fn solve_continuous(&mut self) {
        for bullets in [false, true] {
            for k in 0..self.fast_bodies.len() {
                let index = self.fast_bodies[k] as usize;
                if self.bodies[index].bullet == bullets {
                    self.sweep_back(index);
                }
            }
        }
    }

    /// Moves the fast body in slot `index` back to its first time of impact this step.
    fn sweep_back(&mut self, index: usize) {
        let b = &self.bodies[index];
        let sweep = Sweep {
            local_center: b.local_center,
            c1: b.center0,
            c2: b.center,
            q1: b.rot0,
            q2: b.rot,
        };
        let (p1, _) = sweep.at(0.0);
        let mut swept: Option<Aabb> = None;
        for &s in &b.shapes {
            let shape = &self.shapes[s as usize].core;
            let box1 = shape.aabb(crate::math::Transform { p: p1, q: sweep.q1 });
            let box2 = shape.aabb(b.transform());
            let u = box1.union(&box2);
            swept = Some(swept.map_or(u, |w| w.union(&u)));
        }
        let Some(swept) = swept else { return };
        self.query_buffer.clear();
        let buffer = &mut self.query_buffer;
        self.broad_phase.query(&swept, |s| buffer.push(s));
        let mut fraction = 1.0;
        for &other in &self.query_buffer {
            let o = &self.shapes[other as usize];
            let ob = &self.bodies[o.body as usize];
            // Static shapes are placed already; a bullet meets a dynamic body where the step
            // left it (its own shapes and other bullets excepted).
            let placed;
            let fixed = match ob.body_type {
                BodyType::Static => &o.world,
                BodyType::Dynamic if b.bullet && !ob.bullet && o.body as usize != index => {
                    placed = crate::collision::toi::place(&o.core, ob.origin, ob.rot);
                    &placed
                }
                _ => continue,
            };
            for &s in &b.shapes {
                let mine = &self.shapes[s as usize];
                if !mine.filter.should_collide(&o.filter) {
                    continue;
                }
                if let Some(t) = time_of_impact(
                    fixed,
                    &mine.core,
                    &sweep,
                    b.max_extent,
                    crate::constants::LINEAR_SLOP,
                ) && t < fraction
                {
                    fraction = t;
                }
            }
        }
        if fraction < 1.0 {
            let (p, q) = sweep.at(fraction);
            let b = &mut self.bodies[index];
            b.origin = p;
            b.center = p + q.rotate(b.local_center);
            let delta = q.relative_angle(b.rot);
            b.angle += delta;
            b.rot = Rot::from_angle(b.angle);
        }
    }

    /// A hash of every body's position, angle and velocities, bit for bit: equal hashes mean
    /// identical states. For determinism tests.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        // FNV-1a over the raw bits, in slot order.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut mix = |x: f64| {
            for byte in x.to_bits().to_le_bytes() {
                h ^= u64::from(byte);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        for b in self.bodies.iter().filter(|b| b.alive) {
            mix(b.origin.x);
            mix(b.origin.y);
            mix(b.angle);
            mix(b.linear_velocity.x);
            mix(b.linear_velocity.y);
            mix(b.angular_velocity);
        }
        h
    }

    /// Whether any body holds a non-finite number (never true unless there is a bug).
    #[must_use]
    pub fn has_non_finite(&self) -> bool {
        self.bodies.iter().filter(|b| b.alive).any(|b| {
            !(b.origin.is_finite()
                && b.angle.is_finite()
                && b.linear_velocity.is_finite()
                && b.angular_velocity.is_finite())
        })
    }
}
