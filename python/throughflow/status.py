"""``throughflow status RUN``: where a run stands, from its folder alone.

For a run going on in the background (``nohup``, another terminal, a restart) or one that
stopped: its state, simulated time, step and size, its wall time and the time left at its
present rate (``progress.json``), its newest checkpoint and the command that continues it,
and the set-up's main figures over what has been written so far (for the cylinder: Cd and
its parts, Cl, St; ``Setup.figures_so_far``).

The state is ``progress.json``'s, checked against the process that wrote it: a live state
(``starting``, ``running``, ``summarising``) whose process is gone reads as the summary's
state if the run got as far as writing one, else ``stopped``: killed outright (SIGKILL, out
of memory, a reboot). A folder without ``progress.json`` (an older version's run) reads
``finished`` or ``failed`` from its summary, else ``unknown``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from throughflow.case import CaseError, case_from_dict
from throughflow.io import run_dir
from throughflow.io.checkpoint import newest_checkpoint
from throughflow.io.progress import process_alive, read_progress
from throughflow.io.run_dir import load_run, resolved_case_file, restart_command
from throughflow.run_warnings import read_warnings_file

# The clumped-pair distance of diagnostics.csv's close_fluid_pairs (the core's
# CLOSE_PAIR_IN_H, crates/core/src/simulation/distribution.rs).
CLOSE_PAIR_IN_H = 0.05

# What figures_so_far says about its window rather than the flow.
WINDOW_KEYS = ("from", "to", "outputs", "estimate")
LIVE_STATES = ("starting", "running", "summarising")


class StatusError(ValueError):
    """The folder holds no run: the message says what was looked for."""


@dataclass
class RunStatus:
    path: Path
    case_name: str
    state: str  # starting, running, summarising, stopped, finished, failed, or unknown
    detail: str  # why the state reads so (the process, the error)
    progress: dict[str, Any]
    last_row: dict[str, float]  # diagnostics.csv's last row (t, step, n_particles, ...)
    checkpoint_step: int | None
    restart_command: str | None
    figures: dict[str, Any] = field(default_factory=dict)
    figures_error: str | None = None  # why there are no figures (a case that no longer loads)
    warnings: list[dict[str, str]] = field(default_factory=list)  # warnings.csv's rows

    def to_json(self) -> dict[str, Any]:
        """Plain values, non-finite numbers as None (strict JSON has no NaN)."""
        return _finite(dataclasses.asdict(self))


def _finite(value: Any) -> Any:
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def _summary_state(summary: dict[str, Any]) -> tuple[str, str]:
    if summary.get("failed"):
        return "failed", str(summary.get("error", "see summary.json"))
    return "finished", ""


def run_state(progress: dict[str, Any], summary: dict[str, Any]) -> tuple[str, str]:
    """(state, detail) from ``progress.json`` (as ``read_progress`` gives it) and
    ``summary.json`` ({} where absent)."""
    if "unreadable" in progress:
        if summary:
            return _summary_state(summary)
        return "unknown", progress["unreadable"]
    if not progress:
        if summary:
            return _summary_state(summary)
        return "unknown", (f"no {run_dir.PROGRESS_FILE}: a run of an older version, or one "
                           "that has not started")
    state = progress["state"]
    if state == "stopped":
        return state, str(progress.get("error", ""))
    if state not in LIVE_STATES:
        return _summary_state(summary) if summary else (state, "")
    alive = process_alive(progress)
    if alive is None:
        return state, f"on host {progress.get('host')}, which this one cannot check"
    if alive:
        return state, f"pid {progress['pid']}"
    if summary:  # it got as far as its summary, then died before saying it had
        return _summary_state(summary)
    return "stopped", (f"its process (pid {progress['pid']}) ended without recording an end "
                       "state: killed outright (SIGKILL, out of memory, a reboot); see its log")


def _checkpoint_step(folder: Path) -> int | None:
    path = newest_checkpoint(folder)
    return int(path.stem.split("_")[-1]) if path is not None else None


def _restart_command(folder: Path, state: str, detail: str, step: int | None) -> str | None:
    may_have_stopped = state == "unknown" or detail.startswith("on host")
    if step is None or not (state == "stopped" or may_have_stopped):
        return None
    return restart_command(folder)


def run_status(folder: str | Path, start: float | None = None) -> RunStatus:
    """Where the run in ``folder`` stands; ``start`` is where the set-up's figures so far
    begin (None: the set-up's own averaging window)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise StatusError(f"no run folder at {folder}: give the --out folder of a run")
    run = load_run(folder)
    if not run.case:
        raise StatusError(f"{folder} holds no {run_dir.CASE_JSON_FILE} or "
                          f"{run_dir.CASE_TOML_FILE}: it is not a run folder (or the run "
                          "had not started writing)")
    progress = read_progress(folder)
    state, detail = run_state(progress, run.summary)
    last_row = ({name: float(values[-1]) for name, values in run.diagnostics.items()}
                if run.diagnostics and len(run.diagnostics.get("t", ())) else {})
    step = _checkpoint_step(folder)
    status = RunStatus(path=folder, case_name=str(run.case.get("case", {}).get("name", "?")),
                       state=state, detail=detail, progress=progress, last_row=last_row,
                       checkpoint_step=step,
                       restart_command=_restart_command(folder, state, detail, step),
                       warnings=read_warnings_file(folder))
    try:
        case = case_from_dict(run.case, source=str(resolved_case_file(folder)))
        status.figures = case.setup_spec.figures_so_far(case, run.diagnostics, start)
    except (CaseError, ValueError, KeyError) as error:
        # a case written by another version, or outputs the estimate cannot use
        status.figures_error = f"{type(error).__name__}: {error}"
    return status


def duration(seconds: float) -> str:
    """'1 h 47 min', '3 min 12 s', '45 s'."""
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours} h {minutes} min"
    if minutes:
        return f"{minutes} min {secs} s"
    return f"{secs} s"


