"""`urdfkin workspace`: the files and keys it writes, its progress bar, --resume, and bad input."""

import contextlib
import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import urdfkin
from urdfkin.cli import main
from urdfkin.viz.html_export import read_page_commands
from urdfkin.workspace import dask_driver, outputs
from urdfkin.workspace.progress import ProgressBar

SMALL = ["workspace", "planar_2r", "--samples", "20000", "--voxel", "0.1", "--singularity-starts", "50"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ws")
    stderr = io.StringIO()
    with contextlib.redirect_stderr(stderr):
        code = main(SMALL + ["--out", str(out), "--quiet"])
    return code, out, stderr.getvalue()


def test_files_and_documented_npz_keys(small_run):
    code, out, err = small_run
    assert code == 0 and err == ""  # --quiet: no progress bar
    assert sorted(p.name for p in out.iterdir()) == ["workspace.html", "workspace.md", "workspace.npz",
                                                    "workspace_xy.png"]  # planar: no XZ section
    with np.load(out / outputs.MAP_NPZ, allow_pickle=False) as data:  # numpy alone, no pickles
        keys = set(data)
        counts, origin, voxel = data["counts"], data["origin"], data["voxel"]
        assert counts.dtype.kind == "i" and counts.ndim == 3 and counts.sum() == 20000
        assert origin.shape == (3,) and voxel.shape == () and float(voxel) == 0.1
        np.testing.assert_array_equal(data["shape"], counts.shape)
        for key in ("manipulability", "inverse_condition", "dexterity"):
            assert data[key].shape == counts.shape
            assert np.all(data[key][counts == 0] == 0)
        # voxel [ix, iy, iz] spans origin + voxel · [i, i + 1): the tip at rest (2, 0, 0) lies in its voxel
        ijk = np.floor((np.array([2.0, 0.0, 0.0]) - origin) / voxel).astype(int)
        assert counts[tuple(np.minimum(ijk, np.array(counts.shape) - 1))] > 0
        assert data["task"] == "position" and data["approach_axis"] == "x" and data["chunks_done"].all()
    doc = outputs.__doc__
    for key in keys - {"shape", "voxel", "origin"}:
        assert key.split("_")[0] in doc, f"{key} is not documented in urdfkin.workspace.outputs"


def test_summary_page_and_figure(small_run):
    _, out, _ = small_run
    md = (out / outputs.SUMMARY_MD).read_text()
    for text in ("# Workspace of planar_2r", "## Summary", "reach", "m² (area", "## Singularities", "| elbow | joint2 |"):
        assert text in md
    with Image.open(out / "workspace_xy.png") as image:
        assert image.size[0] > 800 and image.size[1] > 300
    commands = read_page_commands((out / outputs.PAGE_HTML).read_text())
    clouds = [c for c in commands if c["type"] == "set_object" and c["object"]["object"]["type"] == "Points"]
    assert len(clouds) == 1
    with np.load(out / outputs.MAP_NPZ) as data:
        reached = int(np.count_nonzero(data["counts"]))
    position = clouds[0]["object"]["geometries"][0]["data"]["attributes"]["position"]["array"]
    assert len(position.data) == reached * 3 * 4  # one float32 point per reached voxel


def test_progress_bar_on_stderr(tmp_path, capsys):
    code, out, err = run(capsys, *SMALL, "--out", str(tmp_path / "a"))
    assert code == 0 and out.split() == [str(tmp_path / "a" / name) for name in
                                         ("workspace.npz", "workspace_xy.png", "workspace.html", "workspace.md")]
    assert "100.0%" in err and "samples" in err and "/s" in err and "ETA" in err


def test_progress_bar_rate_and_eta():
    clock = iter([0.0, 10.0, 20.0]).__next__
    stream = io.StringIO()
    bar = ProgressBar(stream, clock=clock)
    bar(250, 1000)  # at t = 10 s: 25 samples/s, 30 s to go
    bar(1000, 1000)  # t = 20 s, final
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("urdfkin: workspace  25.0% [######") and "25/s, ETA 0:30" in lines[0]
    assert "100.0%" in lines[1] and "ETA 0:00" in lines[1]


def test_resume_of_a_finished_map_changes_nothing_and_other_parameters_are_refused(small_run, capsys):
    _, out, _ = small_run
    with np.load(out / outputs.MAP_NPZ) as data:
        counts = data["counts"].copy()
    code, _, err = run(capsys, *SMALL, "--out", str(out), "--quiet", "--resume")
    assert code == 0, err
    with np.load(out / outputs.MAP_NPZ) as data:
        np.testing.assert_array_equal(data["counts"], counts)
    code, _, err = run(capsys, *SMALL[:3], "30000", *SMALL[4:], "--out", str(out), "--quiet", "--resume")
    assert code == 2 and err.startswith("urdfkin: error: --resume:") and "samples" in err and err.count("\n") == 1
    with np.load(out / outputs.MAP_NPZ) as data:
        np.testing.assert_array_equal(data["counts"], counts)


@pytest.mark.parametrize("args, message", [
    (["--samples", "1000", "--voxel", "0.0001"], "more than the cap of 8,000,000 (MAX_VOXELS)"),
    (["--samples", "0", "--voxel", "0.1"], "--samples: must be positive"),
    (["--samples", "-3", "--voxel", "0.1"], "--samples"),
    (["--samples", "1.5", "--voxel", "0.1"], "whole number"),
    (["--samples", "1000", "--voxel", "0"], "--voxel: must be a positive length"),
    (["--samples", "1000", "--voxel", "0.1", "--workers", "2", "--scheduler", "tcp://x:1"], "not allowed with"),
])
def test_bad_input_is_one_error_line_and_nothing_written(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    code, stdout, err = run(capsys, "workspace", "planar_2r", *args, "--out", str(out))
    assert code == 2 and stdout == ""
    assert err.startswith("urdfkin: error: ") and err.count("\n") == 1 and message in err
    assert not out.exists()


def test_unreachable_scheduler_is_one_error_line_and_nothing_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(dask_driver, "CONNECT_TIMEOUT_S", 1.0)
    out = tmp_path / "never"
    code, stdout, err = run(capsys, "workspace", "planar_2r", "--samples", "1000", "--voxel", "0.1",
                            "--scheduler", "tcp://127.0.0.1:1", "--out", str(out))
    assert code == 2 and stdout == ""
    assert err.startswith("urdfkin: error: scheduler tcp://127.0.0.1:1: cannot connect") and err.count("\n") == 1
    assert not out.exists()


def test_the_single_process_path_imports_no_dask(tmp_path):
    script = ("import sys; from urdfkin.cli import main; "
              f"code = main({SMALL + ['--out', str(tmp_path / 'x'), '--quiet']!r}); "
              "print(code, sorted(m for m in ('dask', 'distributed') if m in sys.modules))")
    env_path = str(Path(urdfkin.__file__).parents[1])
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True,
                          env={"PYTHONPATH": env_path, "PATH": "/usr/bin:/bin"})
    assert done.stdout.split("\n")[-2] == "0 []"
