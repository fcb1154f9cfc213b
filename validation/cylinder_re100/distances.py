"""Re = 100, graded: Cd, its parts and St against the inflow and outflow distances, at one
width or several (beyond the paper), to test whether the widest-domain Cd excess of issue 6
comes from the inflow face 5 D upstream or the outflow face 10 D downstream.

The finite-volume reference of the Re = 40 geometry (``../shared/reference/README.md``)
puts the inflow face's effect at 1.4% of Cd at 8 D (10 D upstream against 5 D) and the
outflow face's at nothing. A wider domain screens the body's far field less (its periodic
images are farther apart), so the inflow face may matter more there: that would explain why
Cd does not fall from 16 D to 32 D here (1.494 and 1.495) while St does.

Each run is ``cases/cylinder_re100_graded.toml`` with only these keys changed:
``setup.inflow_x`` and ``setup.outflow_x`` (the distances), ``setup.width`` with
``setup.coarse_spacing_ratio`` and ``setup.coarse_from`` (the width study's coarse rows),
and the end time. The script refuses a run that differs elsewhere and says the ``--set``
that would fix it. For one averaging window (``--from`` to the shortest run's end) it
prints Cd and its parts, St and the lift amplitude per run, and each run's change of Cd and
St against the run of the same width with the case file's distances (5 D and 10 D), when
that run is given.

Usage (from the repository root)::

    python validation/cylinder_re100/distances.py runs/re100d/w8_in5 runs/re100d/in10 \\
        runs/re100d/out20 runs/re100d/w16_in5 runs/re100d/w16_in10 --from 35

Writes ``distances.json`` and ``distances.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from resolution import case_fixes, load_finished, run_record, window_arguments, window_figures
from throughflow import plots
from throughflow.case import load_case
from throughflow.provenance import git_revision

HERE = Path(__file__).resolve().parent
CASE = "cylinder_re100_graded"
DISTANCE_KEYS = ("inflow_x", "outflow_x")
WIDTH_KEYS = ("width", "coarse_spacing_ratio", "coarse_from")
# Keys that only say how the run is analysed (this script picks its own window).
ANALYSIS_KEYS = ("average_from", "steady_span", "steady_tolerance")


def check_run(folder: Path, run: Any, case: dict[str, Any]) -> None:
    """Refuse a run that is not the case file with other distances or width, with the fix."""
    fixes = case_fixes(run, case, DISTANCE_KEYS + WIDTH_KEYS + ANALYSIS_KEYS)
    if fixes:
        raise SystemExit(f"{folder} differs from {CASE} in more than its distances and "
                         "width: rerun it with " + " ".join(fixes))


def geometry(run: Any, case: dict[str, Any]) -> dict[str, float]:
    """The run's width and its inflow and outflow distances from the body, in D."""
    setup = run.case["setup"]
    diameter = float(setup["diameter"])
    value = {key: float(setup.get(key, case["setup"][key])) for key in
             DISTANCE_KEYS + ("width",)}
    return {"width": value["width"] / diameter, "inflow": -value["inflow_x"] / diameter,
            "outflow": value["outflow_x"] / diameter}


