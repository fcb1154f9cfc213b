//! Geometry of the cell grid: cell sizes, point-to-cell mapping, and enumeration of the
//! cells around a query as runs of consecutive linear cell ids.

use crate::validate::InputStats;
use crate::SearchBox;

/// Cells are made this much (relative) larger than the largest radius, so that rounding in
/// the cell coordinates (about 1e-16 times the number of cells along an axis) can never
/// push a pair closer than the radius two cells apart.
const CELL_MARGIN: f64 = 1e-6;

/// Upper bound on cells regardless of the point count; keeps the rounding argument above valid.
const MAX_CELLS: usize = 1 << 30;

/// Radii at least this far apart count as mixed: the cells are then sized by the smallest
/// radii (the largest of those within a few percent of the smallest, `InputStats::small_radius`),
/// so that the small-radius points scan blocks of small cells. Below it the cells
/// are sized by the largest radius and every point scans the 3^D block around its cell
/// (small cells would make nearly equal radii scan 5^D blocks).
const MIXED_RADII_RATIO: f64 = 2.0;

/// With mixed radii the cells are never narrower than the largest radius over this: a point
/// reaches at most about this many cells along an axis, so one stray tiny radius cannot blow
/// up the blocks. A graded distribution with radii 3x apart then scans about 1/3 of the
/// candidates in its fine region that cells sized by the largest radius would give it.
const MAX_BLOCK_REACH: f64 = 4.0;

/// At most one or two inclusive intervals of cell indices along one axis (two when a
/// periodic range wraps around the end).
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisSpans {
    spans: [(usize, usize); 2],
    count: usize,
}

impl AxisSpans {
    fn empty() -> Self {
        Self {
            spans: [(0, 0); 2],
            count: 0,
        }
    }

    fn one(first: usize, last: usize) -> Self {
        Self {
            spans: [(first, last), (0, 0)],
            count: 1,
        }
    }

    fn as_slice(&self) -> &[(usize, usize)] {
        &self.spans[..self.count]
    }
}

/// Uniform grid; axis 0 varies fastest in the linear cell id so that the three cells
/// (c-1, c, c+1) along axis 0 are one contiguous run of points after sorting.
#[derive(Clone, Debug)]
pub(crate) struct Grid<const D: usize> {
    origin: [f64; D],
    inv_cell: [f64; D],
    dims: [usize; D],
    strides: [usize; D],
    periodic: [bool; D],
    lo: [f64; D],
    hi: [f64; D],
}

impl<const D: usize> Grid<D> {
    /// A single cell; what a search holds before its first build.
    pub fn single_cell() -> Self {
        Self {
            origin: [0.0; D],
            inv_cell: [0.0; D],
            dims: [1; D],
            strides: [1; D],
            periodic: [false; D],
            lo: [0.0; D],
            hi: [0.0; D],
        }
    }

    /// Grid for validated, non-empty input: cells at least the largest radius wide (with
    /// mixed radii the smallest, and at least the largest over `MAX_BLOCK_REACH`; plus
    /// margin), and at most about two cells per point, enlarging cells for sparse clouds of
    /// huge extent. Without mixed radii a point's neighbours all lie in the 3^D block around
    /// its cell.
    pub fn build(sbox: &SearchBox<D>, stats: &InputStats<D>, n_points: usize) -> Self {
        let cap = (2 * n_points + 64).min(MAX_CELLS) as f64;
        let sized_by = if stats.max_radius < MIXED_RADII_RATIO * stats.min_radius {
            stats.max_radius
        } else {
            stats.small_radius.max(stats.max_radius / MAX_BLOCK_REACH)
        };
        let min_cell = sized_by * (1.0 + CELL_MARGIN);
        let mut scale = 1.0;
        let mut dims_f = [1.0; D];
        loop {
            let cell = min_cell * scale;
            for (axis, dim) in dims_f.iter_mut().enumerate() {
                *dim = if sbox.periodic[axis] {
                    (sbox.length(axis) / cell).floor().max(1.0)
                } else {
                    ((stats.max[axis] - stats.min[axis]) / cell).floor() + 1.0
                };
            }
            let total: f64 = dims_f.iter().product();
            if total <= cap {
                break;
            }
            // Fewer cells per axis by roughly the excess; at least 10% per round so it ends.
            scale *= (total / cap).powf(1.0 / D as f64).max(1.1);
        }

        let mut grid = Self::single_cell();
        let cell = min_cell * scale;
        let mut stride = 1;
        for axis in 0..D {
            let dim = dims_f[axis] as usize;
            grid.dims[axis] = dim;
            grid.strides[axis] = stride;
            stride *= dim;
            grid.periodic[axis] = sbox.periodic[axis];
            grid.lo[axis] = sbox.lo[axis];
            grid.hi[axis] = sbox.hi[axis];
            if sbox.periodic[axis] {
                // Whole number of cells per period so that cell n-1 borders cell 0.
                grid.origin[axis] = sbox.lo[axis];
                grid.inv_cell[axis] = dim as f64 / sbox.length(axis);
            } else {
                grid.origin[axis] = stats.min[axis];
                grid.inv_cell[axis] = 1.0 / cell;
            }
        }
        grid
    }

