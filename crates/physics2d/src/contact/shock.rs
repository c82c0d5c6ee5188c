//! Shock propagation for heavy bodies resting on light ones (Guendelman, Bridson and Fedkiw
//! 2003, as a velocity pass of the soft step).
//!
//! Sequential impulses pass a load down a stack only as fast as the lighter body lets them: a
//! 1000 kg box on a 1 kg box meets a contact row whose effective mass is the light box's, so
//! one iteration stops a thousandth of its fall, and the soft contact (stiffness `m_eff w^2`)
//! holds it like a spring made for 1 kg. It sinks through (in Box2D as well). So after each
//! sub-step's solve, before the positions move, the contacts under such a body are solved once
//! more from the ground up, each with the body nearer the ground (by contacts) taken as
//! immovable: every body then rests on what is under it as if that were static. The rows of
//! this pass are the step's constraints prepared again from their manifolds with the lower
//! body's inverse mass and inertia zero (effective masses, and so the soft stiffness, become
//! the upper body's); their impulses are the pass's own, from zero each time: they correct
//! velocities and are never warm-started, so the ordinary rows keep their two-way physics (the
//! light box is still pushed, and feels the load the ordinary rows give it).
//!
//! Which contacts: a contact between dynamic bodies whose upper body (farther from the ground
//! by contacts) is at least [`MASS_RATIO`] times as heavy as the lower, and below each such
//! contact every contact that carries its lower body down to the ground (static and kinematic
//! bodies are the ground). Bodies held by joints are left to their joints' rows: they are
//! neither corrected nor carried (corrected against their joints, the links of a pile of
//! ragdolls twitched, five times faster at rest than without the pass). A step without such a
//! contact does nothing here and its results are those of the ordinary rows alone, bit for
//! bit.

use super::Contact;
use super::constraint::{ContactBody, ContactConstraint};
use crate::body::Body;
use crate::step::{BodyState, StepContext};

/// How many times heavier (kg/kg) the upper body of a contact between dynamic bodies must be
/// than the lower for the contacts under it to be shock-propagated. Sequential impulses settle
/// stacks of mass ratios up to about ten on their own.
pub(crate) const MASS_RATIO: f32 = 10.0;

/// Whether a constraint between bodies of inverse masses `inv_mass_a`, `inv_mass_b` (1/kg)
/// might be shock-propagated (once it is known which body is the upper one).
#[inline(always)]
pub(crate) fn might_shock(inv_mass_a: f32, inv_mass_b: f32) -> bool {
    inv_mass_a > 0.0
        && inv_mass_b > 0.0
        && (inv_mass_a >= MASS_RATIO * inv_mass_b || inv_mass_b >= MASS_RATIO * inv_mass_a)
}

/// The shock rows of a step, from the ground up; scratch reused every step.
#[derive(Clone, Debug, Default)]
pub(crate) struct ShockRows {
    /// One-way copies of the constraints, by the depth of their upper body.
    rows: Vec<ContactConstraint>,
    /// By body: its depth, the fewest contacts down to the ground (`u32::MAX`: none).
    depth: Vec<u32>,
    /// By body: whether its supporting contacts are in the pass.
    carried: Vec<bool>,
    /// Adjacency of the contact graph: by body, its edges `(other body, constraint)` in
    /// `edges[first[b]..first[b + 1]]`.
    first: Vec<u32>,
    edges: Vec<(u32, u32)>,
    /// Scratch: the next free edge of each body while the adjacency is filled; the search's
    /// queue.
    fill: Vec<u32>,
    queue: Vec<u32>,
    /// `(depth of the upper body, constraint, upper body is B)` of the rows in the pass.
    chosen: Vec<(u32, u32, bool)>,
}

