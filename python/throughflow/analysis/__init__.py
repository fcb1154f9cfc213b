"""Exact and reference solutions to judge throughflow's results against.

* ``riemann``: exact 1D Riemann problem for an ideal gas (Toro ch. 4), L1 errors of a
  particle solution against it;
* ``nozzle``: quasi-1D isentropic nozzle flow and normal shocks;
* ``cylinder``: surface pressure, recirculation length and separation angle of a body;
* ``shedding``: the Strouhal number of a periodic wake from its lift history.
"""

from throughflow.analysis.nozzle import (
    ChokedShockSolution,
    NormalShock,
    area_ratio,
    choked_shock_solution,
    density_ratio,
    isentropic_solution,
    mach_from_area_ratio,
    normal_shock,
    pressure_ratio,
    shock_exit_pressure_range,
    temperature_ratio,
    unchoked_solution_from_throat_mach,
)
from throughflow.analysis.riemann import GasState, RiemannSolution, l1_errors, solve_riemann

__all__ = [
    "ChokedShockSolution",
    "GasState",
    "NormalShock",
    "RiemannSolution",
    "area_ratio",
    "choked_shock_solution",
    "density_ratio",
    "isentropic_solution",
    "l1_errors",
    "mach_from_area_ratio",
    "normal_shock",
    "pressure_ratio",
    "shock_exit_pressure_range",
    "solve_riemann",
    "temperature_ratio",
    "unchoked_solution_from_throat_mach",
]
