//! Soft contact constraints with Coulomb friction and restitution (Box2D v3 `contact_solver.c`).
//!
//! Normal row per point: `C = separation >= 0`. The separation is re-evaluated every iteration
//! from the sub-step position deltas, `s = dot(d, n) + base_separation` with
//! `d = (dp_b - dp_a) + (q_b r_b - q_a r_a)`. While `s > 0` the row is speculative
//! (`bias = s / h`: bodies may close the gap but not more); while overlapping it is soft
//! (contact softness, push-out speed capped). Friction rows are rigid and bounded by
//! `friction * normal impulse`. The relax pass repeats the rows without bias; restitution
//! runs once after the sub-steps for points that approached faster than the threshold.
//! (Box2D v3.2 solves friction in the relax pass only: here that took a tenth off a small
//! pyramid's step, nothing off the large one's, and the walkers slipped: human16 fell to pushes
//! it takes, biped7 on a 0.4 m step down.)
//!
//! The rows are f32 (`lanes32`): anchors from the centres of mass, impulses and masses, and
//! the body states' velocities and step deltas as they read them; the body states stay f64.
//! Prepare computes in f64 from the manifold and rounds once. Eight f32 lanes where four f64
//! ones were make a batch half the memory and twice the constraints; a body's momentum is
//! then kept to f32's precision (about 1e-7 of it per row) rather than f64's.
//!
//! The two normal rows of a two-point manifold are solved together ([`pair_impulses`]), as
//! rapier2d and Box2D v2.4 do (Box2D v3 solves them one after the other). One after the other,
//! the first point of a box resting on a box pushes before the second sees it, and the order of
//! the points leans every stack the same way: the base-100 pyramid settled 0.0257 m deep in
//! one orientation and 0.0226 m mirrored. Together, both orientations settle 0.0223 m deep
//! (BENCHMARKS.md).
//!
//! `contact::rows` runs the same warm start and rows for several constraints at a time,
//! one per SIMD lane, operation for operation (the two-point normal rows through the same
//! generic [`pair_impulses`]): a change to the other arithmetic here must be made there too
//! (`solver::tests::batched_lanes_equal_the_sequential_solve_bit_for_bit` fails until it is).

use glam::{DVec2, Vec2};

use super::Contact;
use crate::body::{Body, BodyType};
use crate::lanes::Real;
use crate::lanes32::{set_velocity, state_f32};
use crate::math::{cross, cross_sv, right_perp};
use crate::step::{BodyState, StepContext, state_pair};

/// `a x b` in f32: `a.x b.y - a.y b.x`, the lanes' tree.
#[inline(always)]
fn cross32(a: Vec2, b: Vec2) -> f32 {
    a.x * b.y - a.y * b.x
}

/// `w x r` in f32 (an angular velocity about z and a lever arm): `(-w r.y, w r.x)`.
#[inline(always)]
fn cross_sv32(w: f32, r: Vec2) -> Vec2 {
    Vec2::new(-w * r.y, w * r.x)
}

/// A body state's velocity as the contact rows read it (f32): `(v, w)`.
#[inline(always)]
fn velocity32(s: &BodyState) -> (Vec2, f32) {
    let [vx, vy, w, ..] = state_f32(s);
    (Vec2::new(vx, vy), w)
}

/// One manifold point's rows. f32, as the whole contact row (`lanes32`): anchors relative to
/// the bodies' centres of mass, impulses and masses.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ConstraintPoint {
    /// Anchors from A's and B's centre of mass (m).
    pub anchor_a: Vec2,
    pub anchor_b: Vec2,
    /// The separation at the step's start less the anchors' contribution (m).
    pub base_separation: f32,
    /// Accumulated impulses (N s).
    pub normal_impulse: f32,
    pub tangent_impulse: f32,
    /// The largest normal impulse a row applied this step (N s), for restitution.
    pub max_normal_impulse: f32,
    /// Effective masses (kg).
    pub normal_mass: f32,
    pub tangent_mass: f32,
    /// Normal relative velocity at prepare (m/s), for restitution.
    pub relative_velocity: f32,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactConstraint {
    /// Its contact's index in the world's contact array.
    pub contact: u32,
    pub body_a: u32,
    pub body_b: u32,
    pub normal: Vec2,
    pub friction: f32,
    pub restitution: f32,
    /// The contact softness `[bias_rate (1/s), mass_scale, impulse_scale]` (`Softness`).
    pub softness: [f32; 3],
    /// Inverse masses (1/kg) and inertias (1/(kg m^2)).
    pub inv_mass_a: f32,
    pub inv_i_a: f32,
    pub inv_mass_b: f32,
    pub inv_i_b: f32,
    pub count: usize,
    pub points: [ConstraintPoint; 2],
    /// For two points: the normal rows' matrix `K = J M^-1 J^T` (1/kg) as
    /// `[k11, k22, k12]`; zeros for one point.
    pub pair: [f32; 3],
    /// For two points: whether they are solved together ([`solvable_together`]); else one
    /// after the other.
    pub block: bool,
    /// Whether A and B move (are not static): only those velocities are written back.
    pub moves: [bool; 2],
}

