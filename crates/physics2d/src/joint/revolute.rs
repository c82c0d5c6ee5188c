//! Revolute joint: a shared point, with optional limits, a velocity motor and a PD servo.
//!
//! Point constraint: `C = (c_b + r_b) - (c_a + r_a) = 0`, Jacobian `[-I, -skew(r_a), I,
//! skew(r_b)]`, effective mass the 2x2 block
//! `K = (m_a + m_b) I + i_a skew(r_a)^T skew(r_a) + i_b skew(r_b)^T skew(r_b)` (inverse masses),
//! rebuilt every iteration from the current anchors.
//!
//! Angular rows share `Cdot = w_b - w_a` and the axial mass `1 / (i_a + i_b)`:
//! - servo: `C = angle - target`, a soft row with the PD coefficients of
//!   [`Softness::servo`](crate::softness) (implicit, unconditionally stable), impulse clamped to
//!   `h * max_torque`;
//! - motor: `Cdot = w_b - w_a - speed`, rigid, clamped to `h * max_motor_torque`;
//! - limits: `C = angle - lower >= 0` and `C = upper - angle >= 0`, soft while violated and
//!   speculative (`bias = C / h`) while inactive, impulses one-sided.
//!
//! Row order, as Box2D: servo, motor, limits, point.
//!
//! `joint::batch` solves the same rows for up to `WIDTH` joints at a time, operation for
//! operation: a change to the arithmetic of [`RevoluteJoint::solve`] or `point_constraint`
//! must be made there too (`solver::tests::batched_lanes_equal_the_sequential_solve_bit_for_bit`
//! fails until it is).

use glam::DVec2;

use crate::body::Body;

use crate::math::{Rot, cross, cross_sv, solve22};
use crate::softness::Softness;
use crate::step::{BodyState, StepContext, state_pair};

/// A PD servo on a revolute joint, solved implicitly inside the constraint solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Target joint angle (rad).
    pub target_angle: f64,
    /// Target joint angular velocity (rad/s); the damping acts on the rate error.
    pub target_rate: f64,
    /// Proportional gain kp (N m/rad, >= 0).
    pub stiffness: f64,
    /// Derivative gain kd (N m s/rad, >= 0).
    pub damping: f64,
    /// Largest torque the servo applies (N m, >= 0).
    pub max_torque: f64,
}

