"""`railvib report` reads a results file it did not write: its variable names never become file
names (nothing is written outside ``-o``), and absurd or non-finite numbers are refused with one
line, exit code 2, nothing written."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from railvib.cli import app
from railvib.io import write_results
from railvib.io.plausibility import MAX_MAGNITUDE
from railvib.report.file_names import MAX_STEM, figure_stems

TIME = np.arange(100) * 1e-3                                    # s


def _results(path, variables: dict[str, tuple[np.ndarray, str]]):
    """A classic-format results file (it allows any variable name, '/' included)."""
    dataset = xr.Dataset(
        {name: (("time",), values, {"units": unit, "long_name": "a test variable"})
         for name, (values, unit) in variables.items()},
        coords={"time": ("time", TIME, {"units": "s", "long_name": "time"})})
    return write_results(dataset, path, scenario_json='{"title": "t"}', file_format="netcdf3")


def _report(results, output):
    result = CliRunner().invoke(app, ["report", str(results), "-o", str(output)])
    return result.exit_code, result.stderr


def _files(folder):
    return {p for p in folder.rglob("*") if p.is_file()}


def test_variable_names_that_are_paths_write_nothing_outside_the_output_folder(tmp_path):
    outside = tmp_path / "outside"
    velocity = 1e-4 * np.sin(60 * TIME)                         # m/s
    names = ["../../escaped", "../../../escaped", str(outside / "absolute"), "..", "a\\..\\b",
             "velocity", "Velocity"]
    results = _results(tmp_path / "input" / "results.nc", {n: (velocity, "m/s") for n in names})
    output = tmp_path / "a" / "b" / "report"
    code, stderr = _report(results, output)
    assert code == 0, stderr
    assert not outside.exists()
    written = _files(tmp_path) - {results}
    assert written and all(output in p.parents for p in written), sorted(written)
    figures = sorted(p.name for p in (output / "figures").iterdir())
    # one figure per variable (and the defects figure, absent here), each a distinct safe name
    assert figures == sorted(f"{s}.png" for s in figure_stems(names).values())
    assert len(figures) == len(names)


def test_figure_stems_are_safe_distinct_and_bounded():
    names = ["../x", "..", "", "/etc/passwd", "x", "X", "a" * 500, "a" * 500 + "b", "ok_name-2"]
    stems = figure_stems(names)
    assert len(set(s.lower() for s in stems.values())) == len(names)
    for stem in stems.values():
        assert stem and len(stem) <= MAX_STEM and set(stem) <= set(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-")
    assert stems["ok_name-2"] == "ok_name-2" and stems["/etc/passwd"] == "etc_passwd"


BAD_VALUES = {
    "absurd velocity": (5e303, "m/s", "'velocity' = 5e+303 [m/s]"),
    "just above the bound": (1.01 * MAX_MAGNITUDE, "m/s", "'velocity' = 1.01e+12 [m/s]"),
    "NaN velocity": (np.nan, "m/s", "'velocity' = nan [m/s]"),
    "infinite velocity": (-np.inf, "m/s", "'velocity' = -inf [m/s]"),
    "infinite level": (np.inf, "dB re 1e-9 m/s", "'velocity' = inf [dB re 1e-9 m/s]"),
    "NaN in a unit that is not a level": (np.nan, "dBm", "'velocity' = nan [dBm]"),
}


@pytest.mark.parametrize("case", sorted(BAD_VALUES))
def test_absurd_or_non_finite_numbers_are_refused(case, tmp_path):
    value, unit, named = BAD_VALUES[case]
    values = 1e-4 * np.sin(60 * TIME)
    values[37] = value
    results = _results(tmp_path / "results.nc", {"velocity": (values, unit)})
    code, stderr = _report(results, tmp_path / "report")
    assert code == 2
    assert stderr == (f"error: {results}: variable {named}: not a number railvib writes (every "
                      "value must be finite and at most 1e+12 in magnitude; a damaged or edited "
                      "file?)\n")
    assert not (tmp_path / "report").exists()


def test_levels_may_be_nan_or_minus_infinity_and_values_up_to_the_bound(tmp_path):
    """A level of a zero velocity is NaN or -inf dB: reported, not refused."""
    level = 60.0 + 0 * TIME                                     # dB
    level[:3] = [np.nan, -np.inf, MAX_MAGNITUDE]
    force = 1e5 + 0 * TIME                                      # N
    force[5] = -MAX_MAGNITUDE
    results = _results(tmp_path / "results.nc", {"level": (level, "dB re 1e-9 m/s"),
                                                 "vdb": (level, "VdB re 2.54e-8 m/s"),
                                                 "force": (force, "N")})
    code, stderr = _report(results, tmp_path / "report")
    assert code == 0, stderr
    assert (tmp_path / "report" / "report.html").is_file()
