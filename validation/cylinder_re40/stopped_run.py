"""The cylinder summary of a stopped run, over a window chosen afterwards.

A run stopped before ``time.end`` (SIGINT, SIGTERM, a crash) keeps a record of every output
under ``DIR/checkpoints/records`` for its restart. This script feeds those records to the
set-up's own ``summarize`` (the code that writes ``summary.json`` at the end of a run;
``throughflow summarize RUN`` prints the same), with ``setup.average_from`` and
``setup.steady_span`` set here, and prints the figures against
the reference (``run.py``'s ``compare``), and the time-mean cp the fluid particles carry in
the first layers off the wall (``near_wall_cp``). With ``--out`` it writes them as JSON:
the figures, the cp tables and their deviations from the reference, the layers.

Usage (from the repository root)::

    python validation/cylinder_re40/stopped_run.py runs/s28/morris005_pressure \\
        --average-from 12 --steady-span 20 --out OUT.json
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from throughflow.stopped import NotStopped, result_from_records

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from run import compare, reference  # noqa: E402  (this folder's comparison with the reference)

SCALARS = ("cd_mean", "cd_pressure", "cd_repulsion", "cd_viscous", "cl_mean", "cl_rms",
           "recirculation_length", "separation_angle_deg", "separation_angle_shear_deg",
           "cp_rms_mean", "steady", "steady_change", "particles_inside_body",
           "particles_past_wall_ring", "largest_hole_dx", "mass_budget_error",
           "n_average_samples", "average_from")


def inflow_face_pressure(x: np.ndarray, p: np.ndarray, face: float, dx: float) -> float:
    """Mean pressure of the fluid within two spacings downstream of the inflow face: p_inf of
    one snapshot, as the reference's cp_inletavg takes the inflow face's mean."""
    return float(p[(x[:, 0] >= face) & (x[:, 0] < face + 2.0 * dx)].mean())


def near_wall_cp(result: Any, theta_deg: tuple[float, ...] = (0, 30, 60, 90, 120, 150, 180),
                 layers: int = 4, half_width_deg: float = 4.0) -> dict[str, Any]:
    """The time-mean cp of the fluid particles by distance from the surface, in layers of
    one spacing, within ``half_width_deg`` of each theta (both halves), over the window:
    what the particles themselves carry next to the wall, before any estimator."""
    from throughflow.setups.base import kind_codes
    from throughflow.setups.cylinder import lattice_spacing, reference_state

    case = result.case
    params = case.setup
    ref = reference_state(case)
    q = 0.5 * ref["rho"] * ref["u"] ** 2
    radius, dx = 0.5 * params.diameter, lattice_spacing(params)
    face = params.inflow_x * params.diameter
    sums = np.zeros((len(theta_deg), layers))
    counts = np.zeros_like(sums)
    faces = []
    for t, fields in result.snapshots:
        if t < params.average_from - 1e-9:
            continue
        fluid = fields["kind"] == kind_codes()["fluid"]
        x, p = fields["x"][fluid][:, :2], fields["p"][fluid]
        faces.append(inflow_face_pressure(x, p, face, dx))
        layer = np.floor((np.hypot(x[:, 0], x[:, 1]) - radius) / dx).astype(int)
        theta = np.degrees(np.arctan2(np.abs(x[:, 1]), -x[:, 0]))
        for i, centre in enumerate(theta_deg):
            near = (np.abs(theta - centre) < half_width_deg) & (layer >= 0) & (layer < layers)
            np.add.at(sums[i], layer[near], p[near])
            np.add.at(counts[i], layer[near], 1)
    mean = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    cp = (mean - np.mean(faces)) / q
    return {"theta_deg": list(theta_deg), "layers_dx": [[k, k + 1] for k in range(layers)],
            "cp": cp.tolist(), "samples": counts.tolist()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--average-from", type=float, required=True, help="D/U")
    parser.add_argument("--steady-span", type=float, default=20.0, help="D/U")
    parser.add_argument("--until", type=float, default=None, help="last output used, D/U")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    try:
        result = result_from_records(args.run_dir, args.average_from, args.steady_span,
                                     args.until)
    except NotStopped as error:
        raise SystemExit(str(error)) from None
    summary = result.case.setup_spec.summarize(result)
    figures: dict[str, Any] = {key: summary.get(key) for key in SCALARS}
    figures["t_last_output"] = result.time
    compared = compare(summary, reference())
    for key, value in figures.items():
        print(f"{key:>28}: {value}")
    for name in ("cp", "cp_quadratic", "cp_traction"):
        if name in compared:
            c = compared[name]
            print(f"{name:>28}: max deviation {c['max_abs_deviation']:.3f} at "
                  f"{c['at_theta']:.0f} deg, mean {c['mean_abs_deviation']:.3f}")
    layers = near_wall_cp(result)
    ref = reference()
    print("near-wall particles' cp by layer (dx off the surface), against the reference's "
          "surface cp")
    for theta, row in zip(layers["theta_deg"], layers["cp"], strict=True):
        surface = float(np.interp(theta, ref["theta"], ref["cp"]))
        print(f"{theta:5.0f} deg: " + " ".join(f"{v:7.3f}" for v in row)
              + f"   reference {surface:.3f}")
    if args.out is not None:
        out = {"run": str(args.run_dir), "figures": figures, "against_reference": compared,
               "near_wall_cp": layers,
               **{key: summary.get(key)
                  for key in ("cp_theta", "cp_theta_quadratic", "cp_theta_traction")}}
        args.out.write_text(json.dumps(out, indent=1, default=float) + "\n")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
