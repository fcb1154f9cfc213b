"""Taylor-Green vortex with the cylinder cases' physics (``validation/taylor_green/run.py``):
numerical dissipation of what keeps the particles regular. Measured 2026-12-14 at n = 50,
Re = 100, t <= 1: particle shifting (repulsion off) decays at 1.023 of the exact rate; the
paper's repulsion (zeta = 0.05) at 2.14; nothing at 0.83 (1/e-amplitude errors growing)."""

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).parents[1] / "validation" / "taylor_green" / "run.py"


@pytest.fixture(scope="module")
def taylor_green():
    spec = importlib.util.spec_from_file_location("taylor_green_run", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_shifting_decays_the_vortex_at_the_exact_rate(taylor_green) -> None:
    result = taylor_green.run(50, 100.0, "shifting", 1.0, threads=2)
    assert result["failure"] is None
    assert abs(result["rate_over_exact"] - 1.0) < 0.05, result["rate_over_exact"]


def test_the_papers_repulsion_adds_numerical_viscosity(taylor_green) -> None:
    """The comparison the cylinder cases' choice rests on: at the same resolution the
    repulsive term of eqs. 8-9 with zeta = 0.05 decays the vortex far faster than exact."""
    result = taylor_green.run(50, 100.0, "zeta0.05", 1.0, threads=2)
    assert result["rate_over_exact"] > 1.5, result["rate_over_exact"]


def test_the_wendland_kernel_with_shifting_decays_the_vortex_at_the_exact_rate(
        taylor_green) -> None:
    """physics.kernel = "wendland_c2" through the whole step (Bonet-Lok, shifting): measured
    1.012 of the exact rate at n = 50 (2026-12-24)."""
    result = taylor_green.run(50, 100.0, "shifting", 1.0, threads=2, kernel="wendland_c2")
    assert result["failure"] is None
    assert abs(result["rate_over_exact"] - 1.0) < 0.05, result["rate_over_exact"]


def test_plain_sph_pairs_with_the_cubic_spline_and_not_with_wendland(taylor_green) -> None:
    """What the Wendland kernel is for (Dehnen & Aly 2012): with the plain gradient and
    nothing keeping the particles apart, the cubic spline at h = 2 dx lets ~1,800 pairs
    close to under 0.05 h by t = 1, the Wendland C2 kernel none (closest 0.28 h; measured
    2026-12-24, n = 50)."""
    cubic = taylor_green.run(50, 100.0, "none", 1.0, threads=2, correction="none")
    wendland = taylor_green.run(50, 100.0, "none", 1.0, threads=2, correction="none",
                                kernel="wendland_c2")
    assert max(cubic["close_fluid_pairs"]) > 500, cubic["close_fluid_pairs"]
    assert max(wendland["close_fluid_pairs"]) == 0, wendland["close_fluid_pairs"]
    assert min(wendland["closest_fluid_pair_h"]) > 0.2
