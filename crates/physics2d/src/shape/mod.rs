//! Shapes: geometry, mass properties, bounding boxes and ray casts.
//!
//! Every shape is stored in its body's frame (m). Internally capsules and segments are
//! two-point rounded polygons, so the collision routines need only circle and polygon cases.

mod polygon;
pub(crate) mod store;

use glam::DVec2;

pub use polygon::{MAX_POLYGON_VERTICES, MIN_EDGE_LENGTH, Polygon};

use crate::collision::Aabb;
use crate::error::PhysicsError;
use crate::math::{Transform, cross};

/// A solid circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre (m, body frame).
    pub center: DVec2,
    /// Radius (m, > 0).
    pub radius: f64,
}

/// A solid capsule: the points within `radius` of the segment `center1`-`center2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// First end-cap centre (m, body frame).
    pub center1: DVec2,
    /// Second end-cap centre (m, body frame).
    pub center2: DVec2,
    /// Radius (m, > 0).
    pub radius: f64,
}

/// A two-sided line segment with no area (and so no mass): for static terrain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// First end point (m, body frame).
    pub point1: DVec2,
    /// Second end point (m, body frame).
    pub point2: DVec2,
}

/// The geometry of a shape.
// Polygons are stored inline (up to 8 vertices): shapes are copied into the narrow phase and a
// box would cost an indirection per pair.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A circle.
    Circle(Circle),
    /// A capsule.
    Capsule(Capsule),
    /// A convex polygon.
    Polygon(Polygon),
    /// A segment (terrain).
    Segment(Segment),
}

/// Which shapes may collide: Box2D's category, mask and group rules.
///
/// Two shapes collide when they share a non-zero `group` that is positive; never when they share
/// a negative one; otherwise when each one's category is in the other's mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Filter {
    /// The categories this shape belongs to (bit set).
    pub category_bits: u64,
    /// The categories this shape collides with (bit set).
    pub mask_bits: u64,
    /// Shapes with the same negative group never collide, with the same positive group always.
    pub group: i32,
}

impl Default for Filter {
    fn default() -> Self {
        Filter {
            category_bits: 1,
            mask_bits: u64::MAX,
            group: 0,
        }
    }
}

impl Filter {
    /// Whether shapes with these two filters may collide.
    #[must_use]
    pub fn should_collide(&self, other: &Filter) -> bool {
        if self.group == other.group && self.group != 0 {
            return self.group > 0;
        }
        (self.category_bits & other.mask_bits) != 0 && (other.category_bits & self.mask_bits) != 0
    }
}

/// Material and filtering of a shape; the geometry is passed beside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeDef {
    /// Coulomb friction coefficient (dimensionless, >= 0); mixed by geometric mean.
    pub friction: f64,
    /// Coefficient of restitution (dimensionless, 0..=1); mixed by maximum.
    pub restitution: f64,
    /// Density (kg/m^2, >= 0): the body's mass and inertia are summed from its shapes.
    pub density: f64,
    /// Collision filter.
    pub filter: Filter,
    /// A number for the user, returned in queries and contact reports.
    pub user_data: u64,
}

impl Default for ShapeDef {
    fn default() -> Self {
        ShapeDef {
            friction: 0.6,
            restitution: 0.0,
            density: 1.0,
            filter: Filter::default(),
            user_data: 0,
        }
    }
}

/// Mass, centre of mass and rotational inertia.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MassData {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m, body frame).
    pub center: DVec2,
    /// Rotational inertia about the centre of mass (kg m^2).
    pub inertia: f64,
}

/// The collision form of a shape: a circle or a (possibly two-point, rounded) polygon.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub(crate) enum Core {
    Circle { center: DVec2, radius: f64 },
    Polygon(Polygon),
}

impl Core {
    /// The largest distance from the frame's origin to a point of the shape (m), rounding
    /// radius included.
    pub(crate) fn reach(&self) -> f64 {
        match self {
            Core::Circle { center, radius } => center.length() + radius,
            Core::Polygon(p) => {
                let far = p.vertices[..p.count]
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f64::max);
                far + p.radius
            }
        }
    }

    /// The bounding box of the core placed by `xf`, rounding radius included.
    #[inline]
    pub(crate) fn aabb(&self, xf: Transform) -> Aabb {
        match self {
            Core::Circle { center, radius } => {
                let c = xf.apply(*center);
                Aabb::new(c - DVec2::splat(*radius), c + DVec2::splat(*radius))
            }
            Core::Polygon(p) => {
                let mut lo = xf.apply(p.vertices[0]);
                let mut hi = lo;
                for v in &p.vertices[1..p.count] {
                    let w = xf.apply(*v);
                    lo = lo.min(w);
                    hi = hi.max(w);
                }
                let r = DVec2::splat(p.radius);
                Aabb::new(lo - r, hi + r)
            }
        }
    }
}

