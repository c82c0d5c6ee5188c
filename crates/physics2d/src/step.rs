//! The numbers every constraint of a step reads and writes: the compact body states the
//! sub-steps iterate over and the step's shared constants. The solver builds them; the joints'
//! and contacts' rows use them.

use glam::DVec2;

use crate::math::Rot;
use crate::softness::Softness;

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
    pub(crate) const REST: BodyState = BodyState {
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
