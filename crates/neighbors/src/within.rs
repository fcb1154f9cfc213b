//! Queries at arbitrary points against the last build (field evaluation, boundary extrapolation).

use std::cell::RefCell;

use crate::search_box::norm_squared;
use crate::NeighborSearch;

thread_local! {
    /// Matches of one query, packed as (original index << 32 | sorted position) so that sorting
    /// gives ascending original index. Per thread, so concurrent queries from rayon need no lock
    /// and a time step of queries allocates nothing after warm-up.
    static MATCHES: RefCell<Vec<u64>> = const { RefCell::new(Vec::new()) };
}

impl<const D: usize> NeighborSearch<D> {
    /// After `update`, visit every point j of the last build with |displacement(x, x_j)| < radius,
    /// calling f(j, displacement(x, x_j), distance). Order: ascending j. Used to evaluate fields at
    /// arbitrary points (surface pressure, boundary extrapolation).
    ///
    /// Any `radius` is handled (larger ones just search more cells); the test is
    /// `|d|^2 < radius^2`. `x` need not be wrapped on periodic axes. A non-finite `x` or a
    /// radius that is not positive visits nothing, as does a search that was never built.
    pub fn for_each_within<F: FnMut(usize, [f64; D], f64)>(
        &self,
        x: &[f64; D],
        radius: f64,
        mut f: F,
    ) {
        if self.order.is_empty() {
            return;
        }
        let Some(spans) = self.grid.spans_around_point(x, radius) else {
            return;
        };
        let radius_sq = radius * radius;
        let mut visit = |matches: &mut Vec<u64>| {
            matches.clear();
            self.grid.for_each_cell_run(&spans, &mut |a, b| {
                let (start, stop) = (self.cell_start[a] as usize, self.cell_start[b + 1] as usize);
                for t in start..stop {
                    let d = self.sbox.displacement(x, &self.sorted_points[t]);
                    if norm_squared(&d) < radius_sq {
                        matches.push(((self.order[t] as u64) << 32) | t as u64);
                    }
                }
            });
            matches.sort_unstable();
            for &key in matches.iter() {
                let t = (key & u64::from(u32::MAX)) as usize;
                let d = self.sbox.displacement(x, &self.sorted_points[t]);
                f((key >> 32) as usize, d, norm_squared(&d).sqrt());
            }
        };
        MATCHES.with(|cell| match cell.try_borrow_mut() {
            Ok(mut matches) => visit(&mut matches),
            // `f` itself issued a query on this thread: use a fresh buffer for the inner one.
            Err(_) => visit(&mut Vec::new()),
        });
    }
}
