"""Checkpoints of an unfinished run, and the per-output records a restart needs.

::

    DIR/checkpoints/checkpoint_SSSSSSSSSSSS.npz   the core's state at step S + the runner's
    DIR/checkpoints/records/record_NNNNN.npz      what output N recorded (CSV row, the core's
                                                  diagnostics, the set-up's arrays)

A checkpoint holds ``Simulation.state()`` (every array bit for bit, no pickles) under
``core.<name>`` and a JSON string ``runner`` (the output index reached, the files written,
the run's clock). The set-up's summary is computed from every output of the run, so each
output is also written once as a record; a restart reads the records up to its checkpoint's
output index. Every file is written under a temporary name and renamed, so a run killed at
any moment leaves complete files only. The folder is removed when the run finishes.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from throughflow.io.atomic import atomic_path

CHECKPOINT_DIR = "checkpoints"
RECORD_DIR = "records"
FORMAT_VERSION = 1
_CORE_PREFIX = "core."


def checkpoint_dir(run_path: str | Path) -> Path:
    return Path(run_path) / CHECKPOINT_DIR


def _savez(path: Path, arrays: dict[str, Any]) -> Path:
    with atomic_path(path) as temporary:
        with temporary.open("wb") as file:
            np.savez(file, **{key: np.asarray(value) for key, value in arrays.items()})
    return path


def _plain(value: np.ndarray) -> Any:
    """0-d arrays back to Python scalars (the core's dict holds ints, floats and a str)."""
    return value.item() if value.ndim == 0 else value


def write_checkpoint(run_path: str | Path, core_state: dict[str, Any], runner: dict[str, Any],
                     keep: int) -> Path:
    """Write a checkpoint, then delete all but the ``keep`` newest."""
    folder = checkpoint_dir(run_path)
    path = folder / f"checkpoint_{int(core_state['step_count']):012d}.npz"
    arrays = {_CORE_PREFIX + key: value for key, value in core_state.items()}
    arrays["runner"] = json.dumps({"format": FORMAT_VERSION, **runner})
    _savez(path, arrays)
    for old in sorted(folder.glob("checkpoint_*.npz"))[:-keep]:
        old.unlink()
    return path


def read_checkpoint(path: str | Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the core's state dict, the runner's dict) of one checkpoint file."""
    with np.load(path, allow_pickle=False) as data:
        core = {key[len(_CORE_PREFIX):]: _plain(data[key])
                for key in data.files if key.startswith(_CORE_PREFIX)}
        runner = json.loads(str(data["runner"]))
    if runner.get("format") != FORMAT_VERSION:
        raise ValueError(f"{path} is checkpoint format {runner.get('format')}; this version "
                         f"of throughflow reads format {FORMAT_VERSION}")
    return core, runner


def newest_checkpoint(run_path: str | Path) -> Path | None:
    checkpoints = sorted(checkpoint_dir(run_path).glob("checkpoint_*.npz"))
    return checkpoints[-1] if checkpoints else None


def write_record(run_path: str | Path, index: int, row: dict[str, Any],
                 core_diagnostics: dict[str, Any], fields: dict[str, np.ndarray]) -> Path:
    """Output ``index``'s CSV row, the core's diagnostics and the set-up's arrays."""
    path = checkpoint_dir(run_path) / RECORD_DIR / f"record_{index:05d}.npz"
    text = json.dumps({"row": row, "core_diagnostics": core_diagnostics})
    return _savez(path, {"json": text, **{f"field.{k}": v for k, v in fields.items()}})


def read_records(run_path: str | Path, count: int) -> list[tuple[dict, dict, dict]]:
    """(row, core diagnostics, fields) of outputs 0 .. count - 1."""
    records = []
    for index in range(count):
        path = checkpoint_dir(run_path) / RECORD_DIR / f"record_{index:05d}.npz"
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: the checkpoint needs the record of "
                                    f"every output before it")
        with np.load(path, allow_pickle=False) as data:
            text = json.loads(str(data["json"]))
            fields = {key[len("field."):]: data[key] for key in data.files
                      if key.startswith("field.")}
        records.append((text["row"], text["core_diagnostics"], fields))
    return records


def remove_checkpoints(run_path: str | Path) -> None:
    shutil.rmtree(checkpoint_dir(run_path), ignore_errors=True)
