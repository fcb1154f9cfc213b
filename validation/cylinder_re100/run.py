"""Vortex shedding at Re = 100 (paper section 6.3, Fig. 10; issue 6): St, Cd and the lift
amplitude of the graded 8 D case, its uniform twin, and the domain-width study (8, 16, 32 D)
beside the unconfined literature (``../shared/REFERENCES.md``: St 0.164-0.165, Cd 1.33-1.36,
Cl amplitude 0.33-0.34) and the paper's St = 0.18 at 8 D; and, beyond the paper, the graded
8 D case with particle shifting in place of the repulsive term
(``cylinder_re100_graded_shifting``).

Targets (issue 6):

* shedding starts and stays periodic for >= 10 periods, no void in the wake (the largest
  empty circle in the fine band, in dx);
* graded vs uniform: the same St within 2% at <= 1/3 of the cost (wall seconds);
* the widest domain: St within 2% of 0.164 and Cd within 5% of 1.34;
* the 8 D graded run to 10 periods in under 30 minutes on the 2-core machine.

The 8 D St is also to be within 3% of a finite-volume solution held back from the project;
this script prints the measured value and cannot check that one.

Writes ``results.json``, ``width_study.png`` (St and Cd against width), ``lift.png`` (Cl(t)
of every run) and the graded run's ``speed.png`` and ``material.png`` (Fig. 10) next to this
file (or into ``--out-dir``).

Usage (from the repository root)::

    python validation/cylinder_re100/run.py --runs-dir runs/re100          # all four cases
    python validation/cylinder_re100/run.py --runs-dir runs/re100 --cases cylinder_re100_graded
    python validation/cylinder_re100/run.py --from-runs runs/re100          # re-analyse
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import throughflow
from throughflow import plots
from throughflow.case import load_case
from throughflow.io.run_dir import load_run
from throughflow.provenance import core_library, git_revision
from throughflow.runner import run

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CASES = ("cylinder_re100_graded", "cylinder_re100_uniform", "cylinder_re100_graded_w16",
         "cylinder_re100_graded_w32", "cylinder_re100_graded_shifting")
SHIFTING = "cylinder_re100_graded_shifting"  # beyond the paper: shifting, no repulsion
WIDTH_STUDY = ("cylinder_re100_graded", "cylinder_re100_graded_w16",
               "cylinder_re100_graded_w32")
UNCONFINED = {"strouhal": 0.164, "cd_mean": 1.34, "cl_amplitude": 0.335}
# The cost of graded against uniform stepped side by side on one machine (graded_cost.py):
# the two full runs' wall times come from different windows and loads.
SIDE_BY_SIDE_COST = REPO / "benchmarks" / "results_graded_cost.json"
PAPER_ST_8D = 0.18
TARGETS = {"min_periods": 10, "graded_st_rel": 0.02, "graded_cost_ratio": 1.0 / 3.0,
           "wide_st_rel": 0.02, "wide_cd_rel": 0.05, "graded_minutes": 30.0}


def figures(summary: dict[str, Any], width: float, case: dict[str, Any]) -> dict[str, Any]:
    """The issue's figures of one run; ``case`` is its resolved case tables (for the
    stepping scheme, which the runs of the width study do not all share)."""
    keys = ("strouhal", "strouhal_crossings", "cd_mean", "cl_amplitude", "n_periods",
            "largest_hole_dx", "wall_seconds", "particle_steps_per_second", "n_particles",
            "mass_budget_error", "particles_inside_body", "n_steps", "failed", "t_end")
    out = {key: summary.get(key) for key in keys}
    out["scheme"] = case.get("time_step", {}).get("scheme")
    out["width"] = width
    out["periodic_10"] = (summary.get("n_periods") or 0) >= TARGETS["min_periods"]
    return out


def side_by_side_cost() -> float | None:
    """Graded over uniform seconds per D/U from ``graded_cost.py`` (None if not run)."""
    if not SIDE_BY_SIDE_COST.exists():
        return None
    return json.loads(SIDE_BY_SIDE_COST.read_text()).get("cost_ratio")


def compare(results: dict[str, dict[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    graded, uniform = results.get(CASES[0]), results.get(CASES[1])
    if graded and uniform and graded["strouhal"] and uniform["strouhal"]:
        st_rel = graded["strouhal"] / uniform["strouhal"] - 1.0
        cost = side_by_side_cost()
        out["graded_vs_uniform"] = {
            "st_rel_difference": st_rel, "cost_ratio": cost,
            "cost_source": str(SIDE_BY_SIDE_COST.relative_to(REPO)) if cost else None,
            "met": abs(st_rel) <= TARGETS["graded_st_rel"]
            and cost is not None and cost <= TARGETS["graded_cost_ratio"]}
    if graded:
        minutes = (graded["wall_seconds"] or 0.0) / 60.0
        out["graded_8d"] = {"strouhal": graded["strouhal"], "paper": PAPER_ST_8D,
                            "minutes": minutes,
                            "met_time": minutes <= TARGETS["graded_minutes"]
                            and graded["periodic_10"]}
    shifting = results.get(SHIFTING)
    if graded and shifting:
        out["shifting_vs_repulsion_8d"] = {
            key: {"repulsion": graded[key], "shifting": shifting[key]}
            for key in ("strouhal", "cd_mean", "cl_amplitude", "n_periods")}
    widest = max((results[n] for n in WIDTH_STUDY if n in results and results[n]["strouhal"]),
                 key=lambda r: r["width"], default=None)
    if widest:
        st_rel = widest["strouhal"] / UNCONFINED["strouhal"] - 1.0
        cd_rel = widest["cd_mean"] / UNCONFINED["cd_mean"] - 1.0
        out["widest"] = {"width": widest["width"], "st_rel_error": st_rel,
                         "cd_rel_error": cd_rel,
                         "met": abs(st_rel) <= TARGETS["wide_st_rel"]
                         and abs(cd_rel) <= TARGETS["wide_cd_rel"]}
    return out


def plot(results: dict[str, dict[str, Any]], histories: dict[str, np.ndarray],
         out_dir: Path) -> list[str]:
    paths = []
    study = [results[n] for n in WIDTH_STUDY if n in results and results[n]["strouhal"]]
    if study:
        fig, axes = plots.new_figure(1, 2, width=10, height=4)
        widths = [r["width"] for r in study]
        for ax, key, label in ((axes[0, 0], "strouhal", "St"), (axes[0, 1], "cd_mean", "Cd")):
            ax.plot(widths, [r[key] for r in study], "o-", label="SPH (graded)")
            ax.axhline(UNCONFINED[key], color="k", ls="--", lw=0.8, label="unconfined")
            if key == "strouhal":
                ax.plot([8.0], [PAPER_ST_8D], "s", color="C3", label="paper (8 D)")
            ax.set_xscale("log", base=2)
            ax.set_xlabel("periodic width / D")
            ax.set_ylabel(label)
            ax.legend(fontsize=8)
            ax.grid(True, lw=0.3)
        fig.suptitle("Re = 100 cylinder: shedding against the domain width")
        paths.append(plots.save(fig, out_dir / "width_study.png"))
    drawn = {name: h for name, h in histories.items() if h.size}
    if drawn:
        # Every case's Cl(t) in lift.png; when a kept case has no stored history (results
        # written before cl_histories), lift.png stays and the new runs get their own file.
        complete = set(drawn) >= set(results)
        fig, axes = plots.new_figure(1, 1, width=9, height=4)
        for name, history in drawn.items():
            axes[0, 0].plot(history[:, 0], history[:, 2], lw=0.8, label=name)
        axes[0, 0].set_xlabel("t U / D")
        axes[0, 0].set_ylabel("Cl")
        axes[0, 0].legend(fontsize=8)
        axes[0, 0].grid(True, lw=0.3)
        name = "lift.png" if complete else "lift_" + "_".join(
            n.removeprefix("cylinder_re100_") for n in drawn) + ".png"
        paths.append(plots.save(fig, out_dir / name))
    return [str(p) for p in paths]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=Path, default=HERE)
    parser.add_argument("--runs-dir", type=Path, default=None)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=CASES)
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--from-runs", type=Path, default=None)
    parser.add_argument("--keep-missing", action="store_true",
                        help="keep the figures of the cases that were not run or found this "
                             "time from the existing results.json")
    args = parser.parse_args()
    results, histories = {}, {}
    previous: dict[str, Any] = {}
    if args.keep_missing and (args.out_dir / "results.json").exists():
        previous = json.loads((args.out_dir / "results.json").read_text())
    for name in args.cases:
        if args.from_runs is not None:
            folder = args.from_runs / name
            if not (folder / "summary.json").exists():
                continue
            loaded = load_run(folder)
            summary, resolved = loaded.summary, loaded.case
            plot_dir = folder / "plots"
        else:
            case = load_case(REPO / "cases" / f"{name}.toml", args.overrides)
            out = None if args.runs_dir is None else args.runs_dir / name
            print(f"running {name}", flush=True)
            result = run(case, out_dir=out, progress=sys.stderr.isatty(),
                         raise_on_failure=False)
            summary, resolved = result.summary, case.to_dict()
            plot_dir = out / "plots" if out is not None else None
        width = float(load_case(REPO / "cases" / f"{name}.toml").setup.width)
        results[name] = figures(summary, width, resolved)
        histories[name] = np.array(summary.get("cd_history") or [], float).reshape(-1, 3)
        if name == CASES[0] and plot_dir is not None:
            for picture in ("speed.png", "material.png"):
                if (plot_dir / picture).exists():
                    shutil.copy(plot_dir / picture, args.out_dir / picture)
    for name, kept in previous.get("cases", {}).items():
        if name not in results:
            results[name] = kept
            if name in previous.get("cl_histories", {}):
                histories[name] = np.array(previous["cl_histories"][name], float).reshape(-1, 3)
    out = {
        "what": "Re = 100 cylinder, M = 0.1, Giles inlet and outlet, periodic sides",
        "targets": TARGETS, "unconfined_literature": UNCONFINED, "paper_st_8d": PAPER_ST_8D,
        "cases": results, "comparison": compare(results),
        "plots": plot(results, histories, args.out_dir),
        # (t, Cd, Cl) at every output, so that a later --keep-missing can redraw lift.png
        "cl_histories": {name: h.tolist() for name, h in histories.items()},
        "provenance": {"git": git_revision(REPO), "core": core_library(),
                       "version": throughflow.__version__, "python": platform.python_version(),
                       "cpu_count": os.cpu_count(), "overrides": args.overrides,
                       "source": str(args.from_runs) if args.from_runs else "runs",
                       "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")},
    }
    (args.out_dir / "results.json").write_text(json.dumps(out, indent=2))
    print(json.dumps({"cases": results, "comparison": out["comparison"]}, indent=2))


if __name__ == "__main__":
    main()
