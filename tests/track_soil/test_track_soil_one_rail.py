"""One loaded rail is half the symmetric plus half the antisymmetric load, through the whole
track/soil solve (three separate solves), for the new track types; the receiver on the loaded
side sees more than its mirror at the quasi-static end and at the top of the range."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values
from railvib.validation.checks.track_soil_sections import load_cases, loaded_side_excess

FREQUENCY = np.array([2.0, 20.0, 120.0])


@pytest.mark.parametrize("name", ["ballasted_tram_54e1_mat", "floating_slab_tram"])
def test_one_rail_is_half_the_sum_of_the_two_load_cases(name):
    track = track_from_values(preset_values("track", name))
    cases = load_cases(track, FREQUENCY, (4.0,), tolerance=1e-6)
    half = 0.5 * (cases["both_rails"] + cases["antisymmetric"])
    scale = 0.5 * (np.abs(cases["both_rails"]) + np.abs(cases["antisymmetric"]))
    # 1e-5: ten times the k_y tolerance of each of the three solves (same interface meshes)
    assert np.max(np.abs(cases["one_rail"] - half) / scale) < 1e-5
    # the antisymmetric part is odd in x, the symmetric part even: both are there
    assert np.all(np.abs(cases["antisymmetric"]) > 0.05 * np.abs(cases["both_rails"]))
    excess = loaded_side_excess(cases["one_rail"])
    assert excess[0, 0] > 1.0 and excess[0, -1] > 1.0
