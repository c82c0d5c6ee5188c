//! Contact constraints solved [`WIDTH32`] at a time, one per SIMD lane (`lanes32::Wide32`:
//! eight f32 lanes with AVX, four on x86-64's SSE2 baseline), with results bit for bit equal to
//! solving them one after the other.
//!
//! [`ContactRows::schedule`] sorts the constraints by dependency level ([`Levels`]) and batches
//! those of equal point count within each level. The lanes do exactly the scalar
//! [`ContactConstraint`] rows' arithmetic, operation for operation (no fused multiply-add, the
//! same expression trees, selects where the scalar code branches; a two-point manifold's normal
//! rows run the very same generic `constraint::pair_impulses`), so a batch's results are
//! those of its constraints solved alone, and the whole solve's those of the sequence.
//! Maxima are `fast_max` (`maxpd` alone: wide's `max` adds a NaN test and a select, and no NaN
//! reaches the solver: the world rejects non-finite input).

use glam::Vec2;

use super::Contact;
use super::constraint::{ConstraintPoint, ContactBody, ContactConstraint, pair_impulses};
use super::shock::might_shock;
use crate::body::Body;
use crate::lanes::{LaneSlot, Members, apply_impulse};
use crate::lanes32::{Bodies32, WIDTH32, Wide32, clamp32};
use crate::levels::Levels;
use crate::step::{BodyState, StepContext};

/// One point of a [`ContactBatch`], lane k from constraint k.
#[derive(Clone, Copy, Debug, Default)]
struct BatchPoint {
    anchor_a: [Wide32; 2],
    anchor_b: [Wide32; 2],
    base_separation: Wide32,
    normal_impulse: Wide32,
    tangent_impulse: Wide32,
    max_normal_impulse: Wide32,
    normal_mass: Wide32,
    tangent_mass: Wide32,
}

/// Up to [`WIDTH32`] contact constraints of `N` points each that share no moving body, in
/// structure-of-arrays form (lane k from constraint k; lanes past `len` hold zeros).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactBatch<const N: usize> {
    /// How many lanes hold a constraint.
    len: usize,
    /// The constraints' slots in the solver's constraint array.
    constraints: [u32; WIDTH32],
    /// Their contacts' indices in the world's contact array.
    contacts: [u32; WIDTH32],
    /// Whether each constraint bounces (has restitution): its impulses go back to the
    /// constraint for the restitution pass, the others' straight to their contacts.
    bounces: [bool; WIDTH32],
    bodies: Bodies32,
    normal: [Wide32; 2],
    friction: Wide32,
    softness: [Wide32; 3],
    /// `[ma, ia, mb, ib]`: inverse masses (1/kg) and inertias (1/(kg m^2)).
    masses: [Wide32; 4],
    /// Two points: `ContactConstraint::pair` (1/kg); idle lanes hold `[1, 1, 0]`.
    pair: [Wide32; 3],
    /// Two points: 1 where `ContactConstraint::block` holds, else 0; idle lanes hold 1.
    block: Wide32,
    points: [BatchPoint; N],
}

/// One entry of the contact solve order.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ContactRow {
    /// A batch of one-point constraints (index into [`ContactRows::ones`]).
    Ones(u32),
    /// A batch of two-point constraints (index into [`ContactRows::twos`]).
    Twos(u32),
    /// A constraint solved alone (index into the constraint array).
    Single(u32),
}

/// What the contact schedule depends on, per constraint in order: its two body slots and its
/// point count.
type ContactKey = [u32; 3];

/// Last step's contact schedule, reused while the constraints' bodies and point counts and the
/// fixed bodies are those it was made for (contacts at rest keep them step after step).
#[derive(Clone, Debug, Default)]
struct ContactPlan {
    keys: Vec<ContactKey>,
    fixed: Vec<bool>,
    /// The solve order (without keys, when not batching: the constraints in sequence).
    order: Vec<ContactRow>,
    /// By constraint: its batch (of `ones` or `twos`, by its point count) and lane.
    lanes: Vec<LaneSlot>,
}

