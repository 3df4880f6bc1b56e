"""The output folder is checked before any computation (a folder that cannot be written, or an
existing file, fails at once: one line, exit code 2), and the stale temporaries of killed runs
in it are removed at the next run."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

import railvib.io.output_folder as output_folder
from railvib.cli import app
from railvib.errors import FileError
from railvib.io import write_results
from railvib.io.output_folder import STALE_AFTER_S, prepare_output_folder
from railvib.pipeline import run_scenario
from railvib.scenario import default_scenario

runner = CliRunner()


def _steps_before_failing(output):
    steps = []
    with pytest.raises(FileError) as error:
        run_scenario(default_scenario(), output, on_step=lambda name, _: steps.append(name))
    return steps, str(error.value)


def test_a_run_onto_an_existing_file_fails_before_computing(tmp_path):
    target = tmp_path / "results"
    target.write_text("a file")
    steps, message = _steps_before_failing(target)
    assert steps == []
    assert message == f"{target}: is a file, not a folder (the output must be a folder)"
    result = runner.invoke(app, ["run", "-o", str(target)])
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == f"error: {message}"
    assert len([line for line in result.stderr.splitlines() if line.strip()]) == 1
    assert target.read_text() == "a file"


def test_a_run_below_a_file_fails_before_computing(tmp_path):
    (tmp_path / "file").write_text("x")
    steps, message = _steps_before_failing(tmp_path / "file" / "out")
    assert steps == []
    assert message == (f"{tmp_path / 'file' / 'out'}: cannot be created: {tmp_path / 'file'} is "
                       "a file, not a folder")


def test_a_folder_that_cannot_be_written_fails_before_computing(tmp_path, monkeypatch):
    """Simulated (the tests may run as root, whom a read-only folder does not stop): creating
    a file in the folder is refused as the system refuses it in a read-only folder."""
    def refuse(*, prefix, suffix, dir):
        raise PermissionError(13, "Permission denied", f"{dir}/{prefix}abc12345{suffix}")

    monkeypatch.setattr(output_folder.tempfile, "mkstemp", refuse)
    steps, message = _steps_before_failing(tmp_path)
    assert steps == []
    assert message == f"{tmp_path}: output folder not writable (Permission denied)"


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="root writes into a read-only folder")
def test_a_read_only_folder_fails_before_computing(tmp_path):
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        steps, message = _steps_before_failing(folder)
        assert steps == [] and "output folder not writable" in message
        steps, message = _steps_before_failing(folder / "below")
        assert steps == [] and message.endswith(f"{folder} is not writable")
    finally:
        folder.chmod(0o755)


def test_a_missing_folder_is_checked_but_not_created(tmp_path):
    assert prepare_output_folder(tmp_path / "a" / "b") == []
    assert not (tmp_path / "a").exists()


def _temporary(folder, name, age):
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_bytes(b"half-written")
    os.utime(path, (time.time() - age, time.time() - age))
    return path


def test_stale_temporaries_are_removed_and_fresh_ones_kept(tmp_path):
    old = STALE_AFTER_S + 5.0                                   # s
    stale = [_temporary(tmp_path, ".results.nc.k2j4_x9q.tmp", old),
             _temporary(tmp_path / "figures", ".velocity.png.abcdefgh.tmp", old)]
    fresh = _temporary(tmp_path, ".summary.csv.zz0011yy.tmp", STALE_AFTER_S - 30.0)
    others = [_temporary(tmp_path, ".notes.tmp", old), _temporary(tmp_path, "results.nc", old),
              _temporary(tmp_path / "elsewhere", ".results.nc.k2j4_x9q.tmp", old)]
    (tmp_path / ".link.nc.abcdefgh.tmp").symlink_to(others[1])
    os.utime(tmp_path / ".link.nc.abcdefgh.tmp", (0, 0), follow_symlinks=False)
    removed = prepare_output_folder(tmp_path)
    assert sorted(removed) == sorted(stale)
    assert not any(p.exists() for p in stale)
    assert fresh.exists() and all(p.exists() for p in others)
    assert (tmp_path / ".link.nc.abcdefgh.tmp").is_symlink()


def test_railvib_report_removes_the_stale_temporaries_of_a_killed_run(tmp_path):
    time_s = np.arange(100) * 1e-3
    dataset = xr.Dataset(
        {"velocity": (("time",), 1e-4 * np.sin(60 * time_s), {"units": "m/s", "long_name": "v"})},
        coords={"time": ("time", time_s, {"units": "s", "long_name": "time"})})
    results = write_results(dataset, tmp_path / "results.nc", scenario_json='{"title": "t"}')
    output = tmp_path / "report"
    stale = _temporary(output, ".report.html.q1w2e3r4.tmp", STALE_AFTER_S + 5.0)
    result = runner.invoke(app, ["report", str(results), "-o", str(output)])
    assert result.exit_code == 0, result.stderr
    assert not stale.exists() and (output / "report.html").is_file()
    assert not [p for p in output.rglob(".*.tmp")]
