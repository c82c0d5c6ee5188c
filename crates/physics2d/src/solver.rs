//! The solver stage of a step: compact body states, then sub-steps of
//! integrate velocities -> warm start -> solve (soft, biased) -> integrate positions -> relax
//! (rigid), then restitution and storing impulses for the next step.

use glam::DVec2;

use crate::body::{Body, BodyType};
use crate::contact_batches::ContactRows;
use crate::joint::{
    BodyFrame, Impulses, JointKind, JointRecord, NO_BODY, PointBatch, PointRow, Prepared,
    RevoluteJoint, ServoBatch,
};
use crate::lanes::{LaneSlot, Members, WIDTH};
use crate::levels::Colours;
use crate::math::Rot;
use crate::softness::Softness;
use crate::world::World;

/// The hot per-body state the solver iterates over. Positions are deltas since the step began,
/// so constraints compare small numbers however far the world is from the origin. One cache
/// line, in the two halves of four numbers the lanes gather (`lanes::front` and `lanes::back`).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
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

/// Numbers shared by all constraints for one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepContext {
    /// Sub-step (s).
    pub h: f64,
    /// 1 / h (1/s).
    pub inv_h: f64,
    /// 1 / the step (1/s).
    pub inv_dt: f64,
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
/// drag joints: their rows need the joint's settings anyway), or a batch of joints solved side
/// by side (an index into the servo batches or the point batches).
#[derive(Clone, Copy, Debug, PartialEq)]
enum JointRow {
    Point(u32),
    Record(u32),
    ServoBatch(u32),
    PointBatch(u32),
}

/// How a joint's rows are solved: alone from its record, or as a servoed joint
/// ([`ServoBatch`]) or a plain one ([`PointBatch`], alone a [`PointRow`]) that may share a batch.
#[derive(Clone, Copy, Debug, PartialEq)]
enum RowKind {
    Record,
    Servo,
    Plain,
}

/// What the joint schedule depends on, per joint in joint order: its slot, its two body slots
/// and how its rows are solved. With the same keys and the same fixed bodies, last step's
/// schedule is this step's.
#[derive(Clone, Copy, Debug, PartialEq)]
struct RowKey {
    slot: u32,
    bodies: [u32; 2],
    kind: RowKind,
}

/// Where a kept schedule put a joint, by slot: a lane of a servo batch or of a point batch, the
/// point-row array (index), or nowhere it must refill (solved from its record, or gone).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    None,
    Servo(LaneSlot),
    Point(LaneSlot),
    Single(u32),
}

/// Last step's joint schedule, reused while the constraint graph is unchanged (a ragdoll's
/// joints stay the same step after step; sorting and packing them every step had cost a tenth
/// of a ragdoll's step, and a grid's 19 701 are now sorted once, not every step).
#[derive(Clone, Debug, Default)]
struct JointPlan {
    /// The joints the schedule was made for, and the fixed bodies it assumed.
    keys: Vec<RowKey>,
    fixed: Vec<bool>,
    /// The scheduled order (`ServoBatch(p)` for the p-th entry of `servo_batches`, `PointBatch(p)`
    /// of `point_batches`, `Point(k)` for the k-th of `singles`); when not batching, colour order
    /// (`Point(k)` for the k-th plain joint in it).
    order: Vec<JointRow>,
    /// Each servo batch's and each point batch's joint slots.
    servo_batches: Vec<Members>,
    point_batches: Vec<Members>,
    /// The plain joints solved alone, in the order of their point rows.
    singles: Vec<u32>,
    /// By joint slot: where it went.
    places: Vec<Place>,
}

impl JointPlan {
    /// No plan: the next schedule makes one.
    fn clear(&mut self) {
        self.keys.clear();
        self.fixed.clear();
        self.order.clear();
        self.servo_batches.clear();
        self.point_batches.clear();
        self.singles.clear();
        self.places.clear();
    }

    /// Where the plan put the joint in `slot`.
    fn place(&self, slot: u32) -> Place {
        self.places
            .get(slot as usize)
            .copied()
            .unwrap_or(Place::None)
    }

