"""The summary of a stopped run (``throughflow summarize``): from the records a stopped run
keeps for its restart, the set-up's figures are those of a run that ended where it stopped."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from throughflow import runner as runner_module
from throughflow.case import load_case
from throughflow.runner import run
from throughflow.stopped import STOPPED_SUMMARY_FILE, NotStopped, summarize_stopped

ROOT = Path(__file__).resolve().parents[1]
CYLINDER = ROOT / "cases" / "cylinder_re40_nonreflecting.toml"
# What only a finished run knows, or what depends on the machine.
RUN_STATISTICS = {"wall_seconds", "solver_seconds", "particle_steps_per_second",
                  "pass_seconds", "threads", "version", "core_version", "stopped",
                  "restarted_from_step"}


def cylinder(end: float):
    return load_case(CYLINDER, ["setup.spacing_ratio=0.25", f"time.end={end}",
                                "time.output_interval=0.5", "setup.average_from=1.0",
                                "setup.steady_span=1.0", "time.progress_every_steps=10",
                                "output.plots=false", "run.threads=1",
                                "run.checkpoint_interval=inf"])


class StopAfter(runner_module.StopRequests):
    """A SIGTERM that reads as set from poll ``limit`` on (the run polls after each chunk
    of time.progress_every_steps steps); counts the polls."""

    limit = math.inf
    polls = 0

    @property
    def signal_name(self):
        StopAfter.polls += 1
        return "SIGTERM" if StopAfter.polls >= StopAfter.limit else None

    @signal_name.setter
    def signal_name(self, value):
        pass


def run_stopped_at(limit: float, case, folder: Path):
    StopAfter.limit, StopAfter.polls = limit, 0
    original = runner_module.StopRequests
    runner_module.StopRequests = StopAfter
    try:
        return run(case, folder, progress=False)
    finally:
        runner_module.StopRequests = original


def test_a_stopped_runs_summary_is_that_of_a_run_that_ended_there(tmp_path) -> None:
    case = cylinder(3.0)
    run_stopped_at(math.inf, case, tmp_path / "count")  # a whole run: count its polls
    total = StopAfter.polls
    with pytest.raises(runner_module.RunInterrupted):
        run_stopped_at(int(0.75 * total), case, tmp_path / "stopped")
    stopped = summarize_stopped(tmp_path / "stopped")
    assert stopped["stopped"] is True and 1.0 < stopped["t_end"] < 3.0
    ended = run(cylinder(stopped["t_end"]), tmp_path / "ended", progress=False).summary
    keys = (set(ended) & set(stopped)) - RUN_STATISTICS
    assert {"cd_mean", "cp_theta", "recirculation_length", "n_steps"} <= keys
    for key in sorted(keys):
        assert stopped[key] == ended[key], key

    # the window is chosen afterwards: a later start, an earlier end
    until = stopped["t_end"] - 0.5
    other = summarize_stopped(tmp_path / "stopped", average_from=0.5, until=until)
    assert other["t_end"] == until and other["average_from"] == 0.5
    assert other["cd_mean"] != stopped["cd_mean"]


def test_summarize_on_the_command_line_writes_beside_the_summary(tmp_path) -> None:
    with pytest.raises(runner_module.RunInterrupted):
        run_stopped_at(40, cylinder(4.0), tmp_path / "stopped")
    command = [sys.executable, "-m", "throughflow.cli", "summarize", str(tmp_path / "stopped"),
               "--average-from", "0.5", "--write"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    written = json.loads((tmp_path / "stopped" / STOPPED_SUMMARY_FILE).read_text())
    assert printed == written and printed["average_from"] == 0.5
    assert not (tmp_path / "stopped" / "summary.json").exists()  # the run did not finish

    # a window that starts after the last output, or ends before the first, is refused
    # with the fix
    for window, fix in ((["--average-from", "100"], "--average-from"),
                        (["--until", "-1"], "--until")):
        refused = subprocess.run(command[:-3] + window, capture_output=True, text=True,
                                 timeout=300)
        assert refused.returncode == 2 and fix in refused.stderr, refused.stderr
        assert "Traceback" not in refused.stderr


def test_a_finished_or_failed_run_has_nothing_to_summarize(tmp_path) -> None:
    run(cylinder(1.0), tmp_path / "finished", progress=False)
    with pytest.raises(NotStopped, match="finished: its summary.json is its summary"):
        summarize_stopped(tmp_path / "finished")
    # a failed run keeps its records for a look at them, and has its summary
    failed = tmp_path / "failed"
    failed.mkdir()
    (failed / "summary.json").write_text(json.dumps({"failed": True, "failure_time": 1.5,
                                                     "error": "a particle left the box"}))
    with pytest.raises(NotStopped, match="failed at t = 1.5"):
        summarize_stopped(failed)
