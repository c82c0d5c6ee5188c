//! Convex polygons with an optional rounding radius.

use glam::DVec2;

use crate::error::PhysicsError;
use crate::math::{Rot, closest_on_segment, cross, right_perp};

/// The largest number of vertices a polygon may have.
pub const MAX_POLYGON_VERTICES: usize = 8;

/// A solid convex polygon, counter-clockwise, in its body's frame, optionally rounded.
///
/// Build it with [`Polygon::new`], [`Polygon::make_box`] or [`Polygon::make_offset_box`]; the
/// constructors reject degenerate input.
///
/// `repr(C)`: the vertex count, radius and vertices (what a bounding box reads) come first.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Polygon {
    pub(crate) count: usize,
    pub(crate) radius: f64,
    pub(crate) vertices: [DVec2; MAX_POLYGON_VERTICES],
    pub(crate) normals: [DVec2; MAX_POLYGON_VERTICES],
    pub(crate) centroid: DVec2,
}

/// The shortest edge a polygon may have (m): a tenth of a millimetre, so that cards 0.2 mm
/// thick can be made (`Polygon::make_box(0.0001, 0.2)`). Its normals, the separating-axis test
/// and the clipping stay exact in f64 far below it; what limits thin shapes in a simulation
/// is how far they move in a step, not their geometry: the speculative margin (0.02 m) is
/// larger than their thickness.
pub const MIN_EDGE_LENGTH: f64 = 1.0e-4;

impl Polygon {
    /// A convex polygon from 3 to 8 points (m, body frame) given in order around the boundary
    /// (either winding), rounded by `radius` (m, >= 0).
    ///
    /// Rejects fewer than 3 points, more than 8, non-finite numbers, points closer than
    /// [`MIN_EDGE_LENGTH`] (0.1 mm), collinear or reflex corners, and self-intersecting
    /// outlines.
    pub fn new(points: &[DVec2], radius: f64) -> Result<Polygon, PhysicsError> {
        let n = points.len();
        if n < 3 {
            return Err(PhysicsError::DegenerateShape(format!(
                "a polygon needs at least 3 points, got {n}"
            )));
        }
        if n > MAX_POLYGON_VERTICES {
            return Err(PhysicsError::DegenerateShape(format!(
                "a polygon has at most {MAX_POLYGON_VERTICES} points, got {n}"
            )));
        }
        if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(PhysicsError::DegenerateShape(
                "polygon points must be finite".into(),
            ));
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(PhysicsError::DegenerateShape(format!(
                "polygon radius must be finite and >= 0, got {radius}"
            )));
        }
        let mut v = [DVec2::ZERO; MAX_POLYGON_VERTICES];
        v[..n].copy_from_slice(points);
        // Winding from the signed area.
        let mut area2 = 0.0;
        for i in 0..n {
            area2 += cross(v[i], v[(i + 1) % n]);
        }
        if area2 < 0.0 {
            v[..n].reverse();
        }
        let mut total_turn = 0.0;
        for i in 0..n {
            let a = v[i];
            let b = v[(i + 1) % n];
            let c = v[(i + 2) % n];
            let e1 = b - a;
            let e2 = c - b;
            if e1.length() < MIN_EDGE_LENGTH {
                return Err(PhysicsError::DegenerateShape(format!(
                    "polygon points {i} and {} are closer than {MIN_EDGE_LENGTH} m",
                    (i + 1) % n
                )));
            }
            let turn = cross(e1, e2);
            // Reject collinear (within a relative tolerance) and reflex corners.
            if turn <= 1e-9 * e1.length() * e2.length() {
                return Err(PhysicsError::DegenerateShape(format!(
                    "polygon is not strictly convex at point {}: collinear, reflex or self-intersecting",
                    (i + 1) % n
                )));
            }
            total_turn += turn.atan2(e1.dot(e2));
        }
        // A convex simple outline turns exactly once; a star turns more often.
        if (total_turn - std::f64::consts::TAU).abs() > 1e-6 {
            return Err(PhysicsError::DegenerateShape(
                "polygon outline is self-intersecting".into(),
            ));
        }
        let mut normals = [DVec2::ZERO; MAX_POLYGON_VERTICES];
        for i in 0..n {
            normals[i] = right_perp(v[(i + 1) % n] - v[i]).normalize();
        }
        let centroid = polygon_centroid(&v[..n]);
        Ok(Polygon {
            vertices: v,
            normals,
            count: n,
            radius,
            centroid,
        })
    }

    /// A box centred on the body origin with half-widths `half_width`, `half_height` (m, > 0).
    pub fn make_box(half_width: f64, half_height: f64) -> Result<Polygon, PhysicsError> {
        Polygon::make_offset_box(half_width, half_height, DVec2::ZERO, 0.0)
    }

    /// A box with half-widths (m) centred at `center` (m, body frame) and rotated by
    /// `angle` (rad). Each side must be at least [`MIN_EDGE_LENGTH`] (0.1 mm) long.
    pub fn make_offset_box(
        half_width: f64,
        half_height: f64,
        center: DVec2,
        angle: f64,
    ) -> Result<Polygon, PhysicsError> {
        if !(half_width.is_finite()
            && half_height.is_finite()
            && half_width > 0.0
            && half_height > 0.0)
        {
            return Err(PhysicsError::DegenerateShape(format!(
                "box half-widths must be finite and > 0, got {half_width} x {half_height}"
            )));
        }
        if !(center.x.is_finite() && center.y.is_finite() && angle.is_finite()) {
            return Err(PhysicsError::DegenerateShape(
                "box centre and angle must be finite".into(),
            ));
        }
        let q = Rot::from_angle(angle);
        let corners = [
            DVec2::new(-half_width, -half_height),
            DVec2::new(half_width, -half_height),
            DVec2::new(half_width, half_height),
            DVec2::new(-half_width, half_height),
        ]
        .map(|p| q.rotate(p) + center);
        Polygon::new(&corners, 0.0)
    }

    /// The vertices (m, body frame), counter-clockwise.
    #[must_use]
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices[..self.count]
    }

    /// The outward edge normals (unit), edge `i` running from vertex `i` to `i + 1`.
    #[must_use]
    pub fn normals(&self) -> &[DVec2] {
        &self.normals[..self.count]
    }

    /// The rounding radius (m).
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The centroid of the core polygon (m, body frame).
    #[must_use]
    pub fn centroid(&self) -> DVec2 {
        self.centroid
    }

    /// A two-point "polygon" standing for a capsule or segment in the collision routines.
    pub(crate) fn from_segment(p1: DVec2, p2: DVec2, radius: f64) -> Polygon {
        let n = right_perp(p2 - p1).normalize_or_zero();
        let mut vertices = [DVec2::ZERO; MAX_POLYGON_VERTICES];
        let mut normals = [DVec2::ZERO; MAX_POLYGON_VERTICES];
        vertices[0] = p1;
        vertices[1] = p2;
        normals[0] = n;
        normals[1] = -n;
        Polygon {
            vertices,
            normals,
            count: 2,
            radius,
            centroid: 0.5 * (p1 + p2),
        }
    }

    /// Writes `self.transformed(p, q)` into `out`, a polygon with as many vertices.
    pub(crate) fn transform_into(&self, out: &mut Polygon, p: DVec2, q: Rot) {
        let n = self.count;
        for ((w, nw), (v, nv)) in out.vertices[..n]
            .iter_mut()
            .zip(&mut out.normals[..n])
            .zip(self.vertices[..n].iter().zip(&self.normals[..n]))
        {
            *w = q.rotate(*v) + p;
            *nw = q.rotate(*nv);
        }
        out.radius = self.radius;
        out.centroid = q.rotate(self.centroid) + p;
    }

    /// This polygon moved by a transform.
    #[must_use]
    pub(crate) fn transformed(&self, p: DVec2, q: Rot) -> Polygon {
        let mut out = *self;
        self.transform_into(&mut out, p, q);
        out
    }

    /// Distance (m) from a point (polygon frame) to the core (0 inside). Ignores the radius.
    pub(crate) fn core_distance_to(&self, p: DVec2) -> f64 {
        let n = self.count;
        if n >= 3 && (0..n).all(|i| self.normals[i].dot(p - self.vertices[i]) <= 0.0) {
            return 0.0;
        }
        let mut best = f64::MAX;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[if i + 1 < n { i + 1 } else { 0 }];
            best = best.min((p - closest_on_segment(p, a, b)).length());
        }
        best
    }
}

