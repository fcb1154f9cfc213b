"""Plots of the cylinder case, like the paper's Figs. 7-10: cp(theta) with RMS error bars,
Cd(t) and Cl(t), speed contours |u| / U near the cylinder, and the particles coloured by
their material coordinate (Fig. 10)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from throughflow import plots
from throughflow.setups.base import kind_codes
from throughflow.setups.cylinder import reference_state

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from throughflow.runner import RunResult


def draw_cp(ax: Axes, summary: dict[str, Any], label: str, traction: bool = True,
            **style: Any) -> None:
    """cp(theta) by MLS with RMS error bars and, with ``traction``, a dashed line of the
    same colour for cp from the force on the wall particles."""
    table = np.array(summary.get("cp_theta") or [], dtype=float).reshape(-1, 3)
    if table.size:
        ax.errorbar(table[:, 0], table[:, 1], yerr=table[:, 2], capsize=2, label=label, **style)
    table = np.array(summary.get("cp_theta_traction") or [], dtype=float).reshape(-1, 3)
    if traction and table.size:
        ax.plot(table[:, 0], table[:, 1], ls="--", lw=1.0, color=style.get("color"),
                label=f"{label}: from the wall force")
    ax.set_xlabel("theta from the front stagnation point (deg)")
    ax.set_ylabel("cp")
    ax.set_xlim(0, 180)
    ax.grid(True, lw=0.3)


def draw_forces(ax: Axes, summary: dict[str, Any], label: str = "") -> None:
    history = np.array(summary.get("cd_history") or [], dtype=float).reshape(-1, 3)
    if history.size:
        ax.plot(history[:, 0], history[:, 1], label=f"Cd {label}".strip())
        ax.plot(history[:, 0], history[:, 2], label=f"Cl {label}".strip(), lw=0.8)
    start = summary.get("average_from")
    if start is not None:
        ax.axvline(start, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("t U / D")
    ax.set_ylabel("force coefficient")
    ax.grid(True, lw=0.3)


def draw_speed(ax: Axes, arrays: dict[str, np.ndarray], u_inf: float, radius: float,
               window: tuple[float, float, float, float] = (-2.0, 6.0, -2.5, 2.5)) -> Any:
    """Filled contours of |u| / U from the fluid particles (a Delaunay triangulation with
    the triangles inside the body and across large gaps masked: a triangle is a gap when
    its longest edge is over half the radius and over 3x the median longest edge, so a
    coarse lattice's own triangles are kept)."""
    from matplotlib.patches import Circle
    from matplotlib.tri import Triangulation

    fluid = arrays["kind"] == kind_codes()["fluid"]
    x, v = arrays["x"][fluid], arrays["v"][fluid]
    x0, x1, y0, y1 = window
    near = (x[:, 0] > x0 - 0.5) & (x[:, 0] < x1 + 0.5) & (x[:, 1] > y0 - 0.5) & (x[:, 1] < y1 + 0.5)
    x, v = x[near], v[near]
    tri = Triangulation(x[:, 0], x[:, 1])
    corners = x[tri.triangles]
    centre = corners.mean(axis=1)
    edge = np.max(np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2), axis=1)
    gap = max(0.5 * radius, 3.0 * float(np.median(edge)))
    tri.set_mask((np.hypot(centre[:, 0], centre[:, 1]) < radius) | (edge > gap))
    speed = np.hypot(v[:, 0], v[:, 1]) / u_inf
    contours = ax.tricontourf(tri, speed, levels=np.linspace(0.0, 1.5, 16), extend="max",
                              cmap="viridis")
    ax.add_patch(Circle((0.0, 0.0), radius, color="0.3"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x / D")
    ax.set_ylabel("y / D")
    return contours


MATERIAL_BAND = 0.5  # D: the width of one colour stripe of the material coordinate


def material_coordinates(result: RunResult) -> dict[int, float]:
    """Each particle's Lagrangian label x0 (in D): its x at t = 0 for the initial particles,
    and for one born at the inlet its x when first seen, carried back to t = 0 at the inlet
    velocity (x - U t): where it would have started in an infinitely long inflow."""
    u, unit = reference_state(result.case)["u"], result.case.setup.diameter
    labels: dict[int, float] = {}
    for t, snap in result.snapshots:
        if "id" not in snap:
            return {}
        for i, x in zip(snap["id"].tolist(), snap["x"][:, 0].tolist(), strict=True):
            if i not in labels:
                labels[i] = (x - u * t) / unit
    return labels


def draw_material(ax: Axes, arrays: dict[str, np.ndarray], labels: dict[int, float],
                  radius: float,
                  window: tuple[float, float, float, float] = (-2.0, 10.0, -3.0, 3.0)) -> None:
    """The fluid particles in stripes of their material coordinate (``MATERIAL_BAND`` wide),
    which the flow stretches into the wake's vortices."""
    from matplotlib.patches import Circle

    wall = arrays["kind"] == kind_codes()["wall"]
    x = arrays["x"][~wall]
    x0 = np.array([labels.get(i, np.nan) for i in arrays["id"][~wall].tolist()])
    stripe = np.floor(x0 / MATERIAL_BAND) % 2
    from matplotlib.colors import ListedColormap

    ax.scatter(x[:, 0], x[:, 1], c=stripe, s=2.5, cmap=ListedColormap(["#1f5fa8", "#f0a020"]),
               linewidths=0, rasterized=True)
    ax.add_patch(Circle((0.0, 0.0), radius, color="0.3"))
    x_lo, x_hi, y_lo, y_hi = window
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(y_lo, y_hi)
    ax.set_aspect("equal")
    ax.set_xlabel("x / D")
    ax.set_ylabel("y / D")


def plot(result: RunResult, plot_dir: Path) -> list[Path]:
    case, summary = result.case, result.summary
    ref = reference_state(case)
    name = case.case.name
    fig, axes = plots.new_figure(1, 1, width=7, height=4.5)
    draw_cp(axes[0, 0], summary, f"SPH ({case.setup.boundaries})", fmt="o-", ms=3)
    if summary.get("cp_theta"):
        axes[0, 0].legend()
    start = case.setup.average_from
    fig.suptitle(f"{name}: surface pressure, mean and RMS over t U/D >= {start:g}")
    paths = [plots.save(fig, plot_dir / "cp_theta.png")]

    fig, axes = plots.new_figure(1, 1, width=8, height=4)
    draw_forces(axes[0, 0], summary)
    if summary.get("cd_history"):
        axes[0, 0].legend()
    fig.suptitle(f"{name}: drag and lift (interval means between outputs)")
    paths.append(plots.save(fig, plot_dir / "forces.png"))

    if result.final:
        fig, axes = plots.new_figure(1, 1, width=8, height=5)
        contours = draw_speed(axes[0, 0], result.final, ref["u"], 0.5 * case.setup.diameter)
        fig.colorbar(contours, ax=axes[0, 0], label="|u| / U")
        t_end = result.time * ref["u"] / case.setup.diameter
        fig.suptitle(f"{name}: speed at t U/D = {t_end:.4g}")
        paths.append(plots.save(fig, plot_dir / "speed.png"))

        labels = material_coordinates(result)
        if labels and "id" in result.final:
            fig, axes = plots.new_figure(1, 1, width=9, height=5)
            draw_material(axes[0, 0], result.final, labels, 0.5 * case.setup.diameter)
            fig.suptitle(f"{name}: particles by their initial x (stripes {MATERIAL_BAND:g} D "
                         f"wide) at t U/D = {t_end:.4g}")
            paths.append(plots.save(fig, plot_dir / "material.png"))
    return paths
