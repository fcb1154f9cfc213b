"""The ``throughflow`` command: ``run``, ``validate``, ``status``, ``summarize``, ``animate``
and ``info``.

Exit codes: 0 success, 1 the simulation failed (or the core is not built), 2 bad input (case
file, ``--set`` override or command line), 130 interrupted. Bad input is reported as the
one-paragraph :class:`CaseError` message, never a traceback.
"""

import json
import os
import sys
from pathlib import Path
from typing import Any

import click

import throughflow
from throughflow.case import Case, CaseError, load_case
from throughflow.setups import SETUPS

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

_case_argument = click.argument("case_file", metavar="CASE",
                                type=click.Path(dir_okay=False, path_type=Path))
_set_option = click.option(
    "--set", "overrides", multiple=True, metavar="KEY=VALUE",
    help="Override a case key, value as a TOML literal: --set time.end=0.1 (repeatable).")


def _first_warning_state(result: Any) -> str | None:
    """The failure note on the first time-step collapse a failed run warned of."""
    from throughflow.run_warnings import first_state_note

    return first_state_note(result.warnings, result.out_dir) if result is not None else None


def _load(case_file: Path, overrides: list[str]) -> Case:
    try:
        return load_case(case_file, overrides)
    except CaseError as error:
        click.echo(f"error: {error}", err=True)
        sys.exit(EXIT_BAD_INPUT)


def _describe(case: Case) -> list[str]:
    """A few lines saying what the resolved case will do."""
    physics = case.physics
    terms = [f"kernel {physics.kernel}", f"kernel_correction {physics.kernel_correction}"]
    for name in ("artificial_viscosity", "physical_viscosity", "repulsion"):
        table = getattr(physics, name)
        if table is not None:
            values = ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in table.model_dump().items() if v is not None)
            terms.append(f"{name.replace('_', ' ')} ({values})")
    outputs = [name for name in ("snapshots", "paraview", "plots")
               if getattr(case.output, name)] or ["summary and CSV only"]
    from throughflow.runner import output_times

    n_outputs = len(output_times(case.time.end, case.time.output_interval))
    setup_values = case.setup.model_dump(exclude={"kind"})
    return [
        f"case     {case.case.name} ({case.case.dimension}D, {case.case.units})"
        + (f": {case.case.description}" if case.case.description else ""),
        f"setup    {case.setup.kind}: " + ", ".join(f"{k}={v}" for k, v in setup_values.items()),
        f"time     end {case.time.end:g}, {n_outputs} outputs every "
        f"{case.time.output_interval:g}",
        f"gas      gamma {case.gas.gamma:g}, R {case.gas.gas_constant:g}",
        f"physics  {'; '.join(terms)}",
        f"output   {', '.join(outputs)}",
    ]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(throughflow.__version__, prog_name="throughflow")
def cli() -> None:
    """SPH for flows through open domains."""


@cli.command("run")
@_case_argument
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Folder for the run's files (created; existing files are replaced).")
@click.option("--restart", "restart_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Continue the run in this folder from its newest checkpoint (the same "
                   "case; only [run] and [output] keys may change).")
@_set_option
@click.option("--threads", type=click.IntRange(min=0), default=None,
              help="Threads for the solver, 0 for all cores (overrides run.threads).")