    pub fn num_cells(&self) -> usize {
        self.dims.iter().product()
    }

    /// Cell index along `axis` of a coordinate inside the grid (clamped, so rounding at
    /// the upper edge cannot produce an index past the end).
    #[inline]
    fn axis_cell(&self, axis: usize, value: f64) -> usize {
        // `as usize` saturates: negatives (and NaN) go to 0.
        let cell = ((value - self.origin[axis]) * self.inv_cell[axis]) as usize;
        cell.min(self.dims[axis] - 1)
    }

    /// Linear cell id of a point of the current build.
    #[inline]
    pub fn cell_of(&self, x: &[f64; D]) -> usize {
        let mut id = 0;
        for axis in 0..D {
            id += self.axis_cell(axis, x[axis]) * self.strides[axis];
        }
        id
    }

    /// Per-axis cell coordinates of a linear cell id.
    pub fn coords_of(&self, mut id: usize) -> [usize; D] {
        let mut c = [0; D];
        for axis in 0..D {
            c[axis] = id % self.dims[axis];
            id /= self.dims[axis];
        }
        c
    }

    /// Cells `first..=last` along `axis` (floored cell coordinates, possibly out of range
    /// or huge): clipped on open axes, wrapped and de-duplicated on periodic ones.
    fn axis_spans(&self, axis: usize, first: f64, last: f64) -> AxisSpans {
        let n = self.dims[axis];
        if self.periodic[axis] {
            let width = last - first + 1.0;
            if width.is_nan() || width >= n as f64 {
                // Covers the whole period (also when n < 3 and c-1, c+1 coincide): each cell once.
                return AxisSpans::one(0, n - 1);
            }
            let n_i = n as i64;
            let a = (first as i64).rem_euclid(n_i) as usize;
            let b = (last as i64).rem_euclid(n_i) as usize;
            if a <= b {
                AxisSpans::one(a, b)
            } else {
                AxisSpans {
                    spans: [(0, b), (a, n - 1)],
                    count: 2,
                }
            }
        } else {
            let a = first.max(0.0);
            let b = last.min((n - 1) as f64);
            if a <= b {
                AxisSpans::one(a as usize, b as usize)
            } else {
                AxisSpans::empty()
            }
        }
    }

    /// Width of the cells along `axis`.
    pub fn cell_width(&self, axis: usize) -> f64 {
        1.0 / self.inv_cell[axis]
    }

    /// Cells per axis that a block must reach from its centre cell so that it holds every
    /// point within `distance` of any point of that cell (at least 1). Half the margin the
    /// cells were built with covers rounding in the cell coordinates, so cells sized for a
    /// radius r give 1 for r itself.
    pub fn block_reach(&self, distance: f64) -> [usize; D] {
        std::array::from_fn(|axis| {
            let cells = (distance * self.inv_cell[axis] * (1.0 + 0.5 * CELL_MARGIN)).ceil();
            cells.clamp(1.0, self.dims[axis] as f64) as usize
        })
    }

    /// Whether a cell `gap_squared` (from `for_each_cell_with_gap`) from the centre cell may
    /// hold a point within `distance` of one of the centre's (with the rounding margin).
    #[inline]
    pub fn within_reach(gap_squared: f64, distance: f64) -> bool {
        let reach = distance * (1.0 + 0.5 * CELL_MARGIN);
        gap_squared < reach * reach
    }

