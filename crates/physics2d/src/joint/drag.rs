//! Drag joint: pulls a point of a body towards a moving world target (the mouse).
//!
//! Linear: `C = (c_b + r_b) - target`, a soft 2x2 block with
//! `K = m_b I + i_b skew(r_b)^T skew(r_b)`, its accumulated impulse clamped in length to
//! `h * max_force`. Angular: a weak soft row on `w_b` alone (0.5 Hz, damping ratio 0.1) that
//! calms spinning while dragged, as Box2D's mouse joint does.

use glam::DVec2;

use crate::math::{cross, cross_sv, solve22};
use crate::softness::Softness;
use crate::step::{BodyState, StepContext};

use super::revolute::BodyFrame;

#[derive(Clone, Debug)]
pub(crate) struct DragJoint {
    pub local_anchor: DVec2,
    pub target: DVec2,
    pub hertz: f64,
    pub damping_ratio: f64,
    pub max_force: f64,
    pub linear_impulse: DVec2,
    pub angular_impulse: f64,
    anchor: DVec2,
    delta_center: DVec2,
    k: (f64, f64, f64),
    angular_mass: f64,
    linear_softness: Softness,
    angular_softness: Softness,
    inv_mass: f64,
    inv_i: f64,
}

impl DragJoint {
    pub(crate) fn new(
        local_anchor: DVec2,
        target: DVec2,
        hertz: f64,
        damping_ratio: f64,
        max_force: f64,
    ) -> DragJoint {
        DragJoint {
            local_anchor,
            target,
            hertz,
            damping_ratio,
            max_force,
            linear_impulse: DVec2::ZERO,
            angular_impulse: 0.0,
            anchor: DVec2::ZERO,
            delta_center: DVec2::ZERO,
            k: (0.0, 0.0, 0.0),
            angular_mass: 0.0,
            linear_softness: Softness::RIGID,
            angular_softness: Softness::RIGID,
            inv_mass: 0.0,
            inv_i: 0.0,
        }
    }

    pub(crate) fn prepare(&mut self, b: &BodyFrame, ctx: &StepContext) {
        self.anchor = b.rot.rotate(self.local_anchor - b.local_center);
        self.delta_center = b.center - self.target;
        self.linear_softness = Softness::new(self.hertz, self.damping_ratio, ctx.h);
        self.angular_softness = Softness::new(0.5, 0.1, ctx.h);
        self.inv_mass = b.inv_mass;
        self.inv_i = b.inv_inertia;
        let r = self.anchor;
        let (m, i) = (b.inv_mass, b.inv_inertia);
        self.k = (m + i * r.y * r.y, -i * r.x * r.y, m + i * r.x * r.x);
        self.angular_mass = if i > 0.0 { 1.0 / i } else { 0.0 };
        if !ctx.warm_starting {
            self.linear_impulse = DVec2::ZERO;
            self.angular_impulse = 0.0;
        }
    }

    pub(crate) fn warm_start(&self, sb: &mut BodyState) {
        let r = sb.dq.rotate(self.anchor);
        sb.v += self.inv_mass * self.linear_impulse;
        sb.w += self.inv_i * (cross(r, self.linear_impulse) + self.angular_impulse);
    }

    pub(crate) fn solve(&mut self, sb: &mut BodyState, ctx: &StepContext) {
        let (m, i) = (self.inv_mass, self.inv_i);
        {
            let s = self.angular_softness;
            let impulse =
                -s.mass_scale * self.angular_mass * sb.w - s.impulse_scale * self.angular_impulse;
            self.angular_impulse += impulse;
            sb.w += i * impulse;
        }
        let r = sb.dq.rotate(self.anchor);
        let cdot = sb.v + cross_sv(sb.w, r);
        let separation = sb.dp + r + self.delta_center;
        let s = self.linear_softness;
        let b = solve22(
            self.k.0,
            self.k.1,
            self.k.2,
            cdot + s.bias_rate * separation,
        );
        let impulse = -s.mass_scale * b - s.impulse_scale * self.linear_impulse;
        let old = self.linear_impulse;
        self.linear_impulse += impulse;
        let max = self.max_force * ctx.h;
        let len = self.linear_impulse.length();
        if len > max {
            self.linear_impulse *= max / len;
        }
        let impulse = self.linear_impulse - old;
        sb.v += m * impulse;
        sb.w += i * cross(r, impulse);
    }
}