@click.option("--no-progress", is_flag=True, help="Do not show the progress bar.")
def run_command(case_file: Path, out_dir: Path | None, restart_dir: Path | None,
                overrides: tuple[str, ...], threads: int | None, no_progress: bool) -> None:
    """Run CASE and write its outputs and summary.json into --out (or continue the run in
    --restart DIR)."""
    if restart_dir is not None and out_dir is not None and out_dir != restart_dir:
        click.echo(f"error: --restart {restart_dir} continues that folder; drop --out {out_dir} "
                   "or give the same folder to both", err=True)
        sys.exit(EXIT_BAD_INPUT)
    out_dir = restart_dir if restart_dir is not None else out_dir
    if out_dir is None:
        click.echo("error: say where the run's files go with --out DIR (or continue a run "
                   "with --restart DIR)", err=True)
        sys.exit(EXIT_BAD_INPUT)
    overrides_list = list(overrides)
    if threads is not None:  # through the schema, so case.json records it
        overrides_list.append(f"run.threads={threads}")
    case = _load(case_file, overrides_list)
    try:
        from throughflow import _core
    except ImportError as error:
        click.echo(f"error: the solver extension throughflow._core is not built ({error}); "
                   "build it with `pip install -e .`", err=True)
        sys.exit(EXIT_FAILED)
    from throughflow.io.run_dir import restart_command
    from throughflow.run_control import RestartError, RunInterrupted
    from throughflow.runner import run

    try:
        result = run(case, out_dir, progress=not no_progress, restart=restart_dir is not None)
    except RestartError as error:
        click.echo(f"error: {error}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except _core.SimulationError as error:
        click.echo(f"error: the simulation of {case_file} failed: {error} (the outputs written "
                   f"before the failure are in {out_dir})", err=True)
        early = _first_warning_state(getattr(error, "result", None))
        if early is not None:
            click.echo(f"note: {early}", err=True)
        sys.exit(EXIT_FAILED)
    except RunInterrupted as stop:
        where = f"stopped by {stop.signal_name} at t = {stop.time:g} (step {stop.step})"
        if stop.checkpoint is None:
            click.echo(f"{where}; no checkpoint was written (run.checkpoint_wall_seconds and "
                       f"run.checkpoint_interval are both inf)", err=True)
        else:
            click.echo(f"{where}; checkpoint written to {stop.checkpoint}. Continue with: "
                       f"{restart_command(out_dir)} "
                       f"(the case as run, --set overrides included)", err=True)
        sys.exit(EXIT_INTERRUPTED)
    except KeyboardInterrupt:
        click.echo(f"interrupted; the files written so far in {out_dir} are complete", err=True)
        sys.exit(EXIT_INTERRUPTED)
    click.echo(json.dumps(result.summary, indent=2, default=str))
    if result.summary.get("pass_seconds"):
        click.echo(_time_per_pass(result.summary["pass_seconds"]), err=True)
    click.echo(f"wrote {out_dir}", err=True)


def _time_per_pass(seconds: dict[str, float]) -> str:
    """'where the solver's time went: rates 68%, ...', the passes of 1% and more, largest
    first (summary.json pass_seconds)."""
    total = sum(seconds.values())
    if total <= 0:
        return "where the solver's time went: (no steps)"
    shares = sorted(((value / total, name) for name, value in seconds.items()), reverse=True)
    return "where the solver's time went: " + ", ".join(
        f"{name.replace('_', ' ')} {share:.0%}" for share, name in shares if share >= 0.01)


@cli.command("validate")
@_case_argument
@_set_option
@click.option("--json", "as_json", is_flag=True, help="Print the resolved case as JSON.")
def validate_command(case_file: Path, overrides: tuple[str, ...], as_json: bool) -> None:
    """Check CASE (with any overrides) without running it."""
    case = _load(case_file, list(overrides))
    if as_json:
        click.echo(json.dumps(case.to_dict(), indent=2))
        return
    click.echo(f"ok: {case_file}")
    for line in _describe(case):
        click.echo(f"  {line}")


@cli.command("animate")
@click.argument("run_dir", metavar="RUN", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path),
              help="The animation file, .gif or .mp4 (default RUN/plots/animation.gif).")
@click.option("--fps", type=click.FloatRange(min=0, min_open=True), default=10.0,
              show_default=True, help="Frames per second.")
@click.option("--from", "start", type=float, default=float("-inf"),
              help="The first snapshot time to show (the case's time units).")
@click.option("--to", "end", type=float, default=float("inf"),
              help="The last snapshot time to show.")
