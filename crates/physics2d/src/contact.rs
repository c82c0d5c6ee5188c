//! Contacts: persistent shape pairs with their manifolds, the collide stage of the step, and
//! contact reports for the user.

use glam::DVec2;

use crate::body::Body;
use crate::collision::Manifold;
use crate::collision::manifold::collide_into;
use crate::collision::reuse::PairCache;
use crate::collision::toi::place_into;
use crate::contact_solver::{ContactBody, ContactConstraint};
use crate::id::{BodyId, ShapeId};
use crate::joint::JointRecord;
use crate::shape::store::ShapeRecord;
use crate::solver::StepContext;
use crate::world::World;

/// A pair of shapes whose boxes overlap, with the manifold of the last collide stage.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Contact {
    /// `shape_a << 32 | shape_b`: contacts are kept sorted by it.
    pub key: u64,
    pub shape_a: u32,
    pub shape_b: u32,
    pub body_a: u32,
    pub body_b: u32,
    /// Mixed friction (geometric mean) and restitution (maximum).
    pub friction: f64,
    pub restitution: f64,
    pub manifold: Manifold,
    /// The manifold's geometry for reuse while the bodies hardly move relative to each other.
    pub cache: PairCache,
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

#[inline]
fn pair_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

fn should_collide(
    shapes: &[ShapeRecord],
    bodies: &[Body],
    joints: &[JointRecord],
    a: u32,
    b: u32,
) -> bool {
    let (sa, sb) = (&shapes[a as usize], &shapes[b as usize]);
    if sa.body == sb.body || !sa.filter.should_collide(&sb.filter) {
        return false;
    }
    let (ba, bb) = (&bodies[sa.body as usize], &bodies[sb.body as usize]);
    if !ba.is_dynamic() && !bb.is_dynamic() {
        return false;
    }
    !crate::joint::joined_without_collision(bodies, joints, sa.body, sb.body)
}

impl World {
    /// The collide stage: refresh boxes, find overlapping pairs, keep the contacts that persist
    /// (with their impulses, for warm starting), compute every manifold (or keep it, moved with
    /// its bodies, while they hardly moved relative to each other: `collision::reuse`) and
    /// prepare the constraint of each touching one for the solve with `ctx` (while the contact
    /// is at hand; nothing the solve does before its constraints changes what they read).
    pub(crate) fn update_contacts(&mut self, ctx: &StepContext) {
        let World {
            bodies,
            shapes,
            joints,
            broad_phase,
            contacts,
            contacts_scratch,
            pair_buffer,
            solver,
            def,
            ..
        } = self;
        let prediction = crate::AABB_PREDICTION * ctx.inv_dt;
        for (index, shape) in shapes.iter_mut().enumerate() {
            if !shape.alive {
                continue;
            }
            let body = &bodies[shape.body as usize];
            if body.body_type != crate::BodyType::Static {
                let before = shape.aabb.center();
                shape.aabb = shape
                    .core
                    .aabb(body.transform())
                    .expanded(crate::SPECULATIVE_DISTANCE);
                // Placed on demand below, once, if a manifold needs it.
                shape.placed = false;
                if !shape.fat_aabb.contains(&shape.aabb) {
                    // Ahead along the last step's motion (see `AABB_PREDICTION`).
                    let limit = DVec2::splat(crate::AABB_PREDICTION_LIMIT);
                    let ahead = ((shape.aabb.center() - before) * prediction).clamp(-limit, limit);
                    shape.fat_aabb = shape.aabb.enlarged(crate::AABB_MARGIN, ahead);
                    broad_phase.set_aabb(index as u32, shape.fat_aabb);
                }
            }
        }
        if broad_phase.needs_update() {
            Self::find_pairs(
                shapes,
                bodies,
                joints,
                broad_phase,
                contacts,
                contacts_scratch,
                pair_buffer,
            );
        }

        solver.contact_rows.begin(solver.batching());
        let reuse_distance = def.contact_reuse_distance;
        #[cfg(test)]
        let reused = &mut solver.reused_manifolds;
        let contact_body = |i: u32| ContactBody::of(&bodies[i as usize]);
        for (i, c) in contacts.iter_mut().enumerate() {
            let (a, b) = (c.shape_a as usize, c.shape_b as usize);
            if !shapes[a].aabb.overlaps(&shapes[b].aabb) {
                // Farther apart than twice the speculative distance: no manifold points. (Most
                // such contacts had none last step either: nothing to clear.)
                if c.manifold.count != 0 {
                    c.manifold = Manifold::default();
                }
                c.cache.forget();
                continue;
            }
            let (xa, xb) = (
                bodies[c.body_a as usize].transform(),
                bodies[c.body_b as usize].transform(),
            );
            let pose = xa.inv_mul(xb);
            let (reach_a, reach_b) = (shapes[a].reach, shapes[b].reach);
            if c.cache.holds(pose, reach_a, reach_b, reuse_distance) {
                // The bodies hardly moved relative to each other since the narrow phase last
                // ran on them: its points move with them (see `collision::reuse`).
                c.cache.refresh(&mut c.manifold, xa, xb);
                #[cfg(test)]
                {
                    *reused += 1;
                }
            } else {
                for (s, xf) in [(a, xa), (b, xb)] {
                    let shape = &mut shapes[s];
                    if !shape.placed {
                        place_into(&shape.core, &mut shape.world, xf.p, xf.q);
                        shape.placed = true;
                    }
                }
                // The new manifold is written in place; impulses carry over by feature id.
                let mut old = [(0, 0.0, 0.0); 2];
                for (o, p) in old.iter_mut().zip(c.manifold.points()) {
                    *o = (p.id, p.normal_impulse, p.tangent_impulse);
                }
                let old = &old[..c.manifold.count];
                collide_into(&shapes[a].world, &shapes[b].world, &mut c.manifold);
                let m = &mut c.manifold;
                for p in &mut m.points[..m.count] {
                    if let Some(&(_, normal, tangent)) = old.iter().find(|o| o.0 == p.id) {
                        p.normal_impulse = normal;
                        p.tangent_impulse = tangent;
                    }
                }
                c.cache.record(m, xa, xb, pose);
            }
            if c.manifold.count > 0 {
                let (a, b) = (contact_body(c.body_a), contact_body(c.body_b));
                solver
                    .contact_rows
                    .push(ContactConstraint::prepare(i as u32, c, &a, &b, ctx));
            }
        }
    }

