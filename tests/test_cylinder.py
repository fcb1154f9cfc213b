"""The Re = 40 cylinder (paper section 6.2, issue 5): the set-up's particles and zones, the
analysis functions on analytic fields, and short runs of both case files."""

import math
from pathlib import Path

import numpy as np
import pytest
import throughflow
from throughflow.analysis import cylinder as measures
from throughflow.case import load_case
from throughflow.setups import cylinder
from throughflow.setups.base import kind_codes

ROOT = Path(__file__).resolve().parents[1]
CASES = ("cylinder_re40_prescribed", "cylinder_re40_nonreflecting")
SUMMARY_KEYS = {"cd_mean", "cd_pressure", "cd_viscous", "cl_mean", "cl_rms",
                "recirculation_length", "separation_angle_deg", "cp_theta", "cp_rms_mean",
                "particles_inside_body", "particles_past_wall_ring", "mass_budget_error",
                "steady", "cp_theta_traction", "cp_theta_quadratic",
                "separation_angle_shear_deg", "inlet_velocity_mean"}
NO_FILES = ["output.snapshots=false", "output.paraview=false", "output.plots=false"]


def short(name: str, *overrides: str, t_end: float = 2.0) -> throughflow.Case:
    """A case file cut to t U / D = ``t_end``, averaged over its second half."""
    return load_case(ROOT / "cases" / f"{name}.toml",
                     [f"time.end={t_end}", "time.output_interval=0.25",
                      f"setup.average_from={0.5 * t_end}", *overrides])


# --- the set-up --------------------------------------------------------------------------------

def test_the_particles_and_zones_follow_the_geometry() -> None:
    case = short("cylinder_re40_nonreflecting")
    state = case.setup_spec.make_initial(case)
    dx = cylinder.lattice_spacing(case.setup)
    assert dx == pytest.approx(15.0 / 136)  # the nearest to 0.11 D that tiles 15 D
    assert cylinder.zone_length(case.setup) == pytest.approx(4 * dx)  # >= 2h = 4 dx
    codes = kind_codes()
    fluid = state.kind == codes["fluid"]
    wall = state.kind == codes["wall"]
    r = np.hypot(state.x[:, 0], state.x[:, 1])
    assert np.all(r[wall] < 0.5) and np.all(r[fluid] > 0.5)
    # about 10,000 fluid particles in the domain, as the paper
    in_domain = fluid & (state.x[:, 0] > -5) & (state.x[:, 0] < 10)
    assert 9500 < in_domain.sum() < 10500
    np.testing.assert_allclose(state.h, 2 * dx)
    # fluid at the inlet state, walls at rest; the masses are rho times the volumes
    np.testing.assert_allclose(state.v[fluid, 0], 1.0)
    np.testing.assert_allclose(state.v[wall], 0.0)
    area = 15.0 * 8.0 + 2 * 4 * dx * 8.0 - math.pi * 0.25
    assert state.m[fluid].sum() == pytest.approx(area, rel=1e-9)
    inlet, outlet = state.zones
    assert inlet["face_point"] == [-5.0, 0.0] and inlet["normal"] == [1.0, 0.0]
    assert outlet["face_point"] == [10.0, 0.0] and outlet["normal"] == [-1.0, 0.0]
    assert inlet["condition"]["type"] == "giles_inflow"
    assert inlet["condition"]["sigma"] == 0.0  # the paper's non-reflecting inlet by default
    assert state.domain["periodic"] == [False, True]
    ref = cylinder.reference_state(case)
    assert ref["a"] == pytest.approx(10.0) and ref["Re"] == pytest.approx(40.0)


def test_the_relaxed_inlet_reaches_the_core() -> None:
    case = short("cylinder_re40_nonreflecting", "setup.inflow_sigma=0.5")
    inlet = case.setup_spec.make_initial(case).zones[0]["condition"]
    assert inlet["sigma"] == 0.5 and inlet["relaxation_length"] == pytest.approx(15.0)


