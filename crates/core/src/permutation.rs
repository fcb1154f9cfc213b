//! Reordering arrays in place: `values[t] = old values[order[t]]` without a second copy.
//!
//! The store is re-sorted into the neighbour search's cell order every few steps
//! (`simulation/reorder.rs`). Gathering each field into a new vector and dropping the old one
//! costs, in a multi-threaded process, more than the copy: glibc gives each thread its own
//! malloc arena, and the old field's block goes back to the arena it came from (the thread
//! that built the store) while the new one is taken from the re-sorting thread's. At 1e5
//! particles on 2 threads the first re-sort raised the peak resident memory by 16-152 B per
//! particle from run to run (the store's size when no freed block could be reused), so the
//! 1 KB per particle of issue 8 was met in some runs and not in others
//! (`benchmarks/README.md`, row 16). Following the permutation's cycles moves every value
//! once, in place, and allocates nothing per field.

/// A permutation of `0..n` with its cycles found once, to reorder any number of arrays the
/// same way.
pub struct Permutation<'a> {
    order: &'a [u32],
    /// One index of every cycle longer than one (fixed points need no move).
    cycle_starts: Vec<u32>,
}

impl<'a> Permutation<'a> {
    /// `order[t]`: the index whose value moves to slot `t`; each index exactly once.
    ///
    /// # Panics
    /// When `order` is not a permutation of `0..order.len()`.
    pub fn new(order: &'a [u32]) -> Self {
        let n = order.len();
        let mut seen = vec![false; n];
        let mut cycle_starts = Vec::new();
        for start in 0..n {
            if seen[start] {
                continue;
            }
            let mut t = start;
            let mut length = 0;
            while !seen[t] {
                seen[t] = true;
                length += 1;
                t = order[t] as usize;
                assert!(t < n, "permutation entry {t} out of range 0..{n}");
            }
            assert_eq!(t, start, "not a permutation: index {t} appears twice");
            if length > 1 {
                cycle_starts.push(start as u32);
            }
        }
        Self {
            order,
            cycle_starts,
        }
    }

    pub fn len(&self) -> usize {
        self.order.len()
    }

    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// `values[t] = old values[order[t]]` for every t, in place.
    ///
    /// # Panics
    /// When `values` is not as long as the permutation.
    pub fn apply<T: Copy>(&self, values: &mut [T]) {
        assert_eq!(values.len(), self.order.len(), "one value per index");
        for &start in &self.cycle_starts {
            let start = start as usize;
            let first = values[start];
            let mut t = start;
            loop {
                let source = self.order[t] as usize;
                if source == start {
                    values[t] = first;
                    break;
                }
                // values[source] is still the old one: each slot is written only after it
                // has been read, one step further along the cycle.
                values[t] = values[source];
                t = source;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn gathered<T: Copy>(values: &[T], order: &[u32]) -> Vec<T> {
        order.iter().map(|&i| values[i as usize]).collect()
    }

    #[test]
    fn in_place_equals_the_gather_into_a_new_array() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [0, 1, 2, 3, 10, 1000] {
            let mut order: Vec<u32> = (0..n as u32).collect();
            order.shuffle(&mut rng);
            let values: Vec<f64> = (0..n).map(|k| 0.5 * k as f64 + 1.0).collect();
            let mut moved = values.clone();
            Permutation::new(&order).apply(&mut moved);
            assert_eq!(moved, gathered(&values, &order), "n = {n}");
        }
    }

    #[test]
    fn one_permutation_reorders_arrays_of_any_type_alike() {
        let order = [2, 0, 3, 1, 4, 6, 5];
        let permutation = Permutation::new(&order);
        let mut ids: Vec<u32> = (10..17).collect();
        let mut points: Vec<[f64; 2]> = (0..7).map(|k| [k as f64, -(k as f64)]).collect();
        permutation.apply(&mut ids);
        permutation.apply(&mut points);
        assert_eq!(ids, vec![12, 10, 13, 11, 14, 16, 15]);
        for (id, point) in ids.iter().zip(&points) {
            assert_eq!(point[0], (id - 10) as f64);
        }
    }

    #[test]
    fn the_identity_moves_nothing() {
        let order: Vec<u32> = (0..5).collect();
        let permutation = Permutation::new(&order);
        assert!(permutation.cycle_starts.is_empty());
        let mut values = vec![1, 2, 3, 4, 5];
        permutation.apply(&mut values);
        assert_eq!(values, vec![1, 2, 3, 4, 5]);
    }

    #[test]
    #[should_panic(expected = "not a permutation")]
    fn a_repeated_index_is_refused() {
        Permutation::new(&[1, 1, 0]);
    }

    #[test]
    #[should_panic(expected = "one value per index")]
    fn an_array_of_another_length_is_refused() {
        Permutation::new(&[1, 0]).apply(&mut [1.0, 2.0, 3.0]);
    }
}