    /// True when the block of `reach` cells around `center` may hold pairs whose
    /// displacement needs the minimum image: it wraps across a periodic boundary, or the
    /// periodic axis has under 2 reach + 3 cells. Otherwise a point of the centre cell and
    /// any point of the block are < reach + 1 cells + rounding apart on every periodic axis,
    /// below the L/2 (>= reach + 1.5 cells) at which the minimum image changes anything.
    pub fn block_needs_image(&self, center: &[usize; D], reach: &[usize; D]) -> bool {
        (0..D).any(|axis| {
            let (n, c, k) = (self.dims[axis], center[axis], reach[axis]);
            self.periodic[axis] && (n < 2 * k + 3 || c < k || c + k > n - 1)
        })
    }

    /// Spans of the block of cells `center - reach ..= center + reach` on each axis.
    pub fn spans_around_cell(&self, center: &[usize; D], reach: &[usize; D]) -> [AxisSpans; D] {
        std::array::from_fn(|axis| {
            let (c, k) = (center[axis] as f64, reach[axis] as f64);
            self.axis_spans(axis, c - k, c + k)
        })
    }

    /// Calls `f(cell, gap_squared)` for each cell in the product of `spans` (ascending id),
    /// with gap_squared a lower bound on the squared distance between any point of `center`
    /// and any point of that cell (cells apart by d along an axis are (|d| - 1) widths
    /// apart there; the nearer periodic image counts).
    pub fn for_each_cell_with_gap<F: FnMut(usize, f64)>(
        &self,
        spans: &[AxisSpans; D],
        center: &[usize; D],
        f: &mut F,
    ) {
        if D == 0 {
            f(0, 0.0);
            return;
        }
        self.visit_axis_with_gap(spans, center, D - 1, 0, 0.0, f);
    }

    fn visit_axis_with_gap<F: FnMut(usize, f64)>(
        &self,
        spans: &[AxisSpans; D],
        center: &[usize; D],
        axis: usize,
        base: usize,
        gap_squared: f64,
        f: &mut F,
    ) {
        for &(a, b) in spans[axis].as_slice() {
            for c in a..=b {
                let apart = c.abs_diff(center[axis]);
                let apart = if self.periodic[axis] {
                    apart.min(self.dims[axis] - apart)
                } else {
                    apart
                };
                let gap = apart.saturating_sub(1) as f64 * self.cell_width(axis);
                let gap_squared = gap_squared + gap * gap;
                let id = base + c * self.strides[axis];
                if axis == 0 {
                    f(id, gap_squared);
                } else {
                    self.visit_axis_with_gap(spans, center, axis - 1, id, gap_squared, f);
                }
            }
        }
    }

    /// Spans of every cell that may hold a point within `radius` of `x` (any point, any radius).
    /// `None` when nothing can be within reach (non-finite input, radius <= 0, x far outside).
    pub fn spans_around_point(&self, x: &[f64; D], radius: f64) -> Option<[AxisSpans; D]> {
        if radius.is_nan() || radius <= 0.0 || x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let spans: [AxisSpans; D] = std::array::from_fn(|axis| {
            let value = if self.periodic[axis] {
                crate::search_box::wrap_coordinate(x[axis], self.lo[axis], self.hi[axis])
            } else {
                x[axis]
            };
            let u = (value - self.origin[axis]) * self.inv_cell[axis];
            // Same safety margin as the cell size, plus an absolute one for rounding in u.
            let reach = radius * self.inv_cell[axis] * (1.0 + CELL_MARGIN) + CELL_MARGIN;
            self.axis_spans(axis, (u - reach).floor(), (u + reach).floor())
        });
        if spans.iter().any(|s| s.count == 0) {
            None
        } else {
            Some(spans)
        }
    }

    /// Calls `f(first_cell, last_cell)` (inclusive linear ids) for each run of consecutive
    /// cells in the product of `spans`; runs come out in ascending id order.
    pub fn for_each_cell_run<F: FnMut(usize, usize)>(&self, spans: &[AxisSpans; D], f: &mut F) {
        if D == 0 {
            f(0, 0);
            return;
        }
        self.visit_axis(spans, D - 1, 0, f);
    }

