//! How evenly the fluid particles are spread: the closest pair of fluid particles and how
//! many pairs are closer than `CLOSE_PAIR_IN_H`, for the diagnostics at each output.
//!
//! SPH with the cubic spline at h = 2 dx lets particles clump into pairs where the flow
//! strains them for long (the pairing instability): the corrected pressure gradient does not
//! push two particles apart at close range. The 32 D Re = 100 runs of
//! validation/cylinder_re100 without particle shifting had pairs under a tenth of a spacing
//! from t = 10 on (3-7 of them, up to 109 at t = 40-50); one of those runs later blew up at
//! such a spot in its wake. With shifting the closest pair stayed above 0.13 h. The figure
//! is cheap to watch (a search per output) and comes long before any failure.

use throughflow_neighbors::{NeighborList, NeighborSearch};

use super::Simulation;
use crate::kernel::support;
use crate::particles::ParticleKind;

/// A pair of fluid particles closer than this many (mean) smoothing lengths is counted as
/// clumped: a tenth of a spacing at h = 2 dx, 0.065 of one at h = 1.3 dx. A lattice, or a
/// flow that keeps its particles spread, has none.
pub const CLOSE_PAIR_IN_H: f64 = 0.05;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleDistribution {
    /// The smallest distance between two fluid particles over their mean h (inf without a
    /// pair within the kernel's support).
    pub closest_pair_in_h: f64,
    /// The fluid pairs closer than `CLOSE_PAIR_IN_H` mean smoothing lengths.
    pub close_pairs: usize,
}

impl<const D: usize> Simulation<D> {
    /// The fluid particles' closest pair and close-pair count, now (a search of its own:
    /// called at outputs, not in the step). None if that search fails.
    pub fn particle_distribution(&self) -> Option<ParticleDistribution> {
        let lists = self.present_neighbor_lists()?;
        let p = &self.particles;
        let mut found = ParticleDistribution {
            closest_pair_in_h: f64::INFINITY,
            close_pairs: 0,
        };
        for i in 0..p.len().min(lists.len()) {
            if p.kind[i] != ParticleKind::Fluid {
                continue;
            }
            for &j in lists.neighbors(i) {
                let j = j as usize;
                // Each pair once (the lists are symmetric), fluid with fluid only.
                if j <= i || p.kind[j] != ParticleKind::Fluid {
                    continue;
                }
                let gap = self.sbox.displacement(&p.x[i], &p.x[j]);
                let r = crate::vector::norm(&gap) / (0.5 * (p.h[i] + p.h[j]));
                found.closest_pair_in_h = found.closest_pair_in_h.min(r);
                if r < CLOSE_PAIR_IN_H {
                    found.close_pairs += 1;
                }
            }
        }
        Some(found)
    }

    /// Neighbour lists of the particles as they are now, from a search of its own (so the
    /// step's search, and with it the order of the step's sums, is untouched: the step's
    /// lists predate the births and removals of its life cycle). None if the search fails.
    pub(super) fn present_neighbor_lists(&self) -> Option<NeighborList> {
        let mut positions = self.particles.x.clone();
        for x in positions.iter_mut() {
            self.sbox.wrap(x); // shifting may have moved a particle across a periodic side
        }
        let radii: Vec<f64> = self.particles.h.iter().map(|&h| support(h)).collect();
        let mut lists = NeighborList::default();
        NeighborSearch::new()
            .update(&self.sbox, &positions, &radii, &mut lists)
            .ok()?;
        Some(lists)
    }
}
