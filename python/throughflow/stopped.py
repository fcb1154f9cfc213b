"""The summary of a run that stopped before ``time.end`` (``throughflow summarize``).

A run stopped by a signal, a crash or a lost machine keeps a record of every output under
``DIR/checkpoints/records`` for its restart (``io/checkpoint.py``). The set-up's own
``summarize``, the code that writes ``summary.json`` at the end of a run, can read those
records as it reads a finished run's outputs, so nothing measured before the stop is lost:
``summarize_stopped`` returns the figures of the outputs recorded so far, over an averaging
window chosen now (``setup.average_from``, ``setup.steady_span``, and ``until``: the last
output used).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from throughflow.case import case_from_dict
from throughflow.io.checkpoint import RECORD_DIR, checkpoint_dir, read_records
from throughflow.io.progress import read_progress
from throughflow.io.run_dir import CASE_JSON_FILE, SUMMARY_FILE
from throughflow.runner import RunResult

# Where ``throughflow summarize --write`` puts it: beside, never over, a run's summary.json
# (whose presence says the run finished).
STOPPED_SUMMARY_FILE = "summary_stopped.json"


class SummaryError(ValueError):
    """The stopped run's summary cannot be made as asked; the message says why and the fix."""


class NotStopped(SummaryError):
    """The folder holds no stopped run: it finished or failed (its summary.json says which),
    or it recorded no output."""


def result_from_records(folder: Path, average_from: float | None = None,
                        steady_span: float | None = None,
                        until: float | None = None) -> RunResult:
    """A RunResult of the outputs recorded in ``folder`` up to ``until`` (all if None), its
    case with ``setup.average_from`` and ``setup.steady_span`` replaced where given."""
    folder = Path(folder)
    if (folder / SUMMARY_FILE).exists():
        ended = json.loads((folder / SUMMARY_FILE).read_text())
        how = (f"failed at t = {ended.get('failure_time')} ({ended.get('error')})"
               if ended.get("failed") else "finished")
        raise NotStopped(f"{folder} {how}: its summary.json is its summary")
    tables = json.loads((folder / CASE_JSON_FILE).read_text())
    for key, value in (("average_from", average_from), ("steady_span", steady_span)):
        if value is not None:
            tables["setup"][key] = value
    case = case_from_dict(tables)
    records = checkpoint_dir(folder) / RECORD_DIR
    count = len(list(records.glob("record_*.npz")))
    if count == 0:
        raise NotStopped(f"{records} holds no records: the run stopped before its first "
                         "output, or ran with both checkpoint intervals at inf")
    if not case.setup_spec.snapshot_fields:
        raise SummaryError(f"the {case.setup.kind} set-up keeps no per-output arrays in its "
                           "records, so its summary cannot be made from them")
    result = RunResult(case=case, out_dir=None, time=0.0, final={})
    recorded = read_records(folder, count)
    for row, core_diagnostics, fields in recorded:
        if until is not None and row["t"] > until + 1e-9:
            break
        result.diagnostics.append(row)
        result.core_diagnostics.append(core_diagnostics)
        result.snapshots.append((row["t"], fields))
        result.time = row["t"]
    if not result.snapshots:
        raise SummaryError(f"--until {until:g} is before the first recorded output "
                           f"(t = {recorded[0][0]['t']:g})")
    result.final = result.snapshots[-1][1]
    return result


def summarize_stopped(folder: Path, average_from: float | None = None,
                      steady_span: float | None = None,
                      until: float | None = None) -> dict[str, Any]:
    """The summary of a stopped run over the outputs recorded so far: the set-up's figures
    with the run statistics a finished run's summary carries, where they can be known (the
    wall time from ``progress.json``), and ``stopped: true``."""
    result = result_from_records(Path(folder), average_from, steady_span, until)
    case = result.case
    start = getattr(case.setup, "average_from", None)
    if start is not None and result.time <= start:
        raise SummaryError(f"the last output used is at t = {result.time:g}, not after "
                           f"setup.average_from = {start:g}: give an earlier --average-from"
                           + (" or a later --until" if until is not None else ""))
    try:
        figures = case.setup_spec.summarize(result)
    except KeyError as missing:
        raise SummaryError(f"the {case.setup.kind} set-up's summary needs the array "
                           f"{missing}, which its records do not keep") from None
    last = result.diagnostics[-1]
    progress = read_progress(folder)
    return {
        "case": case.case.name,
        "setup": case.setup.kind,
        **figures,
        "failed": False,
        "stopped": True,
        "t_end": result.time,
        # every particle, as a finished run's summary counts them (the CSV's n_particles
        # counts those that solve the equations), where the set-up records the kinds
        "n_particles": int(len(result.final["kind"])) if "kind" in result.final else None,
        "n_steps": int(last["step"]),
        "wall_seconds": progress.get("wall_seconds"),
    }
