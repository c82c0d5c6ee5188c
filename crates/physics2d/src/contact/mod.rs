//! Contacts: the persistent shape pairs the collide stage (`collide`) keeps, with their
//! manifolds, and the contact reports for the user. The constraint of a touching contact is in
//! `constraint`, the solver's rows of them all in `rows`.

pub(crate) mod constraint;
pub(crate) mod rows;
pub(crate) mod shock;

use glam::DVec2;

use crate::collision::Manifold;
use crate::collision::reuse::PairCache;
use crate::id::{BodyId, ShapeId};
use crate::world::World;

/// A pair of shapes whose boxes overlap, with the manifold of the last collide stage. Its
/// shapes are its slot's `ContactPair`'s.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Contact {
    /// The shapes' bodies.
    pub body_a: u32,
    pub body_b: u32,
    /// Mixed friction (geometric mean) and restitution (maximum).
    pub friction: f64,
    pub restitution: f64,
    pub manifold: Manifold,
    /// The manifold's geometry for reuse while the bodies hardly move relative to each other.
    pub cache: PairCache,
}

/// A contact's shapes, and what the collide stage reads of every contact every step, in a
/// compact array beside the records (`World::contact_pairs`, the same slots): a pile of 20
/// ragdolls keeps 3600 contacts, of which 600 have overlapping boxes, and reading the records
/// of the others missed the cache for each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ContactPair {
    /// `[shape_a, shape_b]`, `shape_a < shape_b`.
    pub shapes: [u32; 2],
    /// Whether the shapes' boxes were apart at the last collide stage: the record's manifold is
    /// then empty and its reuse cache forgotten, with nothing to clear.
    pub apart: bool,
}

impl ContactPair {
    /// The pair of a new contact of `key` (its manifold empty, its cache unset).
    pub(crate) fn new(key: u64) -> ContactPair {
        ContactPair {
            shapes: [(key >> 32) as u32, key as u32],
            apart: true,
        }
    }

    /// The contact's key, `shape_a << 32 | shape_b`: contacts are kept sorted by it.
    pub(crate) fn key(&self) -> u64 {
        (u64::from(self.shapes[0]) << 32) | u64::from(self.shapes[1])
    }
}

/// One point of a contact report.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactPoint {
    /// World point midway between the two surfaces (m).
    pub point: DVec2,
    /// Signed gap between the surfaces (m): negative while overlapping.
    pub separation: f64,
    /// Normal impulse applied in the last sub-step (N s); divide by the sub-step for a force.
    pub normal_impulse: f64,
    /// Friction impulse applied in the last sub-step (N s), along the right perpendicular of the
    /// normal.
    pub tangent_impulse: f64,
}

/// A touching pair of shapes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInfo {
    /// First shape.
    pub shape_a: ShapeId,
    /// Second shape.
    pub shape_b: ShapeId,
    /// Body of the first shape.
    pub body_a: BodyId,
    /// Body of the second shape.
    pub body_b: BodyId,
    /// Unit normal pointing from A to B.
    pub normal: DVec2,
    /// The contact points; only the first `point_count` are meaningful.
    pub points: [ContactPoint; 2],
    /// How many points (1 or 2).
    pub point_count: usize,
}

impl ContactInfo {
    /// The meaningful points.
    #[must_use]
    pub fn points(&self) -> &[ContactPoint] {
        &self.points[..self.point_count]
    }

    /// Sum of the normal impulses of the last sub-step (N s).
    #[must_use]
    pub fn normal_impulse(&self) -> f64 {
        self.points().iter().map(|p| p.normal_impulse).sum()
    }
}

impl World {
    /// The live contacts with their pairs, in key order.
    pub(crate) fn live_contacts(&self) -> impl Iterator<Item = (&ContactPair, &Contact)> + '_ {
        self.contact_order.iter().map(|&slot| {
            let slot = slot as usize;
            (&self.contact_pairs[slot], &self.contacts[slot])
        })
    }

    /// Drops the contacts `drop` picks (their slots are freed; the others keep their order).
    pub(crate) fn drop_contacts(&mut self, drop: impl Fn(&ContactPair, &Contact) -> bool) {
        let World {
            contacts,
            contact_pairs,
            contact_order,
            free_contacts,
            ..
        } = self;
        contact_order.retain(|&slot| {
            let gone = drop(&contact_pairs[slot as usize], &contacts[slot as usize]);
            if gone {
                free_contacts.push(slot);
            }
            !gone
        });
    }

    /// Touching shape pairs (a manifold point within the linear slop, 0.005 m), as of the last
    /// step, in a deterministic order.
    pub fn contacts(&self) -> impl Iterator<Item = ContactInfo> + '_ {
        self.live_contacts()
            .filter(|(_, c)| {
                c.manifold
                    .points()
                    .iter()
                    .any(|p| p.separation <= crate::constants::LINEAR_SLOP)
            })
            .map(|(pair, c)| self.contact_info(pair, c))
    }

    /// Touching contacts of one body.
    pub fn body_contacts(&self, body: BodyId) -> impl Iterator<Item = ContactInfo> + '_ {
        self.contacts()
            .filter(move |c| c.body_a == body || c.body_b == body)
    }

    fn contact_info(&self, pair: &ContactPair, c: &Contact) -> ContactInfo {
        let mut points = [ContactPoint::default(); 2];
        for (out, p) in points.iter_mut().zip(c.manifold.points()) {
            *out = ContactPoint {
                point: p.point,
                separation: p.separation,
                normal_impulse: p.normal_impulse,
                tangent_impulse: p.tangent_impulse,
            };
        }
        let body_id = |i: u32| BodyId {
            index: i,
            generation: self.bodies[i as usize].generation,
        };
        ContactInfo {
            shape_a: self.shape_id(pair.shapes[0]),
            shape_b: self.shape_id(pair.shapes[1]),
            body_a: body_id(c.body_a),
            body_b: body_id(c.body_b),
            normal: c.manifold.normal,
            points,
            point_count: c.manifold.count,
        }
    }

    /// Deepest overlap among all contacts (m, >= 0).
    #[must_use]
    pub fn max_penetration(&self) -> f64 {
        self.live_contacts()
            .flat_map(|(_, c)| c.manifold.points().iter().map(|p| -p.separation))
            .fold(0.0, f64::max)
    }
}