fn polygon_centroid(v: &[DVec2]) -> DVec2 {
    let origin = v[0];
    let mut c = DVec2::ZERO;
    let mut area = 0.0;
    for i in 1..v.len() - 1 {
        let e1 = v[i] - origin;
        let e2 = v[i + 1] - origin;
        let a = 0.5 * cross(e1, e2);
        c += a * (e1 + e2) / 3.0;
        area += a;
    }
    origin + c / area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_degenerate_polygons() {
        let collinear = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0)];
        assert!(Polygon::new(&collinear, 0.0).is_err());
        let two = [DVec2::ZERO, DVec2::X];
        assert!(Polygon::new(&two, 0.0).is_err());
        // A bow tie crosses itself.
        let bow = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ];
        assert!(Polygon::new(&bow, 0.0).is_err());
        // A pentagram turns consistently but twice around.
        let star: Vec<DVec2> = (0..5)
            .map(|i| {
                let a = i as f64 * 2.0 * std::f64::consts::TAU / 5.0;
                DVec2::new(a.cos(), a.sin())
            })
            .collect();
        assert!(Polygon::new(&star, 0.0).is_err());
        let nan = [DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)];
        assert!(Polygon::new(&nan, 0.0).is_err());
        assert!(Polygon::make_box(0.0, 1.0).is_err());
    }

    #[test]
    fn clockwise_input_is_reordered() {
        let cw = [
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 0.0),
        ];
        let p = Polygon::new(&cw, 0.0).expect("valid triangle");
        for i in 0..3 {
            let e = p.vertices[(i + 1) % 3] - p.vertices[i];
            assert!(cross(e, p.vertices[(i + 2) % 3] - p.vertices[i]) > 0.0);
        }
    }
}
