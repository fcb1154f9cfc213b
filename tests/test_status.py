"""``throughflow status``: the figures so far of a cylinder run from its diagnostics, the
state of a finished run and of a folder that holds none (the running and killed states, and
the restart command it prints, are tested with the checkpoints in test_checkpoint.py)."""

import json
import math
import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from throughflow.case import load_case
from throughflow.io.progress import boot_id, process_start_ticks, read_progress
from throughflow.runner import run
from throughflow.setups.cylinder_measures import figures_so_far
from throughflow.status import run_state, run_status, status_lines

ROOT = Path(__file__).resolve().parents[1]
CYLINDER = ROOT / "cases" / "cylinder_re100_graded.toml"


def synthetic_diagnostics(t: np.ndarray, drag: float, lift_amplitude: float,
                          frequency: float, scale: float = 0.5,
                          impulse: bool = True) -> dict[str, np.ndarray]:
    """Wall forces with a known Cd, Cl amplitude and shedding frequency (``scale`` is
    0.5 rho U^2 D), split over the four parts as a run writes them: the force at each
    output and (``impulse``) its exact time integral since t = 0."""
    omega = 2 * math.pi * frequency
    force = {"x": drag * scale * np.ones_like(t),
             "y": lift_amplitude * scale * np.sin(omega * t)}
    integral = {"x": drag * scale * t,
                "y": lift_amplitude * scale * (1 - np.cos(omega * t)) / omega}
    columns = {"t": t}
    shares = {"pressure": 0.7, "repulsion": 0.05, "viscous": 0.25, "artificial": 0.0}
    for part, share in shares.items():
        for axis in "xy":
            columns[f"wall_force_{part}_{axis}"] = share * force[axis]
            if impulse:
                columns[f"wall_impulse_{part}_{axis}"] = share * integral[axis]
    return columns


def test_figures_so_far_recover_a_known_drag_lift_and_strouhal() -> None:
    case = load_case(CYLINDER)  # D = U = rho = 1, average_from = 30
    t = np.arange(0.0, 80.0, 0.25)
    figures = figures_so_far(case, synthetic_diagnostics(t, 1.5, 0.3, 0.17), None)
    assert figures["from"] == 30.0 and figures["to"] == pytest.approx(79.75)
    assert figures["cd_mean"] == pytest.approx(1.5, rel=1e-12)
    assert figures["cd_viscous"] == pytest.approx(0.25 * 1.5, rel=1e-12)
    assert figures["strouhal"] == pytest.approx(0.17, rel=0.005)
    assert figures["cl_amplitude"] == pytest.approx(0.3, rel=0.02)
    assert abs(figures["cl_mean"]) < 0.01
    # a window that has not been reached yet says so rather than averaging nothing
    assert "every step" in figures["estimate"]
    early = figures_so_far(case, synthetic_diagnostics(t[:40], 1.5, 0.3, 0.17), None)
    assert early == {"from": 30.0, "outputs": 0}
    # an older run's CSV has the force at the outputs only
    older = figures_so_far(case, synthetic_diagnostics(t, 1.5, 0.3, 0.17, impulse=False), None)
    assert "older" in older["estimate"] and "strouhal_crossings" not in older
    assert older["cd_mean"] == pytest.approx(1.5, rel=1e-12)
    assert older["strouhal"] == pytest.approx(0.17, rel=0.005)


def test_figures_so_far_scale_by_the_inlet_state_and_d_over_u() -> None:
    # D = 2, U = 0.5, rho = 1.2: forces per 0.5 rho U^2 D = 0.3, time in D/U = 4
    case = load_case(CYLINDER, ["setup.diameter=2.0", "setup.velocity=0.5",
                                "setup.density=1.2"])
    t = np.arange(0.0, 320.0, 1.0)
    diagnostics = synthetic_diagnostics(t, 1.4, 0.3, 0.17 / 4.0, scale=0.3)
    figures = figures_so_far(case, diagnostics, 20.0)
    assert figures["from"] == 20.0 and figures["to"] == pytest.approx(319.0 / 4.0)
    assert figures["outputs"] == int(np.count_nonzero(t / 4.0 >= 20.0))
    assert figures["cd_mean"] == pytest.approx(1.4, rel=1e-12)
    assert figures["strouhal"] == pytest.approx(0.17, rel=0.005)
    assert figures["cl_amplitude"] == pytest.approx(0.3, rel=0.02)


