"""The Re = 100 cylinder with rows graded in y (paper section 6.3, issue 6): the graded
lattice and its zone, the births that keep it, and short runs of the case files."""

from pathlib import Path

import numpy as np
import pytest
import throughflow
from throughflow.case import load_case
from throughflow.case_schema.errors import CaseError
from throughflow.geometry import graded_axis, graded_spacing
from throughflow.setups import cylinder
from throughflow.setups.base import kind_codes

ROOT = Path(__file__).resolve().parents[1]
SHEDDING_KEYS = {"strouhal", "cd_mean", "cl_amplitude", "n_periods", "wall_seconds",
                 "particle_steps_per_second", "n_particles", "mass_budget_error",
                 "particles_inside_body", "largest_hole_dx"}
NO_FILES = ["output.snapshots=false", "output.paraview=false", "output.plots=false"]
# A coarse graded lattice (dx = 0.11 D, rows to 0.22 D) that a test can run for a while.
COARSE = ["setup.spacing_ratio=0.11", "setup.coarse_spacing_ratio=0.22",
          "setup.fine_half_width=1.7", "setup.coarse_from=3.0"]


def case_file(name: str, *overrides: str) -> throughflow.Case:
    return load_case(ROOT / "cases" / f"{name}.toml", list(overrides))


def rows_of(x: np.ndarray) -> dict[float, np.ndarray]:
    """The sorted x positions of the particles on each row y (rounded to 1e-9)."""
    y = np.round(x[:, 1], 9)
    return {float(row): np.sort(x[y == row, 0]) for row in np.unique(y)}


def test_every_graded_row_tiles_the_zone_with_near_square_cells() -> None:
    case = case_file("cylinder_re100_graded")
    params = case.setup
    body = cylinder.particles(case)
    zone = cylinder.zone_length(params)
    dx = cylinder.lattice_spacing(params)
    ys, widths = graded_axis(-4.0, 4.0, graded_spacing(dx, 0.165, 1.5, 3.0))
    assert np.array_equal(ys, body.lattice_y)
    # each row's x spacing divides the zone length, zone / n, and is the nearest such to the
    # row's height: off by at most half a step of n (12% where n = 4 or 5, the coarse rows)
    per_zone = zone / body.row_spacing_x
    assert np.allclose(per_zone, np.round(per_zone), rtol=0, atol=1e-9)
    quantum = 0.5 / np.round(per_zone)
    assert np.all(np.abs(body.row_spacing_x / widths - 1.0) < quantum + 0.01)
    # fine near the body (the rings' spacing), coarse at the sides
    assert body.row_spacing_x[np.abs(body.lattice_y) < 1.0] == pytest.approx(dx, rel=1e-12)
    assert body.row_spacing_x.max() == pytest.approx(0.165, rel=0.12)
    # h follows the local spacing: twice the square root of each cell
    state = case.setup_spec.make_initial(case)
    assert state.h.min() == pytest.approx(2 * dx, rel=0.03)
    assert state.h.max() == pytest.approx(2 * body.row_spacing_x.max(), rel=0.12)
    # and the grading pays: fewer particles than the uniform twin
    uniform = case_file("cylinder_re100_uniform")
    assert cylinder.lattice_spacing(uniform.setup) == pytest.approx(dx, rel=1e-12)
    assert state.n_particles < 0.6 * uniform.setup_spec.make_initial(uniform).n_particles


def test_the_inflow_zone_keeps_the_graded_rows_after_many_births() -> None:
    case = case_file("cylinder_re100_graded", *COARSE, "time.end=2.0",
                     "time.output_interval=0.5", *NO_FILES)
    zone = cylinder.zone_length(case.setup)
    face = case.setup.inflow_x
    initial = case.setup_spec.make_initial(case)
    inflow = kind_codes()["inflow"]
    before = rows_of(initial.x[(initial.x[:, 0] < face) & (initial.x[:, 0] >= face - zone)])
    result = throughflow.run(case, progress=False)
    final = result.final
    born = {z["name"]: z["particles_born"] for z in result.core_diagnostics[-1]["zones"]}
    n_rows = len(before)
    assert born["inlet"] >= 2 * sum(len(xs) for xs in before.values())  # 2 zones' worth
    after = rows_of(final["x"][final["kind"] == inflow])
    assert after.keys() == before.keys(), "the zone lost or gained rows"
    for row, xs in before.items():
        # the same particles per row, the same spacing: a rigid shift of the initial row
        assert len(after[row]) == len(xs), f"row y = {row}"
        assert np.allclose(np.diff(after[row]), np.diff(xs), rtol=0, atol=1e-9)
    assert n_rows == len(cylinder.particles(case).lattice_y)


def test_bad_grading_is_named_with_the_fix() -> None:
    with pytest.raises(CaseError, match="is not coarser than setup.spacing_ratio"):
        case_file("cylinder_re100_graded", "setup.coarse_spacing_ratio=0.05")
    with pytest.raises(CaseError, match="must hold the ring region"):
        case_file("cylinder_re100_graded", "setup.fine_half_width=0.8")
    with pytest.raises(CaseError, match="coarse_from"):
        case_file("cylinder_re100_graded", "setup.coarse_from=5.0")


def test_a_short_run_has_the_shedding_keys() -> None:
    # (every case file also runs briefly in test_setups.py)
    case = case_file("cylinder_re100_graded", "time.end=0.1", "time.output_interval=0.05",
                     "setup.average_from=0.0", *NO_FILES)
    result = throughflow.run(case, progress=False)
    summary = result.summary
    assert SHEDDING_KEYS <= summary.keys()
    assert summary["particles_inside_body"] == 0
    assert summary["mass_budget_error"] < 1e-12
    assert summary["strouhal"] is None  # no shedding yet
    assert 0.5 < summary["largest_hole_dx"] < 1.5  # no void: about a lattice half-diagonal


def test_the_start_perturbation_is_a_small_bump_in_the_near_wake() -> None:
    case = case_file("cylinder_re100_graded", *COARSE)
    state = case.setup_spec.make_initial(case)
    vy = state.v[:, 1]
    peak = np.argmax(vy)
    assert vy[peak] == pytest.approx(0.1, rel=0.05)  # 0.1 U at its centre
    assert np.hypot(state.x[peak, 0] - 1.5, state.x[peak, 1]) < 0.15
    assert np.all(vy >= 0) and np.all(vy[np.hypot(state.x[:, 0] - 1.5, state.x[:, 1]) > 2] < 1e-6)
    plain = case_file("cylinder_re100_graded", *COARSE, "setup.start_perturbation=0.0")
    assert np.all(plain.setup_spec.make_initial(plain).v[:, 1] == 0.0)