def test_the_face_mean_outlet_reaches_the_core() -> None:
    def outlet(*overrides: str) -> dict:
        case = short("cylinder_re40_nonreflecting", *overrides)
        return case.setup_spec.make_initial(case).zones[1]["condition"]

    assert outlet()["scope"] == "each_particle"
    assert outlet('setup.outflow_scope="face_mean"')["scope"] == "face_mean"


def test_rings_graded_at_the_wall_take_their_own_h() -> None:
    case = short("cylinder_re40_nonreflecting", "setup.wall_spacing_ratio=0.05")
    state = case.setup_spec.make_initial(case)
    dx = cylinder.lattice_spacing(case.setup)
    codes = kind_codes()
    wall, fluid = state.kind == codes["wall"], state.kind == codes["fluid"]
    np.testing.assert_allclose(state.h[wall], 2 * 0.05)
    r = np.hypot(state.x[:, 0], state.x[:, 1])
    first = fluid & (r < 0.5 + 0.05)  # the first fluid ring, at R + dw / 2
    assert first.any() and np.allclose(r[first], 0.525)
    np.testing.assert_allclose(state.h[first], 2 * 0.05)
    far = fluid & (r > 1.5)
    np.testing.assert_allclose(state.h[far], 2 * dx)
    # h grows from the wall's to the lattice's, never past it
    assert state.h[fluid].min() == pytest.approx(0.1)
    assert state.h[fluid].max() == pytest.approx(2 * dx)
    area = 15.0 * 8.0 + 2 * 4 * dx * 8.0 - math.pi * 0.25
    assert state.m[fluid].sum() == pytest.approx(area, rel=1e-9)


def test_a_wall_spacing_not_finer_than_the_lattice_is_named_with_the_fix() -> None:
    from throughflow.case import CaseError

    with pytest.raises(CaseError, match="setup.wall_spacing_ratio = 0.2 is not finer"):
        short("cylinder_re40_nonreflecting", "setup.wall_spacing_ratio=0.2")


def test_a_missing_viscosity_is_named_with_the_fix() -> None:
    import tomllib

    from throughflow.case import CaseError, case_from_dict

    path = ROOT / "cases" / "cylinder_re40_prescribed.toml"
    text = path.read_text().replace("[physics.physical_viscosity]\nmu = 0.025\n", "")
    with pytest.raises(CaseError, match="physics.physical_viscosity"):
        case_from_dict(tomllib.loads(text))


# --- the analysis on analytic fields -----------------------------------------------------------

def _cloud(seed: int = 1) -> np.ndarray:
    """Jittered lattice points outside r = 0.5 in [-2, 2]^2."""
    rng = np.random.default_rng(seed)
    g = np.arange(-2.0, 2.0, 0.1) + 0.05
    x = np.array([(a, b) for a in g for b in g]) + rng.uniform(-0.03, 0.03, (len(g) ** 2, 2))
    return x[np.hypot(x[:, 0], x[:, 1]) > 0.5]


def test_mls_reproduces_a_linear_field_at_the_surface() -> None:
    x = _cloud()
    f = 3.0 + 2.0 * x[:, 0] - 0.5 * x[:, 1]
    interpolate = measures.PointInterpolator(x, h=0.2)
    points = measures.surface_points(0.5, np.arange(0, 181, 15.0))
    exact = 3.0 + 2.0 * points[:, 0] - 0.5 * points[:, 1]
    np.testing.assert_allclose(interpolate(points, f), exact, atol=1e-10)


