//! SIMD lanes of f64 for the batched rows of `contact_batches.rs` and `joint/revolute.rs`:
//! gathering the body states of up to [`WIDTH`] constraints into lanes and scattering the
//! velocities back; where a kept schedule put a row. Lane k always belongs to constraint k (its
//! numbers are filled by each batch type's `set_lane`).
//!
//! The width is the compile target's: four lanes (`wide::f64x4`, one AVX register) where the
//! target has AVX, two (`wide::f64x2`, x86-64's SSE2 baseline) where it does not. Results do
//! not depend on it: a batch's constraints share no moving body, and each lane does the scalar
//! row's arithmetic operation for operation.

use crate::solver::BodyState;

/// The lanes: [`WIDTH`] f64 in one register.
#[cfg(target_feature = "avx")]
pub(crate) type Wide = wide::f64x4;
/// The lanes: [`WIDTH`] f64 in one register.
#[cfg(not(target_feature = "avx"))]
pub(crate) type Wide = wide::f64x2;

/// How many constraints a batch holds: the lanes of [`Wide`].
pub(crate) const WIDTH: usize = size_of::<Wide>() / size_of::<f64>();

/// One bit per lane (lane k: bit k), as `to_bitmask` gives them.
const ALL_LANES: u32 = (1 << WIDTH) - 1;

/// Where a kept schedule put a row: lane `k` of batch `p`, or nowhere (solved alone). The joint
/// and contact plans keep one per row so that each row can refill its own lane as it is
/// prepared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LaneSlot(u32);

impl LaneSlot {
    /// Not in a batch.
    pub(crate) const NONE: LaneSlot = LaneSlot(u32::MAX);

    /// Lane `k` (below [`WIDTH`]) of batch `p`.
    pub(crate) fn new(p: usize, k: usize) -> LaneSlot {
        LaneSlot((WIDTH * p + k) as u32)
    }

    /// `(p, k)`, if in a batch.
    pub(crate) fn get(self) -> Option<(usize, usize)> {
        (self != LaneSlot::NONE).then_some(((self.0 as usize / WIDTH), (self.0 as usize % WIDTH)))
    }
}

/// The lanes `[f(0), f(1), ...]`.
#[inline(always)]
pub(crate) fn lanes(f: impl Fn(usize) -> f64) -> Wide {
    Wide::new(std::array::from_fn(f))
}

/// A batch's constraints' body states, gathered: velocities, and the displacements, rotations
/// and angles since the step began.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gathered {
    /// Velocities of the A bodies (m/s).
    pub va: [Wide; 2],
    /// Angular velocities of the A bodies (rad/s).
    pub wa: Wide,
    /// Velocities of the B bodies (m/s).
    pub vb: [Wide; 2],
    /// Angular velocities of the B bodies (rad/s).
    pub wb: Wide,
    /// `dp_b - dp_a` (m).
    pub dp: [Wide; 2],
    /// `(c, s)` of the A bodies' rotations since the step began.
    pub qa: [Wide; 2],
    /// `(c, s)` of the B bodies' rotations since the step began.
    pub qb: [Wide; 2],
    /// `da_b - da_a` (rad).
    pub dda: Wide,
}

/// The body slots of a batch of constraints: A and B of each lane. Lanes past the batch's
/// constraints (a level's last, short batch) repeat lane 0's bodies and write nothing back.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BatchBodies {
    /// Body A's slot of each lane.
    pub a: [u32; WIDTH],
    /// Body B's slot of each lane.
    pub b: [u32; WIDTH],
    /// Whether each lane's A and B move (are not fixed): only those are written back.
    moves: [[bool; WIDTH]; 2],
    /// The lanes without a constraint, one bit each (lane k: bit k).
    idle: u32,
}

impl BatchBodies {
    /// Lane k joins bodies `bodies[k]` (slots, A then B) for each of the `bodies` (1 to
    /// [`WIDTH`]); `fixed` as for `Levels::sort`.
    pub(crate) fn new(bodies: &[[u32; 2]], fixed: &[bool]) -> BatchBodies {
        debug_assert!((1..=WIDTH).contains(&bodies.len()));
        let slot = |k: usize, i: usize| bodies.get(k).unwrap_or(&bodies[0])[i];
        let moves = |k: usize, i: usize| k < bodies.len() && !fixed[slot(k, i) as usize];
        BatchBodies {
            a: std::array::from_fn(|k| slot(k, 0)),
            b: std::array::from_fn(|k| slot(k, 1)),
            moves: [
                std::array::from_fn(|k| moves(k, 0)),
                std::array::from_fn(|k| moves(k, 1)),
            ],
            idle: ALL_LANES & !((1 << bodies.len()) - 1),
        }
    }

