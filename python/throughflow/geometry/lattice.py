"""Lattices that tile a box, and the two quality measures of a particle distribution.

Axes are *cell-centred*: an axis ``[lo, hi)`` is cut into ``n`` cells and a particle sits at the
centre of each, so the box edges fall on half-cells and a periodic axis is tiled exactly (the
gap across the periodic edge is one spacing, like every other gap).

Quality measures (used by the generator's tests and by the wake validation):

- :func:`nearest_neighbour_distance` -- per particle, the distance to its nearest neighbour,
  with the minimum image across a periodic ``y`` axis.
- :func:`largest_empty_circle` -- an estimate of the radius of the largest circle, centred in
  the fluid region, that holds no particle (the size of the worst "hole").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

SpacingFunction = Callable[[np.ndarray], np.ndarray]
"""A spacing as a function of the transverse coordinate: ``s(y)`` for an array ``y``."""


# --------------------------------------------------------------------------------------------
# Axes and lattices
# --------------------------------------------------------------------------------------------


def _cells(length_in_cells: float, even: bool) -> int:
    """The whole number of cells nearest to ``length_in_cells`` (with ``even``, the nearest
    even one: on an axis symmetric about 0, an even count puts no cell centre at 0)."""
    if even:
        return max(2, 2 * round(0.5 * length_in_cells))
    return max(1, round(length_in_cells))


def uniform_axis(lo: float, hi: float, spacing: float,
                 even: bool = False) -> tuple[np.ndarray, float]:
    """Cell-centred positions tiling ``[lo, hi)`` with the spacing nearest to ``spacing``.

    Returns ``(positions, spacing_used)`` with ``spacing_used = (hi - lo) / n`` and
    ``n = max(1, round((hi - lo) / spacing))`` (the nearest even count with ``even``);
    ``positions[i] = lo + (i + 1/2) spacing_used``.
    """
    if not hi > lo:
        raise ValueError(f"empty axis [{lo}, {hi})")
    if not spacing > 0:
        raise ValueError(f"spacing must be positive, got {spacing}")
    n = _cells((hi - lo) / spacing, even)
    used = (hi - lo) / n
    return lo + (np.arange(n) + 0.5) * used, used


def graded_axis(
    lo: float, hi: float, spacing: SpacingFunction, samples: int = 20001, even: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centred positions on ``[lo, hi)`` whose local spacing follows ``spacing(y)``.

    The stretched coordinate ``xi(y) = int_lo^y dy' / s(y')`` is computed by the trapezoidal
    rule on ``samples`` points, ``n = round(xi(hi))`` cells of equal width in ``xi`` are laid
    down, and their centres and edges are mapped back to ``y``. The local spacing is therefore
    ``s(y) * xi(hi) / n`` (``s`` scaled by at most ``1 +- 1/(2n)`` so the axis tiles exactly;
    with ``even``, ``n`` is the nearest even count and the scale at most ``1 +- 1/n``).

    Returns ``(positions, widths)``: the cell centres and the cell widths (which sum to
    ``hi - lo``). For a periodic axis ``s(lo)`` should equal ``s(hi)`` so the spacing is
    continuous across the periodic edge.
    """
    if not hi > lo:
        raise ValueError(f"empty axis [{lo}, {hi})")
    y = np.linspace(lo, hi, samples)
    s = np.asarray(spacing(y), dtype=float)
    if s.shape != y.shape or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("the spacing function must return positive finite values, one per y")
    inv = 1.0 / s
    xi = np.concatenate([[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(y))])
    n = _cells(xi[-1], even)
    edges_xi = np.linspace(0.0, xi[-1], n + 1)
    centres_xi = 0.5 * (edges_xi[1:] + edges_xi[:-1])
    edges = np.interp(edges_xi, xi, y)
    edges[0], edges[-1] = lo, hi
    return np.interp(centres_xi, xi, y), np.diff(edges)


