"""``run(case)``: make the particles, drive ``_core.Simulation`` from output time to output time,
write the outputs, and summarise.

The Rust core does all the stepping (``advance`` releases the GIL and returns after
``progress_every_steps`` steps so the progress bar moves); Python only writes files between
calls and never touches particles one by one.

A run the core stops (``_core.SimulationError``) still ends with a summary: the set-up
summarises what was recorded up to the last good output time, the summary says
``failed: true`` and the ``error``, the last good state is kept as a snapshot, and then the
error is raised again (``raise_on_failure=False`` returns the result instead).
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from tqdm import tqdm

import throughflow
from throughflow.case import Case, load_case
from throughflow.io import run_dir
from throughflow.io.checkpoint import (
    checkpoint_dir,
    newest_checkpoint,
    read_checkpoint,
    read_records,
    remove_checkpoints,
    write_record,
)
from throughflow.io.progress import ProgressFile
from throughflow.io.run_writer import RunWriter
from throughflow.io.series import diagnostics_row
from throughflow.run_control import (
    CheckpointPolicy,
    RestartError,
    RunInterrupted,
    StopRequests,
    check_same_case,
    comparable_case,
)
from throughflow.run_warnings import RunWarnings

if TYPE_CHECKING:
    from throughflow import _core
    from throughflow.setups.base import InitialState

# dt_max = inf in the case means "no cap"; the core takes a finite float.
NO_DT_CAP = 1e300
# Snapshot fields named with this prefix come from the core's per-wall-particle force
# (``wall_force_id``, ``wall_force_pressure``, ``wall_force_repulsion``, ``wall_force_viscous``,
# ``wall_force_artificial``).
WALL_FORCE_PREFIX = "wall_force_"


@dataclass
class RunResult:
    """Everything a run produced, for analysis in Python without reading files back."""

    case: Case
    out_dir: Path | None
    time: float  # the simulated time reached
    final: dict[str, np.ndarray]  # Simulation.arrays() at the end
    # (time, arrays) at every output time, holding only the arrays the set-up's summarize
    # needs (Setup.snapshot_fields); the full arrays are in the HDF5 snapshots.
    snapshots: list[tuple[float, dict[str, np.ndarray]]] = field(default_factory=list)
    diagnostics: list[dict[str, float]] = field(default_factory=list)  # one row per output
    # Simulation.diagnostics() as the core returns it, per output (domain_mass and the
    # per-zone budgets included, which the CSV row does not hold).
    core_diagnostics: list[dict[str, Any]] = field(default_factory=list)
    error: str | None = None  # the SimulationError message when the core stopped the run
    failure_time: float | None = None  # the simulated time at which it stopped
    summary: dict[str, Any] = field(default_factory=dict)
    plots: list[Path] = field(default_factory=list)
    # The core's early warnings (time-step collapses), oldest first (run_warnings.py).
    warnings: list[dict[str, Any]] = field(default_factory=list)

    @property
    def failed(self) -> bool:
        return self.error is not None


FAILED_PARTICLES_FILE = "failed_particles.csv"
FAILED_STATE_FILE = "failed_state.vtu"


def write_failure(out_dir: Path, arrays: dict[str, np.ndarray],
                  particles: list[dict[str, Any]]) -> None:
    """The particles the core named (CSV) and the whole failing state (VTU for ParaView)."""
    import csv

    from throughflow.io.atomic import atomic_path
    from throughflow.io.paraview import write_vtu

    with atomic_path(out_dir / FAILED_PARTICLES_FILE) as temporary:
        with temporary.open("w", newline="", encoding="utf-8") as file:
            writer = csv.writer(file)
            writer.writerow(["id", "kind", "quantity", "value", "index", "position"])
            for p in particles:
                writer.writerow([p["id"], p["kind"], p["quantity"], repr(p["value"]),
                                 p["index"], " ".join(repr(v) for v in p["position"])])
    write_vtu(out_dir / FAILED_STATE_FILE, arrays)


def distribution_figures(rows: list[dict[str, float]]) -> dict[str, float | int | None]:
    """The closest fluid pair (over mean h) and the most clumped pairs at any output
    (io/series.py's distribution columns; None where no output holds them)."""
    held = [row for row in rows if math.isfinite(row.get("closest_fluid_pair_h", math.nan))]
    return {"closest_fluid_pair_h": min((row["closest_fluid_pair_h"] for row in held),
                                        default=None),
            "close_fluid_pairs_max": max((int(row["close_fluid_pairs"]) for row in held),
                                         default=None)}


def physics_settings(case: Case) -> dict[str, Any]:
    """The case's physics in the shape of ``_core.PhysicsSettings`` (None = term off)."""
    physics = case.physics
    step = case.time_step
    return {
        "gamma": case.gas.gamma,
        "gas_constant": case.gas.gas_constant,
        "kernel": physics.kernel,
        "kernel_correction": physics.kernel_correction,
        "adaptive_smoothing": physics.adaptive_smoothing,
        "artificial_viscosity": physics.artificial_viscosity.model_dump()
        if physics.artificial_viscosity else None,
        "physical_viscosity": physics.physical_viscosity.model_dump()
        if physics.physical_viscosity else None,
        "repulsion": physics.repulsion.model_dump() if physics.repulsion else None,
        "density_diffusion": physics.density_diffusion.model_dump()
        if physics.density_diffusion else None,
        "heat_conduction": {"conductivity": case.gas.gamma * physics.physical_viscosity.mu
                                            / physics.heat_conduction.prandtl}
        if physics.heat_conduction and physics.physical_viscosity else None,
        "wall_contact": physics.wall_contact.model_dump() if physics.wall_contact else None,
        "wall_density": physics.wall_density,
        "wall_proximity": physics.wall_proximity,
        "wall_normal_velocity": physics.wall_normal_velocity,
        "particle_shifting": physics.particle_shifting.model_dump()
        if physics.particle_shifting else None,
        "duct_area": None,  # set from the set-up's initial state (a nozzle's A(x))
        "time_step": {
            "scheme": step.scheme,
            "cfl": step.cfl,
            "viscous": step.viscous,
            "force": step.force,
            "dt_max": min(step.dt_max, NO_DT_CAP),
            "dt_min": step.dt_min,
        },
    }


def output_times(end: float, interval: float) -> list[float]:
    """Output times after t = 0: every ``interval``, the last one exactly ``end``.

    A last interval shorter than 1e-9 of an interval is merged into the one before, so that
    round-off in end / interval does not add a near-duplicate output.
    """
    count = max(1, math.ceil(end / interval - 1e-9))
    return [min(i * interval, end) for i in range(1, count)] + [end]


class _Progress:
    """tqdm over simulated time: its rate and ETA are in simulated time per wall second."""

    def __init__(self, case: Case, enabled: bool):
        self.bar = tqdm(
            total=case.time.end,
            disable=not enabled,
            desc=case.case.name,
            unit="t",
            bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} "
                       "[{elapsed}<{remaining}{postfix}]",
            dynamic_ncols=True,
        )

    def update(self, sim: Any) -> None:
        self.bar.set_postfix_str(
            f"steps={sim.step_count} dt={sim.dt:.3g} N={sim.n_particles}", refresh=False)
        self.bar.update(sim.time - self.bar.n)

    def close(self) -> None:
        self.bar.close()