    /// Puts the joints `keys` (in joint order) in colour order and batches the servoed joints,
    /// and the plain ones, within each colour (a level of that order).
    fn make(&mut self, keys: &[RowKey], fixed: &[bool], colours: &mut Colours) {
        self.clear();
        self.keys.extend_from_slice(keys);
        self.fixed.extend_from_slice(fixed);
        let top = keys.iter().map(|k| k.slot + 1).max().unwrap_or(0);
        self.places.resize(top as usize, Place::None);
        colours.order(keys.iter().map(|k| k.bodies), fixed);
        for members in colours.each() {
            // The servoed and the plain joints of this colour waiting for a full batch.
            let mut waiting = [Members::default(); 2];
            for &i in members {
                let RowKey { slot, kind, .. } = keys[i as usize];
                let w = match kind {
                    RowKind::Record => {
                        self.order.push(JointRow::Record(slot));
                        continue;
                    }
                    RowKind::Servo => 0,
                    RowKind::Plain => 1,
                };
                if let Some(full) = waiting[w].add(slot) {
                    self.batch(w == 0, full);
                }
            }
            // The colour's last, short batches; a joint alone is solved alone.
            match waiting[0].slots() {
                [] => {}
                [j] => self.order.push(JointRow::Record(*j)),
                _ => self.batch(true, waiting[0]),
            }
            match waiting[1].slots() {
                [] => {}
                [j] => {
                    let k = self.singles.len() as u32;
                    self.singles.push(*j);
                    self.order.push(JointRow::Point(k));
                    self.places[*j as usize] = Place::Single(k);
                }
                _ => self.batch(false, waiting[1]),
            }
        }
    }

    /// Schedules the joints `members` (servoed, or plain) as one batch.
    fn batch(&mut self, servo: bool, members: Members) {
        let batches = if servo {
            &mut self.servo_batches
        } else {
            &mut self.point_batches
        };
        let p = batches.len();
        batches.push(members);
        self.order.push(if servo {
            JointRow::ServoBatch(p as u32)
        } else {
            JointRow::PointBatch(p as u32)
        });
        for (k, &slot) in members.slots().iter().enumerate() {
            let lane = LaneSlot::new(p, k);
            self.places[slot as usize] = if servo {
                Place::Servo(lane)
            } else {
                Place::Point(lane)
            };
        }
    }
}

/// The joints' rows for one step, in colour order (see [`Colours`]): the batches solve each
/// colour's joints side by side, bit for bit as that sequence.
#[derive(Clone, Debug, Default)]
pub(crate) struct JointRows {
    /// Whether the rows are scheduled by colour and batched (else solved one by one in colour
    /// order, the plan holding that order and no keys).
    batching: bool,
    points: Vec<PointRow>,
    pub(crate) servo_batches: Vec<ServoBatch>,
    pub(crate) point_batches: Vec<PointBatch>,
    colours: Colours,
    keys: Vec<RowKey>,
    plan: JointPlan,
    /// Whether the batches and point rows hold every joint's settings (servo, limits, masses,
    /// anchors in the bodies' frames, impulses) as the records do, for a plan made for these
    /// joints: none was changed, created or destroyed, and no body's mass, centre of mass or
    /// type changed, since they were filled (the world's setters call
    /// [`JointRows::settings_changed`]). Then a step only refreshes their geometry.
    settings_kept: bool,
    /// The sub-step (s) the rows were prepared for (a servo's softness depends on it).
    prepared_h: f64,
    /// Joints (slots) whose servo got new settings since the rows were filled
    /// ([`JointRows::servo_changed`]), for the next refresh to take.
    servo_edits: Vec<u32>,
    /// Whether the batches and point rows hold impulses that their joint records do not have
    /// yet: a step that only refreshed them leaves them there (the next one warm starts from
    /// them), [`JointRows::sync`] writes them into the records when those are read to prepare
    /// the joints or are about to change, and [`JointRows::impulses`] reads them where they are.
    unstored: bool,
    /// How many steps reused the plan (for the test that checks the reuse).
    #[cfg(test)]
    pub(crate) reused: usize,
    /// How many of them only refreshed the kept rows (for the test that checks it).
    #[cfg(test)]
    pub(crate) refreshed: usize,
}