def animate_command(run_dir: Path, out: Path | None, fps: float, start: float,
                    end: float) -> None:
    """Animate the run in RUN, one frame per snapshot (speed contours for the cylinder
    cases). For a smooth wake write snapshots more often, e.g. run with --set
    output.snapshot_every=2."""
    from throughflow.animation import AnimationError, animate

    try:
        path = animate(run_dir, out, fps=fps, start=start, end=end)
    except (AnimationError, CaseError, FileNotFoundError) as error:
        click.echo(f"error: {error}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    click.echo(f"wrote {path}", err=True)


@cli.command("status")
@click.argument("run_dir", metavar="RUN", type=click.Path(path_type=Path))
@click.option("--from", "start", type=float, default=None,
              help="Where the figures so far begin, in the set-up's time unit (D/U for "
                   "the cylinder; default: its averaging window, setup.average_from).")
@click.option("--json", "as_json", is_flag=True, help="Print the status as JSON.")
def status_command(run_dir: Path, start: float | None, as_json: bool) -> None:
    """Where the run in RUN stands: its state, time, time left, newest checkpoint and the
    command that continues it, and the figures so far. For runs going on in the
    background or stopped."""
    from throughflow.status import StatusError, run_status, status_lines

    try:
        status = run_status(run_dir, start)
    except (StatusError, CaseError) as error:
        click.echo(f"error: {error}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    if as_json:
        click.echo(json.dumps(status.to_json(), indent=2))
        return
    for line in status_lines(status):
        click.echo(line)


@cli.command("summarize")
@click.argument("run_dir", metavar="RUN", type=click.Path(file_okay=False, path_type=Path))
@click.option("--average-from", type=float, default=None,
              help="The averaging window's start (setup.average_from; default the case's).")
@click.option("--steady-span", type=float, default=None,
              help="The span the steady criterion looks back over (setup.steady_span; "
                   "default the case's).")
@click.option("--until", type=float, default=None,
              help="The last output time used (default: every recorded output).")
@click.option("--write", is_flag=True,
              help="Also write it to RUN/summary_stopped.json (beside, never over, "
                   "summary.json).")
def summarize_command(run_dir: Path, average_from: float | None, steady_span: float | None,
                      until: float | None, write: bool) -> None:
    """The summary of the run in RUN that stopped before its end (a signal, a crash), from
    the outputs it recorded for its restart: the figures summary.json would hold, over the
    window given here. A finished run has removed those records; its summary.json is its
    summary."""
    from throughflow.io.run_writer import write_json
    from throughflow.stopped import STOPPED_SUMMARY_FILE, SummaryError, summarize_stopped

    try:
        summary = summarize_stopped(run_dir, average_from, steady_span, until)
    except (SummaryError, FileNotFoundError, CaseError) as error:
        click.echo(f"error: {error}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    click.echo(json.dumps(summary, indent=2, default=str))
    if write:
        click.echo(f"wrote {write_json(run_dir / STOPPED_SUMMARY_FILE, summary)}", err=True)


@cli.command("info")
def info_command() -> None:
    """Versions, threads and the particle-kind codes."""
    lines: list[tuple[str, Any]] = [("throughflow", throughflow.__version__),
                                    ("python", sys.version.split()[0]),
                                    ("cpu cores", os.cpu_count()),
                                    ("setups", ", ".join(SETUPS))]
    try:
        from throughflow import _core
    except ImportError as error:
        lines.append(("core", f"not built ({error})"))
        code = EXIT_FAILED
    else:
        lines.append(("core", _core.version()))
        codes = ", ".join(f"{name}={code}" for name, code in _core.kind_codes().items())
        lines.append(("kind codes", codes))
        code = 0
    for name, value in lines:
        click.echo(f"{name:12} {value}")
    sys.exit(code)


def main() -> None:
    cli(prog_name="throughflow")


if __name__ == "__main__":
    main()
