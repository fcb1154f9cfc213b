"""Measurements of a nozzle run: physical variables from the duct's linear density,
errors against the exact solution, fluxes, the steady-state test and the shock position.
Used by ``throughflow.setups.nozzle.summarize``."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from throughflow.setups.base import kind_codes

if TYPE_CHECKING:
    from throughflow.runner import RunResult


def physical(arrays: dict[str, np.ndarray], gamma: float) -> dict[str, np.ndarray]:
    """x, A, rho, u, p, a, M of each particle in physical variables: rho = sigma / A,
    p = P / A from the core's linear density sigma and P = p A; a^2 = gamma P / sigma."""
    area = arrays["area"]
    sigma, big_p = arrays["rho"], arrays["p"]
    u = arrays["v"][:, 0]
    a = np.sqrt(gamma * big_p / sigma)
    return {"x": arrays["x"][:, 0], "area": area, "rho": sigma / area, "u": u,
            "p": big_p / area, "a": a, "M": np.abs(u) / a, "sigma": sigma,
            "h": arrays["h"], "kind": arrays["kind"]}


def relative_errors(values: np.ndarray, reference: np.ndarray) -> tuple[float, float]:
    """(RMS, max) of (values - reference) / reference."""
    if values.size == 0:
        return math.nan, math.nan
    rel = (values - reference) / reference
    return float(np.sqrt(np.mean(rel**2))), float(np.max(np.abs(rel)))


def face_mass_flux(state: dict[str, np.ndarray], face: float) -> float:
    """Mean of sigma u = rho u A over the particles (any kind) within 2h of ``face``."""
    near = np.abs(state["x"] - face) <= 2.0 * state["h"]
    return float(np.mean(state["sigma"][near] * state["u"][near])) if near.any() else math.nan


def budget_mass_flux(result: RunResult, window: float) -> tuple[float, float, float]:
    """(in, out, window used): the zones' mass through the face per unit time over the last
    ``window`` of the run (the outputs' ``mass_through_face`` differences).

    This counts particles (each carries its mass), so it resolves the flux to one particle
    mass per window, and it is the flux of the particles' masses (inflow particles carry
    sigma V, V their fixed place in the zone lattice, so it follows the inlet state)."""
    rows = result.core_diagnostics
    times = [t for t, _ in result.snapshots] if result.snapshots else []
    if len(rows) < 2 or len(times) != len(rows):
        return math.nan, math.nan, 0.0
    t_end = times[-1]
    k = int(np.searchsorted(times, t_end - window - 1e-12))
    k = min(k, len(times) - 2)
    span = t_end - times[k]
    fluxes = []
    for kind in ("inflow", "outflow"):
        first = sum(z["mass_through_face"] for z in rows[k]["zones"] if z["kind"] == kind)
        last = sum(z["mass_through_face"] for z in rows[-1]["zones"] if z["kind"] == kind)
        fluxes.append((last - first) / span)
    return fluxes[0], fluxes[1], span


