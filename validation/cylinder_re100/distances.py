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
that run is given. ``--keep-stored`` keeps the rows already in ``distances.json`` (same
window) for the widths and distances not given now, marked with the revision that measured
them, so that one new run joins the earlier ones without their folders.

Usage (from the repository root)::

    python validation/cylinder_re100/distances.py runs/re100d/w8_in5 runs/re100d/in10 \\
        runs/re100d/out20 runs/re100d/w16_in5 runs/re100d/w16_in10 --from 35
    python validation/cylinder_re100/distances.py runs/re100e/w32_in20 --from 35 --keep-stored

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


def stored_rows(path: Path, window: list[float], measured: set[tuple[float, ...]],
                ) -> list[dict[str, Any]]:
    """The rows of an earlier ``distances.json`` over the same window whose width and
    distances are not among the runs given now (``--keep-stored``)."""
    if not path.exists():
        raise SystemExit(f"--keep-stored: {path} does not exist")
    stored = json.loads(path.read_text())
    if not all(math.isclose(a, b) for a, b in zip(stored["window"], window, strict=True)):
        raise SystemExit(f"--keep-stored: {path} was averaged over t = {stored['window']}, "
                         f"these runs over {window}: give --from {stored['window'][0]:g} and "
                         "runs that end where those did")
    return [{**row, "stored_from": row.get("stored_from", stored.get("git"))}
            for row in stored["runs"]
            if row_key(row) not in measured]


def row_key(row: dict[str, Any]) -> tuple[float, ...]:
    return (row["width"], row["inflow"], row["outflow"])


def main() -> None:
    args = window_arguments(__doc__, "finished run folders", keep_stored=True)
    case = load_case(HERE.parents[1] / "cases" / f"{CASE}.toml").to_dict()
    runs = []
    for folder in args.runs:
        run = load_finished(folder)
        check_run(folder, run, case)
        runs.append((geometry(run, case), folder, run))
    keys = [tuple(g.values()) for g, _, _ in runs]
    if len(set(keys)) < len(keys):
        raise SystemExit("two runs have the same width and distances: give each once")
    end = min(float(run.summary["t_end"]) for _, _, run in runs)
    if end <= args.start:
        raise SystemExit(f"the shortest run ends at t = {end:g}, before --from {args.start:g}")
    rows = [{**g, **run_record(folder, run), **window_figures(run, args.start, end)}
            for g, folder, run in runs]
    if args.keep_stored:
        rows += stored_rows(args.out_dir / "distances.json", [args.start, end],
                            {row_key(row) for row in rows})
    rows.sort(key=row_key)

    inflow0 = -float(case["setup"]["inflow_x"]) / float(case["setup"]["diameter"])
    outflow0 = float(case["setup"]["outflow_x"]) / float(case["setup"]["diameter"])
    baselines = {row["width"]: row for row in rows
                 if math.isclose(row["inflow"], inflow0) and math.isclose(row["outflow"],
                                                                          outflow0)}
    for row in rows:
        base = baselines.get(row["width"])
        row["cd_change"] = None if base is None else row["cd_mean"] / base["cd_mean"] - 1.0
        row["strouhal_change"] = (None if base is None
                                  else row["strouhal"] / base["strouhal"] - 1.0)

    print(f"window t = {args.start:g}-{end:g}, {CASE} with other distances and widths")
    print(f"{'width':>5} {'in':>4} {'out':>4} {'particles':>9} {'Cd':>7} {'dCd':>7} "
          f"{'pressure':>8} {'rep+cont':>8} {'viscous':>8} {'St':>7} {'dSt':>7} "
          f"{'Cl amp':>7}")

    def change(value: float | None) -> str:
        return "-" if value is None else f"{100.0 * value:+.1f}%"

    for row in rows:
        print(f"{row['width']:5.0f} {row['inflow']:4.0f} {row['outflow']:4.0f} "
              f"{row['n_particles']:9d} {row['cd_mean']:7.3f} "
              f"{change(row['cd_change']):>7} {row['cd_pressure']:8.3f} "
              f"{row['cd_repulsion']:8.3f} {row['cd_viscous']:8.3f} {row['strouhal']:7.4f} "
              f"{change(row['strouhal_change']):>7} {row['cl_amplitude']:7.3f}"
              + ("  (stored)" if "stored_from" in row else ""))
    print("the parts of Cd from: " + "; ".join(sorted({row["parts_from"] for row in rows})))

    out = {
        "what": f"Re = 100 graded ({CASE}): Cd, its parts and St against the inflow and "
                "outflow distances and the width (issue 6, the widest-domain Cd)",
        "window": [args.start, end],
        "runs": rows,
        "git": git_revision(HERE.parents[1]),
    }
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "distances.json").write_text(json.dumps(out, indent=2, allow_nan=False)
                                                 + "\n")

    fig, axes = plots.new_figure(1, 2, width=11, height=4.5)
    drag, strouhal = axes[0, 0], axes[0, 1]
    for width in sorted({row["width"] for row in rows}):
        chosen = [row for row in rows
                  if row["width"] == width and math.isclose(row["outflow"], outflow0)]
        if chosen:
            inflow = [row["inflow"] for row in chosen]
            drag.plot(inflow, [row["cd_mean"] for row in chosen], "o-",
                      label=f"{width:g} D wide")
            strouhal.plot(inflow, [row["strouhal"] for row in chosen], "o-",
                          label=f"{width:g} D wide")
        for row in rows:
            if row["width"] == width and not math.isclose(row["outflow"], outflow0):
                text = f"{width:g} D, outflow {row['outflow']:g} D"
                drag.plot([row["inflow"]], [row["cd_mean"]], "s", label=text)
                strouhal.plot([row["inflow"]], [row["strouhal"]], "s", label=text)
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