impl Default for Servo {
    fn default() -> Self {
        Servo {
            target_angle: 0.0,
            target_rate: 0.0,
            stiffness: 300.0,
            damping: 30.0,
            max_torque: 1000.0,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Impulses {
    pub linear: DVec2,
    pub servo: f64,
    pub motor: f64,
    pub lower: f64,
    pub upper: f64,
}

impl Impulses {
    /// The angular impulse of the axial rows together (N m s), as the warm start applies it.
    pub(crate) fn axial(&self) -> f64 {
        self.servo + self.motor + self.lower - self.upper
    }
}

/// A revolute joint's settings, impulses and step numbers. `repr(C)`, in this order: what
/// preparing a joint for a batch's lane reads every step (anchors, reference angle, impulses,
/// switches, limits, servo) comes first, in the record's first three cache lines; the step's
/// numbers, which only the joints solved from their records use, come last.
#[derive(Clone, Debug)]
#[repr(C)]
pub(crate) struct RevoluteJoint {
    pub local_anchor_a: DVec2,
    pub local_anchor_b: DVec2,
    pub reference_angle: f64,
    pub impulses: Impulses,
    pub enable_limit: bool,
    pub enable_motor: bool,
    pub lower_angle: f64,
    pub upper_angle: f64,
    pub servo: Option<Servo>,
    pub motor_speed: f64,
    pub max_motor_torque: f64,
    /// This step's numbers, for the joints solved from their records (and the point rows of
    /// the reference solve in sequence): a joint solved in a batch's lane is prepared straight
    /// into the lane, and this is stale.
    step: Prepared,
}

/// What a step's rows of a revolute joint need besides its settings and impulses, from the two
/// bodies at the start of the step ([`RevoluteJoint::prepared`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prepared {
    /// Anchors relative to the centres of mass, in the bodies' frames (m): what a kept batch
    /// rotates anew each step ([`ServoBatch::refresh`](super::batch::ServoBatch::refresh)).
    pub(super) local_a: DVec2,
    pub(super) local_b: DVec2,
    /// Anchors relative to the centres of mass (m).
    pub(super) anchor_a: DVec2,
    pub(super) anchor_b: DVec2,
    /// `c_b - c_a` (m).
    pub(super) delta_center: DVec2,
    /// The joint angle (rad).
    pub(super) delta_angle: f64,
    /// The axial rows' effective mass (kg m^2).
    pub(super) axial_mass: f64,
    pub(super) servo_softness: Softness,
    /// Inverse masses (1/kg) and inertias (1/(kg m^2)).
    pub(super) inv_mass_a: f64,
    pub(super) inv_mass_b: f64,
    pub(super) inv_i_a: f64,
    pub(super) inv_i_b: f64,
}

impl Prepared {
    const NONE: Prepared = Prepared {
        local_a: DVec2::ZERO,
        local_b: DVec2::ZERO,
        anchor_a: DVec2::ZERO,
        anchor_b: DVec2::ZERO,
        delta_center: DVec2::ZERO,
        delta_angle: 0.0,
        axial_mass: 0.0,
        servo_softness: Softness::RIGID,
        inv_mass_a: 0.0,
        inv_mass_b: 0.0,
        inv_i_a: 0.0,
        inv_i_b: 0.0,
    };
}

/// The rows of a revolute joint with no servo, motor or limit, for one step: the point
/// constraint alone (the joints of chains and grids). The solver iterates a compact array of
/// these (120 bytes; a joint record is 344), whose impulses go back into the records when
/// those are read or changed (`JointRows::sync`).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PointRow {
    /// The joint's slot, for storing the impulse back.
    pub joint: u32,
    body_a: u32,
    body_b: u32,
    /// Anchors relative to the centres of mass at the start of the step (m).
    anchor_a: DVec2,
    anchor_b: DVec2,
    /// `c_b - c_a` at the start of the step (m).
    delta_center: DVec2,
    inv_mass_a: f64,
    inv_mass_b: f64,
    inv_i_a: f64,
    inv_i_b: f64,
    /// The warm start's angular impulse (N m s): the rows this joint lacks carry none.
    axial: f64,
    /// Accumulated linear impulse (N s).
    pub linear: DVec2,
}

/// What `prepare` needs of a body.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyFrame {
    pub center: DVec2,
    pub local_center: DVec2,
    pub rot: Rot,
    pub angle: f64,
    pub inv_mass: f64,
    pub inv_inertia: f64,
}

impl BodyFrame {
    /// What `prepare` needs of body `b`.
    pub(crate) fn of(b: &Body) -> BodyFrame {
        BodyFrame {
            center: b.center,
            local_center: b.local_center,
            rot: b.rot,
            angle: b.angle,
            inv_mass: b.inv_mass,
            inv_inertia: b.inv_inertia,
        }
    }
}

