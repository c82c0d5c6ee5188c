//! Contact manifolds for every pair of shape kinds, after Box2D v3's `manifold.c`.
//!
//! Capsules and segments are two-point rounded polygons, so three routines cover all pairs:
//! circle-circle, polygon-circle and polygon-polygon. Inputs are in world space; the normal
//! points from A to B; a point is kept while its separation is under the speculative distance.

use glam::DVec2;
use wide::f64x2;

use super::distance::segment_distance;
use super::{Manifold, make_id};
use crate::constants::{LINEAR_SLOP, SPECULATIVE_DISTANCE};
use crate::math::left_perp;
use crate::shape::{Core, Polygon};

/// The manifold of two cores in world space, normal from A to B.
#[cfg(test)]
pub(crate) fn collide(a: &Core, b: &Core) -> Manifold {
    let mut m = Manifold::default();
    collide_into(a, b, &mut m);
    m
}

/// `collide` written into `m` in place. (A manifold built on the stack and then copied into
/// its contact is written field by field and read back in 16-byte moves, which the store
/// buffer cannot forward: 7 % of a lying ragdoll's step. `Manifold::clear` writes only the
/// count and the normal.)
pub(crate) fn collide_into(a: &Core, b: &Core, m: &mut Manifold) {
    m.clear();
    match (a, b) {
        (
            Core::Circle {
                center: ca,
                radius: ra,
            },
            Core::Circle {
                center: cb,
                radius: rb,
            },
        ) => collide_circles(*ca, *ra, *cb, *rb, m),
        (Core::Polygon(pa), Core::Circle { center, radius }) => {
            collide_polygon_circle(pa, *center, *radius, m);
        }
        (Core::Circle { center, radius }, Core::Polygon(pb)) => {
            collide_polygon_circle(pb, *center, *radius, m);
            m.normal = -m.normal;
        }
        (Core::Polygon(pa), Core::Polygon(pb)) => collide_polygons(pa, pb, m),
    }
}

/// Writes into `m`, which holds no points yet.
fn collide_circles(ca: DVec2, ra: f64, cb: DVec2, rb: f64, m: &mut Manifold) {
    let d = cb - ca;
    let dist = d.length();
    let separation = dist - ra - rb;
    if separation > SPECULATIVE_DISTANCE {
        return;
    }
    let normal = if dist > f64::EPSILON {
        d / dist
    } else {
        DVec2::Y
    };
    let pa = ca + ra * normal;
    let pb = cb - rb * normal;
    m.normal = normal;
    m.push(0.5 * (pa + pb), separation, 0);
}

/// Writes into `m`, which holds no points yet.
fn collide_polygon_circle(poly: &Polygon, c: DVec2, radius: f64, m: &mut Manifold) {
    let n = poly.count;
    let mut normal_index = 0;
    let mut separation = f64::MIN;
    for i in 0..n {
        let s = poly.normals[i].dot(c - poly.vertices[i]);
        if s > separation {
            separation = s;
            normal_index = i;
        }
    }
    let total_radius = radius + poly.radius;
    if separation - total_radius > SPECULATIVE_DISTANCE {
        return;
    }
    let v1 = poly.vertices[normal_index];
    let v2 = poly.vertices[if normal_index + 1 < n {
        normal_index + 1
    } else {
        0
    }];
    let u1 = (c - v1).dot(v2 - v1);
    let u2 = (c - v2).dot(v1 - v2);
    let vertex_region = |v: DVec2, m: &mut Manifold| {
        let normal = (c - v).normalize_or_zero();
        let sep = (c - v).dot(normal);
        if sep - total_radius > SPECULATIVE_DISTANCE {
            return;
        }
        let ca = v + poly.radius * normal;
        let cb = c - radius * normal;
        m.normal = normal;
        m.push(0.5 * (ca + cb), (cb - ca).dot(normal), 0);
    };
    if u1 < 0.0 && separation > f64::EPSILON {
        vertex_region(v1, m);
    } else if u2 < 0.0 && separation > f64::EPSILON {
        vertex_region(v2, m);
    } else {
        let normal = poly.normals[normal_index];
        let ca = c + (poly.radius - (c - v1).dot(normal)) * normal;
        let cb = c - radius * normal;
        m.normal = normal;
        m.push(0.5 * (ca + cb), (cb - ca).dot(normal), 0);
    }
}

