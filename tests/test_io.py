"""Run-folder files: HDF5 snapshots, VTU/PVD, the diagnostics CSV, and reading a run back."""

import csv
import json
from pathlib import Path

import meshio
import numpy as np
import pytest
from throughflow.io.paraview import PvdSeries, read_pvd, write_vtu
from throughflow.io.run_dir import load_run
from throughflow.io.run_writer import RunWriter
from throughflow.io.series import SeriesWriter, diagnostics_columns, diagnostics_row, read_series
from throughflow.io.snapshots import list_snapshots, load_snapshot, snapshot_path, write_snapshot


def particle_arrays(n: int, dim: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Arrays in the layout of ``Simulation.arrays()``."""
    rng = np.random.default_rng(seed)
    return {
        "x": rng.uniform(0, 1, (n, dim)),
        "v": rng.normal(size=(n, dim)),
        "rho": rng.uniform(0.5, 2, n),
        "e": rng.uniform(1, 3, n),
        "p": rng.uniform(0.1, 1, n),
        "c": rng.uniform(1, 2, n),
        "m": np.full(n, 1.0 / n),
        "h": np.full(n, 0.03),
        "kind": rng.integers(0, 4, n).astype(np.uint8),
        "id": np.arange(n, dtype=np.uint64),
    }


def diagnostics(dim: int, scale: float = 1.0) -> dict:
    return {"n_particles": 10.0, "mass": 1.0 * scale, "momentum": [0.1 * scale] * dim,
            "kinetic_energy": 0.5, "internal_energy": 2.0, "total_energy": 2.5}


def leftovers(directory: Path) -> list[Path]:
    """Temporary files of the atomic writers (dot-named) that were not moved into place."""
    return [p for p in directory.rglob(".*") if p.is_file()]


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_hdf5_snapshot_round_trip(tmp_path: Path, dim: int) -> None:
    arrays = particle_arrays(50, dim)
    path = write_snapshot(snapshot_path(tmp_path, 3), arrays, time=0.125, step=42, dim=dim,
                          attrs={"case": "unit"})
    assert path.name == "snap_00003.h5"
    snap = load_snapshot(path)
    assert (snap.time, snap.step, snap.dim) == (0.125, 42, dim)
    assert snap.attrs["case"] == "unit"
    assert set(snap.arrays) == set(arrays)
    for name, array in arrays.items():
        np.testing.assert_array_equal(snap[name], array)
        assert snap[name].dtype == array.dtype
    assert leftovers(tmp_path) == []


def test_snapshots_list_in_output_order(tmp_path: Path) -> None:
    for index in (10, 2, 0):
        write_snapshot(snapshot_path(tmp_path, index), particle_arrays(4, 1), index, index, 1)
    assert [p.name for p in list_snapshots(tmp_path)] == [
        "snap_00000.h5", "snap_00002.h5", "snap_00010.h5"]


def test_a_failed_write_leaves_no_file(tmp_path: Path) -> None:
    arrays = particle_arrays(4, 1)
    arrays["bad"] = np.array([object()])  # h5py cannot store this
    path = snapshot_path(tmp_path, 0)
    with pytest.raises(TypeError):
        write_snapshot(path, arrays, 0.0, 0, 1)
    assert not path.exists() and leftovers(tmp_path) == []


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_vtu_reads_back_with_meshio(tmp_path: Path, dim: int) -> None:
    arrays = particle_arrays(30, dim)
    path = write_vtu(tmp_path / "snap_00000.vtu", arrays)
    mesh = meshio.read(path)
    assert mesh.points.shape == (30, 3)
    np.testing.assert_allclose(mesh.points[:, :dim], arrays["x"])
    np.testing.assert_array_equal(mesh.points[:, dim:], 0.0)
    assert mesh.cells[0].type == "vertex" and len(mesh.cells[0].data) == 30
    for name in ("rho", "p", "e", "kind", "id", "m", "h"):
        np.testing.assert_allclose(np.ravel(mesh.point_data[name]), arrays[name])
    np.testing.assert_allclose(mesh.point_data["v"][:, :dim], arrays["v"])
    assert mesh.point_data["v"].shape == (30, 3)
    assert leftovers(tmp_path) == []


def test_pvd_lists_every_snapshot_with_its_time(tmp_path: Path) -> None:
    series = PvdSeries(tmp_path / "paraview" / "particles.pvd")
    times = [0.0, 0.1, 0.2, 0.30000000000000004]
    for index, time in enumerate(times):
        vtu = write_vtu(tmp_path / "paraview" / f"snap_{index:05d}.vtu", particle_arrays(5, 2))
        series.add(time, vtu)
    entries = read_pvd(series.path)
    assert [t for t, _ in entries] == times  # repr keeps every digit
    assert [p.name for _, p in entries] == [f"snap_{i:05d}.vtu" for i in range(4)]
    assert all(p.exists() for _, p in entries)


def test_csv_has_the_header_and_full_precision(tmp_path: Path) -> None:
    path = tmp_path / "diagnostics.csv"
    with SeriesWriter(path, dim=2) as writer:
        writer.write(diagnostics_row(diagnostics(2), 0.0, 1e-3, 0, 2))
        writer.write(diagnostics_row(diagnostics(2, scale=1 / 3), 0.1, 1e-3, 7, 2))
    with path.open() as file:
        header = next(csv.reader(file))
    assert header == ["t", "dt", "step", "n_particles", "mass", "momentum_x", "momentum_y",
                      "kinetic_energy", "internal_energy", "total_energy",
                      "closest_fluid_pair_h", "close_fluid_pairs"]
    columns = read_series(path)
    assert columns["mass"][1] == 1 / 3  # no digits lost
    np.testing.assert_array_equal(columns["step"], [0, 7])


def test_a_file_from_before_the_distribution_columns_is_continued_in_its_layout(
        tmp_path: Path) -> None:
    path = tmp_path / "diagnostics.csv"
    with SeriesWriter(path, dim=2) as writer:
        for step in (0, 7, 9):
            writer.write(diagnostics_row(diagnostics(2), 0.1 * step, 1e-3, step, 2))
    # the same file as an older version wrote it: without the two columns
    older = [",".join(line.split(",")[:10]) for line in path.read_text().splitlines()]
    path.write_text("\r\n".join(older) + "\r\n")
    with SeriesWriter(path, dim=2, keep_rows=2) as writer:
        writer.write(diagnostics_row(diagnostics(2), 1.2, 1e-3, 12, 2))
    columns = read_series(path)
    assert "closest_fluid_pair_h" not in columns
    np.testing.assert_array_equal(columns["step"], [0, 7, 12])
    with pytest.raises(ValueError, match="cannot be continued"):
        path.write_text("t,dt,other\r\n1,2,3\r\n")
        SeriesWriter(path, dim=2, keep_rows=1)


def test_a_row_still_being_written_is_left_out(tmp_path: Path) -> None:
    # a running run read by throughflow status, or one killed while writing a row
    path = tmp_path / "diagnostics.csv"
    with SeriesWriter(path, dim=2) as writer:
        writer.write(diagnostics_row(diagnostics(2), 0.0, 1e-3, 0, 2))
        writer.write(diagnostics_row(diagnostics(2), 0.1, 1e-3, 7, 2))
    whole = path.read_text()
    last = whole[whole.rindex("\n", 0, len(whole) - 1) + 1:]
    path.write_text(whole + last[: len(last) // 2])  # half of a third row, no newline
    np.testing.assert_array_equal(read_series(path)["step"], [0, 7])
    header_only = tmp_path / "header.csv"
    header_only.write_text(whole.split("\n")[0] + "\n0.2,1e-3")
    assert all(len(column) == 0 for column in read_series(header_only).values())


@pytest.mark.parametrize("dim, momentum", [(1, ["momentum_x"]),
                                           (3, ["momentum_x", "momentum_y", "momentum_z"])])
def test_csv_momentum_columns_follow_the_dimension(dim: int, momentum: list[str]) -> None:
    assert [c for c in diagnostics_columns(dim) if c.startswith("momentum")] == momentum


def test_load_run_reads_what_the_writer_wrote(tmp_path: Path) -> None:
    case_tables = {"case": {"name": "unit"}, "time_step": {"dt_max": float("inf")}}
    writer = RunWriter(tmp_path / "run", case_tables, dim=2, snapshots=True, paraview=True)
    for index, time in enumerate([0.0, 0.5, 1.0]):
        writer.write_row(diagnostics_row(diagnostics(2), time, 1e-3, index * 10, 2))
        writer.write_snapshot(particle_arrays(8, 2, seed=index), time, index * 10, {"case": "u"})
    writer.write_summary({"l1_rho": 0.01, "bad": float("nan"), "n": np.int64(3),
                          "cp_theta": [[0.0, float("nan"), 0.1], (5.0, -0.5, float("inf"))],
                          "profile": np.array([1.0, np.nan]), "nested": {"x": np.float64("nan")}})
    writer.close()

    run = load_run(tmp_path / "run")
    assert run.summary == {"l1_rho": 0.01, "bad": None, "n": 3,  # strict JSON: no NaN
                           "cp_theta": [[0.0, None, 0.1], [5.0, -0.5, None]],
                           "profile": [1.0, None], "nested": {"x": None}}
    def refuse(constant: str) -> None:
        raise ValueError(f"summary.json holds {constant}")
    json.loads((tmp_path / "run" / "summary.json").read_text(), parse_constant=refuse)
    assert run.case["case"]["name"] == "unit"
    np.testing.assert_array_equal(run.diagnostics["t"], [0.0, 0.5, 1.0])
    assert len(run.snapshots) == 3 and run.snapshot(-1).time == 1.0
    np.testing.assert_array_equal(run.snapshot(1)["rho"], particle_arrays(8, 2, seed=1)["rho"])
    assert len(read_pvd(tmp_path / "run" / "paraview" / "particles.pvd")) == 3
    assert leftovers(tmp_path) == []


def test_load_run_of_a_missing_folder_says_so(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="no run folder"):
        load_run(tmp_path / "absent")


def test_a_reused_folder_loses_the_old_run_s_snapshots(tmp_path: Path) -> None:
    for count in (3, 1):
        writer = RunWriter(tmp_path, {}, dim=1, snapshots=True, paraview=True)
        for index in range(count):
            writer.write_snapshot(particle_arrays(4, 1), float(index), index, {})
        writer.close()
    assert len(load_run(tmp_path).snapshots) == 1
    assert len(list((tmp_path / "paraview").glob("*.vtu"))) == 1
