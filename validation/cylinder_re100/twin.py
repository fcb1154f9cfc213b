"""Re = 100: a graded run against its uniform twin of the same width, over the same windows,
against issue 6's "same St within 2% at <= 1/3 of the cost".

The two runs must be ``cases/cylinder_re100_graded.toml`` and
``cases/cylinder_re100_uniform.toml`` with the same keys outside the grading (the spacings and
where the rows coarsen): same width, inflow face, physics, time step, trigger and end. The
script refuses a pair that differs anywhere else and names the keys. The cost is the whole
run's wall time (both runs end at the same time); the runs should have had the machine to
themselves, one after the other, on the same thread count. Where part of a run shared the
machine, ``--logs`` with ``--cost-from T`` also takes the cost over t >= T only, from the
progress bars the two runs printed (``throughflow run ... > LOG 2>&1``).

Usage (from the repository root)::

    python validation/cylinder_re100/twin.py runs/s37/graded_w32 runs/s37/uniform_w32 \\
        --window 35 85 --logs runs/s37/graded_w32.log runs/s37/uniform_w32.log --cost-from 20

Writes ``twin_w<W>.json`` and ``twin_w<W>.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
from resolution import comparable, load_finished, run_record, window_figures
from throughflow import plots
from throughflow.case import case_from_dict
from throughflow.provenance import git_revision
from throughflow.run_control import flatten_tables
from widest import label_force_axes

HERE = Path(__file__).resolve().parent
CASES = ("cylinder_re100_graded", "cylinder_re100_uniform")
# issue 6: the same St within 2% at no more than a third of the uniform twin's cost
STROUHAL_TOLERANCE, COST_TARGET = 0.02, 1.0 / 3.0
# What may differ between the twins: the grading, and how each run is analysed.
FREE_KEYS = ("spacing_ratio", "coarse_spacing_ratio", "fine_half_width", "coarse_from",
             "average_from", "steady_span", "steady_tolerance")


def arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("graded", type=Path, help="the finished graded run")
    parser.add_argument("uniform", type=Path, help="the finished uniform run")
    parser.add_argument("--window", nargs=2, type=float, action="append", metavar=("FROM", "TO"),
                        help="an averaging window in D/U (repeat for several; default 35 85)")
    parser.add_argument("--logs", nargs=2, type=Path, metavar=("GRADED_LOG", "UNIFORM_LOG"),
                        help="the two runs' progress output, for --cost-from")
    parser.add_argument("--cost-from", type=float, metavar="T",
                        help="also take the cost over t >= T only, from --logs")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args()
    if (args.logs is None) != (args.cost_from is None):
        parser.error("--logs and --cost-from go together")
    return args


# a progress bar's update: "t=12.5/85 [13:26<..." (the elapsed time as [H:]MM:SS)
PROGRESS = re.compile(r"t=([0-9.eE+-]+)/[0-9.eE+-]+ \[((?:\d+:)?\d+:\d+)<")


def seconds_after(log: Path, start: float) -> float:
    """Wall seconds a run took from t = start to its last update, read from its progress
    bar's updates in ``log``."""
    points = []
    for t, elapsed in PROGRESS.findall(log.read_text(errors="replace")):
        parts = [int(x) for x in elapsed.split(":")]
        points.append((float(t), sum(v * 60 ** k for k, v in enumerate(reversed(parts)))))
    after = [p for p in points if p[0] >= start - 1e-9]
    if len(after) < 2:
        raise SystemExit(f"{log}: no progress updates from t = {start:g} on")
    return float(after[-1][1] - after[0][1])


def check_twins(graded: Any, uniform: Any) -> None:
    """Refuse two runs that are not the twin case files alike outside the grading."""
    for run, name in zip((graded, uniform), CASES, strict=True):
        if run.case["case"]["name"] != name:
            raise SystemExit(f"{run.path} is a run of {run.case['case']['name']!r}, not {name!r}: "
                             "give the graded run first, then the uniform one")
    ours, theirs = (flatten_tables(comparable(case_from_dict(run.case).to_dict(), FREE_KEYS))
                    for run in (graded, uniform))
    differing = [f"{key}: graded {ours.get(key)!r}, uniform {theirs.get(key)!r}"
                 for key in sorted(ours.keys() | theirs.keys()) if ours.get(key) != theirs.get(key)]
    if differing:
        raise SystemExit("the two runs differ outside the grading, so they are not twins ("
                         + "; ".join(differing) + "): rerun one with the other's keys (--set)")
    ends = [float(run.summary["t_end"]) for run in (graded, uniform)]
    if not np.isclose(*ends):
        raise SystemExit(f"the runs end at t = {ends[0]:g} and {ends[1]:g}: the cost compares "
                         "whole runs, so run both to the same end")


