//! SIMD lanes of f64 for the batched rows of `joint::batch`: gathering the body states of up
//! to [`WIDTH`] constraints into lanes and scattering the velocities back. And what every
//! batch shares (the contact rows' f32 lanes of `lanes32` too): a batch's bodies
//! ([`BatchBodies`], of any width), where a kept schedule put a row, the batches being formed,
//! and [`Real`]. Lane k always belongs to constraint k (its numbers are filled by each batch
//! type's `set_lane`).
//!
//! The width is the compile target's: four lanes (`wide::f64x4`, one AVX register) where the
//! target has AVX, two (`wide::f64x2`, x86-64's SSE2 baseline) where it does not. Results do
//! not depend on it: a batch's constraints share no moving body, and each lane does the scalar
//! row's arithmetic operation for operation.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

use crate::body::Body;
use crate::step::BodyState;

/// The lanes: [`WIDTH`] f64 in one register.
#[cfg(target_feature = "avx")]
pub(crate) type Wide = wide::f64x4;
/// The lanes: [`WIDTH`] f64 in one register.
#[cfg(not(target_feature = "avx"))]
pub(crate) type Wide = wide::f64x2;

/// How many constraints a batch holds: the lanes of [`Wide`].
pub(crate) const WIDTH: usize = size_of::<Wide>() / size_of::<f64>();

/// The most lanes a batch of any kind has (the contact rows' f32 lanes with AVX).
pub(crate) const MAX_WIDTH: usize = 8;

/// Where a kept schedule put a row: lane `k` of batch `p`, or nowhere (solved alone). The joint
/// and contact plans keep one per row so that each row can refill its own lane as it is
/// prepared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LaneSlot(u32);

impl LaneSlot {
    /// Not in a batch.
    pub(crate) const NONE: LaneSlot = LaneSlot(u32::MAX);

    /// Lane `k` (below the batch's width, at most [`MAX_WIDTH`]) of batch `p`.
    pub(crate) fn new(p: usize, k: usize) -> LaneSlot {
        debug_assert!(k < MAX_WIDTH);
        LaneSlot((MAX_WIDTH * p + k) as u32)
    }

    /// `(p, k)`, if in a batch.
    pub(crate) fn get(self) -> Option<(usize, usize)> {
        let (p, k) = (self.0 as usize / MAX_WIDTH, self.0 as usize % MAX_WIDTH);
        (self != LaneSlot::NONE).then_some((p, k))
    }
}

/// A batch being formed: up to `W` constraints (their slots) of one level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Members<const W: usize = WIDTH> {
    slots: [u32; W],
    len: usize,
}

impl<const W: usize> Default for Members<W> {
    fn default() -> Self {
        Members {
            slots: [0; W],
            len: 0,
        }
    }
}

impl<const W: usize> Members<W> {
    /// Adds constraint `slot`; once the batch is full, returns it and starts an empty one.
    pub(crate) fn add(&mut self, slot: u32) -> Option<Members<W>> {
        self.slots[self.len] = slot;
        self.len += 1;
        (self.len == W).then(|| std::mem::take(self))
    }

    /// The constraints so far.
    pub(crate) fn slots(&self) -> &[u32] {
        &self.slots[..self.len]
    }
}

/// The lanes `[f(0), f(1), ...]`.
#[cfg(not(target_feature = "avx"))]
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f64) -> Wide {
    Wide::from(std::array::from_fn(f))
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
    /// `dp.x` of the A and of the B bodies (m), to be written back with the velocities.
    pub dpx: [Wide; 2],
    /// `(c, s)` of the A bodies' rotations since the step began.
    pub qa: [Wide; 2],
    /// `(c, s)` of the B bodies' rotations since the step began.
    pub qb: [Wide; 2],
    /// `da_b - da_a` (rad).
    pub dda: Wide,
}

/// The poses of one side's bodies (A or B) of a batch at the start of a step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Poses {
    /// Centres of mass (m).
    pub center: [Wide; 2],
    /// Rotations `(c, s)`.
    pub q: [Wide; 2],
    /// Angles (rad).
    pub angle: Wide,
}

