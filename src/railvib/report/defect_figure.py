"""The figure of the scenario's defects: rail profile and wheel-centre trajectory of each."""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.errors import RailvibError
from railvib.io import scenario_of
from railvib.report.defect_drawing import draw_defect
from railvib.report.layout import column_figure

__all__ = ["defect_figure"]


def defects_of(dataset: xr.Dataset) -> list:
    """The defect objects of the scenario stored in `dataset`; a defect that cannot be rebuilt
    here (a measured profile whose CSV file is not beside the results) is left out."""
    from railvib import contact
    from railvib.scenario.loading import scenario_from_dict

    data = scenario_of(dataset)
    if not data.get("defect"):
        return []
    scenario = scenario_from_dict(data)
    defects = []
    for section in scenario.defect:
        try:
            defects.append(contact.from_scenario(section))
        except RailvibError:
            continue
    return defects


def defect_figure(dataset: xr.Dataset):
    """One panel per defect, or None when the results hold no scenario defect. The wheel radius
    is the leading wheel's (variable ``wheel_radius`` of the results)."""
    defects = defects_of(dataset)
    if not defects:
        return None
    if "wheel_radius" in dataset:
        radius = float(np.asarray(dataset["wheel_radius"].values).ravel()[0])
    else:  # results written before the wheel radius was stored: the scenario's vehicle
        from railvib.scenario.loading import scenario_from_dict

        vehicle = scenario_from_dict(scenario_of(dataset)).vehicle.to_model()
        radius = float(np.asarray(vehicle.wheel_radius).ravel()[0])
    fig, axes = column_figure(len(defects), width=7.0, panel_height=1.8, sharex=False,
                              gap=0.65)
    for ax, defect in zip(axes[:, 0], defects, strict=True):
        draw_defect(defect, ax, wheel_radius=radius)
    return fig
