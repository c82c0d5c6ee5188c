//! Broad phase: a dynamic tree of the shapes' enlarged boxes, searched only for the shapes that
//! moved.
//!
//! The boxes are enlarged ("fat", as Box2D's): a shape's box in the tree changes only when the
//! shape leaves it, and then the shape is marked as moved. The pair update queries the tree for
//! the moved shapes alone, so a settled or slowly moving world costs nothing here. Pairs between
//! shapes that did not move cannot have changed, so the caller keeps those. When the rules for
//! pairs change (joints, which disable collision between the bodies they join) every shape
//! counts as moved. Static-static pairs are never reported.

use super::Aabb;
use super::tree::Tree;

const NO_LEAF: u32 = u32::MAX;

/// The broad phase: one tree leaf per shape.
#[derive(Clone, Debug, Default)]
pub(crate) struct BroadPhase {
    tree: Tree,
    /// Per shape slot: its leaf in the tree, `NO_LEAF` for none.
    leaves: Vec<u32>,
    is_static: Vec<bool>,
    /// Shapes whose box or kind changed since the last pair update, and a flag per slot.
    moved: Vec<u32>,
    is_moved: Vec<bool>,
    /// Set when the rules for pairs changed: the next update searches for every shape.
    pub dirty: bool,
    /// How many times a shape got a new box (for the tests of the boxes' prediction).
    #[cfg(test)]
    pub(crate) boxes_moved: usize,
}

impl BroadPhase {
    fn mark_moved(&mut self, shape: u32) {
        let s = shape as usize;
        if !self.is_moved[s] {
            self.is_moved[s] = true;
            self.moved.push(shape);
        }
    }

    pub(crate) fn insert(&mut self, shape: u32, aabb: Aabb, is_static: bool) {
        let s = shape as usize;
        if self.leaves.len() <= s {
            self.leaves.resize(s + 1, NO_LEAF);
            self.is_static.resize(s + 1, false);
            self.is_moved.resize(s + 1, false);
        }
        self.leaves[s] = self.tree.create(aabb, shape);
        self.is_static[s] = is_static;
        self.mark_moved(shape);
    }

    /// Drops a shape's proxy; the caller drops its contacts.
    pub(crate) fn remove(&mut self, shape: u32) {
        let s = shape as usize;
        if let Some(&leaf) = self.leaves.get(s)
            && leaf != NO_LEAF
        {
            self.tree.destroy(leaf);
            self.leaves[s] = NO_LEAF;
        }
    }

    pub(crate) fn set_static(&mut self, shape: u32, is_static: bool) {
        if let Some(flag) = self.is_static.get_mut(shape as usize) {
            *flag = is_static;
            self.mark_moved(shape);
        }
    }

    /// Gives a shape's proxy a new (enlarged) box and marks it as moved.
    pub(crate) fn set_aabb(&mut self, shape: u32, aabb: Aabb) {
        let s = shape as usize;
        if let Some(&leaf) = self.leaves.get(s)
            && leaf != NO_LEAF
        {
            self.tree.set_aabb(leaf, aabb);
            self.mark_moved(shape);
            #[cfg(test)]
            {
                self.boxes_moved += 1;
            }
        }
    }

    /// Whether the pair set may have changed since the last [`BroadPhase::update_pairs`].
    pub(crate) fn needs_update(&self) -> bool {
        self.dirty || !self.moved.is_empty()
    }

    /// Whether `shape` moved since the last pair update: its pairs are the ones reported by
    /// the coming or running update, the others still hold. Valid until
    /// [`BroadPhase::finish_update`].
    pub(crate) fn moved(&self, shape: u32) -> bool {
        self.is_moved[shape as usize]
    }

    /// Calls `pair(a, b)` once for every overlapping pair (`a` moved; not both static) that
    /// has a moved shape in it. Allocation-free once warm.
    pub(crate) fn update_pairs(&mut self, mut pair: impl FnMut(u32, u32)) {
        if self.dirty {
            self.dirty = false;
            for s in 0..self.leaves.len() {
                if self.leaves[s] != NO_LEAF {
                    self.mark_moved(s as u32);
                }
            }
        }
        let BroadPhase {
            tree,
            leaves,
            is_static,
            moved,
            is_moved,
            ..
        } = self;
        for &m in moved.iter() {
            let leaf = leaves[m as usize];
            if leaf == NO_LEAF {
                continue;
            }
            let aabb = tree.aabb(leaf);
            let m_static = is_static[m as usize];
            tree.query(&aabb, |o| {
                // A pair of two moved shapes is reported from the lower one.
                if o == m || (is_moved[o as usize] && o < m) {
                    return;
                }
                if !(m_static && is_static[o as usize]) {
                    pair(m, o);
                }
            });
        }
    }

    /// Ends a pair update: no shape counts as moved any more.
    pub(crate) fn finish_update(&mut self) {
        for &m in &self.moved {
            self.is_moved[m as usize] = false;
        }
        self.moved.clear();
    }

    /// Calls `f` for every shape whose enlarged box overlaps `aabb`.
    pub(crate) fn query(&mut self, aabb: &Aabb, f: impl FnMut(u32)) {
        self.tree.query(aabb, f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn pairs(bp: &mut BroadPhase) -> Vec<(u32, u32)> {
        let mut found = Vec::new();
        bp.update_pairs(|a, b| found.push((a.min(b), a.max(b))));
        bp.finish_update();
        found.sort_unstable();
        found
    }

    fn brute(boxes: &[Aabb], statics: &[bool], among: impl Fn(u32) -> bool) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let (a, b) = (i as u32, j as u32);
                if boxes[i].overlaps(&boxes[j])
                    && !(statics[i] && statics[j])
                    && (among(a) || among(b))
                {
                    out.push((a, b));
                }
            }
        }
        out
    }

    #[test]
    fn finds_exactly_the_overlapping_pairs_of_moved_shapes() {
        let mut boxes: Vec<Aabb> = (0..50)
            .map(|i| {
                let x = ((i * 37) % 50) as f64 * 0.3;
                let y = ((i * 11) % 7) as f64 * 0.4;
                Aabb::new(DVec2::new(x, y), DVec2::new(x + 0.5, y + 0.5))
            })
            .collect();
        let statics: Vec<bool> = (0..50).map(|i| i % 5 == 0).collect();
        let mut bp = BroadPhase::default();
        for (i, b) in boxes.iter().enumerate() {
            bp.insert(i as u32, *b, statics[i]);
        }
        // Everything is new: every pair.
        assert_eq!(pairs(&mut bp), brute(&boxes, &statics, |_| true));
        assert!(!bp.needs_update());
        // Move three shapes: only pairs with one of them.
        let moved = [3u32, 17, 18];
        for &m in &moved {
            let b = &mut boxes[m as usize];
            *b = Aabb::new(b.min + DVec2::new(1.1, 0.3), b.max + DVec2::new(1.1, 0.3));
            bp.set_aabb(m, *b);
        }
        assert_eq!(
            pairs(&mut bp),
            brute(&boxes, &statics, |s| moved.contains(&s))
        );
        // Removed shapes are gone; dirty searches everything again.
        bp.remove(17);
        bp.dirty = true;
        let live = |s: u32| s != 17;
        let all: Vec<(u32, u32)> = brute(&boxes, &statics, |_| true)
            .into_iter()
            .filter(|&(a, b)| live(a) && live(b))
            .collect();
        assert_eq!(pairs(&mut bp), all);
    }
}
