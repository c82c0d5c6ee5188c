//! Property tests of the collision routines against a brute-force signed distance.
//!
//! For convex (rounded) shapes the signed distance is the largest gap over all directions d:
//! `min_b d.b - max_a d.a - r_a - r_b` (negative while overlapping: minus the penetration
//! depth). Sampling 7200 directions gives it to about 1e-7 m for these sizes.

use glam::DVec2;
use proptest::prelude::*;

use super::manifold::collide;
use crate::constants::{LINEAR_SLOP, SPECULATIVE_DISTANCE};
use crate::math::Rot;
use crate::shape::{Capsule, Circle, Core, Polygon, Shape};

fn support(core: &Core, d: DVec2) -> (f64, f64) {
    match core {
        Core::Circle { center, radius } => (center.dot(d), *radius),
        Core::Polygon(p) => (
            p.vertices[..p.count]
                .iter()
                .map(|v| v.dot(d))
                .fold(f64::NEG_INFINITY, f64::max),
            p.radius,
        ),
    }
}

/// The gap between `a` and `b` along unit `d` (m).
fn gap(a: &Core, b: &Core, d: DVec2) -> f64 {
    let (max_a, ra) = support(a, d);
    let (neg_min_b, rb) = support(b, -d);
    -neg_min_b - max_a - ra - rb
}

fn signed_distance(a: &Core, b: &Core) -> f64 {
    (0..7200)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 7200.0;
            gap(a, b, DVec2::new(t.cos(), t.sin()))
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.05..1.0f64).prop_map(|r| Shape::Circle(Circle {
            center: DVec2::ZERO,
            radius: r
        })),
        (0.1..2.0f64, 0.02..0.5f64).prop_map(|(l, r)| Shape::Capsule(Capsule {
            center1: DVec2::new(-0.5 * l, 0.0),
            center2: DVec2::new(0.5 * l, 0.0),
            radius: r,
        })),
        (0.05..1.0f64, 0.05..1.0f64)
            .prop_map(|(w, h)| Shape::Polygon(Polygon::make_box(w, h).expect("box"))),
        (3usize..=8, 0.1..1.0f64, 0.0..0.1f64, 0.0..1.0f64).prop_map(|(n, size, radius, phase)| {
            let points: Vec<DVec2> = (0..n)
                .map(|i| {
                    let t = (i as f64 + phase) * std::f64::consts::TAU / n as f64;
                    size * DVec2::new(t.cos(), t.sin())
                })
                .collect();
            Shape::Polygon(Polygon::new(&points, radius).expect("regular polygon"))
        }),
    ]
}

fn placed(shape: &Shape, p: DVec2, angle: f64) -> Core {
    crate::collision::toi::place(&shape.core(), p, Rot::from_angle(angle))
}

fn pose() -> impl Strategy<Value = (DVec2, f64)> {
    ((-2.0..2.0f64, -2.0..2.0f64), -3.2..3.2f64).prop_map(|((x, y), a)| (DVec2::new(x, y), a))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn manifolds_agree_with_the_brute_force_distance(
        sa in shape(), sb in shape(), (pa, qa) in pose(), (pb, qb) in pose(),
    ) {
        let (a, b) = (placed(&sa, pa, qa), placed(&sb, pb, qb));
        let truth = signed_distance(&a, &b);
        let m = collide(&a, &b);
        if m.count > 0 {
            prop_assert!((m.normal.length() - 1.0).abs() < 1e-9, "normal {:?}", m.normal);
            let deepest = m.points[..m.count].iter().map(|p| p.separation).fold(f64::INFINITY, f64::min);
            // The deepest point is the true distance, give or take the reference-face choice:
            // as Box2D, polygon pairs keep shape A's face unless B's axis is better by more
            // than a tenth of the linear slop, so a point may be up to that much deeper.
            let face_tolerance = 0.1 * LINEAR_SLOP + 1e-6;
            prop_assert!(deepest >= truth - face_tolerance, "deepest {deepest} below the true {truth}");
            prop_assert!(deepest <= truth + 1e-3, "deepest {deepest} above the true {truth}");
            // The normal is (within that tolerance) the best separating direction.
            let along = gap(&a, &b, m.normal);
            prop_assert!(along >= truth - face_tolerance, "gap along the normal {along}, true {truth}");
        }
        if truth < SPECULATIVE_DISTANCE - 1e-3 {
            prop_assert!(m.count > 0, "touching (distance {truth}) but no points");
        }
        if truth > SPECULATIVE_DISTANCE + 1e-6 {
            prop_assert_eq!(m.count, 0, "points at distance {}", truth);
        }
    }

    #[test]
    fn swapped_pairs_agree(
        sa in shape(), sb in shape(), (pa, qa) in pose(), (pb, qb) in pose(),
    ) {
        let (a, b) = (placed(&sa, pa, qa), placed(&sb, pb, qb));
        let (ab, ba) = (collide(&a, &b), collide(&b, &a));
        prop_assert_eq!(ab.count > 0, ba.count > 0);
        if ab.count > 0 {
            let deepest = |m: &super::Manifold| m.points[..m.count].iter().map(|p| p.separation).fold(f64::INFINITY, f64::min);
            // Within the reference-face tolerance of each side (see above).
            prop_assert!((deepest(&ab) - deepest(&ba)).abs() <= 0.2 * LINEAR_SLOP + 1e-6, "{} vs {}", deepest(&ab), deepest(&ba));
        }
    }
}
