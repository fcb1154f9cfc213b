"""Taylor-Green vortex with the cylinder cases' physics: how much numerical dissipation does
each term add? (Issue 5: the Re = 40 wake behaves as if the Reynolds number were lower.)

u = -U cos(k x) sin(k y), v = U sin(k x) cos(k y) in the periodic unit box, k = 2 pi. The
velocity decays as exp(-2 nu k^2 t) = exp(-8 pi^2 nu t). The physics is read from
``cases/cylinder_re40_nonreflecting.toml`` (Bonet-Lok, eq. 7 viscosity, density diffusion,
Mach 0.1 from U, h = 2 dx) with nu = U / Re, and what keeps the particles regular is varied:
the repulsion of eqs. 8-9 with the paper's zeta = 0.05 and with 0.01, nothing, and particle
shifting (``[physics.particle_shifting]``, A = 2) with the repulsion off. The measured decay
rate (least-squares slope of the log amplitude of the mode over 0 <= t <= t_end) is printed
against the exact one.

Writes ``results.json`` and ``decay.png`` next to this file (or into ``--out-dir``).

    python validation/taylor_green/run.py                     # Re = 100, n = 50 and 100
    python validation/taylor_green/run.py --sizes 50 --variants zeta0.05 shifting
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from throughflow import _core, plots
from throughflow.case import load_case
from throughflow.runner import physics_settings

CASE = "cases/cylinder_re40_nonreflecting.toml"
OUTPUTS = 11


# label -> (repulsion zeta, particle-shifting coefficient); 0 / None = off
VARIANTS = {
    "zeta0.05": (0.05, None),  # the paper's
    "zeta0.01": (0.01, None),
    "none": (0.0, None),
    "shifting": (0.0, 2.0),
}


def settings(reynolds: float, zeta: float, shifting: float | None,
             kernel: str = "cubic_spline", correction: str | None = None) -> dict[str, Any]:
    case = load_case(CASE, [])
    s = physics_settings(case)
    s["kernel"] = kernel
    if correction is not None:  # else the case's (Bonet-Lok)
        s["kernel_correction"] = correction
    s["physical_viscosity"] = {"mu": 1.0 / reynolds}  # rho = U = L = 1
    s["repulsion"] = None if zeta == 0 else dict(s["repulsion"], zeta=zeta)
    s["particle_shifting"] = (None if shifting is None
                              else {"coefficient": shifting, "max_fraction": 0.1,
                                    "near_walls": True, "taylor_correction": False})
    return s


def mode(x: np.ndarray) -> np.ndarray:
    k = 2.0 * math.pi
    return np.column_stack([-np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]),
                            np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])])


def run(n: int, reynolds: float, variant: str, t_end: float, threads: int,
        mach: float = 0.1, kernel: str = "cubic_spline",
        correction: str | None = None) -> dict[str, Any]:
    zeta, shifting = VARIANTS[variant]
    gamma = 1.4
    dx = 1.0 / n
    g = (np.arange(n) + 0.5) * dx
    x = np.column_stack([a.ravel() for a in np.meshgrid(g, g)])
    k = 2.0 * math.pi
    p0 = (1.0 / mach) ** 2 / gamma  # rho = 1, c = U / M
    p = p0 + 0.25 * (np.cos(2 * k * x[:, 0]) + np.cos(2 * k * x[:, 1]))
    rho = (p / p0) ** (1.0 / gamma)
    particles = {
        "x": x, "v": mode(x), "rho": rho, "e": p / ((gamma - 1.0) * rho),
        "m": np.full(len(x), dx * dx), "h": np.full(len(x), 2.0 * dx),
        "kind": np.full(len(x), _core.kind_codes()["fluid"], np.uint8),
    }
    domain = {"lo": [0.0, 0.0], "hi": [1.0, 1.0], "periodic": [True, True]}
    sim = _core.Simulation(2, settings(reynolds, zeta, shifting, kernel, correction),
                           particles, domain, threads, None)
    times, amplitudes, closest, clumped = [], [], [], []
    start = time.perf_counter()
    failure = None
    for t in np.linspace(0.0, t_end, OUTPUTS):
        try:
            if t > 0:
                sim.advance(t)
        except _core.SimulationError as err:  # report it, do not hide it
            failure = str(err)
            break
        arrays = sim.arrays()
        phi = mode(arrays["x"])
        amplitudes.append(float((arrays["v"] * phi).sum() / (phi * phi).sum()))
        times.append(sim.time)
        spread = sim.diagnostics()
        closest.append(float(spread["closest_fluid_pair_h"]))
        clumped.append(int(spread["close_fluid_pairs"]))
    exact = 8.0 * math.pi**2 / reynolds
    positive = [a > 0 for a in amplitudes]
    rate = None
    if failure is None and all(positive):
        rate = float(-np.polyfit(times, np.log(amplitudes), 1)[0])
    return {"n": n, "reynolds": reynolds, "variant": variant, "kernel": kernel, "zeta": zeta,
            "shifting": shifting, "t": times, "amplitude": amplitudes,
            "closest_fluid_pair_h": closest, "close_fluid_pairs": clumped,
            "exact_rate": exact, "rate": rate,
            "rate_over_exact": None if rate is None else rate / exact,
            "failure": failure, "wall_seconds": time.perf_counter() - start}


def plot(results: list[dict[str, Any]], path: Path) -> None:
    fig, axes = plots.new_figure()
    ax = axes[0, 0]
    # colour by size and variant, line style by kernel, so no two curves look alike
    keys = sorted({(r["n"], r["variant"]) for r in results})
    colours = {key: f"C{i % 10}" for i, key in enumerate(keys)}
    styles = {"cubic_spline": "o-", "wendland_c2": "s--"}
    for r in results:
        label = f"n = {r['n']}, {r['variant']}, {r['kernel']}"
        ax.semilogy(r["t"], np.maximum(r["amplitude"], 1e-6), styles[r["kernel"]], ms=3,
                    color=colours[(r["n"], r["variant"])], label=label)
    t = np.linspace(0.0, max(max(r["t"]) for r in results), 50)
    re = results[0]["reynolds"]
    ax.semilogy(t, np.exp(-8.0 * math.pi**2 / re * t), "k--", label="exact")
    ax.set_xlabel("t U / L")
    ax.set_ylabel("velocity amplitude / U")
    ax.set_title(f"Taylor-Green vortex, Re = {re:g}, cylinder-case physics")
    ax.legend(fontsize=7)
    plots.save(fig, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[50, 100])
    parser.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    parser.add_argument("--reynolds", type=float, default=100.0)
    parser.add_argument("--t-end", type=float, default=1.0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--kernels", nargs="+", choices=["cubic_spline", "wendland_c2"],
                        default=["cubic_spline"], help="physics.kernel of each run")
    parser.add_argument("--out-dir", type=Path, default=Path(__file__).parent)
    args = parser.parse_args()
    results = []
    for n in args.sizes:
        for kernel in args.kernels:
            for variant in args.variants:
                r = run(n, args.reynolds, variant, args.t_end, args.threads, kernel=kernel)
                results.append(r)
                shown = "failed" if r["rate"] is None else f"{r['rate_over_exact']:.3f}"
                print(f"n = {n:4d}  {kernel:12s}  {variant:9s}  decay rate / exact = {shown}"
                      f"  closest pair {min(r['closest_fluid_pair_h']):.3f} h,"
                      f" at most {max(r['close_fluid_pairs'])} under 0.05 h"
                      f"  ({r['wall_seconds']:.0f} s)"
                      f"{'  ' + r['failure'] if r['failure'] else ''}", flush=True)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    (args.out_dir / "results.json").write_text(json.dumps({
        "date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "case_physics": CASE, "runs": results}, indent=1))
    plot(results, args.out_dir / "decay.png")


if __name__ == "__main__":
    main()