impl Shape {
    /// Checks the geometry; returns an error naming what is degenerate.
    pub(crate) fn validate(&self) -> Result<(), PhysicsError> {
        let fin = |v: DVec2| v.x.is_finite() && v.y.is_finite();
        match self {
            Shape::Circle(c) => {
                if !(fin(c.center) && c.radius.is_finite() && c.radius > 0.0) {
                    return Err(PhysicsError::DegenerateShape(format!(
                        "circle needs a finite centre and a radius > 0, got radius {}",
                        c.radius
                    )));
                }
            }
            Shape::Capsule(c) => {
                if !(fin(c.center1) && fin(c.center2) && c.radius.is_finite() && c.radius > 0.0) {
                    return Err(PhysicsError::DegenerateShape(format!(
                        "capsule needs finite centres and a radius > 0, got radius {}",
                        c.radius
                    )));
                }
                if (c.center2 - c.center1).length() < crate::constants::LINEAR_SLOP {
                    return Err(PhysicsError::DegenerateShape(
                        "capsule centres coincide: use a circle".into(),
                    ));
                }
            }
            Shape::Segment(s) => {
                if !fin(s.point1) || !fin(s.point2) {
                    return Err(PhysicsError::DegenerateShape(
                        "segment points must be finite".into(),
                    ));
                }
                if (s.point2 - s.point1).length() < crate::constants::LINEAR_SLOP {
                    return Err(PhysicsError::DegenerateShape(
                        "segment is shorter than the linear slop (0.005 m)".into(),
                    ));
                }
            }
            // Polygons are validated by their constructors.
            Shape::Polygon(_) => {}
        }
        Ok(())
    }

    pub(crate) fn core(&self) -> Core {
        match *self {
            Shape::Circle(c) => Core::Circle {
                center: c.center,
                radius: c.radius,
            },
            Shape::Capsule(c) => {
                Core::Polygon(Polygon::from_segment(c.center1, c.center2, c.radius))
            }
            Shape::Segment(s) => Core::Polygon(Polygon::from_segment(s.point1, s.point2, 0.0)),
            Shape::Polygon(p) => Core::Polygon(p),
        }
    }

    /// Mass properties for a density (kg/m^2).
    #[must_use]
    pub fn mass_data(&self, density: f64) -> MassData {
        match *self {
            Shape::Circle(c) => {
                let mass = density * std::f64::consts::PI * c.radius * c.radius;
                MassData {
                    mass,
                    center: c.center,
                    inertia: 0.5 * mass * c.radius * c.radius,
                }
            }
            Shape::Capsule(c) => {
                let r = c.radius;
                let length = (c.center2 - c.center1).length();
                let box_mass = density * 2.0 * r * length;
                let circle_mass = density * std::f64::consts::PI * r * r;
                // Two half discs whose centroids sit 4r/(3 pi) beyond the segment ends.
                let lc = 4.0 * r / (3.0 * std::f64::consts::PI);
                let h = 0.5 * length;
                let circle_inertia = circle_mass * (0.5 * r * r + h * h + 2.0 * h * lc);
                let box_inertia = box_mass * (4.0 * r * r + length * length) / 12.0;
                MassData {
                    mass: box_mass + circle_mass,
                    center: 0.5 * (c.center1 + c.center2),
                    inertia: circle_inertia + box_inertia,
                }
            }
            Shape::Segment(s) => MassData {
                mass: 0.0,
                center: 0.5 * (s.point1 + s.point2),
                inertia: 0.0,
            },
            Shape::Polygon(p) => polygon_mass(&p, density),
        }
    }

    /// The bounding box of the shape placed by `xf`.
    #[must_use]
    pub fn aabb(&self, xf: Transform) -> Aabb {
        self.core().aabb(xf)
    }

    /// Whether a point (m, body frame) lies inside or on the shape. Segments contain no point.
    #[must_use]
    pub fn contains_local_point(&self, p: DVec2) -> bool {
        match self.core() {
            Core::Circle { center, radius } => (p - center).length_squared() <= radius * radius,
            Core::Polygon(poly) => {
                if poly.count == 2 && poly.radius == 0.0 {
                    return false;
                }
                poly.core_distance_to(p) <= poly.radius
            }
        }
    }

