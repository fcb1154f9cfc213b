"""The ``throughflow`` command: exit codes, messages without tracebacks, and a real run."""

import json
import subprocess
import sys
from pathlib import Path

import meshio
import pytest
from click.testing import CliRunner
from throughflow.cli import cli
from throughflow.io.paraview import read_pvd
from throughflow.io.run_dir import load_run

ROOT = Path(__file__).resolve().parents[1]
SOD = str(ROOT / "cases" / "sod.toml")
TINY_SOD = ["--set", "setup.n_left=50", "--set", "time.end=0.02", "--set",
            "time.output_interval=0.01"]
RUN_KEYS = {"n_particles", "n_steps", "wall_seconds", "particle_steps_per_second", "threads",
            "version", "l1_rho", "l1_u", "l1_p"}


def invoke(*args: str):
    return CliRunner().invoke(cli, list(args))


def test_validate_prints_ok_and_the_resolved_case() -> None:
    result = invoke("validate", SOD)
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith(f"ok: {SOD}")
    assert "shock_tube" in result.stdout and "artificial viscosity" in result.stdout


def test_validate_json_holds_the_defaults() -> None:
    result = invoke("validate", SOD, "--json", "--set", "time.end=0.1")
    assert result.exit_code == 0
    resolved = json.loads(result.stdout)
    assert resolved["time"]["end"] == 0.1 and resolved["run"]["threads"] == 0


@pytest.mark.parametrize("args, key", [
    (["validate", SOD, "--set", "physics.alfa=1"], "physics.alfa"),
    (["validate", SOD, "--set", "time.end=-1"], "time.end"),
    (["validate", SOD, "--set", "setup.kind=no_such_setup"], "setup.kind"),
    (["validate", SOD, "--set", "time.end"], "time.end"),
    (["run", SOD, "--out", "unused", "--set", "gas.gamma=0.9"], "gas.gamma"),
])
def test_bad_case_input_exits_2_with_the_key_and_no_traceback(args: list[str], key: str) -> None:
    result = invoke(*args)
    assert result.exit_code == 2
    assert key in result.stderr and result.stderr.startswith("error: ")
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_missing_and_malformed_case_files_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[time]\nend = \n")
    for path in (tmp_path / "absent.toml", bad):
        result = invoke("validate", str(path))
        assert result.exit_code == 2 and "Traceback" not in result.output


def test_the_installed_command_prints_no_traceback(tmp_path: Path) -> None:
    # A real process, so nothing of click's test runner can hide a traceback.
    completed = subprocess.run(
        [sys.executable, "-m", "throughflow.cli", "validate", SOD, "--set", "time.ned=1"],
        capture_output=True, text=True, cwd=tmp_path, check=False)
    assert completed.returncode == 2
    assert "did you mean 'time.end'" in completed.stderr
    assert "Traceback" not in completed.stderr + completed.stdout


def test_info_lists_versions_and_kind_codes() -> None:
    result = invoke("info")
    assert result.exit_code == 0, result.output
    assert "kind codes" in result.stdout and "fluid=" in result.stdout


def test_run_writes_every_output(tmp_path: Path) -> None:
    out = tmp_path / "sod"
    result = invoke("run", SOD, "--out", str(out), "--no-progress", "--threads", "1", *TINY_SOD)
    assert result.exit_code == 0, result.output

    summary = json.loads((out / "summary.json").read_text())
    assert RUN_KEYS <= set(summary)
    assert summary == json.loads(result.stdout)
    assert summary["threads"] == 1 and summary["n_steps"] > 0
    assert summary["n_particles"] == 50 + 6  # 50 / 8 right particles, rounded
    assert "where the solver's time went: " in result.stderr and "rates" in result.stderr

    run = load_run(out)
    assert len(run.snapshots) == 3  # t = 0, 0.01, 0.02
    assert run.snapshot(-1).time == pytest.approx(0.02)
    assert list(run.diagnostics["t"]) == pytest.approx([0.0, 0.01, 0.02])
    assert (out / "diagnostics.csv").read_text().startswith("t,dt,step,n_particles,mass,")
    entries = read_pvd(out / "paraview" / "particles.pvd")
    assert len(entries) == 3 and all(path.exists() for _, path in entries)
    assert len(meshio.read(entries[-1][1]).points) == summary["n_particles"]
    assert (out / "plots" / "shock_tube.png").stat().st_size > 0
    assert run.case["run"]["threads"] == 1  # --threads went through the schema


def test_run_without_outputs_writes_only_summary_csv_and_progress(tmp_path: Path) -> None:
    out = tmp_path / "bare"
    result = invoke("run", SOD, "--out", str(out), "--no-progress", *TINY_SOD,
                    "--set", "output.snapshots=false", "--set", "output.paraview=false",
                    "--set", "output.plots=false")
    assert result.exit_code == 0, result.output
    names = {p.name for p in out.iterdir()}
    assert names - {"case.json", "case.toml"} == {"diagnostics.csv", "summary.json",
                                                  "progress.json"}
    assert len(names) == 4  # one copy of the resolved case


def test_a_failing_simulation_exits_1_with_a_message(tmp_path: Path) -> None:
    # A time-step floor above the step the CFL condition allows stops the run at once.
    result = invoke("run", SOD, "--out", str(tmp_path / "fail"), "--no-progress", *TINY_SOD,
                    "--set", "time_step.dt_min=0.005")
    assert result.exit_code == 1
    assert "simulation" in result.stderr and "failed" in result.stderr
    assert "Traceback" not in result.output
