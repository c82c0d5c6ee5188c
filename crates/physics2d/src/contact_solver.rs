//! Soft contact constraints with Coulomb friction and restitution (Box2D v3 `contact_solver.c`).
//!
//! Normal row per point: `C = separation >= 0`. The separation is re-evaluated every iteration
//! from the sub-step position deltas, `s = dot(d, n) + base_separation` with
//! `d = (dp_b - dp_a) + (q_b r_b - q_a r_a)`. While `s > 0` the row is speculative
//! (`bias = s / h`: bodies may close the gap but not more); while overlapping it is soft
//! (contact softness, push-out speed capped). Friction rows are rigid and bounded by
//! `friction * normal impulse`. The relax pass repeats the rows without bias; restitution
//! runs once after the sub-steps for points that approached faster than the threshold.
//!
//! `contact_batches.rs` runs the same warm start and rows for several constraints at a time,
//! one per SIMD lane, operation for operation: a change to the arithmetic here must be made
//! there too (`solver::tests::batched_lanes_equal_the_sequential_solve_bit_for_bit` fails
//! until it is).

use glam::DVec2;

use crate::body::{Body, BodyType};
use crate::contact::Contact;
use crate::math::{cross, cross_sv, right_perp};
use crate::softness::Softness;
use crate::solver::{BodyState, StepContext, state_pair};

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ConstraintPoint {
    pub anchor_a: DVec2,
    pub anchor_b: DVec2,
    pub base_separation: f64,
    pub normal_impulse: f64,
    pub tangent_impulse: f64,
    pub max_normal_impulse: f64,
    pub normal_mass: f64,
    pub tangent_mass: f64,
    /// Normal relative velocity at prepare (m/s), for restitution.
    pub relative_velocity: f64,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactConstraint {
    /// Its contact's index in the world's contact array.
    pub contact: u32,
    pub body_a: u32,
    pub body_b: u32,
    pub normal: DVec2,
    pub friction: f64,
    pub restitution: f64,
    pub softness: Softness,
    pub inv_mass_a: f64,
    pub inv_i_a: f64,
    pub inv_mass_b: f64,
    pub inv_i_b: f64,
    pub count: usize,
    pub points: [ConstraintPoint; 2],
    /// Whether A and B move (are not static): only those velocities are written back.
    pub moves: [bool; 2],
}

/// What prepare needs of a body: centre of mass (m), velocities and inverse mass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactBody {
    pub center: DVec2,
    pub v: DVec2,
    pub w: f64,
    pub inv_mass: f64,
    pub inv_inertia: f64,
    pub is_static: bool,
}

impl ContactBody {
    /// What `prepare` needs of body `b`.
    pub(crate) fn of(b: &Body) -> ContactBody {
        ContactBody {
            center: b.center,
            v: b.linear_velocity,
            w: b.angular_velocity,
            inv_mass: b.inv_mass,
            inv_inertia: b.inv_inertia,
            is_static: b.body_type == BodyType::Static,
        }
    }
}