/// The body slots of a batch of `W` constraints: A and B of each lane. Lanes past the batch's
/// constraints (a level's last, short batch) repeat lane 0's bodies and write nothing back.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BatchBodies<const W: usize = WIDTH> {
    /// Body A's slot of each lane.
    pub a: [u32; W],
    /// Body B's slot of each lane.
    pub b: [u32; W],
    /// Whether each lane's A and B move (are not fixed): only those are written back.
    pub(crate) moves: [[bool; W]; 2],
    /// The lanes without a constraint, one bit each (lane k: bit k).
    idle: u32,
    /// Whether every lane has a constraint and both its bodies move (the common case, written
    /// back without a test per body).
    pub(crate) all_move: bool,
}

impl<const W: usize> BatchBodies<W> {
    /// Every lane, one bit each (lane k: bit k), as `to_bitmask` gives them.
    pub(crate) const ALL_LANES: u32 = (1 << W) - 1;

    /// Lane k joins bodies `bodies[k]` (slots, A then B) for each of the `bodies` (1 to
    /// `W`); `fixed` as for `Levels::sort`.
    pub(crate) fn new(bodies: &[[u32; 2]], fixed: &[bool]) -> BatchBodies<W> {
        debug_assert!((1..=W).contains(&bodies.len()));
        let slot = |k: usize, i: usize| bodies.get(k).unwrap_or(&bodies[0])[i];
        let moves = |k: usize, i: usize| k < bodies.len() && !fixed[slot(k, i) as usize];
        let moves = [
            std::array::from_fn(|k| moves(k, 0)),
            std::array::from_fn(|k| moves(k, 1)),
        ];
        BatchBodies {
            a: std::array::from_fn(|k| slot(k, 0)),
            b: std::array::from_fn(|k| slot(k, 1)),
            moves,
            idle: Self::ALL_LANES & !((1 << bodies.len()) - 1),
            all_move: moves.iter().flatten().all(|&m| m),
        }
    }

    /// Lane `k`'s bodies (slots, A then B) and whether each moves.
    pub(crate) fn lane(&self, k: usize) -> ([u32; 2], [bool; 2]) {
        ([self.a[k], self.b[k]], [self.moves[0][k], self.moves[1][k]])
    }

    /// Runs `apply` (a row's velocity update) on `v` in the lanes where the row's `impulse` is
    /// not zero, leaving the other lanes' velocities as they are, as the scalar rows'
    /// `if impulse != 0.0` does. No lane (of those with a constraint) non-zero (a joint limit
    /// away from its stop, a speculative point that stays apart) is a branch the processor
    /// predicts and runs past; all non-zero applies directly; a mix applies to a copy and
    /// selects. (Friction rows apply always: skipping their zero impulses too gained 1 % on one
    /// ragdoll and cost the pyramid 4 %.) An idle lane's impulse is zero, and it is never
    /// stored, so what `apply` does to it does not matter. `T`: the batch's lanes, `W` of them.
    #[inline(always)]
    pub(crate) fn where_nonzero<T: Real, const N: usize>(
        &self,
        impulse: T,
        v: &mut [T; N],
        apply: impl FnOnce(&mut [T; N]),
    ) {
        let acts = impulse.non_zero();
        match T::bits(acts) | self.idle {
            bits if bits == Self::ALL_LANES => apply(v),
            bits if bits == self.idle => {}
            _ => {
                let mut moved = *v;
                apply(&mut moved);
                for (v, moved) in v.iter_mut().zip(moved) {
                    *v = T::pick(acts, moved, *v);
                }
            }
        }
    }
}

