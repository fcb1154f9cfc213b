"""HDF5 snapshots: one file per output, ``snapshots/snap_NNNNN.h5``, every particle array as a
dataset and ``time``, ``step``, ``dim`` as attributes."""

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from throughflow.io.atomic import atomic_path

SNAPSHOT_PATTERN = "snap_*.h5"


def snapshot_path(directory: str | Path, index: int) -> Path:
    return Path(directory) / f"snap_{index:05d}.h5"


def list_snapshots(directory: str | Path) -> list[Path]:
    """Snapshot files in output order (the zero-padded index sorts as text)."""
    return sorted(Path(directory).glob(SNAPSHOT_PATTERN))


@dataclass(frozen=True)
class Snapshot:
    """The particle arrays at one output time."""

    time: float
    step: int
    dim: int
    arrays: dict[str, np.ndarray]
    attrs: dict[str, Any] = field(default_factory=dict)  # any further file attributes
    path: Path | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    @property
    def n_particles(self) -> int:
        return len(self.arrays["rho"])


def write_snapshot(
    path: str | Path,
    arrays: dict[str, np.ndarray],
    time: float,
    step: int,
    dim: int,
    attrs: dict[str, Any] | None = None,
) -> Path:
    """Write ``arrays`` (as returned by ``Simulation.arrays()``) to ``path`` atomically."""
    path = Path(path)
    with atomic_path(path) as temporary, h5py.File(temporary, "w") as h5:
        h5.attrs["time"] = float(time)
        h5.attrs["step"] = int(step)
        h5.attrs["dim"] = int(dim)
        for key, value in (attrs or {}).items():
            h5.attrs[key] = value
        for name, array in arrays.items():
            h5.create_dataset(name, data=np.asarray(array))
    return path


def load_snapshot(path: str | Path, names: Sequence[str] | None = None) -> Snapshot:
    """The snapshot in ``path``: every array, or only those in ``names`` that it holds
    (``()`` reads the header alone: time, step, dim)."""
    path = Path(path)
    with h5py.File(path, "r") as h5:
        wanted = h5.keys() if names is None else [name for name in names if name in h5]
        arrays = {name: h5[name][()] for name in wanted}
        attrs = {key: value.item() if isinstance(value, np.generic) else value
                 for key, value in h5.attrs.items()}
    return Snapshot(
        time=float(attrs.pop("time")),
        step=int(attrs.pop("step")),
        dim=int(attrs.pop("dim")),
        arrays=arrays,
        attrs=attrs,
        path=path,
    )
