"""The defect figure of the report, rebuilt from the scenario stored in a results file."""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from _shared import DEFAULT_SCENARIO
from railvib.report.defect_figure import defect_figure

RADIUS = 0.34  # [m]


def _dataset(defects):
    data = json.loads(DEFAULT_SCENARIO.to_json())
    data["defect"] = defects
    return xr.Dataset({"wheel_radius": ("wheel", [RADIUS, RADIUS], {"units": "m"})},
                      attrs={"scenario": json.dumps(data)})


def test_one_panel_per_defect_with_the_rail_profile_and_the_wheel_centre():
    figure = defect_figure(_dataset([
        {"type": "step_up", "position": 1.0, "height": 0.003},
        {"type": "dipped_weld", "position": 5.0, "depth": 0.001, "length": 0.5},
        {"type": "wheel_flat", "wheel": 1, "length": 0.05, "first_impact": 2.0}]))
    axes = figure.axes
    assert [ax.get_title() for ax in axes] == ["step_up", "dipped_weld", "wheel_flat"]
    # step up: the rail rises by 3 mm at y = 1 m, and the wheel centre starts rising one
    # half-chord of the wheel sqrt(2 R h) earlier (it meets the step with its edge)
    rail, centre = axes[0].lines[:2]
    y, height = rail.get_data()
    assert np.max(height) == 3.0 and np.min(y[height > 0]) >= 1.0
    y, z = centre.get_data()
    first_rise = np.min(y[z > 1e-6])
    # the grid of the trajectory is 1 mm: the first rise is found to one grid step
    assert abs(first_rise - (1.0 - math.sqrt(2 * RADIUS * 0.003))) < 2e-3
    # the flat: no rail head line, a wheel-centre drop of depth R - sqrt(R² - L²/4), in mm
    (flat,) = axes[2].lines
    depth = RADIUS - math.sqrt(RADIUS**2 - 0.05**2 / 4)
    assert abs(-np.min(flat.get_data()[1]) - 1e3 * depth) < 1e-3 * 1e3 * depth


def test_no_figure_without_defects():
    assert defect_figure(xr.Dataset(attrs={"scenario": "{}"})) is None