def test_quadratic_mls_reproduces_a_quadratic_field_at_the_surface() -> None:
    x = _cloud()
    def field(p: np.ndarray) -> np.ndarray:
        return (1.0 + p[:, 0] - 2.0 * p[:, 1] + 0.7 * p[:, 0] ** 2 - 1.3 * p[:, 0] * p[:, 1]
                + 0.4 * p[:, 1] ** 2)
    points = measures.surface_points(0.5, np.arange(0, 181, 15.0))
    quadratic = measures.PointInterpolator(x, h=0.2, order=2)
    np.testing.assert_allclose(quadratic(points, field(x)), field(points), atol=1e-10)
    # the linear fit cannot: one-sided at the wall it misses the curvature
    linear = measures.PointInterpolator(x, h=0.2)
    assert np.abs(linear(points, field(x)) - field(points)).max() > 1e-3


def _potential_flow_cp(x: np.ndarray, radius: float = 0.5) -> np.ndarray:
    """cp of the potential flow past a cylinder (U along +x): 2 R^2 cos(2 phi) / r^2 - R^4 / r^4,
    1 - 4 sin^2(theta) on the surface."""
    r2 = (x ** 2).sum(axis=1)
    return 2.0 * radius ** 2 * (x[:, 0] ** 2 - x[:, 1] ** 2) / r2 ** 2 - radius ** 4 / r2 ** 2


def test_quadratic_mls_surface_pressure_converges_at_second_order() -> None:
    """On the potential flow's pressure (steep and curved normal to the wall, as the real
    flow's outside the boundary layer) the surface value from the one-sided fit converges
    at about second order with the quadratic basis, and the linear one's error is 2.5-5x
    larger at the same spacing (h = 2 dx, jittered lattices)."""
    theta = np.arange(0.0, 181.0, 5.0)
    points = measures.surface_points(0.5, theta)
    exact = 1.0 - 4.0 * np.sin(np.radians(theta)) ** 2
    errors = {}
    for dx in (0.05, 0.025):
        rng = np.random.default_rng(3)
        g = np.arange(-1.2, 1.2, dx) + 0.5 * dx
        x = np.array([(a, b) for a in g for b in g]) + rng.uniform(-0.25 * dx, 0.25 * dx,
                                                                  (len(g) ** 2, 2))
        x = x[np.hypot(x[:, 0], x[:, 1]) > 0.5 + 0.25 * dx]
        f = _potential_flow_cp(x)
        for order in (1, 2):
            fit = measures.PointInterpolator(x, h=2.0 * dx, order=order)(points, f)
            errors[dx, order] = np.abs(fit - exact).max()
    assert errors[0.05, 2] / errors[0.025, 2] > 4.0  # second order; measured 6.5
    assert errors[0.05, 1] > 2.0 * errors[0.05, 2]  # 2.6
    assert errors[0.025, 1] > 4.0 * errors[0.025, 2]  # 5.0
    assert errors[0.025, 2] < 0.025  # 0.017


def test_mls_wraps_a_periodic_axis() -> None:
    x = _cloud()
    f = np.sin(np.pi * x[:, 1] / 2.0)  # periodic over y in [-2, 2)
    interpolate = measures.PointInterpolator(x, h=0.2, periodic_y=(-2.0, 2.0))
    # at the edges the support wraps: the fit still sees the field on both sides
    y = np.array([1.99, -1.99, 0.3])
    values = interpolate(np.column_stack([np.ones(3), y]), f)
    np.testing.assert_allclose(values, np.sin(np.pi * y / 2.0), atol=0.01)


def test_surface_geometry_runs_from_the_front_to_the_rear() -> None:
    points = measures.surface_points(0.5, [0.0, 90.0, 180.0])
    np.testing.assert_allclose(points, [[-0.5, 0.0], [0.0, 0.5], [0.5, 0.0]], atol=1e-15)
    np.testing.assert_allclose(measures.tangent_directions([90.0]), [[1.0, 0.0]], atol=1e-15)


