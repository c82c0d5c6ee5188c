//! Revolute joints solved [`WIDTH`](crate::lanes::WIDTH) at a time, one per SIMD lane (`lanes::Wide`): the point
//! rows of plain joints ([`PointBatch`]) and the servo, limit and point rows of servoed joints
//! ([`ServoBatch`]), each operation for operation the scalar rows of `joint::revolute` (see
//! `levels` for why joints that share no moving body give bit for bit the results of solving
//! them one after the other).

use glam::DVec2;

use super::revolute::{Impulses, Prepared, RevoluteJoint, Servo};
use crate::body::Body;
use crate::lanes::{BatchBodies, Gathered, Members, Wide, apply_impulse, clamp, rotate};
use crate::softness::Softness;
use crate::step::{BodyState, StepContext};

/// The point constraint of up to `WIDTH` revolute joints side by side, one per f64 lane (lane
/// k from joint k): [`ServoBatch`]'s last rows, operation for operation the scalar
/// `point_constraint` and warm start (see `levels` for why joints that share no moving body give
/// bit for bit the results of solving them one after the other).
#[derive(Clone, Copy, Debug)]
struct PointLanes {
    bodies: BatchBodies,
    /// Anchors relative to the centres of mass, in the bodies' frames (m).
    local_a: [Wide; 2],
    local_b: [Wide; 2],
    /// Anchors relative to the centres of mass at the start of the step (m).
    anchor_a: [Wide; 2],
    anchor_b: [Wide; 2],
    delta_center: [Wide; 2],
    /// `[ma, ia, mb, ib]`: inverse masses (1/kg) and inertias (1/(kg m^2)).
    masses: [Wide; 4],
    /// Accumulated linear impulse (N s).
    linear: [Wide; 2],
}

impl PointLanes {
    /// Lanes between bodies `bodies` (slots, A then B, per lane), to be filled by
    /// [`PointLanes::set_lane`]; `fixed` as for `Levels::sort`.
    fn empty(bodies: &[[u32; 2]], fixed: &[bool]) -> PointLanes {
        let zero = Wide::ZERO;
        PointLanes {
            bodies: BatchBodies::new(bodies, fixed),
            local_a: [zero; 2],
            local_b: [zero; 2],
            anchor_a: [zero; 2],
            anchor_b: [zero; 2],
            delta_center: [zero; 2],
            masses: [zero; 4],
            linear: [zero; 2],
        }
    }

    /// Refills lane `k` from joint `j`, prepared this step (the bodies stay).
    fn set_lane(&mut self, k: usize, j: &RevoluteJoint, p: &Prepared) {
        let set = |lanes: &mut [Wide; 2], v: DVec2| {
            lanes[0].as_mut_array()[k] = v.x;
            lanes[1].as_mut_array()[k] = v.y;
        };
        set(&mut self.local_a, p.local_a);
        set(&mut self.local_b, p.local_b);
        set(&mut self.anchor_a, p.anchor_a);
        set(&mut self.anchor_b, p.anchor_b);
        set(&mut self.delta_center, p.delta_center);
        set(&mut self.linear, j.impulses.linear);
        let masses = [p.inv_mass_a, p.inv_i_a, p.inv_mass_b, p.inv_i_b];
        for (lane, m) in self.masses.iter_mut().zip(masses) {
            lane.as_mut_array()[k] = m;
        }
    }

    fn linear(&self, k: usize) -> DVec2 {
        DVec2::new(self.linear[0].to_array()[k], self.linear[1].to_array()[k])
    }

    /// Recomputes the lanes' anchors and centre offsets from `bodies` at the start of the step,
    /// as [`RevoluteJoint::prepared`] does for one joint, operation for operation; the rest
    /// stays. Returns `(angle_a, angle_b)` (rad), the bodies' angles.
    #[inline(always)]
    fn refresh(&mut self, bodies: &[Body]) -> [Wide; 2] {
        let [a, b] = self.bodies.poses(bodies);
        let (rax, ray) = rotate(a.q, self.local_a);
        let (rbx, rby) = rotate(b.q, self.local_b);
        self.anchor_a = [rax, ray];
        self.anchor_b = [rbx, rby];
        self.delta_center = [b.center[0] - a.center[0], b.center[1] - a.center[1]];
        [a.angle, b.angle]
    }