impl RevoluteJoint {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        local_anchor_a: DVec2,
        local_anchor_b: DVec2,
        reference_angle: f64,
        enable_limit: bool,
        lower_angle: f64,
        upper_angle: f64,
        enable_motor: bool,
        motor_speed: f64,
        max_motor_torque: f64,
        servo: Option<Servo>,
    ) -> RevoluteJoint {
        RevoluteJoint {
            local_anchor_a,
            local_anchor_b,
            reference_angle,
            enable_limit,
            lower_angle,
            upper_angle,
            enable_motor,
            motor_speed,
            max_motor_torque,
            servo,
            impulses: Impulses::default(),
            step: Prepared::NONE,
        }
    }

    /// Whether the joint has only its point rows (no servo, motor or limit).
    pub(crate) fn is_plain(&self) -> bool {
        self.servo.is_none() && !self.enable_motor && !self.enable_limit
    }

    /// The compact rows of a plain joint (see [`RevoluteJoint::is_plain`]) between bodies
    /// `body_a` and `body_b` (slots), from `p`, its numbers for this step.
    pub(crate) fn point_row(&self, joint: u32, body_a: u32, body_b: u32, p: &Prepared) -> PointRow {
        let i = &self.impulses;
        PointRow {
            joint,
            body_a,
            body_b,
            anchor_a: p.anchor_a,
            anchor_b: p.anchor_b,
            delta_center: p.delta_center,
            inv_mass_a: p.inv_mass_a,
            inv_mass_b: p.inv_mass_b,
            inv_i_a: p.inv_i_a,
            inv_i_b: p.inv_i_b,
            axial: i.axial(),
            linear: i.linear,
        }
    }

    /// Starts a step with `ctx`: clears the impulses when warm starting is off.
    pub(crate) fn begin_step(&mut self, ctx: &StepContext) {
        if !ctx.warm_starting {
            self.impulses = Impulses::default();
        }
    }

    /// This step's numbers of the joint between bodies `a` and `b`, with `ctx`.
    pub(crate) fn prepared(&self, a: &BodyFrame, b: &BodyFrame, ctx: &StepContext) -> Prepared {
        let k = a.inv_inertia + b.inv_inertia;
        let axial_mass = if k > 0.0 { 1.0 / k } else { 0.0 };
        let local_a = self.local_anchor_a - a.local_center;
        let local_b = self.local_anchor_b - b.local_center;
        Prepared {
            local_a,
            local_b,
            anchor_a: a.rot.rotate(local_a),
            anchor_b: b.rot.rotate(local_b),
            delta_center: b.center - a.center,
            delta_angle: b.angle - a.angle - self.reference_angle,
            axial_mass,
            servo_softness: match self.servo {
                Some(s) => Softness::servo(s.stiffness, s.damping, ctx.h, axial_mass),
                None => Softness::RIGID,
            },
            inv_mass_a: a.inv_mass,
            inv_mass_b: b.inv_mass,
            inv_i_a: a.inv_inertia,
            inv_i_b: b.inv_inertia,
        }
    }

    /// This step's numbers, as [`RevoluteJoint::keep`] left them.
    pub(crate) fn step(&self) -> &Prepared {
        &self.step
    }

    /// Keeps `p`, this step's numbers, for the rows solved from the record.
    pub(crate) fn keep(&mut self, p: Prepared) {
        self.step = p;
    }

    pub(crate) fn warm_start(&self, sa: &mut BodyState, sb: &mut BodyState) {
        let p = &self.step;
        let ra = sa.dq.rotate(p.anchor_a);
        let rb = sb.dq.rotate(p.anchor_b);
        let i = &self.impulses;
        let axial = i.axial();
        sa.v -= p.inv_mass_a * i.linear;
        sa.w -= p.inv_i_a * (cross(ra, i.linear) + axial);
        sb.v += p.inv_mass_b * i.linear;
        sb.w += p.inv_i_b * (cross(rb, i.linear) + axial);
    }

    /// Current joint angle (rad) from the angles turned since the step began.
    #[inline]
    fn angle(&self, sa: &BodyState, sb: &BodyState) -> f64 {
        self.step.delta_angle + (sb.da - sa.da)
    }

    pub(crate) fn solve(
        &mut self,
        sa: &mut BodyState,
        sb: &mut BodyState,
        ctx: &StepContext,
        use_bias: bool,
    ) {
        let p = &self.step;
        let (ma, mb, ia, ib) = (p.inv_mass_a, p.inv_mass_b, p.inv_i_a, p.inv_i_b);
        let (va, mut wa, vb, mut wb) = (sa.v, sa.w, sb.v, sb.w);
        let fixed_rotation = ia + ib == 0.0;
        let angle = self.angle(sa, sb);

        if let Some(servo) = self.servo
            && !fixed_rotation
        {
            let c = angle - servo.target_angle;
            let s = p.servo_softness;
            let cdot = wb - wa - servo.target_rate;
            let impulse = -s.mass_scale * p.axial_mass * (cdot + s.bias_rate * c)
                - s.impulse_scale * self.impulses.servo;
            let max = ctx.h * servo.max_torque;
            let old = self.impulses.servo;
            self.impulses.servo = (old + impulse).clamp(-max, max);
            let impulse = self.impulses.servo - old;
            wa -= ia * impulse;
            wb += ib * impulse;
        }

        if self.enable_motor && !fixed_rotation {
            let cdot = wb - wa - self.motor_speed;
            let impulse = -p.axial_mass * cdot;
            let max = ctx.h * self.max_motor_torque;
            let old = self.impulses.motor;
            self.impulses.motor = (old + impulse).clamp(-max, max);
            let impulse = self.impulses.motor - old;
            wa -= ia * impulse;
            wb += ib * impulse;
        }

        if self.enable_limit && !fixed_rotation {
            let row = |c: f64, accumulated: &mut f64, cdot: f64| -> f64 {
                let (bias, mass_scale, impulse_scale) = if c > 0.0 {
                    (c * ctx.inv_h, 1.0, 0.0)
                } else if use_bias {
                    let s = ctx.joint_softness;
                    (s.bias_rate * c, s.mass_scale, s.impulse_scale)
                } else {
                    (0.0, 1.0, 0.0)
                };
                let impulse =
                    -p.axial_mass * mass_scale * (cdot + bias) - impulse_scale * *accumulated;
                let new = (*accumulated + impulse).max(0.0);
                let applied = new - *accumulated;
                *accumulated = new;
                applied
            };
            // A limit away from its stop applies nothing, and then the velocities are left as
            // they are: the same as `w -= i * 0` (but for a velocity of exactly -0, which
            // `w += i * 0` makes +0), and skipping the update, the common case, lets the
            // processor go on to the next row without waiting for this one.
            let lower = row(angle - self.lower_angle, &mut self.impulses.lower, wb - wa);
            if lower != 0.0 {
                wa -= ia * lower;
                wb += ib * lower;
            }
            let upper = row(self.upper_angle - angle, &mut self.impulses.upper, wa - wb);
            if upper != 0.0 {
                wa += ia * upper;
                wb -= ib * upper;
            }
        }

        point_constraint(
            (sa, sb),
            (p.anchor_a, p.anchor_b, p.delta_center),
            (ma, mb, ia, ib),
            (va, wa, vb, wb),
            &mut self.impulses.linear,
            ctx,
            use_bias,
        );
    }
}

