//! SIMD lanes of f32 for the contact rows (`contact::rows`): twice the lanes of `lanes::Wide`
//! in one register, [`WIDTH32`] (`wide::f32x8`, eight, where the target has AVX; `f32x4` on
//! x86-64's SSE2 baseline). The body states stay f64; a batch gathers the numbers its rows read
//! (velocities, and the displacements and rotations since the step began: small, relative
//! quantities) as f32 and writes the velocities back as f64.
//!
//! A contact row's arithmetic is f32 in a constraint solved alone as well
//! (`contact::constraint`), so that, as with the f64 lanes, a batch's results are its
//! constraints' solved one after the other, bit for bit.

use glam::DVec2;

use crate::lanes::BatchBodies;
use crate::step::BodyState;

/// The lanes: [`WIDTH32`] f32 in one register.
#[cfg(target_feature = "avx")]
pub(crate) type Wide32 = wide::f32x8;
/// The lanes: [`WIDTH32`] f32 in one register.
#[cfg(not(target_feature = "avx"))]
pub(crate) type Wide32 = wide::f32x4;

/// How many contact constraints a batch holds: the lanes of [`Wide32`].
pub(crate) const WIDTH32: usize = size_of::<Wide32>() / size_of::<f32>();

// A `LaneSlot` numbers lanes up to `MAX_WIDTH`.
const _: () = assert!(WIDTH32 <= crate::lanes::MAX_WIDTH);

/// A batch's bodies: [`WIDTH32`] lanes.
pub(crate) type Bodies32 = BatchBodies<WIDTH32>;

/// The numbers of a body state a contact row reads, as f32: `[v.x, v.y, w, dp.x, dp.y, dq.c,
/// dq.s]`, and `da` (eight, the two halves of the record: one row of a transpose).
#[inline(always)]
pub(crate) fn state_f32(s: &BodyState) -> [f32; 8] {
    let [a, b, c, d] = [s.v.x, s.v.y, s.w, s.dp.x].map(|x| x as f32);
    let [e, f, g, h] = [s.dp.y, s.dq.c, s.dq.s, s.da].map(|x| x as f32);
    [a, b, c, d, e, f, g, h]
}

/// Writes a row's velocity `(v, w)` (m/s, rad/s) back into a body state.
#[inline(always)]
pub(crate) fn set_velocity(s: &mut BodyState, vx: f32, vy: f32, w: f32) {
    s.v = DVec2::new(f64::from(vx), f64::from(vy));
    s.w = f64::from(w);
}

/// A batch's constraints' body states as f32 lanes: velocities, and the displacements and
/// rotations since the step began.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gathered32 {
    /// `[va.x, va.y, wa, vb.x, vb.y, wb]` (m/s, rad/s).
    pub v: [Wide32; 6],
    /// `dp_b - dp_a` (m).
    pub dp: [Wide32; 2],
    /// `(c, s)` of the A bodies' rotations since the step began.
    pub qa: [Wide32; 2],
    /// `(c, s)` of the B bodies' rotations since the step began.
    pub qb: [Wide32; 2],
}

/// [`state_f32`] of the bodies in `slots`, one lane each, column by column.
#[cfg(target_feature = "avx")]
#[inline(always)]
fn columns(states: &[BodyState], slots: &[u32; WIDTH32]) -> [Wide32; 8] {
    // (Written out: `array::map` here was not inlined.)
    let row = |k: usize| Wide32::from(state_f32(&states[slots[k] as usize]));
    Wide32::transpose([
        row(0),
        row(1),
        row(2),
        row(3),
        row(4),
        row(5),
        row(6),
        row(7),
    ])
}

/// [`state_f32`] of the bodies in `slots`, one lane each, column by column.
#[cfg(not(target_feature = "avx"))]
#[inline(always)]
fn columns(states: &[BodyState], slots: &[u32; WIDTH32]) -> [Wide32; 8] {
    let row = |k: usize| state_f32(&states[slots[k] as usize]);
    let rows = [row(0), row(1), row(2), row(3)];
    std::array::from_fn(|i| Wide32::from(std::array::from_fn(|k| rows[k][i])))
}

/// Three columns of lanes as each lane's three numbers: [`columns`] undone, for the
/// velocities.
#[cfg(target_feature = "avx")]
#[inline(always)]
fn rows([vx, vy, w]: [Wide32; 3]) -> [[f32; 3]; WIDTH32] {
    let z = Wide32::ZERO;
    Wide32::transpose([vx, vy, w, z, z, z, z, z]).map(|r| {
        let [x, y, w, ..] = r.to_array();
        [x, y, w]
    })
}

/// Three columns of lanes as each lane's three numbers: [`columns`] undone, for the
/// velocities.
#[cfg(not(target_feature = "avx"))]
#[inline(always)]
fn rows(columns: [Wide32; 3]) -> [[f32; 3]; WIDTH32] {
    let [vx, vy, w] = columns.map(Wide32::to_array);
    std::array::from_fn(|k| [vx[k], vy[k], w[k]])
}

impl BatchBodies<WIDTH32> {
    /// The lanes' bodies' states, gathered.
    #[inline(always)]
    pub(crate) fn gather32(&self, states: &[BodyState]) -> Gathered32 {
        let [vax, vay, wa, dpxa, dpya, qac, qas, _] = columns(states, &self.a);
        let [vbx, vby, wb, dpxb, dpyb, qbc, qbs, _] = columns(states, &self.b);
        Gathered32 {
            v: [vax, vay, wa, vbx, vby, wb],
            dp: [dpxb - dpxa, dpyb - dpya],
            qa: [qac, qas],
            qb: [qbc, qbs],
        }
    }

    /// Writes the velocities `[va.x, va.y, wa, vb.x, vb.y, wb]` of the moving bodies back. A
    /// fixed body's velocity is zero and the rows leave it so (its inverse mass is zero); not
    /// writing it keeps every constraint on the ground from waiting for the previous one's
    /// store.
    #[inline(always)]
    pub(crate) fn store32(&self, states: &mut [BodyState], v: [Wide32; 6]) {
        for (side, slots) in [self.a, self.b].iter().enumerate() {
            let rows = rows([v[3 * side], v[3 * side + 1], v[3 * side + 2]]);
            for (k, &slot) in slots.iter().enumerate() {
                // (No two lanes share a moving body: the order of the writes does not matter.)
                if self.all_move || self.moves[side][k] {
                    let [vx, vy, w] = rows[k];
                    set_velocity(&mut states[slot as usize], vx, vy, w);
                }
            }
        }
    }
}

/// `f32::clamp` in each lane (as `lanes::clamp`).
#[inline(always)]
pub(crate) fn clamp32(x: Wide32, min: Wide32, max: Wide32) -> Wide32 {
    max.fast_min(min.fast_max(x))
}

crate::lanes::real_scalar!(f32);
crate::lanes::real_lanes!(Wide32, WIDTH32);
