"""Re = 100, 8 D graded: Cd, its parts and St against the spacing (beyond the paper), to test
whether the widest-domain Cd excess of issue 6 is resolution error.

At Re = 40 the drag's parts converge slowly toward the finite-volume reference as dx falls
(``validation/cylinder_re40``: the viscous part 0.83, 0.77, 0.73 at dx = 0.11, 0.075, 0.05 D
against 0.63). At Re = 100 the boundary layer is thinner, about 2 fine spacings at 0.055 D.
Each run here is ``cases/cylinder_re100_graded.toml`` with the whole lattice refined together:
the fine spacing ``setup.spacing_ratio`` and the coarse one at 3x it
(``setup.coarse_spacing_ratio``). ``setup.fine_half_width`` may widen where the coarser runs
need it (the ring region, its blend band and the support grow with dx). Every other key of
the case file, physics included, must be the case file's: the script refuses a run that
differs elsewhere, and says the ``--set`` that would fix it.

For one averaging window (``--from`` to the shortest run's end, the same for all) it prints
Cd and its parts, St and the lift amplitude per spacing, and fits f = f0 + C dx^p through
the three finest spacings of each figure (p from the three values; none when they are not
monotone or p leaves [0.05, 8]). dx is the lattice's own spacing (the nearest to
``spacing_ratio`` that divides the zone length), not the nominal one. The 8 D width holds
the blockage of 1/8, so f0 is the 8 D limit, not the unconfined one; what carries over to
the widest domain is the change with dx.

Usage (from the repository root)::

    python validation/cylinder_re100/resolution.py runs/re100r/dx0.075 runs/re100r/dx0.055 \\
        runs/re100r/dx0.045 --from 35

Writes ``resolution.json`` and ``resolution.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq
from throughflow import plots
from throughflow.analysis.shedding import shedding
from throughflow.case import case_from_dict, load_case
from throughflow.case_schema.keys import toml_literal
from throughflow.io.run_dir import load_run
from throughflow.provenance import git_revision
from throughflow.setups.cylinder_measures import figures_so_far
from throughflow.stopped import STOPPED_SUMMARY_FILE

HERE = Path(__file__).resolve().parent
CASE = "cylinder_re100_graded"
# The keys a refinement changes; every other [setup] key must be the case file's.
REFINED_KEYS = ("spacing_ratio", "coarse_spacing_ratio", "fine_half_width")
# Keys that only say how the run is analysed (this script picks its own window).
ANALYSIS_KEYS = ("average_from", "steady_span", "steady_tolerance")
COARSE_FACTOR = 3.0  # the case file's coarse rows are 3x the fine spacing
MIN_OUTPUTS = 8  # in the window, for St
PARTS = ("pressure", "repulsion", "viscous", "artificial")
FIGURES = ("cd_mean", "cd_pressure", "cd_repulsion", "cd_viscous", "strouhal", "cl_amplitude")


def comparable(tables: dict[str, Any], free_setup_keys: tuple[str, ...]) -> dict[str, Any]:
    """A case's tables less what a study or an analysis may change: [run], [output], the
    name and description, the end time, and the study's free [setup] keys."""
    out = {name: dict(table) for name, table in tables.items()
           if name not in ("run", "output") and isinstance(table, dict)}
    for name, key in (("case", "name"), ("case", "description"), ("time", "end")):
        out.get(name, {}).pop(key, None)
    for key in free_setup_keys:
        out.get("setup", {}).pop(key, None)
    return out


def case_fixes(run: Any, case: dict[str, Any], free_setup_keys: tuple[str, ...]) -> list[str]:
    """The ``--set`` options that would make ``run`` the case file outside the free keys."""
    ours = comparable(case_from_dict(run.case).to_dict(), free_setup_keys)
    theirs = comparable(case, free_setup_keys)
    return [f"--set {name}.{key}={toml_literal(theirs[name][key])}"
            if theirs.get(name, {}).get(key) is not None else f"(no {name}.{key})"
            for name in sorted(theirs.keys() | ours.keys())
            for key in sorted(theirs.get(name, {}).keys() | ours.get(name, {}).keys())
            if ours.get(name, {}).get(key) != theirs.get(name, {}).get(key)]


