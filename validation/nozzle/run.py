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
from report import fmt, pct, readme
from study import (
    CASES,
    FIXED_H,
    HERE,
    KEEP,
    LOW_VISCOSITY,
    NO_FILES,
    PAPER,
    PAPER_TEXT,
    REPO,
    SPACINGS,
    TARGETS,
    VARIANTS,
)
from throughflow import plots
from throughflow.case import Case, case_from_dict
from throughflow.provenance import core_library, git_revision
from throughflow.runner import RunResult, run
from throughflow.setups import nozzle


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


# --- figures --------------------------------------------------------------------------------------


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


# --- the study ------------------------------------------------------------------------------------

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
