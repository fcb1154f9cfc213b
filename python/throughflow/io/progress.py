"""``progress.json``: where a run stands, rewritten as it goes, so that ``throughflow status``
can answer for a run in the background (``nohup``, another terminal) without its log.

The runner writes it as soon as it knows the run folder (``starting``), at most every
``MIN_INTERVAL`` wall seconds while stepping (``running``), and at once when the stepping
ends: ``summarising`` (the set-up's figures and plots), then ``finished`` or ``failed``;
``stopped`` is a run that left by a signal or an exception, with the ``error``. A run killed
outright leaves its last state behind with the identity of a process that is gone, which
``status`` checks: the pid, the host, and on Linux the boot and the process's start time, so
that a pid reused after a reboot or by a later process does not read as the run.

The rate is simulated time per wall second since this process started stepping (a restart
starts the clock again), and the ETA is what is left of ``time.end`` at that rate. The file
is advisory: a failed write (a full disk) is warned about once and the run goes on.
"""

from __future__ import annotations

import json
import os
import socket
import time as wallclock
import warnings
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from throughflow.io import run_dir
from throughflow.io.atomic import atomic_path

MIN_INTERVAL = 2.0  # wall seconds between two writes while the run steps
BOOT_ID = Path("/proc/sys/kernel/random/boot_id")


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def boot_id() -> str | None:
    try:
        return BOOT_ID.read_text().strip()
    except OSError:
        return None


def _process_stat(pid: int) -> tuple[str, int] | None:
    """The process's state letter and start time (clock ticks since boot) from Linux's
    /proc; None where there is none."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    # the command name (field 2) may hold spaces; fields 3 onwards follow its last ")"
    fields = stat[stat.rindex(")") + 2:].split()
    return fields[0], int(fields[19])


def process_start_ticks(pid: int) -> int | None:
    stat = _process_stat(pid)
    return stat[1] if stat is not None else None


class ProgressFile:
    """The ``progress.json`` of one run process."""

    def __init__(self, folder: str | Path, case_name: str, t_end: float,
                 earlier_wall_seconds: float = 0.0, clock_start: float | None = None):
        """``clock_start`` is the ``time.perf_counter()`` at which this process's part of
        the run began (the set-up counted in its wall time)."""
        self.path = Path(folder) / run_dir.PROGRESS_FILE
        self.case_name = case_name
        self.t_end = t_end
        self.earlier_wall_seconds = earlier_wall_seconds
        self.started = _now()
        self._clock0 = wallclock.perf_counter() if clock_start is None else clock_start
        self._rate_from: tuple[float, float] | None = None  # (wall, simulated) when stepping began
        self._last_write = -float("inf")
        self._last_state: str | None = None
        self._warned = False
        self._identity = {"pid": os.getpid(), "host": socket.gethostname(),
                          "boot_id": boot_id(), "start_ticks": process_start_ticks(os.getpid())}

    def update(self, time: float, step: int, n_particles: int, dt: float,
               state: str = "running", error: str | None = None) -> None:
        """Record the run's time, step and size: at once on a change of state, and while
        ``running`` at most every ``MIN_INTERVAL`` wall seconds."""
        now = wallclock.perf_counter()
        if state == "running" and self._rate_from is None:
            self._rate_from = (now, time)
        if (state == self._last_state == "running"
                and now - self._last_write < MIN_INTERVAL):
            return
        self._last_write, self._last_state = now, state
        rate = 0.0
        if self._rate_from is not None and now > self._rate_from[0]:
            rate = (time - self._rate_from[1]) / (now - self._rate_from[0])
        left = max(self.t_end - time, 0.0)
        data: dict[str, Any] = {
            "case": self.case_name, "state": state, **self._identity,
            "started": self.started, "updated": _now(), "t": time, "t_end": self.t_end,
            "step": step, "n_particles": n_particles, "dt": dt,
            "wall_seconds": self.earlier_wall_seconds + now - self._clock0,
            "time_per_wall_second": rate,
            "eta_seconds": left / rate if rate > 0 and state == "running" else None,
            **({"error": error} if error else {}),
        }
        try:
            with atomic_path(self.path) as temporary:
                temporary.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        except OSError as problem:
            if not self._warned:
                warnings.warn(f"cannot write {self.path} ({problem}); the run goes on, but "
                              "throughflow status will not see its progress", stacklevel=2)
                self._warned = True


def read_progress(folder: str | Path) -> dict[str, Any]:
    """The run's ``progress.json``: {} if it has none (a run of an older version), or
    ``{"unreadable": reason}`` if it cannot be read (cut short by a power loss)."""
    path = Path(folder) / run_dir.PROGRESS_FILE
    if not path.exists():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as problem:
        return {"unreadable": f"{path.name}: {problem}"}
    if not isinstance(data, dict) or "state" not in data:
        return {"unreadable": f"{path.name} holds no state"}
    return data


def process_alive(progress: dict[str, Any]) -> bool | None:
    """Whether the process that wrote ``progress`` still runs: None when it ran on another
    host (this one cannot tell)."""
    if progress.get("host") != socket.gethostname():
        return None
    if progress.get("boot_id") and progress["boot_id"] != boot_id():
        return False  # the machine has rebooted since
    pid = int(progress["pid"])
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        pass
    stat = _process_stat(pid)
    if stat is None:  # no /proc: the pid's existence is all there is to go on
        return True
    state, ticks = stat
    if state == "Z":  # exited, not yet reaped by its parent
        return False
    # a later process given the same pid started at another time
    return progress.get("start_ticks") in (None, ticks)
