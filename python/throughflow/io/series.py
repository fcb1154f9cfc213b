"""The CSV of global diagnostics, one row per output time."""

import csv
import io
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from throughflow.io.atomic import atomic_path

AXES = "xyz"


# Per-zone columns, "<zone name>.<field>": cumulative transfers through the zone's face (net of
# reverse crossings), births, removals, the particles in the zone at the output time and their
# mean velocity along the flow direction (into the domain at an inlet) and mean pressure.
ZONE_FIELDS = ("mass_through_face", "particles_through_face", "particles_born",
               "particles_removed", "particles_in_zone", "mean_normal_velocity",
               "mean_pressure")

# How evenly the fluid is spread (crates/core/src/simulation/distribution.rs): the closest
# pair of fluid particles over their mean h, and the pairs closer than 0.05 h (clumped).
DISTRIBUTION_COLUMNS = ("closest_fluid_pair_h", "close_fluid_pairs")

# With walls: the force the fluid exerts on all wall particles at the output time,
# "wall_force_<part>_<axis>", and that force integrated over every step since the start,
# "wall_impulse_<part>_<axis>" (differences over an interval give its mean force exactly).
WALL_FORCE_PARTS = ("pressure", "repulsion", "viscous", "artificial")


def wall_force_columns(dim: int) -> list[str]:
    return [f"wall_{kind}_{part}_{axis}" for kind in ("force", "impulse")
            for part in WALL_FORCE_PARTS for axis in AXES[:dim]]


def diagnostics_columns(dim: int, zone_names: tuple[str, ...] = (),
                        walls: bool = False) -> list[str]:
    columns = ["t", "dt", "step", "n_particles", "mass",
               *(f"momentum_{axis}" for axis in AXES[:dim]),
               "kinetic_energy", "internal_energy", "total_energy", *DISTRIBUTION_COLUMNS]
    if zone_names:
        columns.append("domain_mass")
        columns += [f"{name}.{field}" for name in zone_names for field in ZONE_FIELDS]
    if walls:
        columns += wall_force_columns(dim)
    return columns


def diagnostics_row(
    diagnostics: dict[str, Any], time: float, dt: float, step: int, dim: int,
    walls: bool = False,
) -> dict[str, float]:
    """One CSV row from ``Simulation.diagnostics()`` plus the clock (with ``walls``, the
    wall-force columns too)."""
    momentum = list(diagnostics["momentum"])
    row: dict[str, float] = {"t": time, "dt": dt, "step": step,
                             "n_particles": diagnostics["n_particles"],
                             "mass": diagnostics["mass"]}
    row.update({f"momentum_{axis}": momentum[i] for i, axis in enumerate(AXES[:dim])})
    for name in ("kinetic_energy", "internal_energy", "total_energy"):
        row[name] = diagnostics[name]
    for name in DISTRIBUTION_COLUMNS:  # a record from before these columns holds none
        row[name] = diagnostics.get(name, float("nan"))
    zones = diagnostics.get("zones") or []
    if zones:
        row["domain_mass"] = diagnostics["domain_mass"]
        for zone in zones:
            for field in ZONE_FIELDS:  # a record from before the mean state holds none
                row[f"{zone['name']}.{field}"] = zone.get(field, float("nan"))
    if walls:
        force, impulse = diagnostics["wall_force"], diagnostics["wall_impulse"]
        for part in WALL_FORCE_PARTS:
            for i, axis in enumerate(AXES[:dim]):
                row[f"wall_force_{part}_{axis}"] = force[part][i]
        for part in WALL_FORCE_PARTS:
            for i, axis in enumerate(AXES[:dim]):
                # a checkpoint from before repulsion had a part of its own holds none
                row[f"wall_impulse_{part}_{axis}"] = impulse.get(part, [0.0] * dim)[i]
    return row


class SeriesWriter:
    """Appends rows to the diagnostics CSV, flushing each so a killed run keeps its rows."""

    def __init__(self, path: str | Path, dim: int, zone_names: tuple[str, ...] = (),
                 walls: bool = False, keep_rows: int | None = None):
        """A new file, or with ``keep_rows`` the existing one cut to its first rows (a
        restarted run continues it)."""
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        columns = diagnostics_columns(dim, zone_names, walls)
        self.rows = 0
        if keep_rows is not None:
            columns = self._keep_first_rows(keep_rows, columns)
            self._file: TextIO = self.path.open("a", newline="", encoding="utf-8")
            self._writer = csv.DictWriter(self._file, fieldnames=columns,
                                          extrasaction="ignore")
            self.rows = keep_rows
            return
        self._file = self.path.open("w", newline="", encoding="utf-8")
        self._writer = csv.DictWriter(self._file, fieldnames=columns)
        self._writer.writeheader()
        self._file.flush()

    def _keep_first_rows(self, count: int, columns: list[str]) -> list[str]:
        """Cut the file to its header and first ``count`` rows; returns the columns to
        write: the file's own, which may lack columns a newer version added (a run
        continued across an upgrade keeps its file's layout)."""
        # Bytes, not text: the csv module ends rows with \r\n, which text reading would change.
        lines = self.path.read_bytes().splitlines(keepends=True) if self.path.exists() else []
        header = lines[0].decode("utf-8").rstrip("\r\n").split(",") if lines else []
        older = [name for name in columns if name not in DISTRIBUTION_COLUMNS]
        if header not in (columns, older) or len(lines) < count + 1:
            raise ValueError(f"{self.path} does not hold the {count} rows the checkpoint "
                             f"was taken after; it cannot be continued")
        with atomic_path(self.path) as temporary:
            temporary.write_bytes(b"".join(lines[:count + 1]))
        return header

    def write(self, row: dict[str, float]) -> None:
        # repr keeps every digit of a float, so conservation can be judged from the CSV.
        self._writer.writerow({key: repr(value) if isinstance(value, float) else value
                               for key, value in row.items()})
        self._file.flush()
        self.rows += 1

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> "SeriesWriter":
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()


def read_series(path: str | Path) -> dict[str, np.ndarray]:
    """Column name -> float array. A last line without its newline is a row still being
    written (a running run read by ``throughflow status``, or one killed mid-write): it is
    left out."""
    text = Path(path).read_text(encoding="utf-8")
    if not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    rows = list(csv.DictReader(io.StringIO(text, newline="")))
    if not rows:
        header = next(csv.reader(io.StringIO(text, newline="")), [])
        return {name: np.array([], dtype=np.float64) for name in header}
    return {name: np.array([float(row[name]) for row in rows]) for name in rows[0]}
