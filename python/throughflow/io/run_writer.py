"""Writes a run folder as the run goes (layout in :mod:`throughflow.io.run_dir`)."""

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from throughflow.io import run_dir
from throughflow.io.atomic import atomic_path
from throughflow.io.paraview import PvdSeries, write_vtu
from throughflow.io.series import SeriesWriter
from throughflow.io.snapshots import snapshot_path, write_snapshot

try:  # a TOML writer is optional; without one the resolved case is written as JSON
    import tomli_w
except ImportError:  # pragma: no cover - depends on the environment
    tomli_w = None


def _plain(value: Any) -> Any:
    """numpy scalars/arrays -> Python numbers/lists, so json can write them."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot write {type(value).__name__} to JSON")


def _finite_or_null(value: Any) -> Any:
    """``value`` with every inf or nan, at any depth (a cp table's row, an array), as None.

    json writes them as Infinity/NaN, which strict readers (JavaScript, jq) reject."""
    if isinstance(value, dict):
        return {key: _finite_or_null(item) for key, item in value.items()}
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, list | tuple):
        return [_finite_or_null(item) for item in value]
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        return None
    return value


def write_json(path: Path, data: dict[str, Any]) -> Path:
    with atomic_path(path) as temporary:
        temporary.write_text(json.dumps(data, indent=2, default=_plain) + "\n", encoding="utf-8")
    return path


def _without_none(tables: dict[str, Any]) -> dict[str, Any]:
    # TOML has no null: an absent optional key or table means the same thing.
    return {key: _without_none(value) if isinstance(value, dict) else value
            for key, value in tables.items() if value is not None}


class RunWriter:
    """The files of one run: created at the start, appended to at each output time."""

    def __init__(self, path: str | Path, case_tables: dict[str, Any], dim: int,
                 snapshots: bool, paraview: bool, zone_names: tuple[str, ...] = (),
                 walls: bool = False, resume: dict[str, Any] | None = None):
        """``resume`` (a checkpoint's ``writer_state()``) continues the files of a run
        restarted from that checkpoint: what was written after it is dropped."""
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        self.dim = dim
        self.snapshots = snapshots
        self.paraview = paraview
        self._snapshot_count = resume["snapshots"] if resume else 0
        self._remove_stale_outputs(self._snapshot_count)
        self._write_case(case_tables)
        self.series = SeriesWriter(self.path / run_dir.SERIES_FILE, dim, zone_names, walls,
                                   keep_rows=resume["rows"] if resume else None)
        # The series is kept even with paraview off, so a restart that turns paraview off
        # and a later one that turns it on again (``[output]`` may change) list every VTU
        # on disk, and none removed above.
        self.pvd = PvdSeries(self.path / run_dir.PARAVIEW_DIR / run_dir.PVD_FILE)
        if resume:
            self.pvd.entries = [(float(t), str(f)) for t, f in resume["pvd"]]
            if paraview or self.pvd.path.exists():
                self.pvd.write()

    def writer_state(self) -> dict[str, Any]:
        """What a checkpoint needs to continue these files (see ``resume``)."""
        return {"rows": self.series.rows, "snapshots": self._snapshot_count,
                "pvd": list(self.pvd.entries)}

    def _remove_stale_outputs(self, first_stale: int) -> None:
        # A folder reused from a longer run (or from after the checkpoint of a restarted one)
        # would otherwise keep its later snapshots, and load_run would list them as this run's.
        for pattern in (f"{run_dir.SNAPSHOT_DIR}/snap_*.h5", f"{run_dir.PARAVIEW_DIR}/snap_*.vtu"):
            for stale in self.path.glob(pattern):
                if int(stale.stem.split("_")[-1]) >= first_stale:
                    stale.unlink()
        (self.path / run_dir.SUMMARY_FILE).unlink(missing_ok=True)

    def _write_case(self, tables: dict[str, Any]) -> None:
        # One copy: a folder reused under another environment must not keep a stale case in
        # the other format, which load_run and the restart command would read first.
        if tomli_w is not None:
            with atomic_path(self.path / run_dir.CASE_TOML_FILE) as temporary:
                temporary.write_text(tomli_w.dumps(_without_none(tables)), encoding="utf-8")
            (self.path / run_dir.CASE_JSON_FILE).unlink(missing_ok=True)
        else:
            write_json(self.path / run_dir.CASE_JSON_FILE, tables)
            (self.path / run_dir.CASE_TOML_FILE).unlink(missing_ok=True)

    def write_row(self, row: dict[str, float]) -> None:
        self.series.write(row)

    def write_snapshot(self, arrays: dict[str, np.ndarray], time: float, step: int,
                       attrs: dict[str, Any]) -> None:
        index = self._snapshot_count
        self._snapshot_count += 1
        if self.snapshots:
            write_snapshot(snapshot_path(self.path / run_dir.SNAPSHOT_DIR, index), arrays,
                           time, step, self.dim, attrs)
        if self.paraview:
            vtu = write_vtu(self.path / run_dir.PARAVIEW_DIR / f"snap_{index:05d}.vtu", arrays)
            self.pvd.add(time, vtu)

    def write_summary(self, summary: dict[str, Any]) -> Path:
        return write_json(self.path / run_dir.SUMMARY_FILE, _finite_or_null(summary))

    def close(self) -> None:
        self.series.close()