impl JointRows {
    /// Before a joint is changed, created or destroyed, or a body's mass, centre of mass or
    /// type changes: the records get the rows' impulses ([`JointRows::sync`]), and the next
    /// step prepares every joint from its record.
    pub(crate) fn settings_changed(&mut self, joints: &mut [JointRecord]) {
        self.sync(joints);
        self.settings_kept = false;
    }

    /// Notes that joint `slot`'s servo, which it had and keeps, has new settings (and nothing
    /// else changed): a step that refreshes the rows takes them into its lane, if it has one
    /// (the other joints are prepared from their records anyway).
    pub(crate) fn servo_changed(&mut self, slot: u32) {
        if !self.settings_kept {
            return;
        }
        if self.servo_edits.len() >= self.plan.places.len() {
            // More edits than joints: set over and over between steps. Prepare them all.
            self.settings_kept = false;
            self.servo_edits.clear();
            return;
        }
        self.servo_edits.push(slot);
    }

    /// Writes the batches' and point rows' impulses into their joints' records, if these do
    /// not hold them yet.
    fn sync(&mut self, joints: &mut [JointRecord]) {
        if self.unstored {
            self.store(joints);
            self.unstored = false;
        }
    }

    /// The last step's impulses of revolute joint `slot`, whose record is `r`: from its lane
    /// or point row while the record does not hold them yet.
    #[inline]
    pub(crate) fn impulses(&self, slot: u32, r: &RevoluteJoint) -> Impulses {
        let mut i = r.impulses;
        if !self.unstored {
            return i;
        }
        match self.plan.place(slot) {
            Place::Servo(lane) => {
                if let Some((b, k)) = lane.get()
                    && let Some(batch) = self.servo_batches.get(b)
                {
                    batch.unpack(k, &mut i);
                }
            }
            Place::Point(lane) => {
                if let Some((b, k)) = lane.get()
                    && let Some(batch) = self.point_batches.get(b)
                {
                    i.linear = batch.linear(k);
                }
            }
            Place::Single(k) => {
                if let Some(row) = self.points.get(k as usize) {
                    i.linear = row.linear;
                }
            }
            Place::None => {}
        }
        i
    }

    /// Whether a step with `ctx`, batching, can keep the rows' settings and plan and only
    /// [`refresh`](JointRows::refresh) them: nothing changed since they were filled, for the
    /// same sub-step, and warm starting keeps the impulses.
    fn can_refresh(&self, batching: bool, ctx: &StepContext) -> bool {
        batching && self.settings_kept && self.prepared_h == ctx.h && ctx.warm_starting
    }

    /// Prepares a step's rows with the last step's plan and settings (see
    /// [`JointRows::can_refresh`]): the batches' geometry is computed from `bodies` in the
    /// lanes, the joints solved from their records and the plain ones alone are prepared as in
    /// a full step, and the servos' new settings ([`JointRows::servo_changed`]) go into their
    /// lanes.
    fn refresh(&mut self, joints: &mut [JointRecord], bodies: &[Body], ctx: &StepContext) {
        #[cfg(test)]
        {
            self.reused += 1;
            self.refreshed += 1;
        }
        let frame = |i: u32| BodyFrame::of(&bodies[i as usize]);
        for row in &self.plan.order {
            match *row {
                JointRow::ServoBatch(p) => self.servo_batches[p as usize].refresh(bodies),
                JointRow::PointBatch(p) => self.point_batches[p as usize].refresh(bodies),
                JointRow::Point(k) => {
                    let row = &mut self.points[k as usize];
                    let j = &joints[row.joint as usize];
                    if let JointKind::Revolute(r) = &j.kind {
                        row.refresh(&r.prepared(&frame(j.body_a), &frame(j.body_b), ctx));
                    }
                }
                JointRow::Record(slot) => joints[slot as usize].prepare_alone(bodies, ctx),
            }
        }
        for slot in self.servo_edits.drain(..) {
            if let Place::Servo(lane) = self.plan.place(slot)
                && let Some((b, k)) = lane.get()
                && let Some(batch) = self.servo_batches.get_mut(b)
                && let JointKind::Revolute(r) = &joints[slot as usize].kind
                && let Some(servo) = &r.servo
            {
                batch.set_servo(k, servo, ctx.h);
            }
        }
    }