/// What prepare needs of a body: velocities and inverse mass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactBody {
    /// Velocity (m/s) and angular velocity (rad/s).
    pub v: DVec2,
    pub w: f64,
    /// Inverse mass (1/kg) and inertia (1/(kg m^2)).
    pub inv_mass: f64,
    pub inv_inertia: f64,
    pub is_static: bool,
}

impl ContactBody {
    /// What `prepare` needs of body `b`.
    pub(crate) fn of(b: &Body) -> ContactBody {
        ContactBody {
            v: b.linear_velocity,
            w: b.angular_velocity,
            inv_mass: b.inv_mass,
            inv_inertia: b.inv_inertia,
            is_static: b.body_type == BodyType::Static,
        }
    }
}

impl ContactConstraint {
    /// The constraint of contact `c` (slot `index`) between `a` and `b`: computed in f64 from
    /// the manifold, kept in f32.
    pub(crate) fn prepare(
        index: u32,
        c: &Contact,
        a: &ContactBody,
        b: &ContactBody,
        ctx: &StepContext,
    ) -> ContactConstraint {
        let m = &c.manifold;
        let normal = m.normal;
        let tangent = right_perp(normal);
        let softness = if a.is_static || b.is_static {
            ctx.static_softness
        } else {
            ctx.contact_softness
        };
        let mut points = [ConstraintPoint::default(); 2];
        let mut normal_arms = [(0.0, 0.0); 2];
        let mut pair = [0.0; 3];
        for (i, (cp, mp)) in points.iter_mut().zip(m.points()).enumerate() {
            let [ra, rb] = mp.anchors;
            let rna = cross(ra, normal);
            let rnb = cross(rb, normal);
            let k_normal =
                a.inv_mass + b.inv_mass + a.inv_inertia * rna * rna + b.inv_inertia * rnb * rnb;
            normal_arms[i] = (rna, rnb);
            pair[i] = k_normal;
            let rta = cross(ra, tangent);
            let rtb = cross(rb, tangent);
            let k_tangent =
                a.inv_mass + b.inv_mass + a.inv_inertia * rta * rta + b.inv_inertia * rtb * rtb;
            let vra = a.v + cross_sv(a.w, ra);
            let vrb = b.v + cross_sv(b.w, rb);
            let warm = if ctx.warm_starting { 1.0 } else { 0.0 };
            *cp = ConstraintPoint {
                anchor_a: ra.as_vec2(),
                anchor_b: rb.as_vec2(),
                base_separation: (mp.separation - (rb - ra).dot(normal)) as f32,
                normal_impulse: (warm * mp.normal_impulse) as f32,
                tangent_impulse: (warm * mp.tangent_impulse) as f32,
                max_normal_impulse: 0.0,
                normal_mass: if k_normal > 0.0 {
                    (1.0 / k_normal) as f32
                } else {
                    0.0
                },
                tangent_mass: if k_tangent > 0.0 {
                    (1.0 / k_tangent) as f32
                } else {
                    0.0
                },
                relative_velocity: normal.dot(vrb - vra) as f32,
            };
        }
        let [(r1a, r1b), (r2a, r2b)] = normal_arms;
        pair[2] = if m.count == 2 {
            a.inv_mass + b.inv_mass + a.inv_inertia * r1a * r2a + b.inv_inertia * r1b * r2b
        } else {
            0.0
        };
        let block = m.count == 2 && solvable_together(pair);
        ContactConstraint {
            contact: index,
            body_a: c.body_a,
            body_b: c.body_b,
            normal: normal.as_vec2(),
            friction: c.friction as f32,
            restitution: c.restitution as f32,
            softness: [
                softness.bias_rate as f32,
                softness.mass_scale as f32,
                softness.impulse_scale as f32,
            ],
            inv_mass_a: a.inv_mass as f32,
            inv_i_a: a.inv_inertia as f32,
            inv_mass_b: b.inv_mass as f32,
            inv_i_b: b.inv_inertia as f32,
            count: m.count,
            points,
            pair: pair.map(|k| k as f32),
            block,
            moves: [!a.is_static, !b.is_static],
        }
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let normal = self.normal;
        let tangent = Vec2::new(normal.y, -normal.x);
        let ((mut va, mut wa), (mut vb, mut wb)) = (velocity32(sa), velocity32(sb));
        for cp in &self.points[..self.count] {
            let p = cp.normal_impulse * normal + cp.tangent_impulse * tangent;
            wa -= self.inv_i_a * cross32(cp.anchor_a, p);
            va -= self.inv_mass_a * p;
            wb += self.inv_i_b * cross32(cp.anchor_b, p);
            vb += self.inv_mass_b * p;
        }
        self.write_back(sa, sb, (va, wa), (vb, wb));
    }

