//! A joint's record in the world, whatever its kind, and the dispatch into each kind's prepare,
//! warm start and solve for the joints solved one at a time.

use super::drag::DragJoint;
use super::revolute::{BodyFrame, RevoluteJoint};
use crate::body::Body;
use crate::step::{BodyState, StepContext, state_pair};

/// The kinds of joint, with their settings and step numbers.
#[derive(Clone, Debug)]
pub(crate) enum JointKind {
    Revolute(RevoluteJoint),
    Drag(DragJoint),
}

/// A joint's bookkeeping. `repr(C)`: the header, then the joint's settings in the order a step
/// reads them (see [`RevoluteJoint`]). Not aligned to a cache line: padded so, the joint grid's
/// step takes 5 % longer.
#[derive(Clone, Debug)]
#[repr(C)]
pub(crate) struct JointRecord {
    pub alive: bool,
    pub collide_connected: bool,
    pub generation: u32,
    /// Body A's slot; `NO_BODY` for a drag joint.
    pub body_a: u32,
    pub body_b: u32,
    pub kind: JointKind,
}

pub(crate) const NO_BODY: u32 = u32::MAX;

impl JointRecord {
    /// Prepares a joint solved from its record for a step with `ctx`, between `bodies` (its
    /// numbers for the step kept in the record).
    pub(crate) fn prepare_alone(&mut self, bodies: &[Body], ctx: &StepContext) {
        let frame = |i: u32| BodyFrame::of(&bodies[i as usize]);
        match &mut self.kind {
            JointKind::Revolute(r) if self.body_a != NO_BODY => {
                r.begin_step(ctx);
                let p = r.prepared(&frame(self.body_a), &frame(self.body_b), ctx);
                r.keep(p);
            }
            JointKind::Drag(d) => d.prepare(&frame(self.body_b), ctx),
            // (Every revolute joint has its body A: creation checks both bodies.)
            JointKind::Revolute(_) => {}
        }
    }

    #[inline(always)]
    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        match &self.kind {
            JointKind::Revolute(j) => {
                let (sa, sb) = state_pair(states, self.body_a, self.body_b);
                j.warm_start(sa, sb);
            }
            JointKind::Drag(j) => j.warm_start(&mut states[self.body_b as usize]),
        }
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        match &mut self.kind {
            JointKind::Revolute(j) => {
                let (sa, sb) = state_pair(states, self.body_a, self.body_b);
                j.solve(sa, sb, ctx, use_bias);
            }
            JointKind::Drag(j) => j.solve(&mut states[self.body_b as usize], ctx),
        }
    }
}

/// Whether two bodies are joined by a joint that keeps their shapes from colliding.
pub(crate) fn joined_without_collision(
    bodies: &[Body],
    joints: &[JointRecord],
    a: u32,
    b: u32,
) -> bool {
    let (ba, bb) = (&bodies[a as usize], &bodies[b as usize]);
    let (small, other) = if ba.joints.len() <= bb.joints.len() {
        (ba, b)
    } else {
        (bb, a)
    };
    small.joints.iter().any(|&j| {
        let rec = &joints[j as usize];
        !rec.collide_connected && (rec.body_a == other || rec.body_b == other)
    })
}
