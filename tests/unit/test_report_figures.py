"""The generic figures of the report: components that are zero everywhere are named, not
drawn."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from railvib.report.figures import figure_of


def _velocity(values) -> xr.DataArray:
    time = np.arange(values.shape[1]) * 1e-3
    return xr.DataArray(values, dims=("component", "time"), name="velocity",
                        coords={"component": ["x", "y", "z"],
                                "time": ("time", time, {"units": "s", "long_name": "time"})},
                        attrs={"units": "m/s", "long_name": "ground velocity"})


def test_a_component_zero_everywhere_is_named_in_the_title_not_drawn():
    values = np.ones((3, 20))
    values[1] = 0.0                                        # y: zero by symmetry
    fig = figure_of(_velocity(values))
    assert len(fig.axes) == 2
    assert fig.axes[0].get_title() == "ground velocity (y: zero everywhere, not drawn)"
    plt.close(fig)


def test_a_variable_zero_everywhere_still_gets_one_panel():
    fig = figure_of(_velocity(np.zeros((3, 20))))
    assert len(fig.axes) == 1
    assert fig.axes[0].get_title() == "ground velocity (y, z: zero everywhere, not drawn)"
    plt.close(fig)