    /// Writes the velocities of the bodies that move back (see `BatchBodies::store32`: a
    /// static body's stay zero, and not writing them keeps the next ground contact from
    /// waiting).
    #[inline(always)]
    fn write_back(
        &self,
        sa: &mut BodyState,
        sb: &mut BodyState,
        (va, wa): (Vec2, f32),
        (vb, wb): (Vec2, f32),
    ) {
        if self.moves[0] {
            set_velocity(sa, va.x, va.y, wa);
        }
        if self.moves[1] {
            set_velocity(sb, vb.x, vb.y, wb);
        }
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let (ma, ia, mb, ib) = (self.inv_mass_a, self.inv_i_a, self.inv_mass_b, self.inv_i_b);
        let normal = self.normal;
        let tangent = Vec2::new(normal.y, -normal.x);
        let [vax, vay, wa, dpxa, dpya, qac, qas, _] = state_f32(sa);
        let [vbx, vby, wb, dpxb, dpyb, qbc, qbs, _] = state_f32(sb);
        let (mut va, mut wa, mut vb, mut wb) = (Vec2::new(vax, vay), wa, Vec2::new(vbx, vby), wb);
        let dp = Vec2::new(dpxb - dpxa, dpyb - dpya);
        let rotate = |c: f32, s: f32, r: Vec2| Vec2::new(c * r.x - s * r.y, s * r.x + c * r.y);
        let [bias_rate, soft_mass, soft_impulse] = self.softness;
        let inv_h = ctx.inv_h as f32;
        let min_bias = -(ctx.max_push_speed as f32);
        // A point's normal row at velocities `(va, wa, vb, wb)`: its velocity error with bias
        // (m/s), and its mass and impulse scales.
        let row = |cp: &ConstraintPoint, va: Vec2, wa: f32, vb: Vec2, wb: f32| {
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let d = dp + (rotate(qbc, qbs, rb) - rotate(qac, qas, ra));
            let s = d.dot(normal) + cp.base_separation;
            let (bias, mass_scale, impulse_scale) = if s > 0.0 {
                (s * inv_h, 1.0, 0.0)
            } else if use_bias {
                ((bias_rate * s).max(min_bias), soft_mass, soft_impulse)
            } else {
                (0.0, 1.0, 0.0)
            };
            let dv = (vb + cross_sv32(wb, rb)) - (va + cross_sv32(wa, ra));
            (dv.dot(normal) + bias, mass_scale, impulse_scale)
        };
        let mut new = [0.0; 2];
        if self.count == 2 {
            // Both points' rows at the same velocities, then both impulses at once.
            let [p1, p2] = &self.points;
            let (e1, s1, _) = row(p1, va, wa, vb, wb);
            let (e2, s2, _) = row(p2, va, wa, vb, wb);
            new = pair_impulses(
                [e1, e2],
                [s1, s2],
                [p1.normal_impulse, p2.normal_impulse],
                [p1.normal_mass, p2.normal_mass],
                self.pair,
                self.block,
            );
        }
        for (i, cp) in self.points[..self.count].iter_mut().enumerate() {
            let new = if self.count == 2 {
                new[i]
            } else {
                let (error, mass_scale, impulse_scale) = row(cp, va, wa, vb, wb);
                let impulse =
                    -cp.normal_mass * mass_scale * error - impulse_scale * cp.normal_impulse;
                (cp.normal_impulse + impulse).max(0.0)
            };
            let impulse = new - cp.normal_impulse;
            cp.normal_impulse = new;
            cp.max_normal_impulse = cp.max_normal_impulse.max(impulse);
            // No impulse (a speculative point that stays apart) leaves the velocities as they
            // are: the same as adding `m * 0` (but for a velocity of exactly -0), and the
            // branch lets the processor run on to the next row without waiting for this one.
            if impulse != 0.0 {
                let p = impulse * normal;
                va -= ma * p;
                wa -= ia * cross32(cp.anchor_a, p);
                vb += mb * p;
                wb += ib * cross32(cp.anchor_b, p);
            }
        }
        for cp in &mut self.points[..self.count] {
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let dv = (vb + cross_sv32(wb, rb)) - (va + cross_sv32(wa, ra));
            let vt = dv.dot(tangent);
            let impulse = -cp.tangent_mass * vt;
            let max = self.friction * cp.normal_impulse;
            let new = (cp.tangent_impulse + impulse).clamp(-max, max);
            let impulse = new - cp.tangent_impulse;
            cp.tangent_impulse = new;
            let p = impulse * tangent;
            va -= ma * p;
            wa -= ia * cross32(ra, p);
            vb += mb * p;
            wb += ib * cross32(rb, p);
        }
        self.write_back(sa, sb, (va, wa), (vb, wb));
    }

