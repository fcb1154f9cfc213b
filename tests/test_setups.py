"""Set-ups: the particles they make, their analyses on synthetic data, and every case file run
for a short time through ``throughflow.run``."""

import math
from pathlib import Path

import numpy as np
import pytest
import throughflow
from throughflow.case import Case, case_from_dict, load_case
from throughflow.runner import RunResult, output_times
from throughflow.setups import SETUPS, acoustic_wave, shear_wave, shock_tube
from throughflow.status import run_status

ROOT = Path(__file__).resolve().parents[1]
CASE_FILES = sorted((ROOT / "cases").glob("*.toml"))


def case_file(name: str, *overrides: str) -> Case:
    return load_case(ROOT / "cases" / f"{name}.toml", overrides)


def test_registry_kinds_match_the_params_tags() -> None:
    for kind, setup in SETUPS.items():
        assert setup.params.model_fields["kind"].annotation.__args__ == (kind,)


def test_output_times_end_exactly_at_the_end() -> None:
    assert output_times(0.2, 0.02)[-1] == 0.2 and len(output_times(0.2, 0.02)) == 10
    assert output_times(1.0, 0.3) == pytest.approx([0.3, 0.6, 0.9, 1.0])
    assert output_times(0.1, 0.1) == [0.1]


# --- initial states -------------------------------------------------------------------------

def test_sod_particles_have_equal_masses_and_the_two_states() -> None:
    case = case_file("sod")
    state = case.setup_spec.make_initial(case)
    assert state.n_particles == 450  # 400 left + 400 / 8 right
    np.testing.assert_allclose(state.m, state.m[0], rtol=1e-12)
    x = state.x[:, 0]
    assert np.all((x >= -1) & (x < 1))
    left = (x >= -0.5) & (x < 0.5)
    np.testing.assert_array_equal(state.rho[left], 1.0)
    np.testing.assert_array_equal(state.rho[~left], 0.125)
    p = (case.gas.gamma - 1) * state.rho * state.e
    np.testing.assert_allclose(p[left], 1.0)
    np.testing.assert_allclose(p[~left], 0.1)
    np.testing.assert_allclose(state.h, 1.5 * state.m / state.rho)  # h/dx = 1.5 locally
    # The periodic tiling closes: the spacing across the wrap is the right-region spacing.
    spacing = np.diff(np.sort(x))
    assert spacing.max() == pytest.approx(0.02) and spacing.min() == pytest.approx(0.0025)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_periodic_box_is_a_seeded_lattice(dim: int) -> None:
    data = load_case(ROOT / "cases" / "periodic_box.toml").to_dict()
    data["case"]["dimension"] = dim
    data["setup"].update(n=6, velocity=[0.5] * dim)
    case = case_from_dict(data)
    first = case.setup_spec.make_initial(case)
    again = case.setup_spec.make_initial(case)
    assert first.x.shape == (6**dim, dim)
    np.testing.assert_array_equal(first.x, again.x)  # same seed, same particles
    assert np.all((first.x >= 0) & (first.x < 1))
    assert np.all(np.abs(first.v - 0.5) <= 0.05)
    np.testing.assert_allclose(first.m.sum(), 1.0)  # rho * volume
    assert first.domain == {"lo": [0.0] * dim, "hi": [1.0] * dim, "periodic": [True] * dim}


def test_acoustic_wave_is_right_going_and_isentropic() -> None:
    case = case_file("acoustic_wave")
    state = case.setup_spec.make_initial(case)
    a = acoustic_wave.sound_speed(case)
    drho = state.rho - 1.0
    # Right-going: u' = a rho' / rho0 to first order; isentropic: p' = a^2 rho'.
    np.testing.assert_allclose(state.v[:, 0], a * drho, atol=1e-3 * 1e-4)  # eps^2 terms
    p = (case.gas.gamma - 1) * state.rho * state.e
    np.testing.assert_allclose(p - 1.0, a**2 * drho, atol=1e-3 * 1e-4)
    np.testing.assert_allclose(state.m, state.m[0])  # equal masses
    assert np.abs(drho).max() == pytest.approx(1e-4, rel=1e-3)


def test_shear_wave_profile() -> None:
    case = case_file("shear_wave")
    state = case.setup_spec.make_initial(case)
    np.testing.assert_allclose(state.v[:, 0], 0.02 * np.sin(2 * np.pi * state.x[:, 1]))
    np.testing.assert_array_equal(state.v[:, 1], 0.0)


# --- analyses on synthetic data (no solver involved) -----------------------------------------

def synthetic_result(case: Case, snapshots: list, final: dict | None = None,
                     time: float = 0.0) -> RunResult:
    return RunResult(case=case, out_dir=None, time=time, final=final or {},
                     snapshots=snapshots)


def test_acoustic_analysis_recovers_a_known_speed() -> None:
    case = case_file("acoustic_wave")
    speed, k = 1.1, 2 * math.pi
    x = (np.arange(200) + 0.5) / 200
    snapshots = []
    for t in np.arange(0.0, 1.7, 0.02):
        arrays = {"x": x[:, None], "v": 1e-4 * np.cos(k * (x - speed * t))[:, None],
                  "m": np.full(200, 1 / 200), "rho": np.ones(200)}
        snapshots.append((t, arrays))
    figures = acoustic_wave.summarize(synthetic_result(case, snapshots))
    assert figures["wave_speed"] == pytest.approx(speed, rel=1e-9)
    assert figures["wave_speed_error"] == pytest.approx(abs(speed - figures["sound_speed"])
                                                        / figures["sound_speed"])