    /// Smallest extent (m): a fast body moving further than half of this in a step is swept.
    pub(crate) fn min_extent(&self) -> f64 {
        match *self {
            Shape::Circle(c) => c.radius,
            Shape::Capsule(c) => c.radius,
            Shape::Segment(_) => 0.0,
            Shape::Polygon(p) => {
                let mut m = f64::MAX;
                for i in 0..p.count {
                    m = m.min(p.normals[i].dot(p.vertices[i] - p.centroid));
                }
                m + p.radius
            }
        }
    }

    /// Largest distance (m) from `center` (body frame) to any point of the shape.
    pub(crate) fn max_extent(&self, center: DVec2) -> f64 {
        match self.core() {
            Core::Circle { center: c, radius } => (c - center).length() + radius,
            Core::Polygon(p) => {
                p.vertices[..p.count]
                    .iter()
                    .map(|v| (*v - center).length())
                    .fold(0.0, f64::max)
                    + p.radius
            }
        }
    }
}

fn polygon_mass(p: &Polygon, density: f64) -> MassData {
    // Rounded polygons: push each edge out by the radius, as Box2D approximates.
    let n = p.count;
    let mut verts = [DVec2::ZERO; MAX_POLYGON_VERTICES];
    if p.radius > 0.0 {
        let sqrt2 = std::f64::consts::SQRT_2;
        for (i, v) in verts[..n].iter_mut().enumerate() {
            let j = if i == 0 { n - 1 } else { i - 1 };
            let mid = (p.normals[j] + p.normals[i]).normalize_or_zero();
            *v = p.vertices[i] + sqrt2 * p.radius * mid;
        }
    } else {
        verts[..n].copy_from_slice(&p.vertices[..n]);
    }
    let origin = verts[0];
    let mut area = 0.0;
    let mut center = DVec2::ZERO;
    let mut inertia = 0.0;
    for i in 1..n - 1 {
        let e1 = verts[i] - origin;
        let e2 = verts[i + 1] - origin;
        let d = cross(e1, e2);
        let tri_area = 0.5 * d;
        area += tri_area;
        center += tri_area * (e1 + e2) / 3.0;
        let intx2 = e1.x * e1.x + e2.x * e1.x + e2.x * e2.x;
        let inty2 = e1.y * e1.y + e2.y * e1.y + e2.y * e2.y;
        inertia += (0.25 / 3.0) * d * (intx2 + inty2);
    }
    let mass = density * area;
    let c = center / area;
    // Inertia about `origin`, shifted to the centre of mass.
    let inertia_com = density * inertia - mass * c.length_squared();
    MassData {
        mass,
        center: origin + c,
        inertia: inertia_com,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_mass_matches_closed_form() {
        let b = Shape::Polygon(
            Polygon::make_offset_box(1.0, 0.5, DVec2::new(2.0, 1.0), 0.3).expect("box"),
        );
        let md = b.mass_data(2.0);
        assert!((md.mass - 4.0).abs() < 1e-12);
        assert!((md.center - DVec2::new(2.0, 1.0)).length() < 1e-12);
        let expected = 4.0 * (4.0 + 1.0) / 12.0;
        assert!((md.inertia - expected).abs() < 1e-12, "{}", md.inertia);
    }

    #[test]
    fn capsule_mass_is_box_plus_disc() {
        let c = Shape::Capsule(Capsule {
            center1: DVec2::new(-0.5, 0.0),
            center2: DVec2::new(0.5, 0.0),
            radius: 0.1,
        });
        let md = c.mass_data(1.0);
        let area = 0.2 + std::f64::consts::PI * 0.01;
        assert!((md.mass - area).abs() < 1e-12);
        assert!(md.inertia > 0.2 * 1.0 / 12.0);
    }

    #[test]
    fn filter_rules() {
        let a = Filter {
            group: -1,
            ..Filter::default()
        };
        assert!(!a.should_collide(&a));
        let b = Filter {
            category_bits: 2,
            mask_bits: 1,
            group: 0,
        };
        let c = Filter {
            category_bits: 1,
            mask_bits: 2,
            group: 0,
        };
        assert!(!b.should_collide(&b));
        assert!(b.should_collide(&c));
    }
}
