"""The paper's Re = 40 cylinder (section 6.2, Figs. 7-9) against the finite-volume reference.

Runs ``cases/cylinder_re40_prescribed.toml`` (paper set-up (a)),
``cases/cylinder_re40_nonreflecting.toml`` (set-up (b)) and, beyond the paper,
``cases/cylinder_re40_shifting.toml`` ((b) with particle shifting in place of the repulsive
term) as they stand through the Python API,
exactly what ``throughflow run CASE`` runs, and puts their figures beside the reference of the
same geometry (``../shared/reference/cylinder_re40_w8``: OpenFOAM, incompressible,
mesh-converged) and the issue's targets:

* steady symmetric wake, |cl_mean| < 0.01;
* Cd within 3% of 1.87, recirculation length within 5% of 2.08 D, separation angle within
  2 degrees of 53.7 (from the rear), cp(theta) within 0.05 of the reference at every theta
  (``cp_inletavg``: p_inf the mean pressure over the inflow face, as the summary's p_inf);
* the non-reflecting set-up cuts ``cp_rms_mean`` at least 5x against the prescribed one;
* no fluid particle inside the body; a steady run in under 15 minutes (wall time and
  particle-steps/s reported).

``--spacing`` adds a resolution study: the non-reflecting case (or ``--study-case``) at each
dx / D given (Cd and L/D against dx).

Writes, next to this file (or into ``--out-dir``): ``results.json``, ``cp_theta.png`` (both
set-ups with RMS error bars over the reference, as the paper's Figs. 7-8), ``forces.png``
(Cd(t), Cl(t)), ``speed.png`` (|u|/U near the body for the non-reflecting run, Fig. 9) and
``speed_shifting.png`` (the same for the shifting run).

Usage (from the repository root)::

    python validation/cylinder_re40/run.py
    python validation/cylinder_re40/run.py --runs-dir runs/cylinder   # keep the run folders
    python validation/cylinder_re40/run.py --spacing 0.11 0.075 0.05  # add the resolution study
    python validation/cylinder_re40/run.py --from-runs runs/cylinder   # re-analyse run folders

``--from-runs DIR`` reads the run folders a previous ``--runs-dir DIR`` left (their
``summary.json`` and last snapshot) instead of running; resolution-study folders there
(``<case>_dx<spacing>``) are picked up too.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import math
import os
import platform
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import throughflow
from throughflow import plots
from throughflow.case import load_case
from throughflow.io.run_dir import load_run
from throughflow.provenance import core_library, git_revision
from throughflow.runner import RunResult, run
from throughflow.setups.cylinder_plots import draw_cp, draw_forces, draw_speed

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
REFERENCE = REPO.parent / "shared" / "reference" / "cylinder_re40_w8"
CASES = ("cylinder_re40_prescribed", "cylinder_re40_nonreflecting")  # the paper's (a), (b)
SHIFTING = "cylinder_re40_shifting"  # beyond the paper: (b) with particle shifting
ALL_CASES = (*CASES, SHIFTING)
TARGETS = {"cd_rel": 0.03, "recirculation_rel": 0.05, "separation_deg": 2.0, "cp_abs": 0.05,
           "cl_abs": 0.01, "rms_cut": 5.0, "wall_minutes": 15.0}


def reference() -> dict[str, Any]:
    summary = json.loads((REFERENCE / "summary.json").read_text())
    with (REFERENCE / "cp_theta.csv").open() as file:
        rows = list(csv.DictReader(file))
    theta = np.array([float(r["theta_deg"]) for r in rows])
    cp = np.array([float(r["cp_inletavg"]) for r in rows])
    return {"best": summary["best"], "theta": theta, "cp": cp}


def compare(summary: dict[str, Any], ref: dict[str, Any]) -> dict[str, Any]:
    """The summary's figures against the reference and the targets."""
    best = ref["best"]
    out: dict[str, Any] = {}
    cd = summary.get("cd_mean")
    if cd is not None:
        error = cd / best["Cd"] - 1.0
        out["cd"] = {"sph": cd, "reference": best["Cd"], "rel_error": error,
                     "met": abs(error) <= TARGETS["cd_rel"],
                     "sph_pressure": summary.get("cd_pressure"),
                     # the repulsion and the wall contact force, apart from the pressure
                     # since they had a part of their own (absent in older runs' summaries)
                     "sph_repulsion": summary.get("cd_repulsion"),
                     "reference_pressure": best["Cd_pressure"],
                     "sph_viscous": summary.get("cd_viscous"),
                     "reference_viscous": best["Cd_viscous"]}
    length = summary.get("recirculation_length")
    if length is not None:
        error = length / best["L_over_D"] - 1.0
        out["recirculation_length"] = {"sph": length, "reference": best["L_over_D"],
                                       "rel_error": error,
                                       "met": abs(error) <= TARGETS["recirculation_rel"]}
    angle = summary.get("separation_angle_deg")
    if angle is not None:
        error = angle - best["separation_angle_deg"]
        out["separation_angle_deg"] = {"sph": angle, "reference": best["separation_angle_deg"],
                                       "error": error,
                                       "met": abs(error) <= TARGETS["separation_deg"]}
    shear_angle = summary.get("separation_angle_shear_deg")
    if shear_angle is not None:
        error = shear_angle - best["separation_angle_deg"]
        out["separation_angle_shear_deg"] = {
            "sph": shear_angle, "reference": best["separation_angle_deg"], "error": error,
            "met": abs(error) <= TARGETS["separation_deg"]}
    # cp by MLS interpolation of the fluid pressure (the definition; linear and
    # quadratic) and from the force on the wall particles (the traction, consistent with
    # the pressure drag)
    for key, name in (("cp_theta", "cp"), ("cp_theta_quadratic", "cp_quadratic"),
                      ("cp_theta_traction", "cp_traction")):
        table = np.array(summary.get(key) or [], dtype=float).reshape(-1, 3)
        if table.size:
            out[name] = cp_deviation(table, ref)
    cl = summary.get("cl_mean")
    if cl is not None:
        out["cl_mean"] = {"sph": cl, "met": abs(cl) < TARGETS["cl_abs"]}
    out["steady"] = summary.get("steady")
    out["steady_change"] = summary.get("steady_change")
    out["particles_inside_body"] = summary.get("particles_inside_body")
    out["mass_budget_error"] = summary.get("mass_budget_error")
    out["cp_rms_mean"] = summary.get("cp_rms_mean")
    out["wall_seconds"] = summary.get("wall_seconds")
    out["particle_steps_per_second"] = summary.get("particle_steps_per_second")
    out["n_steps"] = summary.get("n_steps")
    out["n_particles"] = summary.get("n_particles")
    out["failed"] = summary.get("failed")
    return out


