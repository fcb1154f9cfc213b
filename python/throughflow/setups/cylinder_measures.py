"""The cylinder case's figures (issue 5) from a run's outputs.

- Forces: the core integrates the force on the wall particles over every step
  (``wall_impulse``), so the mean force between two outputs is the impulse difference over
  the interval. Cd, Cl use the inlet rho and U and the diameter: F / (0.5 rho U^2 D).
  ``cd_mean`` and friends are time means over [average_from, end], counting every step.
- The steady criterion: Cd changed by less than ``steady_tolerance`` over the last
  ``steady_span`` (20 D/U): the spread (max - min over mean) of its means over the four
  quarters of that span, which filters the acoustic ripple of the start-up transient.
- cp(theta): the fluid pressure interpolated to the surface by first-order MLS at every
  output with t >= average_from, on the upper and lower halves, their average taken as
  the sample (the flow is symmetric); the summary holds its time mean and RMS deviation.
  The fit's h is the wall particles' (with ``setup.wall_spacing_ratio``, the fine rings').
  p_inf is the time mean of the pressure at the inflow face (the mean over the fluid
  particles within h of it), as the reference's ``cp_inletavg``. ``cp_theta_quadratic``
  is the same with a quadratic MLS basis: the linear fit, one-sided at the wall, misses
  the pressure's curvature normal to it (on the potential flow's pressure at h = 0.1 D its
  error is 2.6x the quadratic fit's, tests/test_cylinder.py).
- The wake: the recirculation length from the time-mean centreline velocity (MLS at
  y = 0), the separation angle from the time-mean tangential velocity one spacing off the
  wall (MLS), both halves averaged.
- particles_inside_body: the largest number of fluid particles inside r < D/2 at any output
  (strict: a particle pressed against the front stagnation point can sit a fraction of a
  spacing inside the surface); particles_past_wall_ring: the same for r < D/2 - dx_w/2, past
  the centres of the outermost wall ring (dx_w its spacing), which is a particle in the wall itself.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from throughflow.analysis import cylinder as measures
from throughflow.analysis.shedding import shedding
from throughflow.geometry.lattice import FluidRegion, largest_empty_circle
from throughflow.setups.base import kind_codes, mass_budget
from throughflow.setups.cylinder import (
    CylinderParams,
    lattice_spacing,
    particles,
    reference_state,
    smoothing_length,
    time_unit,
    wall_smoothing_length,
    wall_spacing,
    zone_length,
)

if TYPE_CHECKING:
    from throughflow.runner import RunResult

THETA_STEP = 1.0  # degrees, the surface sampling
REPORT_STEP = 5  # degrees between cp_theta entries in the summary
CENTRELINE_LENGTH = 6.0  # in D behind the body, where the recirculation length is sought
STEADY_WINDOWS = 4  # the steady span is split into this many averaging windows
# Below this half peak-to-peak lift the wake counts as steady: no Strouhal number is given.
MIN_SHEDDING_AMPLITUDE = 0.01
ZONE_COUNTS = ("mass_through_face", "particles_through_face", "particles_born",
               "particles_removed", "particles_in_zone", "face_fallbacks", "unsupported")


# The wall force's parts (boundary/wall_force.rs). "repulsion" (the repulsive term and the
# wall contact force) is absent from the rows of a checkpoint written before it had a part
# of its own, whose pressure part holds it: it reads as zero there.
FORCE_PARTS = ("pressure", "repulsion", "viscous", "artificial")


def _impulse(row: dict[str, Any], part: str) -> list[float]:
    return row["wall_impulse"].get(part, [0.0, 0.0])


def _force_scale(case: Any) -> float:
    """0.5 rho U^2 D of the inlet state: force per unit length -> coefficient."""
    ref = reference_state(case)
    return 0.5 * ref["rho"] * ref["u"] ** 2 * case.setup.diameter


Impulses = tuple[np.ndarray, dict[str, np.ndarray]]  # output times, part -> (n, 2) impulse


def result_impulses(result: RunResult) -> Impulses:
    """The output times and the wall impulse by part, from the core's diagnostics."""
    t = np.array([row["t"] for row in result.diagnostics])
    rows = result.core_diagnostics
    return t, {part: np.array([_impulse(row, part) for row in rows]).reshape(-1, 2)
               for part in FORCE_PARTS}


def csv_impulses(diagnostics: dict[str, np.ndarray]) -> Impulses | None:
    """The same from diagnostics.csv's ``wall_impulse_*`` columns (None in a CSV of an
    older version, which has none)."""
    if not all(f"wall_impulse_{part}_x" in diagnostics for part in FORCE_PARTS):
        return None
    return np.asarray(diagnostics["t"], dtype=float), {
        part: np.column_stack([diagnostics[f"wall_impulse_{part}_{axis}"] for axis in "xy"])
        for part in FORCE_PARTS}


