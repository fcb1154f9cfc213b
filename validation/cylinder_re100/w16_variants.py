"""Re = 100, 16 D graded: the paper's settings against variants of its models (beyond the
paper), for the widest-domain Cd target of issue 6.

The paper's run (eq. 7 viscosity, Monaghan's repulsion) is the one in ``results.json`` (its
stored Cl and Cd history, ``cl_histories``). Each variant is a run folder of the 16 D graded
geometry with some models changed by ``--set``: Morris's viscous operator
(``physics.physical_viscosity.form = "morris"``) and particle shifting in place of the
repulsion (``cases/cylinder_re100_graded_shifting.toml`` widened to 16 D). A variant is
labelled by what its case file says, not by its folder name, and must have the paper run's
``[setup]`` (the 16 D geometry, spacing and start) key for key. For each averaging window (from
``--from`` to the end) the script prints Cd, the lift's St and amplitude of every run, and
each variant's drag parts (the mean of the outputs' instantaneous wall forces; the paper
run's parts over t >= 40 are in the README). The 16 D and 32 D paper runs gave the same Cd
(1.494, 1.495), so 16 D stands for the widest.

Usage (from the repository root)::

    python validation/cylinder_re100/w16_variants.py runs/re100m/cylinder_re100_graded_w16 \\
        runs/re100s/shift_morris_w16 --from 40 50 60

Writes ``w16_variants.json`` and ``w16_variants.png`` next to this file (or ``--out-dir``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
from throughflow import plots
from throughflow.analysis.shedding import shedding
from throughflow.case import case_from_dict, load_case
from throughflow.io.run_dir import load_run
from throughflow.provenance import git_revision

HERE = Path(__file__).resolve().parent
PAPER_CASE = "cylinder_re100_graded_w16"
PAPER_LABEL = "eq. 7 + repulsion (paper)"
UNCONFINED_CD = 1.34
CD_TARGET = 0.05  # within 5% of 1.34 at the widest domain
PARTS = ("pressure", "repulsion", "viscous", "artificial")
SUMMARY_KEYS = ("strouhal", "cd_mean", "cd_pressure", "cd_repulsion", "cd_viscous",
                "cl_amplitude", "n_periods", "largest_hole_dx", "particles_inside_body",
                "mass_budget_error", "t_end", "n_particles", "wall_seconds")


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


def variant_label(case: dict[str, Any]) -> str:
    """What a run changed against the paper's models, read from its case file."""
    physics = case.get("physics", {})
    form = (physics.get("physical_viscosity") or {}).get("form", "eq7")
    viscosity = "Morris" if form == "morris" else "eq. 7"
    # case.json holds every model's section; one that is off is null.
    stabilisers = [name for key, name in (("repulsion", "repulsion"),
                                          ("particle_shifting", "shifting"))
                   if physics.get(key) is not None]
    return " + ".join([viscosity, *stabilisers])


def load_variant(folder: Path, geometry: dict[str, Any]) -> tuple[str, Any, np.ndarray]:
    """A finished run with the paper run's ``[setup]`` (``geometry``): its label, the run,
    and its [t, cd, cl] history."""
    run = load_run(folder)
    if not run.summary:
        raise SystemExit(f"{folder} has no summary.json: the run did not finish")
    setup = case_from_dict(run.case).to_dict()["setup"]
    differing = sorted(key for key in setup.keys() | geometry.keys()
                       if setup.get(key) != geometry.get(key))
    if differing:
        sets = " ".join(f"--set setup.{key}={geometry.get(key)!r}" for key in differing)
        raise SystemExit(f"{folder} has another [setup] than {PAPER_CASE}: rerun it with {sets}")
    return variant_label(run.case), run, np.array(run.summary["cd_history"], dtype=float)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="+", help="run folders of 16 D variants")
    parser.add_argument("--from", dest="starts", type=float, nargs="+", default=[40.0, 60.0],
                        help="averaging windows start here (D/U) and end at the run's end")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args()

    stored = json.loads((HERE / "results.json").read_text())
    paper = np.array(stored["cl_histories"][PAPER_CASE], dtype=float)
    geometry = load_case(HERE.parents[1] / "cases" / f"{PAPER_CASE}.toml").to_dict()["setup"]
    variants = [load_variant(folder, geometry) for folder in args.runs]
    labels = [label for label, _, _ in variants]
    if len(set(labels)) < len(labels) or PAPER_LABEL in labels:
        raise SystemExit(f"two runs have the same models ({', '.join(labels)}): give each "
                         "variant once")
    histories = [(PAPER_LABEL, paper)] + [(label, history) for label, _, history in variants]

    windows = []
    for start in args.starts:
        windows.append({
            "runs": {label: window_figures(history, start) for label, history in histories},
            "parts": {label: drag_parts(run, start) for label, run, _ in variants},
        })
    width = max(len(label) for label, _ in histories)
    print(f"{'window':>12} {'models':>{width}} {'Cd':>7} {'vs 1.34':>8} {'St':>7} "
          f"{'St cross':>8} {'periods':>7} {'Cl amp':>7}")
    for w in windows:
        for label, f in w["runs"].items():
            print(f"{f['from']:5.0f}-{f['to']:<6.0f} {label:>{width}} {f['cd_mean']:7.3f} "
                  f"{100 * f['cd_rel_error']:+7.1f}% {f['strouhal']:7.4f} "
                  f"{f['strouhal_crossings']:8.4f} {f['n_periods']:7d} {f['cl_amplitude']:7.3f}")
        for label, parts in w["parts"].items():
            text = " / ".join(f"{k} {v:.3f}" for k, v in parts.items())
            print(f"{'':12} {label} parts: {text}")

    out = {
        "what": "Re = 100, 16 D graded, the paper's models against variants (issue 6, "
                "widest-domain Cd)",
        "unconfined_cd": UNCONFINED_CD, "cd_target_rel": CD_TARGET,
        "variants": {label: {"run": str(folder),
                             "summary": {key: run.summary.get(key) for key in SUMMARY_KEYS}}
                     for (label, run, _), folder in zip(variants, args.runs, strict=True)},
        "windows": windows,
        "met": [{label: abs(f["cd_rel_error"]) <= CD_TARGET for label, f in w["runs"].items()}
                for w in windows],
        "git": git_revision(HERE.parents[1]),
    }
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "w16_variants.json").write_text(json.dumps(out, indent=2) + "\n")

    fig, axes = plots.new_figure(2, 1, width=9, height=6)
    for label, history in histories:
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
    fig.suptitle("Re = 100, 16 D graded: the paper's models and variants")
    print("wrote", plots.save(fig, args.out_dir / "w16_variants.png"))


if __name__ == "__main__":
    main()
