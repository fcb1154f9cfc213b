//! Neighbour collection for one fixed-size chunk of cell-ordered points.
//!
//! For each cell, the candidates of its block are gathered once, sorted by original index,
//! into a contiguous array shared by every point of the cell (hot in cache). The per-point
//! work is then a branch-free filter whose output is already in ascending order: one loop
//! that the compiler vectorises marks the candidates in reach, a second one compacts their
//! indices.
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
pub(crate) struct Candidates<const D: usize> {
    /// (original index << 32 | sorted position), sorted.
    keys: Vec<u64>,
    /// The candidates' coordinates, one column per axis, so that the in-reach test runs
    /// over contiguous f64 (4 candidates per AVX2 instruction).
    coords: [Vec<f64>; D],
    radii: Vec<f64>,
    ids: Vec<u32>,
    /// 1 where the candidate is in reach of the current point and is not the point itself,
    /// else 0.
    in_reach: Vec<u32>,
}

impl<const D: usize> Default for Candidates<D> {
    fn default() -> Self {
        Self {
            keys: Vec::new(),
            coords: std::array::from_fn(|_| Vec::new()),
            radii: Vec::new(),
            ids: Vec::new(),
            in_reach: Vec::new(),
        }
    }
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
        c.radii.clear();
        c.ids.clear();
        c.coords.iter_mut().for_each(Vec::clear);
        for &key in &c.keys {
            let t = (key & u64::from(u32::MAX)) as usize;
            for (column, &x) in c.coords.iter_mut().zip(&self.points[t]) {
                column.push(x);
            }
            c.radii.push(self.radii[t]);
            c.ids.push((key >> 32) as u32);
        }
        c.in_reach.resize(c.ids.len(), 0);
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
        c: &mut Candidates<D>,
        out: &mut [u32],
    ) -> usize {
        if IMAGE {
            self.mark_in_reach_with_image::<UNIFORM>(s, uniform_radius, c);
        } else {
            self.mark_in_reach::<UNIFORM>(s, uniform_radius, c);
        }
        let mut hits = 0;
        for (&j, &in_reach) in c.ids.iter().zip(&c.in_reach) {
            out[hits] = j;
            hits += in_reach as usize;
        }
        hits
    }

    /// `c.in_reach` for a block that needs no periodic image: plain differences over the
    /// coordinate columns, a loop without branches or gathers, so it is vectorised.
    #[inline]
    fn mark_in_reach<const UNIFORM: bool>(
        &self,
        s: usize,
        uniform_radius: f64,
        c: &mut Candidates<D>,
    ) {
        self.mark_with::<UNIFORM>(s, uniform_radius, c, |_, delta| delta);
    }

    /// `c.in_reach` for a block that wraps a periodic axis: the nearest image per pair.
    fn mark_in_reach_with_image<const UNIFORM: bool>(
        &self,
        s: usize,
        uniform_radius: f64,
        c: &mut Candidates<D>,
    ) {
        let sbox = self.sbox;
        self.mark_with::<UNIFORM>(s, uniform_radius, c, |axis, delta| {
            if sbox.periodic[axis] {
                minimum_image(delta, sbox.hi[axis] - sbox.lo[axis])
            } else {
                delta
            }
        });
    }

    /// The marking loop, with `component(axis, x_i - x_j)` the pair's displacement there.
    #[inline(always)]
    fn mark_with<const UNIFORM: bool>(
        &self,
        s: usize,
        uniform_radius: f64,
        c: &mut Candidates<D>,
        component: impl Fn(usize, f64) -> f64,
    ) {
        let query = self.query(s, uniform_radius);
        let (columns, radii, ids, flags) = c.columns_and_flags();
        for (k, flag) in flags.iter_mut().enumerate() {
            let mut dist_sq = 0.0;
            for axis in 0..D {
                let d = component(axis, query.x[axis] - columns[axis][k]);
                dist_sq += d * d;
            }
            *flag = query.flag::<UNIFORM>(dist_sq, radii[k], ids[k]);
        }
    }

    #[inline]
    fn query(&self, s: usize, uniform_radius: f64) -> Query<'_, D> {
        let uniform_reach = 0.5 * (uniform_radius + uniform_radius);
        Query {
            x: &self.points[s],
            radius: self.radii[s],
            id: self.order[s],
            uniform_reach_sq: uniform_reach * uniform_reach,
        }
    }
}

/// The point whose neighbours are being filtered.
struct Query<'a, const D: usize> {
    x: &'a [f64; D],
    radius: f64,
    /// Its original index (it is among its own candidates).
    id: u32,
    /// The pair reach squared when every radius is the same.
    uniform_reach_sq: f64,
}

impl<const D: usize> Query<'_, D> {
    /// 1 when a candidate at squared distance `dist_sq`, of radius `radius` and original
    /// index `id`, is a neighbour, else 0.
    #[inline]
    fn flag<const UNIFORM: bool>(&self, dist_sq: f64, radius: f64, id: u32) -> u32 {
        let reach_sq = if UNIFORM {
            self.uniform_reach_sq
        } else {
            let reach = 0.5 * (self.radius + radius);
            reach * reach
        };
        u32::from(dist_sq < reach_sq) & u32::from(id != self.id)
    }
}

impl<const D: usize> Candidates<D> {
    /// The coordinate columns, radii and ids, all of one length, beside the flags to fill.
    #[inline]
    #[allow(clippy::type_complexity)]
    fn columns_and_flags(&mut self) -> ([&[f64]; D], &[f64], &[u32], &mut [u32]) {
        let m = self.in_reach.len();
        let columns = std::array::from_fn(|axis| &self.coords[axis][..m]);
        (
            columns,
            &self.radii[..m],
            &self.ids[..m],
            &mut self.in_reach[..],
        )
    }
}