    /// The warm start with angular impulse `axial` (N m s) from the joint's other rows.
    #[inline(always)]
    fn warm_start(&self, states: &mut [BodyState], axial: Wide) {
        let g = self.bodies.gather(states);
        let (rax, ray) = rotate(g.qa, self.anchor_a);
        let (rbx, rby) = rotate(g.qb, self.anchor_b);
        let [lx, ly] = self.linear;
        let [ma, ia, mb, ib] = self.masses;
        let v = [
            g.va[0] - ma * lx,
            g.va[1] - ma * ly,
            g.wa - ia * ((rax * ly - ray * lx) + axial),
            g.vb[0] + mb * lx,
            g.vb[1] + mb * ly,
            g.wb + ib * ((rbx * ly - rby * lx) + axial),
        ];
        self.bodies.store(states, v, g.dpx);
    }

    /// The point rows on the gathered states, with angular velocities `(wa, wb)` after the
    /// joint's earlier rows; writes the new velocities back.
    #[inline(always)]
    fn solve(
        &mut self,
        states: &mut [BodyState],
        g: &Gathered,
        (wa, wb): (Wide, Wide),
        ctx: &StepContext,
        use_bias: bool,
    ) {
        let [ma, ia, mb, ib] = self.masses;
        let ([vax, vay], [vbx, vby]) = (g.va, g.vb);
        let zero = Wide::ZERO;
        let (rax, ray) = rotate(g.qa, self.anchor_a);
        let (rbx, rby) = rotate(g.qb, self.anchor_b);
        let cdx = (vbx + -wb * rby) - (vax + -wa * ray);
        let cdy = (vby + wb * rbx) - (vay + wa * rax);
        let js = ctx.joint_softness;
        let (bx, by, mass_scale, impulse_scale) = if use_bias {
            let [dcx, dcy] = self.delta_center;
            let sx = (g.dp[0] + (rbx - rax)) + dcx;
            let sy = (g.dp[1] + (rby - ray)) + dcy;
            let br = Wide::splat(js.bias_rate);
            (
                br * sx,
                br * sy,
                Wide::splat(js.mass_scale),
                Wide::splat(js.impulse_scale),
            )
        } else {
            (zero, zero, Wide::ONE, zero)
        };
        let k11 = ma + mb + ray * ray * ia + rby * rby * ib;
        let k12 = -ray * rax * ia - rby * rbx * ib;
        let k22 = ma + mb + rax * rax * ia + rbx * rbx * ib;
        // solve22: zero where K is singular.
        let (b1, b2) = (cdx + bx, cdy + by);
        let det = k11 * k22 - k12 * k12;
        let singular = det.simd_eq(zero);
        let inv = Wide::ONE / det;
        let x1 = singular.select(zero, inv * (k22 * b1 - k12 * b2));
        let x2 = singular.select(zero, inv * (k11 * b2 - k12 * b1));
        let [lx, ly] = self.linear;
        let px = -mass_scale * x1 - impulse_scale * lx;
        let py = -mass_scale * x2 - impulse_scale * ly;
        self.linear = [lx + px, ly + py];
        let mut v = [vax, vay, wa, vbx, vby, wb];
        let (ra, rb) = ([rax, ray], [rbx, rby]);
        apply_impulse(&mut v, self.masses, ra, rb, [px, py]);
        self.bodies.store(states, v, g.dpx);
    }
}

/// Up to `WIDTH` plain revolute joints ([`RevoluteJoint::is_plain`]: the point rows alone)
/// side by side:
/// [`PointRow`](super::revolute::PointRow)'s warm start and solve in one lane each, operation for operation (the grid's
/// and the chains' joints).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointBatch {
    /// The joints' slots, lane by lane.
    joints: Members,
    point: PointLanes,
    /// The warm start's angular impulse (N m s), as [`PointRow`](super::revolute::PointRow)'s.
    axial: Wide,
}

impl PointBatch {
    /// The batch of joints `joints` between bodies `bodies` (slots, A then B, per joint), with
    /// its lanes to be filled by [`PointBatch::set_lane`]; `fixed` as for `Levels::sort`.
    pub(crate) fn empty(joints: Members, bodies: &[[u32; 2]], fixed: &[bool]) -> PointBatch {
        PointBatch {
            joints,
            point: PointLanes::empty(bodies, fixed),
            axial: Wide::ZERO,
        }
    }

    /// Fills lane `k` from joint `j` (the batch's joint `k`, plain), prepared this step: for a
    /// new batch, and for a batch kept from the last step.
    pub(crate) fn set_lane(&mut self, k: usize, j: &RevoluteJoint, p: &Prepared) {
        self.point.set_lane(k, j, p);
        self.axial.as_mut_array()[k] = j.impulses.axial();
    }

