#!/usr/bin/env python3
"""Where the step's time goes, pass by pass, on a real case (issue 8).

Builds a case file (default: the paper's Re = 40 cylinder with Giles inlet and outlet),
takes ``--warmup`` steps, then times ``--steps`` steps and prints the core's own clock per
pass of the step (``Simulation.pass_seconds``: neighbour search, zone conditions, wall
states, the fused Bonet-Lok + rates pass, the wall force, integration, ...) in milliseconds
per step and as shares of the step. No profiler is needed; the core reads the clock twice
per pass.

    python benchmarks/pass_profile.py                                  # Re = 40 cylinder, nx 18
    python benchmarks/pass_profile.py --nx 28 --threads 2 --steps 100 --json OUT.json
    python benchmarks/pass_profile.py --case cases/cylinder_re100_graded.toml --nx 0
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CASE = ROOT / "cases" / "cylinder_re40_nonreflecting.toml"


def profile(case_path: Path, nx: int, steps: int, warmup: int, threads: int,
            settings: tuple[str, ...] = ()) -> dict:
    """Per-pass seconds over ``steps`` steps after ``warmup`` (nx = 0: the case's spacing),
    with the case's keys changed by ``settings`` (``KEY=VALUE``, as ``throughflow run --set``)."""
    from throughflow.case import load_case
    from throughflow.runner import new_simulation

    overrides = [f"setup.spacing_ratio={1.0 / nx}"] if nx > 0 else []
    case = load_case(case_path, [*overrides, *settings])
    sim = new_simulation(case, case.setup_spec.make_initial(case), threads)
    sim.advance(1e300, warmup)
    before = sim.pass_seconds()
    start = time.perf_counter()
    sim.advance(1e300, steps)
    seconds = time.perf_counter() - start
    passes = {name: value - before[name] for name, value in sim.pass_seconds().items()}
    return {"case": case.case.name, "nx": nx, "n": sim.n_particles, "threads": threads,
            "steps": steps, "seconds": seconds,
            "particle_steps_per_second": sim.n_particles * steps / seconds,
            "pass_seconds": passes}


def table(row: dict) -> str:
    per_step = row["seconds"] / row["steps"]
    lines = [f"{row['case']}: {row['n']:,} particles, {row['threads']} thread(s), "
             f"{row['steps']} steps, {1e3 * per_step:.1f} ms/step, "
             f"{row['particle_steps_per_second']:.3g} particle-steps/s",
             f"{'pass':<22}{'ms/step':>10}{'share':>8}"]
    for name, seconds in row["pass_seconds"].items():
        lines.append(f"{name:<22}{1e3 * seconds / row['steps']:>10.2f}"
                     f"{seconds / row['seconds']:>8.1%}")
    rest = row["seconds"] - sum(row["pass_seconds"].values())
    lines.append(f"{'(outside the passes)':<22}{1e3 * rest / row['steps']:>10.2f}"
                 f"{rest / row['seconds']:>8.1%}")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=Path, default=DEFAULT_CASE)
    parser.add_argument("--nx", type=int, default=18,
                        help="lattice points per diameter (0: the case file's own spacing)")
    parser.add_argument("--steps", type=int, default=50)
    parser.add_argument("--warmup", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="KEY=VALUE", help="change a case key, as throughflow run --set")
    args = parser.parse_args()
    row = profile(args.case, args.nx, args.steps, args.warmup, args.threads,
                  tuple(args.settings))
    print(table(row))
    if args.json is not None:
        args.json.write_text(json.dumps(
            {**row, "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}, indent=2))


if __name__ == "__main__":
    main()
