"""The layout of a run folder, and ``load_run`` to read one back.

::

    DIR/case.json (or case.toml)    the resolved case
    DIR/summary.json                the case's figures + run statistics
    DIR/progress.json               where the run stands (``throughflow status DIR``)
    DIR/diagnostics.csv             global sums per output time
    DIR/snapshots/snap_NNNNN.h5     particle arrays per snapshot
    DIR/paraview/snap_NNNNN.vtu     the same for ParaView, listed in DIR/paraview/particles.pvd
    DIR/plots/*.png                 the case's plots
    DIR/warnings.csv                the time-step collapse warnings, if any
                                    (DIR/warning_stepN.vtu: the state at the first three)
    DIR/failed_particles.csv        a failed run's named particles (DIR/failed_state.vtu:
                                    its failing state)
"""

import json
import shlex
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from throughflow.io.series import read_series
from throughflow.io.snapshots import Snapshot, list_snapshots, load_snapshot

SUMMARY_FILE = "summary.json"
SERIES_FILE = "diagnostics.csv"
PROGRESS_FILE = "progress.json"
CASE_JSON_FILE = "case.json"
CASE_TOML_FILE = "case.toml"
SNAPSHOT_DIR = "snapshots"
PARAVIEW_DIR = "paraview"
PVD_FILE = "particles.pvd"
PLOT_DIR = "plots"
WARNINGS_FILE = "warnings.csv"


@dataclass(frozen=True)
class RunDir:
    """What a finished (or killed) run left in its folder."""

    path: Path
    case: dict[str, Any]  # the resolved case tables ({} if absent)
    summary: dict[str, Any]  # {} if the run did not finish
    diagnostics: dict[str, np.ndarray]  # column -> values per output time
    snapshots: list[Path]

    def snapshot(self, index: int) -> Snapshot:
        """Load one snapshot; ``-1`` is the last."""
        return load_snapshot(self.snapshots[index])


def _read_case(path: Path) -> dict[str, Any]:
    if (path / CASE_TOML_FILE).exists():
        return tomllib.loads((path / CASE_TOML_FILE).read_text(encoding="utf-8"))
    if (path / CASE_JSON_FILE).exists():
        return json.loads((path / CASE_JSON_FILE).read_text(encoding="utf-8"))
    return {}


def load_run(path: str | Path) -> RunDir:
    path = Path(path)
    if not path.is_dir():
        raise FileNotFoundError(f"no run folder at {path}")
    summary_path = path / SUMMARY_FILE
    series_path = path / SERIES_FILE
    return RunDir(
        path=path,
        case=_read_case(path),
        summary=json.loads(summary_path.read_text(encoding="utf-8"))
        if summary_path.exists() else {},
        diagnostics=read_series(series_path) if series_path.exists() else {},
        snapshots=list_snapshots(path / SNAPSHOT_DIR),
    )


def resolved_case_file(path: str | Path) -> Path:
    """The run folder's resolved case (case.toml, else case.json; overrides included):
    ``throughflow run <it> --restart DIR`` continues the run without repeating them."""
    toml = Path(path) / CASE_TOML_FILE
    return toml if toml.exists() else Path(path) / CASE_JSON_FILE


def restart_command(path: str | Path) -> str:
    """The shell command that continues the run in ``path`` from its newest checkpoint."""
    return shlex.join(["throughflow", "run", str(resolved_case_file(path)), "--restart",
                       str(path)])
