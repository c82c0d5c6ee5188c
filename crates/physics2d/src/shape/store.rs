//! The shape half of the world's API: creating, destroying and reading shapes.

use glam::DVec2;

use super::{Core, Filter, Segment, Shape, ShapeDef};
use crate::body::BodyType;
use crate::collision::Aabb;
use crate::error::{PhysicsError, check_non_negative};
use crate::id::{BodyId, ShapeId};
use crate::math::cross;
use crate::world::World;

/// A shape's bookkeeping. `repr(C)` and aligned to a cache line, in this order: what the
/// collide stage reads of every shape every step comes first: what each contact reads of its
/// shapes (body, box, reach) in the first cache line, then the core the boxes are refreshed
/// from; the user's geometry and settings come last. (In the compiler's own order the boxes
/// ended up 900 bytes from the liveness flag: three cache misses per shape; with the box
/// across the first line's end and the reach after the cores, two per contact's shape.)
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct ShapeRecord {
    pub alive: bool,
    /// Whether `world` is up to date with the body's transform.
    pub placed: bool,
    pub body: u32,
    /// World bounding box, grown by the speculative distance (m).
    pub aabb: Aabb,
    /// How far the shape reaches from its body's origin (m), for manifold reuse.
    pub reach: f64,
    /// The broad phase's box (m): `aabb` grown by `constants::AABB_MARGIN`, and ahead along the
    /// shape's motion (`constants::AABB_PREDICTION`), when it was last refreshed (equal to
    /// `aabb` for static shapes); it contains `aabb`.
    pub fat_aabb: Aabb,
    /// The collision form, in the body frame.
    pub core: Core,
    /// `core` placed by the body's transform, for the manifolds: static shapes when made or
    /// moved, the others by the collide stage when a manifold first needs it (`placed`).
    pub world: Core,
    pub filter: Filter,
    pub generation: u32,
    pub friction: f64,
    pub restitution: f64,
    pub density: f64,
    pub user_data: u64,
    pub geometry: Shape,
}

impl World {
    /// Attaches a shape to a body and updates the body's mass.
    pub fn create_shape(
        &mut self,
        body: BodyId,
        def: &ShapeDef,
        shape: Shape,
    ) -> Result<ShapeId, PhysicsError> {
        let body_index = self.body_index(body)?;
        shape.validate()?;
        check_non_negative("shape friction", def.friction)?;
        check_non_negative("shape density", def.density)?;
        check_non_negative("shape restitution", def.restitution)?;
        let b = &self.bodies[body_index];
        let is_static = b.body_type == BodyType::Static;
        let xf = b.transform();
        let core = shape.core();
        let world = crate::collision::toi::place(&core, xf.p, xf.q);
        let aabb = shape
            .aabb(xf)
            .expanded(crate::constants::SPECULATIVE_DISTANCE);
        let fat_aabb = if is_static {
            aabb
        } else {
            aabb.expanded(crate::constants::AABB_MARGIN)
        };
        let record = |generation| ShapeRecord {
            generation,
            alive: true,
            body: body_index as u32,
            geometry: shape,
            core,
            reach: core.reach(),
            friction: def.friction,
            restitution: def.restitution,
            density: def.density,
            filter: def.filter,
            user_data: def.user_data,
            world,
            placed: true,
            aabb,
            fat_aabb,
        };
        let index = match self.free_shapes.pop() {
            Some(i) => {
                let generation = self.shapes[i as usize].generation.wrapping_add(1);
                self.shapes[i as usize] = record(generation);
                i
            }
            None => {
                self.shapes.push(record(0));
                (self.shapes.len() - 1) as u32
            }
        };
        self.bodies[body_index].shapes.push(index);
        self.broad_phase.insert(index, fat_aabb, is_static);
        self.update_mass(body_index);
        Ok(ShapeId {
            index,
            generation: self.shapes[index as usize].generation,
        })
    }

    /// Attaches a chain of segments through `points` (m, body frame), for terrain. Points that
    /// lie on the line through their neighbours are dropped, so flat stretches have no inner
    /// corners to catch on.
    pub fn create_polyline(
        &mut self,
        body: BodyId,
        def: &ShapeDef,
        points: &[DVec2],
    ) -> Result<Vec<ShapeId>, PhysicsError> {
        self.body_index(body)?;
        if points.len() < 2 {
            return Err(PhysicsError::DegenerateShape(format!(
                "a polyline needs at least 2 points, got {}",
                points.len()
            )));
        }
        let mut kept: Vec<DVec2> = Vec::with_capacity(points.len());
        for &p in points {
            crate::error::check_vec("polyline point", p)?;
            if let Some(&last) = kept.last()
                && (p - last).length() < crate::constants::LINEAR_SLOP
            {
                continue;
            }
            if kept.len() >= 2 {
                let a = kept[kept.len() - 2];
                let b = kept[kept.len() - 1];
                let (e1, e2) = (b - a, p - b);
                if cross(e1, e2).abs() <= 1e-9 * e1.length() * e2.length() && e1.dot(e2) > 0.0 {
                    kept.pop();
                }
            }
            kept.push(p);
        }
        if kept.len() < 2 {
            return Err(PhysicsError::DegenerateShape(
                "polyline has no segment longer than 0.005 m".into(),
            ));
        }
        let mut ids = Vec::with_capacity(kept.len() - 1);
        for w in kept.windows(2) {
            let seg = Shape::Segment(Segment {
                point1: w[0],
                point2: w[1],
            });
            ids.push(self.create_shape(body, def, seg)?);
        }
        Ok(ids)
    }