def main() -> None:
    args = window_arguments(__doc__, "finished run folders")
    case = load_case(HERE.parents[1] / "cases" / f"{CASE}.toml").to_dict()
    runs = []
    for folder in args.runs:
        run = load_finished(folder)
        check_run(folder, run, case)
        runs.append((geometry(run, case), folder, run))
    runs.sort(key=lambda item: (item[0]["width"], item[0]["inflow"], item[0]["outflow"]))
    keys = [tuple(g.values()) for g, _, _ in runs]
    if len(set(keys)) < len(keys):
        raise SystemExit("two runs have the same width and distances: give each once")
    end = min(float(run.summary["t_end"]) for _, _, run in runs)
    if end <= args.start:
        raise SystemExit(f"the shortest run ends at t = {end:g}, before --from {args.start:g}")
    figures = [window_figures(run, args.start, end) for _, _, run in runs]

    inflow0 = -float(case["setup"]["inflow_x"]) / float(case["setup"]["diameter"])
    outflow0 = float(case["setup"]["outflow_x"]) / float(case["setup"]["diameter"])
    baselines = {g["width"]: f for (g, _, _), f in zip(runs, figures, strict=True)
                 if math.isclose(g["inflow"], inflow0) and math.isclose(g["outflow"], outflow0)}
    for (g, _, _), f in zip(runs, figures, strict=True):
        base = baselines.get(g["width"])
        f["cd_change"] = None if base is None else f["cd_mean"] / base["cd_mean"] - 1.0
        f["strouhal_change"] = (None if base is None
                                else f["strouhal"] / base["strouhal"] - 1.0)

    print(f"window t = {args.start:g}-{end:g}, {CASE} with other distances and widths")
    print(f"{'width':>5} {'in':>4} {'out':>4} {'particles':>9} {'Cd':>7} {'dCd':>7} "
          f"{'pressure':>8} {'rep+cont':>8} {'viscous':>8} {'St':>7} {'dSt':>7} "
          f"{'Cl amp':>7}")

    def change(value: float | None) -> str:
        return "-" if value is None else f"{100.0 * value:+.1f}%"

    for (g, _, run), f in zip(runs, figures, strict=True):
        print(f"{g['width']:5.0f} {g['inflow']:4.0f} {g['outflow']:4.0f} "
              f"{run.summary['n_particles']:9d} {f['cd_mean']:7.3f} "
              f"{change(f['cd_change']):>7} {f['cd_pressure']:8.3f} "
              f"{f['cd_repulsion']:8.3f} {f['cd_viscous']:8.3f} {f['strouhal']:7.4f} "
              f"{change(f['strouhal_change']):>7} {f['cl_amplitude']:7.3f}")
    print("the parts of Cd from: " + "; ".join(sorted({f["parts_from"] for f in figures})))

    out = {
        "what": f"Re = 100 graded ({CASE}): Cd, its parts and St against the inflow and "
                "outflow distances and the width (issue 6, the widest-domain Cd)",
        "window": [args.start, end],
        "runs": [{**g, **run_record(folder, run), **f}
                 for (g, folder, run), f in zip(runs, figures, strict=True)],
        "git": git_revision(HERE.parents[1]),
    }
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "distances.json").write_text(json.dumps(out, indent=2, allow_nan=False)
                                                 + "\n")

    fig, axes = plots.new_figure(1, 2, width=11, height=4.5)
    drag, strouhal = axes[0, 0], axes[0, 1]
    for width in sorted({g["width"] for g, _, _ in runs}):
        chosen = [(g, f) for (g, _, _), f in zip(runs, figures, strict=True)
                  if g["width"] == width and math.isclose(g["outflow"], outflow0)]
        if chosen:
            inflow = [g["inflow"] for g, _ in chosen]
            drag.plot(inflow, [f["cd_mean"] for _, f in chosen], "o-",
                      label=f"{width:g} D wide")
            strouhal.plot(inflow, [f["strouhal"] for _, f in chosen], "o-",
                          label=f"{width:g} D wide")
        others = [(g, f) for (g, _, _), f in zip(runs, figures, strict=True)
                  if g["width"] == width and not math.isclose(g["outflow"], outflow0)]
        for g, f in others:
            text = f"{width:g} D, outflow {g['outflow']:g} D"
            drag.plot([g["inflow"]], [f["cd_mean"]], "s", label=text)
            strouhal.plot([g["inflow"]], [f["strouhal"]], "s", label=text)
    drag.axhspan(1.33, 1.36, color="0.85", label="unconfined literature")
    strouhal.axhspan(0.164, 0.165, color="0.85", label="unconfined literature")
    # issue 6's targets at the widest domain: Cd within 5% of 1.34, St within 2% of 0.164
    drag.axhline(1.05 * 1.34, color="0.4", ls="--", lw=0.8, label="target: 1.34 + 5%")
    strouhal.axhline(1.02 * 0.164, color="0.4", ls="--", lw=0.8, label="target: 0.164 +- 2%")
    strouhal.axhline(0.98 * 0.164, color="0.4", ls="--", lw=0.8)
    drag.set_ylabel("Cd mean")
    strouhal.set_ylabel("St (spectral)")
    for ax in (drag, strouhal):
        ax.set_xlabel("inflow face upstream of the centre, x / D")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Re = 100 graded, inflow and outflow distances: t = {args.start:g}-{end:g}")
    print("wrote", plots.save(fig, args.out_dir / "distances.png"))


if __name__ == "__main__":
    main()