    pub(crate) fn apply_restitution(&mut self, states: &mut [BodyState], ctx: &StepContext) {
        if self.restitution == 0.0 {
            return;
        }
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let (ma, ia, mb, ib) = (self.inv_mass_a, self.inv_i_a, self.inv_mass_b, self.inv_i_b);
        let normal = self.normal;
        let threshold = ctx.restitution_threshold as f32;
        let ((mut va, mut wa), (mut vb, mut wb)) = (velocity32(sa), velocity32(sb));
        for cp in &mut self.points[..self.count] {
            if cp.relative_velocity > -threshold || cp.max_normal_impulse == 0.0 {
                continue;
            }
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let dv = (vb + cross_sv32(wb, rb)) - (va + cross_sv32(wa, ra));
            let vn = dv.dot(normal);
            let impulse = -cp.normal_mass * (vn + self.restitution * cp.relative_velocity);
            let new = (cp.normal_impulse + impulse).max(0.0);
            let impulse = new - cp.normal_impulse;
            cp.normal_impulse = new;
            cp.max_normal_impulse = cp.max_normal_impulse.max(impulse);
            let p = impulse * normal;
            va -= ma * p;
            wa -= ia * cross32(ra, p);
            vb += mb * p;
            wb += ib * cross32(rb, p);
        }
        self.write_back(sa, sb, (va, wa), (vb, wb));
    }

    /// Writes the impulses back into the contact's manifold for the next step's warm start.
    pub(crate) fn store(&self, contacts: &mut [Contact]) {
        let m = &mut contacts[self.contact as usize].manifold;
        for (mp, cp) in m.points.iter_mut().zip(&self.points[..self.count]) {
            mp.normal_impulse = f64::from(cp.normal_impulse);
            mp.tangent_impulse = f64::from(cp.tangent_impulse);
        }
    }
}

/// Whether a two-point constraint's normal rows, of matrix `[k11, k22, k12]` (1/kg), are well
/// enough conditioned to be solved together: `det K > 0.01 k11 k22` (rapier2d's test).
pub(crate) fn solvable_together([k11, k22, k12]: [f64; 3]) -> bool {
    k11 * k22 - k12 * k12 > 0.01 * k11 * k22
}