impl PointRow {
    /// Refreshes the row's anchors and centre offset from `p`, its joint's numbers for this
    /// step; its masses and impulse stay (see `ServoBatch::refresh`).
    pub(crate) fn refresh(&mut self, p: &Prepared) {
        self.anchor_a = p.anchor_a;
        self.anchor_b = p.anchor_b;
        self.delta_center = p.delta_center;
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let ra = sa.dq.rotate(self.anchor_a);
        let rb = sb.dq.rotate(self.anchor_b);
        sa.v -= self.inv_mass_a * self.linear;
        sa.w -= self.inv_i_a * (cross(ra, self.linear) + self.axial);
        sb.v += self.inv_mass_b * self.linear;
        sb.w += self.inv_i_b * (cross(rb, self.linear) + self.axial);
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let velocities = (sa.v, sa.w, sb.v, sb.w);
        point_constraint(
            (sa, sb),
            (self.anchor_a, self.anchor_b, self.delta_center),
            (self.inv_mass_a, self.inv_mass_b, self.inv_i_a, self.inv_i_b),
            velocities,
            &mut self.linear,
            ctx,
            use_bias,
        );
    }
}

/// The point constraint's two rows on velocities `(va, wa, vb, wb)` (the bodies' own, after any
/// earlier rows), accumulating into `linear`; writes the new velocities into the bodies. The
/// last rows of every revolute joint.
#[inline(always)]
fn point_constraint(
    (sa, sb): (&mut BodyState, &mut BodyState),
    (anchor_a, anchor_b, delta_center): (DVec2, DVec2, DVec2),
    (ma, mb, ia, ib): (f64, f64, f64, f64),
    (mut va, mut wa, mut vb, mut wb): (DVec2, f64, DVec2, f64),
    linear: &mut DVec2,
    ctx: &StepContext,
    use_bias: bool,
) {
    let ra = sa.dq.rotate(anchor_a);
    let rb = sb.dq.rotate(anchor_b);
    let cdot = (vb + cross_sv(wb, rb)) - (va + cross_sv(wa, ra));
    let (bias, mass_scale, impulse_scale) = if use_bias {
        let separation = (sb.dp - sa.dp) + (rb - ra) + delta_center;
        let s = ctx.joint_softness;
        (s.bias_rate * separation, s.mass_scale, s.impulse_scale)
    } else {
        (DVec2::ZERO, 1.0, 0.0)
    };
    let k11 = ma + mb + ra.y * ra.y * ia + rb.y * rb.y * ib;
    let k12 = -ra.y * ra.x * ia - rb.y * rb.x * ib;
    let k22 = ma + mb + ra.x * ra.x * ia + rb.x * rb.x * ib;
    let b = solve22(k11, k12, k22, cdot + bias);
    let impulse = -mass_scale * b - impulse_scale * *linear;
    *linear += impulse;
    va -= ma * impulse;
    wa -= ia * cross(ra, impulse);
    vb += mb * impulse;
    wb += ib * cross(rb, impulse);
    sa.v = va;
    sa.w = wa;
    sb.v = vb;
    sb.w = wb;
}