def gone_pid() -> int:
    """The pid of a process that has exited and been reaped."""
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def live(state: str, **fields) -> dict:
    """A progress.json of this process (alive, this host) in ``state``."""
    progress = {"state": state, "pid": os.getpid(), "host": socket.gethostname(),
                "boot_id": boot_id(), "start_ticks": process_start_ticks(os.getpid())}
    return {**progress, **fields}


def test_the_state_reads_the_process_that_wrote_it() -> None:
    assert run_state(live("running"), {})[0] == "running"
    # the process is gone: killed outright, unless it had written its summary
    dead = live("running", pid=gone_pid())
    assert dead["pid"] != os.getpid()
    state, detail = run_state(dead, {})
    assert state == "stopped" and "killed outright" in detail
    assert run_state(live("summarising", pid=gone_pid()), {"failed": False})[0] == "finished"
    # a later process that was given the run's pid started at another time
    if process_start_ticks(os.getpid()) is not None:
        reused = live("running", start_ticks=process_start_ticks(os.getpid()) - 1)
        assert run_state(reused, {})[0] == "stopped"
        assert run_state(live("running", boot_id="another boot"), {})[0] == "stopped"
    # another host cannot be checked from here
    state, detail = run_state(live("running", host="elsewhere"), {})
    assert state == "running" and "cannot check" in detail
    # a stop by a signal keeps its reason; a finished run's summary decides
    assert run_state(live("stopped", error="RunInterrupted: SIGTERM at t = 3"), {}) == \
        ("stopped", "RunInterrupted: SIGTERM at t = 3")
    assert run_state({}, {"failed": True, "error": "NaN"}) == ("failed", "NaN")
    assert run_state({}, {})[0] == "unknown"
    assert run_state({"unreadable": "progress.json: Expecting value"}, {})[0] == "unknown"


def test_a_running_state_without_a_checkpoint_offers_no_command(tmp_path) -> None:
    case = load_case(ROOT / "cases" / "sod.toml", ["output.plots=false"])
    run(case, tmp_path / "sod", progress=False)
    (tmp_path / "sod" / "summary.json").unlink()
    (tmp_path / "sod" / "progress.json").write_text(json.dumps(
        {**live("running", pid=gone_pid()), "t": 0.1, "t_end": 0.2, "step": 9,
         "n_particles": 100, "dt": 1e-3, "wall_seconds": 3.0,
         "updated": "2026-01-01T00:00:00+00:00", "time_per_wall_second": 0.03,
         "eta_seconds": 3.0}))
    status = run_status(tmp_path / "sod")
    assert status.state == "stopped" and status.restart_command is None
    assert any("run the case again" in line for line in status_lines(status))
    (tmp_path / "sod" / "progress.json").write_text("{")  # cut short
    assert run_status(tmp_path / "sod").state == "unknown"


def test_a_finished_run_reads_finished_with_its_progress(tmp_path) -> None:
    case = load_case(ROOT / "cases" / "sod.toml", ["output.plots=false"])
    result = run(case, tmp_path / "sod", progress=False)
    status = run_status(tmp_path / "sod")
    assert status.state == "finished" and status.restart_command is None
    progress = read_progress(tmp_path / "sod")
    assert progress["state"] == "finished"
    assert progress["t"] == result.time and progress["step"] == result.summary["n_steps"]
    assert any(line.startswith("summary") for line in status_lines(status))


def test_status_of_a_folder_without_a_run_exits_2_with_what_it_looked_for(tmp_path) -> None:
    for folder in (tmp_path / "absent", tmp_path):
        done = subprocess.run([sys.executable, "-m", "throughflow.cli", "status", str(folder)],
                              capture_output=True, text=True, timeout=60)
        assert done.returncode == 2
        assert "run folder" in done.stderr and "Traceback" not in done.stderr


def test_status_json_is_machine_readable(tmp_path) -> None:
    case = load_case(ROOT / "cases" / "sod.toml", ["output.plots=false"])
    run(case, tmp_path / "sod", progress=False)
    done = subprocess.run([sys.executable, "-m", "throughflow.cli", "status",
                           str(tmp_path / "sod"), "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["state"] == "finished"


def test_the_clumped_pair_distance_is_the_cores():
    from throughflow import _core
    from throughflow.status import CLOSE_PAIR_IN_H

    assert _core.CLOSE_PAIR_IN_H == CLOSE_PAIR_IN_H