/// The contact constraints of one step in level order, batched where they can be.
///
/// The constraints arrive in order ([`ContactRows::push`]). While each matches last step's
/// plan, it goes straight into its lane, and only the ones the batches do not finish (solved
/// alone, or bouncing: restitution runs on the constraint) are also written to the constraint
/// array: the pyramid's 15 000 constraints are 4.4 MB, and not writing them takes 3.5 % off its
/// step. When a constraint does not match, the plan is made anew, and the constraints kept only
/// in lanes are written out first.
#[derive(Clone, Debug, Default)]
pub(crate) struct ContactRows {
    /// The step's constraints in order, as many as `keys`. An entry of a constraint kept only
    /// in its lane, and the entries past the step's, are from an earlier step and never read.
    constraints: Vec<ContactConstraint>,
    /// Whether the step's constraints are scheduled by level and batched (else solved in
    /// order).
    batching: bool,
    /// Whether every constraint so far matched the plan and went into its lane.
    on_plan: bool,
    ones: Vec<ContactBatch<1>>,
    twos: Vec<ContactBatch<2>>,
    levels: Levels,
    keys: Vec<ContactKey>,
    plan: ContactPlan,
    /// By constraint: whether its batch stored its impulses in its contact
    /// ([`ContactRows::finish`]).
    stored: Vec<bool>,
    /// Whether a constraint of this step joins two dynamic bodies of very different masses
    /// (`shock::might_shock`).
    might_shock: bool,
    /// By constraint: its contact's slot in the world's contact array.
    slots: Vec<u32>,
    /// How many steps reused the plan (for the test that checks the reuse).
    #[cfg(test)]
    pub(crate) reused: usize,
    /// How many constraints were written out from their lanes on leaving a plan (for the test
    /// that checks them).
    #[cfg(test)]
    pub(crate) written_out: usize,
}

impl<const N: usize> ContactBatch<N> {
    /// The batch of constraints `members` (slots, 1 to [`WIDTH32`] of them).
    fn new(constraints: &[ContactConstraint], members: &[u32], fixed: &[bool]) -> ContactBatch<N> {
        let c = |k: usize| &constraints[members[k] as usize];
        let mut bodies = [[0; 2]; WIDTH32];
        for (k, b) in bodies.iter_mut().enumerate().take(members.len()) {
            *b = [c(k).body_a, c(k).body_b];
        }
        let zero = Wide32::ZERO;
        let mut batch = ContactBatch {
            len: members.len(),
            constraints: std::array::from_fn(|k| members.get(k).copied().unwrap_or(u32::MAX)),
            contacts: [0; WIDTH32],
            bounces: [false; WIDTH32],
            bodies: Bodies32::new(&bodies[..members.len()], fixed),
            normal: [zero; 2],
            friction: zero,
            softness: [zero; 3],
            masses: [zero; 4],
            pair: [Wide32::ONE, Wide32::ONE, zero],
            block: Wide32::ONE,
            points: [BatchPoint::default(); N],
        };
        for k in 0..members.len() {
            batch.set_lane(k, c(k));
        }
        batch
    }

