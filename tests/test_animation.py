"""``throughflow animate``: one frame per snapshot for each kind of run, the time window,
and bad input named with its fix."""

from pathlib import Path

import pytest
import throughflow
from click.testing import CliRunner
from PIL import Image, ImageChops
from throughflow.animation import AnimationError, animate
from throughflow.case import load_case
from throughflow.cli import cli

ROOT = Path(__file__).resolve().parents[1]
NO_EXTRAS = ["output.paraview=false", "output.plots=false", "output.snapshot_every=1"]


def short_run(tmp_path: Path, name: str, *overrides: str) -> Path:
    out = tmp_path / name
    case = load_case(ROOT / "cases" / f"{name}.toml", [*NO_EXTRAS, *overrides])
    throughflow.run(case, out, progress=False)
    return out


def frames(path: Path) -> list[Image.Image]:
    with Image.open(path) as gif:
        result = []
        for index in range(gif.n_frames):
            gif.seek(index)
            result.append(gif.convert("RGB"))
    return result


@pytest.fixture(scope="module")
def cylinder_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # a coarse Re = 40 cylinder, five outputs 0.1 D/U apart after the impulsive start
    return short_run(tmp_path_factory.mktemp("cylinder"), "cylinder_re40_nonreflecting",
                     "setup.spacing_ratio=0.25", "time.end=0.4", "time.output_interval=0.1",
                     "setup.average_from=0.2")


def test_a_cylinder_run_gives_one_changing_frame_per_snapshot(cylinder_run: Path) -> None:
    path = animate(cylinder_run, fps=5)
    assert path == cylinder_run / "plots" / "animation.gif"
    shown = frames(path)
    assert len(shown) == 5
    assert len({frame.size for frame in shown}) == 1
    # the flow changes from frame to frame (below the title, which shows the time)
    width, height = shown[0].size
    below_title = (0, height // 8, width, height)
    for before, after in zip(shown, shown[1:], strict=False):
        changed = ImageChops.difference(before.crop(below_title), after.crop(below_title))
        assert changed.getbbox() is not None


def test_from_and_to_choose_the_snapshots(cylinder_run: Path, tmp_path: Path) -> None:
    path = animate(cylinder_run, tmp_path / "middle.gif", start=0.15, end=0.35)
    assert len(frames(path)) == 2  # t = 0.2 and 0.3


def test_one_dimensional_and_other_two_dimensional_runs_animate(tmp_path: Path) -> None:
    sod = short_run(tmp_path, "sod", "setup.n_left=50", "time.end=0.02",
                    "time.output_interval=0.01")
    result = CliRunner().invoke(cli, ["animate", str(sod), "--out", str(tmp_path / "sod.gif"),
                                      "--fps", "4"])
    assert result.exit_code == 0, result.output
    assert len(frames(tmp_path / "sod.gif")) == 3
    wave = short_run(tmp_path, "shear_wave", "setup.n=12", "time.end=0.1",
                     "time.output_interval=0.05")
    assert len(frames(animate(wave, tmp_path / "wave.gif"))) == 3


def test_bad_requests_exit_2_and_say_the_fix(cylinder_run: Path, tmp_path: Path) -> None:
    runner = CliRunner()
    cases = [
        (["--out", str(tmp_path / "a.avi")], ".gif or .mp4"),
        (["--from", "5"], "output.snapshot_every"),
        (["--fps", "0"], "--fps"),
    ]
    empty = tmp_path / "empty"
    (empty / "snapshots").mkdir(parents=True)
    for args, fix in cases:
        result = runner.invoke(cli, ["animate", str(cylinder_run), *args])
        assert result.exit_code == 2, result.output
        assert fix in result.output and "Traceback" not in result.output
    result = runner.invoke(cli, ["animate", str(tmp_path / "absent")])
    assert result.exit_code == 2 and "no run folder" in result.output
    result = runner.invoke(cli, ["animate", str(empty)])
    assert result.exit_code == 2 and "output.snapshots = true" in result.output
    with pytest.raises(AnimationError, match="fps"):
        animate(cylinder_run, tmp_path / "b.gif", fps=-1.0)
