//! The cell-list search: counting sort of points into cells, then parallel neighbour
//! collection in fixed-size chunks of cell-ordered points (deterministic for any thread count).

use rayon::prelude::*;

use crate::chunk_worker::{Candidates, CellView};
use crate::grid::Grid;
use crate::validate::validate_inputs;
use crate::{NeighborError, NeighborList, SearchBox};

/// Points per parallel work item. Fixed, so the work split (and hence every buffer's
/// content) does not depend on the number of threads.
pub(crate) const CHUNK: usize = 1024;

/// Reusable search state: keeps its buffers between calls so a time step does not reallocate.
pub struct NeighborSearch<const D: usize> {
    pub(crate) sbox: SearchBox<D>,
    pub(crate) grid: Grid<D>,
    /// Original index -> linear cell id.
    cell_of: Vec<u32>,
    /// Cell id -> first sorted position; len = cells + 1.
    pub(crate) cell_start: Vec<u32>,
    /// Sorted (cell-major) position -> original index; stable, so ascending within a cell.
    pub(crate) order: Vec<u32>,
    /// Original index -> sorted position.
    pub(crate) rank: Vec<u32>,
    /// Points and radii copied in sorted order so each cell's candidates are contiguous in memory.
    pub(crate) sorted_points: Vec<[f64; D]>,
    sorted_radii: Vec<f64>,
    /// Cell id -> largest radius of its points (0 for an empty cell).
    cell_max_radius: Vec<f64>,
    /// Largest radius of the last build.
    max_radius: f64,
    /// Per chunk: the candidates of the cell being filled (the lists go to the output).
    scratch: Vec<Candidates<D>>,
    /// Some(r) when every radius of the last build was exactly r.
    uniform_radius: Option<f64>,
}

impl<const D: usize> Default for NeighborSearch<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> NeighborSearch<D> {
    pub fn new() -> Self {
        Self {
            sbox: SearchBox::open(),
            grid: Grid::single_cell(),
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            order: Vec::new(),
            rank: Vec::new(),
            sorted_points: Vec::new(),
            sorted_radii: Vec::new(),
            cell_max_radius: Vec::new(),
            max_radius: 0.0,
            scratch: Vec::new(),
            uniform_radius: None,
        }
    }

    /// Rebuild the grid for `points` and fill `out`: j is a neighbour of i iff
    /// |displacement(x_i, x_j)| < 0.5 * (radii\[i\] + radii\[j\])  (symmetric criterion, strict <).
    /// Points on periodic axes must already be wrapped into [lo, hi). Every radius must be
    /// positive and finite; on a periodic axis the largest radius must be < half the box length
    /// (so minimum image is valid), otherwise NeighborError::RadiusTooLarge.
    ///
    /// On error `out` is left as it was and the search forgets its previous build (so
    /// `for_each_within` visits nothing rather than stale points).
    pub fn update(
        &mut self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
        out: &mut NeighborList,
    ) -> Result<(), NeighborError> {
        if !self.sort(sbox, points, radii)? {
            out.clear();
            return Ok(());
        }
        self.collect_lists(out);
        Ok(())
    }

    /// The cell-major order of `points` without building neighbour lists: entry t is the
    /// original index of the point at sorted position t (ascending within a cell). A caller
    /// that stores its points in this order gets neighbours close in memory as well as in
    /// space. Same input rules and errors as `update`; afterwards `for_each_within` sees
    /// these points, and the lists of the last `update` are stale until the next one.
    pub fn cell_order(
        &mut self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
    ) -> Result<&[u32], NeighborError> {
        self.sort(sbox, points, radii)?;
        Ok(&self.order)
    }

    /// Validate, build the grid and sort the points into cells; false when there are no
    /// points. On error the search forgets its previous build.
    fn sort(
        &mut self,
        sbox: &SearchBox<D>,
        points: &[[f64; D]],
        radii: &[f64],
    ) -> Result<bool, NeighborError> {
        let stats = match validate_inputs(sbox, points, radii) {
            Ok(stats) => stats,
            Err(err) => {
                self.forget_build();
                return Err(err);
            }
        };
        self.sbox = *sbox;
        if points.is_empty() {
            self.forget_build();
            return Ok(false);
        }
        self.grid = Grid::build(sbox, &stats, points.len());
        self.uniform_radius = (stats.min_radius == stats.max_radius).then_some(stats.max_radius);
        self.max_radius = stats.max_radius;
        self.sort_into_cells(points, radii);
        Ok(true)
    }

