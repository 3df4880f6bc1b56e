"""Transfer receptances of the rail (the loaded rail's displacement at a distance y from the
load): on a rigid base against the closed-form infinite beam on a continuous support, written
here from the theory, and the driving point they reduce to at y = 0.

For EI* w'''' + s w = F δ(y) with a support s constant along the track (a rigid base: the
pads, sleepers and ballast do not depend on k_y), the poles of 1/(EI* k⁴ + s) are k = β(±1 ± i),
β = (s/(4EI*))^{1/4} on the principal branch, and

    w(y)/F = β/(2s) [ (1 − i)/2 e^{−(1−i)β|y|} + (1 + i)/2 e^{−(1+i)β|y|} ],

the Winkler beam's e^{−βy}(cos βy + sin βy) continued to complex β (both exponents decay for
|arg β| < π/4). The soil case is checked against the wavenumber spectrum in
test_track_soil_wavenumber.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.track_soil import track_receptance


def _support(track, frequency):
    """s per rail [N/m²], symmetric load: the pad in series with half the sleeper layer, minus
    the rail's inertia (as in test_track_soil_rigid_base.py)."""
    w = 2 * np.pi * frequency
    d = track.sleeper_spacing
    k_p = (track.pad_stiffness + 1j * w * track.pad_damping) / d
    k_b = (track.ballast_stiffness + 1j * w * track.ballast_damping) / d
    lower = 0.5 * (k_b - track.sleeper_mass / d * w**2)
    return k_p * lower / (k_p + lower) - track.rail_mass_per_length * w**2


def _closed_form(track, frequency, y):
    ei = track.rail_bending_stiffness * (1 + 1j * track.rail_loss_factor)
    s = _support(track, frequency)
    beta = (s / (4 * ei)) ** 0.25
    y = np.abs(np.asarray(y, float))[:, None]
    return beta / (2 * s) * (0.5 * (1 - 1j) * np.exp(-(1 - 1j) * beta * y)
                             + 0.5 * (1 + 1j) * np.exp(-(1 + 1j) * beta * y))


FREQUENCY = np.geomspace(1.0, 500.0, 40)


def test_transfer_receptances_on_a_rigid_base_equal_the_closed_form(tram_track):
    d = tram_track.sleeper_spacing
    y = np.array([0.0, d, 2 * d, 3 * d, -d, 5.0])
    numerical = track_receptance(tram_track, None, FREQUENCY, positions=y, tolerance=1e-9)
    assert numerical.shape == (y.size, FREQUENCY.size)
    desired = _closed_form(tram_track, FREQUENCY, y)
    # each position's k_y integral is asked for 1e-9 of its own size; 1e-6 is the rigid-base
    # bar of the driving point. At 5 m the receptance is ~1e-3 of the driving point, so the
    # absolute scale is that position's own
    np.testing.assert_allclose(numerical, desired, rtol=1e-6, atol=0)
    # the transfer receptances are not the driving point: below the track resonances (a few
    # hundred Hz; above them bending waves carry far) half at d and little at 5 m
    low = FREQUENCY < 100.0
    assert np.all(np.abs(desired[1, low] / desired[0, low]) < 0.8)
    assert np.all(np.abs(desired[-1, low] / desired[0, low]) < 0.05)


def test_position_zero_is_the_driving_point(tram_track):
    frequency = FREQUENCY[::8]
    together = track_receptance(tram_track, None, frequency, positions=[0.0, 1.5],
                                tolerance=1e-9)
    alone = track_receptance(tram_track, None, frequency, tolerance=1e-9)
    # the same integrand with cos(0) = 1: the same panels to round-off would give 1e-15; the
    # refinement is driven by both positions, so they agree to the asked 1e-9
    np.testing.assert_allclose(together[0], alone, rtol=1e-8, atol=0)
    one_rail = track_receptance(tram_track, None, frequency, load="one_rail", positions=[0.0],
                                tolerance=1e-9)
    np.testing.assert_allclose(one_rail[0], track_receptance(tram_track, None, frequency,
                                                             load="one_rail", tolerance=1e-9),
                               rtol=1e-8, atol=0)


@pytest.mark.parametrize("positions", [[], [[0.0, 1.0]], [np.nan]])
def test_bad_positions_are_refused_naming_the_field(tram_track, positions):
    with pytest.raises(InputError, match=r"^positions"):
        track_receptance(tram_track, None, [10.0], positions=positions)
