"""Long-run soak (issue 7): the Re = 40 cylinder with Giles zones for 1e5 steps.

Runs ``cases/cylinder_re40_nonreflecting.toml`` as ``throughflow run`` would, to about
490 D/U (just over 1e5 steps at dx = 0.11 D), with outputs every D/U, and logs from its
``diagnostics.csv``:

* the mass budget, |(M(t) - M(0)) - (in - out)| / M(0), at every output;
* the particle count (every kind), its range and its drift between early and late windows;
* the total (kinetic + internal) energy of every particle, and its drift between windows:
  the domain is open, so the energy is not conserved, but in a steady state it must not
  wander;
* the drag coefficient over consecutive 20 D/U windows (from the wall force).

Writes ``results.json`` and ``soak.png`` next to this file (or into ``--out-dir``).

Usage (from the repository root)::

    python validation/soak_cylinder/run.py                       # runs it (about an hour)
    python validation/soak_cylinder/run.py --runs-dir runs/soak  # keeps the run folder
    python validation/soak_cylinder/run.py --from-run runs/soak/cyl_1e5   # re-analyse
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import throughflow
from throughflow import plots
from throughflow.io.run_dir import load_run
from throughflow.provenance import git_revision

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CASE = REPO / "cases" / "cylinder_re40_nonreflecting.toml"
END = 490.0  # D/U: just over 1e5 steps (dt is about 0.00488 D/U)
TARGET_STEPS = 100_000
WINDOW = 20.0  # D/U, for the Cd windows
SETTLED = 60.0  # D/U: the wake has settled (the case averages from 60)
OVERRIDES = [f"time.end={END}", "time.output_interval=1.0", "setup.average_from=445",
             "output.snapshot_every=40"]


def run_case(folder: Path) -> None:
    command = [sys.executable, "-m", "throughflow.cli", "run", str(CASE), "--out", str(folder),
               *[arg for value in OVERRIDES for arg in ("--set", value)]]
    subprocess.run(command, check=True)


def windows(t: np.ndarray, values: np.ndarray, start: float, width: float) -> list[dict]:
    out = []
    lo = start
    while lo + width <= t[-1] + 1e-9:
        inside = (t > lo) & (t <= lo + width)
        out.append({"from": lo, "to": lo + width, "mean": float(np.mean(values[inside]))})
        lo += width
    return out


def analyse(folder: Path) -> dict[str, Any]:
    run_dir = load_run(folder)
    d = run_dir.diagnostics
    t = d["t"]
    m0 = d["domain_mass"][0]
    budget = np.abs((d["domain_mass"] - m0)
                    - (d["inlet.mass_through_face"] - d["outlet.mass_through_face"])) / m0
    count = d["n_particles"]
    energy = d["total_energy"]
    setup = run_dir.case["setup"]
    q = 0.5 * setup["density"] * setup["velocity"] ** 2
    cd = (d["wall_force_pressure_x"] + d["wall_force_viscous_x"]
          + d["wall_force_artificial_x"]) / (q * setup["diameter"])
    settled = t >= SETTLED
    early = settled & (t < SETTLED + 100.0)
    late = t > t[-1] - 100.0
    summary = run_dir.summary
    return {
        "case": str(CASE.relative_to(REPO)),
        "overrides": OVERRIDES,
        "n_steps": int(d["step"][-1]),
        "target_steps": TARGET_STEPS,
        "t_end": float(t[-1]),
        "wall_seconds": summary.get("wall_seconds"),
        "particle_steps_per_second": summary.get("particle_steps_per_second"),
        "failed": summary.get("failed"),
        "mass_budget_error_max": float(budget.max()),
        "particles": {"initial": int(count[0]), "min_settled": int(count[settled].min()),
                      "max_settled": int(count[settled].max()),
                      "mean_early": float(count[early].mean()),
                      "mean_late": float(count[late].mean()),
                      "drift_late_vs_early": float(count[late].mean() / count[early].mean()
                                                   - 1.0)},
        "energy": {"initial": float(energy[0]),
                   "mean_early": float(energy[early].mean()),
                   "mean_late": float(energy[late].mean()),
                   "drift_late_vs_early": float(energy[late].mean() / energy[early].mean()
                                                - 1.0),
                   "max_rel_deviation_settled": float(
                       np.max(np.abs(energy[settled] / energy[settled].mean() - 1.0)))},
        # Falls of the count by more than half an inflow column (73 particles) in one output
        # interval: see the README (the domain mass ramps up and drops by one column).
        "count_drops_at": t[1:][np.diff(count) < -36].tolist(),
        "domain_mass": {"min_settled": float(d["domain_mass"][settled].min()),
                        "max_settled": float(d["domain_mass"][settled].max())},
        "cd_windows": windows(t, cd, SETTLED, WINDOW),
        "particles_inside_body": summary.get("particles_inside_body"),
        "cd_mean_last_40": summary.get("cd_mean"),
        "series": {"t": t.tolist(), "mass_budget_error": budget.tolist(),
                   "n_particles": count.tolist(), "total_energy": energy.tolist(),
                   "cd": cd.tolist()},
    }


def plot(results: dict[str, Any], path: Path) -> Path:
    s = {key: np.asarray(value) for key, value in results["series"].items()}
    fig, axes = plots.new_figure(4, 1, width=7.0, height=9.0)
    panels = [("n_particles", "particles"), ("mass_budget_error", "mass budget error"),
              ("total_energy", "total energy"), ("cd", "Cd")]
    axes = axes[:, 0]
    for ax, (key, label) in zip(axes, panels, strict=True):
        ax.plot(s["t"], s[key], lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[3].set_ylim(1.5, 2.5)
    for w in results["cd_windows"]:
        axes[3].hlines(w["mean"], w["from"], w["to"], color="k", lw=1.5)
    axes[-1].set_xlabel("t U / D")
    axes[0].set_title(f"Re = 40 cylinder soak: {results['n_steps']} steps")
    return plots.save(fig, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--from-run", type=Path, help="analyse this run folder, do not run")
    parser.add_argument("--runs-dir", type=Path, default=REPO / "runs" / "soak")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args()
    folder = args.from_run or args.runs_dir / "cyl_1e5"
    if args.from_run is None:
        run_case(folder)
    results = analyse(folder)
    results["provenance"] = {"date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
                             "git": git_revision(REPO), "throughflow": throughflow.__version__}
    args.out_dir.mkdir(parents=True, exist_ok=True)
    with (args.out_dir / "results.json").open("w") as file:
        json.dump(results, file, indent=1, default=lambda v: None if isinstance(v, float)
                  and not math.isfinite(v) else v)
    plot(results, args.out_dir / "soak.png")
    brief = {k: v for k, v in results.items() if k not in ("series", "cd_windows")}
    print(json.dumps(brief, indent=1))
    print("Cd by window:", ", ".join(f"{w['mean']:.3f}" for w in results["cd_windows"]))


if __name__ == "__main__":
    main()
