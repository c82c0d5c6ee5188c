//! Manifold reuse across steps, after Jolt's body pair cache (`mUseBodyPairContactCache`: a
//! manifold is reused while the bodies moved less than 1 mm and 2 degrees relative to each
//! other) and Box2D v3.2's contact recycling (`b2CollideTask`).
//!
//! A manifold depends only on where the two shapes are relative to each other. While that has
//! hardly changed since the manifold was computed, it is kept: each point's two surface points
//! (one on each shape, along the normal) are carried along with their bodies and the
//! separation is measured between them at the current poses. The narrow phase runs again once
//! some point of one shape has moved, relative to the other shape, by as much as the world's
//! `contact_reuse_distance` against a static body (1 mm by default, a fifth of the linear
//! slop) or `moving_contact_reuse_distance` between moving bodies (Box2D's 0.05 m; 0.02 m,
//! the speculative distance, for a manifold without points) since it last ran.
//!
//! Between two moving bodies the kept manifold also keeps its normal and its anchors (where
//! the solver pushes, relative to each body's centre of mass, in world axes), as Box2D's
//! recycled contacts do and as every sub-step of a step does. Anchors that followed the bodies
//! would move each box's push point with its neighbour's tilt; on compliant contacts that
//! feeds a lean: the 15-box stack at 60 Hz x 4 sub-steps (30 Hz contacts) leaned 0.56 m in
//! 20 s that way, and Box2D's with its recycling turned off falls (2.5 m in 20 s); with kept
//! anchors the top box stays within 1 mm (Box2D's, recycling on, within 1.4 cm). Against a
//! static body the normal turns with body A and the anchors follow the points, as a new
//! manifold's would (a foot rolling on the ground pushes where it touches).
//!
//! What this can miss, within that distance: a corner that came within the speculative
//! distance (0.02 m) since (against a static body it is still at least 0.019 m away; between
//! moving bodies touching elsewhere it may overlap by up to 0.03 m, as in Box2D), a point that
//! slid along a face by up to the distance (the separation of the pair is still exact on a flat
//! face), or a normal that turned with the other body by at most `distance / reach`. Box2D's
//! Card House stands with its 0.05 m between the cards and falls collided every millimetre.
//! Bodies at rest on each other (a lying ragdoll, a settled stack, a stance foot) keep their
//! manifolds step after step; moving ones are collided as before.

use glam::DVec2;

use super::Manifold;
use crate::math::Transform;

/// The geometry of a contact's manifold, fixed to its two bodies, and the relative pose it was
/// computed at.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairCache {
    /// Whether the rest holds the contact's current manifold.
    valid: bool,
    /// Body B's frame seen from body A's when the manifold was computed.
    relative: Transform,
    /// The normal in A's frame.
    normal: DVec2,
    /// Per point: its surface point on shape A in A's frame, and on shape B in B's frame (m).
    points: [[DVec2; 2]; 2],
}

impl Default for PairCache {
    fn default() -> Self {
        PairCache {
            valid: false,
            relative: Transform::IDENTITY,
            normal: DVec2::ZERO,
            points: [[DVec2::ZERO; 2]; 2],
        }
    }
}

impl PairCache {
    /// The manifold has changed outside the narrow phase (emptied): nothing to reuse.
    pub(crate) fn forget(&mut self) {
        self.valid = false;
    }

    /// Keeps `m`, just computed with body A at `xa` and B at `xb` (`relative` is
    /// `xa.inv_mul(xb)`, B's frame seen from A's).
    pub(crate) fn record(
        &mut self,
        m: &Manifold,
        xa: Transform,
        xb: Transform,
        relative: Transform,
    ) {
        self.valid = true;
        self.relative = relative;
        self.normal = xa.q.inv_rotate(m.normal);
        for (kept, p) in self.points.iter_mut().zip(m.points()) {
            let half = 0.5 * p.separation * m.normal;
            *kept = [xa.inv_apply(p.point - half), xb.inv_apply(p.point + half)];
        }
    }