def cp_deviation(table: np.ndarray, ref: dict[str, Any]) -> dict[str, Any]:
    """A [theta, cp_mean, cp_rms] table against the reference cp(theta); ``cd_pressure``
    is its integral, -int cp cos(theta) d(theta) over both halves / 2."""
    cp_ref = np.interp(table[:, 0], ref["theta"], ref["cp"])
    deviation = table[:, 1] - cp_ref
    worst = int(np.argmax(np.abs(deviation)))
    t = np.radians(table[:, 0])
    return {"max_abs_deviation": float(np.abs(deviation).max()),
            "at_theta": float(table[worst, 0]),
            "mean_abs_deviation": float(np.abs(deviation).mean()),
            "front_stagnation_sph": float(table[0, 1]),
            "front_stagnation_reference": float(cp_ref[0]),
            "rear_sph": float(table[-1, 1]), "rear_reference": float(cp_ref[-1]),
            "cd_pressure": float(np.trapezoid(table[:, 1] * np.cos(t), t)),
            "met": float(np.abs(deviation).max()) <= TARGETS["cp_abs"]}


@dataclass
class StoredRun:
    """The parts of a RunResult the comparison and the plots read, from a run folder."""

    summary: dict[str, Any]
    boundaries: str
    final: dict[str, np.ndarray]
    time: float


def stored(path: Path) -> StoredRun:
    folder = load_run(path)
    last = folder.snapshot(-1) if folder.snapshots else None
    return StoredRun(summary=folder.summary,
                     boundaries=folder.case.get("setup", {}).get("boundaries", "?"),
                     final=dict(last.arrays) if last is not None else {},
                     time=float(last.time) if last is not None else math.nan)


def cp_tables(summary: dict[str, Any]) -> dict[str, Any]:
    return {key: summary.get(key)
            for key in ("cp_theta", "cp_theta_quadratic", "cp_theta_traction")}