    /// The pairs of moved shapes whose broad-phase boxes overlap, merged with the existing
    /// contacts (sorted by key): contacts between shapes that did not move are kept, those of
    /// moved shapes are kept if their pair still overlaps (with their manifolds and impulses)
    /// and dropped otherwise, and new pairs get new contacts.
    #[allow(clippy::too_many_arguments)]
    fn find_pairs(
        shapes: &[ShapeRecord],
        bodies: &[Body],
        joints: &[JointRecord],
        broad_phase: &mut crate::collision::broad_phase::BroadPhase,
        contacts: &mut Vec<Contact>,
        contacts_scratch: &mut Vec<Contact>,
        pair_buffer: &mut Vec<u64>,
    ) {
        pair_buffer.clear();
        broad_phase.update_pairs(|a, b| {
            if should_collide(shapes, bodies, joints, a, b) {
                pair_buffer.push(pair_key(a, b));
            }
        });
        pair_buffer.sort_unstable();

        // Merge the sorted new pairs with the sorted old contacts. The merge writes nothing
        // until it first changes the list: most updates find only the pairs there were (a shape
        // left its enlarged box and met its old neighbours), and then the contacts stay where
        // they are instead of being copied (a settled base-100 pyramid updates its pairs almost
        // every step, and its 15 000 contacts are 4 MB).
        contacts_scratch.clear();
        let mut changed = false;
        // From the first change on, at contact `i`, the merge writes into the scratch list,
        // starting with the contacts before it.
        fn change_at(i: usize, changed: &mut bool, scratch: &mut Vec<Contact>, old: &[Contact]) {
            if !*changed {
                scratch.extend_from_slice(&old[..i]);
                *changed = true;
            }
        }
        let mut new = pair_buffer.iter().copied().peekable();
        for (i, c) in contacts.iter().enumerate() {
            while let Some(key) = new.next_if(|&k| k < c.key) {
                change_at(i, &mut changed, contacts_scratch, contacts);
                contacts_scratch.push(Self::new_contact(shapes, key));
            }
            let keep = new.next_if_eq(&c.key).is_some()
                || !(broad_phase.moved(c.shape_a) || broad_phase.moved(c.shape_b));
            if !keep {
                change_at(i, &mut changed, contacts_scratch, contacts);
            } else if changed {
                contacts_scratch.push(*c);
            }
        }
        for key in new {
            change_at(contacts.len(), &mut changed, contacts_scratch, contacts);
            contacts_scratch.push(Self::new_contact(shapes, key));
        }
        if changed {
            std::mem::swap(contacts, contacts_scratch);
        }
        broad_phase.finish_update();
    }