def main() -> None:
    args = arguments()
    windows = args.window or [[35.0, 85.0]]
    graded, uniform = load_finished(args.graded), load_finished(args.uniform)
    check_twins(graded, uniform)
    setup = graded.case["setup"]
    width = float(setup["width"]) / float(setup["diameter"])

    records = {}
    for role, folder, run in (("graded", args.graded, graded), ("uniform", args.uniform, uniform)):
        records[role] = {**run_record(folder, run),
                         "particle_steps_per_second": run.summary["particle_steps_per_second"],
                         "windows": [{"window": [a, b], **window_figures(run, a, b)}
                                     for a, b in windows]}
    cost_ratio = records["graded"]["wall_seconds"] / records["uniform"]["wall_seconds"]
    late_cost = None
    if args.logs:
        late = [seconds_after(log, args.cost_from) for log in args.logs]
        late_cost = {"from": args.cost_from, "graded_seconds": late[0],
                     "uniform_seconds": late[1], "ratio": late[0] / late[1]}
    comparison = []
    for g, u in zip(records["graded"]["windows"], records["uniform"]["windows"], strict=True):
        st_difference = g["strouhal"] / u["strouhal"] - 1.0
        comparison.append({"window": g["window"], "strouhal_difference": st_difference,
                           "cd_difference": g["cd_mean"] / u["cd_mean"] - 1.0,
                           "cl_amplitude_difference": g["cl_amplitude"] / u["cl_amplitude"] - 1.0,
                           "strouhal_met": abs(st_difference) <= STROUHAL_TOLERANCE})

    print(f"Re = 100 at {width:g} D: graded ({args.graded}) against uniform ({args.uniform})")
    for role, record in records.items():
        print(f"  {role:<8} {record['n_particles']:>8,} particles, {record['n_steps']:,} steps, "
              f"{record['wall_seconds']:,.0f} s on {record['threads']} threads "
              f"({record['particle_steps_per_second']:.3g} particle-steps/s), largest hole "
              f"{record['largest_hole_dx']:.2f} dx, {record['particles_inside_body']} inside")
    for k, c in enumerate(comparison):
        g, u = records["graded"]["windows"][k], records["uniform"]["windows"][k]
        print(f"  t {c['window'][0]:g}-{c['window'][1]:g}: St {g['strouhal']:.4f} against "
              f"{u['strouhal']:.4f} ({100 * c['strouhal_difference']:+.2f}%, "
              f"{'met' if c['strouhal_met'] else 'not met'}; crossings "
              f"{g['strouhal_crossings']:.4f} / {u['strouhal_crossings']:.4f}, "
              f"{g['n_periods']} / {u['n_periods']} periods); Cd {g['cd_mean']:.3f} / "
              f"{u['cd_mean']:.3f} ({100 * c['cd_difference']:+.1f}%); Cl amplitude "
              f"{g['cl_amplitude']:.3f} / {u['cl_amplitude']:.3f}")
    # with --cost-from, the late stretch is the measure (the whole run's time may hold a
    # pause or a shared machine); else the whole run
    judged = late_cost["ratio"] if late_cost else cost_ratio
    print(f"  cost (wall time of the whole run): graded / uniform = {cost_ratio:.3f}")
    if late_cost:
        print(f"  cost over t >= {late_cost['from']:g} (progress bars): "
              f"{late_cost['graded_seconds']:,.0f} s / {late_cost['uniform_seconds']:,.0f} s = "
              f"{late_cost['ratio']:.3f}")
    print(f"  cost {judged:.3f}: {'met' if judged <= COST_TARGET else 'not met'} (target <= 1/3)")

    out = {"what": f"Re = 100, graded against its uniform twin at {width:g} D (issue 6)",
           "targets": {"strouhal_difference": STROUHAL_TOLERANCE, "cost_ratio": COST_TARGET},
           "graded": records["graded"], "uniform": records["uniform"],
           "comparison": comparison, "cost_ratio_whole_run": cost_ratio,
           "cost_late": late_cost, "cost_ratio": judged,
           "cost_judged_on": f"t >= {late_cost['from']:g}" if late_cost else "the whole run",
           "cost_met": judged <= COST_TARGET, "git": git_revision(HERE.parents[1])}
    args.out_dir.mkdir(parents=True, exist_ok=True)
    stem = f"twin_w{width:g}"
    (args.out_dir / f"{stem}.json").write_text(json.dumps(out, indent=2, allow_nan=False) + "\n")

    fig, axes = plots.new_figure(2, 1, width=9, height=6)
    drag, lift = axes[0, 0], axes[1, 0]
    for role, run in (("graded", graded), ("uniform", uniform)):
        history = np.array(run.summary["cd_history"], dtype=float)
        label = f"{role}, {records[role]['n_particles']:,} particles"
        settled = history[history[:, 0] > 5.0]  # the start-up's drag peak would flatten it
        drag.plot(settled[:, 0], settled[:, 1], lw=0.9, label=label)
        lift.plot(history[:, 0], history[:, 2], lw=0.9, label=label)
    for start, stop in windows:
        for ax in (drag, lift):
            ax.axvspan(start, stop, color="C2", alpha=0.06)
    label_force_axes(drag, lift)
    fig.suptitle(f"Re = 100 at {width:g} D: graded against uniform (shaded: averaging windows)")
    print("wrote", plots.save(fig, args.out_dir / f"{stem}.png"))


if __name__ == "__main__":
    main()
