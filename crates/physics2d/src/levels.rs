//! Dependency levels of a constraint sequence, for solving constraints side by side with
//! results bit for bit equal to solving them in sequence, and the colour order that makes a
//! joint sequence's levels few and full.
//!
//! Sequential impulses are order-dependent only through the bodies constraints share: a row
//! reads and writes the velocities of its own bodies and nothing else (a static body's velocity
//! stays zero whoever writes it). Giving each constraint the level after the last earlier
//! constraint on either of its moving bodies keeps every body's sequence of constraints when
//! the levels run in order, and no two constraints of one level share a moving body, so a
//! level's constraints may run in any order, or together in SIMD lanes.
//!
//! A ragdoll's joints in the order they were made (down the spine, out each limb) make as many
//! levels as its longest chain of joints, most of them one to three joints wide. [`Colours`]
//! orders them as Box2D v3 colours its constraints, so that levels are few and full: greedy
//! edge colouring, each joint taking the least used colour that no earlier joint on its moving
//! bodies has. The order depends on the joints and their bodies only, never on the lane width,
//! so the results do not either.

/// Scratch for sorting a sequence of constraints by level; allocation-free once warm.
#[derive(Clone, Debug, Default)]
pub(crate) struct Levels {
    last_level: Vec<u32>,
    levels: Vec<u32>,
    starts: Vec<u32>,
    next: Vec<u32>,
    by_level: Vec<u32>,
}

impl Levels {
    /// Sorts constraints by level. `bodies` yields each constraint's two body slots in solve
    /// order ([`u32::MAX`] for none); `fixed[b]` says whether body slot `b` never moves (static
    /// or destroyed), so sharing it orders nothing.
    pub(crate) fn sort(&mut self, bodies: impl Iterator<Item = [u32; 2]>, fixed: &[bool]) {
        self.last_level.clear();
        self.last_level.resize(fixed.len(), 0);
        self.levels.clear();
        let mut top = 0;
        for pair in bodies {
            let moving = |b: u32| b != u32::MAX && !fixed[b as usize];
            let level = 1 + pair
                .iter()
                .filter(|&&b| moving(b))
                .map(|&b| self.last_level[b as usize])
                .max()
                .unwrap_or(0);
            for b in pair {
                if moving(b) {
                    self.last_level[b as usize] = level;
                }
            }
            self.levels.push(level);
            top = top.max(level);
        }
        // Counting sort by level, keeping the sequence order within a level.
        self.starts.clear();
        self.starts.resize(top as usize + 2, 0);
        for &l in &self.levels {
            self.starts[l as usize + 1] += 1;
        }
        for i in 1..self.starts.len() {
            self.starts[i] += self.starts[i - 1];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.starts);
        self.by_level.clear();
        self.by_level.resize(self.levels.len(), 0);
        for (i, &l) in self.levels.iter().enumerate() {
            self.by_level[self.next[l as usize] as usize] = i as u32;
            self.next[l as usize] += 1;
        }
    }

    /// The constraints (indices into the sorted sequence) of each level, in level order.
    pub(crate) fn each(&self) -> impl Iterator<Item = &[u32]> {
        self.starts
            .windows(2)
            .skip(1)
            .map(|w| &self.by_level[w[0] as usize..w[1] as usize])
    }
}

/// Colours taken one bit each; constraints past them are levelled (see [`Colours::order`]).
const MAX_COLOURS: usize = 64;

/// Scratch for ordering a sequence of constraints by colour; allocation-free once warm.
#[derive(Clone, Debug, Default)]
pub(crate) struct Colours {
    /// By body slot: the colours its constraints took so far, one bit each.
    taken: Vec<u64>,
    /// By body slot: the level of its last constraint past the bit colours (0 for none).
    overflow: Vec<u32>,
    /// By constraint, in sequence order: its colour.
    colour: Vec<u32>,
    /// By colour: how many constraints took it, then where its first goes in the order.
    count: Vec<u32>,
    /// Where each colour's constraints start in `order`, and where the last ends.
    starts: Vec<u32>,
    /// The sequence's indices by colour, in sequence order within a colour.
    order: Vec<u32>,
}