impl ShockRows {
    /// Finds the step's shock rows among its contact constraints between `bodies` and
    /// prepares them for a step with `ctx`: `keys` are the constraints' `[body_a, body_b, point
    /// count]`, `slots` their contacts' slots in `contacts`, and `might` whether any of them
    /// [`might_shock`] (if none, there are no rows).
    pub(crate) fn prepare(
        &mut self,
        might: bool,
        keys: &[[u32; 3]],
        slots: &[u32],
        contacts: &[Contact],
        bodies: &[Body],
        ctx: &StepContext,
    ) {
        self.rows.clear();
        if !might {
            return;
        }
        self.depths(keys, bodies);
        let ShockRows {
            depth,
            carried,
            first,
            edges,
            queue,
            chosen,
            ..
        } = self;
        // The heavy-on-light contacts, and their lower bodies to carry down.
        carried.clear();
        carried.resize(bodies.len(), false);
        chosen.clear();
        queue.clear();
        for (i, &[a, b, _]) in keys.iter().enumerate() {
            let (da, db) = (depth[a as usize], depth[b as usize]);
            if da == db || da == u32::MAX || db == u32::MAX || da == 0 || db == 0 {
                continue;
            }
            let (upper, lower) = if da > db { (a, b) } else { (b, a) };
            if !bodies[upper as usize].joints.is_empty() {
                continue;
            }
            let (mu, ml) = (
                bodies[upper as usize].inv_mass,
                bodies[lower as usize].inv_mass,
            );
            if ml < f64::from(MASS_RATIO) * mu {
                continue;
            }
            chosen.push((depth[upper as usize], i as u32, upper == b));
            if !carried[lower as usize] && bodies[lower as usize].joints.is_empty() {
                carried[lower as usize] = true;
                queue.push(lower);
            }
        }
        if chosen.is_empty() {
            return;
        }
        // Every contact from a carried body down to a body nearer the ground.
        while let Some(x) = queue.pop() {
            let dx = depth[x as usize];
            let span = first[x as usize] as usize..first[x as usize + 1] as usize;
            for &(y, i) in &edges[span] {
                let dy = depth[y as usize];
                if dy >= dx {
                    continue;
                }
                chosen.push((dx, i, keys[i as usize][0] == y));
                if dy > 0 && !carried[y as usize] && bodies[y as usize].joints.is_empty() {
                    carried[y as usize] = true;
                    queue.push(y);
                }
            }
        }
        chosen.sort_unstable();
        chosen.dedup();
        self.rows.extend(chosen.iter().map(|&(_, i, upper_is_b)| {
            let slot = slots[i as usize];
            one_way(slot, &contacts[slot as usize], bodies, upper_is_b, ctx)
        }));
    }

    /// Each body's depth (the fewest contacts of `keys` down to a static or kinematic body),
    /// breadth first; and the contact graph's adjacency.
    fn depths(&mut self, keys: &[[u32; 3]], bodies: &[Body]) {
        let n = bodies.len();
        self.first.clear();
        self.first.resize(n + 1, 0);
        for &[a, b, _] in keys {
            self.first[a as usize + 1] += 1;
            self.first[b as usize + 1] += 1;
        }
        for i in 0..n {
            self.first[i + 1] += self.first[i];
        }
        self.edges.clear();
        self.edges.resize(self.first[n] as usize, (0, 0));
        let fill = &mut self.fill;
        fill.clone_from(&self.first);
        for (i, &[a, b, _]) in keys.iter().enumerate() {
            self.edges[fill[a as usize] as usize] = (b, i as u32);
            fill[a as usize] += 1;
            self.edges[fill[b as usize] as usize] = (a, i as u32);
            fill[b as usize] += 1;
        }
        self.depth.clear();
        self.depth.resize(n, u32::MAX);
        self.queue.clear();
        for &[a, b, _] in keys {
            for x in [a, b] {
                let body = &bodies[x as usize];
                if !(body.alive && body.is_dynamic()) && self.depth[x as usize] != 0 {
                    self.depth[x as usize] = 0;
                    self.queue.push(x);
                }
            }
        }
        let mut head = 0;
        while head < self.queue.len() {
            let x = self.queue[head] as usize;
            head += 1;
            let span = self.first[x] as usize..self.first[x + 1] as usize;
            for k in span {
                let y = self.edges[k].0 as usize;
                if self.depth[y] == u32::MAX {
                    self.depth[y] = self.depth[x] + 1;
                    self.queue.push(y as u32);
                }
            }
        }
    }

    /// The shock pass after a sub-step's solve: the rows from the ground up, soft and biased
    /// as the solve's, with impulses from zero. (After the relax pass too, and each depth's rows
    /// four times over, High Mass Ratio 2 overlapped 4.2 cm instead of 6.0 at four times the
    /// cost; the positions are integrated after the solve, so that is where it counts.)
    pub(crate) fn solve(&mut self, states: &mut [BodyState], ctx: &StepContext) {
        for c in &mut self.rows {
            for cp in &mut c.points {
                cp.normal_impulse = 0.0;
                cp.tangent_impulse = 0.0;
            }
            c.solve(states, ctx, true);
        }
    }
}

