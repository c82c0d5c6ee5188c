//! Joints: their definitions and the joint half of the world's API. The records live in
//! `record`, each kind's rows in `revolute` and `drag`, the batched forms in `batch`, and the
//! solver's plan of them all in `rows`.

mod batch;
mod drag;
mod record;
mod revolute;
mod rows;

use glam::DVec2;

pub(crate) use drag::DragJoint;
pub(crate) use record::{JointKind, JointRecord, NO_BODY, joined_without_collision};
pub(crate) use revolute::RevoluteJoint;
pub use revolute::Servo;
pub(crate) use rows::JointRows;

use crate::error::{PhysicsError, check_finite, check_non_negative, check_vec};
use crate::id::{BodyId, JointId};
use crate::world::World;

/// Everything needed to create a revolute joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RevoluteJointDef {
    /// The parent body.
    pub body_a: BodyId,
    /// The child body.
    pub body_b: BodyId,
    /// The pivot in body A's frame, relative to its origin (m).
    pub local_anchor_a: DVec2,
    /// The pivot in body B's frame, relative to its origin (m).
    pub local_anchor_b: DVec2,
    /// Angle of B minus angle of A at which the joint angle is zero (rad).
    pub reference_angle: f64,
    /// Whether the joint angle is kept within `[lower_angle, upper_angle]`.
    pub enable_limit: bool,
    /// Lower joint angle limit (rad).
    pub lower_angle: f64,
    /// Upper joint angle limit (rad, >= lower).
    pub upper_angle: f64,
    /// Whether the velocity motor runs.
    pub enable_motor: bool,
    /// Motor target joint speed (rad/s).
    pub motor_speed: f64,
    /// Largest motor torque (N m, >= 0).
    pub max_motor_torque: f64,
    /// An implicit PD servo, if any.
    pub servo: Option<Servo>,
    /// Whether the two bodies' shapes still collide with each other.
    pub collide_connected: bool,
}

impl RevoluteJointDef {
    /// A joint between `a` and `b` with no limit, motor or servo; anchors at the body origins.
    #[must_use]
    pub fn new(body_a: BodyId, body_b: BodyId) -> RevoluteJointDef {
        RevoluteJointDef {
            body_a,
            body_b,
            local_anchor_a: DVec2::ZERO,
            local_anchor_b: DVec2::ZERO,
            reference_angle: 0.0,
            enable_limit: false,
            lower_angle: 0.0,
            upper_angle: 0.0,
            enable_motor: false,
            motor_speed: 0.0,
            max_motor_torque: 0.0,
            servo: None,
            collide_connected: false,
        }
    }
}

/// Everything needed to create a drag (mouse) joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragJointDef {
    /// The body dragged.
    pub body: BodyId,
    /// The point dragged, in the body's frame relative to its origin (m).
    pub local_anchor: DVec2,
    /// Where the point is pulled to (m, world).
    pub target: DVec2,
    /// Spring stiffness (Hz, > 0).
    pub hertz: f64,
    /// Spring damping ratio (dimensionless, >= 0).
    pub damping_ratio: f64,
    /// Largest pulling force (N, >= 0).
    pub max_force: f64,
}

/// The torques a revolute joint's rows applied, averaged over the last sub-step (N m, acting on
/// body B; body A feels the opposite).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointTorques {
    /// From the PD servo (N m).
    pub servo: f64,
    /// From the velocity motor (N m).
    pub motor: f64,
    /// From the angle limits (N m).
    pub limit: f64,
}

impl JointTorques {
    /// Sum of all rows (N m).
    #[must_use]
    pub fn total(&self) -> f64 {
        self.servo + self.motor + self.limit
    }
}

/// A revolute joint's state after the last step ([`World::revolute_state`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RevoluteState {
    /// Joint angle: angle of B minus angle of A minus the reference angle (rad, continuous).
    pub angle: f64,
    /// Joint angular velocity: B's minus A's (rad/s).
    pub speed: f64,
    /// Torques applied by the servo, motor and limits in the last sub-step (N m).
    pub torques: JointTorques,
}

fn validate_servo(s: &Servo) -> Result<(), PhysicsError> {
    check_finite("servo target angle", s.target_angle)?;
    check_finite("servo target rate", s.target_rate)?;
    check_non_negative("servo stiffness", s.stiffness)?;
    check_non_negative("servo damping", s.damping)?;
    check_non_negative("servo max torque", s.max_torque)
}