    fn visit_axis<F: FnMut(usize, usize)>(
        &self,
        spans: &[AxisSpans; D],
        axis: usize,
        base: usize,
        f: &mut F,
    ) {
        if axis == 0 {
            for &(a, b) in spans[0].as_slice() {
                f(base + a, base + b);
            }
            return;
        }
        for &(a, b) in spans[axis].as_slice() {
            for c in a..=b {
                self.visit_axis(spans, axis - 1, base + c * self.strides[axis], f);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats<const D: usize>(min: [f64; D], max: [f64; D], r: f64) -> InputStats<D> {
        InputStats {
            min,
            max,
            max_radius: r,
            min_radius: r,
            small_radius: r,
        }
    }

    #[test]
    fn mixed_radii_size_the_cells_by_the_small_class_not_the_very_smallest() {
        // Radii 1 (rings), 1.02 (a fine lattice's own h) and 3 (coarse rows): cells narrower
        // than 1.02 would make the 1.02 points scan 5 x 5 cells instead of 3 x 3.
        let sbox = SearchBox::<2>::open();
        let mixed = InputStats {
            min: [0.0; 2],
            max: [100.0; 2],
            max_radius: 3.0,
            min_radius: 1.0,
            small_radius: 1.02,
        };
        let g = Grid::build(&sbox, &mixed, 100_000);
        for axis in 0..2 {
            let width = 1.0 / g.inv_cell[axis];
            assert!((1.02..1.03).contains(&width), "cell width {width}");
            assert_eq!(g.block_reach(0.5 * (1.02 + 1.02))[axis], 1);
        }
    }

    #[test]
    fn sparse_huge_extent_caps_cell_count() {
        let sbox = SearchBox::<3>::open();
        let g = Grid::build(&sbox, &stats([0.0; 3], [1e12; 3], 1e-3), 10);
        assert!(g.num_cells() <= 2 * 10 + 64, "{} cells", g.num_cells());
    }

    #[test]
    fn cap_can_collapse_periodic_axes_to_one_cell() {
        let sbox = SearchBox::new([0.0, 0.0, 0.0], [2.0, 1.5, 0.0], [true, true, false]).unwrap();
        let g = Grid::build(&sbox, &stats([0.0, 0.0, -0.5], [1.9, 1.4, 1e6], 0.74), 40);
        assert_eq!(&g.dims[..2], &[1, 1]);
        assert!(g.num_cells() <= 2 * 40 + 64);
        let mut runs = Vec::new();
        g.for_each_cell_run(&g.spans_around_cell(&[0, 0, 3], &[1; 3]), &mut |a, b| {
            runs.push((a, b))
        });
        assert_eq!(runs, vec![(2, 2), (3, 3), (4, 4)], "each cell once");
    }

    #[test]
    fn periodic_axis_with_two_cells_visits_each_once() {
        let sbox = SearchBox::new([0.0], [1.0], [true]).unwrap();
        let g = Grid::build(&sbox, &stats([0.0], [0.9], 0.45), 100);
        assert_eq!(g.dims, [2]);
        let mut runs = Vec::new();
        g.for_each_cell_run(&g.spans_around_cell(&[0], &[1]), &mut |a, b| {
            runs.push((a, b))
        });
        assert_eq!(runs, vec![(0, 1)]);
    }

    #[test]
    fn periodic_wrap_splits_runs() {
        let sbox = SearchBox::new([0.0, 0.0], [10.0, 10.0], [true, true]).unwrap();
        let g = Grid::build(&sbox, &stats([0.0; 2], [9.9; 2], 1.0), 1000);
        assert_eq!(g.dims, [9, 9]);
        assert!(g.block_needs_image(&[0, 4], &[1; 2]) && g.block_needs_image(&[4, 8], &[1; 2]));
        assert!(!g.block_needs_image(&[4, 4], &[1; 2]));
        let mut runs = Vec::new();
        g.for_each_cell_run(&g.spans_around_cell(&[0, 0], &[1; 2]), &mut |a, b| {
            runs.push((a, b))
        });
        // Rows 0, 1 and 8; in each, cells {0, 1} and {8}.
        assert_eq!(
            runs,
            vec![(0, 1), (8, 8), (9, 10), (17, 17), (72, 73), (80, 80)]
        );
    }

    #[test]
    fn open_axis_clips_at_edges() {
        let sbox = SearchBox::<2>::open();
        let g = Grid::build(&sbox, &stats([0.0; 2], [4.5, 2.5], 1.0), 1000);
        assert_eq!(g.dims, [5, 3]);
        let mut runs = Vec::new();
        g.for_each_cell_run(&g.spans_around_cell(&[4, 0], &[1; 2]), &mut |a, b| {
            runs.push((a, b))
        });
        assert_eq!(runs, vec![(3, 4), (8, 9)]);
        assert_eq!(g.coords_of(13), [3, 2]);
        assert!(g.spans_around_point(&[100.0, 0.0], 1.0).is_none());
        assert!(g.spans_around_point(&[f64::NAN, 0.0], 1.0).is_none());
    }
}
