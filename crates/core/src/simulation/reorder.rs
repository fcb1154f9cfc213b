//! Keeping memory order close to space order: the store is re-sorted into the neighbour
//! search's cell order every few steps.

use super::Simulation;
use crate::permutation::Permutation;

/// Steps between re-sorts of the particle store into the search's cell order. Births append
/// and removals swap the last particle into the hole, so a long run scatters neighbours
/// over memory (a shuffled store made a step 2.1x slower at 1e5 particles and 7x at 1e6,
/// benchmarks/README.md); particles move less than a cell in 20 steps at CFL 0.25, and a
/// re-sort costs about one cell sort and one copy of the store.
pub(super) const INTERVAL_STEPS: u64 = 20;

impl<const D: usize> Simulation<D> {
    /// Sort the store into the neighbour search's cell order, with everything indexed like it
    /// (zone membership, the walls' viscous velocities; the rates travel in the store). Ids,
    /// and so every id-keyed table, are unaffected; the result depends only on the state, so
    /// runs stay deterministic and a restored run re-sorts at the same steps. On bad
    /// positions nothing moves: the search that follows reports them.
    pub(super) fn reorder_by_cell(&mut self) {
        self.fill_radii();
        let Ok(order) = self
            .search
            .cell_order(&self.sbox, &self.particles.x, &self.radii)
        else {
            return;
        };
        if order.iter().enumerate().all(|(t, &i)| i as usize == t) {
            return;
        }
        let order = order.to_vec();
        let permutation = Permutation::new(&order);
        self.particles.permute(&permutation);
        permutation.apply(&mut self.membership);
        if self.wall_viscous_velocity.len() == order.len() {
            permutation.apply(&mut self.wall_viscous_velocity);
        }
    }
}