    /// Number of points of the last successful build.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// True when the last build had no points (or there was none).
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// The largest radius of the last build (0 before any): a query that must find every
    /// point j with |x - x_j| < 0.5 (r + radii\[j\]) searches within 0.5 (r + max_radius).
    pub fn max_radius(&self) -> f64 {
        if self.order.is_empty() {
            0.0
        } else {
            self.max_radius
        }
    }

    fn forget_build(&mut self) {
        self.grid = Grid::single_cell();
        self.cell_of.clear();
        self.cell_start.clear();
        self.order.clear();
        self.rank.clear();
        self.sorted_points.clear();
        self.sorted_radii.clear();
        self.cell_max_radius.clear();
    }

    /// Stable counting sort of point indices by cell, then copy points and radii into that order.
    fn sort_into_cells(&mut self, points: &[[f64; D]], radii: &[f64]) {
        let n = points.len();
        let grid = &self.grid;
        self.cell_of.resize(n, 0);
        self.cell_of
            .par_iter_mut()
            .zip(points.par_iter())
            .for_each(|(cell, x)| *cell = grid.cell_of(x) as u32);

        // cell_start[c + 1] = count of c, then prefix sums: cell_start[c] = first slot of c.
        let cells = grid.num_cells();
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        for &cell in &self.cell_of {
            self.cell_start[cell as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }

        // Scatter in ascending original index (stable), using cell_start as the cursor; this
        // leaves cell_start[c] at the end of c, i.e. shifted by one cell, which we undo below.
        self.order.resize(n, 0);
        self.rank.resize(n, 0);
        for (i, &cell) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cell_start[cell as usize];
            self.order[*slot as usize] = i as u32;
            self.rank[i] = *slot;
            *slot += 1;
        }
        self.cell_start.copy_within(0..cells, 1);
        self.cell_start[0] = 0;

        self.cell_max_radius.clear();
        self.cell_max_radius.resize(cells, 0.0);
        for (&cell, &radius) in self.cell_of.iter().zip(radii) {
            let largest = &mut self.cell_max_radius[cell as usize];
            *largest = largest.max(radius);
        }

        let order = &self.order;
        self.sorted_points.resize(n, [0.0; D]);
        self.sorted_points
            .par_iter_mut()
            .zip(order.par_iter())
            .for_each(|(dst, &i)| *dst = points[i as usize]);
        self.sorted_radii.resize(n, 0.0);
        self.sorted_radii
            .par_iter_mut()
            .zip(order.par_iter())
            .for_each(|(dst, &i)| *dst = radii[i as usize]);
    }

    /// Neighbour lists of every point, computed per chunk of cell-ordered points into the
    /// chunk buffers of `out`, which keeps them where they were written (no copy into
    /// particle order; see `NeighborList`).
    fn collect_lists(&mut self, out: &mut NeighborList) {
        let n = self.order.len();
        let n_chunks = n.div_ceil(CHUNK);
        if self.scratch.len() < n_chunks {
            self.scratch.resize_with(n_chunks, Candidates::default);
        }
        if out.chunks.len() < n_chunks {
            out.chunks.resize_with(n_chunks, Vec::new);
        }
        out.start.resize(n, 0);
        out.len.resize(n, 0);
        out.rank.clear();
        out.rank.extend_from_slice(&self.rank);
        let cells = CellView {
            sbox: &self.sbox,
            grid: &self.grid,
            cell_of: &self.cell_of,
            cell_start: &self.cell_start,
            order: &self.order,
            points: &self.sorted_points,
            radii: &self.sorted_radii,
            cell_max_radius: &self.cell_max_radius,
            max_radius: self.max_radius,
            uniform_radius: self.uniform_radius,
        };
        out.chunks[..n_chunks]
            .par_iter_mut()
            .zip(self.scratch[..n_chunks].par_iter_mut())
            .zip(out.start.par_chunks_mut(CHUNK))
            .zip(out.len.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(chunk, (((indices, candidates), starts), lens))| {
                cells.fill_chunk(chunk * CHUNK, indices, candidates, starts, lens);
            });
        out.total = out.len.iter().map(|&l| l as usize).sum();
    }
}