def interval_means(case: Any, impulses: Impulses) -> dict[str, np.ndarray]:
    """Interval-mean force coefficients between consecutive outputs: ``t`` (the interval
    ends, in D/U), ``cd``, ``cl``, ``cd_pressure``, ``cd_repulsion``, ``cd_viscous``,
    ``cd_artificial``."""
    t, impulse = impulses
    scale = _force_scale(case)
    dt = np.diff(t)
    ok = dt > 0
    out: dict[str, np.ndarray] = {"t": t[1:][ok] / time_unit(case)}
    mean = {part: np.diff(j, axis=0)[ok] / dt[ok, None] / scale for part, j in impulse.items()}
    total = sum(mean[part] for part in FORCE_PARTS)
    out.update(cd=total[:, 0], cl=total[:, 1], cd_pressure=mean["pressure"][:, 0],
               cd_repulsion=mean["repulsion"][:, 0], cd_viscous=mean["viscous"][:, 0],
               cd_artificial=mean["artificial"][:, 0])
    return out


def window_means(case: Any, impulses: Impulses, start: float) -> dict[str, float]:
    """Time means of the force coefficients over [start, end] (start in D/U), every step
    counted (impulse difference over the time); {} before the window has an interval."""
    times, impulse = impulses
    scale = _force_scale(case)
    t = times / time_unit(case)
    k0 = int(np.searchsorted(t, start - 1e-9))
    if k0 >= len(t) - 1:
        return {}
    span = (t[-1] - t[k0]) * time_unit(case)
    means = {part: (j[-1] - j[k0]) / span / scale for part, j in impulse.items()}
    total = sum(means[part] for part in FORCE_PARTS)
    return {"cd_mean": float(total[0]), "cl_mean": float(total[1]),
            "cd_pressure": float(means["pressure"][0]),
            "cd_repulsion": float(means["repulsion"][0]), "cd_viscous": float(means["viscous"][0]),
            "cd_artificial": float(means["artificial"][0])}


def force_history(result: RunResult) -> dict[str, np.ndarray]:
    """``interval_means`` of a run's result."""
    return interval_means(result.case, result_impulses(result))


def window_mean(result: RunResult, start: float) -> dict[str, float]:
    """``window_means`` of a run's result."""
    return window_means(result.case, result_impulses(result), start)


def _samples(result: RunResult, start: float) -> list[dict[str, np.ndarray]]:
    """Per output with t >= start (D/U): the interpolated surface, near-wall and centreline
    values and the inflow-face mean pressure."""
    case = result.case
    params: CylinderParams = case.setup
    R, dx, h = 0.5 * params.diameter, lattice_spacing(params), smoothing_length(params)
    # at the surface, the wall's spacing and h (dx and h unless graded at the wall)
    dw, hw = wall_spacing(params), wall_smoothing_length(params)
    half = 0.5 * params.width * params.diameter
    theta = np.arange(0.0, 180.0 + 1e-9, THETA_STEP)
    surface = [measures.surface_points(R, theta, upper) for upper in (True, False)]
    near = [measures.surface_points(R + dw, theta, upper) for upper in (True, False)]
    tangents = [measures.tangent_directions(theta, upper) for upper in (True, False)]
    line_x = np.arange(R, R + CENTRELINE_LENGTH * params.diameter, 0.25 * dx)
    line = np.column_stack([line_x, np.zeros_like(line_x)])
    fluid = kind_codes()["fluid"]
    unit = time_unit(case)
    face = params.inflow_x * params.diameter
    out = []
    for t, snap in result.snapshots:
        if t / unit < start - 1e-9:
            continue
        inside = snap["kind"] == fluid
        x, v, p = snap["x"][inside], snap["v"][inside], snap["p"][inside]
        interpolate = measures.PointInterpolator(x, h, (-half, half))
        at_wall = interpolate if hw == h else measures.PointInterpolator(x, hw, (-half, half))
        quadratic = measures.PointInterpolator(x, hw, (-half, half), order=2)
        values = np.column_stack([p, v])
        at_surface = [at_wall(s, values)[:, 0] for s in surface]
        at_surface_quadratic = [quadratic(s, p) for s in surface]
        at_near = [np.einsum("ij,ij->i", at_wall(s, values)[:, 1:], tg)
                   for s, tg in zip(near, tangents, strict=True)]
        at_face = (x[:, 0] >= face) & (x[:, 0] < face + h)
        traction = _traction(snap, theta, R, dw)
        out.append({
            **traction,
            "t": t / unit,
            "p_surface": 0.5 * (at_surface[0] + at_surface[1]),
            "p_surface_quadratic": 0.5 * (at_surface_quadratic[0] + at_surface_quadratic[1]),
            "p_upper": at_surface[0], "p_lower": at_surface[1],
            "u_tangential": 0.5 * (at_near[0] + at_near[1]),
            "u_centreline": interpolate(line, v[:, :1])[:, 0],
            "p_face": float(p[at_face].mean()) if at_face.any() else math.nan,
        })
    return out


