//! The joints' rows for the solver: which joints are solved from their records, which as compact
//! point rows and which side by side in batches (`joint::batch`), in what order, and the
//! impulses carried between the rows and the records. As `contact::rows` for the contacts.

use super::batch::{PointBatch, ServoBatch};
use super::record::{JointKind, JointRecord, NO_BODY};
use super::revolute::{BodyFrame, Impulses, PointRow, Prepared, RevoluteJoint};
use crate::body::Body;
use crate::lanes::{LaneSlot, Members, WIDTH};
use crate::levels::Colours;
use crate::step::{BodyState, StepContext};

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
/// joints stay the same step after step; sorting and packing them every step would cost a
/// tenth of a ragdoll's step, and a grid's 19 701 are sorted once, not every step).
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

    /// How many joints the plan solves from their records.
    #[cfg(test)]
    pub(crate) fn solved_from_records(&self) -> usize {
        let record = |row: &&JointRow| matches!(row, JointRow::Record(_));
        self.plan.order.iter().filter(record).count()
    }

    /// Prepares the joints for a step with `ctx` between `bodies`; returns whether the rows
    /// were only refreshed. While nothing changed the joints, only the batches' geometry is new
    /// (and the joints solved from their records are prepared again); otherwise every joint is
    /// prepared, in joint order, and [`schedule`](JointRows::schedule) must check the plan.
    pub(crate) fn prepare(
        &mut self,
        joints: &mut [JointRecord],
        bodies: &[Body],
        ctx: &StepContext,
        batching: bool,
    ) -> bool {
        if self.can_refresh(batching, ctx) {
            self.refresh(joints, bodies, ctx);
            return true;
        }
        // (The records are read: they take last step's impulses from the rows first.)
        self.sync(joints);
        self.begin(batching);
        let frame = |i: u32| BodyFrame::of(&bodies[i as usize]);
        for (i, j) in joints.iter_mut().enumerate() {
            if !j.alive {
                continue;
            }
            let slots = [j.body_a, j.body_b];
            match &mut j.kind {
                JointKind::Revolute(r) if j.body_a != NO_BODY => {
                    r.begin_step(ctx);
                    let p = r.prepared(&frame(j.body_a), &frame(j.body_b), ctx);
                    self.push_revolute(i as u32, slots, r, p);
                }
                _ => {
                    j.prepare_alone(bodies, ctx);
                    self.push_record(i as u32, slots);
                }
            }
        }
        false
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
    pub(crate) fn schedule(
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

    pub(crate) fn warm_start(&self, joints: &[JointRecord], states: &mut [BodyState]) {
        for row in &self.plan.order {
            match *row {
                JointRow::Point(k) => self.points[k as usize].warm_start(states),
                JointRow::Record(j) => joints[j as usize].warm_start(states),
                JointRow::ServoBatch(p) => self.servo_batches[p as usize].warm_start(states),
                JointRow::PointBatch(p) => self.point_batches[p as usize].warm_start(states),
            }
        }
    }

    pub(crate) fn solve(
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
    pub(crate) fn finish(&mut self, joints: &mut [JointRecord], refreshed: bool) {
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