def _restored(out_dir: Path, case: Case) -> tuple[dict[str, Any], dict[str, Any], Path]:
    """The newest checkpoint's core state and runner state, checked against ``case``."""
    path = newest_checkpoint(out_dir)
    if path is None:
        raise RestartError(
            f"no checkpoint in {checkpoint_dir(out_dir)}: the run in {out_dir} wrote none "
            f"(one is written every run.checkpoint_wall_seconds of wall time, every "
            f"run.checkpoint_interval of simulated time, and on SIGINT), or it finished and "
            f"removed them. Run the case again without --restart")
    core_state, runner_state = read_checkpoint(path)
    check_same_case(case, runner_state["case"], path)
    return core_state, runner_state, path


def new_simulation(case: Case, initial: InitialState, threads: int | None) -> _core.Simulation:
    """The core simulation of a case's initial state, with its wall-force gauge and mirror
    points (what ``run`` starts from; the benchmarks build theirs with it too)."""
    from throughflow import _core

    settings = physics_settings(case)
    settings["duct_area"] = initial.duct_area
    sim = _core.Simulation(case.case.dimension, settings, initial.particles(), initial.domain,
                           threads, initial.zones or None)
    if initial.wall_force_gauge is not None:
        sim.set_wall_force_gauge(initial.wall_force_gauge)
    if initial.wall_mirror_offsets is not None:
        sim.set_wall_mirror_offsets(np.ascontiguousarray(initial.wall_mirror_offsets, float))
    return sim