    /// Starts a step's rows: scheduled by colour and batched when `batching`, else one by one.
    fn begin(&mut self, batching: bool) {
        self.batching = batching;
        self.keys.clear();
        // (Every joint is prepared from its record: the servos' new settings with it.)
        self.servo_edits.clear();
        if !batching {
            self.settings_kept = false;
            self.points.clear();
            self.servo_batches.clear();
            self.point_batches.clear();
            self.plan.clear();
        }
    }

    /// Adds revolute joint `slot` between `bodies` (slots), with `p`, this step's numbers, to
    /// the rows (in joint order) with its schedule key. While batching, a joint solved in a
    /// batch's lane or a point row is prepared straight into its place in last step's schedule,
    /// if it had one: while the joint is at hand, so that a kept schedule needs no second pass
    /// over the joints (otherwise [`JointRows::schedule`] orders and packs the rows anew). The
    /// joints solved from their records keep `p` there.
    fn push_revolute(&mut self, slot: u32, bodies: [u32; 2], r: &mut RevoluteJoint, p: Prepared) {
        let kind = if r.is_plain() {
            RowKind::Plain
        } else if r.is_batchable(&p) {
            RowKind::Servo
        } else {
            RowKind::Record
        };
        self.keys.push(RowKey { slot, bodies, kind });
        if !self.batching || kind == RowKind::Record {
            r.keep(p);
            return;
        }
        // (If the plan turns out stale, `schedule` makes and packs a new one over this.)
        self.place_prepared(slot, bodies, r, p);
    }

    /// Puts `p`, this step's numbers of revolute joint `slot` (between `bodies`), where the
    /// plan solves it: into its lane or point row, or, solved from its record (a servoed joint
    /// alone in its colour, or no plan yet), into the record.
    fn place_prepared(&mut self, slot: u32, bodies: [u32; 2], r: &mut RevoluteJoint, p: Prepared) {
        match self.plan.place(slot) {
            Place::None => r.keep(p),
            place => self.fill(place, slot, bodies, r, &p),
        }
    }

    /// Adds joint `slot` (prepared this step), solved from its record, to the rows.
    fn push_record(&mut self, slot: u32, bodies: [u32; 2]) {
        let kind = RowKind::Record;
        self.keys.push(RowKey { slot, bodies, kind });
    }

    /// Fills joint `slot`'s place in the schedule (between `bodies`) from `r` and `p`, its
    /// numbers for this step: its lane of a batch, or its point row.
    fn fill(&mut self, place: Place, slot: u32, bodies: [u32; 2], r: &RevoluteJoint, p: &Prepared) {
        match place {
            Place::Servo(lane) => {
                if let Some((b, k)) = lane.get()
                    && let Some(batch) = self.servo_batches.get_mut(b)
                {
                    batch.set_lane(k, r, p);
                }
            }
            Place::Point(lane) => {
                if let Some((b, k)) = lane.get()
                    && let Some(batch) = self.point_batches.get_mut(b)
                {
                    batch.set_lane(k, r, p);
                }
            }
            Place::Single(k) => {
                if let Some(row) = self.points.get_mut(k as usize) {
                    *row = r.point_row(slot, bodies[0], bodies[1], p);
                }
            }
            Place::None => {}
        }
    }

