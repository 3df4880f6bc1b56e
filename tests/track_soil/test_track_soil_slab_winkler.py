"""Slab track on a Winkler support: the 2.5D rail receptance (section equations and adaptive k_y
quadrature) against the closed-form two-beam receptance by residues at the roots of the
characteristic polynomial (numpy.roots), an independent inverse transform."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values, track_receptance
from railvib.validation.checks.track_soil_sections import (
    two_beam_reference,
    winkler_cases,
    winkler_receptance,
)

FREQUENCY = np.geomspace(1.0, 1000.0, 60)


@pytest.mark.parametrize("name", ["slab_metro", "embedded_tram_grooved"])
@pytest.mark.parametrize("load", ["both_rails", "one_rail"])
def test_slab_on_winkler_equals_the_two_beam_residues(name, load):
    track = track_from_values(preset_values("track", name))
    omega = 2 * np.pi * FREQUENCY
    s_v = 1.5e8 * (1 + 0.05j) * (1 + 0.3 * np.sin(omega / 50.0))   # any support will do
    s_theta = s_v * track.slab_width**2 / 12
    computed = winkler_receptance(track, FREQUENCY, s_v, s_theta, load=load, tolerance=1e-9)
    reference = two_beam_reference(track, FREQUENCY, s_v, s_theta, load=load)
    # 1e-6: the k_y integral is asked for 1e-9, the residue sum is exact to rounding
    np.testing.assert_allclose(computed, reference, rtol=1e-6, atol=0)


@pytest.mark.parametrize("load", ["both_rails", "one_rail"])
def test_floating_slab_on_a_rigid_base_is_the_two_beam_track_on_its_layer(load):
    _, track, s_v, s_theta = winkler_cases(FREQUENCY)[1]
    computed = track_receptance(track, None, FREQUENCY, load=load, tolerance=1e-9)
    reference = two_beam_reference(track, FREQUENCY, s_v, s_theta, load=load)
    np.testing.assert_allclose(computed, reference, rtol=1e-6, atol=0)


def test_the_residue_reference_sees_a_one_percent_pad_change():
    track = track_from_values(preset_values("track", "slab_metro"))
    s_v = np.full(FREQUENCY.size, 1.5e8 + 0j)
    s_theta = s_v * track.slab_width**2 / 12
    stiffer = dataclasses.replace(track, pad_stiffness=1.01 * track.pad_stiffness)
    a = two_beam_reference(track, FREQUENCY, s_v, s_theta, load="both_rails")
    b = winkler_receptance(stiffer, FREQUENCY, s_v, s_theta, load="both_rails")
    assert np.max(np.abs(b / a - 1)) > 1e-3
