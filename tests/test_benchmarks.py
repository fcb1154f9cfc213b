"""The step benchmark runs end to end on a tiny box (no timing assertions)."""

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# a table row: N, threads, steps, then the timed columns
ROW = re.compile(r"^\s*400\s+1\s+2\s+\d")


def run_script(name: str, *args: str, timeout: int = 300) -> subprocess.CompletedProcess:
    """Run ``benchmarks/<name>`` with this interpreter; fail the test on a non-zero exit."""
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / name), *args],
                          capture_output=True, text=True, timeout=timeout, check=False)
    assert done.returncode == 0, done.stderr
    return done


def test_step_benchmark_runs_and_prints_a_table(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    done = run_script("step_benchmark.py", "--sizes", "400", "--threads", "1", "--steps", "2",
                      "--repeat", "1", "--json", str(out))
    assert any(ROW.match(line) for line in done.stdout.splitlines()), done.stdout
    results = json.loads(out.read_text())["results"]
    assert len(results) == 1
    row = results[0]
    assert row["n"] == 400 and row["threads"] == 1 and row["steps"] == 2
    assert row["particle_steps_per_second"] > 0
    # 20 x 20 lattice, support 2h = 4 dx: about 46 others within it (49 on the closed disc)
    assert 40 < row["mean_neighbours"] < 52


def test_the_peer_comparison_runs_throughflow_on_a_tiny_cylinder(tmp_path: Path) -> None:
    out = tmp_path / "compare.json"
    done = run_script("compare.py", "--nx", "5", "--steps", "2", "--repeat", "1", "--no-pysph",
                      "--json", str(out))
    rows = json.loads(out.read_text())["results"]
    assert {row["config"] for row in rows} == {"1 thread", "2 threads"}
    assert all(row["n"] > 3000 and row["particle_steps_per_second"] > 0 for row in rows)
    assert "throughflow" in done.stdout


def test_the_pysph_log_parsers_read_the_time_loop_and_the_particle_count(tmp_path: Path) -> None:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import compare
    finally:
        sys.path.pop(0)
    (tmp_path / "flow_past_cylinder_2d.log").write_text(
        "INFO|...|Generating output\nNo of particles:\n  fluid: 2972\n  inlet: 280\n"
        "  wall: 1246\n  Total: 5072\n----\n")
    assert compare._pysph_particles(tmp_path) == 5072
    assert compare._pysph_run_seconds("Setup took: 1.59 secs\nRun took: 0.58146 secs\n") == 0.58146


def test_the_graded_cost_benchmark_runs_both_cases(tmp_path: Path) -> None:
    out = tmp_path / "cost.json"
    run_script("graded_cost.py", "--steps", "1", "--repeat", "1", "--threads", "1", "--json",
               str(out), timeout=600)
    result = json.loads(out.read_text())
    graded, uniform = result["runs"]
    assert graded["n"] < uniform["n"]
    assert 0.0 < result["cost_ratio"]


def test_the_pass_profile_accounts_for_the_step(tmp_path: Path) -> None:
    out = tmp_path / "passes.json"
    done = run_script("pass_profile.py", "--nx", "5", "--steps", "3", "--warmup", "1", "--json",
                      str(out))
    assert "neighbor_search" in done.stdout and "rates" in done.stdout
    row = json.loads(out.read_text())
    passes = row["pass_seconds"]
    # the cylinder has walls and zones: each of these passes ran
    assert all(passes[name] > 0 for name in ("neighbor_search", "rates", "zone_conditions",
                                             "wall_states", "wall_force", "integrate"))
    assert sum(passes.values()) <= row["seconds"]