    /// Fills lane `k` from constraint `c`, prepared this step: for a new batch, and for a batch
    /// kept from the last step (the bodies stay).
    fn set_lane(&mut self, k: usize, c: &ContactConstraint) {
        let set = |lane: &mut Wide32, v: f32| lane.as_mut_array()[k] = v;
        for (p, q) in self.points.iter_mut().zip(&c.points) {
            set(&mut p.anchor_a[0], q.anchor_a.x);
            set(&mut p.anchor_a[1], q.anchor_a.y);
            set(&mut p.anchor_b[0], q.anchor_b.x);
            set(&mut p.anchor_b[1], q.anchor_b.y);
            set(&mut p.base_separation, q.base_separation);
            set(&mut p.normal_impulse, q.normal_impulse);
            set(&mut p.tangent_impulse, q.tangent_impulse);
            set(&mut p.max_normal_impulse, q.max_normal_impulse);
            set(&mut p.normal_mass, q.normal_mass);
            set(&mut p.tangent_mass, q.tangent_mass);
        }
        set(&mut self.normal[0], c.normal.x);
        set(&mut self.normal[1], c.normal.y);
        set(&mut self.friction, c.friction);
        for (lane, v) in self.softness.iter_mut().zip(c.softness) {
            set(lane, v);
        }
        let masses = [c.inv_mass_a, c.inv_i_a, c.inv_mass_b, c.inv_i_b];
        for (lane, m) in self.masses.iter_mut().zip(masses) {
            set(lane, m);
        }
        for (lane, k) in self.pair.iter_mut().zip(c.pair) {
            set(lane, k);
        }
        set(&mut self.block, if c.block { 1.0 } else { 0.0 });
        self.contacts[k] = c.contact;
        self.bounces[k] = c.restitution != 0.0;
    }

    /// Lane `k`'s constraint as [`ContactBatch::set_lane`] filled it, if it lives only in its
    /// lane (it does not bounce: a constraint that bounces is kept in the constraint array too,
    /// see [`ContactRows::push`]). The lanes hold all of it but the normal velocity at prepare,
    /// which only restitution reads.
    fn lane_only(&self, k: usize) -> Option<ContactConstraint> {
        if self.bounces[k] {
            return None;
        }
        let lane = |v: Wide32| v.to_array()[k];
        let mut points = [ConstraintPoint::default(); 2];
        for (cp, p) in points.iter_mut().zip(&self.points) {
            *cp = ConstraintPoint {
                anchor_a: Vec2::new(lane(p.anchor_a[0]), lane(p.anchor_a[1])),
                anchor_b: Vec2::new(lane(p.anchor_b[0]), lane(p.anchor_b[1])),
                base_separation: lane(p.base_separation),
                normal_impulse: lane(p.normal_impulse),
                tangent_impulse: lane(p.tangent_impulse),
                max_normal_impulse: lane(p.max_normal_impulse),
                normal_mass: lane(p.normal_mass),
                tangent_mass: lane(p.tangent_mass),
                relative_velocity: 0.0,
            };
        }
        let ([body_a, body_b], moves) = self.bodies.lane(k);
        let [inv_mass_a, inv_i_a, inv_mass_b, inv_i_b] = self.masses.map(lane);
        Some(ContactConstraint {
            contact: self.contacts[k],
            body_a,
            body_b,
            normal: Vec2::new(lane(self.normal[0]), lane(self.normal[1])),
            friction: lane(self.friction),
            restitution: 0.0,
            softness: self.softness.map(lane),
            inv_mass_a,
            inv_i_a,
            inv_mass_b,
            inv_i_b,
            count: N,
            points,
            pair: self.pair.map(lane),
            block: lane(self.block) > 0.0,
            moves,
        })
    }

    /// Writes the accumulated impulses of each lane back: into the constraint when it bounces
    /// (restitution reads and changes them), otherwise straight into its contact's manifold for
    /// the next step's warm start (what `ContactConstraint::store` would write), marking the
    /// constraint `stored`.
    fn unpack(
        &self,
        constraints: &mut [ContactConstraint],
        contacts: &mut [Contact],
        stored: &mut [bool],
    ) {
        for k in 0..self.len {
            let slot = self.constraints[k] as usize;
            if self.bounces[k] {
                let c = &mut constraints[slot];
                for (cp, pp) in c.points.iter_mut().zip(&self.points) {
                    cp.normal_impulse = pp.normal_impulse.to_array()[k];
                    cp.tangent_impulse = pp.tangent_impulse.to_array()[k];
                    cp.max_normal_impulse = pp.max_normal_impulse.to_array()[k];
                }
            } else {
                let m = &mut contacts[self.contacts[k] as usize].manifold;
                for (mp, pp) in m.points.iter_mut().zip(&self.points) {
                    mp.normal_impulse = f64::from(pp.normal_impulse.to_array()[k]);
                    mp.tangent_impulse = f64::from(pp.tangent_impulse.to_array()[k]);
                }
                stored[slot] = true;
            }
        }
    }

