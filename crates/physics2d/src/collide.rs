//! The collide stage of a step: refresh the shapes' boxes, find the overlapping pairs, keep
//! the contacts that persist (with their impulses, for warm starting), compute or reuse every
//! manifold, and hand each touching contact to the solver's contact rows
//! ([`ContactRows::prepare`](crate::contact::rows::ContactRows::prepare)).

use glam::DVec2;

use crate::body::{Body, BodyType};
use crate::collision::Manifold;
use crate::collision::broad_phase::BroadPhase;
use crate::collision::manifold::collide_into;
use crate::collision::reuse::PairCache;
use crate::collision::toi::place_into;
use crate::contact::{Contact, ContactPair};
use crate::joint::{JointRecord, joined_without_collision};
use crate::shape::store::{ShapeRecord, mixed_friction};
use crate::step::StepContext;
use crate::world::World;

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
    !joined_without_collision(bodies, joints, sa.body, sb.body)
}

/// The world's contact slots and their order, lent to the pair update.
struct ContactSlots<'a> {
    contacts: &'a mut Vec<Contact>,
    pairs: &'a mut Vec<ContactPair>,
    order: &'a mut Vec<u32>,
    free: &'a mut Vec<u32>,
    scratch: &'a mut Vec<u32>,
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
            contact_pairs,
            contact_order,
            free_contacts,
            order_scratch,
            pair_buffer,
            solver,
            def,
            ..
        } = self;
        let prediction = crate::constants::AABB_PREDICTION * ctx.inv_dt;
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
                    .expanded(crate::constants::SPECULATIVE_DISTANCE);
                // Placed on demand below, once, if a manifold needs it.
                shape.placed = false;
                if !shape.fat_aabb.contains(&shape.aabb) {
                    // Ahead along the last step's motion (see `AABB_PREDICTION`).
                    let limit = DVec2::splat(crate::constants::AABB_PREDICTION_LIMIT);
                    let ahead = ((shape.aabb.center() - before) * prediction).clamp(-limit, limit);
                    shape.fat_aabb = shape.aabb.enlarged(crate::constants::AABB_MARGIN, ahead);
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
                ContactSlots {
                    contacts,
                    pairs: contact_pairs,
                    order: contact_order,
                    free: free_contacts,
                    scratch: order_scratch,
                },
                pair_buffer,
            );
        }

        solver.contact_rows.begin(solver.batching());
        let (reuse_static, reuse_moving) = (
            def.contact_reuse_distance,
            def.moving_contact_reuse_distance,
        );
        #[cfg(test)]
        let reused = &mut solver.reused_manifolds;
        for &i in contact_order.iter() {
            let pair = &mut contact_pairs[i as usize];
            let [a, b] = pair.shapes.map(|s| s as usize);
            if !shapes[a].aabb.overlaps(&shapes[b].aabb) {
                // Farther apart than twice the speculative distance: no manifold points. (Most
                // such contacts were apart last step too: nothing to clear, and their records
                // stay untouched.)
                if !pair.apart {
                    let c = &mut contacts[i as usize];
                    if c.manifold.count != 0 {
                        c.manifold = Manifold::default();
                    }
                    c.cache.forget();
                    pair.apart = true;
                }
                debug_assert_eq!(contacts[i as usize].manifold.count, 0, "apart, yet points");
                continue;
            }
            pair.apart = false;
            let c = &mut contacts[i as usize];
            let (xa, xb) = (
                bodies[c.body_a as usize].transform(),
                bodies[c.body_b as usize].transform(),
            );
            let pose = xa.inv_mul(xb);
            let (reach_a, reach_b) = (shapes[a].reach, shapes[b].reach);
            let (body_a, body_b) = (&bodies[c.body_a as usize], &bodies[c.body_b as usize]);
            let centers = || [body_a.center, body_b.center];
            let against_static =
                body_a.body_type == BodyType::Static || body_b.body_type == BodyType::Static;
            // Between moving bodies a manifold without points is kept only while the shapes
            // cannot have come within the speculative distance unseen (Box2D's tighter
            // tolerance for pairs not touching).
            let tolerance = if against_static {
                reuse_static
            } else if c.manifold.count == 0 {
                reuse_moving.min(crate::constants::SPECULATIVE_DISTANCE)
            } else {
                reuse_moving
            };
            if c.cache.holds(pose, reach_a, reach_b, tolerance) {
                // The bodies hardly moved relative to each other since the narrow phase last
                // ran on them: its normal stays, its separations follow the bodies, and so do
                // its anchors against a static body (see `collision::reuse`).
                c.cache
                    .refresh(&mut c.manifold, xa, xb, against_static.then(centers));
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
                m.anchor_at(centers());
                for p in &mut m.points[..m.count] {
                    if let Some(&(_, normal, tangent)) = old.iter().find(|o| o.0 == p.id) {
                        p.normal_impulse = normal;
                        p.tangent_impulse = tangent;
                    }
                }
                c.cache.record(m, xa, xb, pose);
            }
            if c.manifold.count > 0 {
                solver.contact_rows.prepare(i, c, bodies, ctx);
            }
        }
    }

    /// The pairs of moved shapes whose broad-phase boxes overlap, merged with the existing
    /// contacts (sorted by key): contacts between shapes that did not move are kept, those of
    /// moved shapes are kept if their pair still overlaps (with their manifolds and impulses)
    /// and dropped otherwise, and new pairs get new contacts.
    fn find_pairs(
        shapes: &[ShapeRecord],
        bodies: &[Body],
        joints: &[JointRecord],
        broad_phase: &mut BroadPhase,
        slots: ContactSlots<'_>,
        pair_buffer: &mut Vec<u64>,
    ) {
        pair_buffer.clear();
        broad_phase.update_pairs(|a, b| {
            if should_collide(shapes, bodies, joints, a, b) {
                pair_buffer.push(pair_key(a, b));
            }
        });
        pair_buffer.sort_unstable();

        // Merge the sorted new pairs with the contacts in key order. Only slot numbers move:
        // a contact keeps its slot while it lives, a dropped one frees it, a new one takes a
        // free slot or a new one. The merge writes nothing until its first change: most updates
        // find only the pairs there were (a shape left its enlarged box and met its old
        // neighbours), and then the order stays as it is.
        let ContactSlots {
            contacts,
            pairs,
            order,
            free,
            scratch,
        } = slots;
        scratch.clear();
        let mut changed = false;
        // From the first change on, at position `i` of the order, the merge writes into the
        // scratch order, starting with the slots before it.
        fn change_at(i: usize, changed: &mut bool, scratch: &mut Vec<u32>, old: &[u32]) {
            if !*changed {
                scratch.extend_from_slice(&old[..i]);
                *changed = true;
            }
        }
        let add = |key: u64,
                   contacts: &mut Vec<Contact>,
                   pairs: &mut Vec<ContactPair>,
                   free: &mut Vec<u32>| {
            let contact = Self::new_contact(shapes, key);
            let pair = ContactPair::new(key);
            match free.pop() {
                Some(slot) => {
                    contacts[slot as usize] = contact;
                    pairs[slot as usize] = pair;
                    slot
                }
                None => {
                    contacts.push(contact);
                    pairs.push(pair);
                    (contacts.len() - 1) as u32
                }
            }
        };
        let mut new = pair_buffer.iter().copied().peekable();
        for (i, &slot) in order.iter().enumerate() {
            let pair = &pairs[slot as usize];
            let (key, [shape_a, shape_b]) = (pair.key(), pair.shapes);
            while let Some(k) = new.next_if(|&k| k < key) {
                change_at(i, &mut changed, scratch, order);
                scratch.push(add(k, contacts, pairs, free));
            }
            let keep = new.next_if_eq(&key).is_some()
                || !(broad_phase.moved(shape_a) || broad_phase.moved(shape_b));
            if !keep {
                change_at(i, &mut changed, scratch, order);
                free.push(slot);
            } else if changed {
                scratch.push(slot);
            }
        }
        for k in new {
            change_at(order.len(), &mut changed, scratch, order);
            scratch.push(add(k, contacts, pairs, free));
        }
        if changed {
            std::mem::swap(order, scratch);
        }
        broad_phase.finish_update();
    }

    fn new_contact(shapes: &[ShapeRecord], key: u64) -> Contact {
        let (a, b) = ((key >> 32) as u32, key as u32);
        let (sa, sb) = (&shapes[a as usize], &shapes[b as usize]);
        Contact {
            body_a: sa.body,
            body_b: sb.body,
            friction: mixed_friction(shapes, a, b),
            restitution: sa.restitution.max(sb.restitution),
            manifold: Manifold::default(),
            cache: PairCache::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use crate::samples::{Scene, SceneBody, SceneShape};
    use crate::{BodyDef, BodyId, BodyType, Circle, Shape, ShapeDef, World, WorldDef};

    /// A world with `scene` and manifold reuse within `distance` (m), against static and
    /// between moving bodies.
    fn world(scene: &Scene, distance: f64) -> World {
        let mut world = World::new(WorldDef {
            contact_reuse_distance: distance,
            moving_contact_reuse_distance: distance,
            ..WorldDef::default()
        })
        .expect("world");
        scene.build(&mut world).expect("scene");
        world
    }

    #[test]
    fn contacts_keep_their_slots_and_their_order_stays_sorted_while_pairs_come_and_go() {
        // Ragdolls tumbling into a box: pairs appear and disappear every step.
        let mut scene = Scene::default();
        scene.ragdoll_pile(6);
        let mut w = world(&scene, 0.001);
        let (mut added, mut dropped) = (0, 0);
        let mut before: Vec<(u64, u32)> = Vec::new();
        for _ in 0..180 {
            w.step(1.0 / 60.0).expect("step");
            let now: Vec<(u64, u32)> = w
                .contact_order
                .iter()
                .map(|&slot| (w.contact_pairs[slot as usize].key(), slot))
                .collect();
            assert!(
                now.windows(2).all(|p| p[0].0 < p[1].0),
                "order sorted by key"
            );
            let mut slots: Vec<u32> = now.iter().map(|&(_, slot)| slot).collect();
            slots.extend_from_slice(&w.free_contacts);
            slots.sort_unstable();
            let every: Vec<u32> = (0..w.contacts.len() as u32).collect();
            assert_eq!(slots, every, "each slot is live once or free once");
            for &(key, slot) in &before {
                match now.binary_search_by_key(&key, |&(k, _)| k) {
                    Ok(i) => assert_eq!(now[i].1, slot, "a kept contact keeps its slot"),
                    Err(_) => dropped += 1,
                }
            }
            added += now
                .iter()
                .filter(|(key, _)| before.binary_search_by_key(key, |&(k, _)| k).is_err())
                .count();
            before = now;
        }
        eprintln!(
            "{added} added, {dropped} dropped, {} slots",
            w.contacts.len()
        );
        assert!(
            dropped > 50 && added > 50,
            "{added} added, {dropped} dropped"
        );
        // Freed slots were taken again: fewer slots than contacts ever made.
        assert!(
            w.contacts.len() < added,
            "{} slots for {added} contacts",
            w.contacts.len()
        );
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
        let margin = crate::constants::AABB_MARGIN;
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
        let most = 2.0 * crate::constants::AABB_MARGIN + crate::constants::AABB_PREDICTION_LIMIT;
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
            let def = WorldDef {
                moving_contact_reuse_distance: distance,
                ..WorldDef::default()
            };
            let err = World::new(def).expect_err("bad distance");
            assert!(
                err.to_string().contains("moving contact reuse distance"),
                "{err}"
            );
        }
    }
}