impl BatchBodies {
    /// The lanes' bodies' states, A then B.
    #[inline(always)]
    fn states<'a>(
        &self,
        states: &'a [BodyState],
    ) -> ([&'a BodyState; WIDTH], [&'a BodyState; WIDTH]) {
        (
            self.a.map(|i| &states[i as usize]),
            self.b.map(|i| &states[i as usize]),
        )
    }

    /// The poses of the lanes' bodies at the start of the step, A then B (rotation and centre
    /// are one half of a body record's first line).
    #[inline(always)]
    pub(crate) fn poses(&self, bodies: &[Body]) -> [Poses; 2] {
        [self.a, self.b].map(|slots| {
            let side = slots.map(|i| &bodies[i as usize]);
            let [qc, qs, cx, cy] =
                columns(side.map(|b| [b.rot.c, b.rot.s, b.center.x, b.center.y]));
            Poses {
                center: [cx, cy],
                q: [qc, qs],
                angle: Wide::from(side.map(|b| b.angle)),
            }
        })
    }

    /// The lanes' bodies' states, gathered.
    #[inline(always)]
    pub(crate) fn gather(&self, states: &[BodyState]) -> Gathered {
        let (sa, sb) = self.states(states);
        let ([vax, vay, wa, dpxa], [dpya, qac, qas, daa]) = (front(sa), back(sa));
        let ([vbx, vby, wb, dpxb], [dpyb, qbc, qbs, dab]) = (front(sb), back(sb));
        Gathered {
            va: [vax, vay],
            wa,
            vb: [vbx, vby],
            wb,
            dp: [dpxb - dpxa, dpyb - dpya],
            dpx: [dpxa, dpxb],
            qa: [qac, qas],
            qb: [qbc, qbs],
            dda: dab - daa,
        }
    }

    /// Writes the velocities `[va.x, va.y, wa, vb.x, vb.y, wb]` of the moving bodies back, lane
    /// by lane, with their displacements' x as gathered (`dpx`, A's and B's: see [`front`]). A
    /// fixed body's velocity is zero and the rows leave it so (its inverse mass is zero); not
    /// writing it keeps every constraint on the ground from waiting for the previous one's
    /// store.
    #[inline(always)]
    pub(crate) fn store(&self, states: &mut [BodyState], v: [Wide; 6], dpx: [Wide; 2]) {
        let [vax, vay, wa, vbx, vby, wb] = v;
        let rows = [rows([vax, vay, wa, dpx[0]]), rows([vbx, vby, wb, dpx[1]])];
        if self.all_move {
            // (No two lanes share a moving body: the order of the writes does not matter.)
            for (side, slots) in [self.a, self.b].iter().enumerate() {
                for (&slot, [vx, vy, w, dpx]) in slots.iter().zip(rows[side]) {
                    let s = &mut states[slot as usize];
                    (s.v.x, s.v.y, s.w, s.dp.x) = (vx, vy, w, dpx);
                }
            }
            return;
        }
        for (side, slots) in [self.a, self.b].iter().enumerate() {
            for (k, &slot) in slots.iter().enumerate() {
                if self.moves[side][k] {
                    let s = &mut states[slot as usize];
                    let [vx, vy, w, dpx] = rows[side][k];
                    (s.v.x, s.v.y, s.w, s.dp.x) = (vx, vy, w, dpx);
                }
            }
        }
    }
}

/// The front halves of the states, column by column: `[v.x, v.y, w, dp.x]`, lane k from
/// `states[k]`. With four lanes the columns are a transpose of the halves (`BodyState` is
/// laid out in them); a store writes the front half's four numbers back ([`rows`]). (The
/// compiler still loads and stores them one by one; this measured 4 % faster on the pyramid
/// than gathering each number across the lanes, with 2 % more instructions.)
#[inline(always)]
fn front(states: [&BodyState; WIDTH]) -> [Wide; 4] {
    columns(states.map(|s| [s.v.x, s.v.y, s.w, s.dp.x]))
}

/// The back halves of the states, column by column: `[dp.y, dq.c, dq.s, da]`.
#[inline(always)]
fn back(states: [&BodyState; WIDTH]) -> [Wide; 4] {
    columns(states.map(|s| [s.dp.y, s.dq.c, s.dq.s, s.da]))
}

/// Four numbers of each lane's state, as four lanes each.
#[cfg(target_feature = "avx")]
#[inline(always)]
fn columns(rows: [[f64; 4]; WIDTH]) -> [Wide; 4] {
    Wide::transpose(rows.map(Wide::from))
}

/// Four numbers of each lane's state, as four lanes each.
#[cfg(not(target_feature = "avx"))]
#[inline(always)]
fn columns(rows: [[f64; 4]; WIDTH]) -> [Wide; 4] {
    std::array::from_fn(|i| lanes(|k| rows[k][i]))
}

/// Four columns of lanes as each lane's four numbers: [`columns`] undone.
#[cfg(target_feature = "avx")]
#[inline(always)]
fn rows(columns: [Wide; 4]) -> [[f64; 4]; WIDTH] {
    Wide::transpose(columns).map(Wide::to_array)
}

