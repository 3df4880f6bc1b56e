"""The figures of the report: components that are zero everywhere are named, not drawn; forces
in kN with wheels named by axle and bogie; legends outside the curves; the band spectra's level
axis holding every level."""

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


def _outside(fig, ax, legend) -> bool:
    """Whether `legend` lies wholly right of the axes `ax` (no curve under it)."""
    fig.canvas.draw()
    box, axes_box = legend.get_window_extent(), ax.get_window_extent()
    return box.x0 >= axes_box.x1 and box.x1 <= fig.bbox.x1 + 1.0


def _contact_force(labels=True) -> xr.DataArray:
    time = np.arange(200) * 1e-3
    force = 25e3 + 5e3 * np.sin(2 * np.pi * 10 * time)[None, :] * np.arange(1, 4)[:, None]
    coords = {"wheel": ("wheel", [1, 2, 3], {"units": "", "long_name": "wheel"}),
              "force_time": ("force_time", time, {"units": "s", "long_name": "time"})}
    if labels:
        coords["wheel_label"] = ("wheel", ["axle 1 (front bogie)", "axle 2 (front bogie)",
                                           "axle 3 (rear bogie)"])
    return xr.DataArray(force, dims=("wheel", "force_time"), coords=coords, name="contact_force",
                        attrs={"units": "N", "long_name": "wheel/rail contact force"})


def test_forces_are_drawn_in_kN_and_wheels_by_axle_and_bogie_in_a_legend_outside():
    force = _contact_force()
    fig = figure_of(force)
    ax = fig.axes[0]
    assert ax.get_ylabel() == "contact_force [kN]"
    lines = ax.get_lines()
    np.testing.assert_allclose(lines[2].get_ydata(), 1e-3 * force.values[2], rtol=1e-15)
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == list(force["wheel_label"].values)
    assert _outside(fig, ax, legend)
    plt.close(fig)
    # results written before the wheels had names: "wheel 1", not a bare "1"
    fig = figure_of(_contact_force(labels=False))
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == \
        ["wheel 1", "wheel 2", "wheel 3"]
    plt.close(fig)


def test_the_mobility_legend_stands_outside_the_curves_once_for_all_panels():
    frequency = np.arange(1.0, 101.0)
    values = (1e-7 * np.ones((5, 3, 1)) / np.arange(1, 6)[:, None, None]) * (1 + 1j) \
        * np.ones(frequency.size)
    values[:, 1] = 0.0
    mobility = xr.DataArray(
        values, dims=("receiver", "component", "frequency"), name="mobility",
        coords={"receiver": ["2 m", "4 m", "8 m", "16 m", "32 m"], "component": ["x", "y", "z"],
                "frequency": ("frequency", frequency, {"units": "Hz", "long_name": "frequency"})},
        attrs={"units": "m/s/N", "long_name": "transfer mobility"})
    fig = figure_of(mobility)
    first, second = fig.axes
    assert second.get_legend() is None
    legend = first.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["2 m", "4 m", "8 m", "16 m", "32 m"]
    assert _outside(fig, first, legend)
    plt.close(fig)


def _band_results() -> xr.Dataset:
    from railvib.indicators.bands import third_octave_bands

    bands = third_octave_bands(1.0, 100.0)
    centres, n = bands.mid, len(bands)
    # levels from 3 dB (low bands far away) to 122 dB: a span the old axis (80 dB) cut
    level = np.linspace(3.0, 122.0, n)[None, None, :] - np.array([0.0, 20.0])[:, None, None]
    level = np.broadcast_to(level, (2, 3, n)).copy()
    level[:, 1] = np.nan                                   # y: zero by symmetry
    coords = {"receiver": ["2 m", "32 m"], "component": ["x", "y", "z"],
              "band": ("band", centres, {"units": "Hz", "long_name": "band centre"}),
              "band_label": ("band", list(bands.labels))}
    attrs = {"units": "dB re 1e-9 m/s", "long_name": "band level"}
    return xr.Dataset({"band_level": (("receiver", "component", "band"), level, attrs),
                       "band_level_max_running": (("receiver", "component", "band"),
                                                  level + 1.0, attrs)}, coords=coords)


def test_the_band_spectra_axis_holds_every_level_and_the_legend_stands_outside():
    from railvib.report.paper_figures import band_spectra

    results = _band_results()
    fig = band_spectra(results)
    ax = fig.axes[0]
    low, high = ax.get_ylim()
    z = np.concatenate([results[n].sel(component="z").values.ravel()
                        for n in ("band_level", "band_level_max_running")])
    assert low <= np.nanmin(z) - 2.0 and high >= np.nanmax(z) + 2.0
    assert high - low <= np.nanmax(z) - np.nanmin(z) + 2 * 12.0   # rounded out, not padded
    assert "dB re 1e-9 m/s" in ax.get_ylabel()
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["2 m", "32 m"]
    assert _outside(fig, ax, legend)
    plt.close(fig)