/// The normal impulses (N s) of a two-point constraint with both rows solved together: the
/// soft step's 2x2 mixed complementarity problem, `0 <= x` complementary to `K' x + b >= 0`,
/// solved exactly by trying its four cases in turn (both points push; only the first; only
/// the second; neither), as rapier2d's block solver does.
///
/// Per point: `dvel` is the normal velocity error with bias (m/s), `scale` the row's mass scale
/// (1 for a rigid row, `Softness::mass_scale` for a soft one), `prev` the accumulated impulse
/// (N s), `mass` the normal mass `1 / k_ii` (kg); `pair` is `[k11, k22, k12]` (1/kg). With
/// `b = dvel - K prev` and `K'` = `K` with its diagonal divided by the scales, one point alone
/// gives `x_i = -scale_i mass_i b_i`, the one-point soft row's impulse; both give
/// `x = -K'^-1 b`, here with each row multiplied through by its scale so that no scale is
/// divided by. Where `block` does not hold (`K` nearly singular), the rows are solved one after
/// the other, the second seeing the first's impulse through `k12`.
#[inline(always)]
pub(crate) fn pair_impulses<T: Real>(
    dvel: [T; 2],
    scale: [T; 2],
    prev: [T; 2],
    mass: [T; 2],
    pair: [T; 3],
    block: T::Mask,
) -> [T; 2] {
    let [k11, k22, k12] = pair;
    let b1 = dvel[0] - k11 * prev[0] - k12 * prev[1];
    let b2 = dvel[1] - k12 * prev[0] - k22 * prev[1];
    // Both push: `K' x = -b` with row i multiplied by `s_i`,
    // `[[k11, s1 k12], [s2 k12, k22]] x = -[s1 b1, s2 b2]`, of determinant
    // `k11 k22 - s1 s2 k12^2` (positive where `block` holds: the scales are at most 1).
    let inv_det = T::ONE / (k11 * k22 - (scale[0] * scale[1]) * (k12 * k12));
    let both = [
        -(scale[0] * (k22 * b1 - scale[1] * (k12 * b2))) * inv_det,
        -(scale[1] * (k11 * b2 - scale[0] * (k12 * b1))) * inv_det,
    ];
    let first = -(scale[0] * mass[0]) * b1;
    let second = -(scale[1] * mass[1]) * b2;
    let use_both = both[0].at_least_zero() & both[1].at_least_zero();
    let use_first = first.at_least_zero() & (b2 + k12 * first).at_least_zero();
    let use_second = second.at_least_zero() & (b1 + k12 * second).at_least_zero();
    let use_neither = b1.at_least_zero() & b2.at_least_zero();
    // The first case that holds, in order; none holding (round-off) keeps the impulses.
    let zero = T::ZERO;
    let together = [
        T::pick(
            use_both,
            both[0],
            T::pick(
                use_first,
                first,
                T::pick(use_second | use_neither, zero, prev[0]),
            ),
        ),
        T::pick(
            use_both,
            both[1],
            T::pick(
                use_first,
                zero,
                T::pick(use_second, second, T::pick(use_neither, zero, prev[1])),
            ),
        ),
    ];
    if T::all(block) {
        return together;
    }
    let x1 = (scale[0] * (prev[0] - mass[0] * dvel[0])).max_zero();
    let dvel2 = dvel[1] + k12 * (x1 - prev[0]);
    let x2 = (scale[1] * (prev[1] - mass[1] * dvel2)).max_zero();
    [
        T::pick(block, together[0], x1),
        T::pick(block, together[1], x2),
    ]
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::{pair_impulses, solvable_together};
    use crate::lanes32::{WIDTH32, Wide32};

    /// A two-point contact's numbers: body masses and lever arms give `K`; the rest is drawn.
    #[derive(Clone, Copy, Debug)]
    struct Case {
        dvel: [f64; 2],
        scale: [f64; 2],
        prev: [f64; 2],
        mass: [f64; 2],
        pair: [f64; 3],
        block: bool,
    }

    fn case() -> impl Strategy<Value = Case> {
        (
            (0.1f64..10.0, 0.0f64..5.0, 0.0f64..10.0, 0.0f64..5.0),
            [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0],
            [-3.0f64..3.0, -3.0f64..3.0],
            [0.05f64..=1.0, 0.05f64..=1.0],
            [0.0f64..5.0, 0.0f64..5.0],
        )
            .prop_map(
                |((ma, ia, mb, ib), [r1a, r1b, r2a, r2b], dvel, scale, prev)| {
                    let k11 = ma + mb + ia * r1a * r1a + ib * r1b * r1b;
                    let k22 = ma + mb + ia * r2a * r2a + ib * r2b * r2b;
                    let k12 = ma + mb + ia * r1a * r2a + ib * r1b * r2b;
                    Case {
                        dvel,
                        scale,
                        prev,
                        mass: [1.0 / k11, 1.0 / k22],
                        pair: [k11, k22, k12],
                        block: solvable_together([k11, k22, k12]),
                    }
                },
            )
    }

    fn solve(c: &Case) -> [f64; 2] {
        pair_impulses(c.dvel, c.scale, c.prev, c.mass, c.pair, c.block)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Solved together, the impulses push only (`x >= 0`), leave no point approaching
        /// (`w >= 0`, the soft rows' velocity error after the impulses) and push only where
        /// the point would otherwise approach (`x w = 0`).
        #[test]
        fn the_pair_solves_its_complementarity_problem(c in case()) {
            prop_assume!(c.block);
            let x = solve(&c);
            let [k11, k22, k12] = c.pair;
            let b = [
                c.dvel[0] - k11 * c.prev[0] - k12 * c.prev[1],
                c.dvel[1] - k12 * c.prev[0] - k22 * c.prev[1],
            ];
            let w = [
                k11 / c.scale[0] * x[0] + k12 * x[1] + b[0],
                k12 * x[0] + k22 / c.scale[1] * x[1] + b[1],
            ];
            let size = 1.0 + b[0].abs() + b[1].abs();
            for (xi, wi) in x.into_iter().zip(w) {
                prop_assert!(xi >= 0.0, "x = {x:?}");
                prop_assert!(wi >= -1e-9 * size * (k11 + k22), "w = {w:?}, x = {x:?}");
                prop_assert!((xi * wi).abs() <= 1e-9 * size * size, "x = {x:?}, w = {w:?}");
            }
        }

        /// Rows that do not share a lever (`k12 = 0`) are each the one-point soft row:
        /// `max(0, prev - m s dvel - (1 - s) prev)`.
        #[test]
        fn uncoupled_rows_are_the_one_point_rows(mut c in case()) {
            c.pair[2] = 0.0;
            c.block = true;
            let x = solve(&c);
            for (i, xi) in x.into_iter().enumerate() {
                let one = (c.prev[i] - c.mass[i] * c.scale[i] * c.dvel[i]
                    - (1.0 - c.scale[i]) * c.prev[i])
                    .max(0.0);
                prop_assert!((xi - one).abs() <= 1e-12 * (1.0 + one.abs()), "{xi} != {one}");
            }
        }

        /// Rows too nearly parallel to solve together are solved one after the other: the
        /// first as alone, the second after it.
        #[test]
        fn ill_conditioned_rows_are_solved_in_turn(mut c in case()) {
            c.block = false;
            let x = solve(&c);
            let [_, _, k12] = c.pair;
            let first = (c.scale[0] * (c.prev[0] - c.mass[0] * c.dvel[0])).max(0.0);
            let dvel = c.dvel[1] + k12 * (first - c.prev[0]);
            let second = (c.scale[1] * (c.prev[1] - c.mass[1] * dvel)).max(0.0);
            prop_assert_eq!(x, [first, second]);
        }

        /// Each lane of a batch gets exactly the impulses of its constraint solved alone, whether
        /// or not the lanes are all solved together: in the contact rows' f32 lanes.
        #[test]
        fn lanes_give_each_lane_the_scalar_impulses(cases in prop::array::uniform8(case())) {
            let cases = &cases[..WIDTH32];
            let lanes = |f: &dyn Fn(&Case) -> f64| {
                let mut a = [0.0; WIDTH32];
                for (a, c) in a.iter_mut().zip(cases) {
                    *a = f(c) as f32;
                }
                Wide32::from(a)
            };
            let x = pair_impulses(
                [lanes(&|c| c.dvel[0]), lanes(&|c| c.dvel[1])],
                [lanes(&|c| c.scale[0]), lanes(&|c| c.scale[1])],
                [lanes(&|c| c.prev[0]), lanes(&|c| c.prev[1])],
                [lanes(&|c| c.mass[0]), lanes(&|c| c.mass[1])],
                [lanes(&|c| c.pair[0]), lanes(&|c| c.pair[1]), lanes(&|c| c.pair[2])],
                lanes(&|c| if c.block { 1.0 } else { 0.0 }).simd_gt(Wide32::ZERO),
            );
            for (k, c) in cases.iter().enumerate() {
                let f = |v: [f64; 2]| v.map(|x| x as f32);
                let alone = pair_impulses(
                    f(c.dvel),
                    f(c.scale),
                    f(c.prev),
                    f(c.mass),
                    c.pair.map(|x| x as f32),
                    c.block,
                );
                for i in 0..2 {
                    prop_assert_eq!(x[i].to_array()[k].to_bits(), alone[i].to_bits());
                }
            }
        }
    }
}
