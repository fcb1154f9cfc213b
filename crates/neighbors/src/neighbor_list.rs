//! Neighbour lists, stored where the search wrote them.
//!
//! The search fills the lists in fixed chunks of cell-ordered points, one buffer per chunk.
//! The list keeps those buffers and maps each particle to its list through its sorted
//! position, instead of copying everything into one array in particle order: the copy was
//! the largest item of the solver's memory (about 190 B per particle in 2D at h = 2 dx).

use crate::search::CHUNK;

/// Neighbour lists: for particle i, `neighbors(i)` is a slice of indices j != i, sorted
/// ascending.
///
/// An empty list (zero particles) stores nothing at all, so it equals `NeighborList::default()`.
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// Particle index -> its sorted position s; the list of s lives in `chunks[s / CHUNK]`.
    pub(crate) rank: Vec<u32>,
    /// Sorted position -> start of its list within its chunk's buffer.
    pub(crate) start: Vec<u32>,
    /// Sorted position -> length of its list.
    pub(crate) len: Vec<u32>,
    /// The lists of sorted positions `k CHUNK .. (k + 1) CHUNK` back to back; entries past
    /// the last list are scratch of the search. Buffers only grow, so that the time step's
    /// rebuild allocates nothing.
    pub(crate) chunks: Vec<Vec<u32>>,
    /// Sum of list lengths.
    pub(crate) total: usize,
}

impl NeighborList {
    /// Neighbours of particle `i`, ascending. An index past the end gives an empty slice.
    #[inline]
    pub fn neighbors(&self, i: usize) -> &[u32] {
        let Some(&s) = self.rank.get(i) else {
            return &[];
        };
        let s = s as usize;
        let start = self.start[s] as usize;
        &self.chunks[s / CHUNK][start..start + self.len[s] as usize]
    }

    /// Number of particles.
    #[inline]
    pub fn len(&self) -> usize {
        self.rank.len()
    }

    /// True when there are no particles.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.rank.is_empty()
    }

    /// Sum of list lengths (each unordered pair counted twice).
    #[inline]
    pub fn total_pairs(&self) -> usize {
        self.total
    }

    /// Forget all particles, keeping the allocations for the next build.
    pub(crate) fn clear(&mut self) {
        self.rank.clear();
        self.start.clear();
        self.len.clear();
        self.total = 0;
    }

    /// Assemble from per-particle lists (already sorted). Used by the brute-force twin: the
    /// sorted position of particle i is i.
    pub(crate) fn from_lists(lists: &[Vec<u32>]) -> Self {
        let mut out = Self::default();
        for (block, block_lists) in lists.chunks(CHUNK).enumerate() {
            let mut buffer = Vec::new();
            for (k, list) in block_lists.iter().enumerate() {
                out.rank.push((block * CHUNK + k) as u32);
                out.start.push(buffer.len() as u32);
                out.len.push(list.len() as u32);
                buffer.extend_from_slice(list);
            }
            out.total += buffer.len();
            out.chunks.push(buffer);
        }
        out
    }
}

/// Equal when the particle counts and every particle's list are equal (however stored).
impl PartialEq for NeighborList {
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len()
            && (0..self.len()).all(|i| self.neighbors(i) == other.neighbors(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accessors_follow_the_lists() {
        let list = NeighborList::from_lists(&[vec![1, 2], vec![0], vec![0]]);
        assert_eq!(list.len(), 3);
        assert!(!list.is_empty());
        assert_eq!(list.neighbors(0), &[1, 2]);
        assert_eq!(list.neighbors(2), &[0]);
        assert_eq!(
            list.neighbors(3),
            &[] as &[u32],
            "past the end is empty, not a panic"
        );
        assert_eq!(list.total_pairs(), 4);
    }

    #[test]
    fn lists_past_one_chunk_are_found() {
        let lists: Vec<Vec<u32>> = (0..2 * CHUNK as u32 + 5).map(|i| vec![i + 1]).collect();
        let list = NeighborList::from_lists(&lists);
        assert_eq!(list.chunks.len(), 3);
        for (i, expected) in lists.iter().enumerate() {
            assert_eq!(list.neighbors(i), expected.as_slice());
        }
    }

    #[test]
    fn empty_list_equals_default() {
        let list = NeighborList::from_lists(&[]);
        assert_eq!(list, NeighborList::default());
        assert!(list.is_empty());
        assert_eq!(list.neighbors(0), &[] as &[u32]);
    }
}