def _traction(snap: dict[str, np.ndarray], theta: np.ndarray, radius: float,
              dx: float) -> dict[str, np.ndarray]:
    """The surface traction from the force on each wall particle (boundary/wall_force.rs):
    ``p_traction`` (p - p_ref from the normal pressure force per unit length) and
    ``shear`` (the tangential viscous force per unit length); {} when the output has no
    per-particle forces (a run of an older version, or the first output)."""
    ids = snap.get("wall_force_id")
    if ids is None or len(ids) == 0:
        return {}
    order = np.argsort(snap["id"])
    where = order[np.searchsorted(snap["id"], ids, sorter=order)]
    x = snap["x"][where][:, :2]
    width = math.degrees(dx / (radius - 0.5 * dx))  # the outer wall ring's spacing
    normal, _ = measures.surface_traction(x, snap["wall_force_pressure"], theta, width, radius)
    viscous = snap["wall_force_viscous"] + snap["wall_force_artificial"]
    _, shear = measures.surface_traction(x, viscous, theta, width, radius)
    return {"p_traction": -normal, "shear": shear}


def inside_body(result: RunResult) -> tuple[int, int, float]:
    """(most fluid particles inside r < D/2 at any output, most past the outer wall ring
    r < D/2 - dx_w/2, smallest fluid r / D seen)."""
    fluid = kind_codes()["fluid"]
    R = 0.5 * result.case.setup.diameter
    ring = R - 0.5 * wall_spacing(result.case.setup)
    worst, past, closest = 0, 0, math.inf
    for _, snap in result.snapshots:
        x = snap["x"][snap["kind"] == fluid]
        r = np.hypot(x[:, 0], x[:, 1])
        worst = max(worst, int(np.count_nonzero(r < R)))
        past = max(past, int(np.count_nonzero(r < ring)))
        closest = min(closest, float(r.min()) if r.size else math.inf)
    return worst, past, closest / result.case.setup.diameter


def shedding_figures(history: dict[str, np.ndarray], start: float) -> dict[str, Any]:
    """St = f D / U from the lift after ``start`` (spectral peak and crossings), the number
    of whole periods and the lift amplitude (half peak-to-peak, mean over the periods);
    ``strouhal`` is None for a wake that does not shed (amplitude < 0.01)."""
    recent = history["t"] >= start
    t, cl = history["t"][recent], history["cl"][recent]
    out: dict[str, Any] = {"strouhal": None, "strouhal_crossings": None, "n_periods": 0,
                           "cl_amplitude": None}
    if len(t) < 8 or not np.ptp(cl) > 0:
        return out
    found = shedding(t, cl, 1.0, 1.0)  # t is in D / U already
    out["n_periods"] = found.n_periods
    out["cl_amplitude"] = found.amplitude if found.n_periods else 0.5 * float(np.ptp(cl))
    if found.n_periods and found.amplitude >= MIN_SHEDDING_AMPLITUDE:
        out["strouhal"] = found.strouhal
        out["strouhal_crossings"] = found.strouhal_crossings
    return out