    /// [`ContactConstraint::warm_start`] in each lane.
    fn warm_start(&self, states: &mut [BodyState]) {
        let mut v = self.bodies.gather32(states).v;
        let masses = self.masses;
        let [nx, ny] = self.normal;
        let (tx, ty) = (ny, -nx);
        for cp in &self.points {
            let px = cp.normal_impulse * nx + cp.tangent_impulse * tx;
            let py = cp.normal_impulse * ny + cp.tangent_impulse * ty;
            apply_impulse(&mut v, masses, cp.anchor_a, cp.anchor_b, [px, py]);
        }
        self.bodies.store32(states, v);
    }

    /// [`ContactConstraint::solve`] in each lane, with bias (`USE_BIAS`) or in the relax pass.
    fn solve<const USE_BIAS: bool>(&mut self, states: &mut [BodyState], ctx: &StepContext) {
        let g = self.bodies.gather32(states);
        let [dpx, dpy] = g.dp;
        let ([qac, qas], [qbc, qbs]) = (g.qa, g.qb);
        let mut v = g.v;
        let masses = self.masses;
        let [nx, ny] = self.normal;
        let (tx, ty) = (ny, -nx);
        let zero = Wide32::ZERO;
        let one = Wide32::ONE;
        let inv_h = Wide32::splat(ctx.inv_h as f32);
        let [bias_rate, soft_mass, soft_impulse] = self.softness;
        let min_bias = Wide32::splat(-(ctx.max_push_speed as f32));
        // A point's normal row at velocities `v`: whether it is speculative, its separation (m)
        // and its normal velocity (m/s).
        let row = |cp: &BatchPoint, v: &[Wide32; 6]| {
            let [rax, ray] = cp.anchor_a;
            let [rbx, rby] = cp.anchor_b;
            // d = dp + (dq_b r_b - dq_a r_a), s = d . n + base
            let dx = dpx + ((qbc * rbx - qbs * rby) - (qac * rax - qas * ray));
            let dy = dpy + ((qbs * rbx + qbc * rby) - (qas * rax + qac * ray));
            let s = (dx * nx + dy * ny) + cp.base_separation;
            let [vax, vay, wa, vbx, vby, wb] = *v;
            let dvx = (vbx + -wb * rby) - (vax + -wa * ray);
            let dvy = (vby + wb * rbx) - (vay + wa * rax);
            (s.simd_gt(zero), s, dvx * nx + dvy * ny)
        };
        let mut new = [zero; 2];
        if let [p1, p2] = &self.points[..] {
            // Both points' rows at the same velocities, then both impulses at once.
            let mut error = [zero; 2];
            let mut scale = [one; 2];
            for (i, cp) in [p1, p2].into_iter().enumerate() {
                let (speculative, s, vn) = row(cp, &v);
                let bias = if USE_BIAS {
                    scale[i] = speculative.select(one, soft_mass);
                    speculative.select(s * inv_h, (bias_rate * s).fast_max(min_bias))
                } else {
                    speculative.select(s * inv_h, zero)
                };
                error[i] = vn + bias;
            }
            new = pair_impulses(
                error,
                scale,
                [p1.normal_impulse, p2.normal_impulse],
                [p1.normal_mass, p2.normal_mass],
                self.pair,
                self.block.simd_gt(zero),
            );
        }
        for (i, cp) in self.points.iter_mut().enumerate() {
            let new = if N == 2 {
                new[i]
            } else {
                let (speculative, s, vn) = row(cp, &v);
                let impulse = if USE_BIAS {
                    let soft_bias = (bias_rate * s).fast_max(min_bias);
                    let bias = speculative.select(s * inv_h, soft_bias);
                    let mass_scale = speculative.select(one, soft_mass);
                    let impulse_scale = speculative.select(zero, soft_impulse);
                    -cp.normal_mass * mass_scale * (vn + bias) - impulse_scale * cp.normal_impulse
                } else {
                    // Mass scale 1 and impulse scale 0 either way: the scalar
                    // `-m * 1 * (vn + bias) - 0 * impulse` is exactly `-m * (vn + bias)` (the
                    // accumulated impulse is finite and not negative).
                    let bias = speculative.select(s * inv_h, zero);
                    -cp.normal_mass * (vn + bias)
                };
                (cp.normal_impulse + impulse).fast_max(zero)
            };
            let impulse = new - cp.normal_impulse;
            cp.normal_impulse = new;
            cp.max_normal_impulse = cp.max_normal_impulse.fast_max(impulse);
            let p = [impulse * nx, impulse * ny];
            self.bodies.where_nonzero(impulse, &mut v, |v| {
                apply_impulse(v, masses, cp.anchor_a, cp.anchor_b, p);
            });
        }
        for cp in &mut self.points {
            let [rax, ray] = cp.anchor_a;
            let [rbx, rby] = cp.anchor_b;
            let [vax, vay, wa, vbx, vby, wb] = v;
            let dvx = (vbx + -wb * rby) - (vax + -wa * ray);
            let dvy = (vby + wb * rbx) - (vay + wa * rax);
            let vt = dvx * tx + dvy * ty;
            let impulse = -cp.tangent_mass * vt;
            let max = self.friction * cp.normal_impulse;
            let new = clamp32(cp.tangent_impulse + impulse, -max, max);
            let impulse = new - cp.tangent_impulse;
            cp.tangent_impulse = new;
            let p = [impulse * tx, impulse * ty];
            apply_impulse(&mut v, masses, cp.anchor_a, cp.anchor_b, p);
        }
        self.bodies.store32(states, v);
    }
}