    /// Orders the joints (keyed in joint order by [`JointRows::push_revolute`] and
    /// [`JointRows::push_record`]) by colour; `fixed` as for [`Colours::order`]. While batching,
    /// batches within each colour the servoed joints [`ServoBatch`] can solve and the plain ones
    /// ([`PointBatch`]). The order and batching are redone, and the batches and point rows
    /// packed anew (their joints prepared again from `bodies` with `ctx`), only when the joints,
    /// their bodies, their kinds or the fixed bodies changed since the last step; otherwise
    /// `push_revolute` has refilled them. Not batching, every step orders the joints anew, plain
    /// ones in point rows and the others from their records.
    fn schedule(
        &mut self,
        joints: &mut [JointRecord],
        bodies: &[Body],
        fixed: &[bool],
        ctx: &StepContext,
    ) {
        if !self.batching {
            let JointRows {
                points,
                colours,
                keys,
                plan,
                ..
            } = self;
            for &i in colours.order(keys.iter().map(|k| k.bodies), fixed) {
                let RowKey { slot, bodies, kind } = keys[i as usize];
                let row = match &joints[slot as usize].kind {
                    JointKind::Revolute(r) if kind == RowKind::Plain => {
                        points.push(r.point_row(slot, bodies[0], bodies[1], r.step()));
                        JointRow::Point(points.len() as u32 - 1)
                    }
                    _ => JointRow::Record(slot),
                };
                plan.order.push(row);
            }
            return;
        }
        // The rows now hold the records' settings, for this sub-step.
        self.settings_kept = true;
        self.prepared_h = ctx.h;
        if self.keys == self.plan.keys && fixed == self.plan.fixed.as_slice() {
            #[cfg(test)]
            {
                self.reused += 1;
            }
            return;
        }
        self.plan.make(&self.keys, fixed, &mut self.colours);
        self.pack(joints, bodies, fixed, ctx);
    }

    /// Packs the plan's batches and point rows, preparing their joints (between `bodies`,
    /// with `ctx`) into them.
    fn pack(
        &mut self,
        joints: &mut [JointRecord],
        bodies: &[Body],
        fixed: &[bool],
        ctx: &StepContext,
    ) {
        // The body slots of each joint of a batch, lane by lane (lanes past it unused).
        let members = |m: &Members| {
            let mut bodies = [[0; 2]; WIDTH];
            for (b, &j) in bodies.iter_mut().zip(m.slots()) {
                let r = &joints[j as usize];
                *b = [r.body_a, r.body_b];
            }
            bodies
        };
        let plan = &self.plan;
        self.servo_batches.clear();
        self.servo_batches.extend(
            plan.servo_batches
                .iter()
                .map(|&m| ServoBatch::empty(m, &members(&m)[..m.slots().len()], fixed)),
        );
        self.point_batches.clear();
        self.point_batches.extend(
            plan.point_batches
                .iter()
                .map(|&m| PointBatch::empty(m, &members(&m)[..m.slots().len()], fixed)),
        );
        self.points.clear();
        self.points.resize(plan.singles.len(), PointRow::default());
        // The joints prepared into last step's places (`push_revolute`) are prepared again
        // into their new ones; a servoed joint the new plan solves alone, from its record,
        // gets its numbers there. (Joints solved from their records by kind kept theirs.)
        let frame = |i: u32| BodyFrame::of(&bodies[i as usize]);
        for i in 0..self.keys.len() {
            let key = self.keys[i];
            let JointRecord {
                body_a,
                body_b,
                kind,
                ..
            } = &mut joints[key.slot as usize];
            let JointKind::Revolute(r) = kind else {
                continue;
            };
            if key.kind == RowKind::Record {
                continue;
            }
            let p = r.prepared(&frame(*body_a), &frame(*body_b), ctx);
            self.place_prepared(key.slot, [*body_a, *body_b], r, p);
        }
    }

