//! Two f64 lanes (`wide::f64x2`, x86-64's SSE2 baseline) for the paired rows of
//! `contact_pairs.rs` and `joint/revolute.rs`: gathering two constraints' body states into
//! lanes and scattering the velocities back; where a kept schedule put a row. Lane k always
//! belongs to constraint k (its numbers are filled by each pair type's `set_lane`).

use wide::f64x2;

use crate::solver::BodyState;

/// Where a kept schedule put a row: lane `k` of pair `p`, or nowhere (solved alone). The joint
/// and contact plans keep one per row so that each row can refill its own lane as it is
/// prepared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LaneSlot(u32);

impl LaneSlot {
    /// Not in a pair.
    pub(crate) const NONE: LaneSlot = LaneSlot(u32::MAX);

    /// Lane `k` (0 or 1) of pair `p`.
    pub(crate) fn new(p: usize, k: usize) -> LaneSlot {
        LaneSlot(2 * p as u32 + k as u32)
    }

    /// `(p, k)`, if in a pair.
    pub(crate) fn get(self) -> Option<(usize, usize)> {
        (self != LaneSlot::NONE).then_some(((self.0 / 2) as usize, (self.0 % 2) as usize))
    }
}

/// The lanes `[f(0), f(1)]`.
#[inline(always)]
pub(crate) fn lanes(f: impl Fn(usize) -> f64) -> f64x2 {
    f64x2::new([f(0), f(1)])
}

/// Two constraints' body states, gathered: velocities, and the displacements, rotations and
/// angles since the step began.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gathered {
    /// Velocities of the A bodies (m/s).
    pub va: [f64x2; 2],
    /// Angular velocities of the A bodies (rad/s).
    pub wa: f64x2,
    /// Velocities of the B bodies (m/s).
    pub vb: [f64x2; 2],
    /// Angular velocities of the B bodies (rad/s).
    pub wb: f64x2,
    /// `dp_b - dp_a` (m).
    pub dp: [f64x2; 2],
    /// `(c, s)` of the A bodies' rotations since the step began.
    pub qa: [f64x2; 2],
    /// `(c, s)` of the B bodies' rotations since the step began.
    pub qb: [f64x2; 2],
    /// `da_b - da_a` (rad).
    pub dda: f64x2,
}

/// The body slots of a pair of constraints: A and B of lane 0, A and B of lane 1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairBodies {
    /// Body A's slot of each lane.
    pub a: [u32; 2],
    /// Body B's slot of each lane.
    pub b: [u32; 2],
    /// Whether each lane's A and B move (are not fixed): only those are written back.
    moves: [[bool; 2]; 2],
}

impl PairBodies {
    /// Lane k joins bodies `a[k]` and `b[k]` (slots); `fixed` as for `Levels::sort`.
    pub(crate) fn new(a: [u32; 2], b: [u32; 2], fixed: &[bool]) -> PairBodies {
        let moves = |i: u32| !fixed[i as usize];
        PairBodies {
            a,
            b,
            moves: [a.map(moves), b.map(moves)],
        }
    }

    #[inline(always)]
    pub(crate) fn gather(&self, states: &[BodyState]) -> Gathered {
        let sa = [&states[self.a[0] as usize], &states[self.a[1] as usize]];
        let sb = [&states[self.b[0] as usize], &states[self.b[1] as usize]];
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
    pub(crate) fn store(&self, states: &mut [BodyState], v: [f64x2; 6]) {
        let v = v.map(f64x2::to_array);
        for k in 0..2 {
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

/// `Rot::rotate` in both lanes: `(c x - s y, s x + c y)`.
#[inline(always)]
pub(crate) fn rotate([c, s]: [f64x2; 2], [x, y]: [f64x2; 2]) -> (f64x2, f64x2) {
    (c * x - s * y, s * x + c * y)
}

/// `f64::clamp` in both lanes: below the minimum, then above the maximum (`maxpd(min, x)` is
/// `min > x ? min : x`, and `minpd(max, x)` is `max < x ? max : x`, the scalar tests exactly).
#[inline(always)]
pub(crate) fn clamp(x: f64x2, min: f64x2, max: f64x2) -> f64x2 {
    max.fast_min(min.fast_max(x))
}

/// Applies the impulse `p` (N s, world axes) at anchors `ra` and `rb` (m) to the velocities
/// `v = [va.x, va.y, wa, vb.x, vb.y, wb]`, with inverse masses and inertias
/// `[ma, ia, mb, ib]`: A gets `-p`, B gets `+p` (the scalar rows' `va -= ma * p`,
/// `wa -= ia * cross(ra, p)`, ...).
#[inline(always)]
pub(crate) fn apply_impulse(
    v: &mut [f64x2; 6],
    [ma, ia, mb, ib]: [f64x2; 4],
    [rax, ray]: [f64x2; 2],
    [rbx, rby]: [f64x2; 2],
    [px, py]: [f64x2; 2],
) {
    v[0] -= ma * px;
    v[1] -= ma * py;
    v[2] -= ia * (rax * py - ray * px);
    v[3] += mb * px;
    v[4] += mb * py;
    v[5] += ib * (rbx * py - rby * px);
}

/// Runs `apply` (a row's velocity update) on `v` in the lanes where the row's `impulse` is not
/// zero, leaving the other lanes' velocities as they are, as the scalar rows'
/// `if impulse != 0.0` does. Both lanes zero (a joint limit away from its stop, a speculative
/// point that stays apart) is a branch the processor predicts and runs past; both non-zero
/// applies directly; one of each applies to a copy and selects. (Friction rows apply always:
/// skipping their zero impulses too gained 1 % on one ragdoll and cost the pyramid 4 %.)
#[inline(always)]
pub(crate) fn where_nonzero<const N: usize>(
    impulse: f64x2,
    v: &mut [f64x2; N],
    apply: impl FnOnce(&mut [f64x2; N]),
) {
    let acts = impulse.simd_ne(f64x2::ZERO);
    match acts.to_bitmask() {
        0 => {}
        3 => apply(v),
        _ => {
            let mut moved = *v;
            apply(&mut moved);
            for (v, moved) in v.iter_mut().zip(moved) {
                *v = acts.select(moved, *v);
            }
        }
    }
}
