"""End to end with the moving source: the default case with every force and axle load moving.

Marked slow: the wavenumber-domain mobilities of two receivers take about 20 s from an empty
cache on 2 cores. The kernel of the combination is proven in tests/propagation (Frýba's moving
load on a beam, Boussinesq carried along on a halfspace), its agreement with the fixed source in
the validation check consistency.fixed_vs_moving_source; here the pipeline's use of it.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from railvib.io import read_results
from railvib.pipeline import run_scenario
from railvib.validation.checks.consistency import moving_source_case


@pytest.fixture(scope="module")
def moving_run(tmp_path_factory):
    """The default case at 2 and 8 m with the moving source (the scenario of the validation
    check consistency.fixed_vs_moving_source, which compares it with the fixed source)."""
    output = tmp_path_factory.mktemp("moving-run")
    run_scenario(moving_source_case(), output)
    return read_results(output / "results.nc")


@pytest.mark.slow
def test_the_total_is_the_sum_of_the_contributions_kept_apart(moving_run):
    total = moving_run["velocity"].values
    parts = moving_run["velocity_dynamic"].values + moving_run["velocity_quasi_static"].values
    # the same two arrays added: exact but for the float32/64 round-off of the file (none here)
    np.testing.assert_allclose(total, parts, rtol=0, atol=1e-12 * np.max(np.abs(total)))
    assert "moving source" in moving_run["velocity"].attrs["long_name"]


@pytest.mark.slow
def test_the_quasi_static_displacement_peaks_as_the_vehicle_passes(moving_run):
    """The axle loads push the ground down most when they are abreast of the receiver (y = 0):
    the downward displacement (z down, the time integral of the velocity) peaks between the
    first and the last wheel's passage, and is larger near the track than farther away."""
    velocity = moving_run["velocity_quasi_static"].sel(component="z")
    time = velocity["time"].values
    displacement = np.cumsum(velocity.values, axis=-1) * (time[1] - time[0])
    displacement -= displacement[:, :1]  # from rest, before the vehicle arrives
    speed = json.loads(moving_run.attrs["scenario"])["analysis"]["speed"]
    passage = time[0] - moving_run["wheel_start"].values / speed  # each wheel at y = 0
    peak_time = time[np.argmax(displacement, axis=-1)]
    assert np.all((peak_time >= passage.min()) & (peak_time <= passage.max())), peak_time
    peak = displacement.max(axis=-1)
    assert peak[0] > peak[1] > 0


@pytest.mark.slow
def test_the_moving_source_flags_nothing_and_its_fixed_source_comparison_has_exact_zeros(moving_run):
    """The receivers are on the plane y = y_defect, which is a plane of symmetry only for forces
    that stay at the defect: the moving source's along-track velocity is a physical one, the
    fixed source's beside it exactly zero."""
    assert int(moving_run["zero_by_symmetry"].values.sum()) == 0
    along = np.abs(moving_run["velocity"].sel(component="y").values).max(axis=-1)
    vertical = np.abs(moving_run["velocity"].sel(component="z").values).max(axis=-1)
    assert np.all(along > 1e-2 * vertical), along / vertical     # observed: 8 % and 1.8 %
    assert np.all(moving_run["velocity_fixed_source"].sel(component="y").values == 0.0)