/// The edge of `p1` with the largest separation from `p2`, and that separation (m, cores only).
///
/// Two edges of `p1` at a time, one per lane of `f64x2`: each lane computes the scalar
/// `min_j n_i . (v_j - v_i)` operation for operation, and the edges are compared in order, the
/// first of equal separations winning. (One edge at a time, this search is an eighth of a
/// pyramid's step.) An odd count's last pair reads the zero padding past the last edge, and its second
/// lane is not compared.
fn find_max_separation(p1: &Polygon, p2: &Polygon) -> (usize, f64) {
    let mut best_index = 0;
    let mut max_separation = f64::MIN;
    let vertices = &p2.vertices[..p2.count];
    let mut i = 0;
    while i < p1.count {
        let (n0, n1) = (p1.normals[i], p1.normals[i + 1]);
        let (v0, v1) = (p1.vertices[i], p1.vertices[i + 1]);
        let (nx, ny) = (f64x2::from([n0.x, n1.x]), f64x2::from([n0.y, n1.y]));
        let (vx, vy) = (f64x2::from([v0.x, v1.x]), f64x2::from([v0.y, v1.y]));
        let mut si = f64x2::splat(f64::MAX);
        for v in vertices {
            let d = nx * (f64x2::splat(v.x) - vx) + ny * (f64x2::splat(v.y) - vy);
            // The scalar `min` (`minpd`: `d < si ? d : si`; the inputs are finite, and the sign
            // of a zero does not matter: the result is only compared).
            si = d.fast_min(si);
        }
        let [s0, s1] = si.to_array();
        if s0 > max_separation {
            max_separation = s0;
            best_index = i;
        }
        if s1 > max_separation && i + 1 < p1.count {
            max_separation = s1;
            best_index = i + 1;
        }
        i += 2;
    }
    (best_index, max_separation)
}

#[inline]
fn next(i: usize, count: usize) -> usize {
    if i + 1 < count { i + 1 } else { 0 }
}

/// Clips the incident edge against the reference edge's side planes (Box2D `b2ClipPolygons`).
/// Writes into `m`, which holds no points yet.
fn clip_polygons(
    a: &Polygon,
    b: &Polygon,
    edge_a: usize,
    edge_b: usize,
    flip: bool,
    m: &mut Manifold,
) {
    let (p1, p2, i11, i21) = if flip {
        (b, a, edge_b, edge_a)
    } else {
        (a, b, edge_a, edge_b)
    };
    let i12 = next(i11, p1.count);
    let i22 = next(i21, p2.count);
    let normal = p1.normals[i11];
    let v11 = p1.vertices[i11];
    let v12 = p1.vertices[i12];
    let v21 = p2.vertices[i21];
    let v22 = p2.vertices[i22];
    let tangent = left_perp(normal);
    let lower1 = 0.0;
    let upper1 = (v12 - v11).dot(tangent);
    // The incident edge runs against the tangent (counter-clockwise winding).
    let upper2 = (v21 - v11).dot(tangent);
    let lower2 = (v22 - v11).dot(tangent);
    let span = upper2 - lower2;
    let v_lower = if lower2 < lower1 && span > f64::EPSILON {
        v22.lerp(v21, (lower1 - lower2) / span)
    } else {
        v22
    };
    let v_upper = if upper2 > upper1 && span > f64::EPSILON {
        v22.lerp(v21, (upper1 - lower2) / span)
    } else {
        v21
    };
    let separation_lower = (v_lower - v11).dot(normal);
    let separation_upper = (v_upper - v11).dot(normal);
    // Contact points midway between the rounded surfaces.
    let v_lower = v_lower + 0.5 * (p1.radius - p2.radius - separation_lower) * normal;
    let v_upper = v_upper + 0.5 * (p1.radius - p2.radius - separation_upper) * normal;
    let radius = p1.radius + p2.radius;
    let keep = |m: &mut Manifold, p: DVec2, s: f64, id: u16| {
        if s <= SPECULATIVE_DISTANCE {
            m.push(p, s, id);
        }
    };
    if flip {
        m.normal = -normal;
        keep(m, v_upper, separation_upper - radius, make_id(i21, i12));
        keep(m, v_lower, separation_lower - radius, make_id(i22, i11));
    } else {
        m.normal = normal;
        keep(m, v_lower, separation_lower - radius, make_id(i11, i22));
        keep(m, v_upper, separation_upper - radius, make_id(i12, i21));
    }
}

