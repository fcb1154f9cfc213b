"""Re = 100, graded, at the widest domain: Cd, its parts, St and the lift amplitude of runs
whose physics differs from the case file's, over one or more windows, against issue 6's
widest-domain targets (St within 2% of 0.164, Cd within 5% of 1.34).

``distances.py`` and ``resolution.py`` refuse a run whose physics is not the case file's,
so that each of their tables changes one thing. This script is for the other question:
where does the solver stand at the widest domain with the options that the narrower studies
found better (``physics.density_diffusion.form``, ``physics.wall_density``, the time-step
scheme)? It takes any run of ``cases/cylinder_re100_graded.toml`` and lists, for each, the
keys in which it differs from the case file outside the width and the inflow distance, with
both values, so that no row hides what it changed. ``--stored`` adds rows of
``distances.json`` (case-file physics, its own window) by width and inflow distance, as the
baseline beside the new runs.

Usage (from the repository root)::

    python validation/cylinder_re100/widest.py runs/re100h/w32_in10_best \\
        --window 35 60 --window 35 100 --stored 32:10

Writes ``widest.json`` and ``widest.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from resolution import comparable, load_finished, run_record, window_figures
from throughflow import plots
from throughflow.case import case_from_dict, load_case
from throughflow.provenance import git_revision
from throughflow.run_control import flatten_tables

HERE = Path(__file__).resolve().parent
CASE = "cylinder_re100_graded"
# issue 6, at the widest domain, against the unconfined literature (../shared/REFERENCES.md)
STROUHAL_TARGET, STROUHAL_TOLERANCE = 0.164, 0.02
CD_TARGET, CD_TOLERANCE = 1.34, 0.05
# Keys that only say how the run is analysed (this script picks its own windows), and the
# geometry, which each row names itself.
ANALYSIS_KEYS = ("average_from", "steady_span", "steady_tolerance")
GEOMETRY_KEYS = ("width", "coarse_spacing_ratio", "coarse_from", "inflow_x")


def differences(run: Any, case: dict[str, Any]) -> list[str]:
    """``key = the run's value (case file: its value)`` for every key outside the geometry
    and the analysis in which the run differs from the case file."""
    free = ANALYSIS_KEYS + GEOMETRY_KEYS
    ours = flatten_tables(comparable(case_from_dict(run.case).to_dict(), free))
    theirs = flatten_tables(comparable(case, free))
    return [f"{key} = {ours.get(key)!r} (case file: {theirs.get(key)!r})"
            for key in sorted(ours.keys() | theirs.keys()) if ours.get(key) != theirs.get(key)]


def arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="+", help="finished (or summarised) runs")
    parser.add_argument("--window", nargs=2, type=float, action="append", metavar=("FROM", "TO"),
                        help="an averaging window in D/U (repeat for several; default 35 60); "
                             "a run that ends before a window's end skips it")
    parser.add_argument("--stored", action="append", default=[], metavar="WIDTH:INFLOW",
                        help="a row of distances.json to set beside the runs, by width and "
                             "inflow distance in D (e.g. 32:10); its window is its own")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    return parser.parse_args()


def against_targets(figures: dict[str, Any]) -> dict[str, Any]:
    """The window's St and Cd as errors against the widest-domain targets."""
    st_error = figures["strouhal"] / STROUHAL_TARGET - 1.0
    cd_error = figures["cd_mean"] / CD_TARGET - 1.0
    return {"strouhal_error": st_error, "strouhal_met": abs(st_error) <= STROUHAL_TOLERANCE,
            "cd_error": cd_error, "cd_met": abs(cd_error) <= CD_TOLERANCE}


def stored_row(spec: str) -> dict[str, Any]:
    """The distances.json row of ``WIDTH:INFLOW`` (outflow face at the case file's 10 D)."""
    try:
        width, inflow = (float(part) for part in spec.split(":"))
    except ValueError:
        raise SystemExit(f"--stored {spec!r}: give WIDTH:INFLOW in D, e.g. 32:10") from None
    stored = json.loads((HERE / "distances.json").read_text())
    for row in stored["runs"]:
        if (math.isclose(row["width"], width) and math.isclose(row["inflow"], inflow)
                and math.isclose(row["outflow"], 10.0)):
            figures = {key: row[key] for key in ("cd_mean", "cd_pressure", "cd_repulsion",
                                                  "cd_viscous", "strouhal", "n_periods",
                                                  "cl_amplitude")}
            return {"label": f"{width:g} D, inflow {inflow:g} D, case-file physics (stored)",
                    "run": row["run"], "differs_by": [], "n_particles": row["n_particles"],
                    "stored_from": row.get("stored_from", stored.get("git")),
                    "windows": [{"window": stored["window"], **figures,
                                 **against_targets(figures)}]}
    raise SystemExit(f"--stored {spec}: distances.json has no row {width:g} D wide with the "
                     f"inflow face {inflow:g} D upstream")