impl ContactConstraint {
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
        for (cp, mp) in points.iter_mut().zip(m.points()) {
            let ra = mp.point - a.center;
            let rb = mp.point - b.center;
            let rna = cross(ra, normal);
            let rnb = cross(rb, normal);
            let k_normal =
                a.inv_mass + b.inv_mass + a.inv_inertia * rna * rna + b.inv_inertia * rnb * rnb;
            let rta = cross(ra, tangent);
            let rtb = cross(rb, tangent);
            let k_tangent =
                a.inv_mass + b.inv_mass + a.inv_inertia * rta * rta + b.inv_inertia * rtb * rtb;
            let vra = a.v + cross_sv(a.w, ra);
            let vrb = b.v + cross_sv(b.w, rb);
            let warm = if ctx.warm_starting { 1.0 } else { 0.0 };
            *cp = ConstraintPoint {
                anchor_a: ra,
                anchor_b: rb,
                base_separation: mp.separation - (rb - ra).dot(normal),
                normal_impulse: warm * mp.normal_impulse,
                tangent_impulse: warm * mp.tangent_impulse,
                max_normal_impulse: 0.0,
                normal_mass: if k_normal > 0.0 { 1.0 / k_normal } else { 0.0 },
                tangent_mass: if k_tangent > 0.0 {
                    1.0 / k_tangent
                } else {
                    0.0
                },
                relative_velocity: normal.dot(vrb - vra),
            };
        }
        ContactConstraint {
            contact: index,
            body_a: c.body_a,
            body_b: c.body_b,
            normal,
            friction: c.friction,
            restitution: c.restitution,
            softness,
            inv_mass_a: a.inv_mass,
            inv_i_a: a.inv_inertia,
            inv_mass_b: b.inv_mass,
            inv_i_b: b.inv_inertia,
            count: m.count,
            points,
            moves: [!a.is_static, !b.is_static],
        }
    }

    pub(crate) fn warm_start(&self, states: &mut [BodyState]) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let tangent = right_perp(self.normal);
        let (mut va, mut wa, mut vb, mut wb) = (sa.v, sa.w, sb.v, sb.w);
        for cp in &self.points[..self.count] {
            let p = cp.normal_impulse * self.normal + cp.tangent_impulse * tangent;
            wa -= self.inv_i_a * cross(cp.anchor_a, p);
            va -= self.inv_mass_a * p;
            wb += self.inv_i_b * cross(cp.anchor_b, p);
            vb += self.inv_mass_b * p;
        }
        self.write_back(sa, sb, (va, wa), (vb, wb));
    }

    /// Writes the velocities of the bodies that move back (see `BatchBodies::store`: a static
    /// body's stay zero, and not writing them keeps the next ground contact from waiting).
    #[inline(always)]
    fn write_back(
        &self,
        sa: &mut BodyState,
        sb: &mut BodyState,
        (va, wa): (DVec2, f64),
        (vb, wb): (DVec2, f64),
    ) {
        if self.moves[0] {
            sa.v = va;
            sa.w = wa;
        }
        if self.moves[1] {
            sb.v = vb;
            sb.w = wb;
        }
    }

    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext, use_bias: bool) {
        let (sa, sb) = state_pair(states, self.body_a, self.body_b);
        let (ma, ia, mb, ib) = (self.inv_mass_a, self.inv_i_a, self.inv_mass_b, self.inv_i_b);
        let normal = self.normal;
        let tangent = right_perp(normal);
        let (mut va, mut wa, mut vb, mut wb) = (sa.v, sa.w, sb.v, sb.w);
        let dp = sb.dp - sa.dp;
        for cp in &mut self.points[..self.count] {
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let d = dp + (sb.dq.rotate(rb) - sa.dq.rotate(ra));
            let s = d.dot(normal) + cp.base_separation;
            let (bias, mass_scale, impulse_scale) = if s > 0.0 {
                (s * ctx.inv_h, 1.0, 0.0)
            } else if use_bias {
                let soft = self.softness;
                (
                    (soft.bias_rate * s).max(-ctx.max_push_speed),
                    soft.mass_scale,
                    soft.impulse_scale,
                )
            } else {
                (0.0, 1.0, 0.0)
            };
            let dv = (vb + cross_sv(wb, rb)) - (va + cross_sv(wa, ra));
            let vn = dv.dot(normal);
            let impulse =
                -cp.normal_mass * mass_scale * (vn + bias) - impulse_scale * cp.normal_impulse;
            let new = (cp.normal_impulse + impulse).max(0.0);
            let impulse = new - cp.normal_impulse;
            cp.normal_impulse = new;
            cp.max_normal_impulse = cp.max_normal_impulse.max(impulse);
            // No impulse (a speculative point that stays apart) leaves the velocities as they
            // are: the same as adding `m * 0` (but for a velocity of exactly -0), and the
            // branch lets the processor run on to the next row without waiting for this one.
            if impulse != 0.0 {
                let p = impulse * normal;
                va -= ma * p;
                wa -= ia * cross(ra, p);
                vb += mb * p;
                wb += ib * cross(rb, p);
            }
        }
        for cp in &mut self.points[..self.count] {
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let dv = (vb + cross_sv(wb, rb)) - (va + cross_sv(wa, ra));
            let vt = dv.dot(tangent);
            let impulse = -cp.tangent_mass * vt;
            let max = self.friction * cp.normal_impulse;
            let new = (cp.tangent_impulse + impulse).clamp(-max, max);
            let impulse = new - cp.tangent_impulse;
            cp.tangent_impulse = new;
            let p = impulse * tangent;
            va -= ma * p;
            wa -= ia * cross(ra, p);
            vb += mb * p;
            wb += ib * cross(rb, p);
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
        for cp in &mut self.points[..self.count] {
            if cp.relative_velocity > -ctx.restitution_threshold || cp.max_normal_impulse == 0.0 {
                continue;
            }
            let (ra, rb) = (cp.anchor_a, cp.anchor_b);
            let dv = (sb.v + cross_sv(sb.w, rb)) - (sa.v + cross_sv(sa.w, ra));
            let vn = dv.dot(normal);
            let impulse = -cp.normal_mass * (vn + self.restitution * cp.relative_velocity);
            let new = (cp.normal_impulse + impulse).max(0.0);
            let impulse = new - cp.normal_impulse;
            cp.normal_impulse = new;
            cp.max_normal_impulse = cp.max_normal_impulse.max(impulse);
            let p = impulse * normal;
            sa.v -= ma * p;
            sa.w -= ia * cross(ra, p);
            sb.v += mb * p;
            sb.w += ib * cross(rb, p);
        }
    }

    /// Writes the impulses back into the contact's manifold for the next step's warm start.
    pub(crate) fn store(&self, contacts: &mut [Contact]) {
        let m = &mut contacts[self.contact as usize].manifold;
        for (mp, cp) in m.points.iter_mut().zip(&self.points[..self.count]) {
            mp.normal_impulse = cp.normal_impulse;
            mp.tangent_impulse = cp.tangent_impulse;
        }
    }
}