impl Colours {
    /// Colours a sequence of constraints and returns its indices by colour: colour by colour
    /// in the order they were opened, in sequence order within each. `bodies` yields each
    /// constraint's two body slots in sequence order ([`u32::MAX`] for none); `fixed[b]` says
    /// whether body slot `b` never moves (static or destroyed), so sharing it orders nothing.
    /// Each constraint takes, of the colours that no earlier constraint on either of its
    /// moving bodies took, the one that fewest took so far (the first of those tied), or a new
    /// colour if none is free, so the colours fill about equally. Past [`MAX_COLOURS`], a
    /// constraint takes the colour after them of its dependency level among the constraints
    /// past them.
    ///
    /// No two constraints of one colour share a moving body, so each colour, in order, is a
    /// level of the colour order: the colours solved one after the other, each one's
    /// constraints in any order or side by side, give the colour order's sequential results
    /// (see [`Colours::each`]).
    pub(crate) fn order(
        &mut self,
        bodies: impl Iterator<Item = [u32; 2]>,
        fixed: &[bool],
    ) -> &[u32] {
        self.taken.clear();
        self.taken.resize(fixed.len(), 0);
        self.overflow.clear();
        self.overflow.resize(fixed.len(), 0);
        self.colour.clear();
        self.count.clear();
        for pair in bodies {
            let moving = |b: &&u32| **b != u32::MAX && !fixed[**b as usize];
            let taken = pair
                .iter()
                .filter(moving)
                .fold(0, |t, &b| t | self.taken[b as usize]);
            let open = self.count.len().min(MAX_COLOURS);
            let free = (0..open).filter(|&c| taken & (1 << c) == 0);
            let colour = match free.min_by_key(|&c| self.count[c]) {
                Some(c) => c,
                None if open < MAX_COLOURS => open,
                None => {
                    let level = 1 + pair
                        .iter()
                        .filter(moving)
                        .map(|&b| self.overflow[b as usize])
                        .max()
                        .unwrap_or(0);
                    for &b in pair.iter().filter(moving) {
                        self.overflow[b as usize] = level;
                    }
                    MAX_COLOURS - 1 + level as usize
                }
            };
            if colour >= self.count.len() {
                self.count.resize(colour + 1, 0);
            }
            self.count[colour] += 1;
            if colour < MAX_COLOURS {
                for &b in pair.iter().filter(moving) {
                    self.taken[b as usize] |= 1 << colour;
                }
            }
            self.colour.push(colour as u32);
        }
        // Counting sort by colour, keeping the sequence order within a colour.
        self.starts.clear();
        let mut start = 0;
        for n in &mut self.count {
            self.starts.push(start);
            (*n, start) = (start, start + *n);
        }
        self.starts.push(start);
        self.order.clear();
        self.order.resize(self.colour.len(), 0);
        for (i, &c) in self.colour.iter().enumerate() {
            let at = &mut self.count[c as usize];
            self.order[*at as usize] = i as u32;
            *at += 1;
        }
        &self.order
    }

