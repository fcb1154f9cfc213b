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
