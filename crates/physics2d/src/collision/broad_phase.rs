//! Sweep-and-prune broad phase.
//!
//! Proxies are kept sorted by the lower x of their box. Bodies move little per step, so the
//! order from the last step is nearly right and an insertion sort restores it in close to
//! linear time; the sweep then reports every pair whose boxes overlap. Static-static pairs are
//! never reported.
//!
//! The boxes are enlarged ("fat", as Box2D's): the pair set only changes when a shape leaves
//! its enlarged box or the world's structure changes (shapes, joints, body types), so the
//! collide stage runs the sweep only then (`dirty`, or a shape that moved out of its box).

use super::Aabb;

#[derive(Clone, Copy, Debug)]
struct Proxy {
    aabb: Aabb,
    shape: u32,
    is_static: bool,
}

/// The broad phase: one proxy per shape.
#[derive(Debug, Default)]
pub(crate) struct BroadPhase {
    proxies: Vec<Proxy>,
    /// Set when proxies or the rules for pairs changed since the last sweep.
    pub dirty: bool,
}

impl BroadPhase {
    pub(crate) fn insert(&mut self, shape: u32, aabb: Aabb, is_static: bool) {
        self.proxies.push(Proxy {
            aabb,
            shape,
            is_static,
        });
        self.dirty = true;
    }

    pub(crate) fn remove(&mut self, shape: u32) {
        self.proxies.retain(|p| p.shape != shape);
        self.dirty = true;
    }

    pub(crate) fn set_static(&mut self, shape: u32, is_static: bool) {
        for p in &mut self.proxies {
            if p.shape == shape {
                p.is_static = is_static;
            }
        }
        self.dirty = true;
    }

    /// Refreshes every proxy's box from `aabb_of(shape)`, re-sorts and calls `pair(a, b)` for
    /// each overlapping pair (a before b in sort order). Allocation-free once warm.
    pub(crate) fn update_pairs(
        &mut self,
        aabb_of: impl Fn(u32) -> Aabb,
        mut pair: impl FnMut(u32, u32),
    ) {
        self.dirty = false;
        for p in &mut self.proxies {
            p.aabb = aabb_of(p.shape);
        }
        // Insertion sort on the lower x, stable so equal keys keep their order (determinism).
        let proxies = &mut self.proxies;
        for i in 1..proxies.len() {
            let mut j = i;
            let key = proxies[i];
            while j > 0 && proxies[j - 1].aabb.min.x > key.aabb.min.x {
                proxies[j] = proxies[j - 1];
                j -= 1;
            }
            proxies[j] = key;
        }
        for i in 0..proxies.len() {
            let a = proxies[i];
            for b in &proxies[i + 1..] {
                if b.aabb.min.x > a.aabb.max.x {
                    break;
                }
                if a.is_static && b.is_static {
                    continue;
                }
                if a.aabb.min.y <= b.aabb.max.y && b.aabb.min.y <= a.aabb.max.y {
                    pair(a.shape, b.shape);
                }
            }
        }
    }

    /// Calls `f` for every shape whose last-refreshed box overlaps `aabb`.
    pub(crate) fn query(&self, aabb: &Aabb, mut f: impl FnMut(u32)) {
        for p in &self.proxies {
            if p.aabb.min.x > aabb.max.x {
                break;
            }
            if p.aabb.overlaps(aabb) {
                f(p.shape);
            }
        }
    }

    pub(crate) fn set_aabb(&mut self, shape: u32, aabb: Aabb) {
        for p in &mut self.proxies {
            if p.shape == shape {
                p.aabb = aabb;
            }
        }
        self.dirty = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn finds_exactly_the_overlapping_pairs() {
        let boxes: Vec<Aabb> = (0..50)
            .map(|i| {
                let x = ((i * 37) % 50) as f64 * 0.3;
                let y = ((i * 11) % 7) as f64 * 0.4;
                Aabb::new(DVec2::new(x, y), DVec2::new(x + 0.5, y + 0.5))
            })
            .collect();
        let mut bp = BroadPhase::default();
        for (i, b) in boxes.iter().enumerate() {
            bp.insert(i as u32, *b, false);
        }
        let mut found = Vec::new();
        bp.update_pairs(
            |s| boxes[s as usize],
            |a, b| found.push((a.min(b), a.max(b))),
        );
        found.sort_unstable();
        let mut brute = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if boxes[i].overlaps(&boxes[j]) {
                    brute.push((i as u32, j as u32));
                }
            }
        }
        assert_eq!(found, brute);
    }
}
