//! Neighbour collection for one fixed-size chunk of cell-ordered points.
//!
//! For each cell, the candidates of its block are gathered once, sorted by original index,
//! into a contiguous array shared by every point of the cell (hot in cache). The per-point
//! loop is then a branch-free filter whose output is already in ascending order.
//!
//! The block is the 3^D cells around the cell when the cells are as wide as the pair reach
//! (equal radii). With mixed radii the cells are narrower (see `Grid::build`): the block
//! then reaches as far as the cell's largest radius and the build's largest could pair, and
//! takes only the cells near enough for their own largest radius.

use crate::grid::Grid;
use crate::search_box::minimum_image;
use crate::SearchBox;

/// The points of the block around the current cell, ascending by original index: one
/// chunk's scratch, kept between builds so that steady-state builds do not allocate.
#[derive(Default)]
pub(crate) struct Candidates<const D: usize> {
    /// (original index << 32 | sorted position), sorted.
    keys: Vec<u64>,
    points: Vec<[f64; D]>,
    radii: Vec<f64>,
    ids: Vec<u32>,
}

/// Read-only view of a finished counting sort, shared by the parallel chunk workers.
pub(crate) struct CellView<'a, const D: usize> {
    pub sbox: &'a SearchBox<D>,
    pub grid: &'a Grid<D>,
    pub cell_of: &'a [u32],
    pub cell_start: &'a [u32],
    pub order: &'a [u32],
    pub points: &'a [[f64; D]],
    pub radii: &'a [f64],
    /// Cell id -> largest radius of its points.
    pub cell_max_radius: &'a [f64],
    pub max_radius: f64,
    /// Some(r) when every radius equals r: the pair reach is then one constant.
    pub uniform_radius: Option<f64>,
}

impl<const D: usize> CellView<'_, D> {
    /// Lists of sorted positions `first .. first + starts.len()`, written back to back to
    /// `indices` (entries past the last list are scratch the branch-free filter may write
    /// into; the vector only grows); `starts`/`lens` receive each list's place there.
    pub fn fill_chunk(
        &self,
        first: usize,
        indices: &mut Vec<u32>,
        candidates: &mut Candidates<D>,
        starts: &mut [u32],
        lens: &mut [u32],
    ) {
        let mut used = 0;
        let end = first + starts.len();
        let mut s = first;
        while s < end {
            let cell = self.cell_of[self.order[s] as usize] as usize;
            let cell_end = (self.cell_start[cell + 1] as usize).min(end);
            let coords = self.grid.coords_of(cell);
            let reach = self.gather_candidates(cell, &coords, candidates);
            let needs_image = self.grid.block_needs_image(&coords, &reach);
            let m = candidates.ids.len();
            for s in s..cell_end {
                if indices.len() < used + m {
                    indices.resize(used + m, 0);
                }
                let out = &mut indices[used..used + m];
                let hits = match (needs_image, self.uniform_radius) {
                    (false, Some(r)) => self.filter_point::<false, true>(s, r, candidates, out),
                    (false, None) => self.filter_point::<false, false>(s, 0.0, candidates, out),
                    (true, Some(r)) => self.filter_point::<true, true>(s, r, candidates, out),
                    (true, None) => self.filter_point::<true, false>(s, 0.0, candidates, out),
                };
                starts[s - first] = used as u32;
                lens[s - first] = hits as u32;
                used += hits;
            }
            s = cell_end;
        }
    }

    /// Candidates of the block around `cell` (at `coords`), in ascending original index;
    /// returns the block's reach in cells per axis.
    fn gather_candidates(
        &self,
        cell: usize,
        coords: &[usize; D],
        c: &mut Candidates<D>,
    ) -> [usize; D] {
        c.keys.clear();
        let own_radius = self.cell_max_radius[cell];
        let reach = self.grid.block_reach(0.5 * (own_radius + self.max_radius));
        let spans = self.grid.spans_around_cell(coords, &reach);
        let mut take = |first_cell: usize, last_cell: usize| {
            let (start, stop) = (
                self.cell_start[first_cell] as usize,
                self.cell_start[last_cell + 1] as usize,
            );
            c.keys
                .extend((start..stop).map(|t| (u64::from(self.order[t]) << 32) | t as u64));
        };
        if reach.iter().all(|&k| k == 1) {
            self.grid.for_each_cell_run(&spans, &mut take);
        } else {
            self.grid
                .for_each_cell_with_gap(&spans, coords, &mut |other, gap_squared| {
                    let distance = 0.5 * (own_radius + self.cell_max_radius[other]);
                    if Grid::<D>::within_reach(gap_squared, distance) {
                        take(other, other);
                    }
                });
        }
        // Amortised over all points of the cell; cheaper than sorting each point's hits.
        c.keys.sort_unstable();
        c.points.clear();
        c.radii.clear();
        c.ids.clear();
        for &key in &c.keys {
            let t = (key & u64::from(u32::MAX)) as usize;
            c.points.push(self.points[t]);
            c.radii.push(self.radii[t]);
            c.ids.push((key >> 32) as u32);
        }
        reach
    }

    /// Writes the neighbours of sorted position `s` to the front of `out` (len = candidates),
    /// returns how many. Every candidate is written and the count advanced only on a hit: hits
    /// are ~1/3 of the candidates, so a branch would mispredict constantly.
    ///
    /// Bit for bit the brute-force criterion (`within_pair_range`): same displacement (plain
    /// subtraction is what `minimum_image` returns when the block needs no image), squares
    /// summed from 0.0 in axis order, same reach (`uniform` hoists the identical expression).
    #[inline]
    fn filter_point<const IMAGE: bool, const UNIFORM: bool>(
        &self,
        s: usize,
        uniform_radius: f64,
        c: &Candidates<D>,
        out: &mut [u32],
    ) -> usize {
        let (xi, ri, i) = (&self.points[s], self.radii[s], self.order[s]);
        let uniform_reach = 0.5 * (uniform_radius + uniform_radius);
        let uniform_reach_sq = uniform_reach * uniform_reach;
        let mut hits = 0;
        for ((xj, &rj), &j) in c.points.iter().zip(&c.radii).zip(&c.ids) {
            let mut dist_sq = 0.0;
            for axis in 0..D {
                let delta = xi[axis] - xj[axis];
                let d = if IMAGE && self.sbox.periodic[axis] {
                    minimum_image(delta, self.sbox.hi[axis] - self.sbox.lo[axis])
                } else {
                    delta
                };
                dist_sq += d * d;
            }
            let reach_sq = if UNIFORM {
                uniform_reach_sq
            } else {
                let reach = 0.5 * (ri + rj);
                reach * reach
            };
            out[hits] = j;
            hits += usize::from((dist_sq < reach_sq) & (j != i));
        }
        hits
    }
}