def plot_study(study: list[dict[str, Any]], ref: dict[str, Any], out_dir: Path) -> list[str]:
    """cp(theta) of the resolution study's runs that hold their cp tables: MLS (markers)
    and from the wall force (lines)."""
    rows = [row for row in study if row.get("cp_theta")]
    if not rows:
        return []
    fig, axes = plots.new_figure(1, 1, width=8, height=5)
    ax = axes[0, 0]
    ax.plot(ref["theta"], ref["cp"], "k-", lw=1.5, label="finite volume (OpenFOAM)")
    for k, row in enumerate(rows):
        color = f"C{k}"
        label = f"{row['case']}, dx = {row['spacing_ratio']:.3g} D"
        table = np.array(row["cp_theta"], dtype=float)
        ax.plot(table[:, 0], table[:, 1], "o", ms=3, color=color, label=f"{label}: MLS")
        if row.get("cp_theta_traction"):
            table = np.array(row["cp_theta_traction"], dtype=float)
            ax.plot(table[:, 0], table[:, 1], "-", color=color, label=f"{label}: wall force")
    ax.set_xlabel("theta from the front stagnation point (deg)")
    ax.set_ylabel("cp")
    ax.set_xlim(0, 180)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8)
    fig.suptitle("Re = 40 cylinder, resolution study: surface pressure (time mean)")
    return [str(plots.save(fig, out_dir / "cp_theta_resolution.png"))]


def kept_run(name: str, previous: dict[str, Any]) -> StoredRun:
    """A case's cp tables from an earlier results.json (no force history, no snapshot)."""
    summary = {key: (previous.get(key) or {}).get(name)
               for key in ("cp_theta", "cp_theta_traction")}
    boundaries = load_case(REPO / "cases" / f"{name}.toml").setup.boundaries
    return StoredRun(summary=summary, boundaries=boundaries, final={}, time=math.nan)


def from_result(result: RunResult) -> StoredRun:
    return StoredRun(summary=result.summary, boundaries=result.case.setup.boundaries,
                     final=result.final, time=result.time)


def run_case(name: str, overrides: list[str], runs_dir: Path | None,
             label: str | None = None) -> RunResult:
    case = load_case(REPO / "cases" / f"{name}.toml", overrides)
    out = None if runs_dir is None else runs_dir / (label or name)
    print(f"running {name} {' '.join(overrides)}", flush=True)
    return run(case, out_dir=out, progress=sys.stderr.isatty(), raise_on_failure=False)


def plot(results: dict[str, StoredRun], ref: dict[str, Any], out_dir: Path) -> list[str]:
    fig, axes = plots.new_figure(1, 1, width=8, height=5)
    ax = axes[0, 0]
    ax.plot(ref["theta"], ref["cp"], "k-", lw=1.5, label="finite volume (OpenFOAM)")
    for name, style in zip(ALL_CASES, ({"fmt": "s", "ms": 3, "color": "C3"},
                                       {"fmt": "o", "ms": 3, "color": "C0"},
                                       {"fmt": "^", "ms": 3, "color": "C2"}), strict=True):
        if name in results:
            label = results[name].boundaries
            if name == SHIFTING:  # the same boundaries as (b): say what differs
                label = "giles, particle shifting (beyond the paper)"
            draw_cp(ax, results[name].summary, label, **style)
    ax.legend()
    fig.suptitle("Re = 40 cylinder: surface pressure (time mean, RMS error bars)")
    paths = [plots.save(fig, out_dir / "cp_theta.png")]

    with_forces = {name: r for name, r in results.items() if r.summary.get("cd_history")}
    if with_forces:
        fig, axes = plots.new_figure(len(with_forces), 1, width=9, height=2.8 * len(with_forces))
        for ax, (name, result) in zip(axes[:, 0], with_forces.items(), strict=True):
            draw_forces(ax, result.summary, "")
            ax.axhline(ref["best"]["Cd"], color="k", lw=0.8, ls="--")
            ax.set_title(name, fontsize=9)
            ax.set_ylim(-0.5, 4.0)
            ax.legend(fontsize=8)
        paths.append(plots.save(fig, out_dir / "forces.png"))

    for name, file in ((CASES[1], "speed.png"), (SHIFTING, "speed_shifting.png")):
        if name not in results or not results[name].final:
            continue
        result = results[name]
        fig, axes = plots.new_figure(1, 1, width=9, height=5)
        contours = draw_speed(axes[0, 0], result.final, 1.0, 0.5)
        fig.colorbar(contours, ax=axes[0, 0], label="|u| / U")
        fig.suptitle(f"{name}: speed at t U/D = {result.time:.4g}")
        paths.append(plots.save(fig, out_dir / file))
    return [str(p) for p in paths]