/// Writes into `m`, which holds no points yet.
fn collide_polygons(a: &Polygon, b: &Polygon, m: &mut Manifold) {
    let (mut edge_a, separation_a) = find_max_separation(a, b);
    let (mut edge_b, separation_b) = find_max_separation(b, a);
    let radius = a.radius + b.radius;
    if separation_a > SPECULATIVE_DISTANCE + radius || separation_b > SPECULATIVE_DISTANCE + radius
    {
        return;
    }
    let flip;
    if separation_b > separation_a {
        flip = true;
        let search = b.normals[edge_b];
        edge_a = (0..a.count)
            .min_by(|&i, &j| {
                search
                    .dot(a.normals[i])
                    .total_cmp(&search.dot(a.normals[j]))
            })
            .unwrap_or(0);
    } else {
        flip = false;
        let search = a.normals[edge_a];
        edge_b = (0..b.count)
            .min_by(|&i, &j| {
                search
                    .dot(b.normals[i])
                    .total_cmp(&search.dot(b.normals[j]))
            })
            .unwrap_or(0);
    }
    // Cores apart: the closest features may be two vertices, whose normal is their join.
    if separation_a.max(separation_b) > 0.1 * LINEAR_SLOP {
        let i11 = edge_a;
        let i12 = next(edge_a, a.count);
        let i21 = edge_b;
        let i22 = next(edge_b, b.count);
        let v11 = a.vertices[i11];
        let v12 = a.vertices[i12];
        let v21 = b.vertices[i21];
        let v22 = b.vertices[i22];
        let r = segment_distance(v11, v12, v21, v22);
        let at_end = |f: f64| f == 0.0 || f == 1.0;
        if at_end(r.fraction1) && at_end(r.fraction2) {
            let (va, ia) = if r.fraction1 == 0.0 {
                (v11, i11)
            } else {
                (v12, i12)
            };
            let (vb, ib) = if r.fraction2 == 0.0 {
                (v21, i21)
            } else {
                (v22, i22)
            };
            let distance = r.distance_squared.sqrt();
            if distance > SPECULATIVE_DISTANCE + radius {
                return;
            }
            let normal = (vb - va).normalize_or_zero();
            let c1 = va + a.radius * normal;
            let c2 = vb - b.radius * normal;
            m.normal = normal;
            m.push(c1.lerp(c2, 0.5), distance - radius, make_id(ia, ib));
            return;
        }
    }
    clip_polygons(a, b, edge_a, edge_b, flip, m);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Rot;

    fn boxed(hx: f64, hy: f64, p: DVec2, angle: f64) -> Core {
        Core::Polygon(
            Polygon::make_box(hx, hy)
                .expect("box")
                .transformed(p, Rot::from_angle(angle)),
        )
    }

    #[test]
    fn box_resting_on_box_has_two_points() {
        let ground = boxed(5.0, 0.5, DVec2::new(0.0, -0.5), 0.0);
        let b = boxed(0.5, 0.5, DVec2::new(0.0, 0.49), 0.0);
        let m = collide(&ground, &b);
        assert_eq!(m.count, 2);
        assert!((m.normal - DVec2::Y).length() < 1e-12);
        for p in m.points() {
            assert!((p.separation + 0.01).abs() < 1e-12);
        }
    }

    /// Two 2 mm cards leaning on each other at 25 degrees, the top corner of one just inside the
    /// face of the other: the reference face is the one of larger separation (Box2D v3.2), the
    /// other card's face, even by much less than the linear slop. (Preferring A's face unless
    /// B's were 0.5 mm better, as Box2D v3.0 did, took the first card's own side as the normal:
    /// on Box2D's card house the manifolds then differed from Box2D's.)
    #[test]
    fn the_reference_face_is_the_one_of_larger_separation() {
        let lean = 25f64.to_radians();
        let a = Polygon::make_box(0.001, 0.2)
            .expect("card")
            .transformed(DVec2::ZERO, Rot::from_angle(-lean));
        let corner = Rot::from_angle(-lean).rotate(DVec2::new(0.001, 0.2));
        // The corner 0.2 mm inside card B's left face, 0.5 mm below B's top end.
        let on_b = DVec2::new(-0.001 + 0.0002, 0.1995);
        let center_b = corner - Rot::from_angle(lean).rotate(on_b);
        let b = Polygon::make_box(0.001, 0.2)
            .expect("card")
            .transformed(center_b, Rot::from_angle(lean));
        let (_, separation_a) = find_max_separation(&a, &b);
        let (edge_b, separation_b) = find_max_separation(&b, &a);
        eprintln!("separations: A's faces {separation_a}, B's faces {separation_b}");
        assert!(separation_b > separation_a && separation_b < separation_a + 0.1 * LINEAR_SLOP);
        let m = collide(&Core::Polygon(a), &Core::Polygon(b));
        assert!(m.count >= 1);
        assert!(
            (m.normal + b.normals[edge_b]).length() < 1e-12,
            "{:?}",
            m.normal
        );
        assert!((m.points()[0].separation + 0.0002).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn circle_on_segment() {
        let seg = Core::Polygon(Polygon::from_segment(
            DVec2::new(-1.0, 0.0),
            DVec2::new(1.0, 0.0),
            0.0,
        ));
        let c = Core::Circle {
            center: DVec2::new(0.2, 0.09),
            radius: 0.1,
        };
        let m = collide(&seg, &c);
        assert_eq!(m.count, 1);
        assert!((m.points[0].separation + 0.01).abs() < 1e-12);
        assert!((m.normal - DVec2::Y).length() < 1e-12);
        // Swapped order flips the normal.
        let m2 = collide(&c, &seg);
        assert!((m2.normal + DVec2::Y).length() < 1e-12);
    }

    #[test]
    fn capsules_crossing_corner_use_vertex_normal() {
        let a = Core::Polygon(Polygon::from_segment(
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            0.1,
        ));
        let b = Core::Polygon(Polygon::from_segment(
            DVec2::new(1.1, 0.1),
            DVec2::new(2.0, 1.0),
            0.1,
        ));
        let m = collide(&a, &b);
        assert_eq!(m.count, 1);
        let expected = DVec2::new(1.0, 1.0).normalize();
        assert!((m.normal - expected).length() < 1e-9, "{:?}", m.normal);
        let sep = 0.1 * std::f64::consts::SQRT_2 - 0.2;
        assert!((m.points[0].separation - sep).abs() < 1e-9);
    }

    #[test]
    fn far_apart_gives_nothing() {
        let a = boxed(0.5, 0.5, DVec2::ZERO, 0.0);
        let b = boxed(0.5, 0.5, DVec2::new(3.0, 0.0), 0.3);
        assert_eq!(collide(&a, &b).count, 0);
    }
}