    /// The last [`Colours::order`]'s constraints (indices into its sequence) of each colour, in
    /// order: levels of the colour order (no two of one share a moving body).
    pub(crate) fn each(&self) -> impl Iterator<Item = &[u32]> {
        self.starts
            .windows(2)
            .map(|w| &self.order[w[0] as usize..w[1] as usize])
            .filter(|c| !c.is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_keep_each_bodys_order_and_separate_shared_bodies() {
        // Bodies 0..4; body 4 is static.
        let fixed = [false, false, false, false, true];
        let seq = [[0, 1], [2, 3], [1, 2], [0, 4], [3, 4], [u32::MAX, 0]];
        let mut levels = Levels::default();
        levels.sort(seq.iter().copied(), &fixed);
        let each: Vec<Vec<u32>> = levels.each().map(<[u32]>::to_vec).collect();
        // [0,1] and [2,3] share nothing; [1,2] needs both; [0,4] and [3,4] share only the
        // static body; the drag-like [-, 0] comes after [0,4].
        assert_eq!(each, vec![vec![0, 1], vec![2, 3, 4], vec![5]]);
    }
}

#[cfg(test)]
mod colour_tests {
    use super::*;
    use crate::samples::human16;
    use proptest::prelude::*;

    #[test]
    fn a_human_skeletons_joints_take_four_colours_of_four() {
        // The thorax carries four joints (spine, neck, both shoulders): four colours is the
        // fewest; in the order made, the joints' levels were seven, two of them one joint wide.
        let spec = human16();
        let bodies: Vec<[u32; 2]> = spec
            .joints
            .iter()
            .map(|j| [j.parent as u32, j.child as u32])
            .collect();
        let fixed = vec![false; spec.links.len()];
        let mut colours = Colours::default();
        colours.order(bodies.iter().copied(), &fixed);
        let widths: Vec<usize> = colours.each().map(<[u32]>::len).collect();
        assert_eq!(widths, vec![4, 4, 4, 3]);
        let mut levels = Levels::default();
        levels.sort(bodies.iter().copied(), &fixed);
        assert_eq!(levels.each().count(), 7);
    }

    #[test]
    fn constraints_past_the_bit_colours_are_levelled() {
        // 100 constraints on body 0 (a hub): 64 colours, then one level each.
        let bodies: Vec<[u32; 2]> = (1..=100).map(|b| [0, b]).collect();
        let fixed = vec![false; 101];
        let mut colours = Colours::default();
        colours.order(bodies.iter().copied(), &fixed);
        let groups: Vec<Vec<u32>> = colours.each().map(<[u32]>::to_vec).collect();
        assert_eq!(groups, (0..100).map(|i| vec![i]).collect::<Vec<_>>());
        // With the hub fixed, nothing is shared: one colour.
        let fixed: Vec<bool> = (0..101).map(|b| b == 0).collect();
        colours.order(bodies.iter().copied(), &fixed);
        assert_eq!(colours.each().count(), 1);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        #[test]
        fn colours_are_a_reordering_that_separates_shared_bodies(
            pairs in prop::collection::vec((0u32..12, 0u32..12, 0u32..4), 0..60),
        ) {
            // Bodies 0..12 (10 and 11 fixed); some constraints have no body A (a drag joint).
            let fixed: Vec<bool> = (0..12).map(|b| b >= 10).collect();
            let bodies: Vec<[u32; 2]> = pairs
                .iter()
                .filter(|(a, b, _)| a != b)
                .map(|&(a, b, none)| [if none == 0 { u32::MAX } else { a }, b])
                .collect();
            let mut colours = Colours::default();
            let order = colours.order(bodies.iter().copied(), &fixed).to_vec();
            let colour = colours.colour.clone();
            // A permutation, colour by colour, sequence order within each colour.
            let mut seen = order.clone();
            seen.sort_unstable();
            prop_assert_eq!(seen, (0..bodies.len() as u32).collect::<Vec<_>>());
            for w in order.windows(2) {
                let (c0, c1) = (colour[w[0] as usize], colour[w[1] as usize]);
                prop_assert!(c0 < c1 || (c0 == c1 && w[0] < w[1]));
            }
            // No two constraints of a colour share a moving body.
            let moving = |b: u32| b != u32::MAX && !fixed[b as usize];
            for (i, p) in bodies.iter().enumerate() {
                for (j, q) in bodies.iter().enumerate().skip(i + 1) {
                    if colour[i] == colour[j] {
                        prop_assert!(!p.iter().any(|&b| moving(b) && q.contains(&b)));
                    }
                }
            }
            // Greedy colouring's bound: a constraint meets at most 2 (degree - 1) others.
            let degree = (0..12u32)
                .filter(|&b| moving(b))
                .map(|b| bodies.iter().filter(|p| p.contains(&b)).count())
                .max()
                .unwrap_or(0);
            let used = colour.iter().map(|&c| c as usize + 1).max().unwrap_or(0);
            prop_assert!(used <= (2 * degree).saturating_sub(1).max(1));
            // The colours are the order's slices, in order.
            let joined: Vec<u32> = colours.each().flatten().copied().collect();
            prop_assert_eq!(&joined, &order);
            // The same sequence gives the same order, with warm scratch.
            prop_assert_eq!(colours.order(bodies.iter().copied(), &fixed), &order[..]);
        }
    }
}