def label_force_axes(drag: Any, lift: Any) -> None:
    """Labels, grids and legends of a Cd(t) axis above a Cl(t) axis."""
    drag.set_ylabel("Cd (between outputs)")
    lift.set_ylabel("Cl")
    lift.set_xlabel("t U / D")
    for ax in (drag, lift):
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)


def main() -> None:
    args = arguments()
    windows = args.window or [[35.0, 60.0]]
    case = load_case(HERE.parents[1] / "cases" / f"{CASE}.toml").to_dict()
    rows = [stored_row(spec) for spec in args.stored]
    histories = []
    for folder in args.runs:
        run = load_finished(folder)
        setup = run.case["setup"]
        diameter = float(setup["diameter"])
        width, inflow = float(setup["width"]) / diameter, -float(setup["inflow_x"]) / diameter
        differs = differences(run, case)
        end = float(run.summary["t_end"])
        measured, skipped = [], []
        for start, stop in windows:
            if stop > end + 1e-9:  # a shorter (stopped) run beside longer ones
                skipped.append([start, stop])
                continue
            figures = window_figures(run, start, stop)
            measured.append({"window": [start, stop], **figures, **against_targets(figures)})
        if not measured:
            raise SystemExit(f"{folder} ends at t = {end:g}, before every window's end: give "
                             f"a --window that ends by {end:g}")
        rows.append({"label": f"{width:g} D, inflow {inflow:g} D ({folder.name})",
                     "differs_by": differs,
                     **run_record(folder, run), "t_end": end, "windows": measured,
                     "windows_past_its_end": skipped})
        histories.append((rows[-1]["label"], np.array(run.summary["cd_history"], dtype=float)))

    print(f"{CASE}; targets at the widest domain: St {STROUHAL_TARGET} +- "
          f"{100 * STROUHAL_TOLERANCE:g}%, Cd {CD_TARGET} +- {100 * CD_TOLERANCE:g}%")
    for row in rows:
        print(f"\n{row['label']} ({row['run']})")
        print("  differs from the case file by: " + ("; ".join(row["differs_by"])
                                                     or "(physics as the case file)"))
        for w in row["windows"]:
            print(f"  t {w['window'][0]:g}-{w['window'][1]:g}: Cd {w['cd_mean']:.3f} "
                  f"({100 * w['cd_error']:+.1f}%, {'met' if w['cd_met'] else 'not met'}) = "
                  f"{w['cd_pressure']:.3f} pressure + {w['cd_repulsion']:.3f} contact + "
                  f"{w['cd_viscous']:.3f} viscous; St {w['strouhal']:.4f} "
                  f"({100 * w['strouhal_error']:+.1f}%, "
                  f"{'met' if w['strouhal_met'] else 'not met'}), {w['n_periods']} periods, "
                  f"Cl amplitude {w['cl_amplitude']:.3f}")
        for start, stop in row.get("windows_past_its_end", []):
            print(f"  t {start:g}-{stop:g}: past the run's end (t = {row['t_end']:g})")

    out = {"what": f"Re = 100 graded ({CASE}) at the widest domain, runs with physics other "
                   "than the case file's, against issue 6's widest-domain targets",
           "targets": {"strouhal": [STROUHAL_TARGET, STROUHAL_TOLERANCE],
                       "cd": [CD_TARGET, CD_TOLERANCE]},
           "runs": rows, "git": git_revision(HERE.parents[1])}
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "widest.json").write_text(json.dumps(out, indent=2, allow_nan=False) + "\n")

    fig, axes = plots.new_figure(2, 1, width=9, height=6)
    drag, lift = axes[0, 0], axes[1, 0]
    for label, history in histories:
        drag.plot(history[:, 0], history[:, 1], lw=0.9, label=label)
        lift.plot(history[:, 0], history[:, 2], lw=0.9, label=label)
    drag.axhspan(CD_TARGET * (1 - CD_TOLERANCE), CD_TARGET * (1 + CD_TOLERANCE), color="0.88",
                 label=f"target: {CD_TARGET} +- {100 * CD_TOLERANCE:g}%")
    for start, stop in windows:
        for ax in (drag, lift):
            ax.axvspan(start, stop, color="C2", alpha=0.06)
    settled = np.concatenate([h[h[:, 0] > 5.0, 1] for _, h in histories])
    if settled.size:  # the start-up's drag peak would flatten the rest
        drag.set_ylim(min(settled.min(), CD_TARGET * 0.9) - 0.05, settled.max() + 0.05)
    label_force_axes(drag, lift)
    fig.suptitle("Re = 100 graded at the widest domain (shaded: averaging windows)")
    print("\nwrote", plots.save(fig, args.out_dir / "widest.png"))


if __name__ == "__main__":
    main()
