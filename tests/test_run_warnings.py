"""The collapse warning through the runner (``run.collapse_warning``,
``throughflow/run_warnings.py``): each warning is said, listed in ``warnings.csv`` and the
summary, the first three states are kept, the watch leaves the run as it was, and a failure
message points at the first kept state."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from throughflow.case import CaseError, load_case
from throughflow.run_warnings import MAX_WARNING_STATES, WARNINGS_FILE, first_state_note
from throughflow.runner import run

ROOT = Path(__file__).resolve().parents[1]
SOD = ROOT / "cases" / "sod.toml"
# The shock tube's CFL step falls by a few per cent over a hundred steps as the waves form:
# a factor of 1.003 makes that five warnings, so the whole path is exercised on a real run.
TOUCHY = ["run.collapse_warning=1.003", "output.plots=false"]


@pytest.fixture(scope="module")
def touchy_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("touchy")
    return folder, run(load_case(SOD, TOUCHY), folder, progress=False)


def test_each_warning_is_listed_and_the_first_states_kept(touchy_run, capsys):
    folder, result = touchy_run
    assert len(result.warnings) > MAX_WARNING_STATES  # the sod run gives more than three
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["warnings"] == json.loads(json.dumps(result.warnings))
    with (folder / WARNINGS_FILE).open(newline="") as file:
        rows = list(csv.DictReader(file))
    assert [int(row["step"]) for row in rows] == [w["step"] for w in result.warnings]
    kept = [w["state_file"] for w in result.warnings if w["state_file"]]
    assert kept == [w["state_file"] for w in result.warnings[:MAX_WARNING_STATES]]
    assert sorted(p.name for p in folder.glob("warning_step*.vtu")) == kept
    for warning, row in zip(result.warnings, rows, strict=True):
        assert warning["dt"] * 1.003 < warning["largest_recent_dt"]
        assert warning["step"] > 200  # the first two windows are never compared
        setter = warning["particles"][0]
        assert setter["quantity"] == "stable time step"
        assert row["setter_id"] == str(setter["id"])
        assert "fell" in warning["message"] and str(setter["id"]) in warning["message"]


def test_the_watch_leaves_the_run_as_it_was(touchy_run, tmp_path):
    _, watched = touchy_run
    quiet = run(load_case(SOD, ["run.collapse_warning=inf", "output.plots=false"]),
                progress=False)
    assert quiet.warnings == []
    assert watched.summary["n_steps"] == quiet.summary["n_steps"]
    for name in ("x", "v", "rho", "e"):
        assert np.array_equal(watched.final[name], quiet.final[name]), name


def test_the_default_factor_is_quiet_on_the_shock_tube():
    result = run(load_case(SOD, ["output.plots=false"]), progress=False)
    assert result.warnings == []


@pytest.mark.parametrize("factor", ["1.0", "0.5", "nan"])
def test_a_factor_not_above_one_is_refused(factor):
    with pytest.raises(CaseError, match="collapse_warning"):
        load_case(SOD, [f"run.collapse_warning={factor}"])


def test_the_failure_note_names_the_first_kept_state(tmp_path):
    entries = [{"step": 5, "time": 0.1, "state_file": None},
               {"step": 300, "time": 1.5, "state_file": "warning_step000000300.vtu"},
               {"step": 400, "time": 2.0, "state_file": "warning_step000000400.vtu"}]
    note = first_state_note(entries, tmp_path)
    assert note is not None and "step 300" in note
    assert str(tmp_path / "warning_step000000300.vtu") in note
    assert first_state_note(entries[:1], tmp_path) is None
    assert first_state_note(entries, None) is None


def test_status_says_how_many_and_where_the_first_state_is(touchy_run):
    from throughflow.status import run_status, status_lines

    folder, result = touchy_run
    first = result.warnings[0]
    line = next(line for line in status_lines(run_status(folder))
                if line.startswith("warnings"))
    assert f"{len(result.warnings)} time-step collapse(s)" in line
    assert f"step {first['step']}" in line and first["state_file"] in line


def test_a_new_run_in_an_old_folder_drops_the_old_warnings(tmp_path):
    (tmp_path / WARNINGS_FILE).write_text("step\n5\n")
    (tmp_path / "warning_step000000005.vtu").write_text("stale")
    result = run(load_case(SOD, ["output.plots=false"]), tmp_path, progress=False)
    assert result.warnings == []
    assert not (tmp_path / WARNINGS_FILE).exists()
    assert list(tmp_path.glob("warning_step*.vtu")) == []
