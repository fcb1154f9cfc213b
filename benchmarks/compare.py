#!/usr/bin/env python3
"""throughflow against PySPH on the same 2D cylinder-with-inlet/outlet problem (issue 8).

The problem: a cylinder in a channel 15 D long and 8 D wide with an inlet and an outlet, the
particles on a square lattice of nx points per diameter (fluid count about 120 nx^2), run for
the same number of steps.

* throughflow: ``cases/cylinder_re40_nonreflecting.toml`` with ``setup.spacing_ratio = 1/nx``
  (cubic spline, h = 2 dx by default or ``--throughflow-h-over-dx``, Bonet-Lok correction,
  physical viscosity, repulsion, density diffusion, wall contact, Giles inlet and outlet,
  two rate evaluations per step unless ``--throughflow-set time_step.scheme=one_evaluation``),
  timed inside the process over ``--steps`` steps after a warm-up, with 1 and 2 threads.
* PySPH 1.0b2's ``flow_past_cylinder_2d`` example (EDAC scheme, quintic spline, h = 1.2 dx,
  support 3.6 dx, "donothing" inlet/outlet; its EDAC scheme's default ``PECIntegrator``
  predicts half a step with the old accelerations, evaluates once and corrects: **one**
  evaluation per step, like throughflow's ``one_evaluation`` scheme)
  with ``--nx nx --lt 30 --wt 8`` (the same 15 D x 8 D channel), run by the PySPH
  interpreter given by ``--pysph-python`` (a benchmark-only virtual environment, see
  ``benchmarks/README.md``), with ``--no-openmp`` and with ``--openmp`` (2 threads). PySPH's
  start-up is left out: a first one-step run generates and compiles the code (cached), and
  the time is the difference of the time loops ("Run took" in its output) of runs of
  ``steps`` and ``2 steps``.

Configurations alternate (throughflow, PySPH, throughflow, ...) within each repeat so a
noisy moment hits both codes; the fastest repeat is reported. Each code's particle-steps/s
is its own particle count (fluid, inlet, outlet and solid particles, all of which it
updates) times the steps, over the seconds.

    python benchmarks/compare.py --nx 9 18 37 --steps 100 --json benchmarks/results_compare.json
    python benchmarks/compare.py --nx 5 --steps 2 --repeat 1 --no-pysph   # the CI smoke run
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "cylinder_re40_nonreflecting.toml"
WARMUP_STEPS = 5
DEFAULT_PYSPH = ROOT / ".venv-bench" / "bin" / "python"


def throughflow_worker(nx: int, steps: int, threads: int, h_over_dx: float,
                       overrides: list[str]) -> dict:
    """Build the cylinder case at dx = D / nx, take the warm-up steps, time ``steps``."""
    from throughflow.case import load_case
    from throughflow.runner import new_simulation

    case = load_case(CASE, [f"setup.spacing_ratio={1.0 / nx}",
                            f"setup.smoothing_ratio={h_over_dx}", *overrides])
    sim = new_simulation(case, case.setup_spec.make_initial(case), threads)
    sim.advance(1e300, WARMUP_STEPS)
    n = sim.n_particles
    cpu0, start = time.process_time(), time.perf_counter()
    sim.advance(1e300, steps)
    seconds = time.perf_counter() - start
    return {"code": "throughflow", "config": f"{threads} thread{'s' * (threads > 1)}",
            "nx": nx, "n": n, "steps": steps, "seconds": seconds,
            "cpu_per_wall": (time.process_time() - cpu0) / seconds,
            "particle_steps_per_second": n * steps / seconds, "h_over_dx": h_over_dx,
            "overrides": overrides}


def run_throughflow(nx: int, steps: int, threads: int, h_over_dx: float,
                    overrides: list[str]) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", str(nx), str(steps),
           str(threads), str(h_over_dx), *overrides]
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    done = subprocess.run(cmd, capture_output=True, text=True, check=False, env=env)
    if done.returncode != 0:
        raise SystemExit(f"throughflow worker failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def pysph_command(python: Path, nx: int, steps: int, openmp: bool, out: Path) -> list[str]:
    return [str(python), "-m", "pysph.tools.cli", "run", "flow_past_cylinder_2d",
            "--nx", str(nx), "--lt", "30", "--wt", "8", "--max-steps", str(steps),
            "--disable-output", "--pfreq", "1000000000", "-d", str(out),
            "--openmp" if openmp else "--no-openmp"]


def _pysph_seconds(python: Path, nx: int, steps: int, openmp: bool) -> tuple[float, int]:
    """The seconds PySPH's own log gives its time loop ("Run took", set-up and code
    generation excluded) in one run of ``steps`` steps, and its particle count."""
    out = Path(tempfile.mkdtemp(prefix="pysph_bench_"))
    env = {**os.environ, "OMP_NUM_THREADS": "2" if openmp else "1"}
    try:
        done = subprocess.run(pysph_command(python, nx, steps, openmp, out), env=env,
                              capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise SystemExit(f"PySPH failed:\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
        return _pysph_run_seconds(done.stdout), _pysph_particles(out)
    finally:
        shutil.rmtree(out, ignore_errors=True)


def _pysph_run_seconds(stdout: str) -> float:
    for line in stdout.splitlines():
        if line.startswith("Run took:"):
            return float(line.split(":", 1)[1].split()[0])
    raise SystemExit(f"no 'Run took' line in PySPH's output:\n{stdout[-2000:]}")


def _pysph_particles(out: Path) -> int:
    """The particle count PySPH logged: the "Total: N" line under "No of particles"
    (fluid, inlet, outlet, solid, wall and ghost-inlet arrays)."""
    for log in out.glob("*.log"):
        for line in log.read_text().splitlines():
            if line.strip().startswith("Total:"):
                return int(line.split(":", 1)[1])
    return 0


def run_pysph(python: Path, nx: int, steps: int, openmp: bool) -> dict:
    _pysph_seconds(python, nx, 1, openmp)  # generates and compiles the code (cached)
    short, n = _pysph_seconds(python, nx, steps, openmp)
    long, _ = _pysph_seconds(python, nx, 2 * steps, openmp)
    seconds = long - short  # the first steps' own costs cancel
    return {"code": "pysph", "config": "--openmp (2 threads)" if openmp else "--no-openmp",
            "nx": nx, "n": n, "steps": steps, "seconds": seconds,
            "particle_steps_per_second": n * steps / seconds if seconds > 0 and n else None}


def table(rows: list[dict]) -> str:
    lines = [f"{'nx':>4} {'code':<12} {'config':<22} {'particles':>10} {'steps':>6} "
             f"{'s/step':>9} {'particle-steps/s':>17} {'vs best PySPH':>14}"]
    for nx in sorted({r["nx"] for r in rows}):
        group = [r for r in rows if r["nx"] == nx]
        pysph = [r["particle_steps_per_second"] for r in group
                 if r["code"] == "pysph" and r["particle_steps_per_second"]]
        best = max(pysph) if pysph else None
        for r in group:
            rate = r["particle_steps_per_second"]
            ratio = f"{rate / best:.2f}x" if best and rate else ""
            per_step = r["seconds"] / r["steps"]
            lines.append(f"{nx:>4} {r['code']:<12} {r['config']:<22} {r['n']:>10,} "
                         f"{r['steps']:>6} {per_step:>9.4f} "
                         f"{'n/a' if rate is None else format(rate, '.3e'):>17} {ratio:>14}")
    return "\n".join(lines)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        nx, steps, threads, h_over_dx, *overrides = sys.argv[2:]
        print(json.dumps(throughflow_worker(int(nx), int(steps), int(threads),
                                            float(h_over_dx), overrides)))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nx", type=int, nargs="+", default=[9, 18, 37],
                        help="lattice points per diameter (fluid about 120 nx^2)")
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--throughflow-h-over-dx", type=float, default=2.0)
    parser.add_argument("--throughflow-set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="a case override for throughflow's runs, e.g. "
                             "physics.kernel_correction=none (nearer PySPH's physics)")
    parser.add_argument("--pysph-python", type=Path, default=DEFAULT_PYSPH)
    parser.add_argument("--no-pysph", action="store_true", help="throughflow only")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    use_pysph = not args.no_pysph
    if use_pysph and not args.pysph_python.exists():
        raise SystemExit(f"no PySPH interpreter at {args.pysph_python}: build the benchmark "
                         "environment (benchmarks/README.md) or pass --pysph-python or "
                         "--no-pysph")
    best: dict[tuple, dict] = {}
    for _ in range(args.repeat):
        for nx in args.nx:
            # (code, config) in the alternating order: throughflow, PySPH, throughflow, ...
            runs: list[tuple[str, object]] = [("throughflow", 1), ("throughflow", 2)]
            if use_pysph:
                runs = [runs[0], ("pysph", False), runs[1], ("pysph", True)]
            for code, config in runs:
                row = (run_throughflow(nx, args.steps, int(config), args.throughflow_h_over_dx,
                                       args.overrides)
                       if code == "throughflow"
                       else run_pysph(args.pysph_python, nx, args.steps, bool(config)))
                key = (row["code"], row["config"], nx)
                if key not in best or row["seconds"] < best[key]["seconds"]:
                    best[key] = row
                print(f"  {row['code']} {row['config']} nx={nx}: {row['seconds']:.3f} s",
                      file=sys.stderr)
    rows = list(best.values())
    print(table(rows))
    if args.json is not None:
        args.json.write_text(json.dumps({
            "results": rows, "steps": args.steps, "repeat": args.repeat,
            "machine": {"processor": platform.processor(), "cpus": os.cpu_count(),
                        "python": platform.python_version()},
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}, indent=2))


if __name__ == "__main__":
    main()