def figures_so_far(case: Any, diagnostics: dict[str, np.ndarray],
                   start: float | None) -> dict[str, Any]:
    """Cd (and its parts), Cl and the shedding over the outputs written so far with
    t >= ``start`` (D/U; None: the case's ``average_from``), for ``throughflow status``.

    From the wall impulse columns of diagnostics.csv, through the summary's own
    ``window_means`` and ``interval_means``. A run of an older version wrote only the force
    at each output, whose means are used then (the lift's zero crossings are then noisy, so
    its St is the spectral peak only)."""
    if not diagnostics or "wall_force_pressure_x" not in diagnostics:
        return {}
    params: CylinderParams = case.setup
    unit = time_unit(case)
    t = np.asarray(diagnostics["t"], dtype=float)
    start = params.average_from if start is None else start
    k0 = int(np.searchsorted(t / unit, start - 1e-9))
    if k0 >= len(t) - 1:
        return {"from": start, "outputs": 0}
    out: dict[str, Any] = {"from": start, "to": float(t[-1] / unit), "outputs": len(t) - k0}
    impulses = csv_impulses(diagnostics)
    if impulses is not None:
        out["estimate"] = "the wall impulse over every step, as the summary's"
        means = window_means(case, impulses, start)
        out.update(cd_mean=means.pop("cd_mean"), **means)
        out.update(shedding_figures(interval_means(case, impulses), start))
        return out
    scale = _force_scale(case)
    parts = [part for part in FORCE_PARTS if f"wall_force_{part}_x" in diagnostics]
    force = {part: np.column_stack([diagnostics[f"wall_force_{part}_{axis}"][k0:]
                                    for axis in "xy"]) / scale for part in parts}
    mean = {part: f.mean(axis=0) for part, f in force.items()}
    out["estimate"] = "means of the wall force at the outputs (an older run's CSV)"
    out["cd_mean"] = float(sum(m[0] for m in mean.values()))
    out.update({f"cd_{part}": float(m[0]) for part, m in mean.items()})
    out["cl_mean"] = float(sum(m[1] for m in mean.values()))
    history = {"t": t[k0:] / unit, "cl": sum(f[:, 1] for f in force.values())}
    out.update(shedding_figures(history, start))
    out.pop("strouhal_crossings", None)
    return out


def wake_hole(result: RunResult) -> float | None:
    """The largest empty circle (radius in dx near the body) of the last snapshot, over the
    band at the fine spacing (the whole width without grading) from the inflow face to the
    outflow face, every particle counting as occupied space."""
    if not result.snapshots:
        return None
    params: CylinderParams = result.case.setup
    D, dx = params.diameter, lattice_spacing(params)
    half = 0.5 * params.width * D
    band = params.fine_half_width * D if params.coarse_spacing_ratio is not None else half
    region = FluidRegion(params.inflow_x * D, params.outflow_x * D, -band, band,
                         periodic_y=band >= half, body_radius=0.5 * D)
    x = result.snapshots[-1][1]["x"]
    if band < half:  # the points a band's edge circle could touch, across the periodic edge
        x = np.vstack([x, x + [0.0, 2 * half], x - [0.0, 2 * half]])
    return largest_empty_circle(x, region, dx).radius / dx


def inlet_velocity_mean(result: RunResult, start: float) -> float | None:
    """The inlet zone particles' mean velocity into the domain over U, averaged over the
    outputs from ``start``: the free stream the body saw. A non-reflecting inlet lets it
    drift below 1 by the drag's pressure drop (``docs/boundaries.md``, "Relaxed inflow")."""
    u_inf = reference_state(result.case)["u"]
    values = [zone["mean_normal_velocity"] / u_inf
              for row, core in zip(result.diagnostics, result.core_diagnostics, strict=True)
              if row["t"] >= start
              for zone in core["zones"]
              if zone["kind"] == "inflow" and math.isfinite(zone.get("mean_normal_velocity",
                                                                     math.nan))]
    return float(np.mean(values)) if values else None


def summarize(result: RunResult) -> dict[str, Any]:
    case = result.case
    params: CylinderParams = case.setup
    ref = reference_state(case)
    body = particles(case)
    history = force_history(result)
    figures: dict[str, Any] = {
        "cd_mean": None, "cd_pressure": None, "cd_repulsion": None, "cd_viscous": None,
        "cd_artificial": None,
        "cl_mean": None, "cl_rms": None, "recirculation_length": None,
        "separation_angle_deg": None, "cp_theta": [], "cp_rms_mean": None,
        "p_inf": None, "n_average_samples": 0,
    }
    t_end = history["t"][-1] if history["t"].size else 0.0
    start = params.average_from
    if t_end > start:
        figures.update(window_mean(result, start))
        recent = history["t"] > start
        figures["cl_rms"] = float(np.sqrt(np.mean(history["cl"][recent] ** 2)))
        samples = _samples(result, start)
        figures.update(_surface_figures(samples, case, ref))
    figures.update(shedding_figures(history, start))
    change = measures.steady_change(history["t"], history["cd"], params.steady_span,
                                    params.steady_span / STEADY_WINDOWS)
    worst, past, closest = inside_body(result)
    last = result.core_diagnostics[-1] if result.core_diagnostics else {"zones": []}
    figures.update(
        steady=bool(change is not None and change < params.steady_tolerance
                    and not result.failed),
        steady_change=change,
        particles_inside_body=worst,
        largest_hole_dx=wake_hole(result),
        particles_past_wall_ring=past,
        min_fluid_radius=closest,
        mass_budget_error=mass_budget(result),
        inlet_velocity_mean=inlet_velocity_mean(result, start),
        cd_history=np.column_stack([history["t"], history["cd"], history["cl"]]).tolist(),
        zones=[{"name": z["name"], "kind": z["kind"], **{key: z[key] for key in ZONE_COUNTS}}
               for z in last["zones"]],
        boundaries=params.boundaries,
        reynolds=ref["Re"], mach=params.mach,
        rho_inf=ref["rho"], u_inf=ref["u"], p_ref=ref["p"], a_inf=ref["a"],
        dx=lattice_spacing(params), h=smoothing_length(params), zone_length=zone_length(params),
        n_fluid_initial=body.n_fluid, n_wall=body.n_wall, time_unit=time_unit(case),
        average_from=start,
    )
    return figures