    /// Runs `apply` (a row's velocity update) on `v` in the lanes where the row's `impulse` is
    /// not zero, leaving the other lanes' velocities as they are, as the scalar rows'
    /// `if impulse != 0.0` does. No lane (of those with a constraint) non-zero (a joint limit
    /// away from its stop, a speculative point that stays apart) is a branch the processor
    /// predicts and runs past; all non-zero applies directly; a mix applies to a copy and
    /// selects. (Friction rows apply always: skipping their zero impulses too gained 1 % on one
    /// ragdoll and cost the pyramid 4 %.) An idle lane's impulse is zero, and it is never
    /// stored, so what `apply` does to it does not matter.
    #[inline(always)]
    pub(crate) fn where_nonzero<const N: usize>(
        &self,
        impulse: Wide,
        v: &mut [Wide; N],
        apply: impl FnOnce(&mut [Wide; N]),
    ) {
        let acts = impulse.simd_ne(Wide::ZERO);
        match acts.to_bitmask() | self.idle {
            ALL_LANES => apply(v),
            bits if bits == self.idle => {}
            _ => {
                let mut moved = *v;
                apply(&mut moved);
                for (v, moved) in v.iter_mut().zip(moved) {
                    *v = acts.select(moved, *v);
                }
            }
        }
    }

    /// The lanes' bodies' states, A then B.
    #[inline(always)]
    pub(crate) fn states<'a>(
        &self,
        states: &'a [BodyState],
    ) -> ([&'a BodyState; WIDTH], [&'a BodyState; WIDTH]) {
        (
            self.a.map(|i| &states[i as usize]),
            self.b.map(|i| &states[i as usize]),
        )
    }

    #[inline(always)]
    pub(crate) fn gather(&self, states: &[BodyState]) -> Gathered {
        let (sa, sb) = self.states(states);
        Gathered {
            va: [lanes(|k| sa[k].v.x), lanes(|k| sa[k].v.y)],
            wa: lanes(|k| sa[k].w),
            vb: [lanes(|k| sb[k].v.x), lanes(|k| sb[k].v.y)],
            wb: lanes(|k| sb[k].w),
            dp: [
                lanes(|k| sb[k].dp.x) - lanes(|k| sa[k].dp.x),
                lanes(|k| sb[k].dp.y) - lanes(|k| sa[k].dp.y),
            ],
            qa: [lanes(|k| sa[k].dq.c), lanes(|k| sa[k].dq.s)],
            qb: [lanes(|k| sb[k].dq.c), lanes(|k| sb[k].dq.s)],
            dda: lanes(|k| sb[k].da) - lanes(|k| sa[k].da),
        }
    }

    /// Writes the velocities `[va.x, va.y, wa, vb.x, vb.y, wb]` of the moving bodies back, lane
    /// by lane. A fixed body's velocity is zero and the rows leave it so (its inverse mass is
    /// zero); not writing it keeps every constraint on the ground from waiting for the
    /// previous one's store.
    #[inline(always)]
    pub(crate) fn store(&self, states: &mut [BodyState], v: [Wide; 6]) {
        let v = v.map(Wide::to_array);
        for k in 0..WIDTH {
            if self.moves[0][k] {
                let a = &mut states[self.a[k] as usize];
                (a.v.x, a.v.y, a.w) = (v[0][k], v[1][k], v[2][k]);
            }
            if self.moves[1][k] {
                let b = &mut states[self.b[k] as usize];
                (b.v.x, b.v.y, b.w) = (v[3][k], v[4][k], v[5][k]);
            }
        }
    }
}

/// `Rot::rotate` in each lane: `(c x - s y, s x + c y)`.
#[inline(always)]
pub(crate) fn rotate([c, s]: [Wide; 2], [x, y]: [Wide; 2]) -> (Wide, Wide) {
    (c * x - s * y, s * x + c * y)
}

/// `f64::clamp` in each lane: below the minimum, then above the maximum (`maxpd(min, x)` is
/// `min > x ? min : x`, and `minpd(max, x)` is `max < x ? max : x`, the scalar tests exactly).
#[inline(always)]
pub(crate) fn clamp(x: Wide, min: Wide, max: Wide) -> Wide {
    max.fast_min(min.fast_max(x))
}

/// Applies the impulse `p` (N s, world axes) at anchors `ra` and `rb` (m) to the velocities
/// `v = [va.x, va.y, wa, vb.x, vb.y, wb]`, with inverse masses and inertias
/// `[ma, ia, mb, ib]`: A gets `-p`, B gets `+p` (the scalar rows' `va -= ma * p`,
/// `wa -= ia * cross(ra, p)`, ...).
#[inline(always)]
pub(crate) fn apply_impulse(
    v: &mut [Wide; 6],
    [ma, ia, mb, ib]: [Wide; 4],
    [rax, ray]: [Wide; 2],
    [rbx, rby]: [Wide; 2],
    [px, py]: [Wide; 2],
) {
    v[0] -= ma * px;
    v[1] -= ma * py;
    v[2] -= ia * (rax * py - ray * px);
    v[3] += mb * px;
    v[4] += mb * py;
    v[5] += ib * (rbx * py - rby * px);
}
