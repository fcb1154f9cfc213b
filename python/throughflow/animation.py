"""An animation of a run from its snapshots: ``throughflow animate RUN``.

One frame per snapshot in ``RUN/snapshots`` (so the frame interval is ``output.snapshot_every``
outputs: a wake needs ~10 frames per shedding period, e.g. ``--set output.snapshot_every=2``
for the Re = 100 cases, or a restart with it). What a frame shows depends on the run:

- cylinder set-ups: filled contours of |u| / U near the body, as the run's ``speed.png``;
- other 2D runs: the particles coloured by their speed;
- 1D runs: density, velocity and pressure against x.

Every frame shares the colour scale (or the axes' limits), so what changes between frames
is the flow. GIF is written with Pillow (matplotlib's ``PillowWriter``); MP4 needs ffmpeg on
the PATH (``FFMpegWriter``).
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from throughflow.io.run_dir import load_run
from throughflow.io.snapshots import load_snapshot
from throughflow.setups.base import kind_codes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

# A frame drawer: (figure, snapshot arrays, snapshot time) -> None, drawing into a cleared
# figure whose size never changes.
FrameDrawer = Callable[["Figure", dict[str, np.ndarray], float], None]

WRITERS = {".gif": "pillow", ".mp4": "ffmpeg"}


class AnimationError(ValueError):
    """Bad input to :func:`animate`; the message says the fix."""


def _times(paths: Sequence[Path]) -> list[float]:
    return [load_snapshot(path, names=()).time for path in paths]


def _read(path: Path, names: Sequence[str]) -> dict[str, np.ndarray]:
    return load_snapshot(path, names).arrays


def _dimension(path: Path) -> int:
    return load_snapshot(path, names=()).dim


def _fluid_ranges(paths: Sequence[Path], names: Sequence[str]) -> dict[str, np.ndarray]:
    """Each array's smallest and largest value over the fluid particles of every snapshot
    (per column: ``x`` gives [[x0, y0], [x1, y1]]), so all frames share their scales;
    ``speed`` is |v|."""
    fluid = kind_codes()["fluid"]
    ranges: dict[str, np.ndarray] = {}
    for path in paths:
        arrays = _read(path, ["kind", *(("v",) if "speed" in names else ()), *names])
        keep = arrays["kind"] == fluid
        for name in names:
            values = _speed(arrays["v"][keep]) if name == "speed" else arrays[name][keep]
            values = values.reshape(len(values), -1)
            if not len(values):
                continue
            low, high = values.min(axis=0), values.max(axis=0)
            if name in ranges:
                low = np.minimum(low, ranges[name][0])
                high = np.maximum(high, ranges[name][1])
            ranges[name] = np.array([low, high])
    return ranges


def _padded(low: float, high: float) -> tuple[float, float]:
    pad = 0.05 * (high - low) or 0.05 * abs(high) or 0.05
    return low - pad, high + pad


def _speed(v: np.ndarray) -> np.ndarray:
    return np.linalg.norm(v.reshape(len(v), -1), axis=1)


def _cylinder_drawer(case_tables: dict[str, Any], name: str) -> FrameDrawer:
    from throughflow.case import case_from_dict
    from throughflow.setups.cylinder import reference_state
    from throughflow.setups.cylinder_plots import draw_speed

    case = case_from_dict(case_tables)
    u_inf, diameter = reference_state(case)["u"], case.setup.diameter
    # setup.outflow_x and setup.width are in D
    downstream = diameter * min(10.0, case.setup.outflow_x)
    across = diameter * min(3.0, 0.5 * case.setup.width)
    window = (-2.0 * diameter, downstream, -across, across)
    colorbar: dict[str, Any] = {}

    def draw(fig: Figure, arrays: dict[str, np.ndarray], time: float) -> None:
        ax = fig.axes[0] if fig.axes else fig.add_subplot()
        ax.clear()
        contours = draw_speed(ax, arrays, u_inf, 0.5 * diameter, window)
        if not colorbar:  # the levels are fixed (0 to 1.5 U), so one colour bar serves all
            colorbar["bar"] = fig.colorbar(contours, ax=ax, label="|u| / U")
        fig.suptitle(f"{name}: speed at t U/D = {time * u_inf / diameter:.2f}")

    return draw


def _scatter_drawer(paths: Sequence[Path], name: str) -> FrameDrawer:
    fluid = kind_codes()["fluid"]
    ranges = _fluid_ranges(paths, ["x", "speed"])
    top = float(ranges["speed"][1, 0]) if "speed" in ranges else 1.0
    top = top or 1.0
    colorbar: dict[str, Any] = {}

    def draw(fig: Figure, arrays: dict[str, np.ndarray], time: float) -> None:
        ax = fig.axes[0] if fig.axes else fig.add_subplot()
        ax.clear()
        keep = arrays["kind"] == fluid
        x = arrays["x"][keep]
        dots = ax.scatter(x[:, 0], x[:, 1], c=_speed(arrays["v"][keep]), s=3, vmin=0.0,
                          vmax=top, cmap="viridis", linewidths=0)
        if not colorbar:
            colorbar["bar"] = fig.colorbar(dots, ax=ax, label="|u|")
        if "x" in ranges:
            ax.set_xlim(*_padded(*ranges["x"][:, 0]))
            ax.set_ylim(*_padded(*ranges["x"][:, 1]))
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        fig.suptitle(f"{name}: t = {time:.4g}")

    return draw


def _profile_drawer(paths: Sequence[Path], name: str) -> FrameDrawer:
    quantities = (("rho", "density"), ("v", "velocity"), ("p", "pressure"))
    fluid = kind_codes()["fluid"]
    ranges = _fluid_ranges(paths, ["x", "rho", "v", "p"])

    def draw(fig: Figure, arrays: dict[str, np.ndarray], time: float) -> None:
        axes = fig.axes or list(fig.subplots(3, 1, sharex=True))
        keep = arrays["kind"] == fluid
        x = arrays["x"][keep].reshape(-1)
        order = np.argsort(x)
        for ax, (key, label) in zip(axes, quantities, strict=True):
            ax.clear()
            ax.plot(x[order], arrays[key][keep].reshape(-1)[order], ".-", ms=2, lw=0.8)
            if key in ranges:
                ax.set_ylim(*_padded(*ranges[key][:, 0]))
            ax.set_ylabel(label)
            ax.grid(True, lw=0.3)
        if "x" in ranges:
            axes[-1].set_xlim(*_padded(*ranges["x"][:, 0]))
        axes[-1].set_xlabel("x")
        fig.suptitle(f"{name}: t = {time:.4g}")

    return draw


def frame_drawer(case_tables: dict[str, Any], paths: Sequence[Path]) -> FrameDrawer:
    """What a frame of this run shows (see the module docstring); the dimension is the
    snapshots' own, so a folder without its case file still animates."""
    name = case_tables.get("case", {}).get("name", "run")
    if case_tables.get("setup", {}).get("kind") == "cylinder":
        return _cylinder_drawer(case_tables, name)
    if _dimension(paths[0]) == 1:
        return _profile_drawer(paths, name)
    return _scatter_drawer(paths, name)


