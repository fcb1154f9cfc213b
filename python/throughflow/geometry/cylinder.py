"""Particles for flow past a circular cylinder (paper section 6.2, issue 5).

Layout (cylinder of radius ``R = D/2`` centred at the origin, nominal spacing ``dx``):

- **Wall**: ``wall_layers`` fixed rings inside the body at ``r_k = R - (k + 1/2) dx``
  (``k = 0`` next to the fluid), each with ``n_k = round(2 pi r_k / dx)`` equally spaced
  particles. Each particle stands for ``2 pi r_k dx / n_k`` of the annulus ``r_k +- dx/2``, so
  the wall volumes sum to the annulus ``R - wall_layers dx < r < R`` exactly. Normals point
  radially outward (out of the body, into the fluid). Near the centre of a thin body a ring
  whose chord would fall below ``0.8 dx`` gets fewer particles, a ring too small for two is
  one particle at the centre, and a core thinner than ``dx/2`` is left empty (its area is
  added to the ring outside it), so more layers than the disk holds fill it completely.
- **Fluid rings**: ``K`` rings at ``r_k = R + (k + 1/2) dx`` out to the blending radius
  ``r_b = R + K dx``, counted and weighted the same way.
- **Graded near the wall** (``wall_spacing`` s_0 < dx, beyond the paper): the wall rings take
  the spacing s_0, and the fluid rings next to the wall grow from it, each ``growth`` times
  the one inside it (ring k spans [e_k, e_k + s_k], s_k = min(dx, s_0 growth^k)), until they
  reach dx; the uniform rings and the lattice follow as above, with ``r_b`` the outer edge of
  the last ring. Enough wall layers are laid for every ring's support (2 h_k with h_k = h s_k /
  dx) to end inside the wall.
- **Lattice**: a cell-centred tensor grid tiling ``[x_min, x_max) x [y_min, y_max)`` (the box
  edges on half-cells, ``y`` tiled exactly because it is periodic); every column has the same
  ``y`` positions. Lattice points whose cell centre is inside ``r_b`` are removed, so the ring
  annulus and the remaining cells together cover the box less the disk.
- **Blend**: rings and lattice meet at ``r_b`` with gaps and near-coincidences; the fluid
  particles within ``relax_band * dx`` of ``r_b`` (fluid ring 0 excepted) are relaxed by a
  short-range repulsion (only particles closer than ``relax_range * dx`` push each other;
  everything outside the band, the wall included, stays put and acts as a fixed boundary).
  Deterministic: no random numbers, and the layout and the relaxation are mirror-symmetric
  about ``y = 0`` when the box is.

Adjacent rings (wall and fluid, counted across the surface) are staggered by half an angular
spacing. Fluid volumes: rings and lattice keep their geometric share (annulus segment, cell);
the relaxed particles share the remaining area, each in proportion to its original share, so
the fluid volumes sum to the box area less the disk area.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .lattice import (
    FluidRegion,
    SpacingFunction,
    graded_axis,
    periodic_tree,
    tensor_lattice,
    uniform_axis,
)

FLUID_RING = 0
"""``fluid_kind``: a particle on a fluid ring, not moved by the relaxation."""
FLUID_LATTICE = 1
"""``fluid_kind``: a lattice particle, not moved by the relaxation."""
FLUID_BLEND = 2
"""``fluid_kind``: a particle moved by the blend relaxation (from a ring or the lattice)."""


@dataclass(frozen=True, eq=False)
class CylinderParticles:
    """Particles of the cylinder case. Masses are ``rho * volume``.

    Arrays: ``fluid`` (N, 2) and ``wall`` (M, 2) positions; ``fluid_volume`` (N,) and
    ``wall_volume`` (M,) areas per particle; ``wall_normal`` (M, 2) unit normals pointing out
    of the body; ``wall_ring`` (M,) ring index (0 = outermost, next to the fluid);
    ``fluid_kind`` (N,) one of ``FLUID_RING``, ``FLUID_LATTICE``, ``FLUID_BLEND``;
    ``fluid_ring`` (N,) ring index of particles born on a fluid ring (0 = innermost), -1 for
    those born on the lattice; ``lattice_x`` and ``lattice_y``: the lattice's column and row
    positions (every column holds exactly ``lattice_y``; an inflow zone copying particles
    along ``x`` with period ``spacing_x`` reproduces it); ``row_spacing_x`` the x spacing of
    each row (all ``spacing_x`` unless ``row_period`` gave each row its own, and then
    ``lattice_x`` holds the columns of the finest row only).

    Scalars: ``diameter``, ``spacing`` (nominal, rings), ``spacing_x`` (lattice, uniform),
    ``spacing_y`` (lattice, ``None`` when graded), ``wall_spacing`` (the wall rings' and the
    first fluid ring's; ``spacing`` unless graded near the wall), ``blend_radius`` (``r_b``),
    ``fluid_rings`` (``K``), ``wall_layers``, ``relax_iterations`` run, and ``region`` (the
    :class:`FluidRegion`).
    """

    fluid: np.ndarray
    wall: np.ndarray
    fluid_volume: np.ndarray
    wall_volume: np.ndarray
    wall_normal: np.ndarray
    wall_ring: np.ndarray
    fluid_kind: np.ndarray
    fluid_ring: np.ndarray
    lattice_x: np.ndarray
    lattice_y: np.ndarray
    row_spacing_x: np.ndarray
    fluid_spacing: np.ndarray
    diameter: float
    spacing: float
    wall_spacing: float
    spacing_x: float
    spacing_y: float | None
    blend_radius: float
    fluid_rings: int
    wall_layers: int
    relax_iterations: int
    region: FluidRegion

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def periodic_y(self) -> tuple[float, float] | None:
        """``(y_min, y_max)`` when ``y`` is periodic (the form the quality functions take)."""
        return self.region.periodic

    @property
    def n_fluid(self) -> int:
        return len(self.fluid)

    @property
    def n_wall(self) -> int:
        return len(self.wall)


def ring(radius: float, spacing: float, stagger: bool, min_chord: float = 0.8,
         even: bool = False) -> np.ndarray:
    """``n = round(2 pi radius / spacing)`` points equally spaced on a circle, at angles
    ``2 pi (i + o) / n`` with ``o = 1/2`` if ``stagger`` else 0 (mirror-symmetric about the x
    axis either way). On a small circle, where the chord ``2 r sin(pi / n)`` would fall below
    ``min_chord * spacing``, ``n`` is lowered until it does not; ``n = 1`` (a circle too small
    for two points) gives one point at the centre. ``even`` rounds ``n`` to an even count
    (lowered in twos): staggered, such a ring has no point on the x axis."""
    step = 2 if even else 1
    n = max(step, step * round(2.0 * math.pi * radius / (step * spacing)))
    while n > step and 2.0 * radius * math.sin(math.pi / n) < min_chord * spacing:
        n -= step
    if n == 1 or radius <= 0:
        return np.zeros((1, 2))
    theta = 2.0 * math.pi * (np.arange(n) + (0.5 if stagger else 0.0)) / n
    return radius * np.column_stack([np.cos(theta), np.sin(theta)])


def cylinder_particles(
    diameter: float,
    spacing: float,
    x_min: float,
    x_max: float,
    y_min: float,
    y_max: float,
    wall_layers: int | None = None,
    ring_region: float | None = None,
    *,
    smoothing_length: float | None = None,
    periodic_y: bool = True,
    graded_y: SpacingFunction | None = None,
    row_period: float | None = None,
    relax_band: float = 3.0,
    relax_range: float = 1.0,
    relax_iterations: int = 100,
    relax_step: float = 0.2,
    off_axis: bool = False,
    wall_spacing: float | None = None,
    growth: float = 1.1,
) -> CylinderParticles:
    """Wall and fluid particles for a cylinder of ``diameter`` at the origin in the box
    ``[x_min, x_max) x [y_min, y_max)``.

    - ``spacing``: nominal particle spacing ``dx`` (rings; the lattice uses the nearest
      spacing that tiles the box, reported as ``spacing_x`` / ``spacing_y``).
    - ``wall_layers``: wall rings inside the body; default ``ceil(2 h / dx)`` (the cubic
      spline's support) with ``h = smoothing_length``, default ``2 dx`` -> 4 layers. Rings at
      ``r <= 0`` are dropped (a thin cylinder is filled completely).
    - ``ring_region``: the blending radius ``r_b`` measured from the centre, where the fluid
      rings end and the lattice begins; rounded to ``R + K dx`` with whole ``K >= 1``. Default
      ``R + max(D/2, 6 dx)`` (at least 6 rings, so the rings next to the wall are never moved
      by the relaxation).
    - ``periodic_y``: the ``y`` axis is periodic (distances across ``y_min``/``y_max`` use the
      minimum image); ``x`` never is -- extend ``x_min``/``x_max`` to put lattice into
      inflow/outflow zones.
    - ``graded_y``: a spacing function ``s(y)`` (see :func:`graded_spacing`): the lattice rows
      follow it (``x`` stays uniform at ``~dx`` so every column has the same rows). It must
      equal ``dx`` (within 5%) for ``|y| <= r_b + relax_band dx`` so the blend matches.
    - ``row_period``: with ``graded_y``, each lattice row takes its own ``x`` spacing, the
      nearest to its width that divides ``row_period`` (the inflow zone's length), so the
      cells stay near square where the rows are coarse, and a zone of that length births
      every row's particles on the row's own lattice. It must divide ``x_max - x_min``.
    - ``relax_band``, ``relax_range``, ``relax_iterations``, ``relax_step``: the blend
      relaxation (particles with ``|r - r_b| < relax_band dx`` move; pairs closer than
      ``relax_range dx`` repel; each step moves a particle by ``relax_step`` times the summed
      overlap, capped at ``0.1 dx``); ``relax_iterations = 0`` turns it off.
    - ``off_axis``: no fluid ring has a particle on the x axis (every ring staggered, with
      an even count, so the rings' nearest particles to the axis sit at about +-dx/2, as
      the lattice rows then do: their count is made even, so that on a box symmetric about
      y = 0 none lies on the axis; the wall rings alternate the other way round). By default the
      unstaggered rings (0, 2, 4, ...) have one at each stagnation point, where the
      mirror symmetry holds it: it cannot leave sideways, and those behind it on the axis
      pile onto it.
    - ``wall_spacing``, ``growth``: grade the rings near the wall (module docstring): the wall
      rings at ``wall_spacing`` (< ``spacing``), the fluid rings growing from it by ``growth``
      (> 1) per ring up to ``spacing``. ``wall_layers`` then counts rings of ``wall_spacing``,
      and ``ring_region`` is rounded to the edge of a uniform ring.
    """
    D, dx = float(diameter), float(spacing)
    if not (D > 0 and dx > 0):
        raise ValueError("diameter and spacing must be positive")
    R = 0.5 * D
    h = 2.0 * dx if smoothing_length is None else float(smoothing_length)
    dw = dx if wall_spacing is None else float(wall_spacing)
    if not 0 < dw <= dx:
        raise ValueError(f"wall_spacing must be in (0, spacing], got {dw:g}")
    if dw < dx and not growth > 1.0:
        raise ValueError(f"growth must exceed 1 to grade the rings, got {growth:g}")
    graded_rings = graded_ring_spacings(dw, dx, growth)
    graded_depth = float(np.sum(graded_rings))
    if wall_layers is None:
        # every ring's support, 2 h_k = 2 h s_k / dx about its centre e_k + s_k / 2, ends inside
        # the wall: at most wall_layers dw deep (the uniform rings' need is the first's, 2 h)
        edges = np.concatenate([[0.0], np.cumsum(graded_rings)[:-1]])
        need = max([2.0 * h * dw / dx]
                   + list(2.0 * h * graded_rings / dx - edges - 0.5 * graded_rings + 0.5 * dw)
                   + [2.0 * h - graded_depth])
        wall_layers = max(1, math.ceil(need / dw - 1e-9))
    if wall_layers < 1:
        raise ValueError("wall_layers must be >= 1")
    if ring_region is None:
        ring_region = R + graded_depth + max(0.5 * D, 6.0 * dx)
    K_uniform = max(1, round((float(ring_region) - R - graded_depth) / dx))
    ring_spacings = np.concatenate([graded_rings, np.full(K_uniform, dx)])
    K = len(ring_spacings)
    ring_edges = R + np.concatenate([[0.0], np.cumsum(ring_spacings)])
    r_b = float(ring_edges[-1])
    reach = r_b + (relax_band + 1.0) * dx
    if min(-x_min, x_max, -y_min, y_max) < reach:
        raise ValueError(
            f"the ring region and blend band (r = {reach:.4g}) must lie inside the box"
        )
    periodic = (y_min, y_max) if periodic_y else None

    # --- wall rings, staggered against each other and against fluid ring 0 -----------------
    wall, wall_volume, wall_ring = [], [], []
    for k in range(wall_layers):
        r = R - (k + 0.5) * dw
        if r < 0 and wall:  # a core thinner than dw/2 is left empty; the ring outside owns it
            wall_volume[-1] += math.pi * (R - k * dw) ** 2 / len(wall_volume[-1])
            break
        pts = ring(max(r, 0.0), dw, stagger=(k % 2 == (1 if off_axis else 0)))
        if len(pts) == 1:  # the centre: the rest of the disk
            vol = np.full(1, math.pi * (R - k * dw) ** 2)
        else:
            vol = np.full(len(pts), 2.0 * math.pi * r * dw / len(pts))
        wall.append(pts)
        wall_volume.append(vol)
        wall_ring.append(np.full(len(pts), k))
        if len(pts) == 1:
            break
    wall_layers_used = len(wall)
    wall_pts = np.vstack(wall)
    wall_r = np.hypot(wall_pts[:, 0], wall_pts[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        wall_normal = np.where(wall_r[:, None] > 0, wall_pts / wall_r[:, None], 0.0)

    # --- fluid rings -------------------------------------------------------------------------
    ring_pts, ring_vol, ring_idx, ring_spacing = [], [], [], []
    for k, s_k in enumerate(ring_spacings):
        r = float(ring_edges[k]) + 0.5 * s_k
        pts = ring(r, s_k, stagger=off_axis or k % 2 == 1, even=off_axis)
        ring_pts.append(pts)
        ring_vol.append(np.full(len(pts), 2.0 * math.pi * r * s_k / len(pts)))
        ring_idx.append(np.full(len(pts), k))
        ring_spacing.append(np.full(len(pts), s_k))

    # --- lattice -----------------------------------------------------------------------------
    xs, sx = uniform_axis(x_min, x_max, dx)
    if graded_y is None:
        ys, sy = uniform_axis(y_min, y_max, dx, even=off_axis)
        widths = np.full(len(ys), sy)
        spacing_y: float | None = sy
    else:
        ys, widths = graded_axis(y_min, y_max, graded_y, even=off_axis)
        spacing_y = None
        near = np.abs(ys) <= reach
        if np.any(np.abs(widths[near] / dx - 1.0) > 0.05):
            raise ValueError(
                "graded_y must give the nominal spacing (within 5%) for |y| <= "
                f"{reach:.4g} so the lattice matches the rings"
            )
    if row_period is not None and graded_y is not None:
        lat, lat_vol, row_spacing_x = _rows(x_min, x_max, ys, widths, float(row_period))
        xs = x_min + (np.arange(round((x_max - x_min) / row_spacing_x.min())) + 0.5) * (
            row_spacing_x.min())
    else:
        lat = tensor_lattice(xs, ys)
        lat_vol = np.tile(widths * sx, len(xs))
        row_spacing_x = np.full(len(ys), sx)
    keep = np.hypot(lat[:, 0], lat[:, 1]) >= r_b
    lat, lat_vol = lat[keep], lat_vol[keep]

    fluid = np.vstack(ring_pts + [lat])
    volume = np.concatenate(ring_vol + [lat_vol])
    fluid_ring = np.concatenate(ring_idx + [np.full(len(lat), -1)])
    fluid_spacing = np.concatenate(ring_spacing + [np.full(len(lat), dx)])
    kind = np.where(fluid_ring >= 0, FLUID_RING, FLUID_LATTICE).astype(np.int8)

    # --- blend relaxation --------------------------------------------------------------------
    r = np.hypot(fluid[:, 0], fluid[:, 1])
    # ring 0 and the graded rings stay exact
    exact = (fluid_ring >= 0) & (fluid_ring < max(1, len(graded_rings)))
    moving = (np.abs(r - r_b) < relax_band * dx) & ~exact
    if relax_iterations > 0 and moving.any():
        pts = _relax(
            np.vstack([fluid, wall_pts]),
            np.concatenate([moving, np.zeros(len(wall_pts), bool)]),
            dx * relax_range,
            dx,
            relax_iterations,
            relax_step,
            periodic,
        )
        fluid = pts[: len(fluid)]
        kind[moving] = FLUID_BLEND
    else:
        moving[:] = False

    region = FluidRegion(x_min, x_max, y_min, y_max, periodic_y, (0.0, 0.0), R)
    # the moved particles share what the fixed ones leave of the region's area
    if moving.any():
        fixed_area = volume[~moving].sum()
        volume[moving] *= (region.area - fixed_area) / volume[moving].sum()

    return CylinderParticles(
        fluid=fluid,
        wall=wall_pts,
        fluid_volume=volume,
        wall_volume=np.concatenate(wall_volume),
        wall_normal=wall_normal,
        wall_ring=np.concatenate(wall_ring),
        fluid_kind=kind,
        fluid_ring=fluid_ring,
        lattice_x=xs,
        lattice_y=ys,
        row_spacing_x=row_spacing_x,
        fluid_spacing=fluid_spacing,
        diameter=D,
        spacing=dx,
        wall_spacing=dw,
        spacing_x=sx,
        spacing_y=spacing_y,
        blend_radius=r_b,
        fluid_rings=K,
        wall_layers=wall_layers_used,
        relax_iterations=relax_iterations,
        region=region,
    )


def graded_ring_spacings(wall_spacing: float, spacing: float, growth: float) -> np.ndarray:
    """The spacings of the fluid rings that grow from ``wall_spacing`` by ``growth`` per ring
    while below ``spacing`` (none when ``wall_spacing`` is ``spacing``)."""
    if wall_spacing >= spacing * (1.0 - 1e-9):
        return np.zeros(0)
    count = math.ceil(math.log(spacing * (1.0 - 1e-9) / wall_spacing) / math.log(growth))
    if count > 1000:
        raise ValueError(f"grading from {wall_spacing:g} to {spacing:g} by {growth:g} per ring "
                         f"takes {count} rings: raise the growth or the wall spacing")
    rings = wall_spacing * growth ** np.arange(count)
    return rings[rings < spacing * (1.0 - 1e-9)]


def _rows(x_min: float, x_max: float, ys: np.ndarray, widths: np.ndarray,
          period: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A lattice whose row k (at ``ys[k]``, ``widths[k]`` tall) has the x spacing
    ``period / n_k`` nearest to ``widths[k]``: (points, volumes, x spacing per row)."""
    length = x_max - x_min
    if not period > 0:
        raise ValueError(f"row_period must be positive, got {period}")
    spacing = period / np.maximum(1, np.round(period / widths))
    cells = np.round(length / spacing)
    if np.any(np.abs(cells * spacing - length) > 1e-9 * length):
        raise ValueError(f"row_period {period:.6g} must divide the box length {length:.6g} "
                         "so that every row tiles it")
    points, volumes = [], []
    for y, width, sx, n in zip(ys, widths, spacing, cells.astype(int), strict=True):
        x = x_min + (np.arange(n) + 0.5) * sx
        points.append(np.column_stack([x, np.full(n, y)]))
        volumes.append(np.full(n, width * sx))
    return np.vstack(points), np.concatenate(volumes), spacing


def _relax(
    points: np.ndarray,
    moving: np.ndarray,
    r0: float,
    dx: float,
    iterations: int,
    step: float,
    periodic: tuple[float, float] | None,
) -> np.ndarray:
    """Move ``points[moving]`` apart: each iteration, every pair closer than ``r0`` with at
    least one moving member pushes the moving member(s) along the pair's axis by ``step *
    (r0 - d)`` (summed over pairs, capped at ``0.1 dx`` per iteration). Fixed points push
    but never move."""
    pts = np.array(points, dtype=float, copy=True)
    idx = np.flatnonzero(moving)
    period = None if periodic is None else periodic[1] - periodic[0]
    cap = 0.1 * dx
    for _ in range(iterations):
        tree = periodic_tree(pts, periodic)
        sub = periodic_tree(pts[idx], periodic)
        pairs = sub.sparse_distance_matrix(tree, r0, output_type="ndarray")
        i_loc, j, d = pairs["i"], pairs["j"], pairs["v"]
        i = idx[i_loc]
        ok = (i != j) & (d > 0)
        i_loc, i, j, d = i_loc[ok], i[ok], j[ok], d[ok]
        if len(d) == 0:
            break
        dv = pts[i] - pts[j]
        if period is not None:
            dv[:, 1] -= period * np.round(dv[:, 1] / period)
        push = (step * (r0 - d) / d)[:, None] * dv
        disp = np.zeros((len(idx), 2))
        np.add.at(disp, i_loc, push)
        norm = np.hypot(disp[:, 0], disp[:, 1])
        scale = np.minimum(1.0, cap / np.maximum(norm, 1e-300))
        pts[idx] += disp * scale[:, None]
    if periodic is not None:  # a moved particle that crossed the periodic edge comes back
        y_min, y_max = periodic
        out = (pts[:, 1] < y_min) | (pts[:, 1] >= y_max)
        pts[out, 1] = y_min + np.mod(pts[out, 1] - y_min, y_max - y_min)
    return pts