def test_recirculation_length_and_separation_angle() -> None:
    x = np.linspace(0.5, 5.0, 200)
    u = np.tanh(x - 2.58)  # reversed flow up to x = 2.58
    assert measures.recirculation_length(x, u, 0.5) == pytest.approx(2.08, abs=1e-3)
    assert measures.recirculation_length(x, np.ones_like(x), 0.5) == 0.0
    assert measures.recirculation_length(x, -np.ones_like(x), 0.5) is None
    # the surface's own (no-slip) sample a little above zero is not the end of the bubble
    noisy = u.copy()
    noisy[0] = 0.009
    assert measures.recirculation_length(x, noisy, 0.5) == pytest.approx(2.08, abs=1e-3)
    theta = np.arange(0.0, 181.0)
    ut = np.cos(np.radians(theta) * 90.0 / 126.3)  # turns negative at 126.3 deg from the front
    assert measures.separation_angle(theta, ut) == pytest.approx(53.7, abs=0.05)
    assert measures.separation_angle(theta, np.ones_like(theta)) is None


def test_the_surface_traction_recovers_a_smooth_pressure_and_keeps_the_total() -> None:
    # Two wall rings, each particle carrying the force -(p(theta) n + tau t) ds of its arc
    # (half on each ring): the tent spreading gives back p and tau to second order in the
    # ring spacing (p spans 4: within 1.25% of that at dx = D / 20), and the integral over
    # the surface is the sum of the particles' forces.
    R, dx = 0.5, 0.05
    x, f = [], []
    for ring, r in enumerate((R - 0.5 * dx, R - 1.5 * dx)):
        n = 2 * round(math.pi * R / dx)
        for k in range(n):
            phi = 2.0 * math.pi * (k + 0.5 * ring) / n
            pos = np.array([r * math.cos(phi), r * math.sin(phi)])
            theta = math.atan2(abs(pos[1]), -pos[0])
            normal = pos / r
            tangent = np.array([math.sin(theta), math.copysign(1.0, pos[1]) * math.cos(theta)])
            p, tau = 1.0 - 4.0 * math.sin(theta) ** 2, 0.3 * math.sin(2.0 * theta)
            x.append(pos)
            f.append(-(p * normal) * math.pi * R / n + tau * tangent * math.pi * R / n)
    theta = np.arange(0.0, 181.0, 5.0)
    width = math.degrees(dx / (R - 0.5 * dx))
    normal, shear = measures.surface_traction(np.array(x), np.array(f), theta, width, R)
    exact = 1.0 - 4.0 * np.sin(np.radians(theta)) ** 2
    np.testing.assert_allclose(-normal, exact, atol=0.05)
    np.testing.assert_allclose(shear, 0.3 * np.sin(2.0 * np.radians(theta)), atol=0.01)
    fine = np.arange(0.0, 180.0 + 1e-9, 0.25)
    total_n, _ = measures.surface_traction(np.array(x), np.array(f), fine, width, R)
    forces_n = sum(float(fi @ (xi / np.hypot(*xi))) for xi, fi in zip(x, f, strict=True))
    assert np.trapezoid(total_n, np.radians(fine)) * 2.0 * R == pytest.approx(forces_n, rel=1e-3)


def test_the_steady_criterion_filters_the_ripple() -> None:
    t = np.arange(0.0, 80.0, 0.25)
    ripple = 0.05 * np.sin(2 * np.pi * t / 1.5)
    settled = 1.87 + ripple
    assert measures.steady_change(t, settled, 20.0, 5.0) < 0.005
    drifting = 1.87 * (1 + 0.002 * t) + ripple
    assert measures.steady_change(t, drifting, 20.0, 5.0) > 0.005
    assert measures.steady_change(t[:40], settled[:40], 20.0, 5.0) is None