def animate(run_path: str | Path, out: str | Path | None = None, fps: float = 10.0,
            start: float = -np.inf, end: float = np.inf, dpi: int = 100) -> Path:
    """Write an animation of the run in ``run_path`` (one frame per snapshot with
    ``start <= t <= end``, in the case's time units) to ``out`` (``.gif`` or ``.mp4``;
    default ``RUN/plots/animation.gif``) and return its path."""
    from matplotlib import animation
    from matplotlib.figure import Figure

    run = load_run(run_path)
    out = Path(out) if out is not None else run.path / "plots" / "animation.gif"
    writer_name = WRITERS.get(out.suffix.lower())
    if writer_name is None:
        raise AnimationError(f"cannot write {out.name}: name the animation .gif or .mp4")
    if writer_name == "ffmpeg" and shutil.which("ffmpeg") is None:
        raise AnimationError(f"writing {out.name} needs ffmpeg on the PATH; install it or "
                             "name the animation .gif")
    if fps <= 0:
        raise AnimationError(f"fps must be positive, not {fps:g}")
    times = _times(run.snapshots)
    if len(times) < 2:
        raise AnimationError(
            f"{run.path} has {len(times)} snapshot(s) in {run.path / 'snapshots'}; an "
            "animation needs two or more. Run the case with output.snapshots = true and "
            "output.snapshot_every small enough for the frames you want")
    chosen = [(t, p) for t, p in zip(times, run.snapshots, strict=True) if start <= t <= end]
    if len(chosen) < 2:
        raise AnimationError(
            f"{run.path} has {len(chosen)} snapshot(s) with {start:g} <= t <= {end:g} "
            f"({len(times)} in all); an animation needs two or more. Widen --from/--to, or "
            "write snapshots more often (output.snapshot_every)")
    draw = frame_drawer(run.case, [p for _, p in chosen])
    dimension = _dimension(chosen[0][1])
    fig = Figure(figsize=(8.0, 6.0 if dimension == 1 else 4.5), layout="constrained")
    if writer_name == "pillow":
        writer: Any = animation.PillowWriter(fps=fps)
    else:
        writer = animation.FFMpegWriter(fps=fps)
    out.parent.mkdir(parents=True, exist_ok=True)
    # Layout fixed after the first frame: constrained layout re-placing the axes per frame
    # makes the picture jump.
    with writer.saving(fig, str(out), dpi):
        for index, (time, path) in enumerate(chosen):
            draw(fig, load_snapshot(path).arrays, time)
            if index == 0:
                fig.draw_without_rendering()  # runs the constrained layout once
                fig.set_layout_engine("none")
            writer.grab_frame()
    return out