    fn new_contact(shapes: &[ShapeRecord], key: u64) -> Contact {
        let (a, b) = ((key >> 32) as u32, key as u32);
        let (sa, sb) = (&shapes[a as usize], &shapes[b as usize]);
        Contact {
            key,
            shape_a: a,
            shape_b: b,
            body_a: sa.body,
            body_b: sb.body,
            friction: (sa.friction * sb.friction).sqrt(),
            restitution: sa.restitution.max(sb.restitution),
            manifold: Manifold::default(),
            cache: PairCache::default(),
        }
    }

    /// Touching shape pairs (a manifold point within the linear slop, 0.005 m), as of the last
    /// step, in a deterministic order.
    pub fn contacts(&self) -> impl Iterator<Item = ContactInfo> + '_ {
        self.contacts
            .iter()
            .filter(|c| {
                c.manifold
                    .points()
                    .iter()
                    .any(|p| p.separation <= crate::LINEAR_SLOP)
            })
            .map(|c| self.contact_info(c))
    }

    /// Touching contacts of one body.
    pub fn body_contacts(&self, body: BodyId) -> impl Iterator<Item = ContactInfo> + '_ {
        self.contacts()
            .filter(move |c| c.body_a == body || c.body_b == body)
    }

    fn contact_info(&self, c: &Contact) -> ContactInfo {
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
            shape_a: self.shape_id(c.shape_a),
            shape_b: self.shape_id(c.shape_b),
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
        self.contacts
            .iter()
            .flat_map(|c| c.manifold.points().iter().map(|p| -p.separation))
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use crate::samples::{Scene, SceneBody, SceneShape};
    use crate::{BodyDef, BodyId, BodyType, Circle, Shape, ShapeDef, World, WorldDef};

    /// A world with `scene` and manifold reuse within `distance` (m).
    fn world(scene: &Scene, distance: f64) -> World {
        let mut world = World::new(WorldDef {
            contact_reuse_distance: distance,
            ..WorldDef::default()
        })
        .expect("world");
        scene.build(&mut world).expect("scene");
        world
    }

    /// A base-4 pyramid on the ground, and a lone box 8 m away moving at `velocity` (m/s), if
    /// given.
    fn boxes(velocity: Option<DVec2>) -> Scene {
        let mut scene = Scene::default();
        scene.box_ground(0.0, 20.0, 0.6);
        scene.pyramid(DVec2::ZERO, 4, 0.5, 0.0);
        let Some(velocity) = velocity else {
            return scene;
        };
        scene.add_body(SceneBody {
            velocity,
            ..SceneBody::new(
                BodyType::Dynamic,
                DVec2::new(-8.0, 0.25),
                SceneShape::Box {
                    center: DVec2::ZERO,
                    half: DVec2::splat(0.25),
                },
            )
        });
        scene
    }

    #[test]
    fn resting_contacts_reuse_their_manifolds_and_end_where_fresh_ones_do() {
        let scene = boxes(Some(DVec2::ZERO));
        let (mut kept, mut fresh) = (world(&scene, 0.001), world(&scene, 0.0));
        for _ in 0..240 {
            kept.step(1.0 / 60.0).expect("step");
            fresh.step(1.0 / 60.0).expect("step");
        }
        let manifolds = kept.solver.reused_manifolds;
        // 10 boxes at rest on each other and the ground for 4 s: most manifolds are kept.
        assert!(manifolds > 240 * 10, "reused {manifolds}");
        assert_eq!(fresh.solver.reused_manifolds, 0);
        for (a, b) in kept.bodies.iter().zip(&fresh.bodies) {
            assert!(
                (a.center - b.center).length() < 1e-4,
                "{:?} {:?}",
                a.center,
                b.center
            );
            assert!((a.angle - b.angle).abs() < 1e-4);
        }
    }

    #[test]
    fn a_sliding_box_is_collided_every_step() {
        // The lone box slides along the ground from 6 m/s, 5-10 cm a step: its contact is never
        // reused, and every kept manifold is one of the pyramid's, which stands apart from it
        // and moves as it does without the slider (its rows share no body with the slider's).
        let scene = boxes(Some(DVec2::new(6.0, 0.0)));
        let mut kept = world(&scene, 0.001);
        let mut alone = world(&boxes(None), 0.001);
        for step in 0..30 {
            kept.step(1.0 / 60.0).expect("step");
            alone.step(1.0 / 60.0).expect("step");
            let (slider, resting) = (kept.solver.reused_manifolds, alone.solver.reused_manifolds);
            assert_eq!(slider, resting, "step {step}");
        }
        let slider = kept.bodies.last().expect("box");
        assert!(slider.linear_velocity.x > 1.0, "still sliding");
    }

    /// A ball of radius 0.1 m flying along +x at `speed` (m/s), without gravity, and its body.
    fn flying_ball(speed: f64) -> (World, BodyId) {
        let mut world = World::new(WorldDef {
            gravity: DVec2::ZERO,
            ..WorldDef::default()
        })
        .expect("world");
        let ball = world
            .create_body(&BodyDef {
                linear_velocity: DVec2::new(speed, 0.0),
                ..BodyDef::default()
            })
            .expect("body");
        let circle = Circle {
            center: DVec2::ZERO,
            radius: 0.1,
        };
        world
            .create_shape(ball, &ShapeDef::default(), Shape::Circle(circle))
            .expect("shape");
        (world, ball)
    }

    /// How far the ball's broad-phase box reaches beyond its tight box on the left and on the
    /// right (m).
    fn reach(world: &World) -> (f64, f64) {
        let s = &world.shapes[0];
        assert!(
            s.fat_aabb.contains(&s.aabb),
            "{:?} {:?}",
            s.fat_aabb,
            s.aabb
        );
        (
            s.aabb.min.x - s.fat_aabb.min.x,
            s.fat_aabb.max.x - s.aabb.max.x,
        )
    }

    #[test]
    fn a_moving_shape_gets_its_box_ahead_of_it_and_leaves_it_less_often() {
        // 5 cm a step at 60 Hz: the margin alone (0.1 m) would be left every third step, 20
        // times in a second. The box reaches 0.15 m further ahead (0.05 s of travel): the ball
        // leaves it every fifth step.
        let (mut world, _) = flying_ball(3.0);
        let before = world.broad_phase.boxes_moved;
        let margin = crate::AABB_MARGIN;
        for step in 0..60 {
            let moved = world.broad_phase.boxes_moved;
            world.step(1.0 / 60.0).expect("step");
            let (behind, ahead) = reach(&world);
            if world.broad_phase.boxes_moved > moved && step > 0 {
                // A new box: the margin behind, and the margin and 0.15 m ahead.
                assert!((behind - margin).abs() < 1e-12, "behind {behind}");
                assert!((ahead - (margin + 0.15)).abs() < 1e-9, "ahead {ahead}");
            }
        }
        let moves = world.broad_phase.boxes_moved - before;
        assert!((10..=13).contains(&moves), "{moves} new boxes in 60 steps");
    }

    #[test]
    fn a_shape_set_far_away_gets_a_box_of_ordinary_size() {
        let (mut world, ball) = flying_ball(3.0);
        world.step(1.0 / 60.0).expect("step");
        world
            .set_transform(ball, DVec2::new(-100.0, 50.0), 0.0)
            .expect("move");
        world.step(1.0 / 60.0).expect("step");
        let s = &world.shapes[0];
        assert!(s.fat_aabb.contains(&s.aabb));
        let size = (s.fat_aabb.max - s.fat_aabb.min) - (s.aabb.max - s.aabb.min);
        let most = 2.0 * crate::AABB_MARGIN + crate::AABB_PREDICTION_LIMIT;
        assert!(size.x <= most + 1e-9 && size.y <= most + 1e-9, "{size}");
    }

    #[test]
    fn a_negative_or_non_finite_reuse_distance_is_rejected() {
        for distance in [-0.001, f64::NAN, f64::INFINITY] {
            let def = WorldDef {
                contact_reuse_distance: distance,
                ..WorldDef::default()
            };
            let err = World::new(def).expect_err("bad distance");
            assert!(err.to_string().contains("contact reuse distance"), "{err}");
        }
    }
}
