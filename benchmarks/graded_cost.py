#!/usr/bin/env python3
"""The cost of the graded Re = 100 cylinder against its uniform twin (issue 6).

Each case (``cases/cylinder_re100_graded.toml`` and ``cases/cylinder_re100_uniform.toml``, or
the pair given) is built and stepped ``--steps`` steps after a warm-up, in its own process,
the two alternating over ``--repeat`` repeats; the report is wall seconds per unit of
simulated time (D/U) from the fastest repeat, which is what a run of a given length costs:
particles x steps per D/U / particle-steps per second. The graded case's time step is set
by its finest particles, the same as the uniform one's, so the ratio is mostly the ratio of
particle counts, but every cost (neighbours, zones, walls) is in it.

    python benchmarks/graded_cost.py --steps 100 --json benchmarks/results_graded_cost.json
    python benchmarks/graded_cost.py --steps 2 --repeat 1   # a smoke run
    python benchmarks/graded_cost.py --graded-set setup.fine_half_width=1.25 \
        --graded-set setup.coarse_from=1.8                  # a narrower fine band
    python benchmarks/graded_cost.py --cases cylinder_re100_graded cylinder_re100_graded \
        --graded-set time_step.scheme=one_evaluation        # A/B of an override, one case
    python benchmarks/graded_cost.py --cases cylinder_re100_graded_w16 cylinder_re100_uniform \
        --graded-set time_step.scheme=one_evaluation --uniform-set setup.width=16  # 16 D
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = ("cylinder_re100_graded", "cylinder_re100_uniform")
WARMUP_STEPS = 5


def worker(name: str, steps: int, threads: int, overrides: list[str]) -> dict:
    from throughflow.case import load_case
    from throughflow.runner import new_simulation

    case = load_case(ROOT / "cases" / f"{name}.toml", overrides)
    sim = new_simulation(case, case.setup_spec.make_initial(case), threads)
    sim.advance(1e300, WARMUP_STEPS)
    t0, start = sim.time, time.perf_counter()
    sim.advance(1e300, steps)
    seconds = time.perf_counter() - start
    simulated = sim.time - t0  # D = U = 1: in D/U
    n = sim.n_particles
    return {"case": name, "overrides": overrides, "threads": threads, "n": n, "steps": steps,
            "seconds": seconds,
            "dt": simulated / steps, "particle_steps_per_second": n * steps / seconds,
            "seconds_per_unit_time": seconds / simulated}


def run_worker(name: str, steps: int, threads: int, overrides: list[str]) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", name, str(steps),
           str(threads), *overrides]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"worker for {name} failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        print(json.dumps(worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]),
                                sys.argv[5:])))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs=2, default=list(CASES), metavar=("GRADED", "UNIFORM"))
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--graded-set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE", help="an override of the graded case's keys")
    parser.add_argument("--uniform-set", dest="uniform_overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="an override of the uniform case's keys (e.g. setup.width=16 "
                             "for the twin of cylinder_re100_graded_w16)")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    # Keyed by role, not name: the same case file may be given twice (A/B of an override).
    best: list[dict | None] = [None, None]
    for _ in range(args.repeat):
        for role, name in enumerate(args.cases):
            overrides = args.overrides if role == 0 else args.uniform_overrides
            r = run_worker(name, args.steps, args.threads, overrides)
            label = f"{name} {' '.join(overrides)}".strip()
            print(f"  {label}: {r['n']} particles, {r['particle_steps_per_second']:.3e} "
                  f"particle-steps/s, {r['seconds_per_unit_time']:.1f} s per D/U", flush=True)
            if best[role] is None or r["seconds"] < best[role]["seconds"]:
                best[role] = r
    graded, uniform = best
    ratio = graded["seconds_per_unit_time"] / uniform["seconds_per_unit_time"]
    print(f"graded / uniform cost per D/U: {ratio:.3f} (particles {graded['n']} / "
          f"{uniform['n']} = {graded['n'] / uniform['n']:.3f}; dt {graded['dt']:.3g} / "
          f"{uniform['dt']:.3g})")
    if args.json:
        args.json.write_text(json.dumps({"runs": best, "cost_ratio": ratio},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