def load_finished(folder: Path) -> Any:
    """The run in ``folder``; refused unless it finished, or stopped and was summarised by
    ``throughflow summarize RUN --write`` (its ``summary_stopped.json`` stands in for
    ``summary.json``, and the study's window must end by its last output)."""
    run = load_run(folder)
    stopped = folder / STOPPED_SUMMARY_FILE
    if not run.summary and stopped.exists():
        summary = json.loads(stopped.read_text())
        last = float(run.diagnostics["t"][-1])
        if last > summary["t_end"] + 1e-9:
            raise SystemExit(f"{stopped} ends at t = {summary['t_end']:g}, but the run has "
                             f"gone on to t = {last:g}: throughflow summarize {folder} --write "
                             "again")
        print(f"{folder}: stopped at t = {summary['t_end']:g}; using {stopped.name}")
        run = dataclasses.replace(run, summary=summary)
    if not run.summary:
        raise SystemExit(f"{folder} has no summary.json: the run did not finish (a stopped "
                         "run: throughflow summarize RUN --write)")
    if run.summary.get("failed"):
        raise SystemExit(f"{folder} failed at t = {run.summary.get('failure_time')}: "
                         "give finished runs only")
    return run


def window_arguments(doc: str, runs_help: str, keep_stored: bool = False,
                     ) -> argparse.Namespace:
    """The run folders, ``--from`` and ``--out-dir`` of a study over one window (and
    ``--keep-stored`` where the study can keep its JSON's earlier rows)."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="+", help=runs_help)
    parser.add_argument("--from", dest="start", type=float, default=35.0,
                        help="the averaging window starts here (D/U); it ends at the "
                             "shortest run's end")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    if keep_stored:
        parser.add_argument("--keep-stored", action="store_true",
                            help="keep the rows of the JSON already in --out-dir for the "
                                 "runs not given (same window), so that one new run can "
                                 "join runs whose folders are gone")
    return parser.parse_args()


def run_record(folder: Path, run: Any) -> dict[str, Any]:
    """A run's folder, size, cost and checks, as the study scripts' JSON lists them."""
    summary = run.summary
    return {"run": str(folder), "n_particles": summary["n_particles"],
            "n_steps": summary["n_steps"], "wall_seconds": summary["wall_seconds"],
            "threads": summary.get("threads"), "largest_hole_dx": summary["largest_hole_dx"],
            "particles_inside_body": summary["particles_inside_body"],
            "mass_budget_error": summary["mass_budget_error"]}


def check_refinement(folder: Path, run: Any, case: dict[str, Any]) -> None:
    """Refuse a run that is not the case file refined as a whole, with the fix."""
    fixes = case_fixes(run, case, REFINED_KEYS + ANALYSIS_KEYS)
    setup = case_from_dict(run.case).to_dict()["setup"]
    dx = float(setup["spacing_ratio"])
    coarse = setup.get("coarse_spacing_ratio")
    if coarse is None or not math.isclose(float(coarse), COARSE_FACTOR * dx, rel_tol=1e-9):
        fixes.append(f"--set setup.coarse_spacing_ratio={COARSE_FACTOR * dx:g}")
    if fixes:
        raise SystemExit(f"{folder} is not {CASE} refined as a whole: rerun it with "
                         + " ".join(fixes))


def drag_parts(run: Any, start: float, end: float) -> tuple[dict[str, float], str]:
    """Cd's parts over [start, end] and where they come from: the summary's (the impulse
    over every step) when the window is the run's own averaging window, else
    ``figures_so_far`` (the CSV's wall impulse, or an older CSV's output forces)."""
    summary = run.summary
    if math.isclose(start, summary["average_from"]) and math.isclose(end, summary["t_end"]):
        return {f"cd_{part}": float(summary[f"cd_{part}"]) for part in PARTS}, "summary"
    case = case_from_dict(run.case)
    so_far = figures_so_far(case, {name: values[values_until(run, end)]
                                   for name, values in run.diagnostics.items()}, start)
    return {f"cd_{part}": float(so_far[f"cd_{part}"]) for part in PARTS}, so_far["estimate"]


def values_until(run: Any, end: float) -> np.ndarray:
    return run.diagnostics["t"] <= end + 1e-9


def window_figures(run: Any, start: float, end: float) -> dict[str, Any]:
    """Cd (the mean of the interval drags between outputs), its parts, St and the lift
    amplitude over start <= t <= end; rho = U = D = 1."""
    history = np.array(run.summary["cd_history"], dtype=float)
    # the history's times are the ends of its intervals
    inside = (history[:, 0] > start + 1e-9) & (history[:, 0] <= end + 1e-9)
    t, cd, cl = history[inside, 0], history[inside, 1], history[inside, 2]
    if len(t) < MIN_OUTPUTS:
        raise SystemExit(f"{run.path} has {len(t)} outputs in t = {start:g}-{end:g}: too few "
                         f"for a shedding frequency ({MIN_OUTPUTS}); start the window earlier")
    found = shedding(t, cl, 1.0, 1.0)
    if found.n_periods == 0:
        raise SystemExit(f"{run.path}: Cl completes no shedding period in t = {start:g}-"
                         f"{end:g}, so it has no St or lift amplitude there; run it longer "
                         "or start the window later")
    parts, source = drag_parts(run, start, end)
    return {"cd_mean": float(cd.mean()), **parts, "parts_from": source,
            "strouhal": float(found.strouhal),
            "strouhal_crossings": float(found.strouhal_crossings),
            "n_periods": found.n_periods, "cl_amplitude": float(found.amplitude)}


def power_law_limit(dx: list[float], f: list[float]) -> dict[str, Any]:
    """f0, C, p of f = f0 + C dx^p through three points, or the reason there is none
    (``{"none": why}``): values not monotone in dx, or an order outside [0.05, 8]."""
    order = np.argsort(dx)
    x = np.asarray(dx, dtype=float)[order]
    y = np.asarray(f, dtype=float)[order]
    d1, d2 = y[1] - y[0], y[2] - y[1]
    if d1 == 0.0 or d2 == 0.0 or np.sign(d1) != np.sign(d2):
        return {"none": "not monotone in dx"}

    # (x2^p - x1^p) / (x1^p - x0^p) = d2 / d1 fixes p; the left side grows with p.
    def mismatch(p: float) -> float:
        return (x[2] ** p - x[1] ** p) / (x[1] ** p - x[0] ** p) - d2 / d1

    low, high = 0.05, 8.0
    if mismatch(low) * mismatch(high) > 0.0:
        side = "below" if mismatch(low) > 0.0 else "above"
        return {"none": f"the order is {side} [{low:g}, {high:g}]"}
    p = brentq(mismatch, low, high, xtol=1e-12)
    c = d1 / (x[1] ** p - x[0] ** p)
    return {"limit": float(y[0] - c * x[0] ** p), "order": float(p), "coefficient": float(c)}


def main() -> None:
    args = window_arguments(__doc__, "finished run folders, one per dx")
    case = load_case(HERE.parents[1] / "cases" / f"{CASE}.toml").to_dict()
    runs = []
    for folder in args.runs:
        run = load_finished(folder)
        check_refinement(folder, run, case)
        # the lattice's own spacing (the nearest to spacing_ratio that divides the zone)
        runs.append((float(run.summary["dx"]) / float(run.case["setup"]["diameter"]),
                     folder, run))
    runs.sort(key=lambda item: -item[0])
    spacings = [dx for dx, _, _ in runs]
    if len(set(spacings)) < len(spacings):
        raise SystemExit(f"two runs have the same spacing ({spacings}): give each dx once")
    end = min(float(run.summary["t_end"]) for _, _, run in runs)
    if end <= args.start:
        raise SystemExit(f"the shortest run ends at t = {end:g}, before --from {args.start:g}")
    figures = [window_figures(run, args.start, end) for _, _, run in runs]

    print(f"window t = {args.start:g}-{end:g}, {CASE} refined as a whole")
    print(f"{'dx/D':>6} {'particles':>9} {'Cd':>7} {'pressure':>8} {'rep+cont':>8} "
          f"{'viscous':>8} {'St':>7} {'periods':>7} {'Cl amp':>7} {'wall s':>7}")
    for (dx, _, run), f in zip(runs, figures, strict=True):
        print(f"{dx:6.3f} {run.summary['n_particles']:9d} {f['cd_mean']:7.3f} "
              f"{f['cd_pressure']:8.3f} {f['cd_repulsion']:8.3f} {f['cd_viscous']:8.3f} "
              f"{f['strouhal']:7.4f} {f['n_periods']:7d} {f['cl_amplitude']:7.3f} "
              f"{run.summary['wall_seconds'] or math.nan:7.0f}")
    sources = sorted({f["parts_from"] for f in figures})
    print("the parts of Cd from: " + "; ".join(sources))
    limits = {}
    if len(runs) >= 3:
        finest = runs[-3:]
        for key in FIGURES:
            values = [f[key] for f in figures[-3:]]
            limits[key] = power_law_limit([dx for dx, _, _ in finest], values)
        print("f = f0 + C dx^p through the three finest:")
        for key, fit in limits.items():
            text = (f"no fit: {fit['none']}" if "none" in fit else
                    f"f0 {fit['limit']:.4f}, p {fit['order']:.2f}")
            print(f"  {key:>13}: {text}")

    out = {
        "what": f"Re = 100, 8 D graded ({CASE}) refined as a whole: Cd, its parts and St "
                "against dx (issue 6, the widest-domain Cd)",
        "window": [args.start, end],
        "runs": [{"dx": dx, **run_record(folder, run),
                  "setup": {key: run.case["setup"].get(key) for key in REFINED_KEYS},
                  **f}
                 for (dx, folder, run), f in zip(runs, figures, strict=True)],
        "power_law_limits": limits,
        "git": git_revision(HERE.parents[1]),
    }
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "resolution.json").write_text(json.dumps(out, indent=2, allow_nan=False)
                                                  + "\n")

    fig, axes = plots.new_figure(1, 2, width=11, height=4.5)
    drag, strouhal = axes[0, 0], axes[0, 1]
    for key, label in (("cd_mean", "Cd"), ("cd_pressure", "pressure"),
                       ("cd_viscous", "viscous"), ("cd_repulsion", "repulsion + contact")):
        drag.plot(spacings, [f[key] for f in figures], "o-", label=label)
    drag.set_xlabel("fine spacing dx / D")
    drag.set_ylabel("drag coefficient")
    drag.set_xlim(0.0, 1.1 * max(spacings))
    strouhal.plot(spacings, [f["strouhal"] for f in figures], "o-", label="St (spectral)")
    strouhal.plot(spacings, [f["strouhal_crossings"] for f in figures], "s--",
                  label="St (crossings)")
    strouhal.set_xlabel("fine spacing dx / D")
    strouhal.set_ylabel("St")
    strouhal.set_xlim(0.0, 1.1 * max(spacings))
    for ax in (drag, strouhal):
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Re = 100, 8 D graded, refined as a whole: t = {args.start:g}-{end:g}")
    print("wrote", plots.save(fig, args.out_dir / "resolution.png"))


if __name__ == "__main__":
    main()
