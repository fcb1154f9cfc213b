"""Re = 40: does a grading of the rings at the wall (``setup.wall_spacing_ratio``) last?

The fluid particles are Lagrangian: the fine rings laid at the wall are carried round the
body and into the wake, and the fluid that takes their place comes from upstream at the
lattice's spacing. For each run (``LABEL=RUN``) and each snapshot, in three bands of theta
from the front (the front, the shoulder, the rear), this counts the fluid particles within
``--depth`` of the surface and the mean distance of the closest five from it, in the
wall's spacing, and plots both against time.

Usage (from the repository root)::

    python validation/cylinder_re40/wall_grading_washout.py wall0.025=runs/s45/wall0.025 \\
        --out validation/cylinder_re40/wall_grading_washout.json \\
        --plot validation/cylinder_re40/wall_grading_washout.png
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from throughflow import plots
from throughflow.case import case_from_dict
from throughflow.io.snapshots import load_snapshot
from throughflow.provenance import git_revision
from throughflow.setups.base import kind_codes
from throughflow.setups.cylinder import wall_spacing

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from wall_density import labelled_runs  # noqa: E402  (this folder's LABEL=RUN parsing)

BANDS_DEG = ((0.0, 60.0, "front"), (60.0, 110.0, "shoulder"), (110.0, 180.01, "rear"))
CLOSEST = 5  # the first layer: the mean distance of this many closest particles per band


def arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="LABEL=RUN", help="runs with snapshots")
    parser.add_argument("--depth", type=float, default=0.1,
                        help="count the fluid within this distance of the surface, in D")
    parser.add_argument("--out", type=Path, default=HERE / "wall_grading_washout.json")
    parser.add_argument("--plot", type=Path, help="a PNG of both against time")
    return parser.parse_args()


def near_wall_history(run: Any, depth: float) -> dict[str, Any]:
    """Per snapshot and band: the fluid within ``depth`` D of the surface and how far the
    closest CLOSEST sit off it, in wall spacings."""
    params = case_from_dict(run.case).setup
    radius, dw = 0.5 * params.diameter, wall_spacing(params)
    fluid = kind_codes()["fluid"]
    times, counts, first = [], {b[2]: [] for b in BANDS_DEG}, {b[2]: [] for b in BANDS_DEG}
    for path in run.snapshots:
        snap = load_snapshot(path, ("x", "kind"))
        x = snap["x"][snap["kind"] == fluid]
        r = np.hypot(x[:, 0], x[:, 1])
        gap = r - radius
        theta = np.degrees(np.arccos(np.clip(-x[:, 0] / np.maximum(r, 1e-300), -1.0, 1.0)))
        times.append(float(snap.time))
        for lo, hi, name in BANDS_DEG:
            band = (theta >= lo) & (theta < hi)
            counts[name].append(int(np.count_nonzero(band & (gap < depth))))
            first[name].append(float(np.sort(gap[band])[:CLOSEST].mean() / dw))
    return {"wall_spacing": dw, "depth": depth, "times": times,
            "particles_within_depth": counts, "first_layer_wall_spacings": first}


def main() -> None:
    args = arguments()
    rows = []
    for label, folder, run in labelled_runs(args.runs):
        row = {"label": label, "run": str(folder), **near_wall_history(run, args.depth)}
        rows.append(row)
        print(f"== {label}: wall spacing {row['wall_spacing']:g} D; fluid within "
              f"{args.depth:g} D of the surface / first layer's distance (wall spacings)")
        print(f"{'t':>7}" + "".join(f"{name:>20}" for _, _, name in BANDS_DEG))
        for k, t in enumerate(row["times"]):
            cells = "".join(f"{row['particles_within_depth'][n][k]:>12d} / "
                            f"{row['first_layer_wall_spacings'][n][k]:>5.2f}"
                            for _, _, n in BANDS_DEG)
            print(f"{t:>7.2f}{cells}")
    out = {"what": "Re = 40: the fluid at the wall over time, graded rings against the lattice's "
                   "inflow", "runs": rows, "git": git_revision(HERE.parents[1])}
    args.out.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", args.out)
    if args.plot:
        fig, axes = plots.new_figure(1, 2, width=11, height=4)
        for row in rows:
            for k, (_, _, name) in enumerate(BANDS_DEG):
                style = {"color": f"C{k}", "ls": ("-", "--", ":")[rows.index(row) % 3]}
                axes[0, 0].plot(row["times"], row["particles_within_depth"][name],
                                label=f"{row['label']}, {name}", **style)
                axes[0, 1].plot(row["times"], row["first_layer_wall_spacings"][name], **style)
        axes[0, 0].set_ylabel(f"fluid particles within {args.depth:g} D of the surface")
        axes[0, 1].set_ylabel(f"mean distance of the closest {CLOSEST}\n(wall spacings)")
        for ax in axes[0]:
            ax.set_xlabel("t U / D")
            ax.grid(True, lw=0.3)
        axes[0, 0].legend(fontsize=8)
        fig.suptitle("Rings graded at the wall: front 0-60, shoulder 60-110, rear 110-180 deg",
                     fontsize=10)
        print("wrote", plots.save(fig, args.plot))


if __name__ == "__main__":
    main()