    /// Whether the kept manifold still holds at the relative pose `relative` (B's frame seen
    /// from A's, `xa.inv_mul(xb)`): every point of
    /// the shape of smaller reach moved by less than `distance` (m), seen from the other body,
    /// since it was computed. `reach_a` and `reach_b` (m) bound how far each shape extends
    /// from its body's origin. Never, for a `distance` of 0.
    #[inline]
    pub(crate) fn holds(
        &self,
        relative: Transform,
        reach_a: f64,
        reach_b: f64,
        distance: f64,
    ) -> bool {
        if !self.valid {
            return false;
        }
        let (now, then) = (relative, self.relative);
        // Seen from A, B's origin is at `p`; seen from B, A's origin is at `-q^-1 p`.
        let (moved, reach) = if reach_b <= reach_a {
            (now.p - then.p, reach_b)
        } else {
            (then.q.inv_rotate(then.p) - now.q.inv_rotate(now.p), reach_a)
        };
        // A point at radius r from its origin moves by r |q_now - q_then| (the chord) when
        // turned from one rotation to the other; with the origin's move m, by at most
        // m + r chord, and (m + r chord)^2 <= 2 (m^2 + r^2 chord^2).
        let chord2 = (now.q.c - then.q.c).powi(2) + (now.q.s - then.q.s).powi(2);
        2.0 * (moved.length_squared() + reach * reach * chord2) < distance * distance
    }

