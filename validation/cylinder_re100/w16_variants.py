"""Re = 100, 16 D graded: eq. 7's viscous operator against Morris's (beyond the paper;
``physics.physical_viscosity.form``), for the widest-domain Cd target of issue 6.

The eq. 7 run is the one in ``results.json`` (its stored Cl and Cd history,
``cl_histories``); the Morris run is a run folder of ``cylinder_re100_graded_w16`` with
``--set physics.physical_viscosity.form=morris`` and otherwise the same settings. For each
averaging window (from ``--from`` to the end) the script prints Cd, the lift's St and
amplitude for both, and for the Morris run the drag's parts (the mean of the outputs'
instantaneous wall forces; the eq. 7 run's parts over t >= 40 are in the README).
The 16 D and 32 D eq. 7 runs gave the same Cd (1.494, 1.495), so 16 D stands for the widest.

Usage (from the repository root)::

    python validation/cylinder_re100/viscous_forms.py runs/re100m/cylinder_re100_graded_w16

Writes ``viscous_forms.json`` and ``viscous_forms.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
from throughflow import plots
from throughflow.analysis.shedding import shedding
from throughflow.io.run_dir import load_run
from throughflow.provenance import git_revision

HERE = Path(__file__).resolve().parent
CASE = "cylinder_re100_graded_w16"
UNCONFINED_CD = 1.34
CD_TARGET = 0.05  # within 5% of 1.34 at the widest domain
PARTS = ("pressure", "repulsion", "viscous", "artificial")


def window_figures(history: np.ndarray, start: float) -> dict[str, Any]:
    """Cd mean, St and lift amplitude over t >= start of a [t, cd, cl] history (interval
    means between outputs, D = U = 1)."""
    inside = history[:, 0] >= start
    t, cd, cl = history[inside, 0], history[inside, 1], history[inside, 2]
    found = shedding(t, cl, 1.0, 1.0)
    return {"from": start, "to": float(t[-1]), "cd_mean": float(cd.mean()),
            "cd_rel_error": float(cd.mean() / UNCONFINED_CD - 1.0),
            "strouhal": float(found.strouhal),
            "strouhal_crossings": float(found.strouhal_crossings),
            "n_periods": found.n_periods, "cl_amplitude": found.amplitude}


def drag_parts(run: Any, start: float) -> dict[str, float]:
    """Cd's parts over t >= start: the mean of the outputs' wall forces (rho = U = D = 1)."""
    t = run.diagnostics["t"]
    inside = t >= start
    return {part: float(2.0 * run.diagnostics[f"wall_force_{part}_x"][inside].mean())
            for part in PARTS}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("morris_run", type=Path, help=f"a run folder of {CASE}, form = morris")
    parser.add_argument("--from", dest="starts", type=float, nargs="+", default=[40.0, 60.0],
                        help="averaging windows start here (D/U) and end at the run's end")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args()

    stored = json.loads((HERE / "results.json").read_text())
    paper = np.array(stored["cl_histories"][CASE], dtype=float)
    run = load_run(args.morris_run)
    if not run.summary:
        raise SystemExit(f"{args.morris_run} has no summary.json: the run did not finish")
    form = run.case.get("physics", {}).get("physical_viscosity", {}).get("form")
    if form != "morris":
        raise SystemExit(f"{args.morris_run} ran with form = {form!r}, not 'morris'")
    morris = np.array(run.summary["cd_history"], dtype=float)

    windows = []
    for start in args.starts:
        windows.append({"paper": window_figures(paper, start),
                        "morris": window_figures(morris, start),
                        "morris_parts": drag_parts(run, start)})
    print(f"{'window':>12} {'form':>7} {'Cd':>7} {'vs 1.34':>8} {'St':>7} {'St cross':>8} "
          f"{'periods':>7} {'Cl amp':>7}")
    for w in windows:
        for form_name in ("paper", "morris"):
            f = w[form_name]
            print(f"{f['from']:5.0f}-{f['to']:<6.0f} {form_name:>7} {f['cd_mean']:7.3f} "
                  f"{100 * f['cd_rel_error']:+7.1f}% {f['strouhal']:7.4f} "
                  f"{f['strouhal_crossings']:8.4f} {f['n_periods']:7d} {f['cl_amplitude']:7.3f}")
        parts = " / ".join(f"{k} {v:.3f}" for k, v in w["morris_parts"].items())
        print(f"{'':12} morris parts: {parts}")

    out = {
        "what": "Re = 100, 16 D graded, eq. 7 against Morris's viscous operator (issue 6, "
                "widest-domain Cd)",
        "unconfined_cd": UNCONFINED_CD, "cd_target_rel": CD_TARGET,
        "morris_run": str(args.morris_run), "morris_wall_seconds": run.summary.get("wall_seconds"),
        "morris_summary": {key: run.summary.get(key) for key in (
            "strouhal", "cd_mean", "cd_pressure", "cd_repulsion", "cd_viscous", "cl_amplitude",
            "n_periods", "largest_hole_dx", "particles_inside_body", "mass_budget_error",
            "t_end", "n_particles")},
        "windows": windows,
        "met": [abs(w["morris"]["cd_rel_error"]) <= CD_TARGET for w in windows],
        "git": git_revision(HERE.parents[1]),
    }
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "viscous_forms.json").write_text(json.dumps(out, indent=2) + "\n")

    fig, axes = plots.new_figure(2, 1, width=9, height=6)
    for history, label in ((paper, "eq. 7 (paper)"), (morris, "Morris")):
        axes[0, 0].plot(history[:, 0], history[:, 2], lw=0.8, label=label)
        axes[1, 0].plot(history[:, 0], history[:, 1], lw=0.8, label=label)
    axes[1, 0].axhline(UNCONFINED_CD, color="k", ls="--", lw=0.8, label="unconfined 1.34")
    axes[1, 0].set_ylim(1.0, 2.0)
    axes[0, 0].set_ylabel("Cl")
    axes[1, 0].set_ylabel("Cd")
    axes[1, 0].set_xlabel("t U / D")
    for ax in axes[:, 0]:
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Re = 100, 16 D graded: the two viscous operators")
    print("wrote", plots.save(fig, args.out_dir / "viscous_forms.png"))


if __name__ == "__main__":
    main()
