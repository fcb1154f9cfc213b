"""The Re = 40 cylinder with the paper's viscous operator (eq. 7) against Morris's, by spacing.

Reads finished run folders of ``cases/cylinder_re40_shifting.toml`` (each run's
``summary.json``: the form of the viscosity, the spacing and the figures), puts them beside
the finite-volume reference (``../shared/reference/cylinder_re40_w8``) and writes
``viscous_forms.json`` and ``viscous_forms.png`` (L/D, Cd and its parts against dx / D, one
line per form) next to this file, or into ``--out-dir``.

Usage (from the repository root; the runs' commands are in this folder's README)::

    python validation/cylinder_re40/viscous_forms.py RUN_DIR [RUN_DIR ...]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from throughflow import plots
from throughflow.io.run_dir import load_run

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from run import cp_deviation, reference  # noqa: E402  (this folder's comparison with the reference)

FIGURES = ("recirculation_length", "cd_mean", "cd_pressure", "cd_repulsion", "cd_viscous",
           "separation_angle_shear_deg", "separation_angle_deg", "cp_rms_mean", "cl_mean",
           "steady_change", "particles_inside_body", "wall_seconds", "n_particles")


def reference_figures() -> dict[str, float]:
    best = reference()["best"]
    return {"recirculation_length": best["L_over_D"], "cd_mean": best["Cd"],
            "cd_pressure": best["Cd_pressure"], "cd_viscous": best["Cd_viscous"],
            "separation_angle_deg": best["separation_angle_deg"]}


def read_run(folder: Path) -> dict:
    loaded = load_run(folder)
    summary, case = loaded.summary, loaded.case
    physics, setup = case["physics"], case["setup"]
    row = {"run": folder.name, "form": physics["physical_viscosity"].get("form", "paper"),
           "spacing_ratio": setup["spacing_ratio"], "time_end": case["time"]["end"],
           "average_from": setup["average_from"],
           "shift_speed": (physics.get("particle_shifting") or {}).get("speed"),
           "heat_conduction": physics.get("heat_conduction") is not None}
    row.update({key: summary.get(key) for key in FIGURES})
    ref = reference()
    row["cp_deviation_mls"] = cp_deviation(np.array(summary["cp_theta"]), ref)
    row["cp_deviation_traction"] = cp_deviation(np.array(summary["cp_theta_traction"]), ref)
    if summary.get("cp_theta_quadratic"):  # runs since 2026-12-21
        row["cp_deviation_quadratic"] = cp_deviation(np.array(summary["cp_theta_quadratic"]),
                                                     ref)
    return row


def draw(rows: list[dict], reference: dict[str, float], path: Path) -> Path:
    fig, grid = plots.new_figure(1, 2, width=10.0, height=4.0)
    axes = grid[0]
    markers = {"paper": "o-", "morris": "s-"}
    for form in sorted({r["form"] for r in rows}):
        mine = sorted((r for r in rows if r["form"] == form), key=lambda r: r["spacing_ratio"])
        dx = [r["spacing_ratio"] for r in mine]
        axes[0].plot(dx, [r["recirculation_length"] for r in mine], markers[form],
                     label=f"{form}")
        for key, colour in (("cd_pressure", "C0"), ("cd_viscous", "C1"), ("cd_mean", "k")):
            axes[1].plot(dx, [r[key] for r in mine], markers[form], color=colour,
                         label=f"{key.removeprefix('cd_')}, {form}")
    axes[0].axhline(reference["recirculation_length"], color="grey", ls="--", label="reference")
    axes[0].axhspan(0.95 * reference["recirculation_length"],
                    1.05 * reference["recirculation_length"], color="grey", alpha=0.15)
    for key, colour in (("cd_pressure", "C0"), ("cd_viscous", "C1"), ("cd_mean", "k")):
        axes[1].axhline(reference[key], color=colour, ls="--", lw=0.8)
    axes[0].set(xlabel="dx / D", ylabel="L / D", title="recirculation length (band: 5%)")
    axes[1].set(xlabel="dx / D", ylabel="Cd", title="drag and its parts (dashed: reference)")
    for ax in axes:
        ax.invert_xaxis()
        ax.legend(fontsize=7)
    return plots.save(fig, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="finished run folders")
    parser.add_argument("--out-dir", type=Path, default=HERE)
    args = parser.parse_args(argv)
    rows = [read_run(folder) for folder in args.runs]
    reference = reference_figures()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "viscous_forms.json").write_text(json.dumps(
        {"what": __doc__.splitlines()[0], "reference": reference, "runs": rows}, indent=1))
    draw(rows, reference, args.out_dir / "viscous_forms.png")
    print(f"{'run':<28} {'form':<7} {'dx':>6} {'L/D':>6} {'Cd':>6} {'p':>6} {'rep':>6} "
          f"{'visc':>6} {'sep':>5}")
    for r in rows:
        print(f"{r['run']:<28} {r['form']:<7} {r['spacing_ratio']:>6.3f} "
              f"{r['recirculation_length']:>6.3f} {r['cd_mean']:>6.3f} {r['cd_pressure']:>6.3f} "
              f"{r['cd_repulsion']:>6.3f} {r['cd_viscous']:>6.3f} "
              f"{r['separation_angle_shear_deg']:>5.1f}")
    print(f"{'reference':<28} {'':<7} {'':>6} {reference['recirculation_length']:>6.3f} "
          f"{reference['cd_mean']:>6.3f} {reference['cd_pressure']:>6.3f} {'':>6} "
          f"{reference['cd_viscous']:>6.3f} {reference['separation_angle_deg']:>5.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
