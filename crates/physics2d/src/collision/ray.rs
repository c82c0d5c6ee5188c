//! Ray casts against shape cores.

use glam::DVec2;

use crate::math::right_perp;
use crate::shape::{Core, Polygon};

/// Where a ray first meets a shape.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CoreRayHit {
    /// Fraction of the translation (0..=1).
    pub fraction: f64,
    /// Surface normal at the hit (unit, world).
    pub normal: DVec2,
}

fn ray_circle(o: DVec2, d: DVec2, c: DVec2, r: f64) -> Option<CoreRayHit> {
    // |o + t d - c|^2 = r^2, smallest t in [0, 1], origin outside.
    let s = o - c;
    let a = d.dot(d);
    if a <= 0.0 {
        return None;
    }
    let b = s.dot(d);
    let cc = s.dot(s) - r * r;
    if cc < 0.0 {
        return None;
    }
    let disc = b * b - a * cc;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    if !(0.0..=1.0).contains(&t) {
        return None;
    }
    let p = o + t * d;
    Some(CoreRayHit {
        fraction: t,
        normal: (p - c).normalize_or_zero(),
    })
}

/// Ray against a segment; one-sided segments are hit only from the side their normal faces.
fn ray_segment(o: DVec2, d: DVec2, p1: DVec2, p2: DVec2, one_sided: bool) -> Option<CoreRayHit> {
    let e = p2 - p1;
    let n = right_perp(e).normalize_or_zero();
    let denom = n.dot(d);
    if denom == 0.0 || (one_sided && denom > 0.0) {
        return None;
    }
    let t = n.dot(p1 - o) / denom;
    if !(0.0..=1.0).contains(&t) {
        return None;
    }
    let p = o + t * d;
    let s = (p - p1).dot(e) / e.dot(e);
    if !(0.0..=1.0).contains(&s) {
        return None;
    }
    Some(CoreRayHit {
        fraction: t,
        normal: if denom > 0.0 { -n } else { n },
    })
}

fn closer(a: Option<CoreRayHit>, b: Option<CoreRayHit>) -> Option<CoreRayHit> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.fraction < x.fraction { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

fn ray_polygon(o: DVec2, d: DVec2, p: &Polygon) -> Option<CoreRayHit> {
    let n = p.count;
    if p.radius == 0.0 {
        if n == 2 {
            return ray_segment(o, d, p.vertices[0], p.vertices[1], false);
        }
        // Cyrus-Beck clipping against the edge planes.
        let (mut lower, mut upper) = (0.0, 1.0);
        let mut index = None;
        for i in 0..n {
            let numerator = p.normals[i].dot(p.vertices[i] - o);
            let denominator = p.normals[i].dot(d);
            if denominator == 0.0 {
                if numerator < 0.0 {
                    return None;
                }
            } else if denominator < 0.0 && numerator < lower * denominator {
                lower = numerator / denominator;
                index = Some(i);
            } else if denominator > 0.0 && numerator < upper * denominator {
                upper = numerator / denominator;
            }
            if upper < lower {
                return None;
            }
        }
        return index.map(|i| CoreRayHit {
            fraction: lower,
            normal: p.normals[i],
        });
    }
    // Rounded: the offset edges and the vertex discs.
    let mut best = None;
    let edges = if n == 2 { 2 } else { n };
    for i in 0..edges {
        let a = p.vertices[i];
        let b = p.vertices[(i + 1) % n];
        let offset = p.radius * p.normals[i];
        best = closer(best, ray_segment(o, d, a + offset, b + offset, true));
    }
    for v in &p.vertices[..n] {
        best = closer(best, ray_circle(o, d, *v, p.radius));
    }
    best
}

/// Casts the ray `origin + t * translation`, t in [0, 1], against a core in world space.
pub(crate) fn ray_cast_core(core: &Core, origin: DVec2, translation: DVec2) -> Option<CoreRayHit> {
    match core {
        Core::Circle { center, radius } => ray_circle(origin, translation, *center, *radius),
        Core::Polygon(p) => ray_polygon(origin, translation, p),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_box_face() {
        let b = Core::Polygon(Polygon::make_box(0.5, 0.5).expect("box"));
        let hit = ray_cast_core(&b, DVec2::new(-2.0, 0.1), DVec2::new(4.0, 0.0)).expect("hit");
        assert!((hit.fraction - 0.375).abs() < 1e-12);
        assert!((hit.normal + DVec2::X).length() < 1e-12);
    }

    #[test]
    fn ray_hits_capsule_cap() {
        let c = Core::Polygon(Polygon::from_segment(
            DVec2::new(-1.0, 0.0),
            DVec2::new(1.0, 0.0),
            0.5,
        ));
        let hit = ray_cast_core(&c, DVec2::new(3.0, 0.0), DVec2::new(-3.0, 0.0)).expect("hit");
        assert!((hit.fraction - 0.5).abs() < 1e-12);
        let top = ray_cast_core(&c, DVec2::new(0.0, 2.0), DVec2::new(0.0, -2.0)).expect("hit");
        assert!((top.fraction - 0.75).abs() < 1e-12);
        assert!((top.normal - DVec2::Y).length() < 1e-12);
    }

    #[test]
    fn ray_misses_circle() {
        let c = Core::Circle {
            center: DVec2::ZERO,
            radius: 1.0,
        };
        assert!(ray_cast_core(&c, DVec2::new(-2.0, 1.5), DVec2::new(4.0, 0.0)).is_none());
    }
}
