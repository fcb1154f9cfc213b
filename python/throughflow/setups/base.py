"""What every set-up provides, and helpers the set-ups share (lattices, Fourier modes, fits).

A set-up is the particle generator and the analysis of one kind of case: its ``[setup]``
parameters model, ``make_initial(case)``, ``summarize(result)`` and ``plot(result, dir)``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from throughflow.case_schema.base import CaseModel
from throughflow.case_schema.errors import Problem

if TYPE_CHECKING:
    from throughflow.case import Case
    from throughflow.runner import RunResult

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class InitialState:
    """The particles a set-up makes, in the layout ``_core.Simulation`` takes."""

    x: FloatArray  # (N, dim)
    v: FloatArray  # (N, dim)
    rho: FloatArray  # (N,)
    e: FloatArray  # (N,) specific internal energy
    m: FloatArray  # (N,)
    h: FloatArray  # (N,)
    kind: npt.NDArray[np.uint8]  # (N,) codes from _core.kind_codes()
    domain: dict[str, list] = field(default_factory=dict)  # {"lo", "hi", "periodic"}
    # Open-boundary zones as ``_core.ZoneSettings`` dicts (empty: no zones). Particles the
    # set-up puts inside a zone become that zone's particles in the core.
    zones: list[dict[str, Any]] = field(default_factory=list)
    # A quasi-1D duct as a ``_core.DuctAreaSettings`` dict (None: no duct). With a duct the
    # particle ``rho`` is the linear density rho A and masses are per unit length.
    duct_area: dict[str, Any] | None = None
    # The pressure the force on wall particles is measured from (the free stream's; None:
    # the absolute pressure). See ``_core.Simulation.set_wall_force_gauge``.
    wall_force_gauge: float | None = None
    # (N, dim) offsets from each wall particle to its mirror point in the body's surface (the
    # viscous terms then reflect the fluid velocity about it); None: Shepard-averaged walls.
    wall_mirror_offsets: FloatArray | None = None

    def __post_init__(self) -> None:
        # A set-up bug caught here reads better than a shape error from Rust.
        n, dim = self.x.shape
        if self.v.shape != (n, dim):
            raise ValueError(f"v has shape {self.v.shape}, expected {(n, dim)}")
        for name in ("rho", "e", "m", "h", "kind"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"{name} has shape {getattr(self, name).shape}, expected {(n,)}")
        for name in ("lo", "hi", "periodic"):
            if len(self.domain.get(name, ())) != dim:
                raise ValueError(f"domain[{name!r}] must have {dim} entries")

    @property
    def n_particles(self) -> int:
        return self.x.shape[0]

    def particles(self) -> dict[str, np.ndarray]:
        """Contiguous float64 (uint8 for kind) arrays keyed as ``Simulation`` expects."""
        arrays: dict[str, np.ndarray] = {
            name: np.ascontiguousarray(getattr(self, name), dtype=np.float64)
            for name in ("x", "v", "rho", "e", "m", "h")
        }
        arrays["kind"] = np.ascontiguousarray(self.kind, dtype=np.uint8)
        return arrays


def _no_problems(case: Case) -> list[Problem]:
    return []


@dataclass(frozen=True)
class Perturbation:
    """A change a set-up makes to the fluid velocity in the middle of a run (a shedding
    trigger): at ``time`` the runner adds ``velocity(arrays)``, an (N, dim) array in the
    order of ``Simulation.arrays()`` (zero rows for particles other than fluid)."""

    time: float
    velocity: Callable[[dict[str, np.ndarray]], FloatArray]


def _no_perturbations(case: Case) -> list[Perturbation]:
    return []


def _no_figures_so_far(case: Case, diagnostics: dict[str, FloatArray],
                       start: float | None) -> dict[str, Any]:
    return {}


@dataclass(frozen=True)
class Setup:
    """One entry of the set-up registry."""

    params: type[CaseModel]  # the [setup] table model; its ``kind`` Literal is the tag
    dimensions: tuple[int, ...]  # the case.dimension values it supports
    make_initial: Callable[[Case], InitialState]
    summarize: Callable[[RunResult], dict[str, Any]]
    plot: Callable[[RunResult, Path], list[Path]]
    check: Callable[[Case], list[Problem]] = _no_problems  # checks across tables
    snapshot_fields: tuple[str, ...] = ()  # arrays summarize needs at every output time
    # velocity changes during the run, applied by the runner at their times (t > 0)
    perturbations: Callable[[Case], list[Perturbation]] = _no_perturbations
    # the set-up's main figures estimated from the diagnostics.csv columns written so far
    # (``throughflow status``), over t >= start (None: the set-up's own window)
    figures_so_far: Callable[[Case, dict[str, FloatArray], float | None],
                             dict[str, Any]] = _no_figures_so_far


@functools.cache
def kind_codes() -> dict[str, int]:
    """The core's particle-kind codes (imported late: the schema works without the core)."""
    from throughflow import _core

    return dict(_core.kind_codes())


def kind_array(name: str, n: int) -> npt.NDArray[np.uint8]:
    return np.full(n, kind_codes()[name], dtype=np.uint8)


def lattice(n_per_axis: int, length: float, dim: int) -> FloatArray:
    """Cell-centred square/cubic lattice of ``n_per_axis**dim`` points in [0, length)^dim."""
    ticks = (np.arange(n_per_axis) + 0.5) * (length / n_per_axis)
    grids = np.meshgrid(*([ticks] * dim), indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


def internal_energy(p: FloatArray | float, rho: FloatArray | float, gamma: float) -> FloatArray:
    """Specific internal energy of an ideal gas, e = p / ((gamma - 1) rho)."""
    return np.asarray(p / ((gamma - 1.0) * rho), dtype=np.float64)


def smoothing_length(m: FloatArray, rho: FloatArray, dim: int, ratio: float) -> FloatArray:
    """h = ratio * local spacing, the spacing being (m / rho)^(1/dim)."""
    return ratio * (m / rho) ** (1.0 / dim)


def periodic_domain(lo: float, hi: float, dim: int) -> dict[str, list]:
    return {"lo": [lo] * dim, "hi": [hi] * dim, "periodic": [True] * dim}


def mode_coefficient(
    values: FloatArray, positions: FloatArray, volumes: FloatArray, k: float
) -> complex:
    """SPH estimate of the Fourier integral  sum_i V_i f_i exp(-i k x_i)  of one mode."""
    return complex(np.sum(volumes * values * np.exp(-1j * k * positions)))


def fit_line(t: FloatArray, y: FloatArray) -> tuple[float, float]:
    """Least-squares slope and intercept of y(t)."""
    if len(t) < 2:
        raise ValueError("need at least two output times to fit a rate; lower time.output_interval")
    slope, intercept = np.polyfit(np.asarray(t), np.asarray(y), 1)
    return float(slope), float(intercept)


def snapshot_times(result: RunResult) -> FloatArray:
    return np.array([t for t, _ in result.snapshots], dtype=np.float64)


def mass_budget(result: RunResult) -> float:
    """max over outputs of |(M(t) - M(0)) - (in - out)| / M(0), M the fluid (domain) mass."""
    rows = result.core_diagnostics
    if not rows:
        return math.nan
    m0 = rows[0]["domain_mass"]
    worst = 0.0
    for row in rows:
        inflow = sum(z["mass_through_face"] for z in row["zones"] if z["kind"] == "inflow")
        outflow = sum(z["mass_through_face"] for z in row["zones"] if z["kind"] == "outflow")
        worst = max(worst, abs((row["domain_mass"] - m0) - (inflow - outflow)) / m0)
    return worst