impl ContactRows {
    /// Starts a step's constraints: batched (by level) when `batching`, else in order.
    pub(crate) fn begin(&mut self, batching: bool) {
        self.keys.clear();
        self.slots.clear();
        self.might_shock = false;
        self.batching = batching;
        self.on_plan = batching && !self.plan.keys.is_empty();
    }

    /// Prepares the constraint of contact slot `index`, touching, between `bodies` for a step
    /// with `ctx` and adds it (see [`push`](ContactRows::push)): how the collide stage hands
    /// each contact over, while it is at hand (nothing the solve does before the constraints
    /// changes what they read).
    #[inline]
    pub(crate) fn prepare(&mut self, index: u32, c: &Contact, bodies: &[Body], ctx: &StepContext) {
        let a = ContactBody::of(&bodies[c.body_a as usize]);
        let b = ContactBody::of(&bodies[c.body_b as usize]);
        self.push(ContactConstraint::prepare(index, c, &a, &b, ctx));
    }

    /// Adds the next constraint, just prepared: into its lane of last step's plan while the
    /// constraints match it (its bodies and point count), and into the constraint array if it
    /// is solved alone, bounces or does not match.
    pub(crate) fn push(&mut self, c: ContactConstraint) {
        let n = self.keys.len();
        let key = [c.body_a, c.body_b, c.count as u32];
        self.keys.push(key);
        self.slots.push(c.contact);
        self.might_shock |= might_shock(c.inv_mass_a, c.inv_mass_b);
        if self.on_plan && self.plan.keys.get(n) == Some(&key) {
            if let Some((p, k)) = self.plan.lanes[n].get() {
                if c.count == 1 {
                    self.ones[p].set_lane(k, &c);
                } else {
                    self.twos[p].set_lane(k, &c);
                }
                if c.restitution == 0.0 {
                    return;
                }
            }
        } else {
            self.leave_plan(n);
        }
        // The plan's constraints are all within the array (it was made from them), and off
        // the plan every earlier one has been written: `n` is at most the length.
        if let Some(slot) = self.constraints.get_mut(n) {
            *slot = c;
        } else {
            self.constraints.push(c);
        }
    }

