"""Checkpoint and restart: a run killed at any moment (SIGKILL) or stopped (SIGINT) and
continued with ``--restart`` ends bitwise where an uninterrupted run ends, across inflow
births and outflow removals; a wrong restart is refused with a message; the particle-count
limit stops a run with an error."""

import filecmp
import json
import random
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from throughflow import _core
from throughflow.case import load_case
from throughflow.io import checkpoint as ckpt
from throughflow.io.paraview import read_pvd
from throughflow.io.run_dir import load_run, resolved_case_file
from throughflow.runner import physics_settings, run
from throughflow.status import run_status

ROOT = Path(__file__).resolve().parents[1]
NOZZLE = ROOT / "cases" / "nozzle_subsonic.toml"
CYLINDER = ROOT / "cases" / "cylinder_re40_nonreflecting.toml"
# The whole subsonic nozzle (40 time units, about 2000 steps with births and removals at both
# zones all along) takes about 2 s; a checkpoint every 2 time units.
# progress_every_steps is a [time] key, which a restart must repeat: the folder's case.json
# carries it, so a restart from the case file without it would be refused.
NOZZLE_SET = ["output.plots=false", "output.snapshot_every=50", "run.checkpoint_interval=2.0",
              "run.threads=2", "time.progress_every_steps=400"]


