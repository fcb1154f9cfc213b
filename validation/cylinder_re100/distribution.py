"""How evenly a run's fluid particles are spread, snapshot by snapshot: the closest pair of
fluid particles over their mean h and the pairs closer than 0.05 h, as the core's
``diagnostics.csv`` columns ``closest_fluid_pair_h`` and ``close_fluid_pairs`` define them
(``crates/core/src/simulation/distribution.rs``), for run folders written before those
columns existed.

Usage (from the repository root)::

    python validation/cylinder_re100/distribution.py LABEL=RUN_DIR [...] --out FILE.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree
from throughflow.io.run_dir import load_run

# The core's CLOSE_PAIR_IN_H (throughflow._core.CLOSE_PAIR_IN_H).
CLOSE_PAIR_IN_H = 0.05
FLUID = 0  # the fluid's kind code


def spread(x: np.ndarray, h: np.ndarray, period_y: float | None) -> tuple[float, int]:
    """(closest fluid pair over mean h, pairs closer than CLOSE_PAIR_IN_H mean h)."""
    points = x.copy()
    box = None
    if period_y is not None:  # cKDTree's periodic box: y only (x is not periodic)
        span_x = np.ptp(points[:, 0]) + 1.0
        points[:, 0] -= points[:, 0].min()
        # mod of a tiny negative y rounds to the period itself, outside the box
        points[:, 1] = np.minimum(np.mod(points[:, 1], period_y), np.nextafter(period_y, 0))
        box = [10.0 * span_x, period_y]
    tree = cKDTree(points, boxsize=box)
    pairs = tree.query_pairs(CLOSE_PAIR_IN_H * h.max(), output_type="ndarray")
    distance, nearest = tree.query(points, k=2)
    mean_h = 0.5 * (h[pairs[:, 0]] + h[pairs[:, 1]]) if len(pairs) else np.array([])
    gap = (tree.data[pairs[:, 0]] - tree.data[pairs[:, 1]]) if len(pairs) else np.zeros((0, 2))
    if box is not None and len(pairs):
        gap[:, 1] -= period_y * np.round(gap[:, 1] / period_y)
    close = int(np.sum(np.hypot(gap[:, 0], gap[:, 1]) < CLOSE_PAIR_IN_H * mean_h))
    # the closest pair over mean h: each particle's nearest neighbour is a good enough
    # candidate (h varies slowly), taken over the pair's mean h
    j = nearest[:, 1]
    closest = float(np.min(distance[:, 1] / (0.5 * (h + h[j]))))
    return closest, close


def study(label: str, folder: Path) -> dict:
    run = load_run(folder)
    width = run.case["setup"]["width"] * run.case["setup"]["diameter"]
    rows = []
    for index in range(len(run.snapshots)):
        snap = run.snapshot(index)
        fluid = snap.arrays["kind"] == FLUID
        closest, close = spread(snap.arrays["x"][fluid], snap.arrays["h"][fluid], width)
        rows.append({"t": snap.time, "fluid": int(fluid.sum()), "closest_fluid_pair_h": closest,
                     "close_fluid_pairs": close})
    return {"label": label, "run": str(folder), "snapshots": rows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    results = []
    for item in args.runs:
        label, _, folder = item.partition("=")
        if not folder:
            raise SystemExit(f"'{item}': give LABEL=RUN_DIR")
        results.append(study(label, Path(folder)))
    for result in results:
        print(f"== {result['label']}: {result['run']}")
        for row in result["snapshots"]:
            print(f"   t = {row['t']:6.1f}: closest pair {row['closest_fluid_pair_h']:.4f} h, "
                  f"{row['close_fluid_pairs']:4d} pairs under {CLOSE_PAIR_IN_H} h "
                  f"({row['fluid']} fluid)")
    if args.out is not None:
        args.out.write_text(json.dumps({"what": __doc__.split("\n\n")[0],
                                        "runs": results}, indent=1) + "\n")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
