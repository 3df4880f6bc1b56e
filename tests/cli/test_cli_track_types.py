"""``railvib run`` on every track preset: a scenario with ``track = "NAME"``, the default soil
and vehicle, one receiver, a short passage and coarse frequencies, exits 0 and writes every
output."""

from __future__ import annotations

import pytest
import xarray as xr
from typer.testing import CliRunner

from railvib.cli import app
from railvib.scenario.presets import preset_names

runner = CliRunner()

SCENARIO = """title = "{name}, lean"
track = "{name}"
[vehicle]
preset = "t2000"
[soil]
preset = "brussels"
[defect]
type = "step_up"
position = 0.0
height = 0.002
[[receivers]]
name = "8 m"
x = 8.725
[analysis]
speed = 8.333333333333334
frequency_min = 2.0
frequency_max = 40.0
track_start = -0.5
track_end = 0.5
"""

@pytest.mark.slow
@pytest.mark.parametrize("name", preset_names("track"))
def test_run_writes_every_output_on_every_track_preset(tmp_path, private_cache, name):
    path = tmp_path / "scenario.toml"
    path.write_text(SCENARIO.format(name=name))
    out = tmp_path / "out"
    result = runner.invoke(app, ["run", str(path), "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    for file in ("results.nc", "summary.csv", "report.html"):
        assert (out / file).stat().st_size > 0
    assert len(list((out / "figures").glob("*.png"))) >= 5
    with xr.open_dataset(out / "results.nc") as results:
        assert results.sizes["receiver"] == 1
