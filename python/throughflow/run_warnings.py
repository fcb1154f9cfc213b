"""The core's early warnings during a run: the stable time step collapsing several-fold
within ``WINDOW_STEPS`` steps (``crates/core/src/simulation/time_step_watch.rs``), a sign
that a blow-up is growing before the state checks stop the run.

Each warning is said on the terminal, listed in ``DIR/warnings.csv``, and for the first
``MAX_WARNING_STATES`` the whole state at that step is kept as
``DIR/warning_step<N>.vtu``: when the run fails later, that state shows where the blow-up
began, while ``failed_state.vtu`` shows only its wreck. The summary lists the warnings.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from throughflow.io.atomic import atomic_path
from throughflow.io.run_dir import WARNINGS_FILE

# The states kept: a run whose step keeps collapsing would otherwise fill the disk.
MAX_WARNING_STATES = 3


STATE_PREFIX = "warning_step"


def warning_state_file(step: int) -> str:
    return f"{STATE_PREFIX}{step:09d}.vtu"


class RunWarnings:
    """The warnings of one run: taken from the core after each ``advance``, kept in order.

    ``earlier`` are the warnings a restarted run's checkpoint carried; those raised after
    that checkpoint, before the run stopped, are forgotten with the steps they came from.
    """

    def __init__(self, out_dir: Path | None, earlier: list[dict[str, Any]] | None = None):
        self.out_dir = out_dir
        self.entries: list[dict[str, Any]] = list(earlier or [])
        if out_dir is not None:
            self._match_files()

    def _match_files(self) -> None:
        """Make the folder's warning files those of ``entries``: a restart drops what came
        after its checkpoint, and a new run in an old folder what the old run left."""
        assert self.out_dir is not None
        kept = {entry["state_file"] for entry in self.entries if entry["state_file"]}
        for path in self.out_dir.glob(f"{STATE_PREFIX}*.vtu"):
            if path.name not in kept:
                path.unlink()
        if self.entries:
            self.write_csv()
        else:
            (self.out_dir / WARNINGS_FILE).unlink(missing_ok=True)

    def take(self, sim: Any) -> None:
        """Record the warnings the core raised since the last call."""
        for warning in sim.take_warnings():
            entry = {key: warning[key] for key in
                     ("step", "time", "dt", "largest_recent_dt", "limiter", "message")}
            entry["particles"] = [dict(p) for p in warning["particles"]]
            entry["state_file"] = None
            if self.out_dir is not None and self.states_kept() < MAX_WARNING_STATES:
                from throughflow.io.paraview import write_vtu

                name = warning_state_file(warning["step"])
                write_vtu(self.out_dir / name, sim.arrays())
                entry["state_file"] = name
            self.entries.append(entry)
            where = f" (state in {self.out_dir / entry['state_file']})" \
                if entry["state_file"] else ""
            tqdm.write(f"warning: {entry['message']}{where}", file=sys.stderr)
            if self.out_dir is not None:
                self.write_csv()

    def states_kept(self) -> int:
        return sum(1 for entry in self.entries if entry["state_file"])

    def write_csv(self) -> None:
        """``warnings.csv``, whole (a restart rewrites it from what its checkpoint held)."""
        assert self.out_dir is not None
        with atomic_path(self.out_dir / WARNINGS_FILE) as temporary:
            with temporary.open("w", newline="", encoding="utf-8") as file:
                writer = csv.writer(file)
                writer.writerow(["step", "time", "dt", "largest_recent_dt", "limiter",
                                 "setter_id", "setter_position", "outlier_id",
                                 "outlier_position", "outlier_density_over_median",
                                 "state_file"])
                for entry in self.entries:
                    writer.writerow([entry["step"], repr(entry["time"]), repr(entry["dt"]),
                                     repr(entry["largest_recent_dt"]), entry["limiter"],
                                     *_particle_columns(entry, "stable time step", False),
                                     *_particle_columns(entry, "density", True),
                                     entry["state_file"] or ""])

def read_warnings_file(folder: Path) -> list[dict[str, str]]:
    """The rows of a run folder's ``warnings.csv`` ([] where there is none)."""
    path = Path(folder) / WARNINGS_FILE
    if not path.is_file():
        return []
    with path.open(newline="", encoding="utf-8") as file:
        return list(csv.DictReader(file))


def first_state_note(entries: list[dict[str, Any]], out_dir: Path | None) -> str | None:
    """Where the first kept warning state is, for a failure message (None if none)."""
    for entry in entries:
        if entry["state_file"] and out_dir is not None:
            return (f"the time step collapsed first at step {entry['step']}, "
                    f"t = {entry['time']:.6g}, before the failure: that state is in "
                    f"{Path(out_dir) / entry['state_file']}")
    return None


def _particle_columns(entry: dict[str, Any], quantity_start: str,
                      with_value: bool) -> list[str]:
    """id and position (and value) of the warning's particle whose quantity starts so."""
    for p in entry["particles"]:
        if p["quantity"].startswith(quantity_start):
            columns = [str(p["id"]), " ".join(repr(v) for v in p["position"])]
            return columns + [repr(p["value"])] if with_value else columns
    return ["", "", ""] if with_value else ["", ""]