def pressure_profiles(result: RunResult) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(t, x, p) of the fluid particles, sorted in x, at every output."""
    fluid = kind_codes()["fluid"]
    out = []
    for t, snap in result.snapshots:
        inside = snap["kind"] == fluid
        x = snap["x"][inside, 0]
        p = snap["p"][inside] / snap["area"][inside]
        order = np.argsort(x)
        out.append((t, x[order], p[order]))
    return out


def _spline_on(x: np.ndarray, p: np.ndarray, grid: np.ndarray) -> np.ndarray:
    from scipy.interpolate import CubicSpline

    keep = np.unique(x, return_index=True)[1]
    return np.asarray(CubicSpline(x[keep], p[keep])(grid))


def steady_measures(result: RunResult, window: float, dx: float) -> dict[str, float]:
    """How steady the end of the run is, from the recorded pressure profiles.

    Each profile is interpolated (cubic spline through the fluid particles) onto a fixed grid
    (the cell centres of the lattice inside the range every profile covers) and averaged over
    the outputs of the last ``window`` (a flow-through time) and of the one before:

    * ``change``: max over the grid of |mean_last - mean_before| / mean_last, the drift of the
      flow over the last flow-through time (the steady-state criterion);
    * ``fluctuation``: max over the grid and the last window's outputs of
      |p(x, t) - mean_last| / mean_last, what stays of the particle-passage ripple.

    The averages matter: the particles move through a steady field, so the profile at fixed
    x, read between particles, ripples with the birth period dx / u_inlet, by up to ~4e-4 at
    dx = 0.01 L at the throat (where the exact p'' jumps and no interpolation is exact), while
    the flow itself no longer changes. A run shorter than two windows uses two halves of it
    (``window`` is then the half, and the run does not count as steady).
    """
    # an output with no fluid particle left (a run that emptied or blew up) has no profile
    shown = [s for s in pressure_profiles(result) if len(s[1])]
    t_end = shown[-1][0] if shown else 0.0
    if len(shown) < 3 or t_end <= 0.0:
        return {"change": math.nan, "fluctuation": math.nan, "window": 0.0}
    window = min(window, 0.5 * t_end)
    last = [s for s in shown if s[0] > t_end - window + 1e-12]
    before = [s for s in shown if t_end - 2 * window + 1e-12 < s[0] <= t_end - window + 1e-12]
    if not last or not before:
        return {"change": math.nan, "fluctuation": math.nan, "window": window}
    lo = max(s[1][0] for s in last + before)
    hi = min(s[1][-1] for s in last + before)
    grid = (np.arange(math.floor(lo / dx), math.ceil(hi / dx) + 1) + 0.5) * dx
    grid = grid[(grid >= lo) & (grid <= hi)]
    if grid.size == 0:
        return {"change": math.nan, "fluctuation": math.nan, "window": window}
    on_last = np.array([_spline_on(x, p, grid) for _, x, p in last])
    mean_last = on_last.mean(axis=0)
    mean_before = np.mean([_spline_on(x, p, grid) for _, x, p in before], axis=0)
    return {"change": float(np.max(np.abs(mean_last - mean_before) / mean_last)),
            "fluctuation": float(np.max(np.abs(on_last - mean_last) / mean_last)),
            "window": window}


def shock_position(x: np.ndarray, mach: np.ndarray, x_throat: float) -> float | None:
    """Where M falls through 1 downstream of the throat (the last such crossing, linear in
    between); None if it does not."""
    after = x > x_throat
    xs, ms = x[after], mach[after]
    down = np.flatnonzero((ms[:-1] >= 1.0) & (ms[1:] < 1.0))
    if down.size == 0:
        return None
    k = down[-1]
    return float(xs[k] + (ms[k] - 1.0) / (ms[k] - ms[k + 1]) * (xs[k + 1] - xs[k]))


def shock_history(result: RunResult, x_throat: float) -> np.ndarray:
    """(t, shock position) at every output (NaN where M does not fall through 1)."""
    fluid = kind_codes()["fluid"]
    gamma = result.case.gas.gamma
    rows = []
    for t, snap in result.snapshots:
        inside = snap["kind"] == fluid
        x = snap["x"][inside, 0]
        mach = np.abs(snap["v"][inside, 0]) / np.sqrt(gamma * snap["p"][inside]
                                                       / snap["rho"][inside])
        order = np.argsort(x)
        position = shock_position(x[order], mach[order], x_throat)
        rows.append((t, math.nan if position is None else position))
    return np.array(rows, dtype=np.float64).reshape(-1, 2)


def level_crossing(x: np.ndarray, p: np.ndarray, level: float, x_throat: float) -> float | None:
    """Where p rises through ``level`` downstream of the throat (the last such crossing)."""
    after = x > x_throat
    xs, ps = x[after], p[after]
    up = np.flatnonzero((ps[:-1] < level) & (ps[1:] >= level))
    if up.size == 0:
        return None
    k = up[-1]
    return float(xs[k] + (level - ps[k]) / (ps[k + 1] - ps[k]) * (xs[k + 1] - xs[k]))


def steepest_rise(x: np.ndarray, p: np.ndarray, x_throat: float) -> float | None:
    """The midpoint of the steepest pressure rise downstream of the throat."""
    after = x > x_throat
    xs, ps = x[after], p[after]
    if xs.size < 2:
        return None
    slope = np.diff(ps) / np.diff(xs)
    k = int(np.argmax(slope))
    return float(0.5 * (xs[k] + xs[k + 1]))
