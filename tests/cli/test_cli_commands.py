"""The commands a user runs: init, validate, library, schema, run, report, cache, --version."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from typer.testing import CliRunner

from railvib import __version__
from railvib.cli import app
from railvib.io import write_results
from railvib.scenario import default_scenario_text

runner = CliRunner()


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.stdout.strip() == f"railvib {__version__}"


def test_help_everywhere():
    for command in ([], ["run"], ["validate"], ["init"], ["library"], ["schema"], ["report"],
                    ["cache"], ["cache", "info"], ["cache", "clear"], ["validation"]):
        result = runner.invoke(app, [*command, "--help"])
        assert result.exit_code == 0, command
        assert "Usage:" in result.stdout


def test_init_writes_a_valid_documented_scenario(tmp_path):
    path = tmp_path / "site.toml"
    assert runner.invoke(app, ["init", str(path)]).exit_code == 0
    assert "[m/s]" in path.read_text()
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.stderr
    assert "valid" in result.stdout and "30.0 km/h" in result.stdout


def test_init_refuses_to_overwrite(tmp_path):
    path = tmp_path / "site.toml"
    path.write_text("mine")
    result = runner.invoke(app, ["init", str(path)])
    assert result.exit_code == 2 and "exists already" in result.stderr
    assert path.read_text() == "mine"


def test_library_lists_presets_one_line_each():
    result = runner.invoke(app, ["library"])
    assert result.exit_code == 0
    for name in ("t2000", "ballasted_tram_54e1", "brussels"):
        assert name in result.stdout


def test_library_lists_every_track_type_and_every_track_preset():
    from railvib.scenario import preset_names
    from railvib.track_soil import TRACK_TYPES

    result = runner.invoke(app, ["library", "--kind", "track"])
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    for name in TRACK_TYPES:
        line = next(line for line in lines if line.split()[:2] == ["type", name])
        assert len(line.split()) > 4                     # with a description
    for name in preset_names("track"):
        assert any(line.split()[:2] == ["track", name] for line in lines)
    assert "type" in runner.invoke(app, ["library"]).stdout.split()
    assert "type" not in runner.invoke(app, ["library", "--kind", "soil"]).stdout.split()


def test_init_documents_every_field_of_every_track_type_with_its_unit(tmp_path):
    from dataclasses import fields

    from railvib.quantities import quantity_of
    from railvib.track_soil import TRACK_TYPES

    path = tmp_path / "site.toml"
    assert runner.invoke(app, ["init", str(path)]).exit_code == 0
    text = path.read_text()
    for cls in TRACK_TYPES.values():
        for field in fields(cls):
            unit = quantity_of(cls, field.name).unit
            documented = [line for line in text.splitlines()
                          if line.startswith(f"#     {field.name}: ")]
            if not documented:                            # the default ballasted track's own
                lines = text.splitlines()
                at = next(i for i, line in enumerate(lines)
                          if line.startswith((f"# {field.name} =", f"{field.name} =")))
                documented = [lines[at - 1]]
            assert documented[0].endswith(f"[{unit}]"), (cls.__name__, field.name)


def test_library_shows_one_preset_with_provenance():
    result = runner.invoke(app, ["library", "ballasted_tram_54e1"])
    assert result.exit_code == 0
    assert "pad_stiffness" in result.stdout and "estimate" in result.stdout


def test_schema_is_json_schema():
    result = runner.invoke(app, ["schema"])
    schema = json.loads(result.stdout)
    assert schema["title"] == "Scenario" and "analysis" in schema["properties"]


def test_run_stops_at_a_step_not_built_yet_and_writes_nothing(tmp_path):
    """The vehicle/track interaction is built for ballasted track only: on an embedded (slab)
    track run says so (exit code 3) and leaves no output folder."""
    text = default_scenario_text().replace('preset = "ballasted_tram_54e1"',
                                           'preset = "embedded_tram_grooved"')
    path = tmp_path / "slab.toml"
    path.write_text(text)
    result = runner.invoke(app, ["run", str(path), "-o", str(tmp_path / "out")])
    assert result.exit_code == 3, result.stderr
    assert result.stderr.startswith("railvib: not implemented yet: vehicle/track interaction")
    assert "no result was written" in result.stderr
    assert not (tmp_path / "out").exists()


def test_report_rebuilds_figures_from_a_results_file(tmp_path):
    time = np.arange(200) * 1e-3
    dataset = xr.Dataset(
        {"velocity": (("receiver", "time"), np.sin(np.outer([1.0, 0.5], 60 * time)) * 1e-4,
                      {"units": "m/s", "long_name": "ground velocity"})},
        coords={"receiver": ("receiver", ["2 m", "4 m"], {"units": "", "long_name": "receiver"}),
                "time": ("time", time, {"units": "s", "long_name": "time"})})
    path = write_results(dataset, tmp_path / "results.nc", scenario_json='{"title": "t"}')
    result = runner.invoke(app, ["report", str(path), "-o", str(tmp_path / "report")])
    assert result.exit_code == 0, result.stderr
    page = (tmp_path / "report" / "report.html").read_text()
    assert "data:image/png;base64," in page and "ground velocity" in page
    assert (tmp_path / "report" / "figures" / "velocity.png").stat().st_size > 1000


def test_report_of_a_file_that_is_not_a_result(tmp_path):
    junk = tmp_path / "x.nc"
    junk.write_text("nope")
    result = runner.invoke(app, ["report", str(junk)])
    assert result.exit_code == 2 and "not a readable netCDF" in result.stderr


def test_cache_info_and_clear(tmp_path, monkeypatch):
    monkeypatch.setenv("RAILVIB_CACHE", str(tmp_path))
    (tmp_path / "mobility-x.nc").write_bytes(b"x")
    info = runner.invoke(app, ["cache", "info"])
    assert info.exit_code == 0 and "entries: 1" in info.stdout
    cleared = runner.invoke(app, ["cache", "clear"])
    assert cleared.exit_code == 0 and "removed 1" in cleared.stdout
    assert list(tmp_path.iterdir()) == []


def test_sweep_validates_every_case_before_running(tmp_path):
    path = tmp_path / "sweep.toml"
    path.write_text('[axes]\n"analysis.speed" = [5.0, 0.0]\n')
    result = runner.invoke(app, ["sweep", str(path), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    line = result.stderr.strip()
    assert line.startswith("error: ") and "analysis.speed" in line and "> 0" in line
    assert len(line.splitlines()) == 1
    assert not (tmp_path / "out").exists()
