"""The cylinder particle generator (issue 5): spacing, holes, counts, volumes, walls, symmetry,
the periodic edge, determinism, and the quality measures themselves."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree
from throughflow.geometry import (
    FLUID_BLEND,
    FLUID_LATTICE,
    FLUID_RING,
    FluidRegion,
    cylinder_particles,
    graded_axis,
    graded_spacing,
    largest_empty_circle,
    nearest_neighbour_distance,
    tensor_lattice,
    uniform_axis,
)

# issue 5: D = 1, inflow face x = -5, outflow face x = +10, periodic y = +-4
BOX = (-5.0, 10.0, -4.0, 4.0)
D, R = 1.0, 0.5
RESOLUTIONS = [0.11, 0.075, 0.05]


@pytest.fixture(scope="module", params=RESOLUTIONS, ids=lambda dx: f"dx={dx}")
def case(request):
    return cylinder_particles(D, request.param, *BOX)


@pytest.fixture(scope="module")
def paper():
    return cylinder_particles(D, 0.11, *BOX)


def brute_nn(points, period=None):
    d = points[:, None, :] - points[None, :, :]
    if period is not None:
        d[..., 1] -= period * np.round(d[..., 1] / period)
    dist = np.hypot(d[..., 0], d[..., 1])
    np.fill_diagonal(dist, np.inf)
    return dist.min(axis=1)


# --- the acceptance checks, at the three resolutions of the study ---------------------


def test_nearest_neighbour_distance_everywhere(case):
    dx = case.spacing
    both = np.vstack([case.fluid, case.wall])
    nn = nearest_neighbour_distance(both, case.periodic_y)
    assert nn.min() >= 0.7 * dx
    # fluid against wall separately (ring 0 of each side sits dx apart radially)
    d, _ = cKDTree(case.wall).query(case.fluid)
    assert d.min() >= 0.9 * dx
    # the relaxed particles are close to the nominal spacing, not just above the floor
    nn_f = nearest_neighbour_distance(case.fluid, case.periodic_y)
    blend = case.fluid_kind == FLUID_BLEND
    assert blend.sum() > 0
    assert nn_f[blend].min() >= 0.9 * dx and nn_f[blend].max() <= 1.1 * dx


def test_across_the_periodic_edge(case):
    dx, (y_min, y_max) = case.spacing, case.periodic_y
    top = case.fluid[case.fluid[:, 1] > y_max - 2 * dx]
    bottom = case.fluid[case.fluid[:, 1] < y_min + 2 * dx] + [0.0, y_max - y_min]
    d, _ = cKDTree(bottom).query(top)
    assert d.min() >= 0.7 * dx
    # the lattice tiles y exactly: the gap across the edge is one spacing
    ys = case.lattice_y
    assert ys[0] - y_min == pytest.approx(0.5 * case.spacing_y, rel=1e-12)
    assert y_max - ys[-1] == pytest.approx(0.5 * case.spacing_y, rel=1e-12)
    assert case.spacing_y == pytest.approx((y_max - y_min) / round((y_max - y_min) / dx))


def test_no_empty_circle_of_one_and_a_half_spacings(case):
    dx = case.spacing
    hole = largest_empty_circle(case.fluid, case.region, dx)
    # the estimate plus its error bound: a guarantee, not just an estimate
    assert hole.radius + hole.error_bound < 1.5 * dx
    # a square lattice alone has holes of dx / sqrt(2); the blend is not much worse
    assert hole.radius >= 0.69 * dx


def test_fluid_count_matches_the_area(case):
    dx = case.spacing
    expected = case.region.area / dx**2
    assert case.region.area == pytest.approx(15 * 8 - math.pi / 4)
    assert abs(case.n_fluid / expected - 1) < 0.03


def test_fluid_volume_is_the_box_less_the_disk(case):
    assert case.fluid_volume.sum() == pytest.approx(15 * 8 - math.pi * R**2, rel=1e-10)
    assert np.all(case.fluid_volume > 0.9 * case.spacing**2)
    assert np.all(case.fluid_volume < 1.1 * case.spacing**2)


def test_fluid_stays_out_of_the_body_and_in_the_box(case):
    dx = case.spacing
    r = np.hypot(case.fluid[:, 0], case.fluid[:, 1])
    assert r.min() >= R + 0.5 * dx - 1e-12  # ring 0 is never moved
    x, y = case.fluid.T
    x_min, x_max, y_min, y_max = BOX
    assert x.min() > x_min and x.max() < x_max and y.min() >= y_min and y.max() < y_max


def test_wall_rings_fill_the_annulus(case):
    dx = case.spacing
    assert case.wall_layers == 4  # ceil(2h / dx) with h = 2 dx
    r = np.hypot(case.wall[:, 0], case.wall[:, 1])
    assert r.max() < R and r.min() > R - case.wall_layers * dx
    for k in range(case.wall_layers):
        rk = R - (k + 0.5) * dx
        on = case.wall_ring == k
        assert np.allclose(r[on], rk)
        assert on.sum() == round(2 * math.pi * rk / dx)
    # each particle stands for its share of the annulus
    annulus = math.pi * (R**2 - (R - case.wall_layers * dx) ** 2)
    assert case.wall_volume.sum() == pytest.approx(annulus, rel=1e-12)
    # unit normals pointing out of the body
    assert np.allclose(np.hypot(*case.wall_normal.T), 1.0)
    assert np.allclose(case.wall_normal, case.wall / r[:, None])


def test_rings_near_the_wall_are_exact(case):
    dx = case.spacing
    rings = case.fluid_kind == FLUID_RING
    r = np.hypot(*case.fluid[rings].T)
    k = case.fluid_ring[rings]
    assert np.allclose(r, R + (k + 0.5) * dx)
    assert set(range(3)) <= set(k.tolist())  # at least three untouched rings at the wall
    assert case.blend_radius == pytest.approx(R + case.fluid_rings * dx)


def test_mirror_symmetric_about_the_axis(case):
    d, _ = cKDTree(case.fluid).query(case.fluid * [1.0, -1.0])
    assert d.max() < 1e-9 * case.spacing
    d, _ = cKDTree(case.wall).query(case.wall * [1.0, -1.0])
    assert d.max() < 1e-9 * case.spacing


def test_lattice_is_made_of_columns(case):
    """Away from the body every lattice column holds exactly ``lattice_y`` (for the inflow
    zone, which copies particles along x)."""
    lat = case.fluid[case.fluid_kind == FLUID_LATTICE]
    far = np.abs(lat[:, 0]) > case.blend_radius + 4 * case.spacing
    for x in np.unique(lat[far, 0])[::7]:
        assert np.array_equal(np.sort(lat[lat[:, 0] == x, 1]), case.lattice_y)
    assert np.allclose(np.diff(case.lattice_x), case.spacing_x)


def test_deterministic():
    a = cylinder_particles(D, 0.11, *BOX)
    b = cylinder_particles(D, 0.11, *BOX)
    for name in ("fluid", "wall", "fluid_volume", "wall_volume", "wall_normal", "fluid_kind"):
        assert np.array_equal(getattr(a, name), getattr(b, name))


# --- the paper's resolution, specifically -------------------------------------------------------


def test_paper_resolution_has_about_ten_thousand_particles(paper):
    assert 9500 < paper.n_fluid < 10500
    assert paper.spacing_x == pytest.approx(15 / 136)
    assert paper.spacing_y == pytest.approx(8 / 73)


def test_relaxation_is_what_removes_the_close_pairs(paper):
    raw = cylinder_particles(D, 0.11, *BOX, relax_iterations=0)
    assert nearest_neighbour_distance(raw.fluid, raw.periodic_y).min() < 0.7 * 0.11
    assert raw.n_fluid == paper.n_fluid
    assert np.all(raw.fluid_kind != FLUID_BLEND)


def test_extended_box_for_zones_keeps_the_columns(paper):
    ext = cylinder_particles(D, 0.11, -5.0 - 4 * 0.11, 10.0 + 4 * 0.11, -4.0, 4.0)
    assert np.array_equal(ext.lattice_y, paper.lattice_y)
    inner = (ext.fluid[:, 0] > -5) & (ext.fluid[:, 0] < 10)
    assert abs(inner.sum() - paper.n_fluid) < 0.01 * paper.n_fluid


def test_wall_layers_and_ring_region_options():
    c = cylinder_particles(D, 0.05, *BOX, smoothing_length=0.15)
    assert c.wall_layers == 6
    c = cylinder_particles(D, 0.1, *BOX, wall_layers=2, ring_region=1.5)
    assert c.wall_layers == 2 and c.fluid_rings == 10 and c.blend_radius == pytest.approx(1.5)
    full = cylinder_particles(D, 0.1, *BOX, wall_layers=20)  # more than the disk holds
    assert full.wall_layers == 5
    assert full.wall_volume.sum() == pytest.approx(math.pi * R**2, rel=1e-12)
    assert nearest_neighbour_distance(full.wall).min() >= 0.7 * 0.1


@pytest.mark.parametrize(
    "dx, rings", [(0.0625, None), (0.1225, None), (0.1325, None), (0.06, 3), (0.13, 1)]
)
def test_awkward_spacings_and_thin_ring_regions(dx, rings):
    """Small inner wall rings, few fluid rings (the band reaching the wall): still no close
    pairs and no holes."""
    ring_region = None if rings is None else R + rings * dx
    c = cylinder_particles(D, dx, *BOX, ring_region=ring_region)
    nn = nearest_neighbour_distance(np.vstack([c.fluid, c.wall]), c.periodic_y)
    assert nn.min() >= 0.8 * dx
    hole = largest_empty_circle(c.fluid, c.region, dx)
    assert hole.radius + hole.error_bound < 1.5 * dx
    assert np.hypot(*c.fluid.T).min() >= R + 0.5 * dx - 1e-12


def test_bad_geometry_is_refused():
    with pytest.raises(ValueError, match="inside the box"):
        cylinder_particles(D, 0.11, -1.0, 10.0, -4.0, 4.0)
    with pytest.raises(ValueError, match="graded_y"):
        cylinder_particles(D, 0.11, *BOX, graded_y=lambda y: np.full_like(y, 0.2))


# --- rings graded at the wall (beyond the paper: setup.wall_spacing_ratio) -----------------------


@pytest.mark.parametrize("dw", [0.025, 0.0175])
def test_rings_graded_at_the_wall(dw):
    """The wall rings at dw, the fluid rings growing from dw to dx by `growth` per ring: no
    close pairs or holes for the local spacing, volumes that tile the box less the disk and
    the annulus in the wall, every ring's support ending inside the wall."""
    dx, h, growth = 0.05, 0.1, 1.1
    c = cylinder_particles(D, dx, *BOX, smoothing_length=h, wall_spacing=dw, growth=growth)
    assert c.wall_spacing == dw
    rings = np.array([c.fluid_spacing[c.fluid_ring == k][0] for k in range(c.fluid_rings)])
    graded = rings < dx
    assert rings[0] == pytest.approx(dw)
    assert np.allclose(rings[1:][graded[1:]] / rings[:-1][graded[1:]], growth)
    assert rings[~graded].min() == pytest.approx(dx) and rings.max() == pytest.approx(dx)
    assert np.all(c.fluid_spacing[c.fluid_ring < 0] == dx)
    # spacing: the nearest neighbour of each particle against its own local spacing
    points = np.vstack([c.fluid, c.wall])
    local = np.concatenate([c.fluid_spacing, np.full(c.n_wall, dw)])
    d, _ = cKDTree(points).query(points, 2)
    assert np.min(d[:, 1] / local) >= 0.7
    hole = largest_empty_circle(c.fluid, c.region, dx)
    assert hole.radius + hole.error_bound < 1.5 * dx
    # volumes: the fluid tiles the region, the wall its annulus
    assert c.fluid_volume.sum() == pytest.approx(c.region.area, rel=1e-12)
    depth = c.wall_layers * dw
    assert c.wall_volume.sum() == pytest.approx(math.pi * (R**2 - (R - depth) ** 2), rel=1e-12)
    # each ring's support (2 h s_k / dx about its radius) ends inside the wall layers
    r_k = np.array([np.hypot(*c.fluid[c.fluid_ring == k][0]) for k in range(c.fluid_rings)])
    assert np.all(r_k - 2.0 * h * rings / dx >= R - depth - 0.5 * dw)
    assert np.hypot(*c.fluid.T).min() == pytest.approx(R + 0.5 * dw)