    /// Prepares a kept batch for a step whose joints' settings are those its lanes were filled
    /// with: only the geometry is new (see `PointLanes::refresh`).
    pub(crate) fn refresh(&mut self, bodies: &[Body]) {
        self.point.refresh(bodies);
    }

    /// Lane `k`'s accumulated linear impulse (N s).
    pub(crate) fn linear(&self, k: usize) -> DVec2 {
        self.point.linear(k)
    }

    /// The joints' slots, lane by lane.
    pub(crate) fn joints(&self) -> &[u32] {
        self.joints.slots()
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        self.point.warm_start(states, self.axial);
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        let g = self.point.bodies.gather(states);
        self.point.solve(states, &g, (g.wa, g.wb), ctx, use_bias);
    }
}

/// Up to `WIDTH` revolute joints with a servo and limits (and no motor) side by side: the scalar
/// [`RevoluteJoint`] rows (servo, limits, point) operation for operation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ServoBatch {
    /// The joints' slots, lane by lane.
    joints: Members,
    point: PointLanes,
    /// The joints' reference angles (rad).
    reference: Wide,
    /// The joint angles at the start of the step (rad).
    delta_angle: Wide,
    axial_mass: Wide,
    servo_softness: [Wide; 3],
    target_angle: Wide,
    target_rate: Wide,
    max_torque: Wide,
    lower_angle: Wide,
    upper_angle: Wide,
    servo: Wide,
    /// The motor row's impulse: not solved (no motor), but part of the warm start.
    motor: Wide,
    lower: Wide,
    upper: Wide,
}

impl RevoluteJoint {
    /// Whether [`ServoBatch`] can solve this joint: a servo and limits, no motor, and a body
    /// free to rotate (the scalar rows skip the angular rows otherwise).
    pub(crate) fn is_batchable(&self, p: &Prepared) -> bool {
        self.servo.is_some()
            && self.enable_limit
            && !self.enable_motor
            && p.inv_i_a + p.inv_i_b != 0.0
    }
}

impl ServoBatch {
    /// The batch of joints `joints` between bodies `bodies` (slots, A then B, per joint), with
    /// its lanes to be filled by [`ServoBatch::set_lane`]; `fixed` as for `Levels::sort`.
    pub(crate) fn empty(joints: Members, bodies: &[[u32; 2]], fixed: &[bool]) -> ServoBatch {
        let zero = Wide::ZERO;
        ServoBatch {
            joints,
            point: PointLanes::empty(bodies, fixed),
            reference: zero,
            delta_angle: zero,
            axial_mass: zero,
            servo_softness: [zero; 3],
            target_angle: zero,
            target_rate: zero,
            max_torque: zero,
            lower_angle: zero,
            upper_angle: zero,
            servo: zero,
            motor: zero,
            lower: zero,
            upper: zero,
        }
    }

    /// Fills lane `k` from joint `j` (the batch's joint `k`, [`RevoluteJoint::is_batchable`]),
    /// prepared this step: for a new batch, and for a batch kept from the last step.
    pub(crate) fn set_lane(&mut self, k: usize, j: &RevoluteJoint, p: &Prepared) {
        self.point.set_lane(k, j, p);
        self.set_servo_lanes(k, &j.servo.unwrap_or_default(), p.servo_softness);
        for (lane, v) in [
            (&mut self.reference, j.reference_angle),
            (&mut self.delta_angle, p.delta_angle),
            (&mut self.axial_mass, p.axial_mass),
            (&mut self.lower_angle, j.lower_angle),
            (&mut self.upper_angle, j.upper_angle),
            (&mut self.servo, j.impulses.servo),
            (&mut self.motor, j.impulses.motor),
            (&mut self.lower, j.impulses.lower),
            (&mut self.upper, j.impulses.upper),
        ] {
            lane.as_mut_array()[k] = v;
        }
    }

    /// Prepares a kept batch for a step whose joints' settings are those its lanes were filled
    /// with: only the geometry is new, computed as [`RevoluteJoint::prepared`] does.
    pub(crate) fn refresh(&mut self, bodies: &[Body]) {
        let [angle_a, angle_b] = self.point.refresh(bodies);
        self.delta_angle = angle_b - angle_a - self.reference;
    }