def _surface_figures(samples: list[dict[str, Any]], case: Any,
                     ref: dict[str, float]) -> dict[str, Any]:
    if not samples:
        return {}
    R = 0.5 * case.setup.diameter
    p_inf = float(np.nanmean([s["p_face"] for s in samples]))
    cp = np.array([measures.pressure_coefficient(s["p_surface"], p_inf, ref["rho"], ref["u"])
                   for s in samples])
    theta = np.arange(0.0, 180.0 + 1e-9, THETA_STEP)
    table = _cp_table(theta, cp)
    cp_quadratic = np.array([measures.pressure_coefficient(s["p_surface_quadratic"], p_inf,
                                                           ref["rho"], ref["u"])
                             for s in samples if "p_surface_quadratic" in s])
    u_line = np.nanmean([s["u_centreline"] for s in samples], axis=0)
    line_x = np.arange(R, R + CENTRELINE_LENGTH * case.setup.diameter,
                       0.25 * lattice_spacing(case.setup))
    length = measures.recirculation_length(line_x, u_line, R)
    u_t = np.nanmean([s["u_tangential"] for s in samples], axis=0)
    separation = measures.separation_angle(theta, u_t)
    traction = _traction_figures([s for s in samples if "p_traction" in s], theta,
                                 p_inf, ref)
    upper = np.array([s["p_upper"] for s in samples]).mean(axis=0)
    lower = np.array([s["p_lower"] for s in samples]).mean(axis=0)
    return {
        "cp_theta": table,
        # where the MLS found no fluid within the wall's support at some output (its mean is
        # then none): a fluid standing off the wall, e.g. a wall finer than the fluid at it
        "cp_theta_unread_deg": [row[0] for row in table if not math.isfinite(row[1])],
        "cp_theta_quadratic": _cp_table(theta, cp_quadratic) if cp_quadratic.size else [],
        "cp_rms_mean": float(np.mean([row[2] for row in table])),
        "cp_asymmetry_max": float(np.nanmax(np.abs(upper - lower))
                                  / (0.5 * ref["rho"] * ref["u"] ** 2)),
        "p_inf": p_inf,
        "recirculation_length": None if length is None else length / case.setup.diameter,
        "separation_angle_deg": separation,
        "n_average_samples": len(samples),
        **traction,
        "centreline_u": np.column_stack([line_x, u_line]).tolist()[:: 4],
    }


def _traction_figures(samples: list[dict[str, Any]], theta: np.ndarray, p_inf: float,
                      ref: dict[str, float]) -> dict[str, Any]:
    """cp(theta) and the separation angle from the force on the wall particles:
    ``cp_theta_traction`` ([theta, cp_mean, cp_rms] every 5 degrees) with p_inf as for
    ``cp_theta``, and ``separation_angle_shear_deg`` where the mean wall shear changes
    sign (the reference's definition)."""
    if not samples:
        return {"cp_theta_traction": [], "separation_angle_shear_deg": None}
    cp = np.array([measures.pressure_coefficient(s["p_traction"] + ref["p"], p_inf,
                                                 ref["rho"], ref["u"]) for s in samples])
    shear = np.mean([s["shear"] for s in samples], axis=0)
    return {"cp_theta_traction": _cp_table(theta, cp),
            "separation_angle_shear_deg": measures.separation_angle(theta, shear)}


def _cp_table(theta: np.ndarray, cp: np.ndarray) -> list[list[float]]:
    """[theta, time mean, RMS deviation] every REPORT_STEP degrees of cp samples (outputs x
    theta)."""
    cp_mean, cp_rms = cp.mean(axis=0), cp.std(axis=0)
    every = round(REPORT_STEP / THETA_STEP)
    return [[float(theta[k]), float(cp_mean[k]), float(cp_rms[k])]
            for k in range(0, len(theta), every)]