def test_shear_analysis_recovers_a_known_rate() -> None:
    case = case_file("shear_wave")
    exact = shear_wave.decay_rate_exact(case)
    state = case.setup_spec.make_initial(case)
    snapshots = []
    for t in np.arange(0.0, 2.5, 0.05):
        v = state.v * math.exp(-exact * t)
        snapshots.append((t, {"x": state.x, "v": v, "m": state.m, "rho": state.rho}))
    figures = shear_wave.summarize(synthetic_result(case, snapshots))
    assert figures["decay_rate"] == pytest.approx(exact, rel=1e-9)
    assert figures["decay_rate_error"] < 1e-9


def test_shock_tube_analysis_is_zero_on_the_exact_solution() -> None:
    from throughflow.analysis.riemann import GasState, solve_riemann

    case = case_file("sod")
    t = 0.2
    # The exact solution of the interface at 0.5, sampled on [0, 2) and stored wrapped into
    # the domain [-1, 1) as the solver would; only [0, 1] is analysed.
    unwrapped = np.linspace(0, 2, 4001)[:-1]
    exact = solve_riemann(GasState(1.0, 0.0, 1.0), GasState(0.125, 0.0, 0.1), 1.4).sample(
        unwrapped, t, 0.5)
    x = np.where(unwrapped >= 1, unwrapped - 2, unwrapped)
    final = {"x": x[:, None], "rho": exact["rho"], "v": exact["u"][:, None], "p": exact["p"],
             "e": exact["e"]}
    figures = shock_tube.summarize(synthetic_result(case, [], final=final, time=t))
    assert figures["l1_rho"] < 1e-12 and figures["l1_u"] < 1e-12 and figures["l1_p"] < 1e-12
    assert figures["window"] == [0.0, 1.0] and figures["x0"] == 0.5


# --- every case file runs (short) -------------------------------------------------------------

SHORT = {"sod": ["time.end=0.02", "time.output_interval=0.01", "setup.n_left=80"],
         "acoustic_wave": ["time.end=0.06", "time.output_interval=0.02"],
         "shear_wave": ["time.end=0.1", "time.output_interval=0.05", "setup.n=16"],
         "periodic_box": ["time.end=0.02", "time.output_interval=0.01", "setup.n=8"],
         **{name: ["time.end=0.1", "time.output_interval=0.05"]
            for name in ("uniform_1d", "pulse_prescribed", "pulse_nonreflecting",
                         "nozzle_subsonic", "nozzle_supersonic", "nozzle_shock")},
         **{name: ["time.end=0.1", "time.output_interval=0.05", "setup.average_from=0.05"]
            for name in ("cylinder_re40_prescribed", "cylinder_re40_nonreflecting",
                         "cylinder_re40_shifting", "cylinder_re40_fine_wendland",
                         "cylinder_re100_graded", "cylinder_re100_uniform",
                         "cylinder_re100_graded_w16", "cylinder_re100_graded_w32",
                         "cylinder_re100_graded_shifting")},
         # 86,000 particles at dt = 0.0011: 18 steps
         "cylinder_re40_graded_fine": ["time.end=0.02", "time.output_interval=0.01",
                                       "setup.average_from=0.01"]}


PASSES = ["reorder", "integrate", "neighbor_search", "zone_conditions", "wall_states", "rates",
          "wall_force", "particle_shifting", "life_cycle", "checks_and_time_step"]


@pytest.mark.parametrize("path", CASE_FILES, ids=[p.stem for p in CASE_FILES])
def test_every_case_runs_for_a_short_time(path: Path, tmp_path: Path) -> None:
    case = load_case(path, SHORT[path.stem])
    result = throughflow.run(case, out_dir=tmp_path / path.stem, progress=False)
    assert result.time == pytest.approx(case.time.end)
    assert len(result.diagnostics) == len(output_times(case.time.end,
                                                       case.time.output_interval)) + 1
    for key in ("n_particles", "n_steps", "wall_seconds", "particle_steps_per_second",
                "threads", "version"):
        assert key in result.summary
    assert all(np.isfinite(v) for v in result.summary.values() if isinstance(v, float))
    assert result.plots and all(p.exists() for p in result.plots)
    passes = result.summary["pass_seconds"]
    assert list(passes) == PASSES
    assert passes["rates"] > 0 and passes["neighbor_search"] > 0
    assert all(seconds >= 0 for seconds in passes.values())
    # the passes are parts of the time spent inside the core
    assert sum(passes.values()) <= 1.01 * result.summary["solver_seconds"] + 1e-3
    # throughflow status reads the folder back; the cylinder's figures so far come from the
    # CSV's wall impulses as the summary's from the core's
    status = run_status(tmp_path / path.stem)
    assert status.state == "finished" and status.progress["step"] == result.summary["n_steps"]
    if path.stem.startswith("cylinder"):
        assert status.figures["cd_mean"] == pytest.approx(result.summary["cd_mean"], rel=1e-12)
        assert status.figures["cd_viscous"] == pytest.approx(result.summary["cd_viscous"],
                                                             rel=1e-12)


def test_run_without_a_folder_returns_the_result_only() -> None:
    result = throughflow.run(case_file("periodic_box", *SHORT["periodic_box"]), progress=False)
    assert result.out_dir is None and result.plots == []
    assert result.summary["mass_drift_relative"] < 1e-12
    assert result.final["rho"].shape == (64,)