impl World {
    /// A revolute definition joining `a` and `b` at a world point (m), with the reference angle
    /// set so that the current pose has joint angle zero.
    pub fn revolute_def_at(
        &self,
        a: BodyId,
        b: BodyId,
        world_anchor: DVec2,
    ) -> Result<RevoluteJointDef, PhysicsError> {
        check_vec("joint anchor", world_anchor)?;
        let ba = self.body(a)?;
        let bb = self.body(b)?;
        Ok(RevoluteJointDef {
            local_anchor_a: ba.transform().inv_apply(world_anchor),
            local_anchor_b: bb.transform().inv_apply(world_anchor),
            reference_angle: bb.angle - ba.angle,
            ..RevoluteJointDef::new(a, b)
        })
    }

    /// Creates a revolute joint.
    pub fn create_revolute_joint(
        &mut self,
        def: &RevoluteJointDef,
    ) -> Result<JointId, PhysicsError> {
        let a = self.body_index(def.body_a)?;
        let b = self.body_index(def.body_b)?;
        if a == b {
            return Err(PhysicsError::OutOfRange {
                what: "revolute joint bodies",
                reason: "a joint needs two different bodies".into(),
            });
        }
        check_vec("local anchor a", def.local_anchor_a)?;
        check_vec("local anchor b", def.local_anchor_b)?;
        check_finite("reference angle", def.reference_angle)?;
        check_finite("lower angle", def.lower_angle)?;
        check_finite("upper angle", def.upper_angle)?;
        if def.lower_angle > def.upper_angle {
            return Err(PhysicsError::OutOfRange {
                what: "joint limits",
                reason: format!("lower {} > upper {}", def.lower_angle, def.upper_angle),
            });
        }
        check_finite("motor speed", def.motor_speed)?;
        check_non_negative("max motor torque", def.max_motor_torque)?;
        if let Some(s) = &def.servo {
            validate_servo(s)?;
        }
        let joint = RevoluteJoint::new(
            def.local_anchor_a,
            def.local_anchor_b,
            def.reference_angle,
            def.enable_limit,
            def.lower_angle,
            def.upper_angle,
            def.enable_motor,
            def.motor_speed,
            def.max_motor_torque,
            def.servo,
        );
        Ok(self.insert_joint(
            a as u32,
            b as u32,
            def.collide_connected,
            JointKind::Revolute(joint),
        ))
    }

    /// Creates a drag joint pulling a body's point towards a target.
    pub fn create_drag_joint(&mut self, def: &DragJointDef) -> Result<JointId, PhysicsError> {
        let b = self.body_index(def.body)?;
        check_vec("drag local anchor", def.local_anchor)?;
        check_vec("drag target", def.target)?;
        check_non_negative("drag hertz", def.hertz)?;
        check_non_negative("drag damping ratio", def.damping_ratio)?;
        check_non_negative("drag max force", def.max_force)?;
        let joint = DragJoint::new(
            def.local_anchor,
            def.target,
            def.hertz,
            def.damping_ratio,
            def.max_force,
        );
        Ok(self.insert_joint(NO_BODY, b as u32, true, JointKind::Drag(joint)))
    }

    fn insert_joint(
        &mut self,
        a: u32,
        b: u32,
        collide_connected: bool,
        kind: JointKind,
    ) -> JointId {
        let record = |generation| JointRecord {
            generation,
            alive: true,
            body_a: a,
            body_b: b,
            collide_connected,
            kind,
        };
        let index = match self.free_joints.pop() {
            Some(i) => {
                let generation = self.joints[i as usize].generation.wrapping_add(1);
                self.joints[i as usize] = record(generation);
                i
            }
            None => {
                self.joints.push(record(0));
                (self.joints.len() - 1) as u32
            }
        };
        if a != NO_BODY {
            self.bodies[a as usize].joints.push(index);
        }
        self.bodies[b as usize].joints.push(index);
        // Contacts between the joined bodies may have to go.
        self.broad_phase.dirty = true;
        self.joints_changed();
        JointId {
            index,
            generation: self.joints[index as usize].generation,
        }
    }

    /// Removes a joint.
    pub fn destroy_joint(&mut self, id: JointId) -> Result<(), PhysicsError> {
        let i = self.joint_index(id)?;
        let (a, b) = (self.joints[i].body_a, self.joints[i].body_b);
        for body in [a, b] {
            if body != NO_BODY {
                self.bodies[body as usize]
                    .joints
                    .retain(|&j| j as usize != i);
            }
        }
        self.joints[i].alive = false;
        self.free_joints.push(i as u32);
        self.joints_changed();
        // The two bodies may collide again.
        self.broad_phase.dirty = true;
        Ok(())
    }