def _age_seconds(iso: str) -> float:
    return max((datetime.now(UTC) - datetime.fromisoformat(iso)).total_seconds(), 0.0)


def _figure_text(figures: dict[str, Any]) -> str:
    values = ", ".join(f"{key} {value:.4g}" if isinstance(value, float) else f"{key} {value}"
                       for key, value in figures.items()
                       if key not in WINDOW_KEYS and value is not None)
    return values or "none yet"


def _progress_lines(status: RunStatus) -> list[str]:
    progress = status.progress
    if progress.get("state") == "starting" and status.state == "starting":
        return [f"time       setting up (the particles{', the restore' if progress['t'] else ''})"]
    t, end = progress["t"], progress["t_end"]
    share = f" ({100 * t / end:.1f}%)" if end > 0 else ""
    lines = [f"time       t = {t:.6g} of {end:.6g}{share}, step {progress['step']}, "
             f"{progress['n_particles']:,} particles, dt {progress['dt']:.3g}"]
    age = _age_seconds(progress["updated"])
    wall = f"wall       {duration(progress['wall_seconds'])}, updated {duration(age)} ago"
    if progress.get("eta_seconds") is not None and status.state == "running":
        left = max(progress["eta_seconds"] - age, 0.0)
        wall += (f"; {progress['time_per_wall_second']:.3g} t per wall second, about "
                 f"{duration(left)} to go")
    return [*lines, wall]


def status_lines(status: RunStatus) -> list[str]:
    """What ``throughflow status`` prints."""
    lines = [f"run        {status.path}: {status.case_name}",
             f"state      {status.state}" + (f" ({status.detail})" if status.detail else "")]
    if status.progress and "unreadable" not in status.progress:
        lines += _progress_lines(status)
    elif status.last_row:
        lines.append(f"time       t = {status.last_row['t']:.6g} at the last output, step "
                     f"{int(status.last_row.get('step', 0))}")
    closest = status.last_row.get("closest_fluid_pair_h")
    if closest is not None and math.isfinite(closest):
        lines.append(f"spread     closest fluid pair {closest:.3g} h, "
                     f"{int(status.last_row['close_fluid_pairs'])} pair(s) under "
                     f"{CLOSE_PAIR_IN_H:g} h at the last output")
    if status.warnings:
        first = status.warnings[0]
        state = f", state in {first['state_file']}" if first.get("state_file") else ""
        lines.append(f"warnings   {len(status.warnings)} time-step collapse(s), the first at "
                     f"step {first['step']}, t = {float(first['time']):.6g}{state} "
                     f"({run_dir.WARNINGS_FILE})")
    if status.checkpoint_step is not None:
        lines.append(f"checkpoint step {status.checkpoint_step}")
    if status.restart_command:
        when = "" if status.state == "stopped" else " (if it has stopped)"
        lines.append(f"continue   {status.restart_command}{when}")
    elif status.state == "stopped":
        lines.append(f"continue   no checkpoint to continue from: run the case again from "
                     f"{resolved_case_file(status.path)} with --out")
    figures = status.figures
    if status.figures_error:
        lines.append(f"figures    unavailable ({status.figures_error})")
    elif figures.get("outputs", 0) == 0 and "from" in figures:
        lines.append(f"figures    none yet: no output at t >= {figures['from']:g}")
    elif figures:
        lines.append(f"figures    t = {figures['from']:g}-{figures['to']:g} "
                     f"({figures['outputs']} outputs; {figures['estimate']}): "
                     f"{_figure_text(figures)}")
    if status.state == "finished":
        lines.append(f"summary    {status.path / run_dir.SUMMARY_FILE}")
    return lines