def test_angles_where_no_fluid_reached_the_surface_are_named() -> None:
    """An output whose MLS found no fluid in reach at the front (a nan there) leaves those
    angles' means none, and the summary lists them instead of only a NaN in the table."""
    from throughflow.setups import cylinder_measures

    case = short("cylinder_re40_nonreflecting")
    params = case.setup
    theta = np.arange(0.0, 180.0 + 1e-9, cylinder_measures.THETA_STEP)
    radius, dx = 0.5 * params.diameter, cylinder.lattice_spacing(params)
    line_x = np.arange(radius, radius + cylinder_measures.CENTRELINE_LENGTH * params.diameter,
                       0.25 * dx)
    p_ref = 71.43
    surface = p_ref + 0.5 * np.cos(np.radians(theta))
    samples = []
    for k in range(3):
        p = surface.copy()
        if k == 1:
            p[theta <= 12.0] = math.nan  # this output: nobody within reach at 0-12 deg
        samples.append({"p_surface": p, "p_upper": p, "p_lower": p, "p_face": p_ref,
                        "u_tangential": np.cos(np.radians(theta)),
                        "u_centreline": line_x - 2.0})
    figures = cylinder_measures._surface_figures(samples, case,
                                                 {"rho": 1.0, "u": 1.0, "p": p_ref})
    assert figures["cp_theta_unread_deg"] == [0.0, 5.0, 10.0]
    cp = {row[0]: row[1] for row in figures["cp_theta"]}
    assert math.isnan(cp[10.0]) and cp[15.0] == pytest.approx(math.cos(math.radians(15.0)))


# --- short runs of the case files ---------------------------------------------------------------

@pytest.mark.parametrize("name", CASES)
def test_a_short_run_has_the_summary_keys_and_keeps_the_body_empty(name: str) -> None:
    result = throughflow.run(short(name, *NO_FILES), progress=False)
    summary = result.summary
    assert SUMMARY_KEYS <= summary.keys()
    # none inside r = D/2 (the wall contact force of the case files keeps them out)
    assert summary["particles_past_wall_ring"] == 0
    assert summary["particles_inside_body"] == 0
    assert summary["mass_budget_error"] < 1e-12
    assert abs(summary["cl_mean"]) < 1e-6  # the start is mirror-symmetric about y = 0
    assert len(summary["cp_theta"]) == 37 and summary["cp_theta"][0][0] == 0.0
    assert summary["cp_theta_unread_deg"] == []  # the fluid within the wall's reach all round
    # after the start-up: the front stagnation point above the sides by about 2.6 dynamic
    # pressures when steady (reference 1.18 and -1.43; p_inf itself still moves at t = 2),
    # and a drag of the order of the steady one (1.87; the start-up transient is in it)
    cp = {row[0]: row[1] for row in summary["cp_theta"]}
    assert cp[0.0] - cp[90.0] > 1.0
    # the same from the force on the wall particles
    assert len(summary["cp_theta_traction"]) == 37
    cp_traction = {row[0]: row[1] for row in summary["cp_theta_traction"]}
    assert cp_traction[0.0] - cp_traction[90.0] > 1.0
    # and from the quadratic fit
    assert len(summary["cp_theta_quadratic"]) == 37
    cp_quadratic = {row[0]: row[1] for row in summary["cp_theta_quadratic"]}
    assert cp_quadratic[0.0] - cp_quadratic[90.0] > 1.0
    assert 1.0 < summary["cd_mean"] < 4.0
    # the free stream the body saw: set exactly by a prescribed inlet, free to drift (by
    # under a percent once steady) at a non-reflecting one
    if name == "cylinder_re40_prescribed":
        assert summary["inlet_velocity_mean"] == pytest.approx(1.0, abs=1e-12)
    else:
        assert 0.95 < summary["inlet_velocity_mean"] < 1.05


def test_a_short_run_graded_at_the_wall_keeps_the_body_empty() -> None:
    case = short("cylinder_re40_nonreflecting", "setup.wall_spacing_ratio=0.06", *NO_FILES,
                 t_end=1.0)
    summary = throughflow.run(case, progress=False).summary
    assert SUMMARY_KEYS <= summary.keys()
    assert summary["particles_inside_body"] == 0 and summary["particles_past_wall_ring"] == 0
    assert summary["mass_budget_error"] < 1e-12
    cp = {row[0]: row[1] for row in summary["cp_theta"]}
    assert cp[0.0] - cp[90.0] > 1.0