def graded_spacing(fine: float, coarse: float, y_fine: float, y_coarse: float) -> SpacingFunction:
    """A spacing function of ``y``: ``fine`` for ``|y| <= y_fine``, ``coarse`` for
    ``|y| >= y_coarse``, and a smooth (raised-cosine) transition in between.

    It is symmetric in ``y`` so a box ``[-a, a)`` periodic in ``y`` has the same spacing on
    both sides of the periodic edge.
    """
    if not (fine > 0 and coarse > 0 and 0 <= y_fine < y_coarse):
        raise ValueError("need fine, coarse > 0 and 0 <= y_fine < y_coarse")

    def spacing(y: np.ndarray) -> np.ndarray:
        t = np.clip((np.abs(np.asarray(y, dtype=float)) - y_fine) / (y_coarse - y_fine), 0, 1)
        return fine + (coarse - fine) * 0.5 * (1.0 - np.cos(np.pi * t))

    return spacing


def tensor_lattice(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """All points ``(x, y)`` of the tensor grid ``xs x ys``, column by column (x outer).

    Every column (fixed ``x``) holds exactly the positions ``ys``, so a zone that copies
    particles along ``x`` reproduces the transverse distribution.
    """
    gx, gy = np.meshgrid(np.asarray(xs, float), np.asarray(ys, float), indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel()])


# --------------------------------------------------------------------------------------------
# Trees with a periodic y axis
# --------------------------------------------------------------------------------------------


def periodic_tree(points: np.ndarray, periodic_y: tuple[float, float] | None) -> cKDTree:
    """A ``cKDTree`` of ``points``; with ``periodic_y = (y_min, y_max)`` the ``y`` axis is
    periodic (minimum image), ``x`` never is. Query points must be passed through
    :func:`wrap_y` with the same ``periodic_y``."""
    pts = wrap_y(points, periodic_y)
    if periodic_y is None:
        return cKDTree(pts)
    y_min, y_max = periodic_y
    return cKDTree(pts, boxsize=[0.0, y_max - y_min])  # boxsize 0: x is not periodic


def wrap_y(points: np.ndarray, periodic_y: tuple[float, float] | None) -> np.ndarray:
    """``points`` as a float (N, 2) array; with a periodic ``y`` axis, ``y`` is shifted to
    ``[0, y_max - y_min)`` (the frame :func:`periodic_tree` works in)."""
    pts = np.array(points, dtype=float, copy=True).reshape(-1, 2)
    if periodic_y is not None:
        y_min, y_max = periodic_y
        if not y_max > y_min:
            raise ValueError(f"empty periodic interval {periodic_y}")
        pts[:, 1] = np.mod(pts[:, 1] - y_min, y_max - y_min)
        # mod can return exactly the period for tiny negative inputs
        pts[pts[:, 1] >= y_max - y_min, 1] = 0.0
    return pts


# --------------------------------------------------------------------------------------------
# Quality measures
# --------------------------------------------------------------------------------------------