    pub(crate) fn joint_index(&self, id: JointId) -> Result<usize, PhysicsError> {
        match self.joints.get(id.index as usize) {
            Some(j) if j.alive && j.generation == id.generation => Ok(id.index as usize),
            _ => Err(PhysicsError::InvalidId { kind: "joint" }),
        }
    }

    /// Whether the id names a live joint.
    #[must_use]
    pub fn joint_exists(&self, id: JointId) -> bool {
        self.joint_index(id).is_ok()
    }

    fn revolute(&self, id: JointId) -> Result<(&JointRecord, &RevoluteJoint), PhysicsError> {
        let rec = &self.joints[self.joint_index(id)?];
        match &rec.kind {
            JointKind::Revolute(r) => Ok((rec, r)),
            JointKind::Drag(_) => Err(PhysicsError::WrongKind("not a revolute joint")),
        }
    }

    /// Before a joint, or a body's mass, changes: the joint records take the last step's
    /// impulses from the solver's rows, which prepare every joint anew next step.
    pub(crate) fn joints_changed(&mut self) {
        let World { solver, joints, .. } = self;
        solver.joint_rows.settings_changed(joints);
    }

    /// The revolute joint, to change: the solver's rows prepare it anew next step.
    fn revolute_mut(&mut self, id: JointId) -> Result<&mut RevoluteJoint, PhysicsError> {
        let i = self.joint_index(id)?;
        self.joints_changed();
        match &mut self.joints[i].kind {
            JointKind::Revolute(r) => Ok(r),
            JointKind::Drag(_) => Err(PhysicsError::WrongKind("not a revolute joint")),
        }
    }

    /// The two bodies of a revolute joint (A, B); for a drag joint, B twice.
    pub fn joint_bodies(&self, id: JointId) -> Result<(BodyId, BodyId), PhysicsError> {
        let rec = &self.joints[self.joint_index(id)?];
        let to_id = |i: u32| BodyId {
            index: i,
            generation: self.bodies[i as usize].generation,
        };
        let b = to_id(rec.body_b);
        let a = if rec.body_a == NO_BODY {
            b
        } else {
            to_id(rec.body_a)
        };
        Ok((a, b))
    }

    /// Joint angle: angle of B minus angle of A minus the reference angle (rad, continuous).
    pub fn revolute_angle(&self, id: JointId) -> Result<f64, PhysicsError> {
        Ok(self.revolute_state(id)?.angle)
    }

    /// Joint angular velocity: B's minus A's (rad/s).
    pub fn revolute_speed(&self, id: JointId) -> Result<f64, PhysicsError> {
        Ok(self.revolute_state(id)?.speed)
    }

    /// A revolute joint's angle, speed and torques, read in one call (one id check where
    /// [`World::revolute_angle`], [`World::revolute_speed`] and [`World::joint_torques`] make
    /// three).
    pub fn revolute_state(&self, id: JointId) -> Result<RevoluteState, PhysicsError> {
        let (rec, r) = self.revolute(id)?;
        let (a, b) = (
            &self.bodies[rec.body_a as usize],
            &self.bodies[rec.body_b as usize],
        );
        Ok(RevoluteState {
            angle: b.angle - a.angle - r.reference_angle,
            speed: b.angular_velocity - a.angular_velocity,
            torques: self.torques_of(id.index as usize, r),
        })
    }

    /// Distance between the joint's two anchor points (m): how far the solver is from keeping the
    /// pivot shared. For a drag joint, the distance from the anchor to the target.
    pub fn joint_separation(&self, id: JointId) -> Result<f64, PhysicsError> {
        let rec = &self.joints[self.joint_index(id)?];
        let b = &self.bodies[rec.body_b as usize];
        Ok(match &rec.kind {
            JointKind::Revolute(r) => {
                let a = &self.bodies[rec.body_a as usize];
                (a.transform().apply(r.local_anchor_a) - b.transform().apply(r.local_anchor_b))
                    .length()
            }
            JointKind::Drag(d) => (b.transform().apply(d.local_anchor) - d.target).length(),
        })
    }

    /// Torques applied by the servo, motor and limits in the last sub-step (N m).
    pub fn joint_torques(&self, id: JointId) -> Result<JointTorques, PhysicsError> {
        Ok(self.revolute_state(id)?.torques)
    }