    /// Writes the first `n` constraints that went only into lanes out to the constraint array,
    /// and follows the plan no further.
    fn leave_plan(&mut self, n: usize) {
        if !self.on_plan {
            return;
        }
        self.on_plan = false;
        for (i, slot) in self.plan.lanes[..n].iter().enumerate() {
            let Some((p, k)) = slot.get() else {
                continue;
            };
            let lane_only = if self.keys[i][2] == 1 {
                self.ones[p].lane_only(k)
            } else {
                self.twos[p].lane_only(k)
            };
            if let Some(c) = lane_only {
                #[cfg(test)]
                {
                    self.written_out += 1;
                }
                self.constraints[i] = c;
            }
        }
    }

    /// Orders the step's constraints by level and batches those of equal point count within
    /// each level (when batching; otherwise keeps them in sequence); `fixed` as for
    /// [`Levels::sort`]. The order and the batches are made anew only when the constraints'
    /// keys or the fixed bodies changed since the last step; otherwise [`ContactRows::push`]
    /// has refilled the batches.
    pub(crate) fn schedule(&mut self, fixed: &[bool]) {
        let count = self.keys.len();
        if self.on_plan && count == self.plan.keys.len() && fixed == self.plan.fixed.as_slice() {
            #[cfg(test)]
            {
                self.reused += 1;
            }
            return;
        }
        self.leave_plan(count);
        if self.batching && count >= 2 {
            self.make(fixed);
        } else {
            // In sequence (fewer than two constraints: the order as it is), and no plan to
            // keep: no keys.
            self.ones.clear();
            self.twos.clear();
            self.plan.keys.clear();
            self.plan.order.clear();
            self.plan
                .order
                .extend((0..count as u32).map(ContactRow::Single));
        }
    }

    /// Sorts by level, batches and packs: a new plan, for this step's keys and `fixed`.
    fn make(&mut self, fixed: &[bool]) {
        let ContactRows {
            constraints,
            ones,
            twos,
            levels,
            keys,
            plan,
            ..
        } = self;
        let constraints = &constraints[..keys.len()];
        plan.keys.clone_from(keys);
        plan.fixed.clear();
        plan.fixed.extend_from_slice(fixed);
        ones.clear();
        twos.clear();
        plan.order.clear();
        plan.lanes.clear();
        plan.lanes.resize(constraints.len(), LaneSlot::NONE);
        levels.sort(constraints.iter().map(|c| [c.body_a, c.body_b]), fixed);
        // Batches one-point or two-point constraints `members` of one level.
        let mut batch = |two_points: bool, members: &[u32]| {
            if let [i] = members {
                plan.order.push(ContactRow::Single(*i));
                return;
            }
            let p = if two_points {
                plan.order.push(ContactRow::Twos(twos.len() as u32));
                twos.push(ContactBatch::new(constraints, members, fixed));
                twos.len() - 1
            } else {
                plan.order.push(ContactRow::Ones(ones.len() as u32));
                ones.push(ContactBatch::new(constraints, members, fixed));
                ones.len() - 1
            };
            for (k, &i) in members.iter().enumerate() {
                plan.lanes[i as usize] = LaneSlot::new(p, k);
            }
        };
        for members in levels.each() {
            // The constraints waiting for a full batch, by point count.
            let mut waiting = [Members::<WIDTH32>::default(); 2];
            for &i in members {
                let n = constraints[i as usize].count - 1;
                if let Some(full) = waiting[n].add(i) {
                    batch(n == 1, full.slots());
                }
            }
            // The level's last, short batches (a constraint alone is solved alone).
            for (n, rest) in waiting.iter().enumerate() {
                if !rest.slots().is_empty() {
                    batch(n == 1, rest.slots());
                }
            }
        }
    }

