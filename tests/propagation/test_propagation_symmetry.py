"""Components that vanish by symmetry: which ones (geometry), that the 2.5D track/soil model
agrees (independently: it knows nothing of the flags), and that the pipeline writes them as
exact zeros, never 1e-303 or a level of -inf dB."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from _shared import HALFSPACE, TRAM
from railvib.errors import InputError
from railvib.io import summary_rows
from railvib.io.summary import ZERO_BY_SYMMETRY
from railvib.pipeline.indicators import indicator_dataset
from railvib.propagation import SYMMETRY_PLANE_TOLERANCE, zero_by_symmetry
from railvib.track_soil import transfer_mobility_dataset

ON_Y_PLANE = [3.0, 0.0, 0.0]        # beside the track, level with the load
OFF_PLANES = [3.0, 2.0, 0.0]        # beside the track, 2 m along it
ON_AXIS = [0.0, 2.0, 3.0]           # under the track axis, 3 m deep, 2 m along it
ON_BOTH = [0.0, 0.0, 3.0]           # under the load


def test_the_planes_of_symmetry_flag_y_on_y_equal_y_source_and_x_on_the_axis_under_both_rails():
    points = [ON_Y_PLANE, OFF_PLANES, ON_AXIS, ON_BOTH]
    np.testing.assert_array_equal(zero_by_symmetry(points), [[False, True, False],
                                                             [False, False, False],
                                                             [True, False, False],
                                                             [True, True, False]])
    # one loaded rail: no symmetry about the track axis
    np.testing.assert_array_equal(zero_by_symmetry(points, load="one_rail")[:, 0], False)
    # a nanometre off the plane still counts as on it; a micrometre does not
    near = [[3.0, 0.5 * SYMMETRY_PLANE_TOLERANCE, 0.0], [3.0, 1e-6, 0.0]]
    assert zero_by_symmetry(near)[:, 1].tolist() == [True, False]
    with pytest.raises(InputError, match=r"^receivers = \(3,\) \[m\]: must be finite, shape"):
        zero_by_symmetry([3.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def mobilities():
    points = np.array([ON_Y_PLANE, OFF_PLANES, ON_AXIS])
    both = transfer_mobility_dataset(TRAM, HALFSPACE, [8.0, 40.0], points)
    one = transfer_mobility_dataset(TRAM, HALFSPACE, [8.0, 40.0], points, load="one_rail")
    return both["mobility"].values, one["mobility"].values


def test_the_track_soil_model_gives_zero_where_the_flags_say_so_and_only_there(mobilities):
    both, one = mobilities
    scale = np.abs(both[:, 2, :])                      # the vertical mobility of each receiver
    flags = zero_by_symmetry([ON_Y_PLANE, OFF_PLANES, ON_AXIS])
    # flagged: round-off of the vertical mobility at most (observed: y exactly 0, x 5e-32 of
    # it); 1e-12 is far below any physical ratio and far above the round-off of the integrals
    for i, j in zip(*np.nonzero(flags), strict=True):
        assert np.all(np.abs(both[i, j]) <= 1e-12 * scale[i]), (i, j)
    # not flagged: a physical response, at least 1 % of the vertical one (observed >= 21 %),
    # so the test fails if the flags were everywhere
    for i, j in zip(*np.nonzero(~flags[:, :2]), strict=True):
        assert np.all(np.abs(both[i, j]) > 1e-2 * scale[i]), (i, j)
    # one rail loaded: the transverse motion under the track axis is no longer zero (observed
    # >= 8 % of the vertical)
    assert np.all(np.abs(one[2, 0]) > 1e-2 * np.abs(one[2, 2]))


def _velocity(zero_component: int | None) -> xr.DataArray:
    time = np.arange(2000) * 2e-3
    values = np.zeros((2, 3, time.size))
    rng = np.random.default_rng(1)
    values[...] = 1e-4 * rng.standard_normal(values.shape) * np.exp(-((time - 2.0) / 0.3) ** 2)
    if zero_component is not None:
        values[:, zero_component] = 0.0
    return xr.DataArray(values, dims=("receiver", "component", "time"), name="velocity",
                        coords={"receiver": ["2 m", "4 m"], "component": ["x", "y", "z"],
                                "time": ("time", time, {"units": "s", "long_name": "time"})},
                        attrs={"units": "m/s", "long_name": "ground velocity"})


def test_a_component_zero_by_symmetry_reads_so_and_no_level_is_minus_infinity():
    zero = np.zeros((2, 3), dtype=bool)
    zero[:, 1] = True
    dataset = indicator_dataset(_velocity(1), zero_by_symmetry=zero)
    np.testing.assert_array_equal(dataset["zero_by_symmetry"].values, zero.astype(np.int8))
    assert dataset["zero_by_symmetry"].attrs["units"] == "1"
    np.testing.assert_array_equal(dataset["ppv"].sel(component="y").values, 0.0)
    for name in ("vdb", "band_level", "band_level_max_running"):
        values = dataset[name].values
        assert not np.any(np.isneginf(values)), name
        assert np.all(np.isnan(dataset[name].sel(component="y").values)), name
        assert np.all(np.isfinite(dataset[name].sel(component="z").values)), name
    rows = summary_rows(dataset)
    y_rows = [row for row in rows if row["component"] == "y"]
    assert len(y_rows) == 2
    for row in y_rows:
        for key in ("ppv [m/s]", "mtvv [m/s]", "vdb [VdB re 2.54e-8 m/s]", "kb_fmax [m/s]"):
            assert row[key] == ZERO_BY_SYMMETRY, key
        assert isinstance(row["ppv_vector [m/s]"], float)  # a receiver's value, not a component's
    assert all(isinstance(row["ppv [m/s]"], float) for row in rows if row["component"] != "y")
    assert not any(key.startswith("zero_by_symmetry") for key in rows[0])
    # the flag rules the levels even for a caller that left round-off in the velocity
    noisy = indicator_dataset(_velocity(None), zero_by_symmetry=zero)
    assert np.all(np.isnan(noisy["vdb"].sel(component="y").values))
    assert np.all(np.isfinite(noisy["vdb"].sel(component="x").values))


def test_an_exactly_zero_signal_that_is_not_flagged_has_nan_levels_not_minus_infinity():
    dataset = indicator_dataset(_velocity(0))
    assert "zero_by_symmetry" not in dataset
    assert np.all(np.isnan(dataset["vdb"].sel(component="x").values))
    assert all(isinstance(row["ppv [m/s]"], float) for row in summary_rows(dataset))
