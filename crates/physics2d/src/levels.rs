//! Dependency levels of a constraint sequence, for solving constraints side by side with
//! results bit for bit equal to solving them in sequence.
//!
//! Sequential impulses are order-dependent only through the bodies constraints share: a row
//! reads and writes the velocities of its own bodies and nothing else (a static body's velocity
//! stays zero whoever writes it). Giving each constraint the level after the last earlier
//! constraint on either of its moving bodies keeps every body's sequence of constraints when
//! the levels run in order, and no two constraints of one level share a moving body, so a
//! level's constraints may run in any order, or together in SIMD lanes.

/// Scratch for sorting a sequence of constraints by level; allocation-free once warm.
#[derive(Debug, Default)]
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