    /// Whether a constraint of this step joins dynamic bodies whose masses differ by
    /// `shock::MASS_RATIO` or more.
    pub(crate) fn might_shock(&self) -> bool {
        self.might_shock
    }

    /// This step's constraints' keys: `[body_a, body_b, point count]`.
    pub(crate) fn keys(&self) -> &[ContactKey] {
        &self.keys
    }

    /// This step's constraints' contact slots, in order.
    pub(crate) fn slots(&self) -> &[u32] {
        &self.slots
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        for row in &self.plan.order {
            match *row {
                ContactRow::Ones(p) => self.ones[p as usize].warm_start(states),
                ContactRow::Twos(p) => self.twos[p as usize].warm_start(states),
                ContactRow::Single(i) => self.constraints[i as usize].warm_start(states),
            }
        }
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        if use_bias {
            self.solve_rows::<true>(states, ctx);
        } else {
            self.solve_rows::<false>(states, ctx);
        }
    }

    fn solve_rows<const USE_BIAS: bool>(&mut self, states: &mut [BodyState], ctx: &StepContext) {
        for row in &self.plan.order {
            match *row {
                ContactRow::Ones(p) => self.ones[p as usize].solve::<USE_BIAS>(states, ctx),
                ContactRow::Twos(p) => self.twos[p as usize].solve::<USE_BIAS>(states, ctx),
                ContactRow::Single(i) => {
                    self.constraints[i as usize].solve(states, ctx, USE_BIAS);
                }
            }
        }
    }

    /// How many lanes of this step's batches hold a constraint that bounces, and how many one
    /// that does not.
    #[cfg(test)]
    pub(crate) fn bouncing_lanes(&self) -> (usize, usize) {
        let bounces = self.ones.iter().flat_map(|p| p.bounces[..p.len].to_vec());
        let all: Vec<bool> = bounces
            .chain(self.twos.iter().flat_map(|p| p.bounces[..p.len].to_vec()))
            .collect();
        let n = all.iter().filter(|&&b| b).count();
        (n, all.len() - n)
    }

    /// How many batches of one-point and of two-point constraints this step's schedule formed.
    #[cfg(test)]
    pub(crate) fn batch_counts(&self) -> (usize, usize) {
        (self.ones.len(), self.twos.len())
    }

    /// After the sub-steps: writes the batches' impulses back, into the constraints that
    /// bounce and into the contacts of the others, whose constraints need nothing more this
    /// step; then, in constraint order, restitution and storing the impulses for the constraints
    /// not stored yet (each constraint's impulses are final after its own restitution).
    /// (Unpacking every batch into its constraint, then storing every constraint, wrote and read
    /// the pyramid's 4.3 MB of constraints once more.)
    pub(crate) fn finish(
        &mut self,
        states: &mut [BodyState],
        ctx: &StepContext,
        contacts: &mut [Contact],
    ) {
        self.stored.clear();
        self.stored.resize(self.keys.len(), false);
        for p in &self.ones {
            p.unpack(&mut self.constraints, contacts, &mut self.stored);
        }
        for p in &self.twos {
            p.unpack(&mut self.constraints, contacts, &mut self.stored);
        }
        let constraints = &mut self.constraints[..self.keys.len()];
        for (c, _) in constraints
            .iter_mut()
            .zip(&self.stored)
            .filter(|(_, s)| !**s)
        {
            c.apply_restitution(states, ctx);
            c.store(contacts);
        }
    }
}
