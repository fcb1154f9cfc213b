"""How well the surface-pressure diagnostics read a known pressure field, by spacing.

The Re = 40 cylinder's particles (``cases/cylinder_re40_shifting.toml`` at each spacing) at
rest, given a pressure field whose surface value is known, and read back by the three
estimators the summary carries:

- ``cp_theta``: first-order (linear) MLS of the fluid pressure at the surface, the issue's;
- ``cp_theta_quadratic``: the same with a quadratic basis;
- ``cp_theta_traction``: the normal force on the wall particles per unit length, from one
  solver step (``boundary/wall_force.rs``; the pair forces of the fluid within 2 h).

Fields (cp = (p - p_ref) / (0.5 rho U^2)):

- ``potential``: the potential flow's, 2 R^2 cos(2 phi) / r^2 - R^4 / r^4 (1 - 4 sin^2 theta
  on the surface), steep and curved normal to the wall like the real flow's outside its
  boundary layer;
- ``reference_rays``: the reference's cp(theta) (``../shared/reference/cylinder_re40_w8``)
  held constant along rays from the centre (no normal gradient).

The deviation from the surface value is each estimator's own error on a smooth field without
noise, on this layout. (The wall particles' pressure is the wall model's in both, as in a
run: the core sets their internal energy to the Shepard average of the fluid's before the
forces, so the field's values inside the body are not used.) Writes
``surface_estimators.json`` next to this file, or into ``--out-dir``.

Usage (from the repository root)::

    python validation/cylinder_re40/surface_estimators.py [--spacings 0.11 0.075 0.05]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path

import numpy as np
from throughflow import _core
from throughflow.analysis import cylinder as measures
from throughflow.case import case_from_dict, load_case
from throughflow.runner import new_simulation
from throughflow.setups.cylinder import lattice_spacing, reference_state, smoothing_length

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CASE = ROOT / "cases" / "cylinder_re40_shifting.toml"
REFERENCE = ROOT.parent / "shared" / "reference" / "cylinder_re40_w8" / "cp_theta.csv"
THETA = np.arange(0.0, 181.0, 5.0)


def reference_cp() -> tuple[np.ndarray, np.ndarray]:
    with REFERENCE.open() as f:
        rows = list(csv.DictReader(f))
    return (np.array([float(r["theta_deg"]) for r in rows]),
            np.array([float(r["cp_inletavg"]) for r in rows]))


def field_cp(name: str, x: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """cp at the particles ``x`` and on the surface at THETA for the field ``name``."""
    theta = np.degrees(np.arctan2(np.abs(x[:, 1]), -x[:, 0]))
    if name == "potential":
        r2 = np.maximum((x**2).sum(axis=1), radius**2)  # finite inside the body (unused there)
        cos2 = np.cos(2.0 * np.radians(theta))
        return (2.0 * radius**2 * cos2 / r2 - radius**4 / r2**2,
                1.0 - 4.0 * np.sin(np.radians(THETA)) ** 2)
    if name == "reference_rays":
        th, cp = reference_cp()
        return np.interp(theta, th, cp), np.interp(THETA, th, cp)
    raise ValueError(name)


def read_back(spacing: float, field: str) -> dict:
    tables = load_case(CASE).to_dict()
    tables["setup"]["spacing_ratio"] = spacing
    # one evaluation: the wall force read back is that of the given state, not of a
    # predicted half step
    tables["time_step"] = {**tables.get("time_step", {}), "scheme": "one_evaluation"}
    case = case_from_dict(tables)
    ref = reference_state(case)
    q = 0.5 * ref["rho"] * ref["u"] ** 2
    radius = 0.5 * case.setup.diameter
    initial = case.setup_spec.make_initial(case)
    cp_particles, exact = field_cp(field, initial.x, radius)
    p = ref["p"] + q * cp_particles
    initial.v[:] = 0.0
    initial.e[:] = p / ((case.gas.gamma - 1.0) * initial.rho)

    fluid = initial.kind == _core.kind_codes()["fluid"]
    h = smoothing_length(case.setup)
    half = 0.5 * case.setup.width * case.setup.diameter
    surface = measures.surface_points(radius, THETA)
    read: dict[str, np.ndarray] = {}
    for key, order in (("cp_theta", 1), ("cp_theta_quadratic", 2)):
        fit = measures.PointInterpolator(initial.x[fluid], h, (-half, half), order=order)
        read[key] = (fit(surface, p[fluid]) - ref["p"]) / q

    # the wall force of one step of 1e-9 D/U from rest (the fluid has not moved)
    sim = new_simulation(case, initial, 1)
    sim.advance(1e-9, 1)
    forces = sim.wall_particle_forces()
    arrays = sim.arrays()
    ids = np.asarray(arrays["id"])
    by_id = np.argsort(ids)
    at = by_id[np.searchsorted(ids, forces["id"], sorter=by_id)]
    dx = lattice_spacing(case.setup)
    width = math.degrees(dx / (radius - 0.5 * dx))  # as the summary's (cylinder_measures)
    normal, _ = measures.surface_traction(np.asarray(arrays["x"])[at][:, :2],
                                          forces["pressure"], THETA, width, radius)
    read["cp_theta_traction"] = -normal / q  # the wall force's gauge is p_ref

    out = {"spacing_ratio": spacing, "field": field, "theta": THETA.tolist(),
           "exact": exact.tolist()}
    for key, cp in read.items():
        deviation = np.abs(cp - exact)
        out[key] = {"cp": cp.tolist(), "max_deviation": float(np.nanmax(deviation)),
                    "at_theta": float(THETA[np.nanargmax(deviation)]),
                    "mean_deviation": float(np.nanmean(deviation))}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spacings", type=float, nargs="+", default=[0.11, 0.075, 0.05])
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args()
    rows = [read_back(s, f) for f in ("potential", "reference_rays") for s in args.spacings]
    print(f"{'field':>15} {'dx/D':>6} | max (mean) deviation from the surface value")
    print(f"{'':>15} {'':>6} | {'linear MLS':>18} {'quadratic MLS':>18} {'wall traction':>18}")
    for row in rows:
        cells = [f"{row[k]['max_deviation']:.3f} ({row[k]['mean_deviation']:.3f})"
                 for k in ("cp_theta", "cp_theta_quadratic", "cp_theta_traction")]
        print(f"{row['field']:>15} {row['spacing_ratio']:>6} | "
              + " ".join(f"{c:>18}" for c in cells))
    args.out_dir.mkdir(parents=True, exist_ok=True)
    path = args.out_dir / "surface_estimators.json"
    path.write_text(json.dumps({"what": __doc__.split("\n\n")[0], "rows": rows}, indent=1))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
