"""Viscous flow between two no-slip walls of fixed particles, against the exact solution.

u = U sin(pi y / H) between walls at y = 0 and y = H (periodic in x) decays as
exp(-nu (pi/H)^2 t), and the walls feel the shear mu du/dy = mu (pi/H) U(t) each. This
checks the wall particles' part in the viscous terms (the velocity they reflect, see
``crates/core/src/boundary/wall.rs``) with the cylinder cases' physics: Bonet-Lok, eq. 7
viscosity, Mach 0.1, four wall layers, h = 2 dx. Measured (2026-12-14): decay rate
0.977-0.980 of the exact at 10, 20 and 40 rows with the Shepard wall velocity, 0.954-0.970
with mirror points; the wall shear within 3-5% likewise. Morris's form
(`physics.physical_viscosity.form = "morris"`, 2026-12-19): 0.962 / 0.983 / 0.987 at 10 /
20 / 40 rows (Shepard), 0.958 / 0.980 / 0.986 (mirror), the wall shear the same to 0.001:
it converges on its lattice value 0.987 (the eta^2 softening), where eq. 7 stays at 0.978.
"""

import math

import numpy as np
import pytest
from throughflow import _core

GAMMA = 1.4
MU = 0.025  # the Re = 40 cylinder's
SOUND_SPEED = 10.0  # Mach 0.1 at U = 1
LAYERS = 4


def _settings(form: str = "paper") -> dict:
    return {
        "gamma": GAMMA,
        "gas_constant": 1.0,
        "kernel_correction": "bonet_lok",
        "adaptive_smoothing": None,
        "artificial_viscosity": None,
        "physical_viscosity": {"mu": MU, "form": form},
        "repulsion": None,
        "density_diffusion": {"delta": 0.1},
        "time_step": {"cfl": 0.25, "viscous": 0.05, "force": 0.25, "dt_max": 1.0,
                      "dt_min": 1e-12},
    }


def _decay(rows: int, mirror: bool, t_end: float = 1.0, form: str = "paper"
           ) -> tuple[float, float]:
    """(measured / exact decay rate of the sine mode, measured / exact wall shear impulse
    over the second half of the run)."""
    H = 1.0
    dx = H / rows
    columns = (np.arange(rows) + 0.5) * dx
    fluid_y = (np.arange(rows) + 0.5) * dx
    wall_y = np.concatenate([-(np.arange(LAYERS) + 0.5) * dx, H + (np.arange(LAYERS) + 0.5) * dx])
    fluid = np.array([(x, y) for y in fluid_y for x in columns])
    wall = np.array([(x, y) for y in wall_y for x in columns])
    x = np.vstack([fluid, wall])
    n_fluid = len(fluid)
    v = np.zeros_like(x)
    v[:n_fluid, 0] = np.sin(math.pi * fluid[:, 1] / H)
    p0 = SOUND_SPEED**2 / GAMMA
    codes = _core.kind_codes()
    particles = {
        "x": x, "v": v, "rho": np.ones(len(x)), "e": np.full(len(x), p0 / (GAMMA - 1.0)),
        "m": np.full(len(x), dx * dx), "h": np.full(len(x), 2.0 * dx),
        "kind": np.array([codes["fluid"]] * n_fluid + [codes["wall"]] * len(wall), np.uint8),
    }
    margin = LAYERS * dx + 1.0
    domain = {"lo": [0.0, -margin], "hi": [1.0, H + margin], "periodic": [True, False]}
    sim = _core.Simulation(2, _settings(form), particles, domain, threads=1)
    sim.set_wall_force_gauge(p0)
    if mirror:  # each wall particle's reflection in its wall
        offsets = np.zeros_like(x)
        y = x[n_fluid:, 1]
        offsets[n_fluid:, 1] = np.where(y < 0.0, -2.0 * y, 2.0 * (H - y))
        sim.set_wall_mirror_offsets(offsets)
    times, amplitudes, impulses = [], [], []
    for t in np.linspace(0.0, t_end, 11):
        if t > 0:
            sim.advance(t)
        arrays = sim.arrays()
        inside = arrays["kind"] == codes["fluid"]
        mode = np.sin(math.pi * arrays["x"][inside, 1] / H)
        amplitudes.append(float(arrays["v"][inside, 0] @ mode / (mode @ mode)))
        times.append(sim.time)
        impulses.append(sim.diagnostics()["wall_impulse"]["viscous"][0])
    rate = -np.polyfit(times, np.log(amplitudes), 1)[0]
    exact_rate = MU * (math.pi / H) ** 2
    half = len(times) // 2
    # both walls, unit length: 2 mu (pi / H) integral of U(t) dt
    exact_impulse = 2.0 * MU * math.pi / H * np.trapezoid(amplitudes[half:], times[half:])
    return rate / exact_rate, (impulses[-1] - impulses[half]) / exact_impulse


@pytest.mark.parametrize("form", ["paper", "morris"])
@pytest.mark.parametrize("mirror", [False, True])
def test_shear_between_no_slip_walls_decays_at_the_exact_rate(mirror: bool, form: str) -> None:
    rate, shear = _decay(20, mirror, form=form)
    assert abs(rate - 1.0) < 0.05, f"decay rate {rate:.4f} of the exact"
    assert abs(shear - 1.0) < 0.05, f"wall shear {shear:.4f} of the exact"

