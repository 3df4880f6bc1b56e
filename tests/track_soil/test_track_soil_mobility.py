"""Public functions: shapes, one-line input errors, the labelled dataset, the cache, the
line-source mobility and the figure."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import HALFSPACE, TRAM
from railvib.errors import InputError
from railvib.report.transfer_mobility import plot_transfer_mobility
from railvib.soil.layers import SoilProfile
from railvib.track_soil import (
    line_source_mobility,
    transfer_mobility,
    transfer_mobility_dataset,
)

RECEIVERS = np.array([[3.0, 0.0, 0.0], [6.0, 2.0, 0.0]])


@pytest.fixture(scope="module")
def dataset():
    return transfer_mobility_dataset(TRAM, HALFSPACE, [10.0, 30.0], RECEIVERS)


def test_shapes_units_and_accuracy_attributes(dataset):
    assert dataset["mobility"].shape == (2, 3, 2)
    assert dataset["track_receptance"].shape == (2,)
    for name in [*dataset.data_vars, *dataset.coords]:
        assert dataset[name].attrs["units"] is not None and dataset[name].attrs["long_name"]
    assert dataset["mobility"].attrs["units"] == "m/s/N"
    assert 0 < dataset.attrs["ky_relative_error"] <= dataset.attrs["tolerance"]
    assert dataset.attrs["n_element"] >= 24
    # the mobility is iω times the displacement: its phase leads by 90° in the static limit
    slow = transfer_mobility(TRAM, HALFSPACE, [0.2], RECEIVERS[:1])[0, 2, 0]
    assert slow.imag > 0 and abs(slow.real) < 0.2 * slow.imag


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"frequency": [0.0]}, "frequency = 0 [Hz]: must be > 0 and finite"),
    ({"receivers": [[0.5, 0.0, 0.0]]}, "receivers x = 0.5 [m]: must be at least 0.1 m outside"),
    ({"receivers": [[3.0, 0.0, -1.0]]}, "receivers z = -1 [m]: must be >= 0"),
    ({"load": "three_rails"}, "load = 'three_rails': must be one of: both_rails, one_rail"),
    ({"tolerance": 0.5}, "tolerance = 0.5: must be between 1e-12 and 0.1"),
    ({"soil": None}, "soil = None: must be a SoilProfile"),
    ({"soil": SoilProfile.homogeneous(200.0, 400.0, 1900.0, 0.0)},
     "soil damping ratio = 0: must be >= 0.005"),
])
def test_bad_inputs_give_one_line_errors(kwargs, message):
    args = {"track": TRAM, "soil": HALFSPACE, "frequency": [10.0], "receivers": RECEIVERS}
    args.update(kwargs)
    with pytest.raises(InputError) as error:
        transfer_mobility(args.pop("track"), args.pop("soil"), args.pop("frequency"),
                          args.pop("receivers"), **args)
    assert str(error.value).startswith(message)
    assert "\n" not in str(error.value)


def test_line_source_mobility_is_the_energy_sum_of_point_mobilities():
    spacing, length = 2.0, 4.0
    line = line_source_mobility(TRAM, HALFSPACE, [10.0], source_length=length, spacing=spacing,
                                f_min=10.0, f_max=12.5, frequencies_per_band=2)
    assert line["line_mobility"].shape == (1, 2)
    # independently: the point mobilities at y = -2, 0, 2 m, band-averaged |H|², summed × h
    bands_mid = line["band_mid"].values
    half = 10 ** (1 / 20)
    total = np.zeros(2)
    for y in np.arange(-length / 2, length / 2 + 1e-9, spacing):
        for i, mid in enumerate(bands_mid):
            f = mid / half * (half**2) ** (np.array([0.25, 0.75]))
            h = transfer_mobility(TRAM, HALFSPACE, f, [[10.0, abs(y), 0.0]])[0, 2]
            total[i] += spacing * np.mean(np.abs(h) ** 2)
    # 1e-4: the adaptive k_y panels differ between the two sets of receivers (they share the
    # panels of a frequency), each within its estimate of 1e-3 (observed: 1e-6)
    np.testing.assert_allclose(line["line_mobility"].values[0] ** 2, total, rtol=1e-4)
    level = 20 * np.log10(line["line_mobility"].values / 1e-9)
    np.testing.assert_allclose(line["line_mobility_level"].values, level, rtol=1e-12)


def test_plot_writes_a_figure(dataset, tmp_path):
    path = tmp_path / "mobility.png"
    figure = plot_transfer_mobility(dataset, path=path)
    assert path.stat().st_size > 10_000
    assert len(figure.axes) == 2