    /// Refills lane `k`'s servo settings from `servo`, its joint's new ones, for sub-steps of
    /// `h` (s), as [`RevoluteJoint::prepared`] and [`ServoBatch::set_lane`] give them.
    pub(crate) fn set_servo(&mut self, k: usize, servo: &Servo, h: f64) {
        let axial_mass = self.axial_mass.to_array()[k];
        let softness = Softness::servo(servo.stiffness, servo.damping, h, axial_mass);
        self.set_servo_lanes(k, servo, softness);
    }

    /// Lane `k`'s servo targets and torque limit from `servo`, and its softness `s`.
    fn set_servo_lanes(&mut self, k: usize, servo: &Servo, s: Softness) {
        let [bias_rate, mass_scale, impulse_scale] = &mut self.servo_softness;
        for (lane, v) in [
            (bias_rate, s.bias_rate),
            (mass_scale, s.mass_scale),
            (impulse_scale, s.impulse_scale),
            (&mut self.target_angle, servo.target_angle),
            (&mut self.target_rate, servo.target_rate),
            (&mut self.max_torque, servo.max_torque),
        ] {
            lane.as_mut_array()[k] = v;
        }
    }

    /// The joints' slots, lane by lane.
    pub(crate) fn joints(&self) -> &[u32] {
        self.joints.slots()
    }

    /// Writes lane `k`'s impulses into `i`, its joint's (the motor's is not solved here).
    pub(crate) fn unpack(&self, k: usize, i: &mut Impulses) {
        i.linear = self.point.linear(k);
        i.servo = self.servo.to_array()[k];
        i.lower = self.lower.to_array()[k];
        i.upper = self.upper.to_array()[k];
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        let axial = self.servo + self.motor + self.lower - self.upper;
        self.point.warm_start(states, axial);
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        let g = self.point.bodies.gather(states);
        let [_, ia, _, ib] = self.point.masses;
        let (mut wa, mut wb) = (g.wa, g.wb);
        let angle = self.delta_angle + g.dda;
        let zero = Wide::ZERO;
        let one = Wide::ONE;

        // Servo.
        let c = angle - self.target_angle;
        let [bias_rate, mass_scale, impulse_scale] = self.servo_softness;
        let cdot = wb - wa - self.target_rate;
        let impulse =
            -mass_scale * self.axial_mass * (cdot + bias_rate * c) - impulse_scale * self.servo;
        let max = Wide::splat(ctx.h) * self.max_torque;
        let old = self.servo;
        self.servo = clamp(old + impulse, -max, max);
        let impulse = self.servo - old;
        wa -= ia * impulse;
        wb += ib * impulse;

        // Limits: speculative while inactive, soft (or rigid in the relax pass) while violated.
        let inv_h = Wide::splat(ctx.inv_h);
        let js = ctx.joint_softness;
        let (soft_mass, soft_impulse) = if use_bias {
            (Wide::splat(js.mass_scale), Wide::splat(js.impulse_scale))
        } else {
            (one, zero)
        };
        let axial_mass = self.axial_mass;
        let row = |c: Wide, accumulated: &mut Wide, cdot: Wide| -> Wide {
            let inactive = c.simd_gt(zero);
            let soft_bias = if use_bias {
                Wide::splat(js.bias_rate) * c
            } else {
                zero
            };
            let bias = inactive.select(c * inv_h, soft_bias);
            let mass_scale = inactive.select(one, soft_mass);
            let impulse_scale = inactive.select(zero, soft_impulse);
            let impulse = -axial_mass * mass_scale * (cdot + bias) - impulse_scale * *accumulated;
            let new = (*accumulated + impulse).fast_max(zero);
            let applied = new - *accumulated;
            *accumulated = new;
            applied
        };
        // As in the scalar rows, a lane's velocities change only where its limit applied an
        // impulse.
        let mut w = [wa, wb];
        let lower = row(angle - self.lower_angle, &mut self.lower, w[1] - w[0]);
        self.point.bodies.where_nonzero(lower, &mut w, |[wa, wb]| {
            *wa -= ia * lower;
            *wb += ib * lower;
        });
        let upper = row(self.upper_angle - angle, &mut self.upper, w[0] - w[1]);
        self.point.bodies.where_nonzero(upper, &mut w, |[wa, wb]| {
            *wa += ia * upper;
            *wb -= ib * upper;
        });

        self.point.solve(states, &g, (w[0], w[1]), ctx, use_bias);
    }
}