def cli_run(*args: str, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "throughflow.cli", "run", *args,
                             "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, **kwargs)


def sets(values: list[str]) -> list[str]:
    return [arg for value in values for arg in ("--set", value)]


def final_snapshot(folder: Path) -> dict[str, np.ndarray]:
    return load_run(folder).snapshot(-1).arrays


def assert_same_run(reference: Path, restarted: Path) -> None:
    a, b = final_snapshot(reference), final_snapshot(restarted)
    assert a.keys() == b.keys()
    for name in a:
        assert a[name].dtype == b[name].dtype and np.array_equal(a[name], b[name]), name
    assert filecmp.cmp(reference / "diagnostics.csv", restarted / "diagnostics.csv",
                       shallow=False)
    assert [p.name for p in load_run(reference).snapshots] == \
        [p.name for p in load_run(restarted).snapshots]
    summary_a = json.loads((reference / "summary.json").read_text())
    summary_b = json.loads((restarted / "summary.json").read_text())
    for key in ("rms_error_mach", "rms_error_pressure", "mass_flux_out", "n_steps", "t_end"):
        assert summary_a[key] == summary_b[key], key
    assert summary_b["restarted_from_step"] > 0
    assert not ckpt.checkpoint_dir(restarted).exists()  # a finished run removes them


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("reference")
    process = cli_run(str(NOZZLE), "--out", str(folder), *sets(NOZZLE_SET))
    out, err = process.communicate(timeout=300)
    assert process.returncode == 0, err
    return folder


def wait_for_checkpoint(folder: Path, process: subprocess.Popen) -> None:
    deadline = time.monotonic() + 120
    while ckpt.newest_checkpoint(folder) is None:
        assert process.poll() is None, "the run ended before its first checkpoint"
        assert time.monotonic() < deadline
        time.sleep(0.01)


@pytest.mark.parametrize("seed", [1, 2])
def test_sigkill_at_a_random_moment_then_restart_is_bitwise(reference_run, tmp_path,
                                                           seed) -> None:
    folder = tmp_path / "killed"
    process = cli_run(str(NOZZLE), "--out", str(folder), *sets(NOZZLE_SET))
    wait_for_checkpoint(folder, process)
    going = run_status(folder)
    if process.poll() is None:  # still going after the status was read: it saw it so
        assert going.state == "running" and going.restart_command is None
    time.sleep(random.Random(seed).uniform(0.0, 0.8))
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the run finished before the kill (a machine much faster than this one)")
    assert process.returncode == -signal.SIGKILL
    killed_at = ckpt.read_checkpoint(ckpt.newest_checkpoint(folder))[0]["step_count"]
    # progress.json still says running; status sees that the process is gone and gives
    # the command that continues the run from the folder's own case (overrides included)
    status = run_status(folder)
    assert status.state == "stopped" and "killed outright" in status.detail
    assert status.checkpoint_step == killed_at
    command = shlex.split(status.restart_command)
    assert command == ["throughflow", "run", str(resolved_case_file(folder)), "--restart",
                       str(folder)]
    original = cli_run(str(NOZZLE), "--restart", str(folder))  # without the overrides
    assert original.wait(timeout=60) == 2
    restarted = cli_run(*command[2:])
    out, err = restarted.communicate(timeout=300)
    assert restarted.returncode == 0, err
    assert json.loads(out)["restarted_from_step"] == killed_at
    assert_same_run(reference_run, folder)


def test_sigint_writes_a_checkpoint_and_exits_130(reference_run, tmp_path) -> None:
    folder = tmp_path / "stopped"
    process = cli_run(str(NOZZLE), "--out", str(folder), *sets(NOZZLE_SET))
    wait_for_checkpoint(folder, process)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the run finished before the signal")
    assert process.returncode == 130, err
    assert "stopped by SIGINT" in err and "--restart" in err and "Traceback" not in err
    assert not (folder / "summary.json").exists()
    # the time per pass before the stop travels in the checkpoint
    _, runner_state = ckpt.read_checkpoint(ckpt.newest_checkpoint(folder))
    before = runner_state["pass_seconds"]
    assert before["rates"] > 0
    # the printed command continues the run from the folder's resolved case, without
    # repeating the --set overrides
    printed = shlex.split(err.split("Continue with: ")[1].split(" (the case")[0])
    assert printed[:2] == ["throughflow", "run"]
    status = run_status(folder)
    assert status.state == "stopped" and "SIGINT" in status.detail
    assert shlex.split(status.restart_command) == printed
    restarted = cli_run(*printed[2:],
                        "--threads", "1")  # [run] may change: the core is thread-deterministic
    out, err = restarted.communicate(timeout=300)
    assert restarted.returncode == 0, err
    assert_same_run(reference_run, folder)
    after = json.loads(out)["pass_seconds"]
    assert all(after[name] >= seconds for name, seconds in before.items())


def stopped_run(folder: Path) -> Path:
    """The nozzle run stopped by SIGINT after its first checkpoint."""
    process = cli_run(str(NOZZLE), "--out", str(folder), *sets(NOZZLE_SET))
    wait_for_checkpoint(folder, process)
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the run finished before the signal")
    return folder


def test_restart_of_another_case_is_refused_with_the_key(tmp_path) -> None:
    folder = stopped_run(tmp_path / "run")
    other = cli_run(str(NOZZLE), "--restart", str(folder), *sets(NOZZLE_SET),
                    "--set", "time_step.cfl=0.2")
    out, err = other.communicate(timeout=60)
    assert other.returncode == 2
    assert "time_step.cfl" in err and "Traceback" not in err


def test_a_restart_may_write_snapshots_more_often(reference_run, tmp_path) -> None:
    folder = stopped_run(tmp_path / "denser")
    restarted = cli_run(str(NOZZLE), "--restart", str(folder), *sets(NOZZLE_SET),
                        "--set", "output.snapshot_every=5", "--set", "output.paraview=false")
    out, err = restarted.communicate(timeout=300)
    assert restarted.returncode == 0, err
    # the same run, with more snapshots after the restart
    assert filecmp.cmp(reference_run / "diagnostics.csv", folder / "diagnostics.csv",
                       shallow=False)
    a, b = final_snapshot(reference_run), final_snapshot(folder)
    assert all(np.array_equal(a[name], b[name]) for name in a)
    assert len(load_run(folder).snapshots) > len(load_run(reference_run).snapshots)
    # paraview off after the restart: the series lists the VTUs kept on disk, none removed
    listed = {path.name for _, path in read_pvd(folder / "paraview" / "particles.pvd")}
    assert listed and listed == {path.name for path in (folder / "paraview").glob("*.vtu")}


def test_restart_without_a_checkpoint_says_so(tmp_path) -> None:
    process = cli_run(str(NOZZLE), "--restart", str(tmp_path / "nothing"))
    out, err = process.communicate(timeout=60)
    assert process.returncode == 2
    assert "no checkpoint" in err and "Traceback" not in err


def cylinder_case(*extra: str):
    return load_case(CYLINDER, ["setup.spacing_ratio=0.25", "time.end=3.0",
                                "time.output_interval=0.5", "setup.average_from=2.0",
                                "output.plots=false", "run.threads=2", *extra])


@pytest.mark.parametrize("wall", [("kernel_sum",), ("fluid_referenced",), ("fluid_shepard",),
                                  ("fluid_linear",),
                                  ("fluid_shepard", "physics.wall_proximity=0.3")])
def test_core_state_round_trip_through_a_file_is_bitwise(tmp_path, wall) -> None:
    """Walls (density scales and initial densities, impulse), Giles zones and
    births/removals: state() written to a checkpoint file and read back restores a
    simulation that steps on bitwise."""
    wall_density, *more = wall
    case = cylinder_case(f"physics.wall_density={wall_density}", *more)
    initial = case.setup_spec.make_initial(case)
    settings = physics_settings(case)

    def fresh():
        sim = _core.Simulation(2, settings, initial.particles(), initial.domain, 2,
                               initial.zones)
        sim.set_wall_force_gauge(initial.wall_force_gauge)
        return sim

    whole, split = fresh(), fresh()
    whole.advance(until=2.0)
    split.advance(until=2.0, max_steps=whole.step_count // 2)  # the same step sequence
    ckpt.write_checkpoint(tmp_path, split.state(), {"case": {}}, keep=1)
    core_state, _ = ckpt.read_checkpoint(ckpt.newest_checkpoint(tmp_path))
    born_before = [z["particles_born"] for z in split.diagnostics()["zones"]]
    restored = _core.Simulation.restore(2, settings, core_state, initial.domain, 1,
                                        initial.zones)
    restored.advance(until=2.0)
    a, b = whole.arrays(), restored.arrays()
    for name in a:
        assert np.array_equal(a[name], b[name]), name
    assert whole.diagnostics() == restored.diagnostics()
    zones = restored.diagnostics()["zones"]
    assert zones[0]["particles_born"] > born_before[0]  # births after the restart
    assert zones[1]["particles_removed"] > 0


def test_a_damaged_state_is_refused(tmp_path) -> None:
    case = cylinder_case()
    initial = case.setup_spec.make_initial(case)
    settings = physics_settings(case)
    sim = _core.Simulation(2, settings, initial.particles(), initial.domain, 1, initial.zones)
    state = sim.state()
    state["next_id"] = 0
    with pytest.raises(ValueError, match="next id"):
        _core.Simulation.restore(2, settings, state, initial.domain, 1, initial.zones)
    state = sim.state()
    with pytest.raises(ValueError, match="zones"):
        _core.Simulation.restore(2, settings, state, initial.domain, 1, initial.zones[:1])


def test_a_checkpoint_without_the_walls_initial_densities_restarts_the_plain_sum_only(
        ) -> None:
    """Checkpoints written before the walls' initial densities were kept (2026-12-21) lack
    them: the plain kernel sum, which never reads them, restarts; the fluid-referenced wall
    density is refused with the fix."""
    case = cylinder_case()
    initial = case.setup_spec.make_initial(case)
    settings = physics_settings(case)
    sim = _core.Simulation(2, settings, initial.particles(), initial.domain, 1, initial.zones)
    sim.advance(until=0.1)
    old = {key: value for key, value in sim.state().items()
           if key not in ("wall_density0_id", "wall_density0")}
    assert len(sim.state()["wall_density0"]) == len(old["wall_scale"]) > 0
    _core.Simulation.restore(2, settings, old, initial.domain, 1, initial.zones)
    referenced = {**settings, "wall_density": "fluid_referenced"}
    with pytest.raises(ValueError, match="kernel_sum"):
        _core.Simulation.restore(2, referenced, old, initial.domain, 1, initial.zones)


def test_the_particle_limit_stops_the_run_with_its_key(tmp_path) -> None:
    case = cylinder_case()
    initial = case.setup_spec.make_initial(case)
    count = len(initial.kind)
    with pytest.raises(_core.SimulationError, match="run.max_particles"):
        _core.Simulation(2, physics_settings(case), initial.particles(), initial.domain, 1,
                         initial.zones).set_max_particles(count - 1)
    # Births before removals: the count rises past the start's within the first steps.
    limited = cylinder_case(f"run.max_particles={count}")
    with pytest.raises(_core.SimulationError, match="above run.max_particles") as failure:
        run(limited, tmp_path / "limited", progress=False)
    assert failure.value.result.summary["failed"] is True
    status = run_status(tmp_path / "limited")
    assert status.state == "failed" and "run.max_particles" in status.detail


def test_with_both_intervals_off_nothing_is_recorded(tmp_path) -> None:
    case = load_case(NOZZLE, ["time.end=2.0", "output.plots=false",
                              "run.checkpoint_wall_seconds=inf", "run.checkpoint_interval=inf"])
    result = run(case, tmp_path / "run", progress=False)
    assert not result.failed
    assert not ckpt.checkpoint_dir(tmp_path / "run").exists()


def test_checkpoints_at_a_simulated_interval_keep_the_newest(tmp_path) -> None:
    """A run with a checkpoint every time unit, stopped by a SIGTERM (simulated: the stop
    flag reads set from the 61st poll on), keeps only the newest three checkpoints, the last
    one written at the stop."""
    case = load_case(NOZZLE, ["time.end=40.0", "output.plots=false",
                              "run.checkpoint_interval=1.0", "run.checkpoints_kept=3"])
    from throughflow import runner as runner_module

    class TermAfterSixtyPolls(runner_module.StopRequests):
        polls = 0

        @property
        def signal_name(self):
            TermAfterSixtyPolls.polls += 1
            return "SIGTERM" if TermAfterSixtyPolls.polls > 60 else None

        @signal_name.setter
        def signal_name(self, value):
            pass

    original = runner_module.StopRequests
    runner_module.StopRequests = TermAfterSixtyPolls
    try:
        with pytest.raises(runner_module.RunInterrupted) as stop:
            run(case, tmp_path / "run", progress=False)
    finally:
        runner_module.StopRequests = original
    kept = sorted(ckpt.checkpoint_dir(tmp_path / "run").glob("checkpoint_*.npz"))
    assert len(kept) == 3 and stop.value.checkpoint == kept[-1]
    status = run_status(tmp_path / "run")
    assert status.state == "stopped" and "SIGTERM" in status.detail
    assert status.checkpoint_step == stop.value.step and status.restart_command
    core, runner_state = ckpt.read_checkpoint(kept[-1])
    assert core["step_count"] == stop.value.step and runner_state["next_output"] > 0


def test_a_key_added_since_the_checkpoint_with_its_default_is_no_difference() -> None:
    from throughflow.run_control import RestartError, check_same_case, comparable_case

    case = load_case(ROOT / "cases" / "cylinder_re40_nonreflecting.toml")
    written = comparable_case(case.to_dict())
    del written["setup"]["start_perturbation"]  # as a checkpoint of an older version holds it
    check_same_case(case, written, Path("checkpoint.npz"))
    written["setup"]["mach"] = 0.2
    with pytest.raises(RestartError, match=r"setup\.mach \(0\.2 in the checkpoint, 0\.1 now\)"):
        check_same_case(case, written, Path("checkpoint.npz"))
