//! Collision detection: bounding boxes, the broad phase, contact manifolds, distance, time of
//! impact and ray casts.

pub(crate) mod broad_phase;
pub(crate) mod distance;
pub(crate) mod manifold;
pub(crate) mod ray;
pub(crate) mod reuse;
pub(crate) mod toi;
pub(crate) mod tree;

#[cfg(test)]
mod properties;

use glam::DVec2;

/// An axis-aligned bounding box (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner (m).
    pub min: DVec2,
    /// Upper corner (m).
    pub max: DVec2,
}

impl Aabb {
    /// A box from its corners (m).
    #[must_use]
    pub fn new(min: DVec2, max: DVec2) -> Aabb {
        Aabb { min, max }
    }

    /// Whether two boxes overlap (touching counts).
    #[must_use]
    #[inline]
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    /// Whether `other` lies inside this box (touching counts).
    #[must_use]
    #[inline]
    pub fn contains(&self, other: &Aabb) -> bool {
        self.min.x <= other.min.x
            && self.min.y <= other.min.y
            && other.max.x <= self.max.x
            && other.max.y <= self.max.y
    }

    /// Whether the box contains a point (m).
    #[must_use]
    pub fn contains_point(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The smallest box holding both.
    #[must_use]
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb::new(self.min.min(other.min), self.max.max(other.max))
    }

    /// The centre (m).
    #[must_use]
    #[inline]
    pub fn center(&self) -> DVec2 {
        0.5 * (self.min + self.max)
    }

    /// The box grown by `margin` (m) on every side, and then by `ahead` (m) on the sides it
    /// points to: `ahead.x > 0` moves the right side, `< 0` the left, and so on.
    #[must_use]
    pub fn enlarged(&self, margin: f64, ahead: DVec2) -> Aabb {
        let grown = self.expanded(margin);
        Aabb::new(
            grown.min + ahead.min(DVec2::ZERO),
            grown.max + ahead.max(DVec2::ZERO),
        )
    }

    /// The box grown by `margin` (m) on every side.
    #[must_use]
    pub fn expanded(&self, margin: f64) -> Aabb {
        Aabb::new(
            self.min - DVec2::splat(margin),
            self.max + DVec2::splat(margin),
        )
    }
}

/// One contact point of a manifold.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ManifoldPoint {
    /// World point midway between the surfaces (m).
    pub point: DVec2,
    /// Where the solver pushes on body A and on body B: the point relative to each body's
    /// centre of mass, in world axes (m). Set from `point` when the narrow phase ran; a kept
    /// manifold keeps them (see `collision::reuse`).
    pub anchors: [DVec2; 2],
    /// Signed distance between the surfaces (m): negative when overlapping.
    pub separation: f64,
    /// Feature id that keeps the point matched across steps for warm starting.
    pub id: u16,
    /// Normal impulse applied in the last sub-step (N s).
    pub normal_impulse: f64,
    /// Friction impulse applied in the last sub-step (N s).
    pub tangent_impulse: f64,
}

/// Up to two contact points sharing a normal that points from shape A to shape B.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Manifold {
    pub normal: DVec2,
    pub points: [ManifoldPoint; 2],
    pub count: usize,
}

impl Manifold {
    /// Empties the manifold: no points, a zero normal. (The points past the count are never
    /// read; `push` writes each point whole.)
    pub(crate) fn clear(&mut self) {
        self.count = 0;
        self.normal = DVec2::ZERO;
    }

    /// Sets every point's anchors from its `point` for bodies whose centres of mass are at
    /// `centers` (m).
    pub(crate) fn anchor_at(&mut self, centers: [DVec2; 2]) {
        for p in &mut self.points[..self.count] {
            p.anchors = centers.map(|center| p.point - center);
        }
    }

    pub(crate) fn push(&mut self, point: DVec2, separation: f64, id: u16) {
        if self.count < 2 {
            self.points[self.count] = ManifoldPoint {
                point,
                separation,
                id,
                ..ManifoldPoint::default()
            };
            self.count += 1;
        }
    }

    pub(crate) fn points(&self) -> &[ManifoldPoint] {
        &self.points[..self.count]
    }
}

#[inline]
pub(crate) fn make_id(a: usize, b: usize) -> u16 {
    ((a as u16 & 0xff) << 8) | (b as u16 & 0xff)
}