def run(
    case: Case | str | Path,
    out_dir: str | Path | None = None,
    progress: bool = True,
    threads: int | None = None,
    raise_on_failure: bool = True,
    restart: bool = False,
) -> RunResult:
    """Run a case (a :class:`Case` or a path to its TOML file) to ``time.end``.

    With ``out_dir`` the run writes its folder (snapshots, ParaView, CSV, plots,
    ``summary.json``) and checkpoints (``run.checkpoint_*``) that ``restart=True`` continues
    from, bitwise as if never stopped; without, it only returns the :class:`RunResult`.
    ``threads`` overrides ``run.threads`` (0 = all cores). SIGINT or SIGTERM writes a
    checkpoint and raises :class:`RunInterrupted`.

    If the solver stops, the summary (``failed: true``, ``error``, and the set-up's figures
    over the outputs recorded before the failure) and the plots are still written, and the
    last good output is written as a snapshot if it was not already; then
    ``_core.SimulationError`` is raised, with the :class:`RunResult` as its ``result``
    attribute. With ``raise_on_failure=False`` the result is returned instead.
    """
    from throughflow import _core

    started = wallclock.perf_counter()
    if not isinstance(case, Case):
        case = load_case(case)
    if restart and out_dir is None:
        raise RestartError("a restart continues a run folder: give out_dir")
    resume = _restored(Path(out_dir), case) if restart else None  # type: ignore[arg-type]
    progress_file = None
    if out_dir is not None:  # written at once: status then sees a run setting up
        progress_file = ProgressFile(out_dir, case.case.name, case.time.end,
                                     resume[1].get("wall_seconds", 0.0) if resume else 0.0,
                                     clock_start=started)
        progress_file.update(resume[0]["time"] if resume else 0.0,
                             resume[0]["step_count"] if resume else 0, 0, 0.0, "starting")
    setup = case.setup_spec
    dim = case.case.dimension
    initial = setup.make_initial(case)
    thread_count = case.run.threads if threads is None else threads
    settings = physics_settings(case)
    settings["duct_area"] = initial.duct_area
    if resume is not None:
        sim = _core.Simulation.restore(dim, settings, resume[0], initial.domain,
                                       thread_count or None, initial.zones or None)
    else:
        sim = new_simulation(case, initial, thread_count or None)
    sim.set_max_particles(case.run.max_particles)
    # inf: no watch (the core takes None)
    sim.set_collapse_warning(case.run.collapse_warning
                             if math.isfinite(case.run.collapse_warning) else None)
    runner_state = resume[1] if resume is not None else {}

    has_walls = bool(np.any(initial.kind == _core.kind_codes()["wall"]))
    writer = None
    if out_dir is not None:
        zone_names = tuple(zone["name"] for zone in initial.zones or [])
        writer = RunWriter(out_dir, case.to_dict(), dim, case.output.snapshots,
                           case.output.paraview, zone_names, walls=has_walls,
                           resume=runner_state.get("writer"))
    checkpoints = CheckpointPolicy(case, writer.path if writer is not None else None,
                                   runner_state.get("next_checkpoint_time"))
    warnings = RunWarnings(writer.path if writer is not None else None,
                           runner_state.get("warnings"))
    result = RunResult(case=case, out_dir=Path(out_dir) if out_dir is not None else None,
                       time=sim.time, final={})
    snapshot_attrs = {"case": case.case.name, "version": throughflow.__version__}
    times = output_times(case.time.end, case.time.output_interval)
    # The last recorded state: (index, step) and whether its snapshot was written. A
    # restart cannot write that snapshot later (the checkpoint holds the state after it).
    last = {**runner_state.get("last", {"index": -1, "step": 0}), "written": bool(resume)}
    clock = {"solver_seconds": runner_state.get("solver_seconds", 0.0),
             "particle_steps": runner_state.get("particle_steps", 0),
             "earlier_wall_seconds": runner_state.get("wall_seconds", 0.0),
             "earlier_pass_seconds": runner_state.get("pass_seconds", {})}

    def pass_seconds() -> dict[str, float]:
        """Seconds per pass of the core's step over the whole run (a restored core counts
        from zero; the checkpoint carries what came before)."""
        earlier = clock["earlier_pass_seconds"]
        return {name: earlier.get(name, 0.0) + seconds
                for name, seconds in sim.pass_seconds().items()}

    def add_to_result(row: dict[str, Any], core_diagnostics: dict[str, Any],
                      fields: dict[str, np.ndarray]) -> None:
        result.diagnostics.append(row)
        result.core_diagnostics.append(core_diagnostics)
        if setup.snapshot_fields:
            result.snapshots.append((row["t"], fields))

    def record(index: int) -> None:
        arrays = sim.arrays()
        core_diagnostics = sim.diagnostics()
        row = diagnostics_row(core_diagnostics, sim.time, sim.dt, sim.step_count, dim,
                              walls=has_walls)
        if any(name.startswith(WALL_FORCE_PREFIX) for name in setup.snapshot_fields):
            # the force on each wall particle (by id): the set-up's surface traction
            arrays = {**arrays, **{WALL_FORCE_PREFIX + key: value
                                   for key, value in sim.wall_particle_forces().items()}}
        fields = {name: arrays[name] for name in setup.snapshot_fields}
        add_to_result(row, core_diagnostics, fields)
        result.final, result.time = arrays, sim.time
        last.update(index=index, step=sim.step_count, written=False)
        if writer is not None:
            if checkpoints.enabled:
                write_record(writer.path, index, row, core_diagnostics, fields)
            writer.write_row(row)
            if index % case.output.snapshot_every == 0 or index == len(times):
                writer.write_snapshot(arrays, sim.time, sim.step_count, snapshot_attrs)
                last["written"] = True

    def checkpoint(next_output: int) -> Path:
        assert writer is not None
        return checkpoints.write(sim, {
            "case": comparable_case(case.to_dict()), "next_output": next_output,
            "writer": writer.writer_state(), "last": last,
            "solver_seconds": clock["solver_seconds"],
            "particle_steps": clock["particle_steps"],
            "pass_seconds": pass_seconds(),
            "perturbations_applied": applied["count"],
            "warnings": warnings.entries,
            "wall_seconds": clock["earlier_wall_seconds"] + wallclock.perf_counter() - started})

    # The set-up's velocity changes during the run, in time order; a restart knows how
    # many its run had applied.
    perturbations = sorted(setup.perturbations(case), key=lambda p: p.time)
    applied = {"count": runner_state.get("perturbations_applied", 0)}

    def apply_due_perturbations() -> None:
        while (applied["count"] < len(perturbations)
               and sim.time >= perturbations[applied["count"]].time):
            sim.add_fluid_velocity(np.ascontiguousarray(
                perturbations[applied["count"]].velocity(sim.arrays()), dtype=np.float64))
            applied["count"] += 1

    def advance_to(t_out: float) -> float:
        """The next time to stop at: the output time or an earlier perturbation's."""
        apply_due_perturbations()
        if applied["count"] < len(perturbations):
            return min(t_out, perturbations[applied["count"]].time)
        return t_out

    first_output = runner_state.get("next_output", 0)
    if resume is not None:
        for record_of in read_records(writer.path, first_output):  # type: ignore[union-attr]
            add_to_result(*record_of)
        result.final = sim.arrays()
    bar = _Progress(case, progress)

    def report(state: str, error: str | None = None) -> None:
        if progress_file is not None:
            progress_file.update(sim.time, sim.step_count, sim.n_particles, sim.dt, state,
                                 error)

    report("running")
    state_after_loop, stop_error = "stopped", None  # unless the loop ends or the core fails
    failure: Exception | None = None
    try:
        with StopRequests() as stop:
            if first_output == 0:
                record(0)
                first_output = 1
            for index in range(first_output, len(times) + 1):
                t_out = times[index - 1]
                while sim.time < t_out:
                    n_particles = sim.n_particles
                    tick = wallclock.perf_counter()
                    try:
                        taken = sim.advance(until=advance_to(t_out),
                                            max_steps=case.time.progress_every_steps)
                    finally:
                        clock["solver_seconds"] += wallclock.perf_counter() - tick
                    clock["particle_steps"] += taken * n_particles
                    warnings.take(sim)
                    bar.update(sim)
                    report("running")
                    if stop.signal_name is not None:
                        path = checkpoint(index) if checkpoints.enabled else None
                        raise RunInterrupted(stop.signal_name, path, sim.time, sim.step_count)
                    if taken == 0:  # the core says it is there; do not spin on round-off
                        break
                    if sim.time < t_out and checkpoints.due(sim.time):
                        checkpoint(index)
                record(index)
                if index < len(times) and checkpoints.due(sim.time):
                    checkpoint(index + 1)
        state_after_loop = "summarising"
    except _core.SimulationError as error:
        failure = error
        result.error, result.failure_time = str(error), sim.time
        if writer is not None and last["index"] >= 0 and not last["written"]:
            # Keep the last good state as a snapshot; the failed state goes to its own files.
            writer.write_snapshot(result.final, result.time, last["step"], snapshot_attrs)
        if writer is not None:
            write_failure(writer.path, sim.arrays(), getattr(error, "particles", []))
        state_after_loop = "summarising"
    except BaseException as error:  # a signal (RunInterrupted), Ctrl-C, a bug
        stop_error = f"{type(error).__name__}: {error}"
        raise
    finally:
        bar.close()
        try:
            report(state_after_loop, stop_error)
        finally:
            if writer is not None:
                writer.close()
    try:
        wall_seconds = clock["earlier_wall_seconds"] + wallclock.perf_counter() - started
        solver_seconds = clock["solver_seconds"]
        particle_steps = clock["particle_steps"]

        try:
            figures = setup.summarize(result)
        except Exception as error:
            if failure is None:
                raise
            # A summary of a run cut short must not hide why it was cut short.
            figures = {"summarize_error": f"{type(error).__name__}: {error}"}
        result.summary = {
            "case": case.case.name,
            "setup": case.setup.kind,
            **figures,
            "failed": failure is not None,
            **({"error": result.error, "failure_time": result.failure_time}
               if failure is not None else {}),
            "t_end": result.time,
            "n_particles": sim.n_particles,
            **distribution_figures(result.diagnostics),
            "n_steps": sim.step_count,
            "wall_seconds": wall_seconds,
            "solver_seconds": solver_seconds,
            "particle_steps_per_second": particle_steps / solver_seconds if solver_seconds else 0.0,
            "pass_seconds": pass_seconds(),
            "threads": sim.threads,
            "warnings": warnings.entries,
            **({"restarted_from_step": resume[0]["step_count"]} if resume is not None else {}),
            "version": throughflow.__version__,
            "core_version": _core.version(),
        }
        if writer is not None:
            if case.output.plots:
                try:
                    result.plots = setup.plot(result, result.out_dir / run_dir.PLOT_DIR)
                except Exception as error:
                    if failure is None:
                        raise
                    result.summary["plot_error"] = f"{type(error).__name__}: {error}"
            writer.write_summary(result.summary)
            if failure is None:
                remove_checkpoints(writer.path)  # finished: nothing left to continue
            report("failed" if failure is not None else "finished")
    except BaseException as error:  # the summary or the plots broke, or Ctrl-C there
        report("stopped", f"{type(error).__name__} after the stepping: {error}")
        raise
    result.warnings = warnings.entries
    if failure is not None and raise_on_failure:
        failure.result = result  # type: ignore[attr-defined]
        raise failure
    return result
