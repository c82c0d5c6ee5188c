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
//! [`ServoBatch`] runs the warm start and the servo, limit and point rows of up to `WIDTH`
//! joints at a time, one per SIMD lane, and [`PointBatch`] the point rows of plain joints,
//! operation for operation: a change to the arithmetic of [`RevoluteJoint::solve`] or
//! `point_constraint` must be made there too
//! (`solver::tests::batched_lanes_equal_the_sequential_solve_bit_for_bit` fails until it is).

use glam::DVec2;

use crate::body::Body;
use crate::lanes::{BatchBodies, Gathered, Members, Wide, apply_impulse, clamp, rotate};

use crate::math::{Rot, cross, cross_sv, solve22};
use crate::softness::Softness;
use crate::solver::{BodyState, StepContext, state_pair};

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
    /// rotates anew each step ([`ServoBatch::refresh`]).
    local_a: DVec2,
    local_b: DVec2,
    /// Anchors relative to the centres of mass (m).
    anchor_a: DVec2,
    anchor_b: DVec2,
    /// `c_b - c_a` (m).
    delta_center: DVec2,
    /// The joint angle (rad).
    delta_angle: f64,
    /// The axial rows' effective mass (kg m^2).
    axial_mass: f64,
    servo_softness: Softness,
    /// Inverse masses (1/kg) and inertias (1/(kg m^2)).
    inv_mass_a: f64,
    inv_mass_b: f64,
    inv_i_a: f64,
    inv_i_b: f64,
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
/// [`PointRow`]'s warm start and solve in one lane each, operation for operation (the grid's
/// and the chains' joints).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointBatch {
    /// The joints' slots, lane by lane.
    joints: Members,
    point: PointLanes,
    /// The warm start's angular impulse (N m s), as [`PointRow`]'s.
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