def nearest_neighbour_distance(
    points: np.ndarray, periodic_y: tuple[float, float] | None = None
) -> np.ndarray:
    """Per point, the distance to its nearest other point (minimum image across a periodic
    ``y`` axis ``periodic_y = (y_min, y_max)``). ``np.inf`` for a lone point.

    Pass fluid and wall positions together (``np.vstack``) to include fluid-wall distances.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        return np.full(len(pts), np.inf)
    tree = periodic_tree(pts, periodic_y)
    d, _ = tree.query(wrap_y(pts, periodic_y), k=2)
    return d[:, 1]


@dataclass(frozen=True)
class FluidRegion:
    """The region the fluid fills: the box ``[x_min, x_max) x [y_min, y_max)`` less a disk
    (the body) of ``body_radius`` about ``body_centre``; ``y`` periodic if ``periodic_y``.
    ``body_radius = 0`` means no body."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    periodic_y: bool = True
    body_centre: tuple[float, float] = (0.0, 0.0)
    body_radius: float = 0.0

    @property
    def periodic(self) -> tuple[float, float] | None:
        """``(y_min, y_max)`` when ``y`` is periodic, else ``None`` (the form the quality
        functions take)."""
        return (self.y_min, self.y_max) if self.periodic_y else None

    @property
    def area(self) -> float:
        """Box area less the body's area (the body is assumed to lie inside the box)."""
        box = (self.x_max - self.x_min) * (self.y_max - self.y_min)
        return box - np.pi * self.body_radius**2

    def contains(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Mask of points inside the region, at least ``margin`` from its non-periodic box
        edges (the body is excluded with ``r > body_radius`` and no margin)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        inside = (p[:, 0] >= self.x_min + margin) & (p[:, 0] <= self.x_max - margin)
        if not self.periodic_y:
            inside &= (p[:, 1] >= self.y_min + margin) & (p[:, 1] <= self.y_max - margin)
        else:
            inside &= (p[:, 1] >= self.y_min) & (p[:, 1] < self.y_max)
        if self.body_radius > 0:
            cx, cy = self.body_centre
            inside &= np.hypot(p[:, 0] - cx, p[:, 1] - cy) > self.body_radius
        return inside


@dataclass(frozen=True)
class EmptyCircle:
    """Result of :func:`largest_empty_circle`: the estimated ``radius`` and ``centre`` of the
    largest empty circle, the ``probe_spacing`` of the global probe grid, and ``error_bound``: the
    true largest radius (over centres in the probed region) is at most ``radius +
    error_bound`` and at least ``radius``."""

    radius: float
    centre: tuple[float, float]
    probe_spacing: float
    error_bound: float


def largest_empty_circle(
    points: np.ndarray,
    region: FluidRegion,
    spacing: float,
    probe_fraction: float = 0.2,
    edge_margin: float = 0.5,
    refine: int = 8,
    chunk: int = 1_000_000,
) -> EmptyCircle:
    """Estimate the largest empty circle of ``points`` whose centre lies in ``region``.

    Estimate: the distance from a point ``c`` to its nearest particle, ``f(c)``, is the radius
    of the largest empty circle centred at ``c``. It is sampled on a square grid of probes of
    spacing ``probe_fraction * spacing`` covering the region -- minus the body (``r >
    body_radius``) and minus a strip ``edge_margin * spacing`` wide along each non-periodic
    box edge (the lattice ends half a cell inside those edges, so circles there are not holes
    in the fluid). Across a periodic ``y`` the distance is the minimum image. The best
    ``refine`` probes are then searched again on a local grid ``1/8`` as fine. Because ``f`` is
    1-Lipschitz and every point of the probed region is within ``probe_spacing / sqrt(2)`` of a
    probe, the true maximum exceeds the returned radius by at most that (``error_bound``,
    0.14 spacing at the default ``probe_fraction``); the returned radius is never an
    over-estimate, and in practice the local refinement hits the peak of ``f``.

    ``points`` are whatever should count as occupying space (usually the fluid; add the wall
    particles to count them too). Returns an :class:`EmptyCircle`.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError("no points")
    periodic = region.periodic
    tree = periodic_tree(pts, periodic)
    h = probe_fraction * spacing
    m = edge_margin * spacing
    xs = np.arange(region.x_min + m, region.x_max - m + 0.5 * h, h)
    if region.periodic_y:
        ys = np.arange(region.y_min, region.y_max, h)
    else:
        ys = np.arange(region.y_min + m, region.y_max - m + 0.5 * h, h)

    best_d = np.empty(0)
    best_c = np.empty((0, 2))
    rows_per_chunk = max(1, chunk // max(1, len(ys)))
    for start in range(0, len(xs), rows_per_chunk):
        probes = tensor_lattice(xs[start : start + rows_per_chunk], ys)
        probes = probes[region.contains(probes, m)]
        if len(probes) == 0:
            continue
        d, _ = tree.query(wrap_y(probes, periodic), k=1)
        top = np.argsort(d)[-refine:]
        best_d = np.concatenate([best_d, d[top]])
        best_c = np.vstack([best_c, probes[top]])
    if len(best_d) == 0:
        raise ValueError("no probe lies in the region")

    # local refinement around the best probes
    order = np.argsort(best_d)[::-1][:refine]
    fine = h / 8.0
    offs = np.arange(-8, 9) * fine
    local = tensor_lattice(offs, offs)
    radius, centre = float(best_d[order[0]]), best_c[order[0]]
    for c in best_c[order]:
        probes = c + local
        probes = probes[region.contains(probes, m)]
        if len(probes) == 0:
            continue
        d, _ = tree.query(wrap_y(probes, periodic), k=1)
        i = int(np.argmax(d))
        if d[i] > radius:
            radius, centre = float(d[i]), probes[i]
    return EmptyCircle(
        radius=radius,
        centre=(float(centre[0]), float(centre[1])),
        probe_spacing=h,
        error_bound=h / np.sqrt(2.0),
    )
