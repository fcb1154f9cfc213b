"""The quasi-1D nozzle (paper section 6.1, Figs. 4-5, and a normal shock), run to steady state.

Runs ``cases/nozzle_subsonic.toml``, ``cases/nozzle_supersonic.toml`` and
``cases/nozzle_shock.toml`` as they stand through the Python API (what ``throughflow run CASE``
runs) and puts each summary's figures beside the paper's and the issue's targets:

* the paper (Lastiwka, Basa & Quinlan 2009, section 6.1): subsonic in and out (Fig. 4), RMS
  error below 1% in p and in M; supersonic throughout from inlet M 2.5 (Fig. 5), RMS error
  3.2% in M and 0.8% in p; it has no shock case;
* the targets: subsonic RMS < 0.3% in p and M; supersonic RMS < 1% in M and < 0.3% in p;
  shock (choked, p_exit/p0 = 0.75) at the exact position within 2 dx, post-shock pressure
  within 1%; each run steady (the summary's criterion).

Then a convergence study of the subsonic and the supersonic case at spacing_ratio 0.02, 0.01,
0.005 (the case settings otherwise, and again with little artificial viscosity to show the
order of the rest of the scheme), the shock case at the same three spacings, and "what was
tried": each case again with one setting changed at a time (resolution, artificial viscosity,
h, time step, outflow treatment, run length), so that a missed target says what moves it.

Writes, next to this file (or into ``--out-dir``): ``results.json``, ``nozzle_subsonic.png``,
``nozzle_supersonic.png``, ``nozzle_shock.png`` (A, M, p/p0 against x, SPH over the exact
solution, as the paper's Figs. 4-5), ``convergence.png`` and ``README.md`` (the tables).

Usage (from the repository root)::

    python validation/nozzle/run.py
    python validation/nozzle/run.py --no-variants     # skip "what was tried"
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import platform
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import throughflow
from throughflow import plots
from throughflow.case import Case, case_from_dict
from throughflow.provenance import core_library, git_revision
from throughflow.runner import RunResult, run
from throughflow.setups import nozzle

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CASES = ("nozzle_subsonic", "nozzle_supersonic", "nozzle_shock")
PAPER = {
    "nozzle_subsonic": {"rms_error_mach": 0.01, "rms_error_pressure": 0.01},  # "less than 1%"
    "nozzle_supersonic": {"rms_error_mach": 0.032, "rms_error_pressure": 0.008},
    "nozzle_shock": {},
}
PAPER_TEXT = {
    "nozzle_subsonic": "RMS < 1% in p and M (Fig. 4)",
    "nozzle_supersonic": "RMS 3.2% in M, 0.8% in p (Fig. 5)",
    "nozzle_shock": "(not in the paper)",
}
TARGETS = {
    "nozzle_subsonic": {"rms_error_mach": 0.003, "rms_error_pressure": 0.003},
    "nozzle_supersonic": {"rms_error_mach": 0.01, "rms_error_pressure": 0.003},
    "nozzle_shock": {"shock_position_error_dx": 2.0, "post_shock_p_error": 0.01},
}
SPACINGS = (0.02, 0.01, 0.005)
LOW_VISCOSITY = {  # the convergence study's second series: what the scheme does without alpha
    "nozzle_subsonic": ["physics.artificial_viscosity.alpha=0.1",
                        "physics.artificial_viscosity.beta=0.0"],
    "nozzle_supersonic": ["physics.artificial_viscosity.alpha=0.0"],
}
NO_FILES = ["output.snapshots=false", "output.paraview=false", "output.plots=false"]
FIXED_H = "fixed h"  # a variant that removes physics.adaptive_smoothing
AV = "physics.artificial_viscosity"
VARIANTS: dict[str, dict[str, list[str]]] = {
    "nozzle_subsonic": {
        "dx = 0.005 L": ["setup.spacing_ratio=0.005"],
        "dx = 0.0025 L": ["setup.spacing_ratio=0.0025"],
        "alpha 1.0, beta 2.0": [f"{AV}.alpha=1.0", f"{AV}.beta=2.0"],
        "alpha 0.5, beta 1.0": [f"{AV}.alpha=0.5", f"{AV}.beta=1.0"],
        "alpha 0.1, beta 0": [f"{AV}.alpha=0.1", f"{AV}.beta=0.0"],
        "alpha 0.1, beta 0, dx = 0.005 L": [f"{AV}.alpha=0.1", f"{AV}.beta=0.0",
                                            "setup.spacing_ratio=0.005"],
        "alpha 0, beta 2.5": [f"{AV}.alpha=0.0"],
        "h = 1.0 spacing": ["physics.adaptive_smoothing=1.0", "setup.smoothing_ratio=1.0"],
        "h = 1.6 spacing": ["physics.adaptive_smoothing=1.6", "setup.smoothing_ratio=1.6"],
        "fixed h = 4/3 dx (not adaptive)": [FIXED_H],
        "cfl 0.1": ["time_step.cfl=0.1"],
        "outflow extrapolated (RKPM)": ["setup.outlet.extrapolate_others=true"],
        "initial throat M 0.8": ["setup.initial.throat_mach=0.8"],
        "twice as long": ["time.end=80.0"],
    },
    "nozzle_supersonic": {
        "dx = 0.005 L": ["setup.spacing_ratio=0.005"],
        "dx = 0.0025 L": ["setup.spacing_ratio=0.0025"],
        "alpha 1.0, beta 2.0": [f"{AV}.alpha=1.0", f"{AV}.beta=2.0"],
        "alpha 0.5, beta 1.0": [f"{AV}.alpha=0.5", f"{AV}.beta=1.0"],
        "alpha 0, beta 2.5": [f"{AV}.alpha=0.0"],
        "h = 1.0 spacing": ["physics.adaptive_smoothing=1.0", "setup.smoothing_ratio=1.0"],
        "fixed h = 4/3 dx (not adaptive)": [FIXED_H],
        "cfl 0.1": ["time_step.cfl=0.1"],
        "initial throat M 1.8": ["setup.initial.throat_mach=1.8"],
    },
    "nozzle_shock": {
        "dx = 0.005 L": ["setup.spacing_ratio=0.005"],
        "dx = 0.0025 L": ["setup.spacing_ratio=0.0025"],
        "alpha 1.0, beta 2.0": [f"{AV}.alpha=1.0", f"{AV}.beta=2.0"],
        "alpha 0.5, beta 2.5": [f"{AV}.alpha=0.5"],
        "h = 1.0 spacing": ["physics.adaptive_smoothing=1.0", "setup.smoothing_ratio=1.0"],
        "h = 1.0 spacing, alpha 1.0, beta 2.0": ["physics.adaptive_smoothing=1.0",
                                                 "setup.smoothing_ratio=1.0",
                                                 f"{AV}.alpha=1.0", f"{AV}.beta=2.0"],
        "fixed h = 4/3 dx (not adaptive)": [FIXED_H],
        "cfl 0.1": ["time_step.cfl=0.1"],
        "outflow extrapolated (RKPM)": ["setup.outlet.extrapolate_others=true"],
        "twice as long": ["time.end=80.0"],
    },
}
KEEP = ("failed", "error", "t_failed", "regime", "rms_error_mach", "rms_error_pressure",
        "max_error_mach", "max_error_pressure", "throat_mach", "throat_mach_exact",
        "mass_flux_in", "mass_flux_out", "mass_flux_exact", "mass_flux_in_budget",
        "mass_flux_out_budget", "mass_flux_budget_window", "mass_budget_error", "steady",
        "steady_change", "steady_fluctuation", "steady_window", "flow_through_time",
        "t_end_flow_throughs", "exit_total_pressure_ratio", "exit_total_pressure_ratio_exact",
        "exit_total_temperature_ratio", "shock_position", "shock_position_exact",
        "shock_position_error_dx", "shock_position_steepest_rise",
        "shock_position_pressure_midpoint", "shock_position_mean_last_flow_through",
        "shock_position_std_last_flow_through", "post_shock_p_error", "post_shock_window",
        "rms_error_mach_away_from_shock", "rms_error_pressure_away_from_shock",
        "initial_throat_mach", "dx", "h", "zone_lengths", "n_fluid", "n_particles", "n_steps",
        "wall_seconds", "zones")




def load(name: str, overrides: list[str] = ()) -> Case:
    """A case file with overrides; ``FIXED_H`` removes ``physics.adaptive_smoothing``."""
    path = REPO / "cases" / f"{name}.toml"
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    rest = [o for o in overrides if o != FIXED_H]
    if FIXED_H in overrides:
        data["physics"].pop("adaptive_smoothing", None)
    return case_from_dict(data, rest, source=str(path))


def execute(name: str, overrides: list[str], threads: int | None,
            out_dir: Path | None = None) -> RunResult:
    extra = [] if out_dir is not None else NO_FILES
    return run(load(name, [*overrides, *extra]), out_dir=out_dir, progress=False,
               threads=threads, raise_on_failure=False)


def record(result: RunResult, overrides: list[str] | None = None) -> dict[str, Any]:
    s = result.summary
    out: dict[str, Any] = {"overrides": overrides or []}
    out.update({key: s[key] for key in KEEP if key in s})
    return out


def verdicts(name: str, r: dict[str, Any]) -> dict[str, str]:
    out = {}
    for key, target in TARGETS[name].items():
        value = r.get(key)
        if value is None:
            out[key] = "missed: not measured (no shock found)"
            continue
        value = abs(value)
        label = "dx" if key.endswith("_dx") else ""
        if value <= target:
            out[key] = f"met ({fmt(value)}{label} <= {target:g}{label})"
        else:
            out[key] = (f"missed by {value / target:.2g}x ({fmt(value)}{label} > "
                        f"{target:g}{label})")
    out["steady"] = ("met" if r.get("steady") else
                     f"missed (change {fmt(r.get('steady_change'))} over the last flow-through)")
    for key, paper in PAPER[name].items():
        value = r.get(key)
        if value is not None:
            out[f"paper {key}"] = ("better than the paper" if value < paper
                                   else "not better than the paper") + \
                                  f" ({fmt(value)} vs {paper:g})"
    return out


def fmt(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan"
    return format(value, spec)


def pct(value: Any) -> str:
    return "null" if value is None else f"{100 * value:.3g}%"


def orders(errors: list[float], spacings: tuple[float, ...]) -> dict[str, Any]:
    """Pairwise observed orders log(E1/E2)/log(dx1/dx2) and the least-squares slope."""
    e = np.asarray(errors, dtype=float)
    s = np.asarray(spacings, dtype=float)
    pairwise = [float(math.log(e[k] / e[k + 1]) / math.log(s[k] / s[k + 1]))
                if e[k] > 0 and e[k + 1] > 0 else None for k in range(len(e) - 1)]
    good = e > 0
    slope = float(np.polyfit(np.log(s[good]), np.log(e[good]), 1)[0]) if good.sum() >= 2 \
        else None
    return {"pairwise": pairwise, "lsq": slope}


# --- figures --------------------------------------------------------------------------------

def plot_case(result: RunResult, path: Path) -> Path:
    s = result.summary
    fig, axes = plots.new_figure(3, 1, width=7, height=8)
    nozzle.draw_solution(list(axes[:, 0]), result)
    paper = PAPER_TEXT[result.case.case.name]
    title = (f"{result.case.case.name}: dx = {s['dx']:g} L, t = {result.time:.3g} "
             f"({s['t_end_flow_throughs']:.3g} flow-through times)\n"
             f"RMS error M {pct(s['rms_error_mach'])}, p {pct(s['rms_error_pressure'])}"
             f"; paper: {paper}")
    if "shock_position" in s:
        title += (f"\nshock at {fmt(s['shock_position'], '.4f')} (exact "
                  f"{s['shock_position_exact']:.4f}), post-shock p error "
                  f"{pct(s['post_shock_p_error'])}")
    fig.suptitle(title + "  (shaded: zones; faint: zone particles)", fontsize=9)
    return plots.save(fig, path)


def plot_convergence(study: dict[str, Any], path: Path) -> Path:
    fig, axes = plots.new_figure(1, 2, width=11, height=4.4)
    colours = {"nozzle_subsonic": "tab:blue", "nozzle_supersonic": "tab:red"}
    for ax, key, label in ((axes[0, 0], "rms_error_mach", "RMS error in M"),
                           (axes[0, 1], "rms_error_pressure", "RMS error in p")):
        for name, series in study.items():
            for kind, style in (("case settings", "o-"), ("low viscosity", "s--")):
                rows = series.get(kind)
                if not rows:
                    continue
                dx = [r["dx"] for r in rows]
                err = [r[key] for r in rows]
                order = series[f"{kind} order"][key]["lsq"]
                short = name.removeprefix("nozzle_")
                ax.loglog(dx, err, style, color=colours[name],
                          label=f"{short}, {kind} (slope {fmt(order, '.2f')})")
        dx = np.array(SPACINGS)
        for p, ls in ((1, ":"), (2, "-.")):
            ax.loglog(dx, 3e-3 * (dx / 0.01) ** p, ls, color="0.5", lw=0.8,
                      label=f"order {p}")
        ax.axhline(0.003, color="0.3", lw=0.6)
        ax.set_xlabel("dx / L")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Quasi-1D nozzle: RMS error against the exact solution at steady state "
                 "(line at 0.3%)", fontsize=10)
    return plots.save(fig, path)


# --- the README -----------------------------------------------------------------------------

def readme(output: dict[str, Any]) -> str:
    cases = output["cases"]
    sub, sup, shock = (cases[n] for n in CASES)
    lines = [
        "# Quasi-1D nozzle (paper section 6.1, Figs. 4-5, and a normal shock)",
        "",
        "```bash",
        "python validation/nozzle/run.py                # cases, convergence, variants",
        "python validation/nozzle/run.py --no-variants  # skip \"what was tried\"",
        "```",
        "",
        "`run.py` runs `cases/nozzle_subsonic.toml`, `cases/nozzle_supersonic.toml` and "
        "`cases/nozzle_shock.toml` as they stand with `throughflow.run` (what `throughflow run "
        "CASE` runs), then the convergence study and the variants, and writes this file, "
        f"`results.json` and the figures. It took {output['wall_seconds_total']:.0f} s "
        f"({output['threads']} threads). This file is generated: rerun the script rather than "
        "edit it.",
        "",
        "The cases: nondimensional p0 = T0 = R = L = 1, gamma = 1.4; the duct "
        "A(x) = 2 - (1 - cos(pi x / 0.5)) / 2 for x <= 0.5 L, 1 + 0.3 (1 - cos(pi (x - 0.5) / "
        "0.5)) / 2 beyond (inlet 2, throat 1, outlet 1.3, C1, constant in the zones); "
        "particles on a uniform lattice dx = 0.01 L (cell-centred), masses sigma dx "
        "(sigma = rho A, the core's linear density); the paper's settings: Bonet-Lok "
        "correction, artificial viscosity alpha = 1.5, beta = 2.5, no repulsive term, "
        "h = 4/3 of the particle spacing (adaptive, h = 4/3 m / sigma: at equal masses the "
        "steady spacing grows with u, to 2.4 dx at the subsonic throat); CFL 0.25. "
        "Subsonic inlet: total_inflow (p0, T0; p from the interior); supersonic inlet: "
        "supersonic_inflow (p0, T0, p of M = 2.5); subsonic outlet: prescribed_outflow "
        "(p_exit; density and velocity the particles' own, as the paper); supersonic outlet: "
        "supersonic_outflow. Initial state: the isentropic flow with another throat Mach "
        "number (0.6 for the exact 0.7; 1.5 for 1.679; 0.9, subsonic, for the choked shock "
        "case), never the exact solution.",
        "",
        "Errors are relative, over the fluid particles (not the zones) at the end, against the "
        "exact solution at each particle's position: RMS and max of (M - M_exact) / M_exact and "
        "of (p - p_exact) / p_exact. Steady: the mean pressure profile over the last "
        "flow-through time (int dx / u_exact) differs from the mean over the one before by "
        "less than 1e-4 of p everywhere (profiles interpolated by cubic splines onto the "
        "lattice's cell centres; `steady_fluctuation` is what remains of the ripple of "
        "particles passing fixed points, mostly interpolation across the throat, where p'' "
        "jumps).",
        "",
        "## Results",
        "",
        "| case | RMS error M | RMS error p | max error M | paper | target | steady "
        "(change) | run |",
        "|---|---:|---:|---:|---|---|---|---|",
    ]
    for name in CASES:
        r = cases[name]
        target = {"nozzle_subsonic": "< 0.3% both", "nozzle_supersonic": "< 1% M, < 0.3% p",
                  "nozzle_shock": "shock within 2 dx; post-shock p within 1%"}[name]
        state = "failed" if r.get("failed") else f"{r['t_end_flow_throughs']:.3g} flow-throughs"
        lines.append(f"| `{name}` | {pct(r.get('rms_error_mach'))} | "
                     f"{pct(r.get('rms_error_pressure'))} | {pct(r.get('max_error_mach'))} | "
                     f"{PAPER_TEXT[name]} | {target} | {fmt(r.get('steady'))} "
                     f"({fmt(r.get('steady_change'), '.2g')}) | {state} |")
    lines += ["", "Against the targets:", ""]
    for name in CASES:
        lines.append(f"- `{name}`: " + "; ".join(f"{k}: {v}"
                                                 for k, v in cases[name]["verdicts"].items()))
    lines += [
        "",
        "### The shock case",
        "",
        "| quantity | ours | exact | error |",
        "|---|---:|---:|---:|",
        f"| shock position (M falls through 1) | {fmt(shock.get('shock_position'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | {fmt(shock.get('shock_position_error_dx'), '.2f')}"
        " dx |",
        f"| shock position (p crosses the mean of the exact p1, p2) | "
        f"{fmt(shock.get('shock_position_pressure_midpoint'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | "
        f"{fmt(dx_error(shock, 'shock_position_pressure_midpoint'), '.2f')} dx |",
        f"| shock position (steepest pressure rise) | "
        f"{fmt(shock.get('shock_position_steepest_rise'), '.4f')} | "
        f"{shock['shock_position_exact']:.4f} | "
        f"{fmt(dx_error(shock, 'shock_position_steepest_rise'), '.2f')} dx |",
        f"| mean post-shock p, x in [{shock['post_shock_window'][0]:.3f}, 1] | | | "
        f"{pct(shock.get('post_shock_p_error'))} |",
        f"| exit p0 / inlet p0 | {shock['exit_total_pressure_ratio']:.4f} | "
        f"{shock['exit_total_pressure_ratio_exact']:.4f} | |",
        f"| throat Mach number | {shock['throat_mach']:.4f} | 1 | |",
        f"| RMS error M, p away from the shock (> 4h) | "
        f"{pct(shock.get('rms_error_mach_away_from_shock'))}, "
        f"{pct(shock.get('rms_error_pressure_away_from_shock'))} | | |",
        "",
        "The shock is spread over several particles, and in the supersonic part the particles "
        "are 3-5 dx apart (spacing ~ u at equal masses), so the three position estimates differ "
        "by a few dx; the summary's `shock_position` is the first (M = 1 crossing). The shock "
        "position is steady: over the last flow-through time it moved by "
        f"{fmt(shock.get('shock_position_std_last_flow_through'), '.2g')} (standard deviation).",
        "",
        "### Mass flux and budget",
        "",
        "| case | sigma u near the inlet face | near the outlet face | exact | particles through "
        "the faces per time (in, out) | budget error |",
        "|---|---:|---:|---:|---|---:|",
    ]
    for name in CASES:
        r = cases[name]
        lines.append(f"| `{name}` | {r['mass_flux_in']:.5f} | {r['mass_flux_out']:.5f} | "
                     f"{r['mass_flux_exact']:.5f} | {r['mass_flux_in_budget']:.5f}, "
                     f"{r['mass_flux_out_budget']:.5f} | {r['mass_budget_error']:.1e} |")
    lines += [
        "",
        "`mass_flux_in` / `mass_flux_out` are the mean of sigma u = rho u A over the particles "
        "within 2h of each face at the end (the SPH field); the budget columns are the zones' "
        "mass through the face per unit time over the last half of the run (particles times "
        "their masses). They differ where the inlet density settled away from the initial "
        "guess's: newborn particles copy the mass sigma_0 dx of the initial inflow zone, so "
        "their volumes m / sigma are sigma_0 / sigma times their spacing, a uniform factor the "
        "corrected SPH operators do not see. The budget error is the largest "
        "|(M(t) - M(0)) - (in - out)| / M(0) over the outputs.",
        "",
        "## Convergence",
        "",
        "The case files at dx / L = 0.02, 0.01, 0.005 (nothing else changed), and again with "
        "little artificial viscosity (subsonic: alpha 0.1, beta 0; supersonic: alpha 0, "
        "beta 2.5). Order: log2 of the ratio of successive RMS errors; LSQ: the slope of a "
        "least-squares line through log E against log dx.",
        "",
        "| case | series | dx / L | RMS M | order | RMS p | order | steady |",
        "|---|---|---:|---:|---:|---:|---:|---|",
    ]
    for name, series in output["convergence"].items():
        for kind in ("case settings", "low viscosity"):
            rows = series.get(kind, [])
            om = series.get(f"{kind} order", {}).get("rms_error_mach", {})
            op = series.get(f"{kind} order", {}).get("rms_error_pressure", {})
            for k, r in enumerate(rows):
                o_m = "" if k == 0 else fmt(om["pairwise"][k - 1], ".2f")
                o_p = "" if k == 0 else fmt(op["pairwise"][k - 1], ".2f")
                lines.append(f"| `{name}` | {kind} | {r['dx']:g} | {pct(r['rms_error_mach'])} "
                             f"| {o_m} | {pct(r['rms_error_pressure'])} | {o_p} | "
                             f"{fmt(r.get('steady'))} |")
            if rows:
                lines.append(f"| `{name}` | {kind} | LSQ | | **{fmt(om.get('lsq'), '.2f')}** | "
                             f"| **{fmt(op.get('lsq'), '.2f')}** | |")
    lines += ["", "The shock case at the same spacings:", "",
              "| dx / L | shock position | error | error / dx | post-shock p error | "
              "RMS M, p away from the shock |",
              "|---:|---:|---:|---:|---:|---|"]
    for r in output["shock_convergence"]:
        err = (None if r.get("shock_position") is None
               else r["shock_position"] - r["shock_position_exact"])
        lines.append(f"| {r['dx']:g} | {fmt(r.get('shock_position'), '.4f')} | "
                     f"{fmt(err, '+.4f')} | {fmt(r.get('shock_position_error_dx'), '+.2f')} | "
                     f"{pct(r.get('post_shock_p_error'))} | "
                     f"{pct(r.get('rms_error_mach_away_from_shock'))}, "
                     f"{pct(r.get('rms_error_pressure_away_from_shock'))} |")
    if output["variants"]:
        lines += ["", "## What was tried (one setting changed at a time)", "",
                  "| case | change | RMS M | RMS p | shock error / dx | post-shock p | exit p0 "
                  "| steady | failed |",
                  "|---|---|---:|---:|---:|---:|---:|---|---|"]
        for label, r in output["variants"].items():
            name, change = label.split(": ", 1)
            lines.append(f"| `{name}` | {change} | {pct(r.get('rms_error_mach'))} | "
                         f"{pct(r.get('rms_error_pressure'))} | "
                         f"{fmt(r.get('shock_position_error_dx'), '+.2f')} | "
                         f"{pct(r.get('post_shock_p_error'))} | "
                         f"{fmt(r.get('exit_total_pressure_ratio'), '.4f')} | "
                         f"{fmt(r.get('steady'))} | {fmt(r.get('failed'))} |")
    lines += ["", "## What the numbers show", ""] + findings(output) + [
        "",
        "## Files",
        "",
        "| file | contents |",
        "|---|---|",
        "| `results.json` | per case the summary's figures, the paper's and the target's, a "
        "verdict per target; the convergence series and orders; the shock series; the "
        "variants; versions, the sha256 of the `_core` library, `git describe`, date |",
        "| `nozzle_subsonic.png`, `nozzle_supersonic.png` | A, M and p / p0 against x / L at the "
        "end, SPH particles over the exact solution, zones shaded: as the paper's Figs. 4 and 5 |",
        "| `nozzle_shock.png` | the same for the shock case |",
        "| `convergence.png` | RMS errors in M and p against dx, both series, with order-1 and "
        "order-2 lines |",
        "",
        f"Measured {output['date']} with throughflow {output['version']} (core "
        f"{output['core_version']}, `_core.abi3.so` sha256 "
        f"`{output['core_library']['sha256'][:12]}...`, built "
        f"{output['core_library']['mtime']}, checkout `{output['git']}`). Numbers from another "
        "build may differ: compare the `core_library` hash in `results.json` first.",
        "",
    ]
    return "\n".join(lines)


def dx_error(r: dict[str, Any], key: str) -> float | None:
    value = r.get(key)
    return None if value is None else (value - r["shock_position_exact"]) / r["dx"]


def findings(output: dict[str, Any]) -> list[str]:
    """The paragraphs of 'what the numbers show', with the measured numbers filled in."""
    cases = output["cases"]
    sub, sup, shock = (cases[n] for n in CASES)
    conv = output["convergence"]
    low_sub = conv["nozzle_subsonic"].get("low viscosity", [])
    low_sup = conv["nozzle_supersonic"].get("low viscosity", [])
    variants = output["variants"]

    best_shock = "nozzle_shock: h = 1.0 spacing, alpha 1.0, beta 2.0"
    rows = conv["nozzle_subsonic"]["case settings"]
    order = conv["nozzle_subsonic"]["case settings order"]["rms_error_mach"]["lsq"] or 1.0
    finest = rows[-1]
    needed = finest["dx"] * (TARGETS["nozzle_subsonic"]["rms_error_mach"]
                             / finest["rms_error_mach"]) ** (1.0 / order)

    def variant(label: str, key: str) -> str:
        r = variants.get(label)
        return "not run" if r is None else pct(r.get(key))

    fixed_h = variants.get("nozzle_subsonic: fixed h = 4/3 dx (not adaptive)") or {}

    out = [
        f"- Where the error comes from. At the exit of the subsonic case the total pressure is "
        f"{sub['exit_total_pressure_ratio']:.4f} p0 and the total temperature "
        f"{sub['exit_total_temperature_ratio']:.4f} T0: the flow lost "
        f"{pct(1 - sub['exit_total_pressure_ratio'])} of its total pressure, and with p_exit "
        "prescribed that lowers the exit Mach number by about dp0/p0 / (gamma M^2) (3.4x "
        "the loss at M = 0.46), and with it the mass flow and the Mach number everywhere. The "
        "loss is made in the divergent part, where the flow decelerates, neighbours approach "
        "and the Monaghan-Gingold viscosity is on: its linear term alpha c h u_ab.r_ab / "
        "(r^2 + eta^2) acts on the smooth compression like a bulk viscosity ~ alpha c h, and "
        "its dissipation is an entropy rise, O(alpha h). In the convergent part (accelerating, "
        "viscosity off) p0 stays at 1 to a few 1e-4. The supersonic case decelerates in the "
        f"convergent part and loses {pct(1 - sup['exit_total_pressure_ratio'])} there.",
        f"- So with the paper's alpha = 1.5 the RMS error falls at first order with dx "
        f"(subsonic LSQ order "
        f"{fmt(conv['nozzle_subsonic']['case settings order']['rms_error_mach']['lsq'], '.2f')}"
        f" in M, supersonic "
        f"{fmt(conv['nozzle_supersonic']['case settings order']['rms_error_mach']['lsq'], '.2f')}"
        f"), and the subsonic target (0.3% in M) would need dx / L ~ {needed:.2g} at that "
        "order. With little "
        "viscosity the rest of the scheme converges at about second order: subsonic (alpha "
        "0.1, beta 0) " + ", ".join(f"{pct(r['rms_error_mach'])}" for r in low_sub)
        + " in M at dx / L = 0.02, 0.01, 0.005; supersonic (alpha 0, beta 2.5: the quadratic "
        "term alone, O(h^2) in smooth flow) "
        + ", ".join(f"{pct(r['rms_error_mach'])}" for r in low_sup) + ".",
        f"- What meets the smooth-flow targets at dx = 0.01 L: the supersonic case with alpha "
        f"0 (beta 2.5 kept): {variant('nozzle_supersonic: alpha 0, beta 2.5', 'rms_error_mach')}"
        f" in M, {variant('nozzle_supersonic: alpha 0, beta 2.5', 'rms_error_pressure')} in p. "
        f"The subsonic case does not at dx = 0.01 L with any alpha tried: alpha 0.1, beta 0 "
        f"gives {variant('nozzle_subsonic: alpha 0.1, beta 0', 'rms_error_mach')} in M (the "
        "throat region, where A'' jumps, and an undamped particle-scale ripple in the divergent "
        "part dominate then), and it needs dx = 0.005 L as well: "
        f"{variant('nozzle_subsonic: alpha 0.1, beta 0, dx = 0.005 L', 'rms_error_mach')} in M, "
        f"{variant('nozzle_subsonic: alpha 0.1, beta 0, dx = 0.005 L', 'rms_error_pressure')} "
        "in p. A viscosity switch (Morris & Monaghan 1997, Cullen & Dehnen 2010) would keep "
        "alpha for shocks and drop it in smooth compressions; the core has none.",
        "- h: a fixed h = 4/3 dx (the paper's words read literally) is worse: "
        + (f"{variant('nozzle_subsonic: fixed h = 4/3 dx (not adaptive)', 'rms_error_mach')} "
           "in M (subsonic)"
           + (f"; the run stops: {fixed_h.get('error', '').split(':')[0]}"
              if fixed_h.get("failed") else ""))
        + ": at the throat the particles are 2.4 dx apart and a particle then sees "
        "only its two nearest neighbours. h = 1.0 spacing (adaptive) is better than 4/3 "
        f"({variant('nozzle_subsonic: h = 1.0 spacing', 'rms_error_mach')} in M): the "
        "viscosity scales with h.",
        f"- The shock case: the shock stands {fmt(shock.get('shock_position_error_dx'), '+.2f')} "
        f"dx from the exact position (target 2 dx) and the post-shock pressure is off by "
        f"{pct(shock.get('post_shock_p_error'))} (target 1%). The post-shock error is the same "
        "dissipation in the subsonic divergent part after the shock (exit p0 "
        f"{shock['exit_total_pressure_ratio']:.4f} against the exact "
        f"{shock['exit_total_pressure_ratio_exact']:.4f} after the shock's own loss). "
        "Both improve with resolution (table above) and with h = 1 spacing and alpha 1, "
        f"beta 2: {variant(best_shock, 'post_shock_p_error')} post-shock p error, shock error "
        + fmt((variants.get(best_shock) or {}).get("shock_position_error_dx"), "+.2f") + " dx.",
        f"- Against the paper: supersonic {pct(sup['rms_error_mach'])} in M and "
        f"{pct(sup['rms_error_pressure'])} in p against its 3.2% and 0.8%; subsonic "
        f"{pct(sub['rms_error_mach'])} in M and {pct(sub['rms_error_pressure'])} in p against "
        "its \"< 1%\" in both: our supersonic case is better than the paper's, our "
        "subsonic Mach number is not (its pressure is just inside). The paper does not say how "
        "its h followed the particles (at the subsonic throat they are 2.4 dx apart), so we "
        "cannot tell where its lower subsonic error comes from.",
    ]
    return out


# --- the study ------------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=Path, default=HERE,
                        help="where results.json, the PNGs and README.md go")
    parser.add_argument("--runs-dir", type=Path, default=None,
                        help="also write each case's full run folder to RUNS_DIR/<case>")
    parser.add_argument("--threads", type=int, default=None,
                        help="solver threads (default: run.threads of the case)")
    parser.add_argument("--no-variants", action="store_true",
                        help='skip the one-setting-at-a-time runs ("what was tried")')
    args = parser.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    library = core_library()
    started = time.perf_counter()

    results: dict[str, RunResult] = {}
    records: dict[str, dict[str, Any]] = {}
    for name in CASES:
        out = args.runs_dir / name if args.runs_dir is not None else None
        result = execute(name, [], args.threads, out)
        results[name] = result
        r = record(result)
        r.update(case=f"cases/{name}.toml", paper=PAPER_TEXT[name], target=TARGETS[name],
                 verdicts=verdicts(name, r))
        records[name] = r
        print(f"{name}: RMS M {pct(r.get('rms_error_mach'))}, p {pct(r.get('rms_error_pressure'))}"
              f", steady {fmt(r.get('steady'))} ({fmt(r.get('steady_change'), '.2g')}), "
              f"{r['n_steps']} steps, {r['wall_seconds']:.1f} s", flush=True)
        print("  " + "; ".join(f"{k}: {v}" for k, v in r["verdicts"].items()), flush=True)

    print("\nconvergence (dx / L = " + ", ".join(f"{s:g}" for s in SPACINGS) + "):")
    convergence: dict[str, Any] = {}
    for name in ("nozzle_subsonic", "nozzle_supersonic"):
        convergence[name] = {}
        for kind, extra in (("case settings", []), ("low viscosity", LOW_VISCOSITY[name])):
            rows = [record(execute(name, [f"setup.spacing_ratio={s}", *extra], args.threads))
                    for s in SPACINGS]
            convergence[name][kind] = rows
            convergence[name][f"{kind} order"] = {
                key: orders([r[key] for r in rows], SPACINGS)
                for key in ("rms_error_mach", "rms_error_pressure")}
            o = convergence[name][f"{kind} order"]
            print(f"  {name:<18} {kind:<14} M " + ", ".join(pct(r["rms_error_mach"]) for r in rows)
                  + f" (LSQ {fmt(o['rms_error_mach']['lsq'], '.2f')}); p "
                  + ", ".join(pct(r["rms_error_pressure"]) for r in rows)
                  + f" (LSQ {fmt(o['rms_error_pressure']['lsq'], '.2f')})", flush=True)
    shock_rows = [record(execute("nozzle_shock", [f"setup.spacing_ratio={s}"], args.threads))
                  for s in SPACINGS]
    print("  nozzle_shock       shock error / dx "
          + ", ".join(fmt(r.get("shock_position_error_dx"), "+.2f") for r in shock_rows)
          + "; post-shock p " + ", ".join(pct(r.get("post_shock_p_error")) for r in shock_rows))

    variants: dict[str, dict[str, Any]] = {}
    if not args.no_variants:
        print("\nwhat was tried (one setting changed at a time):")
        for name, table in VARIANTS.items():
            for label, override in table.items():
                r = record(execute(name, override, args.threads), override)
                variants[f"{name}: {label}"] = r
                print(f"  {name:<18} {label:<38} M {pct(r.get('rms_error_mach')):>7} "
                      f"p {pct(r.get('rms_error_pressure')):>7} "
                      f"shock/dx {fmt(r.get('shock_position_error_dx'), '+.2f'):>6} "
                      f"post-shock {pct(r.get('post_shock_p_error')):>7} "
                      f"steady {fmt(r.get('steady'))} failed {fmt(r.get('failed'))}",
                      flush=True)

    figures = [plot_case(results[name], args.out_dir / f"{name}.png") for name in CASES]
    figures.append(plot_convergence(convergence, args.out_dir / "convergence.png"))

    from throughflow import _core

    if core_library()["sha256"] != library["sha256"]:
        print(f"warning: {library['path']} was rebuilt during the study; these numbers are "
              f"from the build hashed at the start, {library['sha256'][:12]}", file=sys.stderr)
    output = {
        "study": "quasi-1D nozzle (paper section 6.1, Figs. 4-5) and a normal shock",
        "units": "nondimensional: p0 = T0 = R = L = 1, gamma = 1.4",
        "errors": "relative, over the fluid particles at the end, against the exact solution "
                  "at the particles' positions",
        "cases": records,
        "convergence": convergence,
        "shock_convergence": shock_rows,
        "variants": variants,
        "wall_seconds_total": time.perf_counter() - started,
        "threads": results[CASES[0]].summary["threads"],
        "version": throughflow.__version__,
        "core_version": _core.version(),
        "core_library": library,
        "git": git_revision(REPO),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "figures": [f.name for f in figures],
    }
    path = args.out_dir / "results.json"
    path.write_text(json.dumps(output, indent=2) + "\n", encoding="utf-8")
    (args.out_dir / "README.md").write_text(readme(output), encoding="utf-8")
    print(f"\nwrote {path}, {args.out_dir / 'README.md'}, " + ", ".join(f.name for f in figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
