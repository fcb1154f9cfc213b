"""What the nozzle study runs and what it is measured against: the cases, the paper's
figures, the targets, the convergence spacings and the one-setting-at-a-time variants.
Shared by ``run.py`` (which runs them) and ``report.py`` (which writes the README)."""

from __future__ import annotations

from pathlib import Path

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