def test_wall_grading_off_is_the_uniform_layout():
    a = cylinder_particles(D, 0.11, *BOX)
    b = cylinder_particles(D, 0.11, *BOX, wall_spacing=0.11)
    assert np.array_equal(a.fluid, b.fluid) and np.array_equal(a.wall, b.wall)
    assert np.array_equal(a.fluid_volume, b.fluid_volume)
    assert np.all(a.fluid_spacing == 0.11) and a.wall_spacing == 0.11
    with pytest.raises(ValueError, match="wall_spacing"):
        cylinder_particles(D, 0.11, *BOX, wall_spacing=0.2)
    with pytest.raises(ValueError, match="growth"):
        cylinder_particles(D, 0.11, *BOX, wall_spacing=0.05, growth=1.0)


# --- graded y (issue 6) -------------------------------------------------------------------------


@pytest.mark.parametrize("dx", [0.11, 0.05])
def test_graded_y(dx):
    spacing = graded_spacing(dx, 2 * dx, 1.5, 3.5)
    c = cylinder_particles(D, dx, *BOX, graded_y=spacing)
    assert c.spacing_y is None
    widths = np.diff(np.concatenate([c.lattice_y, [c.lattice_y[0] + 8.0]]))
    assert widths.min() == pytest.approx(dx, rel=0.02)
    assert widths.max() == pytest.approx(2 * dx, rel=0.02)
    assert np.max(widths[1:] / widths[:-1]) < 1.1  # smooth, across the periodic edge too
    nn = nearest_neighbour_distance(np.vstack([c.fluid, c.wall]), c.periodic_y)
    assert nn.min() >= 0.7 * dx
    hole = largest_empty_circle(c.fluid, c.region, dx)
    assert hole.radius + hole.error_bound < 1.5 * dx  # cells dx x 2dx: half-diagonal 1.12 dx
    assert c.fluid_volume.sum() == pytest.approx(c.region.area, rel=1e-10)
    lat = c.fluid[c.fluid_kind == FLUID_LATTICE]
    x = c.lattice_x[len(c.lattice_x) // 2 + 40]
    assert np.array_equal(np.sort(lat[lat[:, 0] == x, 1]), c.lattice_y)
    d, _ = cKDTree(c.fluid).query(c.fluid * [1.0, -1.0])
    assert d.max() < 1e-9


# --- the building blocks ------------------------------------------------------------------------


def test_uniform_axis_tiles_with_half_cells_at_the_edges():
    xs, s = uniform_axis(-4.0, 4.0, 0.11)
    assert len(xs) == 73 and s == pytest.approx(8 / 73)
    assert xs[0] == pytest.approx(-4 + s / 2) and xs[-1] == pytest.approx(4 - s / 2)


def test_graded_axis_reduces_to_uniform_and_widths_sum():
    ys, w = graded_axis(-4.0, 4.0, lambda y: np.full_like(y, 0.1))
    assert len(ys) == 80 and np.allclose(w, 0.1) and np.allclose(ys, -3.95 + 0.1 * np.arange(80))
    ys, w = graded_axis(-4.0, 4.0, graded_spacing(0.05, 0.2, 1.0, 3.0))
    assert w.sum() == pytest.approx(8.0)
    assert np.all((ys > -4) & (ys < 4)) and np.all(np.diff(ys) > 0)


def test_nearest_neighbour_distance_against_brute_force():
    rng = np.random.default_rng(7)
    pts = rng.random((300, 2)) * [3.0, 2.0] + [-1.0, -1.0]
    assert np.allclose(nearest_neighbour_distance(pts), brute_nn(pts))
    assert np.allclose(nearest_neighbour_distance(pts, (-1.0, 1.0)), brute_nn(pts, 2.0))
    # two points close only through the periodic edge
    pair = np.array([[0.0, -0.99], [0.0, 0.98]])
    assert nearest_neighbour_distance(pair, (-1.0, 1.0)) == pytest.approx([0.03, 0.03])
    assert nearest_neighbour_distance(pair) == pytest.approx([1.97, 1.97])


def test_largest_empty_circle_of_known_lattices():
    a = 0.1
    xs, _ = uniform_axis(0.0, 2.0, a)
    ys, _ = uniform_axis(-1.0, 1.0, a)
    pts = tensor_lattice(xs, ys)
    region = FluidRegion(0.0, 2.0, -1.0, 1.0, periodic_y=True)
    hole = largest_empty_circle(pts, region, a)
    assert hole.radius == pytest.approx(a / math.sqrt(2), rel=1e-3)
    # one missing particle: the hole is one spacing (centred where it was)
    missing = np.argmin(np.hypot(pts[:, 0] - 1.05, pts[:, 1] - 0.05))
    hole = largest_empty_circle(np.delete(pts, missing, axis=0), region, a)
    assert hole.radius == pytest.approx(a, rel=1e-3)
    assert np.allclose(hole.centre, pts[missing], atol=0.02 * a)
    # a hole straddling the periodic edge is found too
    edge = np.abs(pts[:, 1]) > 1 - a
    hole = largest_empty_circle(pts[~edge | (pts[:, 0] < 0.5)], region, a)
    assert hole.radius > 1.5 * a
    # the body is not a hole
    ring_region = FluidRegion(0.0, 2.0, -1.0, 1.0, True, (1.0, 0.0), 0.3)
    outside = np.hypot(pts[:, 0] - 1.0, pts[:, 1]) > 0.3
    hole = largest_empty_circle(pts[outside], ring_region, a)
    assert hole.radius < 1.5 * a


# --- rings = "off_axis": no fluid particle on the symmetry line ---------------------------------


@pytest.mark.parametrize(("dx", "graded"), [(0.11, False), (0.075, False), (0.11, True)])
def test_off_axis_puts_no_fluid_particle_on_the_axis(dx, graded):
    options = {"graded_y": graded_spacing(dx, 2 * dx, 1.5, 3.5)} if graded else {}
    default = cylinder_particles(D, dx, *BOX, **options)
    c = cylinder_particles(D, dx, *BOX, off_axis=True, **options)
    # the alternating rings hold a particle at the rear stagnation point (and at the front
    # when ring 0's count is even); off_axis none on the axis at all, the nearest at about
    # half a spacing, as the lattice rows either side of it
    at_stagnation = np.hypot(np.abs(default.fluid[:, 0]) - (R + 0.5 * dx), default.fluid[:, 1])
    assert np.sum(at_stagnation < 1e-9) >= 1
    assert np.abs(c.fluid[:, 1]).min() == pytest.approx(0.5 * dx, rel=0.05)
    assert len(c.lattice_y) % 2 == 0
    # and it is as good a packing: the spacing and hole checks, symmetry, volume
    nn = nearest_neighbour_distance(np.vstack([c.fluid, c.wall]), c.periodic_y)
    assert nn.min() >= 0.7 * dx
    d, _ = cKDTree(c.wall).query(c.fluid)
    assert d.min() >= 0.9 * dx
    hole = largest_empty_circle(c.fluid, c.region, dx)
    assert hole.radius + hole.error_bound < 1.5 * dx
    d, _ = cKDTree(c.fluid).query(c.fluid * [1.0, -1.0])
    assert d.max() < 1e-9 * dx
    assert c.fluid_volume.sum() == pytest.approx(c.region.area, rel=1e-10)
    rings = c.fluid_kind == FLUID_RING
    assert np.allclose(np.hypot(*c.fluid[rings].T), R + (c.fluid_ring[rings] + 0.5) * dx)


def test_an_even_axis_has_no_cell_centre_at_the_middle():
    ys, used = uniform_axis(-4.0, 4.0, 8.0 / 73, even=True)
    assert len(ys) == 72 and np.abs(ys).min() == pytest.approx(0.5 * used)
    ys, widths = graded_axis(-4.0, 4.0, graded_spacing(0.11, 0.33, 1.5, 3.0), even=True)
    assert len(ys) % 2 == 0 and np.abs(ys).min() > 0.4 * 0.11
    assert widths.sum() == pytest.approx(8.0)