/// Four columns of lanes as each lane's four numbers: [`columns`] undone.
#[cfg(not(target_feature = "avx"))]
#[inline(always)]
fn rows(columns: [Wide; 4]) -> [[f64; 4]; WIDTH] {
    let columns = columns.map(Wide::to_array);
    std::array::from_fn(|k| std::array::from_fn(|i| columns[i][k]))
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
/// `wa -= ia * cross(ra, p)`, ...). For f64 and f32 lanes alike.
#[inline(always)]
pub(crate) fn apply_impulse<T: Real>(
    v: &mut [T; 6],
    [ma, ia, mb, ib]: [T; 4],
    [rax, ray]: [T; 2],
    [rbx, rby]: [T; 2],
    [px, py]: [T; 2],
) {
    v[0] = v[0] - ma * px;
    v[1] = v[1] - ma * py;
    v[2] = v[2] - ia * (rax * py - ray * px);
    v[3] = v[3] + mb * px;
    v[4] = v[4] + mb * py;
    v[5] = v[5] + ib * (rbx * py - rby * px);
}

/// One float, or the lanes: the arithmetic of a computation written once for a constraint solved
/// alone and for a batch (`contact::constraint::pair_impulses`), so that both run the same
/// expression tree and the results agree bit for bit.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A comparison's result: one bool, or one per lane.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask>;
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// `self >= 0`.
    fn at_least_zero(self) -> Self::Mask;
    /// `self != 0`.
    fn non_zero(self) -> Self::Mask;
    /// The lanes where `mask` holds, one bit each (lane k: bit k).
    fn bits(mask: Self::Mask) -> u32;
    /// `self > 0 ? self : 0`: the order `maxpd` tests in, and the scalar `if`'s.
    fn max_zero(self) -> Self;
    /// `yes` where `mask` holds, else `no`.
    fn pick(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Whether `mask` holds everywhere (in every lane).
    fn all(mask: Self::Mask) -> bool;
}

/// `impl Real` for a scalar float type: one constraint solved alone.
macro_rules! real_scalar {
    ($t:ty) => {
        impl $crate::lanes::Real for $t {
            type Mask = bool;
            const ZERO: $t = 0.0;
            const ONE: $t = 1.0;

            #[inline(always)]
            fn at_least_zero(self) -> bool {
                self >= 0.0
            }

            #[inline(always)]
            fn non_zero(self) -> bool {
                self != 0.0
            }

            #[inline(always)]
            fn bits(mask: bool) -> u32 {
                u32::from(mask)
            }

            #[inline(always)]
            fn max_zero(self) -> $t {
                if self > 0.0 { self } else { 0.0 }
            }

            #[inline(always)]
            fn pick(mask: bool, yes: $t, no: $t) -> $t {
                if mask { yes } else { no }
            }

            #[inline(always)]
            fn all(mask: bool) -> bool {
                mask
            }
        }
    };
}

/// `impl Real` for a lane type of `width` lanes (masks are lanes of all ones or zeros).
macro_rules! real_lanes {
    ($t:ty, $width:expr) => {
        impl $crate::lanes::Real for $t {
            type Mask = $t;
            const ZERO: $t = <$t>::ZERO;
            const ONE: $t = <$t>::ONE;

            #[inline(always)]
            fn at_least_zero(self) -> $t {
                self.simd_ge(<$t>::ZERO)
            }

            #[inline(always)]
            fn non_zero(self) -> $t {
                self.simd_ne(<$t>::ZERO)
            }

            #[inline(always)]
            fn bits(mask: $t) -> u32 {
                mask.to_bitmask()
            }

            #[inline(always)]
            fn max_zero(self) -> $t {
                self.fast_max(<$t>::ZERO)
            }

            #[inline(always)]
            fn pick(mask: $t, yes: $t, no: $t) -> $t {
                mask.select(yes, no)
            }

            #[inline(always)]
            fn all(mask: $t) -> bool {
                Self::bits(mask) == $crate::lanes::BatchBodies::<{ $width }>::ALL_LANES
            }
        }
    };
}

pub(crate) use {real_lanes, real_scalar};

real_scalar!(f64);
real_lanes!(Wide, WIDTH);
