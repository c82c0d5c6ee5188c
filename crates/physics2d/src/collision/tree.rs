//! A dynamic bounding-volume tree (Box2D's `b2DynamicTree`): leaves hold shape boxes, inner
//! nodes the union of their children. Leaves are inserted where the summed perimeter grows
//! least and the tree is kept height-balanced by rotations, so a box query visits
//! `O(log n + k)` nodes.
//!
//! Nodes live in one array with a free list: once the tree has held `n` leaves, inserting and
//! moving up to `n` allocates nothing.

use super::Aabb;

const NULL: u32 = u32::MAX;

#[derive(Clone, Copy, Debug)]
struct Node {
    aabb: Aabb,
    /// Parent node, or the next free node while on the free list.
    parent: u32,
    child1: u32,
    child2: u32,
    /// 0 for a leaf; -1 while free.
    height: i32,
    /// The leaf's user value (a shape index).
    item: u32,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.child1 == NULL
    }
}

/// Perimeter: the 2D surface-area heuristic's cost of a box (m).
fn perimeter(b: &Aabb) -> f64 {
    2.0 * ((b.max.x - b.min.x) + (b.max.y - b.min.y))
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Tree {
    nodes: Vec<Node>,
    root: Option<u32>,
    free: Option<u32>,
    stack: Vec<u32>,
}

impl Tree {
    fn allocate(&mut self) -> u32 {
        let node = Node {
            aabb: Aabb::new(glam::DVec2::ZERO, glam::DVec2::ZERO),
            parent: NULL,
            child1: NULL,
            child2: NULL,
            height: 0,
            item: NULL,
        };
        match self.free {
            Some(i) => {
                let next = self.nodes[i as usize].parent;
                self.free = (next != NULL).then_some(next);
                self.nodes[i as usize] = node;
                i
            }
            None => {
                self.nodes.push(node);
                (self.nodes.len() - 1) as u32
            }
        }
    }

    fn release(&mut self, i: u32) {
        let n = &mut self.nodes[i as usize];
        n.parent = self.free.unwrap_or(NULL);
        n.height = -1;
        self.free = Some(i);
    }

    /// Adds a leaf holding `item` with box `aabb`; returns the leaf's id.
    pub(crate) fn create(&mut self, aabb: Aabb, item: u32) -> u32 {
        let leaf = self.allocate();
        self.nodes[leaf as usize].aabb = aabb;
        self.nodes[leaf as usize].item = item;
        self.insert_leaf(leaf);
        leaf
    }

    /// Removes a leaf made by [`Tree::create`].
    pub(crate) fn destroy(&mut self, leaf: u32) {
        self.remove_leaf(leaf);
        self.release(leaf);
    }

    /// Gives a leaf a new box.
    pub(crate) fn set_aabb(&mut self, leaf: u32, aabb: Aabb) {
        self.remove_leaf(leaf);
        self.nodes[leaf as usize].aabb = aabb;
        self.insert_leaf(leaf);
    }

    /// A leaf's box.
    pub(crate) fn aabb(&self, leaf: u32) -> Aabb {
        self.nodes[leaf as usize].aabb
    }

    /// Calls `f(item)` for every leaf whose box overlaps `aabb` (touching counts).
    pub(crate) fn query(&mut self, aabb: &Aabb, mut f: impl FnMut(u32)) {
        let Some(root) = self.root else { return };
        self.stack.clear();
        self.stack.push(root);
        while let Some(i) = self.stack.pop() {
            let n = &self.nodes[i as usize];
            if !n.aabb.overlaps(aabb) {
                continue;
            }
            if n.is_leaf() {
                f(n.item);
            } else {
                self.stack.push(n.child1);
                self.stack.push(n.child2);
            }
        }
    }

    fn insert_leaf(&mut self, leaf: u32) {
        let Some(root) = self.root else {
            self.root = Some(leaf);
            self.nodes[leaf as usize].parent = NULL;
            return;
        };
        let leaf_box = self.nodes[leaf as usize].aabb;

        // Descend to the sibling whose union with the leaf costs least (Box2D v2.4's
        // heuristic: the perimeter added here and below).
        let mut index = root;
        while !self.nodes[index as usize].is_leaf() {
            let n = self.nodes[index as usize];
            let area = perimeter(&n.aabb);
            let combined = perimeter(&n.aabb.union(&leaf_box));
            // Cost of making a new parent for this node and the leaf.
            let cost = 2.0 * combined;
            // Minimum cost of pushing the leaf further down.
            let inheritance = 2.0 * (combined - area);
            let child_cost = |c: &Node| {
                let u = perimeter(&c.aabb.union(&leaf_box));
                if c.is_leaf() {
                    u + inheritance
                } else {
                    u - perimeter(&c.aabb) + inheritance
                }
            };
            let cost1 = child_cost(&self.nodes[n.child1 as usize]);
            let cost2 = child_cost(&self.nodes[n.child2 as usize]);
            if cost < cost1 && cost < cost2 {
                break;
            }
            index = if cost1 < cost2 { n.child1 } else { n.child2 };
        }
        let sibling = index;

        // A new parent for the sibling and the leaf.
        let old_parent = self.nodes[sibling as usize].parent;
        let parent = self.allocate();
        let sibling_node = self.nodes[sibling as usize];
        {
            let p = &mut self.nodes[parent as usize];
            p.parent = old_parent;
            p.aabb = leaf_box.union(&sibling_node.aabb);
            p.height = sibling_node.height + 1;
            p.child1 = sibling;
            p.child2 = leaf;
        }
        self.nodes[sibling as usize].parent = parent;
        self.nodes[leaf as usize].parent = parent;
        self.replace_child(old_parent, sibling, parent);
        self.refit_from(parent);
    }

    fn remove_leaf(&mut self, leaf: u32) {
        if self.root == Some(leaf) {
            self.root = None;
            return;
        }
        let parent = self.nodes[leaf as usize].parent;
        let p = self.nodes[parent as usize];
        let sibling = if p.child1 == leaf { p.child2 } else { p.child1 };
        let grand = p.parent;
        self.replace_child(grand, parent, sibling);
        self.nodes[sibling as usize].parent = grand;
        self.release(parent);
        if grand != NULL {
            self.refit_from(grand);
        }
    }

    /// Puts `new` where `old` was among `parent`'s children (`parent` NULL: at the root).
    fn replace_child(&mut self, parent: u32, old: u32, new: u32) {
        if parent == NULL {
            self.root = Some(new);
            return;
        }
        let p = &mut self.nodes[parent as usize];
        if p.child1 == old {
            p.child1 = new;
        } else {
            p.child2 = new;
        }
    }

    /// Walks from `index` to the root, rebalancing and refitting boxes and heights.
    fn refit_from(&mut self, mut index: u32) {
        while index != NULL {
            index = self.balance(index);
            let n = self.nodes[index as usize];
            let (c1, c2) = (self.nodes[n.child1 as usize], self.nodes[n.child2 as usize]);
            let node = &mut self.nodes[index as usize];
            node.height = 1 + c1.height.max(c2.height);
            node.aabb = c1.aabb.union(&c2.aabb);
            index = node.parent;
        }
    }

    /// If node `a` is out of balance, rotates its taller child up; returns the node now at
    /// `a`'s place.
    fn balance(&mut self, a: u32) -> u32 {
        let na = self.nodes[a as usize];
        if na.is_leaf() || na.height < 2 {
            return a;
        }
        let (b, c) = (na.child1, na.child2);
        let balance = self.nodes[c as usize].height - self.nodes[b as usize].height;
        if balance > 1 {
            self.rotate_up(a, c, b);
            c
        } else if balance < -1 {
            self.rotate_up(a, b, c);
            b
        } else {
            a
        }
    }

    /// Rotates `up` (a child of `a`, with `other` the other child) into `a`'s place; `a` keeps
    /// the lower of `up`'s children and `up` keeps the taller one.
    fn rotate_up(&mut self, a: u32, up: u32, other: u32) {
        let nu = self.nodes[up as usize];
        let (f, g) = (nu.child1, nu.child2);
        let a_parent = self.nodes[a as usize].parent;
        // `up` takes `a`'s place.
        self.nodes[up as usize].child1 = a;
        self.nodes[up as usize].parent = a_parent;
        self.nodes[a as usize].parent = up;
        self.replace_child(a_parent, a, up);
        let (nf, ng) = (self.nodes[f as usize], self.nodes[g as usize]);
        let (keep, give) = if nf.height > ng.height {
            (f, g)
        } else {
            (g, f)
        };
        // `up` keeps the taller grandchild; `a` gets the other in `up`'s old slot.
        self.nodes[up as usize].child2 = keep;
        self.replace_child(a, up, give);
        self.nodes[give as usize].parent = a;
        let (no, ngive) = (self.nodes[other as usize], self.nodes[give as usize]);
        let na = &mut self.nodes[a as usize];
        na.aabb = no.aabb.union(&ngive.aabb);
        na.height = 1 + no.height.max(ngive.height);
        let (na, nkeep) = (self.nodes[a as usize], self.nodes[keep as usize]);
        let nu = &mut self.nodes[up as usize];
        nu.aabb = na.aabb.union(&nkeep.aabb);
        nu.height = 1 + na.height.max(nkeep.height);
    }

    /// Height of the tree (0: one leaf), for tests.
    #[cfg(test)]
    fn height(&self) -> i32 {
        self.root.map_or(-1, |r| self.nodes[r as usize].height)
    }

    /// Checks parent links, boxes and heights, for tests.
    #[cfg(test)]
    fn validate(&self) {
        let Some(root) = self.root else { return };
        assert_eq!(self.nodes[root as usize].parent, NULL);
        let mut stack = vec![root];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i as usize];
            if n.is_leaf() {
                assert_eq!(n.height, 0);
                continue;
            }
            let (c1, c2) = (self.nodes[n.child1 as usize], self.nodes[n.child2 as usize]);
            assert_eq!(c1.parent, i);
            assert_eq!(c2.parent, i);
            assert_eq!(n.height, 1 + c1.height.max(c2.height));
            assert_eq!(n.aabb, c1.aabb.union(&c2.aabb));
            stack.push(n.child1);
            stack.push(n.child2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;

    fn boxes(spec: &[(f64, f64, f64, f64)]) -> Vec<Aabb> {
        spec.iter()
            .map(|&(x, y, w, h)| Aabb::new(DVec2::new(x, y), DVec2::new(x + w, y + h)))
            .collect()
    }

    fn found(tree: &mut Tree, q: &Aabb) -> Vec<u32> {
        let mut out = Vec::new();
        tree.query(q, |i| out.push(i));
        out.sort_unstable();
        out
    }

    proptest! {
        /// After inserts, moves and removals, a query finds exactly the live boxes that
        /// overlap, and the tree stays consistent.
        #[test]
        fn queries_match_brute_force(
            spec in prop::collection::vec((-20.0..20.0f64, -20.0..20.0f64, 0.0..5.0f64, 0.0..5.0f64), 1..60),
            moves in prop::collection::vec((0usize..60, -20.0..20.0f64, -20.0..20.0f64), 0..80),
            removed in prop::collection::vec(0usize..60, 0..20),
            query in (-20.0..20.0f64, -20.0..20.0f64, 0.0..10.0f64, 0.0..10.0f64),
        ) {
            let mut aabbs = boxes(&spec);
            let mut tree = Tree::default();
            let mut leaves: Vec<Option<u32>> =
                aabbs.iter().enumerate().map(|(i, b)| Some(tree.create(*b, i as u32))).collect();
            for (i, x, y) in moves {
                let i = i % aabbs.len();
                let size = aabbs[i].max - aabbs[i].min;
                aabbs[i] = Aabb::new(DVec2::new(x, y), DVec2::new(x, y) + size);
                if let Some(leaf) = leaves[i] {
                    tree.set_aabb(leaf, aabbs[i]);
                }
            }
            for i in removed {
                let i = i % aabbs.len();
                if let Some(leaf) = leaves[i].take() {
                    tree.destroy(leaf);
                }
            }
            tree.validate();
            let q = boxes(&[query])[0];
            let brute: Vec<u32> = (0..aabbs.len())
                .filter(|&i| leaves[i].is_some() && aabbs[i].overlaps(&q))
                .map(|i| i as u32)
                .collect();
            prop_assert_eq!(found(&mut tree, &q), brute);
        }
    }

    #[test]
    fn a_row_of_boxes_gives_a_shallow_tree() {
        let mut tree = Tree::default();
        for i in 0..1024 {
            let x = f64::from(i);
            tree.create(Aabb::new(DVec2::new(x, 0.0), DVec2::new(x + 0.5, 0.5)), i);
        }
        tree.validate();
        // A balanced tree of 1024 leaves has height 10; the rotations keep it near that.
        assert!(tree.height() <= 20, "height {}", tree.height());
        let q = Aabb::new(DVec2::new(10.2, 0.1), DVec2::new(12.2, 0.2));
        assert_eq!(found(&mut tree, &q), vec![10, 11, 12]);
    }

    #[test]
    fn freed_nodes_are_reused() {
        let mut tree = Tree::default();
        let leaves: Vec<u32> = (0..100)
            .map(|i| {
                let x = f64::from(i);
                tree.create(Aabb::new(DVec2::new(x, 0.0), DVec2::new(x + 1.0, 1.0)), i)
            })
            .collect();
        let capacity = tree.nodes.len();
        for (k, &leaf) in leaves.iter().enumerate() {
            let x = 100.0 - k as f64;
            tree.set_aabb(
                leaf,
                Aabb::new(DVec2::new(x, 2.0), DVec2::new(x + 1.0, 3.0)),
            );
        }
        assert_eq!(tree.nodes.len(), capacity);
        tree.validate();
    }
}
