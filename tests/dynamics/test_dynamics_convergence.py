"""Time-step convergence: halving the default step changes the peak force by less than 1 %,
and over a step down the error falls at the order of Newmark's rule (second order)."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import single_wheel
from railvib.contact import StepDown, StepUp
from railvib.dynamics import maximum_time_step, simulate
from railvib.validation.checks.references_dynamics import preset_passage_track

TRACK, FOUNDATION = preset_passage_track()   # the default track, Lysmer foundation estimate

SPEED = 30 / 3.6


def peaks(defect, dt0, n):
    wheel = single_wheel()
    return np.array([float(simulate(wheel, TRACK, [defect], SPEED, foundation=FOUNDATION,
                                    time_step=dt0 / 2**k, track_start=-0.6,
                                    track_end=0.3).contact_force.max())
                     for k in range(n)])


@pytest.mark.slow
def test_second_order_convergence_over_a_step_down():
    defect = StepDown(height=0.002, position=0.0)
    dt0 = maximum_time_step(single_wheel(), TRACK, [defect], SPEED)
    p = peaks(defect, dt0, 4)
    change = np.abs(np.diff(p))
    assert change[0] < 0.01 * p[0]                       # the criterion
    ratios = change[:-1] / change[1:]
    # second order: each halving divides the change by 4; measured 4.1-4.2, and a first-order
    # scheme would give 2, so [3.5, 5] tells the two apart with room for the sampled peak
    assert np.all((ratios > 3.5) & (ratios < 5.0)), ratios


def test_halving_the_default_step_changes_the_peak_by_under_one_percent():
    defect = StepUp(height=0.002, position=0.0)
    dt0 = maximum_time_step(single_wheel(), TRACK, [defect], SPEED)
    p = peaks(defect, dt0, 2)
    assert abs(p[1] - p[0]) < 0.01 * p[1]


def test_rail_mesh_is_converged_at_the_default_density():
    """The default mesh (8 elements per bending wavelength at 1 kHz: 5 per bay here) against
    one 2.4 times finer: the peak force of a step up moves by less than 0.1 %."""
    wheel = single_wheel()
    defect = StepUp(height=0.002, position=0.0)
    default = simulate(wheel, TRACK, [defect], SPEED, foundation=FOUNDATION, track_start=-0.6,
                       track_end=0.3)
    fine = simulate(wheel, TRACK, [defect], SPEED, foundation=FOUNDATION, track_start=-0.6,
                    track_end=0.3, n_elements_per_bay=12)
    assert default.attrs["elements_per_bay"] == 5
    # measured 6e-4 (5 per bay) and 3e-6 (8 per bay) against 12 per bay
    assert float(default.contact_force.max()) == pytest.approx(
        float(fine.contact_force.max()), rel=1e-3, abs=0)


def test_bad_speed_is_an_input_error():
    from railvib.errors import InputError

    with pytest.raises(InputError, match=r"analysis\.speed"):
        maximum_time_step(single_wheel(), TRACK, [], 0.0)
    with pytest.raises(InputError, match=r"analysis\.speed"):
        simulate(single_wheel(), TRACK, [], -1.0, foundation=FOUNDATION)