/// The constraint of contact `c` (slot `slot`) prepared as the ordinary row is, but with its
/// lower body (A when `upper_is_b`, else B) immovable: that body's inverse mass and inertia
/// zero, so the effective masses are the upper body's alone, and only the upper body's
/// velocity written. Its impulses start from zero.
fn one_way(
    slot: u32,
    c: &Contact,
    bodies: &[Body],
    upper_is_b: bool,
    ctx: &StepContext,
) -> ContactConstraint {
    let [mut a, mut b] = [c.body_a, c.body_b].map(|i| ContactBody::of(&bodies[i as usize]));
    let lower = if upper_is_b { &mut a } else { &mut b };
    lower.inv_mass = 0.0;
    lower.inv_inertia = 0.0;
    let mut row = ContactConstraint::prepare(slot, c, &a, &b, ctx);
    row.moves = [!upper_is_b, upper_is_b];
    row.restitution = 0.0;
    row
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use crate::samples::Scene;
    use crate::{World, WorldDef};

    /// How many shock rows `scene`'s first step solves, and the world after it.
    fn rows_after_a_step(scene: &Scene) -> (usize, World) {
        let mut world = World::new(WorldDef::default()).expect("world");
        scene.build(&mut world).expect("scene");
        world.step(1.0 / 60.0).expect("step");
        (world.solver.shock.rows.len(), world)
    }

    #[test]
    fn a_heavy_box_on_a_light_one_is_carried_down_to_the_ground() {
        let mut scene = Scene::default();
        scene.heavy_on_light(1000.0);
        // The heavy box on the light one, and the light one on the ground.
        assert_eq!(rows_after_a_step(&scene).0, 2);
        let mut scene = Scene::default();
        scene.heavy_on_light(5.0);
        assert_eq!(
            rows_after_a_step(&scene).0,
            0,
            "5:1 is left to the ordinary rows"
        );
    }

    #[test]
    fn a_light_box_on_a_heavy_one_needs_nothing() {
        let mut scene = Scene::default();
        scene.box_ground(0.0, 20.0, 0.6);
        scene.dynamic_box(DVec2::new(0.0, 0.5), 0.5, 1000.0, 0.6);
        scene.dynamic_box(DVec2::new(0.0, 1.5), 0.5, 1.0, 0.6);
        assert_eq!(rows_after_a_step(&scene).0, 0);
    }

    /// Bodies that touch nothing static are not carried: a 1000:1 collision in the air keeps
    /// its two-way physics (and its momentum).
    #[test]
    fn bodies_off_the_ground_are_left_alone() {
        let mut scene = Scene::default();
        scene.dynamic_box(DVec2::new(0.0, 10.5), 0.5, 1.0, 0.6);
        scene.dynamic_box(DVec2::new(0.0, 11.5), 0.5, 1000.0, 0.6);
        let (rows, world) = rows_after_a_step(&scene);
        assert_eq!(rows, 0);
        assert!(world.solver.contact_rows.might_shock());
    }

    /// Links of ragdolls are held by joints and left to them: a pile of ragdolls, thoraxes on
    /// hands, has candidates but no shock rows (corrected, its links twitched at rest).
    #[test]
    fn bodies_held_by_joints_are_left_to_them() {
        let mut scene = Scene::default();
        scene.ragdoll_pile(6);
        let mut world = World::new(WorldDef::default()).expect("world");
        scene.build(&mut world).expect("scene");
        let (mut candidates, mut rows) = (0, 0);
        for _ in 0..180 {
            world.step(1.0 / 60.0).expect("step");
            candidates += usize::from(world.solver.contact_rows.might_shock());
            rows = rows.max(world.solver.shock.rows.len());
        }
        assert!(candidates > 0, "no heavy-on-light contacts in the pile");
        assert_eq!(rows, 0);
    }

    /// With shock rows, batched or in sequence, the same bits (a pile of boxes, some heavy,
    /// over steps that keep and remake the plan).
    #[test]
    fn shock_rows_give_the_same_bits_batched_and_in_sequence() {
        let mut scene = Scene::default();
        scene.box_ground(0.0, 20.0, 0.6);
        for i in 0..12 {
            let density = if i % 3 == 2 { 200.0 } else { 1.0 };
            let x = 0.3 * (i % 4) as f64 - 0.5;
            scene.dynamic_box(DVec2::new(x, 0.5 + 1.1 * i as f64), 0.5, density, 0.6);
        }
        let hashes: Vec<u64> = [false, true]
            .into_iter()
            .map(|sequential| {
                let mut world = World::new(WorldDef::default()).expect("world");
                scene.build(&mut world).expect("scene");
                world.solver.sequential = sequential;
                let mut most = 0;
                for _ in 0..240 {
                    world.step(1.0 / 60.0).expect("step");
                    most = most.max(world.solver.shock.rows.len());
                }
                assert!(most > 0, "no shock rows");
                world.state_hash()
            })
            .collect();
        assert_eq!(hashes[0], hashes[1]);
    }
}
