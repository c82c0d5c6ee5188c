//! Closest points between segments and between convex cores.

use glam::DVec2;

use crate::math::closest_on_segment;
use crate::shape::Core;

/// Closest points of two segments `p1`-`q1` and `p2`-`q2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SegmentDistance {
    pub fraction1: f64,
    pub fraction2: f64,
    pub distance_squared: f64,
}

/// Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
pub(crate) fn segment_distance(p1: DVec2, q1: DVec2, p2: DVec2, q2: DVec2) -> SegmentDistance {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let dd1 = d1.dot(d1);
    let dd2 = d2.dot(d2);
    let rd1 = r.dot(d1);
    let rd2 = r.dot(d2);
    let eps_sqr = f64::EPSILON * f64::EPSILON;
    let (f1, f2);
    if dd1 < eps_sqr || dd2 < eps_sqr {
        if dd1 >= eps_sqr {
            f1 = (-rd1 / dd1).clamp(0.0, 1.0);
            f2 = 0.0;
        } else if dd2 >= eps_sqr {
            f1 = 0.0;
            f2 = (rd2 / dd2).clamp(0.0, 1.0);
        } else {
            f1 = 0.0;
            f2 = 0.0;
        }
    } else {
        let d12 = d1.dot(d2);
        let denom = dd1 * dd2 - d12 * d12;
        let mut a = 0.0;
        if denom != 0.0 {
            a = ((d12 * rd2 - rd1 * dd2) / denom).clamp(0.0, 1.0);
        }
        let mut b = (d12 * a + rd2) / dd2;
        if b < 0.0 {
            b = 0.0;
            a = (-rd1 / dd1).clamp(0.0, 1.0);
        } else if b > 1.0 {
            b = 1.0;
            a = ((d12 - rd1) / dd1).clamp(0.0, 1.0);
        }
        f1 = a;
        f2 = b;
    }
    let closest1 = p1 + f1 * d1;
    let closest2 = p2 + f2 * d2;
    SegmentDistance {
        fraction1: f1,
        fraction2: f2,
        distance_squared: closest1.distance_squared(closest2),
    }
}

/// Witness points and distance between two cores (world frame), radii included.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CoreDistance {
    /// Distance between the surfaces (m); negative values are clamped to `-radii` when the cores
    /// overlap (the cores themselves then have distance 0).
    pub distance: f64,
    /// Unit direction from A towards B (zero when the cores overlap).
    pub normal: DVec2,
}

fn core_points(core: &Core) -> (&[DVec2], f64) {
    match core {
        Core::Circle { center, radius } => (std::slice::from_ref(center), *radius),
        Core::Polygon(p) => (&p.vertices[..p.count], p.radius),
    }
}

fn cores_overlap(a: &[DVec2], b: &[DVec2]) -> bool {
    // Separating axis test over the edge normals of both point sets (counter-clockwise hulls);
    // a segment also tests its own direction.
    fn separated_by(a: &[DVec2], b: &[DVec2]) -> bool {
        let n = a.len();
        if n < 2 {
            return false;
        }
        let project = |axis: DVec2, origin: DVec2| {
            b.iter().fold((f64::MAX, f64::MIN), |(lo, hi), v| {
                let d = axis.dot(*v - origin);
                (lo.min(d), hi.max(d))
            })
        };
        let edges = if n == 2 { 1 } else { n };
        for i in 0..edges {
            let e = a[(i + 1) % n] - a[i];
            let (lo, hi) = project(DVec2::new(e.y, -e.x), a[i]);
            if lo > 0.0 || (n == 2 && hi < 0.0) {
                return true;
            }
        }
        if n == 2 {
            let e = a[1] - a[0];
            let (lo, hi) = project(e, a[0]);
            if hi < 0.0 || lo > e.dot(e) {
                return true;
            }
        }
        false
    }
    if a.len() == 1 && b.len() == 1 {
        return a[0] == b[0];
    }
    !(separated_by(a, b) || separated_by(b, a))
}

/// Distance between two cores already placed in world space.
pub(crate) fn core_distance(a: &Core, b: &Core) -> CoreDistance {
    let (pa, ra) = core_points(a);
    let (pb, rb) = core_points(b);
    if (pa.len() >= 2 || pb.len() >= 2) && cores_overlap(pa, pb) {
        return CoreDistance {
            distance: -(ra + rb),
            normal: DVec2::ZERO,
        };
    }
    let mut best = f64::MAX;
    let mut best_pair = (pa[0], pb[0]);
    let edges = |pts: &[DVec2]| -> usize {
        match pts.len() {
            1 => 0,
            2 => 1,
            n => n,
        }
    };
    // Vertex of B against the edges of A, and the reverse; point-point when both are points.
    let ea = edges(pa);
    let eb = edges(pb);
    if ea == 0 && eb == 0 {
        best = pa[0].distance_squared(pb[0]);
    }
    for i in 0..ea {
        let a0 = pa[i];
        let a1 = pa[(i + 1) % pa.len()];
        for v in pb {
            let c = closest_on_segment(*v, a0, a1);
            let d = c.distance_squared(*v);
            if d < best {
                best = d;
                best_pair = (c, *v);
            }
        }
    }
    for i in 0..eb {
        let b0 = pb[i];
        let b1 = pb[(i + 1) % pb.len()];
        for v in pa {
            let c = closest_on_segment(*v, b0, b1);
            let d = c.distance_squared(*v);
            if d < best {
                best = d;
                best_pair = (*v, c);
            }
        }
    }
    let d = best.sqrt();
    let normal = (best_pair.1 - best_pair.0).normalize_or_zero();
    CoreDistance {
        distance: d - ra - rb,
        normal,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Polygon;

    #[test]
    fn parallel_segments() {
        let r = segment_distance(
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.5, 1.0),
            DVec2::new(2.0, 1.0),
        );
        assert!((r.distance_squared - 1.0).abs() < 1e-12);
    }

    #[test]
    fn box_box_distance() {
        let a = Core::Polygon(Polygon::make_box(0.5, 0.5).expect("box"));
        let b = Core::Polygon(
            Polygon::make_box(0.5, 0.5)
                .expect("box")
                .transformed(DVec2::new(2.0, 0.0), crate::math::Rot::IDENTITY),
        );
        let d = core_distance(&a, &b);
        assert!((d.distance - 1.0).abs() < 1e-12);
        assert!((d.normal - DVec2::X).length() < 1e-12);
        let c = Core::Circle {
            center: DVec2::new(0.2, 0.1),
            radius: 0.1,
        };
        assert!(core_distance(&a, &c).distance < 0.0);
    }
}