def rms_cut_by_theta(tables: list[list[list[float]] | None]) -> dict[str, Any] | None:
    """The cut of the cp RMS, prescribed over non-reflecting, from two [theta, cp, rms]
    tables: of the means over theta (what ``cp_rms_mean`` compares), and its range over
    theta (the paper's "1.7 to 8")."""
    if not all(tables):
        return None
    prescribed, giles = (np.array(t)[:, 2] for t in tables)  # type: ignore[arg-type]
    by_theta = prescribed / giles
    return {"ratio": float(prescribed.mean() / giles.mean()),
            "min_over_theta": float(by_theta.min()), "max_over_theta": float(by_theta.max())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=Path, default=HERE)
    parser.add_argument("--runs-dir", type=Path, default=None)
    parser.add_argument("--spacing", type=float, nargs="*", default=[],
                        help="dx / D values for the resolution study (of --study-case)")
    parser.add_argument("--study-case", choices=[CASES[1], SHIFTING], default=CASES[1],
                        help="the case of the resolution study")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        help="an override for every run, e.g. --set time.end=40")
    parser.add_argument("--from-runs", type=Path, default=None,
                        help="re-analyse the run folders in this directory instead of running")
    parser.add_argument("--keep-missing", action="store_true",
                        help="with --from-runs: keep the figures (and cp tables) of the cases "
                             "and resolution-study runs that have no folder there from the "
                             "existing results.json")
    args = parser.parse_args()
    ref = reference()
    if args.from_runs is not None:
        results = {name: stored(args.from_runs / name) for name in ALL_CASES
                   if (args.from_runs / name / "summary.json").exists()}
    else:
        results = {name: from_result(run_case(name, args.overrides, args.runs_dir))
                   for name in ALL_CASES}
    figures = {name: compare(r.summary, ref) for name, r in results.items()}
    previous = {}
    if args.keep_missing and (args.out_dir / "results.json").exists():
        previous = json.loads((args.out_dir / "results.json").read_text())
        for name in ALL_CASES:
            if name not in results and name in previous.get("cases", {}):
                figures[name] = previous["cases"][name]
                results[name] = kept_run(name, previous)
    rms = [figures.get(n, {}).get("cp_rms_mean") for n in CASES]
    cut = rms[0] / rms[1] if all(v for v in rms) else None
    cut_traction = rms_cut_by_theta([results[n].summary.get("cp_theta_traction") if n in results
                                     else None for n in CASES])
    study = []
    if args.from_runs is not None:
        for name in (CASES[1], SHIFTING):
            for folder in sorted(args.from_runs.glob(f"{name}_dx*")):
                if (folder / "summary.json").exists():
                    summary = stored(folder).summary
                    study.append({"case": name, "spacing_ratio": summary.get("dx"),
                                  **compare(summary, ref), **cp_tables(summary)})
    found = {(row["case"], round(row["spacing_ratio"], 3)) for row in study}
    study += [row for row in previous.get("resolution_study", [])
              if (row["case"], round(row["spacing_ratio"], 3)) not in found]
    study.sort(key=lambda row: (row["case"], -row["spacing_ratio"]))
    for spacing in args.spacing:
        name = args.study_case
        r = run_case(name, [*args.overrides, f"setup.spacing_ratio={spacing}"],
                     args.runs_dir, f"{name}_dx{spacing:g}")
        study.append({"case": name, "spacing_ratio": spacing, **compare(r.summary, ref),
                      **cp_tables(r.summary)})
    out = {
        "what": "Re = 40 cylinder, M = 0.1, periodic width 8 D, against OpenFOAM of the same "
                "geometry (reference/cylinder_re40_w8)",
        "targets": TARGETS,
        "cases": figures,
        "cp_rms_cut_nonreflecting_vs_prescribed": {"ratio": cut,
                                                   "met": cut is not None
                                                   and cut >= TARGETS["rms_cut"]},
        "cp_rms_cut_traction": cut_traction,
        "resolution_study": study,
        "cp_theta": {name: r.summary.get("cp_theta") for name, r in results.items()},
        "cp_theta_traction": {name: r.summary.get("cp_theta_traction")
                              for name, r in results.items()},
        "source": "run folders in " + str(args.from_runs) if args.from_runs else "runs",
        "plots": plot(results, ref, args.out_dir) + plot_study(study, ref, args.out_dir),
        "provenance": {"git": git_revision(REPO), "core": core_library(),
                       "version": throughflow.__version__, "python": platform.python_version(),
                       "machine": platform.machine(), "overrides": args.overrides,
                       "cpu_count": os.cpu_count(),
                       "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")},
    }
    (args.out_dir / "results.json").write_text(json.dumps(out, indent=1, default=float))
    for name, f in figures.items():
        print(name, json.dumps({k: v for k, v in f.items() if isinstance(v, dict)}, default=float))
    print("cp_rms cut:", cut, "math check", math.isfinite(cut or math.nan))


if __name__ == "__main__":
    main()