    /// Rewrites every point and separation of `m` (which the cache holds) for body A at `xa`
    /// and B at `xb`; ids and impulses stay. Given `centers` (the bodies' centres of mass, m),
    /// the normal turns with A and the anchors follow the points, as a new manifold's would;
    /// without, the normal and the anchors stay as the narrow phase left them.
    #[inline]
    pub(crate) fn refresh(
        &self,
        m: &mut Manifold,
        xa: Transform,
        xb: Transform,
        centers: Option<[DVec2; 2]>,
    ) {
        if centers.is_some() {
            m.normal = xa.q.rotate(self.normal);
        }
        let normal = m.normal;
        for (p, [on_a, on_b]) in m.points[..m.count].iter_mut().zip(self.points) {
            let (pa, pb) = (xa.apply(on_a), xb.apply(on_b));
            p.point = 0.5 * (pa + pb);
            p.separation = (pb - pa).dot(normal);
        }
        if let Some(centers) = centers {
            m.anchor_at(centers);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::manifold::collide;
    use crate::shape::{Core, Polygon};

    fn placed(core: &Core, xf: Transform) -> Core {
        match core {
            Core::Circle { center, radius } => Core::Circle {
                center: xf.apply(*center),
                radius: *radius,
            },
            Core::Polygon(p) => Core::Polygon(p.transformed(xf.p, xf.q)),
        }
    }

    fn manifold(a: &Core, xa: Transform, b: &Core, xb: Transform) -> Manifold {
        collide(&placed(a, xa), &placed(b, xb))
    }

    #[test]
    fn a_refreshed_manifold_is_the_recomputed_one_for_small_motions() {
        let ground = Core::Polygon(Polygon::make_box(5.0, 0.5).expect("box"));
        let block = Core::Polygon(Polygon::make_box(0.3, 0.2).expect("box"));
        let xa = Transform::new(DVec2::new(0.0, -0.5), 0.0);
        let start = Transform::new(DVec2::new(0.1, 0.198), 0.0);
        let m0 = manifold(&ground, xa, &block, start);
        assert_eq!(m0.count, 2);
        let mut cache = PairCache::default();
        cache.record(&m0, xa, start, xa.inv_mul(start));
        // Sink by 0.3 mm and slide by 0.2 mm, turning by 0.5 mrad: the kept manifold holds
        // (well under 1 mm for every point) and its separations are the recomputed ones.
        let moved = Transform::new(DVec2::new(0.1002, 0.1977), 0.0005);
        let reach = 0.37;
        assert!(cache.holds(xa.inv_mul(moved), 7.1, reach, 1e-3));
        let mut kept = m0;
        cache.refresh(&mut kept, xa, moved, Some([xa.p, moved.p]));
        let fresh = manifold(&ground, xa, &block, moved);
        assert_eq!(kept.count, fresh.count);
        assert!((kept.normal - fresh.normal).length() < 1e-12);
        for (k, f) in kept.points().iter().zip(fresh.points()) {
            assert_eq!(k.id, f.id);
            assert!((k.separation - f.separation).abs() < 1e-9, "{k:?} {f:?}");
            assert!((k.point - f.point).length() < 2e-4, "{k:?} {f:?}");
            assert_eq!(k.anchors, [k.point - xa.p, k.point - moved.p]);
        }
    }

    #[test]
    fn between_moving_bodies_the_normal_and_anchors_stay_and_separations_follow() {
        let lower = Core::Polygon(Polygon::make_box(0.5, 0.5).expect("box"));
        let upper = Core::Polygon(Polygon::make_box(0.5, 0.5).expect("box"));
        let xa = Transform::new(DVec2::ZERO, 0.0);
        let start = Transform::new(DVec2::new(0.02, 0.995), 0.0);
        let mut m0 = manifold(&lower, xa, &upper, start);
        m0.anchor_at([xa.p, start.p]);
        let mut cache = PairCache::default();
        cache.record(&m0, xa, start, xa.inv_mul(start));
        // The lower box tilts by 0.4 mrad and the upper one slides 0.2 mm on it.
        let (tilted, slid) = (
            Transform::new(DVec2::ZERO, 0.0004),
            Transform::new(DVec2::new(0.0202, 0.9951), 0.0004),
        );
        assert!(cache.holds(tilted.inv_mul(slid), 0.71, 0.71, 1e-3));
        let mut kept = m0;
        cache.refresh(&mut kept, tilted, slid, None);
        let fresh = manifold(&lower, tilted, &upper, slid);
        assert_eq!(kept.normal, m0.normal);
        assert!(
            (fresh.normal - m0.normal).length() > 3e-4,
            "the fresh normal turned"
        );
        for ((k, f), k0) in kept.points().iter().zip(fresh.points()).zip(m0.points()) {
            assert_eq!(k.anchors, k0.anchors);
            assert!((k.separation - f.separation).abs() < 1e-6, "{k:?} {f:?}");
        }
    }

    #[test]
    fn the_cache_lets_go_past_the_distance() {
        let ground = Core::Polygon(Polygon::make_box(5.0, 0.5).expect("box"));
        let ball = Core::Circle {
            center: DVec2::ZERO,
            radius: 0.1,
        };
        let xa = Transform::IDENTITY;
        let start = Transform::new(DVec2::new(0.0, 0.6), 0.0);
        let m0 = manifold(&ground, xa, &ball, start);
        let mut cache = PairCache::default();
        assert!(
            !cache.holds(xa.inv_mul(start), 7.1, 0.1, 1e-3),
            "empty cache"
        );
        cache.record(&m0, xa, start, xa.inv_mul(start));
        assert!(cache.holds(xa.inv_mul(start), 7.1, 0.1, 1e-3));
        assert!(
            !cache.holds(xa.inv_mul(start), 7.1, 0.1, 0.0),
            "distance 0: never"
        );
        // 0.6 mm sideways is held, 0.8 mm is not: the test is conservative by up to a factor
        // of the square root of 2.
        let slid = Transform::new(DVec2::new(0.0006, 0.6), 0.0);
        assert!(cache.holds(xa.inv_mul(slid), 7.1, 0.1, 1e-3));
        let slid = Transform::new(DVec2::new(0.0008, 0.6), 0.0);
        assert!(!cache.holds(xa.inv_mul(slid), 7.1, 0.1, 1e-3));
        // Turning the ball by 5 mrad moves its rim by 0.5 mm: still held; 15 mrad does not.
        let turned = |angle| Transform::new(DVec2::new(0.0, 0.6), angle);
        assert!(cache.holds(xa.inv_mul(turned(0.005)), 7.1, 0.1, 1e-3));
        assert!(!cache.holds(xa.inv_mul(turned(0.015)), 7.1, 0.1, 1e-3));
        // The ground turning about its origin under the ball: seen from the ground, the ball
        // moves by 0.6 m x the turn plus its own reach x the turn, 0.35 mm for 0.5 mrad (held)
        // and 1.4 mm for 2 mrad (not held).
        let tilted = |angle| Transform::new(DVec2::ZERO, angle);
        assert!(cache.holds(tilted(0.0005).inv_mul(start), 7.1, 0.1, 1e-3));
        assert!(!cache.holds(tilted(0.002).inv_mul(start), 7.1, 0.1, 1e-3));
        // Seen from the ball when the ground is the smaller: the ground's reach counts.
        assert!(!cache.holds(xa.inv_mul(turned(0.005)), 0.05, 0.1, 1e-3));
        cache.forget();
        assert!(!cache.holds(xa.inv_mul(start), 7.1, 0.1, 1e-3));
    }
}
