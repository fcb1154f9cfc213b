"""Re = 40: the flow along the front stagnation line, against the reference and Bernoulli.

Upstream of the body, on y = 0, the flow is steady and inviscid until the last few tenths of
a diameter, so there cp = 1 - (u / U)^2. Closer in, the viscous term adds to the pressure:
along y = 0 (where v = 0) the x-momentum integrates from the inflow to the wall into

    cp_wall = 1 + (2 / Re) * integral of laplacian(u) dx   (D = U = 1),

so the reference's 1.184 at the stagnation point is 1 from the stream's dynamic pressure and
0.184 from the viscous term. This script bins the fluid particles of a run's snapshots that lie
within 0.6 spacings of y = 0 by x, and prints their time-mean u and cp beside the reference's u
(``u_centreline.csv``), 1 - u^2 from either, and the reference's surface cp: where cp follows
its own 1 - u^2, the pressure is consistent with the flow and any deficit is in the flow;
where it leaves it, the viscous term is at work.

Usage (from the repository root)::

    python validation/cylinder_re40/stagnation_line.py graded_y_0025=runs/s13/graded_y_0025 \\
        --out validation/cylinder_re40/stagnation_line.json
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from throughflow.case import case_from_dict
from throughflow.io.run_dir import load_run
from throughflow.provenance import git_revision
from throughflow.setups.base import kind_codes
from throughflow.setups.cylinder import lattice_spacing, reference_state

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from run import REFERENCE, reference  # noqa: E402  (this folder's reference reader)
from stopped_run import inflow_face_pressure  # noqa: E402
from wall_density import labelled_run  # noqa: E402

# Bin edges along y = 0 (x in D): coarse far upstream, fine near the surface at x = -0.5.
EDGES = (-4.0, -3.0, -2.0, -1.5, -1.2, -1.0, -0.9, -0.8, -0.7, -0.65, -0.6, -0.57, -0.54,
         -0.52, -0.5)
ON_AXIS = 0.6  # spacings: the particles taken as on y = 0


def reference_u(folder: Path = REFERENCE) -> np.ndarray:
    """The reference's centreline u as rows of (x, u)."""
    with open(folder / "u_centreline.csv", newline="") as handle:
        return np.array([[float(row["x"]), float(row["u"])] for row in csv.DictReader(handle)])


def stagnation_line(run_dir: Path, start: float) -> dict[str, Any]:
    """Time-mean u and cp of the fluid on y = 0 in the bins of EDGES, snapshots at t >= start."""
    run = load_run(run_dir)
    case = case_from_dict(run.case)
    ref = reference_state(case)
    dx, q = lattice_spacing(case.setup), 0.5 * ref["rho"] * ref["u"] ** 2
    face = case.setup.inflow_x * case.setup.diameter
    edges = np.array(EDGES)
    sums_u, sums_cp, counts = (np.zeros(len(edges) - 1) for _ in range(3))
    times = []
    for index in range(len(run.snapshots)):
        snap = run.snapshot(index)
        if snap.time < start - 1e-9:
            continue
        times.append(snap.time)
        fluid = snap["kind"] == kind_codes()["fluid"]
        x, p, u = snap["x"][fluid], snap["p"][fluid], snap["v"][fluid][:, 0]
        p_inf = inflow_face_pressure(x, p, face, dx)
        on_axis = np.abs(x[:, 1]) < ON_AXIS * dx
        bins = np.digitize(x[on_axis, 0], edges) - 1
        keep = (bins >= 0) & (bins < len(counts))
        np.add.at(sums_u, bins[keep], u[on_axis][keep])
        np.add.at(sums_cp, bins[keep], (p[on_axis][keep] - p_inf) / q)
        np.add.at(counts, bins[keep], 1)
    if not times:
        raise SystemExit(f"{run_dir}: no snapshot at t >= {start:g}")
    ref = reference_u()
    rows = []
    for i in range(len(counts)):
        centre = 0.5 * (edges[i] + edges[i + 1])
        u_ref = float(np.interp(centre, ref[:, 0], ref[:, 1]))
        u, cp = (sums_u[i] / counts[i], sums_cp[i] / counts[i]) if counts[i] else (None, None)
        rows.append({"x": centre, "samples": int(counts[i]), "u": u, "u_reference": u_ref,
                     "cp": cp, "bernoulli": None if u is None else 1.0 - u * u,
                     "bernoulli_reference": 1.0 - u_ref * u_ref})
    return {"snapshot_times": times, "rows": rows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=RUN_DIR, finished runs with snapshots")
    parser.add_argument("--average-from", type=float, default=None,
                        help="first snapshot time used (default: the case's setup.average_from)")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    ref = reference()
    surface = float(ref["cp"][np.argmin(np.abs(ref["theta"]))])
    out = {"what": __doc__.split("\n\n")[0], "reference_cp_front_stagnation": surface,
           "runs": [], "git": git_revision(HERE.parents[1])}
    for spec in args.runs:
        label, folder = labelled_run(spec)
        start = args.average_from
        if start is None:
            start = case_from_dict(load_run(folder).case).setup.average_from
        line = stagnation_line(folder, start)
        out["runs"].append({"label": label, "run": str(folder), **line})
        times = ", ".join(f"{t:g}" for t in line["snapshot_times"])
        print(f"== {label}: {folder} (snapshots at t = {times})")
        print("      x  samples      u  u_ref      cp  1-u^2  1-u_ref^2")
        for row in line["rows"]:
            if row["samples"]:
                print(f"  {row['x']:6.3f}  {row['samples']:7d}  {row['u']:.3f}"
                      f"  {row['u_reference']:.3f}  {row['cp']:6.3f}  {row['bernoulli']:.3f}"
                      f"  {row['bernoulli_reference']:.3f}")
    if args.out:
        args.out.write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