    fn torques_of(&self, slot: usize, r: &RevoluteJoint) -> JointTorques {
        let inv_h = self.last_inv_h;
        let i = self.solver.joint_rows.impulses(slot as u32, r);
        JointTorques {
            servo: i.servo * inv_h,
            motor: i.motor * inv_h,
            limit: (i.lower - i.upper) * inv_h,
        }
    }

    /// Linear constraint force of the last sub-step (N), on body B.
    pub fn joint_force(&self, id: JointId) -> Result<DVec2, PhysicsError> {
        let slot = self.joint_index(id)?;
        let impulse = match &self.joints[slot].kind {
            JointKind::Revolute(r) => self.solver.joint_rows.impulses(slot as u32, r).linear,
            JointKind::Drag(d) => d.linear_impulse,
        };
        Ok(impulse * self.last_inv_h)
    }

    /// Sets, changes or (with `None`) removes a revolute joint's servo.
    pub fn set_servo(&mut self, id: JointId, servo: Option<Servo>) -> Result<(), PhysicsError> {
        if let Some(s) = &servo {
            validate_servo(s)?;
        }
        let slot = self.joint_index(id)?;
        let JointKind::Revolute(r) = &mut self.joints[slot].kind else {
            return Err(PhysicsError::WrongKind("not a revolute joint"));
        };
        match (r.servo.is_some(), servo.is_some()) {
            // New settings for the servo it has (a controller's every step): the solver's rows
            // take them as they are, without preparing every joint anew.
            (true, true) => {
                r.servo = servo;
                self.solver.joint_rows.servo_changed(slot as u32);
                return Ok(());
            }
            // No servo before or after: nothing changes.
            (false, false) => return Ok(()),
            _ => {}
        }
        let r = self.revolute_mut(id)?;
        if servo.is_none() {
            r.impulses.servo = 0.0;
        }
        r.servo = servo;
        Ok(())
    }

    /// The revolute joint's servo, if any.
    pub fn servo(&self, id: JointId) -> Result<Option<Servo>, PhysicsError> {
        Ok(self.revolute(id)?.1.servo)
    }

    /// Sets the velocity motor: on or off, speed (rad/s), largest torque (N m).
    pub fn set_motor(
        &mut self,
        id: JointId,
        enable: bool,
        speed: f64,
        max_torque: f64,
    ) -> Result<(), PhysicsError> {
        check_finite("motor speed", speed)?;
        check_non_negative("max motor torque", max_torque)?;
        let r = self.revolute_mut(id)?;
        r.enable_motor = enable;
        r.motor_speed = speed;
        r.max_motor_torque = max_torque;
        if !enable {
            r.impulses.motor = 0.0;
        }
        Ok(())
    }

    /// Sets the angle limits (rad) and turns them on or off.
    pub fn set_limits(
        &mut self,
        id: JointId,
        enable: bool,
        lower: f64,
        upper: f64,
    ) -> Result<(), PhysicsError> {
        check_finite("lower angle", lower)?;
        check_finite("upper angle", upper)?;
        if lower > upper {
            return Err(PhysicsError::OutOfRange {
                what: "joint limits",
                reason: format!("lower {lower} > upper {upper}"),
            });
        }
        let r = self.revolute_mut(id)?;
        r.enable_limit = enable;
        r.lower_angle = lower;
        r.upper_angle = upper;
        if !enable {
            r.impulses.lower = 0.0;
            r.impulses.upper = 0.0;
        }
        Ok(())
    }

    /// Applies equal and opposite torques (N m) for the next step: `+torque` on B, `-torque` on
    /// A, as an actuator in the joint would.
    pub fn apply_joint_torque(&mut self, id: JointId, torque: f64) -> Result<(), PhysicsError> {
        check_finite("joint torque", torque)?;
        let (rec, _) = self.revolute(id)?;
        let (a, b) = (rec.body_a as usize, rec.body_b as usize);
        for (i, t) in [(a, -torque), (b, torque)] {
            if self.bodies[i].is_dynamic() {
                self.bodies[i].torque += t;
            }
        }
        Ok(())
    }

    /// Moves a drag joint's target (m, world).
    pub fn set_drag_target(&mut self, id: JointId, target: DVec2) -> Result<(), PhysicsError> {
        check_vec("drag target", target)?;
        let i = self.joint_index(id)?;
        match &mut self.joints[i].kind {
            JointKind::Drag(d) => {
                d.target = target;
                Ok(())
            }
            JointKind::Revolute(_) => Err(PhysicsError::WrongKind("not a drag joint")),
        }
    }
}
