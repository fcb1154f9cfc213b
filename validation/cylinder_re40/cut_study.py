"""Re = 40: issue 5's cut of ``cp_rms_mean`` (non-reflecting against prescribed) by spacing
and kernel, from finished pairs of runs that differ only in ``setup.boundaries``.

Each argument names one run as ``DX:KERNEL:BOUNDARIES=RUN_DIR`` (BOUNDARIES ``giles`` or
``prescribed``), or ``DX:KERNEL:giles=stored`` for the cubic-spline 0.05 D Giles run kept
in ``pressure_form_005.json`` (window 12-32). For every (DX, KERNEL) with both set-ups the
script prints and stores the two runs' figures, the cut (the prescribed run's
``cp_rms_mean`` over the Giles run's) and the smallest cut over theta, and plots cp_rms
against theta for each pair.

Usage (from the repository root)::

    python validation/cylinder_re40/cut_study.py \\
        0.11:cubic_spline:giles=runs/s34/cut/cubic_spline_0.11_giles \\
        0.11:cubic_spline:prescribed=runs/s34/cut/cubic_spline_0.11_prescribed \\
        0.05:cubic_spline:giles=stored ... --out validation/cylinder_re40/cut_study.json

Writes the JSON given by ``--out`` and a PNG of the same name.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
from throughflow import plots
from throughflow.provenance import git_revision

HERE = Path(__file__).resolve().parent
STORED = HERE / "pressure_form_005.json"
STORED_WINDOW = "12-32"
BOUNDARIES = ("giles", "prescribed")
TARGET_CUT = 5.0  # issue 5: the non-reflecting set-up cuts cp_rms_mean at least 5x


def run_figures(folder: Path, average_from: float) -> dict[str, Any]:
    """The figures of one finished run's summary, and Cd's spread over its window."""
    summary = json.loads((folder / "summary.json").read_text())
    history = np.array(summary["cd_history"], dtype=float)
    window = history[history[:, 0] >= average_from, 1]
    return {"run": str(folder), "cd_mean": summary["cd_mean"],
            "recirculation_length": summary["recirculation_length"],
            "separation_angle_deg": summary["separation_angle_deg"],
            "cp_rms_mean": summary["cp_rms_mean"], "cp_theta": summary["cp_theta"],
            "cd_std": float(window.std()), "steady_change": summary["steady_change"],
            "close_fluid_pairs_max": summary.get("close_fluid_pairs_max"),
            "wall_seconds": summary["wall_seconds"], "n_particles": summary["n_particles"]}


def stored_figures() -> dict[str, Any]:
    """The cubic-spline 0.05 D Giles run, as ``pressure_form_005.json`` keeps it."""
    window = json.loads(STORED.read_text())["windows"][STORED_WINDOW]
    figures = window["figures"]
    return {"run": f"{window['run']} (stored in {STORED.name}, window {STORED_WINDOW})",
            "cd_mean": figures["cd_mean"], "recirculation_length": figures["recirculation_length"],
            "separation_angle_deg": figures["separation_angle_deg"],
            "cp_rms_mean": figures["cp_rms_mean"], "cp_theta": window["cp_theta"],
            "cd_std": None, "steady_change": figures["steady_change"],
            "close_fluid_pairs_max": None, "wall_seconds": None, "n_particles": None}


def parse(item: str) -> tuple[tuple[float, str], str, str]:
    spec, _, folder = item.partition("=")
    parts = spec.split(":")
    if len(parts) != 3 or not folder or parts[2] not in BOUNDARIES:
        raise SystemExit(f"'{item}': give DX:KERNEL:BOUNDARIES=RUN_DIR, BOUNDARIES one of "
                         f"{BOUNDARIES}")
    return (float(parts[0]), parts[1]), parts[2], folder


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="DX:KERNEL:BOUNDARIES=RUN_DIR (or =stored)")
    parser.add_argument("--average-from", type=float, default=12.0,
                        help="start of the window over which Cd's spread is taken")
    parser.add_argument("--out", type=Path, required=True, help="the JSON to write")
    args = parser.parse_args()
    pairs: dict[tuple[float, str], dict[str, Any]] = {}
    for item in args.runs:
        key, boundaries, folder = parse(item)
        figures = (stored_figures() if folder == "stored"
                   else run_figures(Path(folder), args.average_from))
        pairs.setdefault(key, {})[boundaries] = figures
    rows = []
    for (dx, kernel), pair in sorted(pairs.items(), key=lambda kv: (-kv[0][0], kv[0][1])):
        if set(pair) != set(BOUNDARIES):
            raise SystemExit(f"dx {dx:g}, {kernel}: give both a giles and a prescribed run")
        giles, prescribed = pair["giles"], pair["prescribed"]
        by_theta = np.array(prescribed["cp_theta"])[:, 2] / np.array(giles["cp_theta"])[:, 2]
        thetas = np.array(giles["cp_theta"])[:, 0]
        cut = prescribed["cp_rms_mean"] / giles["cp_rms_mean"]
        rows.append({"dx": dx, "kernel": kernel, "cut": cut, "cut_met": cut >= TARGET_CUT,
                     "cut_smallest_over_theta": float(by_theta.min()),
                     "cut_smallest_at_deg": float(thetas[by_theta.argmin()]),
                     "giles": giles, "prescribed": prescribed})
        print(f"dx {dx:5.3f} D, {kernel:12s}: cp_rms_mean Giles {giles['cp_rms_mean']:.3f}, "
              f"prescribed {prescribed['cp_rms_mean']:.3f}: cut {cut:.2f}x "
              f"({'met' if cut >= TARGET_CUT else 'not met'}), smallest over theta "
              f"{by_theta.min():.2f}x at {thetas[by_theta.argmin()]:g} deg; "
              f"Cd {giles['cd_mean']:.3f} / {prescribed['cd_mean']:.3f}, "
              f"L/D {giles['recirculation_length']:.3f} / {prescribed['recirculation_length']:.3f}")
    out = {"what": "Re = 40: cp_rms_mean of the prescribed set-up over the Giles one (issue 5's "
                   f"cut, target >= {TARGET_CUT:g}x), by spacing and kernel",
           "target_cut": TARGET_CUT, "rows": rows, "git": git_revision(HERE.parents[1])}
    args.out.write_text(json.dumps(out, indent=1, allow_nan=False) + "\n")

    ncols = min(2, len(rows))  # one spacing a row, the kernels side by side
    nrows = -(-len(rows) // ncols)
    fig, axes = plots.new_figure(nrows, ncols, width=4.2 * ncols, height=2.8 * nrows)
    for ax, row in zip(axes.flat, rows, strict=False):  # an odd count leaves a panel empty
        for boundaries, style in (("giles", "-"), ("prescribed", "--")):
            table = np.array(row[boundaries]["cp_theta"])
            ax.plot(table[:, 0], table[:, 2], style, label=boundaries)
        ax.set_title(f"{row['dx']:g} D, {row['kernel']}: {row['cut']:.1f}x", fontsize=9)
        ax.set_xlabel("theta from the front (deg)")
        ax.set_yscale("log")
        ax.set_ylim(0.01, 1.0)  # one scale for every panel, so that the pairs compare
        ax.grid(True, lw=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("cp_rms")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Re = 40: cp fluctuation, Giles against prescribed "
                 "(title: the cut of cp_rms_mean)")
    print("wrote", args.out, plots.save(fig, args.out.with_suffix(".png")))


if __name__ == "__main__":
    main()
