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
    # (the case file adds it at t = 8; perturbation_time = 0 puts it in the initial state)
    case = case_file("cylinder_re100_graded", *COARSE, "setup.start_perturbation=0.1",
                     "setup.perturbation_time=0")
    state = case.setup_spec.make_initial(case)
    vy = state.v[:, 1]
    peak = np.argmax(vy)
    assert vy[peak] == pytest.approx(0.1, rel=0.05)  # 0.1 U at its centre
    assert np.hypot(state.x[peak, 0] - 1.5, state.x[peak, 1]) < 0.15
    assert np.all(vy >= 0) and np.all(vy[np.hypot(state.x[:, 0] - 1.5, state.x[:, 1]) > 2] < 1e-6)
    plain = case_file("cylinder_re100_graded", *COARSE, "setup.start_perturbation=0.0")
    assert np.all(plain.setup_spec.make_initial(plain).v[:, 1] == 0.0)


def by_id(arrays: dict[str, np.ndarray], name: str) -> np.ndarray:
    return arrays[name][np.argsort(arrays["id"])]


def test_a_later_perturbation_is_added_once_at_its_time() -> None:
    # the bump added at t = 0.02 instead of in the initial state: the runs agree bit for bit
    # to that output, and a step later the difference is the bump
    common = [*COARSE, "time.end=0.04", "time.output_interval=0.01", *NO_FILES]
    late = throughflow.run(case_file("cylinder_re100_graded", *common,
                                     "setup.start_perturbation=0.3",
                                     "setup.perturbation_time=0.02"), progress=False)
    plain = throughflow.run(case_file("cylinder_re100_graded", *common,
                                      "setup.start_perturbation=0.0"), progress=False)
    assert late.case.setup_spec.make_initial(late.case).v[:, 1].max() == 0.0
    (_, before), (_, before_plain) = late.snapshots[2], plain.snapshots[2]
    assert np.array_equal(by_id(before, "v"), by_id(before_plain, "v"))
    (_, after), (_, after_plain) = late.snapshots[3], plain.snapshots[3]
    fluid = by_id(after, "kind") == kind_codes()["fluid"]
    x = by_id(after, "x")[fluid]
    bump = 0.3 * np.exp(-np.sum(((x - [1.5, 0.0]) / 0.5) ** 2, axis=1))
    dvy = (by_id(after, "v") - by_id(after_plain, "v"))[fluid, 1]
    assert np.abs(dvy - bump).max() < 0.03  # one 0.01 D/U of evolution later
    assert dvy.max() == pytest.approx(0.3, rel=0.05)


def test_a_restart_after_the_perturbation_does_not_add_it_again(tmp_path) -> None:
    # stopped (SIGINT) once a checkpoint is past the perturbation, continued with
    # --restart: the same run bit for bit as one never stopped
    import signal
    import subprocess
    import sys
    import time

    from throughflow.io import checkpoint as ckpt
    from throughflow.io.run_dir import load_run

    sets = [*COARSE, "time.end=0.6", "time.output_interval=0.05", "output.snapshot_every=1",
            "output.paraview=false", "output.plots=false", "run.checkpoint_interval=0.05",
            "setup.start_perturbation=0.3", "setup.perturbation_time=0.1", "run.threads=2"]
    args = [a for s in sets for a in ("--set", s)]
    path = str(ROOT / "cases" / "cylinder_re100_graded.toml")

    def cli(*extra: str) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, "-m", "throughflow.cli", "run", path,
                                 *extra, *args, "--no-progress"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    reference = cli("--out", str(tmp_path / "reference"))
    assert reference.wait(timeout=600) == 0, reference.stderr.read()
    stopped = tmp_path / "stopped"
    process = cli("--out", str(stopped))
    deadline = time.monotonic() + 300
    while True:
        newest = ckpt.newest_checkpoint(stopped)
        if newest is not None and ckpt.read_checkpoint(newest)[0]["time"] > 0.15:
            break
        assert process.poll() is None, "the run ended before a checkpoint past t = 0.15"
        assert time.monotonic() < deadline
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=120) == 130
    restarted = cli("--restart", str(stopped))
    assert restarted.wait(timeout=600) == 0, restarted.stderr.read()
    a = load_run(tmp_path / "reference").snapshot(-1).arrays
    b = load_run(stopped).snapshot(-1).arrays
    assert all(np.array_equal(a[name], b[name]) for name in a)


def test_a_velocity_change_for_a_wall_particle_is_refused_with_its_kind() -> None:
    from throughflow.runner import new_simulation

    case = case_file("cylinder_re100_graded", *COARSE)
    sim = new_simulation(case, case.setup_spec.make_initial(case), 1)
    arrays = sim.arrays()
    dv = np.zeros_like(arrays["v"])
    wall = int(np.flatnonzero(arrays["kind"] == kind_codes()["wall"])[0])
    dv[wall, 1] = 0.1
    with pytest.raises(ValueError, match="only fluid particles"):
        sim.add_fluid_velocity(dv)
    with pytest.raises(ValueError, match="columns"):
        sim.add_fluid_velocity(np.zeros((len(dv), 3)))
    fluid = arrays["kind"] == kind_codes()["fluid"]
    dv[:] = 0.0
    dv[fluid, 0] = 0.25
    sim.add_fluid_velocity(dv)
    assert np.array_equal(sim.arrays()["v"], arrays["v"] + dv)