    /// Removes a shape, its contacts, and updates the body's mass.
    pub fn destroy_shape(&mut self, id: ShapeId) -> Result<(), PhysicsError> {
        let index = self.shape_index(id)?;
        let body = self.shapes[index].body as usize;
        self.bodies[body].shapes.retain(|&s| s as usize != index);
        self.remove_shape_internal(index as u32);
        self.update_mass(body);
        Ok(())
    }

    pub(crate) fn remove_shape_internal(&mut self, index: u32) {
        self.broad_phase.remove(index);
        self.drop_contacts(|pair, _| pair.shapes.contains(&index));
        let s = &mut self.shapes[index as usize];
        s.alive = false;
        self.free_shapes.push(index);
    }

    pub(crate) fn shape_index(&self, id: ShapeId) -> Result<usize, PhysicsError> {
        match self.shapes.get(id.index as usize) {
            Some(s) if s.alive && s.generation == id.generation => Ok(id.index as usize),
            _ => Err(PhysicsError::InvalidId { kind: "shape" }),
        }
    }

    pub(crate) fn shape_id(&self, index: u32) -> ShapeId {
        ShapeId {
            index,
            generation: self.shapes[index as usize].generation,
        }
    }

    /// The geometry of a shape, in its body's frame (m).
    pub fn shape(&self, id: ShapeId) -> Result<&Shape, PhysicsError> {
        Ok(&self.shapes[self.shape_index(id)?].geometry)
    }

    /// The body a shape is attached to.
    pub fn shape_body(&self, id: ShapeId) -> Result<BodyId, PhysicsError> {
        let b = self.shapes[self.shape_index(id)?].body;
        Ok(BodyId {
            index: b,
            generation: self.bodies[b as usize].generation,
        })
    }

    /// The user's number given in the shape's definition.
    pub fn shape_user_data(&self, id: ShapeId) -> Result<u64, PhysicsError> {
        Ok(self.shapes[self.shape_index(id)?].user_data)
    }

    /// The shape's collision filter.
    pub fn shape_filter(&self, id: ShapeId) -> Result<Filter, PhysicsError> {
        Ok(self.shapes[self.shape_index(id)?].filter)
    }

    /// Changes the shape's friction coefficient (dimensionless, >= 0).
    pub fn set_shape_friction(&mut self, id: ShapeId, friction: f64) -> Result<(), PhysicsError> {
        check_non_negative("friction", friction)?;
        let i = self.shape_index(id)?;
        self.shapes[i].friction = friction;
        let World {
            shapes,
            contacts,
            contact_pairs,
            contact_order,
            ..
        } = self;
        for &slot in contact_order.iter() {
            let [a, b] = contact_pairs[slot as usize].shapes;
            if a as usize == i || b as usize == i {
                contacts[slot as usize].friction = mixed_friction(shapes, a, b);
            }
        }
        Ok(())
    }

    /// The shape's bounding box as of the last step (m).
    pub fn shape_aabb(&self, id: ShapeId) -> Result<Aabb, PhysicsError> {
        let s = &self.shapes[self.shape_index(id)?];
        Ok(s.core.aabb(self.bodies[s.body as usize].transform()))
    }

    pub(crate) fn refresh_static_aabbs(&mut self, body: usize) {
        let xf = self.bodies[body].transform();
        for &s in &self.bodies[body].shapes {
            let shape = &mut self.shapes[s as usize];
            shape.world = crate::collision::toi::place(&shape.core, xf.p, xf.q);
            shape.placed = true;
            shape.aabb = shape
                .core
                .aabb(xf)
                .expanded(crate::constants::SPECULATIVE_DISTANCE);
            shape.fat_aabb = shape.aabb;
            self.broad_phase.set_aabb(s, shape.aabb);
        }
    }
}

/// A contact's friction from its shapes' (Box2D's rule: the geometric mean).
pub(crate) fn mixed_friction(shapes: &[ShapeRecord], a: u32, b: u32) -> f64 {
    (shapes[a as usize].friction * shapes[b as usize].friction).sqrt()
}