    fn warm_start(&self, joints: &[JointRecord], states: &mut [BodyState]) {
        for row in &self.plan.order {
            match *row {
                JointRow::Point(k) => self.points[k as usize].warm_start(states),
                JointRow::Record(j) => joints[j as usize].warm_start(states),
                JointRow::ServoBatch(p) => self.servo_batches[p as usize].warm_start(states),
                JointRow::PointBatch(p) => self.point_batches[p as usize].warm_start(states),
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
        let JointRows {
            points,
            servo_batches,
            point_batches,
            plan,
            ..
        } = self;
        let order = &plan.order;
        // All plain and unbatched (a chain): the compact array in order, without the dispatch.
        if servo_batches.is_empty() && point_batches.is_empty() && points.len() == order.len() {
            for p in points.iter_mut() {
                p.solve(states, ctx, use_bias);
            }
            return;
        }
        for row in order {
            match *row {
                JointRow::Point(k) => points[k as usize].solve(states, ctx, use_bias),
                JointRow::Record(j) => joints[j as usize].solve(states, ctx, use_bias),
                JointRow::ServoBatch(p) => servo_batches[p as usize].solve(states, ctx, use_bias),
                JointRow::PointBatch(p) => point_batches[p as usize].solve(states, ctx, use_bias),
            }
        }
    }

    /// Ends a step's rows. After a step that only refreshed them, their impulses stay in the
    /// batches and point rows until the records are read or changed ([`JointRows::sync`]).
    /// After a step that prepared every joint from its record (something had changed, as it
    /// does every step for a controller that sets its servos), they go straight into the
    /// records, which the next step will most likely read and change again.
    fn finish(&mut self, joints: &mut [JointRecord], refreshed: bool) {
        if refreshed {
            self.unstored = true;
        } else {
            self.store(joints);
        }
    }

    /// Writes the point rows' and batches' impulses into their joints.
    fn store(&self, joints: &mut [JointRecord]) {
        for p in &self.points {
            if let JointKind::Revolute(r) = &mut joints[p.joint as usize].kind {
                r.impulses.linear = p.linear;
            }
        }
        for batch in &self.point_batches {
            for (k, &j) in batch.joints().iter().enumerate() {
                if let JointKind::Revolute(r) = &mut joints[j as usize].kind {
                    r.impulses.linear = batch.linear(k);
                }
            }
        }
        for batch in &self.servo_batches {
            for (k, &j) in batch.joints().iter().enumerate() {
                if let JointKind::Revolute(r) = &mut joints[j as usize].kind {
                    batch.unpack(k, &mut r.impulses);
                }
            }
        }
    }
}

/// Scratch arrays reused every step, so a warm world allocates nothing.
#[derive(Clone, Debug, Default)]
pub(crate) struct Solver {
    pub states: Vec<BodyState>,
    motions: Vec<Integration>,
    pub(crate) contact_rows: ContactRows,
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
        let substeps = def.substeps.max(1);
        let h = dt / f64::from(substeps);
        let inv_h = 1.0 / h;
        let contact_hertz = def.contact_hertz.min(0.125 * inv_h);
        StepContext {
            h,
            inv_h,
            inv_dt: 1.0 / dt,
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

        // Prepare joints: while nothing changed them, only the batches' geometry (with the
        // joints solved from their records); otherwise every joint, in joint order, and the
        // schedule checked against the joints (see below).
        let rows = &mut solver.joint_rows;
        let refresh = rows.can_refresh(batching, &ctx);
        if refresh {
            rows.refresh(joints, bodies, &ctx);
        } else {
            // (The records are read: they take last step's impulses from the rows first.)
            rows.sync(joints);
            rows.begin(batching);
            let frame = |i: u32| BodyFrame::of(&bodies[i as usize]);
            for (i, j) in joints.iter_mut().enumerate() {
                if !j.alive {
                    continue;
                }
                let slots = [j.body_a, j.body_b];
                match &mut j.kind {
                    JointKind::Revolute(r) if j.body_a != NO_BODY => {
                        r.begin_step(&ctx);
                        let p = r.prepared(&frame(j.body_a), &frame(j.body_b), &ctx);
                        rows.push_revolute(i as u32, slots, r, p);
                    }
                    _ => {
                        j.prepare_alone(bodies, &ctx);
                        rows.push_record(i as u32, slots);
                    }
                }
            }
        }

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

        let Solver {
            states,
            motions,
            contact_rows,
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
        let rows = &world.solver.joint_rows;
        let alone = rows
            .plan
            .order
            .iter()
            .filter(|row| matches!(row, super::JointRow::Record(_)))
            .count();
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
