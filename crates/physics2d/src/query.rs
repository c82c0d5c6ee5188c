//! World queries: shapes at a point, shapes in a box, ray casts.
//!
//! Queries test every live shape's bounding box at its body's current transform (linear in the
//! number of shapes: picking and ray casts are rare next to stepping), then the exact geometry.

use glam::DVec2;

use crate::collision::Aabb;
use crate::collision::ray::ray_cast_core;
use crate::collision::toi::place;
use crate::error::{PhysicsError, check_vec};
use crate::id::ShapeId;
use crate::shape::Filter;
use crate::world::World;

/// The first shape a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// The shape hit.
    pub shape: ShapeId,
    /// The world point hit (m).
    pub point: DVec2,
    /// Surface normal there (unit).
    pub normal: DVec2,
    /// Fraction of the translation travelled (0..=1).
    pub fraction: f64,
}

impl World {
    fn exact_aabb(&self, shape: u32) -> Aabb {
        let s = &self.shapes[shape as usize];
        s.core.aabb(self.bodies[s.body as usize].transform())
    }

    fn candidates(&self, aabb: &Aabb) -> Vec<u32> {
        let mut out: Vec<u32> = (0..self.shapes.len() as u32)
            .filter(|&i| self.shapes[i as usize].alive && self.exact_aabb(i).overlaps(aabb))
            .collect();
        out.sort_unstable();
        out
    }

    /// Every shape whose box overlaps `aabb` (m), in slot order.
    pub fn query_aabb(&self, aabb: Aabb) -> Result<Vec<ShapeId>, PhysicsError> {
        check_vec("aabb min", aabb.min)?;
        check_vec("aabb max", aabb.max)?;
        Ok(self
            .candidates(&aabb)
            .into_iter()
            .map(|i| self.shape_id(i))
            .collect())
    }

    /// Every shape containing the world point `p` (m), in slot order. Segments contain no point.
    pub fn shapes_at_point(&self, p: DVec2) -> Result<Vec<ShapeId>, PhysicsError> {
        check_vec("point", p)?;
        let aabb = Aabb::new(p, p);
        Ok(self
            .candidates(&aabb)
            .into_iter()
            .filter(|&i| {
                let s = &self.shapes[i as usize];
                let local = self.bodies[s.body as usize].transform().inv_apply(p);
                s.geometry.contains_local_point(local)
            })
            .map(|i| self.shape_id(i))
            .collect())
    }

    /// The first shape hit by the segment from `origin` (m) along `translation` (m) whose
    /// filter collides with `filter`.
    pub fn cast_ray(
        &self,
        origin: DVec2,
        translation: DVec2,
        filter: Filter,
    ) -> Result<Option<RayHit>, PhysicsError> {
        check_vec("ray origin", origin)?;
        check_vec("ray translation", translation)?;
        let end = origin + translation;
        let aabb = Aabb::new(origin.min(end), origin.max(end));
        let mut best: Option<RayHit> = None;
        for i in self.candidates(&aabb) {
            let s = &self.shapes[i as usize];
            if !filter.should_collide(&s.filter) {
                continue;
            }
            let xf = self.bodies[s.body as usize].transform();
            let core = place(&s.core, xf.p, xf.q);
            if let Some(hit) = ray_cast_core(&core, origin, translation)
                && best.is_none_or(|b| hit.fraction < b.fraction)
            {
                best = Some(RayHit {
                    shape: self.shape_id(i),
                    point: origin + hit.fraction * translation,
                    normal: hit.normal,
                    fraction: hit.fraction,
                });
            }
        }
        Ok(best)
    }
}
